// (G_a)_ij = du_i/dx_j = -(1/rho_a) sum_b m_b (u_a - u_b)_i (grad_a w_ab)_j over fluid and wall
// neighbours, walls with u_w; with the momentum wall function (k-models), walls with the
// fluid's extrapolated velocity 2 u_wall - u_w. For the closures whose eddy viscosity needs the
// gradient (mixing-length, nonlinear); one-equation and k-epsilon take it in the forces loop
// (common/forces_pair.wgsl). The loop body is common/velocity_gradient_pair.wgsl, shared with
// velocity_gradient_subgroup.wgsl. Twin: src/cpu/velocity_gradient.rs
#include "common/params.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"
#include "common/velocity_gradient_pair.wgsl"

@group(0) @binding(0) var<uniform> prm_u: Params;
// prm and cp in invocation-private memory, copied at main's start (common/params.wgsl)
var<private> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;
@group(0) @binding(19) var<storage, read_write> grad: array<vec4<f32>>;
@group(0) @binding(22) var<uniform> cp_u: ClosureP;
var<private> cp: ClosureP;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    prm = prm_u;
    cp = cp_u;
    let a = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (a >= prm.n_particles) {
        return;
    }
    let ra4 = rpm[a];
    if (kind_of(ra4.w) != FLUID) {
        grad[a] = vec4<f32>(0.0);
        return;
    }
    let o = vg_own(a);
    var acc = vg_acc();
    let c = cell_of(prm, o.pa.xy);
    if (c != NONE) {
        let cxy = cell_xy(prm, c);
        for (var oy = -i32(prm.reach_y); oy <= i32(prm.reach_y); oy = oy + 1) {
            let runs = row_runs(prm, cxy, oy);
            for (var q = 0; q < 2; q = q + 1) {
                let kend = start[runs[q].y];
                for (var k = start[runs[q].x]; k < kend; k = k + 1u) {
                    let b = sorted[k];
                    vg_pair(o, b, pv[b], vec4<f32>(0.0), vec2<f32>(0.0), false, &acc);
                }
            }
        }
    }
    vg_finish(o, ra4.x, acc);
}
