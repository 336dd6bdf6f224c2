//! The uniform block every pass reads. Keep in sync with shaders/common/params.wgsl (GPU path):
//! `#[repr(C)]`, 4-byte fields only, size a multiple of 16.

use crate::case::{Case, DensityDiffusion, MAX_CELL_REACH};
use crate::kernel::Kernel;
use bytemuck::{Pod, Zeroable};

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct SimParams {
    pub h: f32,
    pub inv_h: f32,
    /// Kernel support radius R.
    pub radius: f32,
    /// KernelKind::code().
    pub kernel: u32,

    pub rho0: f32,
    /// Tait B = rho0 c0^2 / gamma.
    pub b_eos: f32,
    pub gamma: f32,
    pub c0: f32,

    pub gx: f32,
    pub gy: f32,
    pub nu0: f32,
    /// eta^2 = 0.01 h^2 (regularisation of F_ab).
    pub eta2: f32,

    pub dr: f32,
    /// delta h c0 (density-diffusion coefficient), 0 when off.
    pub diff_coef: f32,
    /// 0 none, 1 molteni, 2 fourtakas.
    pub diffusion: u32,
    /// Reference level of the hydrostatic density for fourtakas (initial top of the fluid).
    pub y_ref: f32,

    pub domain_min: [f32; 2],
    pub domain_max: [f32; 2],

    pub cell_size: [f32; 2],
    pub ncell: [u32; 2],

    pub periodic: u32,
    pub n_particles: u32,
    pub cfl: f32,
    pub dt_max: f32,

    /// Number of moving walls (GpuMotion entries).
    pub n_bodies: u32,
    /// Largest total kinematic viscosity (viscous time-step limit).
    pub nu_max: f32,
    pub n_cells: u32,
    /// ClosureKind::code().
    pub closure: u32,

    /// Cells per support radius along x (numerics.cell_reach): a row's run around a cell holds
    /// 2 reach + 1 cells.
    pub reach: u32,
    /// The kernel's 2D normalisation (Kernel::sigma), so that the shaders do not divide for it
    /// at every pair.
    pub sigma: f32,
    /// Wendland C2's gradient constant (Kernel::grad_c; 0 for the other kernels).
    pub grad_c: f32,
    /// Cells per support radius along y (numerics.cell_reach_y, else cell_reach): neighbour
    /// passes visit rows -reach_y..=reach_y.
    pub reach_y: u32,
}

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
            nu_max: f.nu0_m2_s as f32,
            n_cells: (ncx * ncy) as u32,
            closure: case.closure.kind.code(),
            reach,
            sigma: kernel.sigma(),
            grad_c: kernel.grad_c(),
            reach_y,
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

/// The GPU's status block. Keep in sync with shaders/common/state.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq, Default)]
pub struct GpuState {
    pub t_hi: f32,
    pub t_lo: f32,
    pub dt: f32,
    pub t_out: f32,
    pub t_eval: f32,
    pub step: u32,
    pub escaped: u32,
    /// nan_check result: u32::MAX when every field is finite.
    pub nan: u32,
    pub umax: f32,
    pub amax: f32,
    /// Smallest and largest dt taken so far.
    pub dt_min: f32,
    pub dt_max: f32,
}

impl GpuState {
    /// The state a run starts from.
    pub fn initial() -> GpuState {
        GpuState { nan: u32::MAX, dt_min: f32::MAX, ..Default::default() }
    }

    pub fn t(&self) -> f64 {
        self.t_hi as f64 + self.t_lo as f64
    }
}

/// Steps to the case's end time at dt = C h / c0, for `particles` particles.
pub fn steps_estimate(case: &Case, particles: usize) -> u64 {
    let prm = SimParams::new(case, particles, 0.0);
    let dt = prm.cfl as f64 * prm.h as f64 / prm.c0 as f64;
    (case.case.t_end_s / dt).ceil() as u64
}
