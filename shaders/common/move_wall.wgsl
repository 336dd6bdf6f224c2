// A moving wall particle follows its prescribed motion: pos = pos0 + d(t), vel = v(t), x taken
// back into the periodic domain. gate_motion, and the integrators at the time their step leaves
// the walls at. Needs params.wgsl; declares the bindings it reads and writes (prm, motions,
// pv, p0), the same in every pass that moves walls.
// Twin: src/cpu/gate_motion.rs gate_motion

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(2) var<storage, read> motions: array<Motion>;
@group(0) @binding(3) var<storage, read_write> pv: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> p0: array<vec4<f32>>;

// particle i with flags f: moved when it is a wall of a moving body
fn move_wall(i: u32, f: f32, t: f32) {
    let b = body_of(f);
    if (kind_of(f) != WALL || b == NO_BODY) {
        return;
    }
    let m = motion_at(motions[b], t);
    var x = p0[i].x + m[0].x;
    if (PERIODIC != 0u) {
        let l = period(prm);
        x = x - l * floor((x - prm.domain_min.x) / l);
    }
    pv[i] = vec4<f32>(x, p0[i].y + m[0].y, m[1].x, m[1].y);
}
