//! Turbulence closures (docs/physics.md section 4): one module per published model, one contract.
//!
//! Contract: from the velocity gradient G (G_ij = du_i/dx_j), k and eps of a particle, a closure
//! gives the eddy viscosity as nu_T = nu_iso I + nu_anti J (J = [[0, 1], [-1, 0]]; only the
//! non-linear model has nu_anti), the production P, and for the k-models the sink of k and the
//! source terms of eps. A sixth closure is one more module (and its shader) behind this contract.

pub mod constant;
pub mod k_epsilon;
pub mod mixing_length;
pub mod nonlinear;
pub mod one_equation;

/// Velocity-gradient invariants: S = sqrt(2 S:S), Omega = sqrt(2 Omega:Omega), and the
/// antisymmetric component omega12 = (G12 - G21)/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Invariants {
    pub s: f32,
    pub omega: f32,
    pub omega12: f32,
}

/// G = [[G11, G12], [G21, G22]] as [G11, G12, G21, G22].
pub fn invariants(g: [f32; 4]) -> Invariants {
    let s11 = g[0];
    let s22 = g[3];
    let s12 = 0.5 * (g[1] + g[2]);
    let w12 = 0.5 * (g[1] - g[2]);
    let ss = s11 * s11 + s22 * s22 + 2.0 * s12 * s12;
    Invariants { s: (2.0 * ss).sqrt(), omega: (2.0 * 2.0 * w12 * w12).sqrt(), omega12: w12 }
}

/// What a closure returns for one particle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClosureOut {
    /// Isotropic eddy viscosity (m^2/s).
    pub nu_iso: f32,
    /// Antisymmetric part of the tensor eddy viscosity (non-linear model), m^2/s.
    pub nu_anti: f32,
    /// Production of k (m^2/s^3).
    pub production: f32,
    /// Dissipation eps (m^2/s^3): transported (k-epsilon, non-linear) or algebraic (one-equation).
    pub eps: f32,
}

/// Production forms of docs/physics.md 4c (SPARTACUS KPROD).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Production {
    /// P = nu_T S^2 (KPROD 1).
    Plain,
    /// P = min(sqrt(C_mu), C_mu k S / eps) k S (KPROD 2, the default).
    Limited,
}

/// Production of k.
pub fn production(form: Production, c_mu: f32, nu_t: f32, k: f32, eps: f32, s: f32) -> f32 {
    match form {
        Production::Plain => nu_t * s * s,
        Production::Limited => c_mu.sqrt().min(c_mu * k * s / eps.max(1e-30)) * k * s,
    }
}

/// Floors of k and eps (docs/physics.md 4f).
pub const K_FLOOR: f32 = 1e-10;
pub const EPS_FLOOR: f32 = 1e-10;

/// Positivity-preserving update of k (semi-implicit sink, docs/physics.md 4f):
/// k' = (k + dt (P + D_k)) / (1 + dt eps / k), floored.
pub fn update_k(k: f32, eps: f32, p: f32, d_k: f32, dt: f32) -> f32 {
    ((k + dt * (p + d_k)) / (1.0 + dt * eps / k)).max(K_FLOOR)
}

/// Positivity-preserving update of eps:
/// eps' = (eps + dt (D_eps + C1 eps P / k)) / (1 + dt C2 eps / k), floored.
pub fn update_eps(k: f32, eps: f32, p: f32, d_eps: f32, dt: f32, c1: f32, c2: f32) -> f32 {
    ((eps + dt * (d_eps + c1 * eps * p / k)) / (1.0 + dt * c2 * eps / k)).max(EPS_FLOOR)
}
