// The `sps` closure (Dalrymple and Rogers 2006): Smagorinsky's nu_T = (C_s dr)^2 S (cp.l_m holds
// C_s dr) and the isotropic SPS stress as k = C_I dr^2 S^2 (cp.c_i_dr2), which the forces loop
// adds as (2/3) rho k. Twin: src/cpu/closure.rs closure_sps (formulas: src/closure/sps.rs).
#include "common/closure_pass.wgsl"

@group(0) @binding(19) var<storage, read> grad: array<vec4<f32>>;

fn model(a: u32, t: vec4<f32>) -> Model {
    let inv = invariants(grad[a]);
    let nu = cp.l_m * cp.l_m * inv.x;
    let k = cp.c_i_dr2 * inv.x * inv.x;
    return Model(vec4<f32>(nu, 0.0, k, t.w), nu * inv.x * inv.x, true);
}
