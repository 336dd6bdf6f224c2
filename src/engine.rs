//! Either path behind one face: a state advanced to a time, its snapshot brought to the host,
//! the free surface and the front of a state.

use crate::backend::Backend;
use crate::case::Case;
use crate::cpu::{CpuSolver, Grid};
use crate::error::RunError;
use crate::gpu::solver::GpuSolver;
use crate::layout::SimParams;
use crate::{analysis, checkpoint, cpu, geometry, gpu};
use std::path::PathBuf;

/// Free-surface flags and front position of a state (its grid binned for that state).
pub fn surface_and_front(
    case: &Case,
    prm: &SimParams,
    grid: &Grid,
    ps: &geometry::Particles,
) -> (Vec<bool>, Option<f64>) {
    let (surface, front, ..) = surface_and_fronts(case, prm, grid, ps);
    (surface, front)
}

/// [`surface_and_front`] with the front that also counts splashes landed ahead of the bore
/// ([`analysis::front_position_any`]), and the bulk cluster both fronts were read on.
pub fn surface_and_fronts(
    case: &Case,
    prm: &SimParams,
    grid: &Grid,
    ps: &geometry::Particles,
) -> (Vec<bool>, Option<f64>, Option<f64>, Vec<bool>) {
    let div = analysis::position_divergence(prm, grid, ps);
    let surface: Vec<bool> = (0..ps.len()).map(|i| ps.is_water(i) && div[i] < analysis::SURFACE_DIV).collect();
    let bulk = analysis::bulk_cluster(prm, grid, ps);
    let (layer, x_min) = (case.output.front_layer(), case.output.front_x_min_m);
    let front = analysis::front_position_raised(ps, &bulk, layer, x_min, 2.0 * prm.dr as f64);
    let any = analysis::front_position_any_raised(ps, &bulk, layer, x_min);
    (surface, front, any, bulk)
}

/// A state at an output time, on the host: particles and their cell list.
pub struct HostState {
    pub t: f64,
    pub prm: SimParams,
    pub ps: geometry::Particles,
    pub grid: Grid,
    /// Closure fields (nu_t, k, eps, production, stress_ratio, ...).
    pub fields: Vec<(&'static str, Vec<f32>)>,
}

impl HostState {
    pub fn new(t: f64, prm: SimParams, ps: geometry::Particles) -> HostState {
        let mut grid = Grid::default();
        cpu::bin::bin(&prm, &ps.pos, &ps.kind, &mut grid);
        HostState { t, prm, ps, grid, fields: vec![] }
    }
}

/// Either backend behind one face: advance to a time, report, hand back the state.
pub enum Engine {
    Cpu(Box<CpuSolver>),
    Gpu(Box<GpuSolver>),
}

/// A state on its way to the host.
pub enum Pending {
    Cpu(Box<HostState>),
    Gpu(gpu::solver::Staged),
}

/// Progress seen by a running engine: (simulated time, steps).
pub type Progress<'a> = &'a mut dyn FnMut(f64, u64);

impl Engine {
    pub fn new(case: &Case, backend: Backend) -> Result<Engine, RunError> {
        Ok(match backend {
            Backend::Cpu => Engine::Cpu(Box::new(CpuSolver::new(case))),
            Backend::Gpu => Engine::Gpu(Box::new(GpuSolver::new(case)?)),
            Backend::Auto => return Engine::new(case, backend.resolve_for(case, false)?.backend),
        })
    }

    pub fn adapter(&self) -> String {
        match self {
            Engine::Cpu(_) => "cpu".into(),
            Engine::Gpu(g) => g.ctx.adapter_name(),
        }
    }

    pub fn particles(&self) -> usize {
        match self {
            Engine::Cpu(c) => c.ps.len(),
            Engine::Gpu(g) => g.n,
        }
    }

    /// Two phases: the fluid particles of the air (None for one phase). The phase does not
    /// change, so the particles as built (the GPU solver's template) tell it.
    pub fn air_particles(&self) -> Option<usize> {
        let ps = match self {
            Engine::Cpu(c) => &c.ps,
            Engine::Gpu(g) => g.template(),
        };
        ps.has_air().then(|| ps.phase.iter().filter(|&&p| p == crate::phase::AIR).count())
    }

    /// (t, steps, escaped, dt_min, dt_max)
    pub fn status(&self) -> (f64, u64, usize, f64, f64) {
        match self {
            Engine::Cpu(c) => (c.t, c.step, c.escaped, c.dt_min, c.dt_max),
            Engine::Gpu(g) => {
                let st = g.state();
                let dt_min = if st.dt_min == f32::MAX { 0.0 } else { st.dt_min as f64 };
                (st.t(), st.step as u64, st.escaped as usize, dt_min, st.dt_max as f64)
            }
        }
    }

    /// Advance to `t_out`. On a non-finite field: Err((field, particle)).
    pub fn advance_to(&mut self, t_out: f64, progress: Progress) -> Result<(), (&'static str, usize)> {
        self.advance_until(t_out, progress, &mut |_| false).map(|_| ())
    }

