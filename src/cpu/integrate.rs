//! Twin of shaders/integrate_*.wgsl: the two time integrators of docs/physics.md section 2.1, with
//! the equation of state applied to the new densities. Fluid particles only: the shaders also
//! move the walls (gate_motion's twin, src/cpu/gate_motion.rs, after these).

use crate::geometry::{Particles, FLUID};
use crate::layout::SimParams;

/// Symplectic Euler, first half: u^{n+1} = u^n + dt a^n.
pub fn integrate_euler_velocity(dt: f32, kind: &[u32], acc: &[[f32; 2]], vel: &mut [[f32; 2]]) {
    for i in 0..vel.len() {
        if kind[i] == FLUID {
            vel[i][0] += dt * acc[i][0];
            vel[i][1] += dt * acc[i][1];
        }
    }
}

/// Symplectic Euler, second half: x^{n+1} = x^n + dt u^{n+1}, rho^{n+1} = rho^n + dt drho.
pub fn integrate_euler_position(prm: &SimParams, dt: f32, drho: &[f32], ps: &mut Particles) {
    let Particles { kind, vel, pos, rho, p, .. } = ps;
    for i in 0..pos.len() {
        if kind[i] == FLUID {
            pos[i][0] += dt * vel[i][0];
            pos[i][1] += dt * vel[i][1];
            rho[i] += dt * drho[i];
            p[i] = prm.eos(rho[i]);
        }
    }
}

/// Symplectic predictor (half step) from state n saved in (pos_n, vel_n, rho_n).
pub fn integrate_predictor(prm: &SimParams, dt: f32, acc: &[[f32; 2]], drho: &[f32], ps: &mut Particles) {
    let Particles { kind, pos, vel, rho, p, .. } = ps;
    let h = 0.5 * dt;
    for i in 0..pos.len() {
        if kind[i] == FLUID {
            pos[i][0] += h * vel[i][0];
            pos[i][1] += h * vel[i][1];
            vel[i][0] += h * acc[i][0];
            vel[i][1] += h * acc[i][1];
            rho[i] += h * drho[i];
            p[i] = prm.eos(rho[i]);
        }
    }
}

/// Symplectic corrector with the mid-step rates: u^{n+1} = u^n + dt a^{n+1/2},
/// x^{n+1} = x^{n+1/2} + dt/2 u^{n+1}, rho^{n+1} = rho^n (2 - e)/(2 + e),
/// e = -dt drho^{n+1/2}/rho^{n+1/2}.
pub fn integrate_corrector(
    prm: &SimParams,
    dt: f32,
    acc: &[[f32; 2]],
    drho: &[f32],
    (vel_n, rho_n): (&[[f32; 2]], &[f32]),
    ps: &mut Particles,
) {
    let Particles { kind, pos, vel, rho, p, .. } = ps;
    for i in 0..pos.len() {
        if kind[i] == FLUID {
            let u = [vel_n[i][0] + dt * acc[i][0], vel_n[i][1] + dt * acc[i][1]];
            pos[i][0] += 0.5 * dt * u[0];
            pos[i][1] += 0.5 * dt * u[1];
            vel[i] = u;
            let e = -dt * drho[i] / rho[i];
            rho[i] = rho_n[i] * (2.0 - e) / (2.0 + e);
            p[i] = prm.eos(rho[i]);
        }
    }
}
