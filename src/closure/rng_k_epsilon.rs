//! `rng-k-epsilon` (docs/physics.md 4h): the renormalisation-group k-epsilon model of Yakhot,
//! Orszag, Thangam, Gatski & Speziale (1992, Phys. Fluids A 4, 1510-1520), as widely used
//! hydraulic CFD codes ship it. nu_T = C_mu k^2 / eps with k and eps transported as in
//! `k-epsilon`, the constants C_mu = 0.0845, sigma_k = sigma_eps = 0.7194, C_eps2 = 1.68, and
//! the eps equation's production coefficient
//!   C_eps1* = C_eps1 - eta (1 - eta/eta0) / (1 + beta eta^3),   eta = S k / eps,
//! with C_eps1 = 1.42, eta0 = 4.38, beta = 0.012: the strain-dependent term (their R term
//! written on the production) that lowers eps's growth where the flow is strained fast
//! (eta < eta0) and raises it beyond.
//!
//! Departures: S is sqrt(2 S:S) of the whole strain (remous's, [`super::invariants`]; codes on
//! incompressible solvers take the deviatoric part, the same where div u = 0); C_eps1* multiplies
//! remous's production P, limited by default (`production = "limited"`), where the paper's
//! R = C_mu eta^3 (1 - eta/eta0)/(1 + beta eta^3) eps^2/k equals the form above for P = nu_T S^2
//! (`production = "plain"`); eta is clipped to 1e6 (where the term is below 2e-5) so that
//! eta^3 stays finite in f32. Its eddy viscosity reads the velocity-gradient pass (the
//! production and eta from the same S), not the forces loop's sum.

use super::{entry, production, ClosureKind, ClosureOut, Constants, Defaults, Entry, EpsSource, Invariants};

/// eta0 and beta of C_eps1* (Yakhot et al. 1992).
pub const ETA0: f32 = 4.38;
pub const BETA: f32 = 0.012;
/// The largest eta taken (module docs).
pub const ETA_MAX: f32 = 1e6;

pub const ENTRY: Entry = Entry {
    has_k: true,
    has_eps: true,
    needs_gradient: true,
    defaults: Defaults { c_mu: 0.0845, sigma_k: 0.7194, sigma_eps: 0.7194, c_eps1: 1.42, c_eps2: 1.68 },
    eps_source: Some(EpsSource { cpu: c_eps1, wgsl: C_EPS1_WGSL }),
    ..entry(ClosureKind::RngKEpsilon, "rng-k-epsilon", "CLOSURE_RNG_K_EPSILON", Some("closure_rng_k_epsilon"), eval)
};

fn eval(c: &Constants, inv: Invariants, k: f32, eps: f32) -> ClosureOut {
    let nu = c.c_mu * k * k / eps;
    ClosureOut { nu_iso: nu, production: production(c.production, c.c_mu, nu, k, eps, inv.s), eps, ..Default::default() }
}

/// C_eps1* from C_eps1 = `c1`, S, k and eps. Twin of its WGSL, `C_EPS1_WGSL`.
pub fn c_eps1(c1: f32, s: f32, k: f32, eps: f32) -> f32 {
    let eta = (s * k / eps).min(ETA_MAX);
    c1 - eta * (1.0 - eta / ETA0) / (1.0 + BETA * eta * eta * eta)
}

/// The WGSL of [`c_eps1`], the body of the generated `closure_c_eps1(c1, s, k, eps)`.
const C_EPS1_WGSL: &str = "        let eta = min(s * k / eps, 1e6);
        return c1 - eta * (1.0 - eta / 4.38) / (1.0 + 0.012 * eta * eta * eta);";