    /// [`Self::advance_to`], asking `stop` at the end of each batch (the CPU path: each step;
    /// the GPU path: each submission) with the steps taken whether to stop there. Ok(true) when
    /// `t_out` was reached, Ok(false) when stopped before it.
    pub fn advance_until(
        &mut self,
        t_out: f64,
        progress: Progress,
        stop: &mut dyn FnMut(u64) -> bool,
    ) -> Result<bool, (&'static str, usize)> {
        match self {
            Engine::Cpu(c) => {
                let eps = 1e-9 * t_out.max(1.0);
                while c.t < t_out - eps {
                    c.advance(t_out - c.t);
                    if c.step % 50 == 0 {
                        if let Some(bad) = c.find_nan() {
                            return Err(bad);
                        }
                        progress(c.t, c.step);
                    }
                    if c.t < t_out - eps && stop(c.step) {
                        return match c.find_nan() {
                            Some(bad) => Err(bad),
                            None => Ok(false),
                        };
                    }
                }
                match c.find_nan() {
                    Some(bad) => Err(bad),
                    None => Ok(true),
                }
            }
            Engine::Gpu(g) => g.run_until(t_out, &mut |st| progress(st.t(), st.step as u64), stop).map(|r| r.1),
        }
    }

    /// The solver's whole state for a checkpoint (see [`checkpoint`]): on the GPU, read back
    /// after the work submitted so far.
    pub fn checkpoint_fields(&self) -> Vec<(String, Vec<u8>)> {
        match self {
            Engine::Cpu(c) => c.checkpoint_fields(),
            Engine::Gpu(g) => g.checkpoint_fields(),
        }
    }

    /// The engine of a case at a checkpoint, on the checkpoint's backend.
    pub fn restore(case: &Case, ck: &checkpoint::Checkpoint) -> Result<Engine, RunError> {
        Ok(match ck.header.backend {
            Backend::Gpu => {
                let mut g = GpuSolver::new(case)?;
                if g.n != ck.header.particles {
                    return Err(RunError::Resume {
                        dir: PathBuf::new(),
                        message: format!(
                            "the checkpoint holds {} particles, the case builds {}",
                            ck.header.particles, g.n
                        ),
                    });
                }
                g.restore_fields(ck).map_err(|message| RunError::Resume { dir: PathBuf::new(), message })?;
                Engine::Gpu(Box::new(g))
            }
            _ => Engine::Cpu(Box::new(
                CpuSolver::restore(case, ck).map_err(|message| RunError::Resume { dir: PathBuf::new(), message })?,
            )),
        })
    }

    /// The current state on the host.
    pub fn host_state(&mut self) -> HostState {
        let p = self.begin_output();
        self.finish_output(p)
    }

    /// Start taking the current state to the host: on the GPU a copy into staging buffers that
    /// is mapped while the solver goes on ([`Engine::start_towards`]); on the CPU a copy.
    pub fn begin_output(&mut self) -> Pending {
        match self {
            Engine::Cpu(c) => {
                // in the input order, binned again for it
                let (ps, fields) = c.snapshot();
                Pending::Cpu(Box::new(HostState { fields, ..HostState::new(c.t, c.prm, ps) }))
            }
            Engine::Gpu(g) => Pending::Gpu(g.stage()),
        }
    }

    /// [`Self::begin_output`] with the state of a checkpoint: on the CPU here (a copy), on the
    /// GPU copied with the snapshot's buffers in one submission and handed back by
    /// [`Self::finish_output_checkpointed`], so that the device need not stop for it.
    #[allow(clippy::type_complexity)]
    pub fn begin_output_checkpointed(&mut self) -> (Pending, Option<Vec<(String, Vec<u8>)>>) {
        match self {
            Engine::Cpu(_) => {
                let fields = self.checkpoint_fields();
                (self.begin_output(), Some(fields))
            }
            Engine::Gpu(g) => (Pending::Gpu(g.stage_with(true)), None),
        }
    }

    /// [`Self::finish_output`], with the checkpoint's state where it was staged on the GPU.
    #[allow(clippy::type_complexity)]
    pub fn finish_output_checkpointed(&self, p: Pending) -> (HostState, Option<Vec<(String, Vec<u8>)>>) {
        match (self, p) {
            (Engine::Gpu(g), Pending::Gpu(s)) => {
                let (t, ps, fields, ck) = g.finish_with(s);
                let mut h = HostState::new(t, g.prm, ps);
                h.fields = fields;
                (h, ck)
            }
            (e, p) => (e.finish_output(p), None),
        }
    }

    /// Set off towards the next output time without waiting (GPU: the first batch of steps is
    /// submitted, so the device computes while the host writes the outputs of the last one).
    pub fn start_towards(&mut self, t_next: f64) {
        if let Engine::Gpu(g) = self {
            g.start_towards(t_next, 8);
        }
    }

    /// The state of a [`Engine::begin_output`] on the host.
    pub fn finish_output(&self, p: Pending) -> HostState {
        match (self, p) {
            (_, Pending::Cpu(h)) => *h,
            (Engine::Gpu(g), Pending::Gpu(s)) => {
                let (t, ps, fields) = g.finish(s);
                let mut h = HostState::new(t, g.prm, ps);
                h.fields = fields;
                h
            }
            (Engine::Cpu(_), Pending::Gpu(_)) => unreachable!("a GPU snapshot on the CPU engine"),
        }
    }
}
