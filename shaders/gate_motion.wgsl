// Moving walls follow their prescribed motion at t_eval: pos = pos0 + d(t), vel = v(t). Run at
// the start; within a step the integrators move the walls (common/move_wall.wgsl).
// Twin: src/cpu/gate_motion.rs
#include "common/params.wgsl"
#include "common/state.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(2) var<storage, read> motions: array<Motion>;
@group(0) @binding(3) var<storage, read_write> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> p0: array<vec4<f32>>;

#include "common/move_wall.wgsl"

// one particle (PER_INVOCATION of them per invocation: common/params.wgsl particle_index)
fn one_particle(i: u32) {
    move_wall(i, rpm[i].w, st.t_eval);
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
