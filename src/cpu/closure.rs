//! The closure pass: from G, k and eps, each particle's eddy viscosity (nu_iso, nu_anti),
//! production and eps, through the selected model of `crate::closure`.

use crate::case::{Case, ClosureKind};
use crate::closure::{self, invariants, nonlinear::Constants, ClosureOut, Production};
use crate::geometry::FLUID;
use rayon::prelude::*;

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
}

impl ClosureParams {
    pub fn new(case: &Case) -> ClosureParams {
        let c = &case.closure;
        let dr = case.numerics.dr_m;
        ClosureParams {
            kind: c.kind,
            nu_t: c.nu_t_m2_s as f32,
            l_m: c.l_m(dr) as f32,
            c_mu: c.c_mu as f32,
            sigma_k: c.sigma_k as f32,
            sigma_eps: c.sigma_eps as f32,
            c_eps1: c.c_eps1 as f32,
            c_eps2: c.c_eps2 as f32,
            production: c.production,
            nonlinear: Constants { b0: c.b0 as f32, b1: c.b1 as f32, b3: c.b3 as f32 },
            k0: c.k0(case.fluid.c0_m_s) as f32,
            eps0: c.eps0(case.fluid.c0_m_s, case.fluid.nu0_m2_s, dr) as f32,
        }
    }

    /// The model for one particle.
    pub fn eval(&self, g: [f32; 4], k: f32, eps: f32) -> ClosureOut {
        let inv = invariants(g);
        match self.kind {
            ClosureKind::Laminar => ClosureOut::default(),
            ClosureKind::Constant => closure::constant::constant(self.nu_t),
            ClosureKind::MixingLength => closure::mixing_length::mixing_length(inv, self.l_m),
            ClosureKind::OneEquation => {
                closure::one_equation::one_equation(inv, k, self.l_m, self.c_mu, self.production)
            }
            ClosureKind::KEpsilon => closure::k_epsilon::k_epsilon(inv, k, eps, self.c_mu, self.production),
            ClosureKind::Nonlinear => closure::nonlinear::nonlinear(inv, k, eps, self.nonlinear),
        }
    }
}

/// Per fluid particle: nu_k = (nu_iso, nu_anti, k, eps) and the production; eps is the model's
/// (algebraic for one-equation, transported otherwise).
pub fn closure(cp: &ClosureParams, grad: &[[f32; 4]], kind: &[u32], nu_k: &mut [[f32; 4]], production: &mut [f32]) {
    nu_k.par_iter_mut().zip(production.par_iter_mut()).enumerate().for_each(|(a, (t, p))| {
        if kind[a] != FLUID {
            return;
        }
        let o = cp.eval(grad[a], t[2], t[3]);
        let eps = if cp.kind.has_k() { o.eps.max(closure::EPS_FLOOR) } else { t[3] };
        *t = [o.nu_iso, o.nu_anti, t[2], eps];
        *p = o.production;
    });
}
