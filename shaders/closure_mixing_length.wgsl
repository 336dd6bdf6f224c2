// The `mixing-length` closure: (nu_iso, nu_anti, production, eps) of each fluid particle from its
// velocity gradient, k and eps. Twin: src/cpu/closure.rs closure_mixing_length (formulas: src/closure/).
#include "common/closure_pass.wgsl"

@group(0) @binding(19) var<storage, read> grad: array<vec4<f32>>;

fn model(a: u32, t: vec4<f32>) -> Model {
    let inv = invariants(grad[a]);
    let nu = cp.l_m * cp.l_m * inv.x;
    return Model(vec4<f32>(nu, 0.0, t.z, t.w), nu * inv.x * inv.x, true);
}
