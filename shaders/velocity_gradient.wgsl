// (G_a)_ij = du_i/dx_j = -(1/rho_a) sum_b m_b (u_a - u_b)_i (grad_a w_ab)_j over fluid and wall
// neighbours, walls with u_w; with the momentum wall function (k-models), walls with the
// fluid's extrapolated velocity 2 u_wall - u_w. For the closures whose eddy viscosity needs the
// gradient (mixing-length, nonlinear); one-equation and k-epsilon take it in the forces loop
// (common/forces_pair.wgsl). The loop body is common/velocity_gradient_pair.wgsl, shared with
// velocity_gradient_subgroup.wgsl. Twin: src/cpu/velocity_gradient.rs
#include "common/params.wgsl"
#include "common/particles_read.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"
#include "common/velocity_gradient_pair.wgsl"

// particle a's gradient (the entry point is common/walk_entry.wgsl)
fn walk_particle(a: u32) {
    let ra4 = rpm[a];
    if (kind_of(ra4.w) != FLUID) {
        grad[a] = vec4<f32>(0.0);
        return;
    }
    let o = vg_own(a, ra4.x);
    var acc = vg_acc();
    neighbour_walk(o, o.pa.xy, &acc);
    vg_finish(o, ra4.x, acc);
}

#include "common/walk_entry.wgsl"
