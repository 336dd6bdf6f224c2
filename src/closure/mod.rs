//! Turbulence closures (docs/physics.md section 4): one module per published model, one contract.
//!
//! Contract: from the velocity gradient G (G_ij = du_i/dx_j), k and eps of a particle, a closure
//! gives the eddy viscosity as nu_T = nu_iso I + nu_anti J (J = [[0, 1], [-1, 0]]; only the
//! non-linear model has nu_anti), the production P, and for the k-models the sink of k and the
//! source terms of eps. A closure is its module, its shader and its line in [`REGISTRY`].

use serde::{Deserialize, Serialize};

/// The closures, in the registry's order: one line each, `Variant => module`. The line gives
/// the [`ClosureKind`] variant (its doc comment is the command line's help; its kebab-case name
/// the case files' and the command line's) and puts the module's [`Entry`] (`module::ENTRY`) in
/// [`REGISTRY`]. A closure is its module, its shader and its line here (docs/architecture.md).
macro_rules! closures {
    ($($(#[$doc:meta])* $variant:ident => $module:ident,)*) => {
        $(pub mod $module;)*

        /// Turbulence closure selector (docs/physics.md section 4), one per line of the
        /// registry (`closures!` in src/closure/mod.rs).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
        #[serde(rename_all = "kebab-case")]
        pub enum ClosureKind {
            $($(#[$doc])* $variant,)*
        }

        /// Every closure's entry, in the order of the lines of `closures!`.
        pub const REGISTRY: [Entry; [$(stringify!($variant)),*].len()] = [$($module::ENTRY,)*];
    };
}

closures! {
    /// Molecular viscosity only.
    Laminar => laminar,
    /// Constant eddy viscosity `nu_t_m2_s`.
    Constant => constant,
    /// nu_T = L_m^2 S.
    MixingLength => mixing_length,
    /// k-L model: k transported, eps = C_mu^(3/4) k^(3/2) / L_m.
    OneEquation => one_equation,
    /// k and eps transported, nu_T = C_mu k^2 / eps.
    KEpsilon => k_epsilon,
    /// Explicit algebraic (tensor) eddy viscosity on k and eps (Wallin & Johansson 2000, 2D).
    Nonlinear => nonlinear,
    /// Sub-particle scale (Dalrymple & Rogers 2006): nu_T = (C_s dr)^2 S, k = C_I dr^2 S^2.
    Sps => sps,
    /// RNG k-epsilon (Yakhot et al. 1992): k-epsilon's nu_T with C_eps1 from the strain rate.
    RngKEpsilon => rng_k_epsilon,
}

impl Default for ClosureKind {
    /// The registry's first line: laminar.
    fn default() -> Self {
        REGISTRY[0].kind
    }
}

impl ClosureKind {
    /// Every closure, in the registry's order (crate::closure::REGISTRY).
    pub const ALL: [ClosureKind; REGISTRY.len()] = {
        let mut a = [REGISTRY[0].kind; REGISTRY.len()];
        let mut i = 0;
        while i < a.len() {
            a[i] = REGISTRY[i].kind;
            i += 1;
        }
        a
    };

    /// The closure's registry entry.
    pub fn entry(self) -> &'static Entry {
        registry(self)
    }

    pub fn name(self) -> &'static str {
        registry(self).name
    }

    /// Closures with an eddy viscosity (every closure but laminar): their own pass.
    pub fn turbulent(self) -> bool {
        registry(self).pass.is_some()
    }

    /// Closures that transport k (and add the (2/3) rho k pressure).
    pub fn has_k(self) -> bool {
        registry(self).has_k
    }

    /// Closures whose k (transported, or the model's) adds the (2/3) rho k pressure.
    pub fn k_term(self) -> bool {
        let e = registry(self);
        e.has_k || e.k_algebraic
    }

    /// Closures that transport eps.
    pub fn has_eps(self) -> bool {
        registry(self).has_eps
    }

    /// Closures whose eddy viscosity has an antisymmetric part (`Entry::tensor`).
    pub fn tensor(self) -> bool {
        registry(self).tensor
    }

    /// Closures whose eddy viscosity needs no velocity-gradient pass (one-equation, k-epsilon):
    /// the step's first forces loop sums the gradient and gives the production
    /// (shaders/common/forces_pair.wgsl `closure_production_in_forces`, src/cpu/forces.rs).
    pub fn production_in_forces(self) -> bool {
        registry(self).production_in_forces
    }

    /// The code the shaders see (`CLOSURE`): the closure's index in the registry, named there
    /// by the generated WGSL constants (crate::closure::wgsl).
    pub fn code(self) -> u32 {
        REGISTRY.iter().position(|e| e.kind == self).expect("registered") as u32
    }
}

/// The constants shared by the k-models, each closure with its own defaults
/// (`[closure]` keys c_mu, sigma_k, sigma_eps, c_eps1, c_eps2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Defaults {
    pub c_mu: f64,
    pub sigma_k: f64,
    pub sigma_eps: f64,
    pub c_eps1: f64,
    pub c_eps2: f64,
}

/// The standard k-epsilon constants (Launder & Spalding 1974), the defaults of every closure
/// that does not give its own.
pub const STANDARD: Defaults = Defaults { c_mu: 0.09, sigma_k: 1.0, sigma_eps: 1.3, c_eps1: 1.44, c_eps2: 1.92 };

/// How the eddy viscosity is damped towards walls (`closure.wall = "damped"`, [`wall_damping`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Damping {
    /// No eddy viscosity to damp (laminar).
    None,
    /// nu_T ~ L^2 (mixing-length, sps): L -> min(kappa y, L) D, the factor its square.
    LengthSquared,
    /// nu_T ~ L (one-equation): the factor min(kappa y, L) D / L.
    Length,
    /// Van Driest's D^2, the factor his damped length puts on a mixing-length viscosity.
    VanDriest,
}

