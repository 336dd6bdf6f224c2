//! Turbulence closures (docs/physics.md section 4): one module per published model, one contract.
//!
//! Contract: from the velocity gradient G (G_ij = du_i/dx_j), k and eps of a particle, a closure
//! gives the eddy viscosity as nu_T = nu_iso I + nu_anti J (J = [[0, 1], [-1, 0]]; only the
//! non-linear model has nu_anti), the production P, and for the k-models the sink of k and the
//! source terms of eps. A closure is its module, its shader and its line in [`REGISTRY`].

use serde::{Deserialize, Serialize};

/// Turbulence closure selector (docs/physics.md section 4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ClosureKind {
    /// Molecular viscosity only.
    #[default]
    Laminar,
    /// Constant eddy viscosity `nu_t_m2_s`.
    Constant,
    /// nu_T = L_m^2 S.
    MixingLength,
    /// k-L model: k transported, eps = C_mu^(3/4) k^(3/2) / L_m.
    OneEquation,
    /// k and eps transported, nu_T = C_mu k^2 / eps.
    KEpsilon,
    /// Explicit algebraic (tensor) eddy viscosity on k and eps (Wallin & Johansson 2000, 2D).
    Nonlinear,
    /// Sub-particle scale (Dalrymple & Rogers 2006): nu_T = (C_s dr)^2 S, k = C_I dr^2 S^2.
    Sps,
}

impl ClosureKind {
    /// Every closure, in the registry's order (crate::closure::REGISTRY).
    pub const ALL: [ClosureKind; crate::closure::REGISTRY.len()] = {
        let mut a = [ClosureKind::Laminar; crate::closure::REGISTRY.len()];
        let mut i = 0;
        while i < a.len() {
            a[i] = crate::closure::REGISTRY[i].kind;
            i += 1;
        }
        a
    };

    pub fn name(self) -> &'static str {
        crate::closure::registry(self).name
    }

    /// Closures that transport k (and add the (2/3) rho k pressure).
    pub fn has_k(self) -> bool {
        crate::closure::registry(self).has_k
    }

    /// Closures whose k (transported, or the model's) adds the (2/3) rho k pressure.
    pub fn k_term(self) -> bool {
        let e = crate::closure::registry(self);
        e.has_k || e.k_algebraic
    }

    /// Closures that transport eps.
    pub fn has_eps(self) -> bool {
        crate::closure::registry(self).has_eps
    }

    /// Closures whose eddy viscosity needs no velocity-gradient pass (one-equation, k-epsilon):
    /// the step's first forces loop sums the gradient and gives the production
    /// (shaders/common/forces_pair.wgsl `closure_production_in_forces`, src/cpu/forces.rs).
    pub fn production_in_forces(self) -> bool {
        crate::closure::registry(self).production_in_forces
    }

    /// The code the shaders see (`CLOSURE`): the closure's index in the registry, named there
    /// by the generated WGSL constants (crate::closure::wgsl).
    pub fn code(self) -> u32 {
        crate::closure::REGISTRY.iter().position(|e| e.kind == self).expect("registered") as u32
    }
}

/// One closure, one entry: its name (case files, the command line, reports), the GPU pass of
/// its eddy viscosity, and the flags both solvers and the shaders branch on. `ClosureKind::ALL`,
/// `name()`, the flags, the code the shaders see (the entry's index) and the WGSL constants and
/// predicates ([`wgsl`]) all come from [`REGISTRY`].
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    pub kind: ClosureKind,
    pub name: &'static str,
    /// The WGSL constant of its code (`CLOSURE_K_EPSILON`).
    pub wgsl: &'static str,
    /// Its eddy-viscosity pass (`shaders/<pass>.wgsl`: the model function of one particle on
    /// the skeleton shaders/common/closure_pass.wgsl; its CPU twin in src/cpu/closure.rs);
    /// None for laminar.
    pub pass: Option<&'static str>,
    /// k transported (and the (2/3) rho k pressure).
    pub has_k: bool,
    /// eps transported.
    pub has_eps: bool,
    /// No velocity-gradient pass: the first forces loop of the step sums the gradient and gives
    /// the production (shaders/common/forces_pair.wgsl, src/cpu/forces.rs).
    pub production_in_forces: bool,
    /// Its eddy viscosity needs the velocity gradient.
    pub needs_gradient: bool,
    /// k given by the model from the gradient (not transported); with the transported k, the
    /// isotropic stress (2/3) rho k enters the forces.
    pub k_algebraic: bool,
}

const fn entry(kind: ClosureKind, name: &'static str, wgsl: &'static str, pass: Option<&'static str>) -> Entry {
    Entry {
        kind,
        name,
        wgsl,
        pass,
        has_k: false,
        has_eps: false,
        production_in_forces: false,
        needs_gradient: false,
        k_algebraic: false,
    }
}

