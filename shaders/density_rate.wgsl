// Continuity with optional density diffusion (fluid-fluid pairs):
// d rho_a/dt = sum_b m_b u_ab . grad_a w_ab + delta h c0 2 sum_b V_b (rho_a - rho_b [- hydro]) F_ab.
// The pair is common/density_pair.wgsl, shared with density_rate_subgroup.wgsl.
// Twin: src/cpu/density_rate.rs
#include "common/params.wgsl"
#include "common/particles_read.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/density_pair.wgsl"

// particle a's d rho/dt (the entry point is common/walk_entry.wgsl)
fn walk_particle(a: u32) {
    let ra4 = rpm[a];
    if (kind_of(ra4.w) != FLUID) {
        ad[a].z = 0.0;
        return;
    }
    let o = DrOwn(a, pv[a], ra4.x, uw[a].z, phase_of(ra4.w));
    var acc = vec2<f32>(0.0);
    neighbour_walk(o, o.pa.xy, &acc);
    ad[a].z = acc.x + prm.diff_coef * 2.0 * acc.y;
}

#include "common/walk_entry.wgsl"
