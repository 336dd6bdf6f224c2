//! `one-equation` k-L model (docs/physics.md 4c, eqs. 6-9): nu_T = C_mu^(1/4) sqrt(k) L_m,
//! eps = C_mu^(3/4) k^(3/2) / L_m, k transported.

use super::{production, ClosureOut, Invariants, Production};

pub fn one_equation(inv: Invariants, k: f32, l_m: f32, c_mu: f32, form: Production) -> ClosureOut {
    let nu = c_mu.powf(0.25) * k.sqrt() * l_m;
    let eps = c_mu.powf(0.75) * k * k.sqrt() / l_m;
    ClosureOut { nu_iso: nu, production: production(form, c_mu, nu, k, eps, inv.s), eps, ..Default::default() }
}

/// The equilibrium of uniform shear S without diffusion (P = eps), for both production forms:
/// k = L_m^2 S^2 / sqrt(C_mu).
pub fn equilibrium_k(s: f32, l_m: f32, c_mu: f32) -> f32 {
    l_m * l_m * s * s / c_mu.sqrt()
}
