// Symplectic Euler, second half: x += dt u, rho += dt drho, p = EOS(rho); moving walls to
// t_eval, the step's end (dt_final_advance set it).
// Twin: src/cpu/integrate.rs integrate_euler_position, then gate_motion at t_eval
#include "common/params.wgsl"
#include "common/state.wgsl"

@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(4) var<storage, read_write> rpm: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> ad: array<vec4<f32>>;

#include "common/move_wall.wgsl"

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    // the flags, then rho: the components of rpm the pass reads
    let f = rpm[i].w;
    if (kind_of(f) != FLUID) {
        move_wall(i, f, st.t_eval);
        return;
    }
    let dt = st.dt;
    let p = pv[i];
    // the components that change only: a CPU adapter stores each component of each lane on its own
    pv[i].x = p.x + dt * p.z;
    pv[i].y = p.y + dt * p.w;
    let rho = rpm[i].x + dt * ad[i].z;
    rpm[i].x = rho;
    rpm[i].y = eos_of(prm, f, rho);
}

#include "common/per_particle.wgsl"
