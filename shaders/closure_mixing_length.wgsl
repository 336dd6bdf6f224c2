// The `mixing-length` closure: (nu_iso, nu_anti, production, eps) of each fluid particle from its
// velocity gradient, k and eps. Twin: src/cpu/closure.rs closure_mixing_length (formulas: src/closure/).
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
    let o = vec4<f32>(nu, 0.0, nu * inv.x * inv.x, 0.0);
    nu_k[a] = vec4<f32>(o.x, o.y, t.z, t.w);
    prod[a].x = o.z;
}

#include "common/per_particle.wgsl"
