// Adami et al. (2012) dummy-wall pressure, density and no-slip velocity; a two-sided (gate)
// particle sums the fluid left (x_f <= x_w) and right (x_f > x_w) of it separately. Fluid
// particles get their hydrostatic density in uw.z (fourtakas diffusion; 0 otherwise); their u_w
// is their velocity, which the neighbour passes take from pv (the CPU twin copies it into uw).
// Twin: src/cpu/wall_extrapolation.rs
#include "common/params.wgsl"
#include "common/cell_order.wgsl"
#include "common/state.wgsl"
#include "common/kernel.wgsl"

@group(0) @binding(0) var<uniform> prm_u: Params;
// prm in invocation-private memory, copied at main's start (common/params.wgsl)
var<private> prm: Params;
@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(2) var<storage, read> motions: array<Motion>;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> rpm: array<vec4<f32>>;
// uw[a]: (u_w, v_w, 0, 0) of a wall, (-, -, rho_h, -) of a fluid particle; uw[n + a]: the
// right side (p, rho, u_w, v_w) of a two-sided wall
@group(0) @binding(5) var<storage, read_write> uw: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;

// w, p w, rho dx w, rho dy w, u w, v w
struct Sums {
    w: f32,
    pw: f32,
    rx: f32,
    ry: f32,
    ux: f32,
    uy: f32,
}

fn finish(s: Sums, g: vec2<f32>, u_wall: vec2<f32>) -> vec4<f32> {
    if (s.w > 0.0) {
        let pw = (s.pw + g.x * s.rx + g.y * s.ry) / s.w;
        return vec4<f32>(pw, eos_inv(prm, pw), 2.0 * u_wall.x - s.ux / s.w, 2.0 * u_wall.y - s.uy / s.w);
    }
    return vec4<f32>(0.0, prm.rho0, u_wall.x, u_wall.y);
}

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    prm = prm_u;
    let w = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (w >= prm.n_particles) {
        return;
    }
    let rw = rpm[w];
    let pw4 = pv[w];
    if (kind_of(rw.w) != WALL) {
        // fluid: the hydrostatic density for fourtakas diffusion, once per particle (no u_w, see
        // above, and no right side: the forces read it of two-sided walls only)
        var rh = 0.0;
        if (DIFFUSION == 2u) {
            rh = rho_hydro(prm, pw4.y);
        }
        uw[w].z = rh;
        return;
    }
    var acc = vec2<f32>(0.0);
    let b = body_of(rw.w);
    if (b != NO_BODY) {
        acc = motion_at(motions[b], st.t_eval)[2];
    }
    let g = vec2<f32>(prm.gx, prm.gy) - acc;
    let split = two_sided_of(rw.w);
    var sl = Sums(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    var sr = Sums(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let r2max = prm.radius * prm.radius;
    let c = cell_of(prm, pw4.xy);
    if (c != NONE) {
        let cxy = cell_xy(prm, c);
        for (var oy = -i32(prm.reach); oy <= i32(prm.reach); oy = oy + 1) {
            let runs = row_runs(prm, cxy, oy);
            for (var g = 0; g < 2; g = g + 1) {
                let kend = start[runs[g].y];
                for (var k = start[runs[g].x]; k < kend; k = k + 1u) {
                    let f = sorted[k];
                    let rf = rpm[f];
                    if (kind_of(rf.w) != FLUID) {
                        continue;
                    }
                    let pf = pv[f];
                    let d = separation(prm, pw4.xy, pf.xy);
                    let r2 = dot(d, d);
                    if (r2 >= r2max) {
                        continue;
                    }
                    let wf = kernel_w(prm, sqrt(r2));
                    if (split && d.x < 0.0) {
                        sr.w += wf;
                        sr.pw += rf.y * wf;
                        sr.rx += rf.x * d.x * wf;
                        sr.ry += rf.x * d.y * wf;
                        sr.ux += pf.z * wf;
                        sr.uy += pf.w * wf;
                    } else {
                        sl.w += wf;
                        sl.pw += rf.y * wf;
                        sl.rx += rf.x * d.x * wf;
                        sl.ry += rf.x * d.y * wf;
                        sl.ux += pf.z * wf;
                        sl.uy += pf.w * wf;
                    }
                }
            }
        }
    }
    let l = finish(sl, g, pw4.zw);
    var r = l;
    if (split) {
        r = finish(sr, g, pw4.zw);
    }
    rpm[w] = vec4<f32>(l.y, l.x, rw.z, rw.w);
    uw[w] = vec4<f32>(l.z, l.w, 0.0, 0.0);
    uw[prm.n_particles + w] = r;
}
