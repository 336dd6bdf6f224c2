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
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"
#include "common/dt_partial.wgsl"
#include "common/forces_pair.wgsl"

@group(0) @binding(0) var<uniform> prm_u: Params;
// prm and cp in invocation-private memory, copied at main's start (common/params.wgsl)
var<private> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
// uw[a]: (u_w, v_w, 0, 0) of a wall, (-, -, rho_h, -) of a fluid particle; uw[n + a]: the
// right side (p, rho, u_w, v_w) of a two-sided wall
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> ad: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;
@group(0) @binding(20) var<storage, read> nu_k: array<vec4<f32>>;
@group(0) @binding(22) var<uniform> cp_u: ClosureP;
var<private> cp: ClosureP;

// also the continuity equation in the same loop (see density_rate.wgsl for its terms)
override WITH_DENSITY: bool = false;
// also the diffusion of k and eps (k-models) into prod.yz:
// D_k = sum_b m_b (mu_k,a + mu_k,b)/(rho_a rho_b) (k_a - k_b) F_ab, mu_k = rho (nu0 + nu_T/sigma_k),
// D_eps likewise with sigma_eps, over fluid and wall neighbours (a wall's own rho)
override WITH_TURB_DIFFUSION: bool = false;
@group(0) @binding(21) var<storage, read_write> prod: array<vec4<f32>>;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    prm = prm_u;
    cp = cp_u;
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
    let none = FNb(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    let c = cell_of(prm, o.pa.xy);
    if (c != NONE) {
        let cxy = cell_xy(prm, c);
        for (var oy = -i32(prm.reach_y); oy <= i32(prm.reach_y); oy = oy + 1) {
            let runs = row_runs(prm, cxy, oy);
            for (var g = 0; g < 2; g = g + 1) {
                let kend = start[runs[g].y];
                for (var k = start[runs[g].x]; k < kend; k = k + 1u) {
                    let b = sorted[k];
                    forces_pair(o, b, pv[b], vec4<f32>(0.0), none, false, &acc);
                }
            }
        }
    }
    return forces_finish(o, acc);
}
