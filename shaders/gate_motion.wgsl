// Moving walls follow their prescribed motion at t_eval: pos = pos0 + d(t), vel = v(t).
// Twin: src/cpu/gate_motion.rs
#include "common/params.wgsl"
#include "common/state.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(2) var<storage, read> motions: array<Motion>;
@group(0) @binding(3) var<storage, read_write> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> p0: array<vec4<f32>>;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = flat_index(wg, nwg, lid, 128u);
    if (i >= prm.n_particles) {
        return;
    }
    let f = rpm[i].w;
    let b = body_of(f);
    if (kind_of(f) != WALL || b == NO_BODY) {
        return;
    }
    let m = motion_at(motions[b], st.t_eval);
    var x = p0[i].x + m[0].x;
    if (PERIODIC != 0u) {
        let l = period(prm);
        x = x - l * floor((x - prm.domain_min.x) / l);
    }
    pv[i] = vec4<f32>(x, p0[i].y + m[0].y, m[1].x, m[1].y);
}
