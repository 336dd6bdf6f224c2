// The `rng-k-epsilon` closure (Yakhot et al. 1992): (nu_iso, nu_anti, k, eps) and the production
// of each fluid particle from its velocity gradient, k and eps: nu_T = C_mu k^2 / eps and
// P = production_of(nu_T, k, eps, S). Its eps equation's C_eps1* (from the same S) is taken in
// turbulence_update (closure_c_eps1, generated from src/closure/rng_k_epsilon.rs).
// Twin: src/cpu/closure.rs closure (formulas: src/closure/rng_k_epsilon.rs).
#include "common/closure_pass.wgsl"

@group(0) @binding(19) var<storage, read> grad: array<vec4<f32>>;

fn model(a: u32, t: vec4<f32>) -> Model {
    let s = invariants(grad[a]).x;
    let k = t.z;
    let eps = t.w;
    let nu = cp.c_mu * k * k / eps;
    return Model(vec4<f32>(nu, 0.0, k, max(eps, EPS_FLOOR)), production_of(cp, nu, k, eps, s), true);
}
