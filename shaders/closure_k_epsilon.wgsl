// The `k-epsilon` closure: (nu_iso, nu_anti, k, eps) of each fluid particle from its k and eps.
// Its eddy viscosity needs no velocity gradient, so the production P = production_of(nu, k,
// eps, S) comes from the forces loop of the step's first evaluation, which sums the gradient
// (common/forces_pair.wgsl, production_in_forces). Twin: src/cpu/closure.rs closure_k_epsilon
// (formulas: src/closure/).
#include "common/closure_pass.wgsl"

fn model(a: u32, t: vec4<f32>) -> Model {
    let k = t.z;
    let eps = t.w;
    let nu = cp.c_mu * k * k / eps;
    return Model(vec4<f32>(nu, 0.0, t.z, max(eps, EPS_FLOOR)), 0.0, false);
}
