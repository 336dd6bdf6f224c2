//! `k-epsilon` (docs/physics.md 4d, Launder & Spalding 1972): nu_T = C_mu k^2 / eps, k and eps
//! transported.

use super::{production, ClosureOut, Invariants, Production};

pub fn k_epsilon(inv: Invariants, k: f32, eps: f32, c_mu: f32, form: Production) -> ClosureOut {
    let nu = c_mu * k * k / eps;
    ClosureOut { nu_iso: nu, production: production(form, c_mu, nu, k, eps, inv.s), eps, ..Default::default() }
}
