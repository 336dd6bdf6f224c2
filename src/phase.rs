//! Two phases, water and air (docs/physics.md section 7): each phase's equation of state and
//! viscosity, and the pair means the neighbour sums take across the interface.
//!
//! The formulation is Colagrossi & Landrini's (2003, J. Comput. Phys. 191:448-475), as Mokos
//! et al. (2015, Comput. Phys. Commun. 196:304-316) run it on GPUs: the momentum and continuity
//! sums written with the neighbours' volumes m_b / rho_b, so that a pair of particles of
//! densities 830 apart weighs each by its volume, not its mass. With the same sound speed for
//! both phases (as Rezavand, Zhang & Hu 2020, J. Comput. Phys. 402:109092), the time step is the
//! single-phase one.

use crate::case::Case;
use crate::layout::SimParams;

/// Water's phase code (geometry::Particles::phase).
pub const WATER: u32 = 0;
/// Air's phase code.
pub const AIR: u32 = 1;

/// The two phases' constants, indexed by the phase code, in the f32 the solvers compute with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phases {
    pub rho0: [f32; 2],
    /// B = rho0 c0^2 / gamma, c0 the case's (both phases)
    pub b: [f32; 2],
    pub gamma: [f32; 2],
    pub nu0: [f32; 2],
    /// the air's artificial viscosity between air particles, alpha h c0 / 8 (m^2/s)
    pub nu_art: f32,
}

impl Phases {
    /// A two-phase case's phases; None for a single-phase case.
    pub fn of(case: &Case) -> Option<Phases> {
        let a = case.air.as_ref()?;
        let f = &case.fluid;
        let c2 = f.c0_m_s * f.c0_m_s;
        Some(Phases {
            rho0: [f.rho0_kg_m3 as f32, a.rho0_kg_m3 as f32],
            // the water's B as SimParams::new's b_eos, which the GPU path takes for it
            b: [(f.rho0_kg_m3 * f.c0_m_s * f.c0_m_s / f.gamma) as f32, (a.rho0_kg_m3 * c2 / a.gamma) as f32],
            gamma: [f.gamma as f32, a.gamma as f32],
            nu0: [f.nu0_m2_s as f32, a.nu0_m2_s as f32],
            nu_art: (a.artificial_viscosity * case.h() * f.c0_m_s / 8.0) as f32,
        })
    }

    /// The phases a SimParams carries (crate::params fills them from [`Self::of`]: the same
    /// values), None for one phase.
    pub fn of_params(prm: &SimParams) -> Option<Phases> {
        (prm.two_phase != 0).then_some(Phases {
            rho0: [prm.rho0, prm.rho0_air],
            b: [prm.b_eos, prm.b_air],
            gamma: [prm.gamma, prm.gamma_air],
            nu0: [prm.nu0, prm.nu0_air],
            nu_art: prm.nu_art,
        })
    }

    /// p = B [(rho / rho0)^gamma - 1] of a particle of phase `ph`.
    #[inline]
    pub fn eos(&self, ph: u32, rho: f32) -> f32 {
        let i = ph as usize;
        let x = rho / self.rho0[i];
        let xg = if self.gamma[i] == 7.0 {
            let x2 = x * x;
            x2 * x2 * x2 * x
        } else {
            x.powf(self.gamma[i])
        };
        self.b[i] * (xg - 1.0)
    }

    /// The inverse of [`Self::eos`] (guarded as SimParams::eos_inv).
    #[inline]
    pub fn eos_inv(&self, ph: u32, p: f32) -> f32 {
        let i = ph as usize;
        self.rho0[i] * (p / self.b[i] + 1.0).max(1e-3).powf(1.0 / self.gamma[i])
    }

    /// The hydrostatic density of phase `ph` at height y, both phases' pressure 0 at y_ref
    /// (fourtakas): each phase's own rho0 g (y_ref - y) on its own equation of state.
    #[inline]
    pub fn rho_hydro(&self, ph: u32, g: f32, y_ref: f32, y: f32) -> f32 {
        self.eos_inv(ph, self.rho0[ph as usize] * g.abs() * (y_ref - y))
    }

    /// The sum mu_a + mu_b that the viscous terms of a pair take: as it is within a phase, and
    /// across the interface twice the harmonic mean, 4 mu_a mu_b / (mu_a + mu_b), which keeps
    /// the shear stress continuous there (Hu & Adams 2006, J. Comput. Phys. 213:844-861); the
    /// arithmetic sum would lend the air the water's viscosity.
    #[inline]
    pub fn mu_sum(mu_a: f32, mu_b: f32, cross: bool) -> f32 {
        if cross {
            let s = mu_a + mu_b;
            if s > 0.0 {
                4.0 * mu_a * mu_b / s
            } else {
                0.0
            }
        } else {
            mu_a + mu_b
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn phases() -> Phases {
        Phases {
            rho0: [1000.0, 1.205],
            b: [1000.0 * 576.0 / 7.0, 1.205 * 576.0 / 1.4],
            gamma: [7.0, 1.4],
            nu0: [1e-6, 1.5e-5],
            nu_art: 0.0,
        }
    }

    #[test]
    fn eos_inverts_per_phase() {
        let ph = phases();
        for (k, rho) in [(WATER, 1003.0f32), (AIR, 1.21)] {
            let p = ph.eos(k, rho);
            assert!((ph.eos_inv(k, p) - rho).abs() < 1e-4 * rho, "phase {k}");
        }
        // at rest density both phases stand at 0
        assert_eq!(ph.eos(WATER, 1000.0), 0.0);
        assert!(ph.eos(AIR, 1.205).abs() < 1e-4);
    }

    #[test]
    fn cross_phase_viscosity_is_the_harmonic_sum() {
        // within a phase: the arithmetic sum; across: 4 ab / (a + b), twice the harmonic mean,
        // which is near 2 mu_air: near 4 mu_air in all
        assert_eq!(Phases::mu_sum(1e-3, 1e-3, false), 2e-3);
        let (w, a) = (1e-3f32, 1.8e-5f32);
        let s = Phases::mu_sum(w, a, true);
        assert!((s - 4.0 * w * a / (w + a)).abs() < 1e-12);
        assert!(s < 4.0 * a && s > 3.9 * a, "{s}");
        assert_eq!(Phases::mu_sum(0.0, 0.0, true), 0.0);
    }
}
