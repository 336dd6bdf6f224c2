// Symplectic corrector with the mid-step rates: u = u_n + dt a, x += dt/2 u,
// rho = rho_n (2 - e)/(2 + e), e = -dt drho/rho; moving walls to the step's end, t + dt as
// time_advance (which follows) sums it.
// Twin: src/cpu/integrate.rs integrate_corrector, then gate_motion at time_advance's t_eval
#include "common/params.wgsl"
#include "common/state.wgsl"

@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(4) var<storage, read_write> rpm: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> ad: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read> sn: array<vec4<f32>>;

#include "common/move_wall.wgsl"

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    let r = rpm[i];
    if (kind_of(r.w) != FLUID) {
        let t = time_after(st.t_hi, st.t_lo, st.dt);
        let te = t.x + t.y;
        move_wall(i, r.w, te);
        return;
    }
    let dt = st.dt;
    let n = sn[i];
    let a = ad[i];
    let u = vec2<f32>(n.x + dt * a.x, n.y + dt * a.y);
    let p = pv[i];
    pv[i] = vec4<f32>(p.x + 0.5 * dt * u.x, p.y + 0.5 * dt * u.y, u.x, u.y);
    let e = -dt * a.z / r.x;
    let rho = n.z * (2.0 - e) / (2.0 + e);
    // rho and p only (mass and flags stay)
    rpm[i].x = rho;
    rpm[i].y = eos_of(prm, r.w, rho);
}

#include "common/per_particle.wgsl"
