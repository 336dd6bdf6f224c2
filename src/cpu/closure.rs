//! The closure pass: from G, k and eps, each particle's eddy viscosity (nu_iso, nu_anti),
//! production and eps, through the selected model of `crate::closure`. One-equation and
//! k-epsilon leave the production to the step's first forces loop, which sums their gradient
//! (src/cpu/forces.rs `Diffusion`).

use crate::case::{Case, ClosureKind, FreeSurfaceTurbulence, WallFunction, WallTreatment};
use crate::closure::{self, invariants, nonlinear::Constants, ClosureOut, Production};
use crate::geometry::FLUID;
use rayon::prelude::*;

use crate::layout::GpuClosure;

/// A closure with its constants, in f32.
#[derive(Clone, Copy, Debug)]
pub struct ClosureParams {
    pub kind: ClosureKind,
    pub nu_t: f32,
    pub l_m: f32,
    pub c_mu: f32,
    pub sigma_k: f32,
    pub sigma_eps: f32,
    pub c_eps1: f32,
    pub c_eps2: f32,
    pub production: Production,
    pub nonlinear: Constants,
    pub k0: f32,
    pub eps0: f32,
    pub wall_function: WallFunction,
    pub k_s: f32,
    pub c_mu_wall: f32,
    pub free_surface: FreeSurfaceTurbulence,
    /// sps: C_I dr^2.
    pub c_i_dr2: f32,
    /// How walls enter the viscous terms (docs/physics.md 4.1).
    pub wall: WallTreatment,
}

impl ClosureParams {
    /// The wall law of the momentum wall function, (code, k_s): the closures that the wall
    /// treatment gives the law (`WallTreatment::law_for`), where there is a law.
    pub fn wall_law(&self) -> Option<(u32, f32)> {
        let code = self.wall_function_code();
        (self.wall.law_for(self.kind) && code != 2).then_some((code, self.k_s))
    }

    /// Whether the eddy viscosity is damped towards walls (`wall = "damped"`).
    pub fn damped(&self) -> bool {
        self.wall.damps(self.kind)
    }

    /// The wall function's law as the shaders get it: 0 smooth, 1 rough, 2 none.
    pub fn wall_function_code(&self) -> u32 {
        match self.wall_function {
            WallFunction::Smooth => 0,
            WallFunction::Rough => 1,
            WallFunction::None => 2,
        }
    }

    pub fn new(case: &Case) -> ClosureParams {
        let c = &case.closure;
        let dr = case.numerics.dr_m;
        ClosureParams {
            kind: c.kind,
            nu_t: c.nu_t_m2_s as f32,
            // Smagorinsky's length C_s dr in the mixing length's place (sps)
            l_m: match c.kind.entry().length {
                closure::Length::Filter => c.c_s * dr,
                closure::Length::Mixing | closure::Length::None => c.l_m(dr),
            } as f32,
            c_mu: c.c_mu as f32,
            sigma_k: c.sigma_k as f32,
            sigma_eps: c.sigma_eps as f32,
            c_eps1: c.c_eps1 as f32,
            c_eps2: c.c_eps2 as f32,
            production: c.production,
            nonlinear: Constants { b0: c.b0 as f32, b1: c.b1 as f32, b3: c.b3 as f32 },
            k0: c.k0(case.fluid.c0_m_s) as f32,
            eps0: c.eps0(case.fluid.c0_m_s, case.fluid.nu0_m2_s, dr) as f32,
            wall_function: c.wall_function,
            k_s: c.k_s_m.unwrap_or(0.0) as f32,
            c_mu_wall: c.c_mu_wall() as f32,
            free_surface: c.free_surface_turbulence,
            c_i_dr2: (c.c_i * dr * dr) as f32,
            wall: c.wall,
        }
    }

    pub fn gpu(&self) -> GpuClosure {
        GpuClosure {
            kind: self.kind.code(),
            nu_t: self.nu_t,
            l_m: self.l_m,
            c_mu: self.c_mu,
            sigma_k: self.sigma_k,
            sigma_eps: self.sigma_eps,
            c_eps1: self.c_eps1,
            c_eps2: self.c_eps2,
            production: match self.production {
                Production::Plain => 0,
                Production::Limited => 1,
            },
            b0: self.nonlinear.b0,
            b1: self.nonlinear.b1,
            b3: self.nonlinear.b3,
            k0: self.k0,
            eps0: self.eps0,
            wall_function: self.wall_function_code(),
            k_s: self.k_s,
            inv_sigma_k: self.inv_sigma_k(),
            inv_sigma_eps: self.inv_sigma_eps(),
            c_mu_wall: self.c_mu_wall,
            free_surface: self.surface_zero() as u32,
            c_i_dr2: self.c_i_dr2,
            wall_law: self.wall_law().is_some() as u32,
            damped: self.damped() as u32,
        }
    }

