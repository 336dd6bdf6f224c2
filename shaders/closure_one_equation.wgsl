// The `one-equation` closure: (nu_iso, nu_anti, k, eps) of each fluid particle from its k (eps
// algebraic). Its eddy viscosity needs no velocity gradient, so the production P =
// production_of(nu, k, eps, S) comes from the forces loop of the step's first evaluation, which
// sums the gradient (common/forces_pair.wgsl, production_in_forces). Twin: src/cpu/closure.rs
// closure_one_equation (formulas: src/closure/).
#include "common/closure_pass.wgsl"

fn model(a: u32, t: vec4<f32>) -> Model {
    let k = t.z;
    let nu = pow(cp.c_mu, 0.25) * sqrt(k) * cp.l_m;
    let eps = pow(cp.c_mu, 0.75) * k * sqrt(k) / cp.l_m;
    return Model(vec4<f32>(nu, 0.0, t.z, max(eps, EPS_FLOOR)), 0.0, false);
}
