// The `sps` closure (Dalrymple and Rogers 2006): Smagorinsky's nu_T = (C_s dr)^2 S (cp.l_m holds
// C_s dr) and the isotropic SPS stress as k = C_I dr^2 S^2 (cp.c_i_dr2), which the forces loop
// adds as (2/3) rho k. Twin: src/cpu/closure.rs closure_sps (formulas: src/closure/sps.rs).
#include "common/params.wgsl"
#include "common/closure.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(19) var<storage, read> grad: array<vec4<f32>>;
@group(0) @binding(20) var<storage, read_write> nu_k: array<vec4<f32>>;
@group(0) @binding(21) var<storage, read_write> prod: array<vec4<f32>>;
@group(0) @binding(22) var<uniform> cp: ClosureP;
// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(a: u32) {
    if (kind_of(rpm[a].w) != FLUID) {
        // no production off the fluid (walls, particles out of the domain)
        prod[a].x = 0.0;
        return;
    }
    let t = nu_k[a];
    let inv = invariants(grad[a]);
    let nu = cp.l_m * cp.l_m * inv.x;
    let k = cp.c_i_dr2 * inv.x * inv.x;
    nu_k[a] = vec4<f32>(nu, 0.0, k, t.w);
    prod[a].x = nu * inv.x * inv.x;
}

#include "common/per_particle.wgsl"