pub const REGISTRY: [Entry; 7] = [
    entry(ClosureKind::Laminar, "laminar", "CLOSURE_LAMINAR", None),
    entry(ClosureKind::Constant, "constant", "CLOSURE_CONSTANT", Some("closure_constant")),
    Entry {
        needs_gradient: true,
        ..entry(ClosureKind::MixingLength, "mixing-length", "CLOSURE_MIXING_LENGTH", Some("closure_mixing_length"))
    },
    Entry {
        has_k: true,
        production_in_forces: true,
        needs_gradient: true,
        ..entry(ClosureKind::OneEquation, "one-equation", "CLOSURE_ONE_EQUATION", Some("closure_one_equation"))
    },
    Entry {
        has_k: true,
        has_eps: true,
        production_in_forces: true,
        needs_gradient: true,
        ..entry(ClosureKind::KEpsilon, "k-epsilon", "CLOSURE_K_EPSILON", Some("closure_k_epsilon"))
    },
    Entry {
        has_k: true,
        has_eps: true,
        needs_gradient: true,
        ..entry(ClosureKind::Nonlinear, "nonlinear", "CLOSURE_NONLINEAR", Some("closure_nonlinear"))
    },
    Entry {
        needs_gradient: true,
        k_algebraic: true,
        ..entry(ClosureKind::Sps, "sps", "CLOSURE_SPS", Some("closure_sps"))
    },
];

/// The registry's entry of a closure.
pub fn registry(kind: ClosureKind) -> &'static Entry {
    REGISTRY.iter().find(|e| e.kind == kind).expect("every ClosureKind is registered")
}

/// The closure codes and predicates the shaders branch on, generated from [`REGISTRY`]
/// (the include `generated/closure.wgsl`, at the end of shaders/common/params.wgsl).
pub fn wgsl() -> String {
    let mut s = String::from("// generated from src/closure/mod.rs REGISTRY: the closure codes and flags\n");
    for (i, e) in REGISTRY.iter().enumerate() {
        s.push_str(&format!("const {}: u32 = {i}u;\n", e.wgsl));
    }
    let pred = |name: &str, f: &dyn Fn(&Entry) -> bool| {
        let terms: Vec<String> = REGISTRY.iter().filter(|e| f(e)).map(|e| format!("CLOSURE == {}", e.wgsl)).collect();
        let body = if terms.is_empty() { "false".to_string() } else { terms.join(" || ") };
        format!("fn {name}() -> bool {{\n    return {body};\n}}\n")
    };
    s.push_str(&pred("closure_has_k", &|e| e.has_k));
    s.push_str(&pred("closure_has_eps", &|e| e.has_eps));
    s.push_str(&pred("closure_production_in_forces", &|e| e.production_in_forces));
    s.push_str(&pred("closure_turbulent", &|e| e.pass.is_some()));
    s.push_str(&pred("closure_k_term", &|e| e.has_k || e.k_algebraic));
    s
}

pub mod constant;
pub mod k_epsilon;
pub mod mixing_length;
pub mod nonlinear;
pub mod one_equation;
pub mod sps;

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
    /// k of a model that gives it from the gradient (sps), m^2/s^2.
    pub k: f32,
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

/// The von Karman constant of the wall law and of the damped length kappa y.
pub const KAPPA: f32 = 0.41;
/// Van Driest's constant A+ of the damping 1 - exp(-y+/A+) (van Driest 1956).
pub const A_PLUS: f32 = 26.0;

/// The factor on the eddy viscosity of a particle at distance y from the wall whose friction
/// velocity there is u* (`closure.wall = "damped"`, docs/physics.md 4.1), with van Driest's
/// D = 1 - exp(-y u*/(nu0 A+)) (van Driest 1956, A+ = 26):
/// - the length-based models (mixing-length, sps: nu_T = L^2 S; one-equation: nu_T ~ L), their
///   length L clipped to kappa y and damped, L -> min(kappa y, L) D: the factor
///   (min(kappa y, L) D / L)^2, or min(kappa y, L) D / L for one-equation;
/// - the others (constant, k-epsilon, nonlinear): D^2, the factor van Driest's damped length
///   puts on a mixing-length viscosity.
///
/// 1 where no wall is within the kernel support (y < 0, src/cpu/wall_distance.rs) and off the
/// fluid; it tends to 1 as y grows. Twin of wall_damping in shaders/common/closure.wgsl.
pub fn wall_damping(kind: ClosureKind, l: f32, y: f32, u_star: f32, nu0: f32) -> f32 {
    if y <= 0.0 {
        return 1.0;
    }
    let d = 1.0 - (-y * u_star / (nu0 * A_PLUS)).exp();
    match kind {
        ClosureKind::MixingLength | ClosureKind::Sps => {
            let r = (KAPPA * y).min(l) / l * d;
            r * r
        }
        ClosureKind::OneEquation => (KAPPA * y).min(l) / l * d,
        ClosureKind::Laminar => 1.0,
        _ => d * d,
    }
}

/// Floors of k and eps (docs/physics.md 4f).
pub const K_FLOOR: f32 = 1e-10;
pub const EPS_FLOOR: f32 = 1e-10;
/// Threshold of the free-surface criterion div r < SURFACE_DIV (Lee et al. 2008): the closures'
/// condition at the surface and the surface of every output (crate::analysis).
pub const SURFACE_DIV: f32 = 1.5;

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
