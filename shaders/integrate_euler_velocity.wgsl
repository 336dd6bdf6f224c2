// Symplectic Euler, first half: u += dt a. Twin: src/cpu/integrate.rs integrate_euler_velocity
#include "common/params.wgsl"
#include "common/state.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(3) var<storage, read_write> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> ad: array<vec4<f32>>;

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    if (kind_of(rpm[i].w) != FLUID) {
        return;
    }
    let dt = st.dt;
    let u = pv[i].zw;
    let a = ad[i].xy;
    // the components that change only: a CPU adapter stores each component of each lane on its own
    pv[i].z = u.x + dt * a.x;
    pv[i].w = u.y + dt * a.y;
}

#include "common/per_particle.wgsl"
