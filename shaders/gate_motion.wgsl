// Moving walls follow their prescribed motion at t_eval: pos = pos0 + d(t), vel = v(t). Run at
// the start; within a step the integrators move the walls (common/move_wall.wgsl).
// Twin: src/cpu/gate_motion.rs
#include "common/params.wgsl"
#include "common/state.wgsl"

@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;

#include "common/move_wall.wgsl"

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    move_wall(i, rpm[i].w, st.t_eval);
}

#include "common/per_particle.wgsl"
