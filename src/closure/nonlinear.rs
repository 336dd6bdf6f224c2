//! `nonlinear` (docs/physics.md 4e; RECONSTRUCTED: the 2D Wallin & Johansson (2000) explicit
//! algebraic model with A2 = 0, in the paper's constants B0, B1, B3). With tau = k/eps,
//! P' = P/eps, D = B0 + P':
//!   C_mu = (B3/2) D / (D^2 + B1^2 tau^2 Omega^2),  C_SO = B1 C_mu / D,
//!   nu_T = C_mu (k^2/eps) I - 2 C_SO (k^3/eps^2) Omega   (the tensor multiplies S from the left),
//! and P' the positive root of P' = C_mu tau^2 S^2:
//!   P'^3 + 2 B0 P'^2 + (B0^2 + B1^2 tau^2 Omega^2 - B3 tau^2 S^2 / 2) P' - B3 B0 tau^2 S^2 / 2 = 0.

use super::{entry, ClosureKind, ClosureOut, Entry, Invariants};

pub const ENTRY: Entry = Entry {
    has_k: true,
    has_eps: true,
    needs_gradient: true,
    tensor: true,
    keys: &["b0", "b1", "b3"],
    c_mu_at_rest: |_, b0, _, b3| c_mu_at_rest(b0, b3),
    c_mu_in_shear: |_, b0, b1, b3| c_mu_equilibrium(b0, b1, b3),
    ..entry(ClosureKind::Nonlinear, "nonlinear", "CLOSURE_NONLINEAR", Some("closure_nonlinear"), eval)
};

fn eval(c: &super::Constants, inv: Invariants, k: f32, eps: f32) -> ClosureOut {
    nonlinear(inv, k, eps, c.nonlinear)
}


#[derive(Clone, Copy, Debug)]
pub struct Constants {
    pub b0: f32,
    pub b1: f32,
    pub b3: f32,
}

impl Default for Constants {
    /// B0 = A3/A4 = 0.8, B1 = 1/A4 = 4/9, B3 = A1/A4 = 8/15 (A1 = 1.2, A3 = 1.8, A4 = 2.25).
    fn default() -> Self {
        Constants { b0: 0.8, b1: 4.0 / 9.0, b3: 8.0 / 15.0 }
    }
}

/// The model's C_mu at rest (S, Omega -> 0, P' -> 0): B3 / (2 B0), 1/3 in the paper's constants.
/// It sets the initial eps from nu_T0 = C_mu k0^2/eps0 (docs/physics.md 4e).
pub fn c_mu_at_rest(b0: f64, b3: f64) -> f64 {
    0.5 * b3 / b0
}

/// The model's C_mu in equilibrium simple shear (P = eps, Omega = S): with D = B0 + 1 and
/// tau^2 S^2 = 1/C_mu, C_mu = ((B3/2) D - B1^2) / D^2, 0.0872 in the paper's constants. The
/// wall function's k = u*^2/sqrt(C_mu) takes it (a log layer is such a shear flow).
pub fn c_mu_equilibrium(b0: f64, b1: f64, b3: f64) -> f64 {
    let d = b0 + 1.0;
    (0.5 * b3 * d - b1 * b1) / (d * d)
}

/// The positive root P' of the cubic for x = tau^2 S^2 and y = tau^2 Omega^2: bracketing
/// by doubling, then Newton from the right, which converges monotonically there (the cubic is
/// convex and increasing right of its positive root).
pub fn production_ratio(c: Constants, x: f32, y: f32) -> f32 {
    let a2 = 2.0 * c.b0;
    let a1 = c.b0 * c.b0 + c.b1 * c.b1 * y - 0.5 * c.b3 * x;
    let a0 = -0.5 * c.b3 * c.b0 * x;
    if a0 >= 0.0 {
        return 0.0; // no shear: P' = 0
    }
    let f = |p: f32| ((p + a2) * p + a1) * p + a0;
    let df = |p: f32| (3.0 * p + 2.0 * a2) * p + a1;
    let mut p = 1.0f32;
    for _ in 0..64 {
        if f(p) >= 0.0 {
            break;
        }
        p *= 2.0;
    }
    for _ in 0..40 {
        let d = df(p);
        if d <= 0.0 {
            break;
        }
        let step = f(p) / d;
        p -= step;
        if step.abs() <= 1e-7 * p.abs() {
            break;
        }
    }
    p.max(0.0)
}

/// (C_mu, C_SO, P') for tau, S and Omega.
pub fn coefficients(c: Constants, tau: f32, s: f32, omega: f32) -> (f32, f32, f32) {
    let x = tau * tau * s * s;
    let y = tau * tau * omega * omega;
    let pp = production_ratio(c, x, y);
    let d = c.b0 + pp;
    let c_mu = 0.5 * c.b3 * d / (d * d + c.b1 * c.b1 * y);
    (c_mu, c.b1 * c_mu / d, pp)
}

pub fn nonlinear(inv: Invariants, k: f32, eps: f32, c: Constants) -> ClosureOut {
    let tau = k / eps;
    let (c_mu, c_so, pp) = coefficients(c, tau, inv.s, inv.omega);
    // nu_T = nu_iso I + nu_anti J, J = [[0, 1], [-1, 0]]; Omega = omega12 J
    ClosureOut {
        nu_iso: c_mu * k * tau,
        nu_anti: -2.0 * c_so * k * tau * tau * inv.omega12,
        production: pp * eps,
        eps,
        k: 0.0,
    }
}