/// The length of a closure's model (`Constants::l_m`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Length {
    /// None of its own (the mixing length's value is carried, unused).
    None,
    /// The mixing length L_m (`l_m_m`, or `l_m = "dr"`).
    Mixing,
    /// Smagorinsky's C_s dr (`c_s`).
    Filter,
}

/// A closure's eps-equation coefficient C_eps1 where it varies from particle to particle
/// (RNG k-epsilon), in both languages: C_eps1 from the constant c1 (`c_eps1`), S, k and eps.
#[derive(Clone, Copy, Debug)]
pub struct EpsSource {
    pub cpu: fn(c1: f32, s: f32, k: f32, eps: f32) -> f32,
    /// The WGSL body of `fn(c1: f32, s: f32, k: f32, eps: f32) -> f32`, twin of `cpu`.
    pub wgsl: &'static str,
}

/// The constants a closure's model reads, in f32 (`crate::cpu::closure::ClosureParams`).
#[derive(Clone, Copy, Debug)]
pub struct Constants {
    pub nu_t: f32,
    /// The model's length ([`Length`]): L_m, or C_s dr.
    pub l_m: f32,
    pub c_mu: f32,
    pub production: Production,
    pub nonlinear: nonlinear::Constants,
    /// sps: C_I dr^2.
    pub c_i_dr2: f32,
}

/// One closure, one entry, in its own module (`ENTRY`): its name (case files, the command line,
/// reports), the GPU pass of its eddy viscosity, the flags both solvers and the shaders branch
/// on, its constants' defaults and its CPU model. `ClosureKind`, `ClosureKind::ALL`, the flags,
/// the code the shaders see (the entry's index) and the WGSL constants and predicates
/// ([`wgsl`]) all come from [`REGISTRY`].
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
    /// eps given by the model from k and its length (one-equation): the initial eps too.
    pub eps_of_length: bool,
    /// Its eddy viscosity has an antisymmetric part nu_anti (a tensor eddy viscosity): the
    /// forces take it, the outputs carry `nu_t_anti`.
    pub tensor: bool,
    /// Its length, and how its eddy viscosity is damped towards walls.
    pub length: Length,
    pub damping: Damping,
    /// Defaults of the shared k-model constants.
    pub defaults: Defaults,
    /// The `[closure]` keys of its own constants (recorded in run.json as in force).
    pub keys: &'static [&'static str],
    /// C_mu of the initial eps (nu_T0 = C_mu k0^2/eps0) and of the wall function's
    /// k = u*^2/sqrt(C_mu), from (c_mu, b0, b1, b3); `c_mu` where the model has no C_mu of its
    /// own there.
    pub c_mu_at_rest: fn(f64, f64, f64, f64) -> f64,
    pub c_mu_in_shear: fn(f64, f64, f64, f64) -> f64,
    /// The model of one particle: from its velocity-gradient invariants, k and eps.
    pub eval: fn(&Constants, Invariants, f32, f32) -> ClosureOut,
    /// Its eps equation's C_eps1 where it varies (None: the constant `c_eps1`).
    pub eps_source: Option<EpsSource>,
}

