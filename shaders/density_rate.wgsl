// Continuity with optional density diffusion (fluid-fluid pairs):
// d rho_a/dt = sum_b m_b u_ab . grad_a w_ab + delta h c0 2 sum_b V_b (rho_a - rho_b [- hydro]) F_ab.
// The pair is common/density_pair.wgsl, shared with density_rate_subgroup.wgsl.
// Twin: src/cpu/density_rate.rs
#include "common/params.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/density_pair.wgsl"

@group(0) @binding(0) var<uniform> prm_u: Params;
// prm in invocation-private memory, copied at main's start (common/params.wgsl)
var<private> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
// uw.z: hydrostatic density of fluid particles (wall_extrapolation)
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> ad: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    prm = prm_u;
    let a = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (a >= prm.n_particles) {
        return;
    }
    let ra4 = rpm[a];
    if (kind_of(ra4.w) != FLUID) {
        ad[a].z = 0.0;
        return;
    }
    let o = DrOwn(a, pv[a], ra4.x, uw[a].z);
    var acc = vec2<f32>(0.0);
    let c = cell_of(prm, o.pa.xy);
    if (c != NONE) {
        let cxy = cell_xy(prm, c);
        for (var oy = -i32(prm.reach_y); oy <= i32(prm.reach_y); oy = oy + 1) {
            let runs = row_runs(prm, cxy, oy);
            for (var g = 0; g < 2; g = g + 1) {
                let kend = start[runs[g].y];
                for (var k = start[runs[g].x]; k < kend; k = k + 1u) {
                    let b = sorted[k];
                    dr_pair(o, b, pv[b], vec4<f32>(0.0), 0.0, false, &acc);
                }
            }
        }
    }
    ad[a].z = acc.x + prm.diff_coef * 2.0 * acc.y;
}
