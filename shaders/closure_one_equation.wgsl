// The `one-equation` closure: (nu_iso, nu_anti, k, eps) of each fluid particle from its k (eps
// algebraic). Its eddy viscosity needs no velocity gradient, so the production P =
// production_of(nu, k, eps, S) comes from the forces loop of the step's first evaluation, which
// sums the gradient (common/forces_pair.wgsl, production_in_forces). Twin: src/cpu/closure.rs
// closure_one_equation (formulas: src/closure/).
#include "common/params.wgsl"
#include "common/closure.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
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
    let k = t.z;
    let nu = pow(cp.c_mu, 0.25) * sqrt(k) * cp.l_m;
    let eps = pow(cp.c_mu, 0.75) * k * sqrt(k) / cp.l_m;
    nu_k[a] = vec4<f32>(nu, 0.0, t.z, max(eps, EPS_FLOOR));
}

#include "common/per_particle.wgsl"
