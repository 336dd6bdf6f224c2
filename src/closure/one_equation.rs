//! `one-equation` k-L model (docs/physics.md 4c, eqs. 6-9): nu_T = C_mu^(1/4) sqrt(k) L_m,
//! eps = C_mu^(3/4) k^(3/2) / L_m, k transported.

use super::{entry, production, ClosureKind, ClosureOut, Constants, Damping, Entry, Invariants, Length, Production};

pub const ENTRY: Entry = Entry {
    has_k: true,
    production_in_forces: true,
    needs_gradient: true,
    eps_of_length: true,
    length: Length::Mixing,
    damping: Damping::Length,
    ..entry(ClosureKind::OneEquation, "one-equation", "CLOSURE_ONE_EQUATION", Some("closure_one_equation"), eval)
};

fn eval(c: &Constants, inv: Invariants, k: f32, _: f32) -> ClosureOut {
    one_equation(inv, k, c.l_m, c.c_mu, c.production)
}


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