/// `c_mu` itself: a model without a C_mu of its own at rest or in shear.
pub const fn given_c_mu(c_mu: f64, _b0: f64, _b1: f64, _b3: f64) -> f64 {
    c_mu
}

/// An entry with every flag off, the standard constants and no constants of its own.
pub const fn entry(
    kind: ClosureKind,
    name: &'static str,
    wgsl: &'static str,
    pass: Option<&'static str>,
    eval: fn(&Constants, Invariants, f32, f32) -> ClosureOut,
) -> Entry {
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
        eps_of_length: false,
        tensor: false,
        length: Length::None,
        damping: Damping::VanDriest,
        defaults: STANDARD,
        keys: &[],
        c_mu_at_rest: given_c_mu,
        c_mu_in_shear: given_c_mu,
        eval,
        eps_source: None,
    }
}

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
    s.push_str(&pred("closure_tensor", &|e| e.tensor));
    s.push_str(&pred("closure_damped_length_squared", &|e| e.damping == Damping::LengthSquared));
    s.push_str(&pred("closure_damped_length", &|e| e.damping == Damping::Length));
    s.push_str(&pred("closure_undamped", &|e| e.damping == Damping::None));
    s.push_str(&pred("closure_eps_source", &|e| e.eps_source.is_some()));
    // the eps equation's C_eps1 at a particle: the closure's own where it varies
    s.push_str("fn closure_c_eps1(c1: f32, s: f32, k: f32, eps: f32) -> f32 {\n");
    for e in REGISTRY.iter() {
        if let Some(src) = e.eps_source {
            s.push_str(&format!("    if (CLOSURE == {}) {{\n{}\n    }}\n", e.wgsl, src.wgsl.trim_end()));
        }
    }
    s.push_str("    return c1;\n}\n");
    s
}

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

pub use crate::layout::{A_PLUS, EPS_FLOOR, KAPPA, K_FLOOR, SURFACE_DIV};

/// The factor on the eddy viscosity of a particle at distance y from the wall whose friction
/// velocity there is u*, for a closure of `damping` (`closure.wall = "damped"`, docs/physics.md 4.1), with van Driest's
/// D = 1 - exp(-y u*/(nu0 A+)) (van Driest 1956, A+ = 26):
/// - the length-based models (mixing-length, sps: nu_T = L^2 S; one-equation: nu_T ~ L), their
///   length L clipped to kappa y and damped, L -> min(kappa y, L) D: the factor
///   (min(kappa y, L) D / L)^2, or min(kappa y, L) D / L for one-equation;
/// - the others (constant, k-epsilon, nonlinear): D^2, the factor van Driest's damped length
///   puts on a mixing-length viscosity.
///
/// 1 where no wall is within the kernel support (y < 0, src/cpu/wall_distance.rs) and off the
/// fluid; it tends to 1 as y grows. Twin of wall_damping in shaders/common/closure.wgsl.
pub fn wall_damping(damping: Damping, l: f32, y: f32, u_star: f32, nu0: f32) -> f32 {
    if y <= 0.0 {
        return 1.0;
    }
    let d = 1.0 - (-y * u_star / (nu0 * A_PLUS)).exp();
    match damping {
        Damping::LengthSquared => {
            let r = (KAPPA * y).min(l) / l * d;
            r * r
        }
        Damping::Length => (KAPPA * y).min(l) / l * d,
        Damping::None => 1.0,
        Damping::VanDriest => d * d,
    }
}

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
