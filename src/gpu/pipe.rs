//! The pipelines by typed handle: a [`Pipe`] is one pass of the step or of its preparations, in
//! its variant and its form (plain, or with neighbour loads shared by a subgroup on a CPU
//! adapter). The solver builds, holds and dispatches pipelines by it; [`Pipe::name`], the
//! pipeline's name in [`crate::gpu::shaders`] (a shader of shaders/ or a variant of one), is the
//! one place where a pipeline is a string, and tests/shaders.rs holds every shader and variant
//! to exactly one `Pipe`.

use crate::case::ClosureKind;

/// A pipeline. `shared`: the subgroup form of the pass (gpu::shaders::SUBGROUP_SHADERS).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Pipe {
    PeriodicWrap,
    GateMotion,
    /// the cell counts and the out-of-domain flags
    BinCount {
        shared: bool,
    },
    /// after the reorder: the cells and the identity cell list (bin_count with CELLS_ONLY)
    BinCells,
    BinScatter {
        shared: bool,
    },
    BinSortCells,
    /// the scan by levels: each block's sum, then the blocks' offsets added back down
    BinScanLocal,
    BinScanAdd,
    /// the scan in one pass over bin_count's block totals (subgroups)
    BinScanSubgroup,
    /// one particle field into cell order
    BinReorder,
    WallExtrapolation {
        shared: bool,
    },
    DensityRate {
        shared: bool,
    },
    VelocityGradient {
        shared: bool,
    },
    /// the momentum equation; with the continuity equation in the same loop (`density`) and with
    /// the diffusion of k and eps (`diffusion`)
    Forces {
        density: bool,
        diffusion: bool,
        shared: bool,
    },
    WallDistance,
    WallTurbulence,
    /// a closure's eddy-viscosity pass (closure::Entry::pass)
    Closure(ClosureKind),
    TurbulenceUpdate,
    /// the time step from the partials; `Advance` then moves time on (symplectic Euler), `Half`
    /// sets the predictor-corrector's mid-step time
    DtFinal,
    DtFinalAdvance,
    DtFinalHalf,
    TimeAdvance,
    EulerVelocity,
    EulerPosition,
    Predictor,
    Corrector,
    NanCheck,
}

/// How many workgroups a pipeline's dispatch takes.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Size {
    /// One invocation per particle (the neighbour passes)
    Particles,
    /// PER_INVOCATION particles per invocation (the simple per-particle passes)
    Simple,
    /// a given count (the scan's levels)
    Groups(u32),
    One,
}

impl Pipe {
    /// The pipeline's name: its shader's, or its variant's (gpu::shaders::VARIANTS).
    pub fn name(self) -> &'static str {
        use Pipe::*;
        let sub = |shared: bool, plain: &'static str, form: &'static str| if shared { form } else { plain };
        match self {
            PeriodicWrap => "periodic_wrap",
            GateMotion => "gate_motion",
            BinCount { shared } => sub(shared, "bin_count", "bin_count_subgroup"),
            BinCells => "bin_cells",
            BinScatter { shared } => sub(shared, "bin_scatter", "bin_scatter_subgroup"),
            BinSortCells => "bin_sort_cells",
            BinScanLocal => "bin_scan_local",
            BinScanAdd => "bin_scan_add",
            BinScanSubgroup => "bin_scan_subgroup",
            BinReorder => "bin_reorder",
            WallExtrapolation { shared } => sub(shared, "wall_extrapolation", "wall_extrapolation_subgroup"),
            DensityRate { shared } => sub(shared, "density_rate", "density_rate_subgroup"),
            VelocityGradient { shared } => sub(shared, "velocity_gradient", "velocity_gradient_subgroup"),
            Forces { density, diffusion, shared } => match (density, diffusion) {
                (false, false) => sub(shared, "forces", "forces_subgroup"),
                (false, true) => sub(shared, "forces_diffusion", "forces_diffusion_subgroup"),
                (true, false) => sub(shared, "forces_density", "forces_density_subgroup"),
                (true, true) => sub(shared, "forces_density_diffusion", "forces_density_diffusion_subgroup"),
            },
            WallDistance => "wall_distance",
            WallTurbulence => "wall_turbulence",
            Closure(kind) => crate::closure::registry(kind).pass.expect("a closure with a pass"),
            TurbulenceUpdate => "turbulence_update",
            DtFinal => "dt_final",
            DtFinalAdvance => "dt_final_advance",
            DtFinalHalf => "dt_final_half",
            TimeAdvance => "time_advance",
            EulerVelocity => "integrate_euler_velocity",
            EulerPosition => "integrate_euler_position",
            Predictor => "integrate_predictor",
            Corrector => "integrate_corrector",
            NanCheck => "nan_check",
        }
    }

    /// Whether the pipeline uses subgroup operations (built only where the adapter has them).
    pub fn needs_subgroups(self) -> bool {
        use Pipe::*;
        match self {
            BinCount { shared }
            | BinScatter { shared }
            | WallExtrapolation { shared }
            | DensityRate { shared }
            | VelocityGradient { shared }
            | Forces { shared, .. } => shared,
            BinScanSubgroup => true,
            _ => false,
        }
    }

    /// The dispatch's size; None for the scan's passes, whose size is their level's.
    pub fn size(self) -> Option<Size> {
        use Pipe::*;
        match self {
            BinScanLocal | BinScanAdd | BinScanSubgroup => None,
            WallExtrapolation { .. }
            | DensityRate { .. }
            | VelocityGradient { .. }
            | Forces { .. }
            | WallDistance
            | WallTurbulence => Some(Size::Particles),
            DtFinal | DtFinalAdvance | DtFinalHalf | TimeAdvance => Some(Size::One),
            _ => Some(Size::Simple),
        }
    }

    /// Every pipeline: each pass in each variant and form, and every registered closure's pass.
    pub fn every() -> Vec<Pipe> {
        use Pipe::*;
        let mut all = vec![
            PeriodicWrap,
            GateMotion,
            BinCells,
            BinSortCells,
            BinScanLocal,
            BinScanAdd,
            BinScanSubgroup,
            BinReorder,
            WallDistance,
            WallTurbulence,
            TurbulenceUpdate,
            DtFinal,
            DtFinalAdvance,
            DtFinalHalf,
            TimeAdvance,
            EulerVelocity,
            EulerPosition,
            Predictor,
            Corrector,
            NanCheck,
        ];
        for shared in [false, true] {
            all.extend([
                BinCount { shared },
                BinScatter { shared },
                WallExtrapolation { shared },
                DensityRate { shared },
                VelocityGradient { shared },
            ]);
            for density in [false, true] {
                for diffusion in [false, true] {
                    all.push(Forces { density, diffusion, shared });
                }
            }
        }
        all.extend(crate::closure::REGISTRY.iter().filter(|e| e.pass.is_some()).map(|e| Closure(e.kind)));
        all
    }

    /// The pipeline of a name (tests address passes by name).
    pub fn named(name: &str) -> Option<Pipe> {
        Pipe::every().into_iter().find(|p| p.name() == name)
    }
}
