//! `k-epsilon` (docs/physics.md 4d, Launder & Spalding 1972): nu_T = C_mu k^2 / eps, k and eps
//! transported.

use super::{entry, production, ClosureKind, ClosureOut, Constants, Entry, Invariants, Production};

pub const ENTRY: Entry = Entry {
    has_k: true,
    has_eps: true,
    production_in_forces: true,
    needs_gradient: true,
    ..entry(ClosureKind::KEpsilon, "k-epsilon", "CLOSURE_K_EPSILON", Some("closure_k_epsilon"), eval)
};

fn eval(c: &Constants, inv: Invariants, k: f32, eps: f32) -> ClosureOut {
    k_epsilon(inv, k, eps, c.c_mu, c.production)
}


pub fn k_epsilon(inv: Invariants, k: f32, eps: f32, c_mu: f32, form: Production) -> ClosureOut {
    let nu = c_mu * k * k / eps;
    ClosureOut { nu_iso: nu, production: production(form, c_mu, nu, k, eps, inv.s), eps, ..Default::default() }
}
