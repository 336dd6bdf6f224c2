//! Everything the host and the shaders share by layout or by value, in one place, as
//! shaders/common declares it: the structs of the uniform and storage blocks (`#[repr(C)]`,
//! 4-byte fields, their WGSL twins named beside each) and the constants both sides compute
//! with. tests/layout.rs holds each against its WGSL side through naga.

use bytemuck::{Pod, Zeroable};

/// The uniform block every pass reads: `Params` of shaders/common/params.wgsl (size a
/// multiple of 16); built from the case by `SimParams::new` (crate::params).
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

    /// Two phases (`[air]`, crate::phase): 1, the shaders' TWO_PHASE pipeline constant; 0 for one
    /// phase, whose pipelines then carry none of the two-phase branches.
    pub two_phase: u32,
    /// The air's rho0, Tait B = rho0 c0^2 / gamma (the case's c0), gamma and nu0 (crate::phase's
    /// Phases; 0 for one phase). The water's are rho0, b_eos, gamma and nu0 above.
    pub rho0_air: f32,
    pub b_air: f32,
    pub gamma_air: f32,
    pub nu0_air: f32,
    /// The air's artificial viscosity between air particles, alpha h c0 / 8 (m^2/s).
    pub nu_art: f32,
    pub _pad: [u32; 2],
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

/// The closure constants as the shaders get them: `ClosureP` of shaders/common/closure.wgsl;
/// built by `ClosureParams::gpu` (crate::cpu::closure).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuClosure {
    pub kind: u32,
    pub nu_t: f32,
    pub l_m: f32,
    pub c_mu: f32,
    pub sigma_k: f32,
    pub sigma_eps: f32,
    pub c_eps1: f32,
    pub c_eps2: f32,
    pub production: u32,
    pub b0: f32,
    pub b1: f32,
    pub b3: f32,
    pub k0: f32,
    pub eps0: f32,
    /// 0 smooth, 1 rough, 2 none
    pub wall_function: u32,
    pub k_s: f32,
    /// 1 / sigma_k and 1 / sigma_eps in f32, taken once on the host, so that both paths'
    /// per-pair diffusivities multiply by the same numbers
    pub inv_sigma_k: f32,
    pub inv_sigma_eps: f32,
    /// C_mu of the wall function's k (Closure::c_mu_wall)
    pub c_mu_wall: f32,
    /// 0 transport, 1 zero: k and eps held at their floors on free-surface particles
    pub free_surface: u32,
    /// sps: C_I dr^2 (k = C_I dr^2 S^2)
    pub c_i_dr2: f32,
    /// 1: walls act through the wall law's stress (ClosureParams::wall_law)
    pub wall_law: u32,
    /// 1: nu_T damped towards walls (ClosureParams::damped)
    pub damped: u32,
}

/// A moving wall's motion as the shaders get it: `Motion` of shaders/common/params.wgsl;
/// built by `GpuMotion::from_case` (crate::cpu::gate_motion).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct GpuMotion {
    pub start: f32,
    /// Time the wall stops (its lift height reached); f32::MAX when it never does.
    pub t_stop: f32,
    pub v0: [f32; 2],
    pub a: [f32; 2],
    /// Time after the start at which the acceleration ends (the top speed reached); f32::MAX
    /// when it never does.
    pub t_top: f32,
    pub _pad: f32,
}

/// A count (the scan's and the reduction's parameter blocks: ScanParams of
/// shaders/common/scan.wgsl, the reduction's n of dt_final.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct Count4 {
    pub n: u32,
    pub _p: [u32; 3],
}

/// The von Karman constant of the wall law and of the damped length kappa y
/// (shaders/common/closure.wgsl).
pub const KAPPA: f32 = 0.41;
/// Van Driest's constant A+ of the damping 1 - exp(-y+/A+) (van Driest 1956).
pub const A_PLUS: f32 = 26.0;
/// Floors of k and eps (docs/physics.md 4f).
pub const K_FLOOR: f32 = 1e-10;
pub const EPS_FLOOR: f32 = 1e-10;
/// Threshold of the free-surface criterion div r < SURFACE_DIV (Lee et al. 2008): the closures'
/// condition at the surface and the surface of every output (crate::analysis).
pub const SURFACE_DIV: f32 = 1.5;
/// Particle kinds (shaders/common/params.wgsl).
pub const FLUID: u32 = 0;
pub const WALL: u32 = 1;
/// A fluid particle that left the domain box: excluded from every pass from then on.
pub const OUT: u32 = 2;
/// Body index of a fixed wall (or of a fluid particle).
pub const NO_BODY: u32 = u32::MAX;
