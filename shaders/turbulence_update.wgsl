// Positivity-preserving update of k (and eps for the two-equation models) over dt:
// k' = (k + dt (P + D_k)) / (1 + dt eps/k), eps' = (eps + dt (D_eps + C1 eps P/k)) / (1 + dt C2 eps/k);
// a first-layer particle (prod.w = 1) takes the wall function's k and eps in prod.yz instead
// (common/forces_pair.wgsl). C1 is the closure's own where it varies (closure_c_eps1, from the
// velocity gradient's S: RNG k-epsilon), else cp.c_eps1.
// Twin: src/cpu/turbulence_update.rs turbulence_update
#include "common/params.wgsl"
#include "common/state.wgsl"
#include "common/closure.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
// the velocity gradient, read where the closure's C_eps1 varies
@group(0) @binding(19) var<storage, read> grad: array<vec4<f32>>;
@group(0) @binding(20) var<storage, read_write> nu_k: array<vec4<f32>>;
@group(0) @binding(21) var<storage, read> prod: array<vec4<f32>>;
@group(0) @binding(22) var<uniform> cp: ClosureP;

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(a: u32) {
    if (kind_of(rpm[a].w) != FLUID) {
        return;
    }
    let dt = st.dt;
    let t = nu_k[a];
    let pr = prod[a];
    let k = t.z;
    let eps = t.w;
    if (pr.w == 1.0) {
        // a first-layer particle: the wall function's k and eps (forces loop)
        nu_k[a] = vec4<f32>(t.x, t.y, pr.y, pr.z);
        return;
    }
    let k_new = max((k + dt * (pr.x + pr.y)) / (1.0 + dt * eps / k), K_FLOOR);
    var eps_new = eps;
    if (closure_has_eps()) {
        var c1 = cp.c_eps1;
        if (closure_eps_source()) {
            c1 = closure_c_eps1(cp.c_eps1, invariants(grad[a]).x, k, eps);
        }
        eps_new = max((eps + dt * (pr.z + c1 * eps * pr.x / k)) / (1.0 + dt * cp.c_eps2 * eps / k), EPS_FLOOR);
    }
    nu_k[a] = vec4<f32>(t.x, t.y, k_new, eps_new);
}

#include "common/per_particle.wgsl"
