// Momentum: gravity, pressure and Morris viscous terms; with a closure the eddy viscosity
// (nu_iso I + nu_anti J, J = [[0, 1], [-1, 0]]), the (2/3) rho k term of the k-models, and the
// ratio |F_turbulent| / |F_pressure| in ad.w. A fluid particle right of a two-sided wall
// particle takes that particle's right-side (p, rho, u_w). With a wall law (k-models), wall
// pairs keep only the wall-normal part of their viscous terms; the log-law wall stress acts
// along the wall, spread by the gradient of the wall's volume fraction (see
// src/cpu/forces.rs for the exact form). With WITH_DENSITY (pipelines "forces_density*",
// for an integrator that takes both at the same state) the same neighbour loop also gives
// d rho/dt in ad.z, term for term as density_rate does; with WITH_TURB_DIFFUSION
// ("*_diffusion", k-models, once per step) the diffusion of k and eps in prod.yz.
// The loop body is common/forces_pair.wgsl, shared with forces_subgroup.wgsl.
// Each workgroup also writes the first stage of the time-step reduction (common/dt_partial.wgsl).
// Twin: src/cpu/forces.rs (its `Also` for the variants; density_rate.rs for the continuity terms;
// dt_reduce.rs dt_reduce for the partials)
#include "common/params.wgsl"
#include "common/particles_read.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"
#include "common/dt_partial.wgsl"
#include "common/forces_pair.wgsl"

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    walk_uniforms();
    let a = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (a < prm.n_particles) {
        dt_partial_add(forces_particle(a));
    }
    dt_partial_write(wg, nwg, lid);
}

// particle a's forces; returns its terms of the time step
fn forces_particle(a: u32) -> vec3<f32> {
    let ra4 = rpm[a];
    if (kind_of(ra4.w) != FLUID) {
        forces_not_fluid(a);
        return vec3<f32>(0.0);
    }
    let o = forces_own(a, ra4);
    var acc = forces_acc();
    neighbour_walk(o, o.pa.xy, &acc);
    return forces_finish(o, acc);
}
