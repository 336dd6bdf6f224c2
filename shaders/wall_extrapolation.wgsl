// Adami et al. (2012) dummy-wall pressure, density and no-slip velocity; a two-sided (gate)
// particle sums the fluid left (x_f <= x_w) and right (x_f > x_w) of it separately. Fluid
// particles get their hydrostatic density in uw.z (fourtakas diffusion; 0 otherwise); their u_w
// is their velocity, which the neighbour passes take from pv (the CPU twin copies it into uw).
// The pair and what follows the loop: common/wall_pair.wgsl. Twin: src/cpu/wall_extrapolation.rs
#include "common/params.wgsl"
#include "common/cell_order.wgsl"
#include "common/state.wgsl"
#include "common/kernel.wgsl"
#include "common/wall_pair.wgsl"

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

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    prm = prm_u;
    let w = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (w >= prm.n_particles) {
        return;
    }
    // the flags only (a wall's rho and p are this pass's to write, its mass is left)
    let fw = rpm[w].w;
    let pw4 = pv[w];
    if (kind_of(fw) != WALL) {
        fluid_rho_h(w, pw4.y);
        return;
    }
    let split = two_sided_of(fw);
    var sl = sums_zero();
    var sr = sums_zero();
    let c = cell_of(prm, pw4.xy);
    if (c != NONE) {
        let cxy = cell_xy(prm, c);
        for (var oy = -i32(prm.reach_y); oy <= i32(prm.reach_y); oy = oy + 1) {
            let runs = row_runs(prm, cxy, oy);
            for (var g = 0; g < 2; g = g + 1) {
                let kend = start[runs[g].y];
                for (var k = start[runs[g].x]; k < kend; k = k + 1u) {
                    let f = sorted[k];
                    let rf = rpm[f];
                    if (kind_of(rf.w) != FLUID) {
                        continue;
                    }
                    wall_pair(pw4.xy, split, pv[f], rf.xy, &sl, &sr);
                }
            }
        }
    }
    wall_write(w, fw, pw4, split, sl, sr);
}
