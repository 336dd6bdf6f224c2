//! The log-law wall function of PHYSICS.md 4.1 for the k-models, taken inside the
//! velocity_gradient pass (its loop over neighbours meets the wall particles it needs; twin of
//! the part of shaders/velocity_gradient.wgsl under `slip`). For a fluid particle in the first layer, y < dr, with y its distance to the wall
//! surface (the nearest dummy particle's distance less dr/2, at least 0.1 dr), n the wall normal
//! (-sum_w grad_a w_aw, normalised) and u_t the speed of u_a - u_wall along the wall:
//!   smooth: u_t/u* = ln(y u*/nu0)/kappa + 5.2, solved by Newton; below y+ = 11.06, the viscous
//!           sublayer u* = sqrt(nu0 u_t / y);
//!   rough:  u* = kappa u_t / (ln(y/k_s) + 8.5 kappa);
//! then k = u*^2/sqrt(C_mu) and, for the two-equation models, eps = u*^3/(kappa y), both
//! floored. It runs before the closure, so the eddy viscosity sees the imposed values.
//! The momentum side of the wall function is in the forces pass (src/cpu/forces.rs): the same
//! particles feel the wall stress rho u*^2 instead of the no-slip viscous wall terms.

use crate::cpu::closure::ClosureParams;
use crate::params::SimParams;

pub const KAPPA: f32 = 0.41;

/// Friction velocity from the tangential speed at distance y (smooth wall).
pub fn friction_velocity_smooth(u_t: f32, y: f32, nu: f32) -> f32 {
    let lam = (nu * u_t / y).sqrt();
    if y * lam / nu < 11.06 {
        return lam;
    }
    // g(u) = u (ln(y u/nu)/kappa + 5.2) - u_t, increasing for y u/nu > 1: Newton from the
    // sublayer value (which lies left of the root for y+ >= 11.06)
    let mut u = lam;
    for _ in 0..30 {
        let l = (y * u / nu).ln() / KAPPA + 5.2;
        let g = u * l - u_t;
        let dg = l + 1.0 / KAPPA;
        let step = g / dg;
        u -= step;
        if step.abs() <= 1e-7 * u {
            break;
        }
    }
    u
}

/// The part of a velocity along the wall, n the unit wall normal.
pub fn along_wall(u: [f32; 2], n: [f32; 2]) -> [f32; 2] {
    let un = u[0] * n[0] + u[1] * n[1];
    [u[0] - un * n[0], u[1] - un * n[1]]
}

/// Friction velocity by the chosen law: code 0 smooth, 1 rough (k_s), 2 none (0).
pub fn friction_velocity(code: u32, k_s: f32, u_t: f32, y: f32, nu: f32) -> f32 {
    match code {
        0 => friction_velocity_smooth(u_t, y, nu),
        1 => {
            let den = (y / k_s).ln() + 8.5 * KAPPA;
            if den > 0.0 {
                KAPPA * u_t / den
            } else {
                0.0
            }
        }
        _ => 0.0,
    }
}

/// The wall function for one fluid particle from the wall neighbours its velocity-gradient
/// loop met (src/cpu/velocity_gradient.rs): `r2min` the squared distance to the nearest dummy
/// particle, `wall_u` that particle's velocity, `n` = -sum_w grad_a w_aw (unnormalised), `law`
/// the run's `cp.wall_law()` (code, k_s), taken once per pass. Sets k (and eps for the
/// two-equation models) of `t` for a particle in the first layer.
#[allow(clippy::too_many_arguments)]
pub fn wall_function(
    prm: &SimParams,
    cp: &ClosureParams,
    (code, k_s): (u32, f32),
    u_a: [f32; 2],
    r2min: f32,
    wall_u: [f32; 2],
    n: [f32; 2],
    t: &mut [f32; 4],
) {
    if r2min == f32::MAX {
        return;
    }
    let y = (r2min.sqrt() - 0.5 * prm.dr).max(0.1 * prm.dr);
    let nn = (n[0] * n[0] + n[1] * n[1]).sqrt();
    if y >= prm.dr || nn <= 0.0 {
        return;
    }
    let [tx, ty] = along_wall([u_a[0] - wall_u[0], u_a[1] - wall_u[1]], [n[0] / nn, n[1] / nn]);
    let u_t = (tx * tx + ty * ty).sqrt();
    let u_star = friction_velocity(code, k_s, u_t, y, prm.nu0);
    t[2] = (u_star * u_star / cp.c_mu.sqrt()).max(crate::closure::K_FLOOR);
    if cp.kind.has_eps() {
        t[3] = (u_star * u_star * u_star / (KAPPA * y)).max(crate::closure::EPS_FLOOR);
    }
}
