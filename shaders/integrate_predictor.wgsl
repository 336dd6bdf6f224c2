// Symplectic predictor: save state n, then half a step: x += dt/2 u, u += dt/2 a,
// rho += dt/2 drho; moving walls to t_eval, the step's middle (dt_final_half set it).
// Twin: src/cpu/integrate.rs integrate_predictor, then gate_motion at t_eval
#include "common/params.wgsl"
#include "common/state.wgsl"

@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(4) var<storage, read_write> rpm: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> ad: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read_write> sn: array<vec4<f32>>;

#include "common/move_wall.wgsl"

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    let r = rpm[i];
    if (kind_of(r.w) != FLUID) {
        move_wall(i, r.w, st.t_eval);
        return;
    }
    let h = 0.5 * st.dt;
    let p = pv[i];
    let a = ad[i];
    sn[i] = vec4<f32>(p.z, p.w, r.x, 0.0);
    pv[i] = vec4<f32>(p.x + h * p.z, p.y + h * p.w, p.z + h * a.x, p.w + h * a.y);
    let rho = r.x + h * a.z;
    // rho and p only (mass and flags stay)
    rpm[i].x = rho;
    rpm[i].y = eos_of(prm, r.w, rho);
}

#include "common/per_particle.wgsl"