    /// Whether k and eps are held at their floors on free-surface particles (k-models).
    pub fn surface_zero(&self) -> bool {
        self.kind.has_k() && self.free_surface == FreeSurfaceTurbulence::Zero
    }

    /// 1 / sigma_k (f32), the factor of nu_T in mu_k (GpuClosure::inv_sigma_k).
    pub fn inv_sigma_k(&self) -> f32 {
        1.0 / self.sigma_k
    }

    /// 1 / sigma_eps (f32), the factor of nu_T in mu_eps.
    pub fn inv_sigma_eps(&self) -> f32 {
        1.0 / self.sigma_eps
    }

    /// The smallest of sigma_k, sigma_eps and 1: the k and eps diffusivities are at most
    /// nu0 + nu_T / sigma_min (the viscous time-step limit).
    pub fn sigma_min(&self) -> f32 {
        self.sigma_k.min(self.sigma_eps).min(1.0)
    }

    /// The constants the closure's model reads.
    pub fn constants(&self) -> closure::Constants {
        closure::Constants {
            nu_t: self.nu_t,
            l_m: self.l_m,
            c_mu: self.c_mu,
            production: self.production,
            nonlinear: self.nonlinear,
            c_i_dr2: self.c_i_dr2,
        }
    }

    /// The model for one particle (the closure's `Entry::eval`).
    pub fn eval(&self, g: [f32; 4], k: f32, eps: f32) -> ClosureOut {
        (self.kind.entry().eval)(&self.constants(), invariants(g), k, eps)
    }

    /// The eps equation's C_eps1 at a particle of velocity gradient `g`: the closure's own where
    /// it varies (`Entry::eps_source`), else `c_eps1`. Twin of closure_c_eps1 (generated WGSL).
    pub fn c_eps1_at(&self, g: [f32; 4], k: f32, eps: f32) -> f32 {
        match self.kind.entry().eps_source {
            Some(src) => (src.cpu)(self.c_eps1, invariants(g).s, k, eps),
            None => self.c_eps1,
        }
    }
}

/// What the closure pass reads: the velocity gradient, the particle kinds and, with the eddy
/// viscosity damped towards walls, each particle's (y, u*) (src/cpu/wall_distance.rs) and nu0.
#[derive(Clone, Copy)]
pub struct Inputs<'a> {
    pub grad: &'a [[f32; 4]],
    pub kind: &'a [u32],
    pub wall_y: Option<(&'a [[f32; 2]], f32)>,
}

/// Per fluid particle: nu_k = (nu_iso, nu_anti, k, eps) and the production; eps is the model's
/// (algebraic for one-equation, transported otherwise). The twin of every closure's pass
/// (`shaders/closure_<name>.wgsl`, `closure::Entry::pass`): the shared loop with the model of
/// `cp.kind` (`closure::Entry::eval`).
pub fn closure(cp: &ClosureParams, inp: Inputs, nu_k: &mut [[f32; 4]], production: &mut [f32]) {
    // every registered model's pass is this loop with its formula (`cp.kind`)
    if crate::closure::registry(cp.kind).pass.is_some() {
        closure_pass(cp, inp, nu_k, production)
    }
}

/// The loop every closure pass shares: the model of `cp.kind` at each fluid particle; production
/// 0 elsewhere. With `inp.wall_y`, nu_T (both parts) and the model's production are multiplied
/// by [`closure::wall_damping`].
fn closure_pass(cp: &ClosureParams, inp: Inputs, nu_k: &mut [[f32; 4]], production: &mut [f32]) {
    let Inputs { grad, kind, wall_y } = inp;
    // the closure's entry and constants, looked up once for every particle
    let entry = cp.kind.entry();
    let constants = cp.constants();
    nu_k.par_iter_mut().zip(production.par_iter_mut()).enumerate().for_each(|(a, (t, p))| {
        if kind[a] != FLUID {
            // no production off the fluid (walls, particles out of the domain)
            *p = 0.0;
            return;
        }
        let mut o = (entry.eval)(&constants, invariants(grad[a]), t[2], t[3]);
        if let Some((wy, nu0)) = wall_y {
            let f = closure::wall_damping(entry.damping, cp.l_m, wy[a][0], wy[a][1], nu0);
            o.nu_iso *= f;
            o.nu_anti *= f;
            o.production *= f;
        }
        let eps = if entry.has_k { o.eps.max(closure::EPS_FLOOR) } else { t[3] };
        // sps: the model's k (the isotropic stress), not a transported one
        let k = if entry.k_algebraic { o.k } else { t[2] };
        *t = [o.nu_iso, o.nu_anti, k, eps];
        // one-equation and k-epsilon: nu_T needs no gradient, and the production comes from
        // the forces loop, which sums the gradient (src/cpu/forces.rs `Diffusion`)
        if !entry.production_in_forces {
            *p = o.production;
        }
    });
}
