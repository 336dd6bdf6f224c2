// Symplectic Euler, first half: u += dt a. Twin: src/cpu/integrate.rs integrate_euler_velocity
#include "common/params.wgsl"
#include "common/state.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(3) var<storage, read_write> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> ad: array<vec4<f32>>;

// one particle (PER_INVOCATION of them per invocation: common/params.wgsl particle_index)
fn one_particle(i: u32) {
    if (kind_of(rpm[i].w) != FLUID) {
        return;
    }
    let dt = st.dt;
    let p = pv[i];
    let a = ad[i];
    pv[i] = vec4<f32>(p.x, p.y, p.z + dt * a.x, p.w + dt * a.y);
}

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    for (var q = 0u; q < PER_INVOCATION; q = q + 1u) {
        let i = particle_index(wg, nwg, lid, q);
        if (i >= prm.n_particles) {
            return;
        }
        one_particle(i);
    }
}
