//! The uniform block every pass reads (`SimParams` of crate::layout) from the case.

use crate::case::{Case, DensityDiffusion, MAX_CELL_REACH};
use crate::kernel::Kernel;
use crate::layout::SimParams;
use crate::phase::{Phases, AIR};

impl SimParams {
    pub fn new(case: &Case, n_particles: usize, y_ref: f64) -> SimParams {
        let h = case.h();
        let kernel = Kernel::new(case.numerics.kernel, h as f32);
        let d = &case.domain;
        let reach = case.numerics.cell_reach.clamp(1, MAX_CELL_REACH);
        let reach_y = case.numerics.reach_y().clamp(1, MAX_CELL_REACH);
        // cells of at least R / reach wide and R / reach_y tall: `reach` cells each way along x
        // and `reach_y` along y cover the support
        let (r, ry) = case.numerics.cell_sizes(kernel.radius as f64);
        let lx = d.max_m[0] - d.min_m[0];
        let ly = d.max_m[1] - d.min_m[1];
        // periodic: an integer number of cells spans the period exactly, and the 2 reach + 1
        // cells of a row never overlap across the seam
        let min_cells = (2 * reach + 1) as f64;
        let ncx = if d.periodic_x { (lx / r).floor().max(min_cells) } else { (lx / r).ceil().max(1.0) };
        let ncy = (ly / ry).ceil().max(1.0);
        let csx = if d.periodic_x { lx / ncx } else { r };
        let n = &case.numerics;
        let f = &case.fluid;
        let air = Phases::of(case);
        SimParams {
            h: h as f32,
            inv_h: (1.0 / h) as f32,
            radius: kernel.radius,
            kernel: case.numerics.kernel.code(),
            rho0: f.rho0_kg_m3 as f32,
            b_eos: (f.rho0_kg_m3 * f.c0_m_s * f.c0_m_s / f.gamma) as f32,
            gamma: f.gamma as f32,
            c0: f.c0_m_s as f32,
            gx: f.gravity_m_s2[0] as f32,
            gy: f.gravity_m_s2[1] as f32,
            nu0: f.nu0_m2_s as f32,
            eta2: (0.01 * h * h) as f32,
            dr: n.dr_m as f32,
            diff_coef: match n.density_diffusion {
                DensityDiffusion::None => 0.0,
                _ => (n.delta * h * f.c0_m_s) as f32,
            },
            diffusion: match n.density_diffusion {
                DensityDiffusion::None => 0,
                DensityDiffusion::Molteni => 1,
                DensityDiffusion::Fourtakas => 2,
            },
            y_ref: y_ref as f32,
            domain_min: [d.min_m[0] as f32, d.min_m[1] as f32],
            domain_max: [d.max_m[0] as f32, d.max_m[1] as f32],
            cell_size: [csx as f32, ry as f32],
            ncell: [ncx as u32, ncy as u32],
            periodic: d.periodic_x as u32,
            n_particles: n_particles as u32,
            cfl: n.cfl as f32,
            dt_max: n.dt_max_s as f32,
            n_bodies: case.wall.iter().filter(|w| w.motion.is_some()).count() as u32,
            // two phases: the larger of the water's viscosity and the air's with its artificial
            // viscosity limits the step
            nu_max: case
                .air
                .as_ref()
                .map_or(f.nu0_m2_s, |a| (a.nu0_m2_s + a.artificial_viscosity * h * f.c0_m_s / 8.0).max(f.nu0_m2_s))
                as f32,
            n_cells: (ncx * ncy) as u32,
            closure: case.closure.kind.code(),
            reach,
            sigma: kernel.sigma(),
            grad_c: kernel.grad_c(),
            reach_y,
            two_phase: air.is_some() as u32,
            rho0_air: air.map_or(0.0, |a| a.rho0[AIR as usize]),
            b_air: air.map_or(0.0, |a| a.b[AIR as usize]),
            gamma_air: air.map_or(0.0, |a| a.gamma[AIR as usize]),
            nu0_air: air.map_or(0.0, |a| a.nu0[AIR as usize]),
            nu_art: air.map_or(0.0, |a| a.nu_art),
            _pad: [0; 2],
        }
    }

    pub fn kernel(&self) -> Kernel {
        let kind = match self.kernel {
            0 => crate::kernel::KernelKind::Quartic,
            1 => crate::kernel::KernelKind::WendlandC2,
            _ => crate::kernel::KernelKind::Cubic,
        };
        Kernel::new(kind, self.h)
    }

    pub fn period(&self) -> f32 {
        self.domain_max[0] - self.domain_min[0]
    }

    /// Tait equation of state.
    #[inline]
    pub fn eos(&self, rho: f32) -> f32 {
        let x = rho / self.rho0;
        let xg = if self.gamma == 7.0 {
            let x2 = x * x;
            x2 * x2 * x2 * x
        } else {
            x.powf(self.gamma)
        };
        self.b_eos * (xg - 1.0)
    }

    /// Inverse of the Tait equation (guarded against p <= -B).
    #[inline]
    pub fn eos_inv(&self, p: f32) -> f32 {
        self.rho0 * (p / self.b_eos + 1.0).max(1e-3).powf(1.0 / self.gamma)
    }

    /// Hydrostatic density at height y (fourtakas).
    #[inline]
    pub fn rho_hydro(&self, y: f32) -> f32 {
        self.eos_inv(self.rho0 * self.gy.abs() * (self.y_ref - y))
    }
}

/// Steps to the case's end time at dt = C h / c0, for `particles` particles.
pub fn steps_estimate(case: &Case, particles: usize) -> u64 {
    let prm = SimParams::new(case, particles, 0.0);
    let dt = prm.cfl as f64 * prm.h as f64 / prm.c0 as f64;
    (case.case.t_end_s / dt).ceil() as u64
}
