// The `nonlinear` closure: (nu_iso, nu_anti, production, eps) of each fluid particle from its
// velocity gradient, k and eps. Twin: src/cpu/closure.rs closure_nonlinear (formulas: src/closure/).
#include "common/closure_pass.wgsl"

@group(0) @binding(19) var<storage, read> grad: array<vec4<f32>>;

// The positive root of P'^3 + 2 B0 P'^2 + (B0^2 + B1^2 y - B3 x/2) P' - B3 B0 x/2 = 0
// (x = tau^2 S^2, y = tau^2 Omega^2): doubling, then Newton from the right.
// Twin: closure::nonlinear::production_ratio.
fn production_ratio(x: f32, y: f32) -> f32 {
    let a2 = 2.0 * cp.b0;
    let a1 = cp.b0 * cp.b0 + cp.b1 * cp.b1 * y - 0.5 * cp.b3 * x;
    let a0 = -0.5 * cp.b3 * cp.b0 * x;
    if (a0 >= 0.0) {
        return 0.0;
    }
    var p = 1.0;
    for (var i = 0; i < 64; i = i + 1) {
        if (((p + a2) * p + a1) * p + a0 >= 0.0) {
            break;
        }
        p = p * 2.0;
    }
    for (var i = 0; i < 40; i = i + 1) {
        let d = (3.0 * p + 2.0 * a2) * p + a1;
        if (d <= 0.0) {
            break;
        }
        let step = (((p + a2) * p + a1) * p + a0) / d;
        p = p - step;
        if (abs(step) <= 1e-7 * abs(p)) {
            break;
        }
    }
    return max(p, 0.0);
}
fn model(a: u32, t: vec4<f32>) -> Model {
    let inv = invariants(grad[a]);
    let k = t.z;
    let eps = t.w;
    let tau = k / eps;
    let x = tau * tau * inv.x * inv.x;
    let y = tau * tau * inv.y * inv.y;
    let pp = production_ratio(x, y);
    let dd = cp.b0 + pp;
    let c_mu = 0.5 * cp.b3 * dd / (dd * dd + cp.b1 * cp.b1 * y);
    let c_so = cp.b1 * c_mu / dd;
    let nu = vec2<f32>(c_mu * k * tau, -2.0 * c_so * k * tau * tau * inv.z);
    return Model(vec4<f32>(nu.x, nu.y, t.z, max(eps, EPS_FLOOR)), pp * eps, true);
}
