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

// particle w: a wall's values, a fluid particle's hydrostatic density (the entry point is
// common/walk_entry.wgsl)
fn walk_particle(w: u32) {
    // the flags only (a wall's rho and p are this pass's to write, its mass is left)
    let fw = rpm[w].w;
    let pw4 = pv[w];
    if (kind_of(fw) != WALL) {
        fluid_rho_h(w, fw, pw4.y);
        return;
    }
    let split = two_sided_of(fw);
    var acc = WallAcc(sums_zero(), sums_zero());
    neighbour_walk(WallOwn(pw4.xy, split), pw4.xy, &acc);
    wall_write(w, fw, pw4, split, acc);
}

#include "common/walk_entry.wgsl"
