// The `constant` closure: (nu_iso, nu_anti, production, eps) of each fluid particle from its
// velocity gradient, k and eps. Twin: src/cpu/closure.rs closure_constant (formulas: src/closure/).
#include "common/closure_pass.wgsl"

fn model(a: u32, t: vec4<f32>) -> Model {
    return Model(vec4<f32>(cp.nu_t, 0.0, t.z, t.w), 0.0, true);
}
