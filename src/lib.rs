//! remous: 2D weakly-compressible SPH for turbulent free-surface flows, with five RANS
//! closures, on the GPU (WGSL compute shaders through wgpu) or on the CPU (their Rust twins).
//!
//! The library's path is a [`case::Case`] (a TOML case file, checked) -> [`run`] -> the run
//! folder (VTU snapshots with their .pvd index, PNG frames, CSV series and run.json), whose
//! [`RunSummary`] comes back. [`Engine`] steps either path by hand, [`output::vtu::read_vtu`]
//! reads a snapshot back, and [`validate::validate`] runs a validation suite.
//!
//! ```
//! use remous::case::{Case, Overrides};
//! use remous::{run, Backend, RunOptions};
//!
//! // still water in a small tank, 10 cm deep, to t = 0.05 s
//! let src = r#"
//! [case]
//! version = 1
//! name = "tank"
//! t_end_s = 0.05
//! [domain]
//! min_m = [-0.05, -0.05]
//! max_m = [0.25, 0.2]
//! [fluid]
//! c0_m_s = 10.0
//! [numerics]
//! dr_m = 0.01
//! [output]
//! interval_s = 0.025
//! formats = ["vtu", "csv"]
//! [[fluid_block]]
//! min_m = [0.0, 0.0]
//! max_m = [0.2, 0.1]
//! hydrostatic = true
//! [[wall]]
//! type = "box"
//! min_m = [0.0, 0.0]
//! max_m = [0.2, 0.15]
//! faces = ["left", "right", "bottom"]
//! "#;
//! let case = Case::parse(src, "tank.toml", &Overrides::default())?;
//! let out = std::env::temp_dir().join("remous-doc-example");
//! let opts = RunOptions { force: true, ..RunOptions::new(&out, Backend::Cpu) };
//! let summary = run(&case, &opts)?;
//! assert_eq!(summary.status, "completed");
//! assert_eq!(summary.snapshots, 3); // t = 0, 0.025, 0.05 s
//! let last = remous::output::vtu::read_vtu(&out.join("particles_0002.vtu"))?;
//! assert_eq!(last.points, summary.particles);
//! let pressure = last.array("pressure").expect("every snapshot has the pressure");
//! assert!(pressure.iter().all(|p| p.is_finite()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod analysis;
pub mod atomic;
pub mod auto;
pub mod backend;
pub mod bench;
pub mod case;
pub mod checkpoint;
pub mod closure;
pub mod cpu;
pub mod geometry;
pub mod gpu;
pub mod host;
pub mod kernel;
pub mod output;
pub mod params;
pub mod signals;
pub mod step;
pub mod sweep;
pub mod validate;

use case::Case;
use cpu::{CpuSolver, Grid};
use gpu::solver::GpuSolver;
use output::csv::{SeriesWriter, SurfaceWriter};
use output::png::PngWriter;
use output::vtu::VtuWriter;
use output::{Snapshot, SnapshotWriter};
use params::SimParams;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use backend::Backend;

/// The path a run takes and why: what [`Backend::resolve`] makes of a requested backend.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BackendChoice {
    /// [`Backend::Cpu`] or [`Backend::Gpu`], never `Auto`.
    pub backend: Backend,
    pub requested: Backend,
    pub reason: String,
    /// How `auto` weighed a software adapter against the CPU path: the figures it used.
    pub basis: Option<auto::Basis>,
}

impl Backend {
    /// Settle `auto` for `case` ([`auto::choose`]: a real GPU, else the faster of the CPU path
    /// and a software adapter for this run, from cached figures or, where `may_probe`, a short
    /// probe); `cpu` and `gpu` stay as asked.
    pub fn resolve_for(self, case: &Case, may_probe: bool) -> Result<BackendChoice, RunError> {
        match self {
            Backend::Auto => auto::choose(case, may_probe),
            b => Ok(b.resolve()),
        }
    }

    /// [`Self::resolve_for`] without a case: `auto` by the adapter's kind alone (a real GPU, else
    /// the CPU path); `cpu` and `gpu` stay as asked.
    pub fn resolve(self) -> BackendChoice {
        match self {
            Backend::Auto => choose_auto(auto::AdapterFacts::best().as_ref()),
            b => BackendChoice { backend: b, requested: b, reason: "asked for".into(), basis: None },
        }
    }
}

/// What `auto` picks knowing only the best adapter, if any: the GPU path on a real GPU
/// (discrete, integrated or virtual), else the CPU path. A run refines this for a software
/// adapter with figures for its own size ([`auto::choose`]).
pub fn choose_auto(best: Option<&auto::AdapterFacts>) -> BackendChoice {
    let run = auto::RunFacts { particles: 0, settings: String::new(), steps_estimate: 0 };
    match auto::decide(best, None, &run, false) {
        auto::Decision::Take(c) => {
            let mut c = *c;
            if c.basis.is_some() {
                c.reason = format!(
                    "only a software adapter found ({}): per run, the faster of it and the CPU path where figures are \
                     cached or a probe is worth it, else the CPU path",
                    best.map_or("", |a| a.name.as_str())
                );
                c.basis = None;
            }
            c
        }
        auto::Decision::Probe => unreachable!("no probe without a run"),
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("output folder {0} exists and is not empty (pass --force to overwrite)")]
    OutputExists(PathBuf),
    #[error("output folder {0} holds files other than a remous validate report; choose another --out")]
    NotAReport(PathBuf),
    #[error(transparent)]
    Gpu(#[from] gpu::context::GpuError),
    #[error("the time step collapsed to 0 at t = {t:.6} s (step {step}) before the output time {t_out} s")]
    Stalled { t: f64, step: u64, t_out: f64 },
    #[error("non-finite {field} at step {step}, t = {t:.6} s (particle {particle}); last good snapshot written as {snapshot}")]
    NonFinite { field: &'static str, step: u64, t: f64, particle: usize, snapshot: String },
    // `err` rather than `source`, so that a printed error chain names the cause once
    #[error("i/o error in {path}: {err}")]
    Io { path: PathBuf, err: std::io::Error },
    #[error("interrupted by {} at step {step}, t = {t:.6} s; checkpoint written, go on with: remous run --resume {}", signals::name(*signal), dir.display())]
    Interrupted { signal: i32, step: u64, t: f64, dir: PathBuf },
    #[error(transparent)]
    Checkpoint(#[from] checkpoint::CheckpointError),
    #[error("cannot resume {dir}: {message}")]
    Resume { dir: PathBuf, message: String },
    #[error("{dir}: {message}")]
    FromSweep { dir: PathBuf, message: String },
    #[error("no runs recorded in {0}: --report-only renders the report of runs made before (run the suite without it first)")]
    NothingRecorded(PathBuf),
    #[error("--continue refuses {dir}: it holds {what}; --continue resumes, skips or starts over only this case's run (choose another --out, or pass --force to start afresh there)")]
    ContinueRefused { dir: PathBuf, what: String },
}

impl RunError {
    /// The exit status the command line gives this error: 2 for input refused (an existing
    /// folder, a bad or mismatched checkpoint), 128 + the signal for an interruption, 1 else.
    pub fn exit_code(&self) -> u8 {
        match self {
            RunError::OutputExists(_)
            | RunError::NotAReport(_)
            | RunError::Checkpoint(_)
            | RunError::Resume { .. }
            | RunError::FromSweep { .. }
            | RunError::ContinueRefused { .. }
            | RunError::NothingRecorded(_) => 2,
            RunError::Interrupted { signal, .. } => (128 + signal) as u8,
            _ => 1,
        }
    }
}

/// How a run is carried out.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    pub backend: Backend,
    pub force: bool,
    /// Show a progress bar (only drawn when stderr is a terminal).
    pub progress: bool,
    /// Case file path, recorded in run.json.
    pub case_file: Option<PathBuf>,
    /// The command-line overrides the case was read with (recorded in the checkpoint, so that
    /// a resume can tell whether the case file changed).
    pub overrides: case::Overrides,
    /// Also write a checkpoint every so many seconds of wall time (one is written at every
    /// output time).
    pub checkpoint_every_s: Option<f64>,
}

impl RunOptions {
    /// Options for a run into `out_dir` on `backend`, with no progress bar.
    pub fn new(out_dir: impl Into<PathBuf>, backend: Backend) -> RunOptions {
        RunOptions {
            out_dir: out_dir.into(),
            backend,
            force: false,
            progress: false,
            case_file: None,
            overrides: case::Overrides::default(),
            checkpoint_every_s: None,
        }
    }
}

/// What run.json holds.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RunSummary {
    pub case: String,
    pub case_file: Option<String>,
    pub version: String,
    pub case_version: u32,
    /// The path the run took (cpu or gpu).
    pub backend: Backend,
    /// The backend asked for (auto, cpu or gpu) and why `backend` was taken.
    pub backend_requested: Backend,
    pub backend_reason: String,
    /// Where `auto` weighed a software adapter against the CPU path: the figures it used
    /// (probed now, cached or interpolated) and the probe's seconds; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub backend_basis: Option<auto::Basis>,
    pub adapter: String,
    pub closure: String,
    /// Every constant of the closure in force (L_m, C_mu, sigmas, k0, eps0, the wall
    /// function's, ...): case::Closure::in_force.
    pub closure_constants: serde_json::Map<String, serde_json::Value>,
    pub kernel: String,
    pub integrator: String,
    pub density_diffusion: String,
    pub dr_m: f64,
    /// The neighbour grid's cells per support radius along x and y (numerics.cell_reach,
    /// cell_reach_y): it sets the order of every sum, so results differ by rounding between grids.
    pub cell_reach: u32,
    pub cell_reach_y: u32,
    pub particles: usize,
    pub fluid_particles: usize,
    pub wall_particles: usize,
    pub t_end_s: f64,
    pub t_reached_s: f64,
    pub steps: u64,
    pub dt_min: f64,
    pub dt_max: f64,
    pub wall_time_s: f64,
    pub particle_steps_per_second: f64,
    pub escaped_particles: usize,
    /// The largest Mach number |u| / c0 of the fluid at the output times (warned of above
    /// [`MACH_WARN`]).
    pub mach_max: f64,
    /// The case's artificial speed of sound (m/s).
    pub c0_m_s: f64,
    pub snapshots: usize,
    /// "running" while it runs, then "completed", "interrupted" or `"failed: <why>"`.
    pub status: String,
    /// The signals that stopped the run before, each resumed since (and the last, when the
    /// status is "interrupted").
    pub interruptions: Vec<checkpoint::Interruption>,
    /// The fingerprint of the case in force (checkpoint::case_hash).
    pub case_hash: String,
    /// The machine and process of the run's last part (a run.json still "running" whose
    /// process is gone was killed).
    pub host: String,
    pub pid: u32,
    /// The processor, threads and system of the run's last part ([`host::machine`]).
    pub machine: String,
}

impl RunSummary {
    /// Where the run stands: the engine's (t, step, escaped, dt_min, dt_max) and the wall time.
    fn reached(&mut self, st: (f64, u64, usize, f64, f64), wall_time_s: f64) {
        let (t, steps, escaped, dt_min, dt_max) = st;
        (self.t_reached_s, self.steps, self.escaped_particles, self.dt_min, self.dt_max) =
            (t, steps, escaped, dt_min, dt_max);
        self.wall_time_s = wall_time_s;
        self.particle_steps_per_second = self.particles as f64 * steps as f64 / wall_time_s.max(1e-9);
    }
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |err| RunError::Io { path: path.to_path_buf(), err }
}

/// Prepare the output folder: refuse a non-empty one unless `force`.
pub fn prepare_out_dir(dir: &Path, force: bool) -> Result<(), RunError> {
    if dir.exists() {
        let non_empty = std::fs::read_dir(dir).map_err(io_err(dir))?.next().is_some();
        if non_empty && !force {
            return Err(RunError::OutputExists(dir.to_path_buf()));
        }
        if non_empty {
            for e in std::fs::read_dir(dir).map_err(io_err(dir))? {
                let p = e.map_err(io_err(dir))?.path();
                let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
                let ours = name == "run.json"
                    || name == checkpoint::FILE_NAME
                    || (name.starts_with('.') && name.ends_with(".tmp"))
                    || name == "particles.pvd"
                    || ["particles_", "frame_", "surface_"].iter().any(|s| name.starts_with(s))
                    || ["front.csv", "energy.csv", "probes.csv"].contains(&name);
                if ours && p.is_file() {
                    std::fs::remove_file(&p).map_err(io_err(&p))?;
                }
            }
        }
    }
    std::fs::create_dir_all(dir).map_err(io_err(dir))
}

/// What `remous run --continue` does with an output folder ([`continue_in`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Continue {
    /// The folder holds this case's checkpoint: go on from it.
    Resume,
    /// The folder holds this case's completed run: nothing to do.
    Done,
    /// The folder is missing, empty, or holds this case's unfinished run without a checkpoint:
    /// start afresh (over that run's own files).
    Start,
}

/// What `--continue` does with `dir` for `case`; anything but this case's run refused
/// ([`RunError::ContinueRefused`], exit 2): another case's checkpoint or run, or files that are
/// not a run's.
pub fn continue_in(dir: &Path, case: &Case) -> Result<Continue, RunError> {
    let refuse = |what: String| RunError::ContinueRefused { dir: dir.to_path_buf(), what };
    let mut entries: Vec<String> = match std::fs::read_dir(dir) {
        Ok(d) => d.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Continue::Start),
        Err(e) => return Err(RunError::Io { path: dir.to_path_buf(), err: e }),
    };
    if entries.is_empty() {
        return Ok(Continue::Start);
    }
    entries.sort();
    let hash = checkpoint::case_hash(case);
    let ck_path = dir.join(checkpoint::FILE_NAME);
    if ck_path.exists() {
        let ck = checkpoint::Checkpoint::read(&ck_path)
            .map_err(|e| refuse(format!("a checkpoint that cannot be read ({e})")))?;
        return if ck.header.case_hash == hash {
            Ok(Continue::Resume)
        } else {
            Err(refuse(format!(
                "a checkpoint of another case (`{}`, case_hash {})",
                ck.header.case.case.name, ck.header.case_hash
            )))
        };
    }
    let run: Option<serde_json::Value> =
        std::fs::read_to_string(dir.join("run.json")).ok().and_then(|t| serde_json::from_str(&t).ok());
    let Some(run) = run else {
        let shown: Vec<&str> = entries.iter().take(3).map(String::as_str).collect();
        let more = if entries.len() > 3 { format!(" and {} more", entries.len() - 3) } else { String::new() };
        return Err(refuse(format!("files that are not a remous run's ({}{more}; no run.json)", shown.join(", "))));
    };
    let status = run["status"].as_str().unwrap_or("?");
    if run["case_hash"] != hash.as_str() {
        let name = run["case"].as_str().unwrap_or("?");
        return Err(refuse(format!("a run of another case (`{name}`, {status})")));
    }
    Ok(if status == "completed" { Continue::Done } else { Continue::Start })
}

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
    let surface: Vec<bool> =
        (0..ps.len()).map(|i| ps.kind[i] == geometry::FLUID && div[i] < analysis::SURFACE_DIV).collect();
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

/// What a run's checkpoints carry for its driver ([`run`]): the writers' states, the
/// snapshots written, the largest Mach number so far.
#[derive(serde::Serialize, serde::Deserialize)]
struct RunDriver {
    writers: Vec<serde_json::Value>,
    snapshots: usize,
    #[serde(default)]
    mach_max: f64,
}

/// The Mach number above which a run is warned of: the weakly-compressible model's density
/// errors grow as Ma^2, about 1 % at 0.1 (Monaghan 1994).
pub const MACH_WARN: f64 = 0.1;

/// The largest |u| / c0 of the bulk's fluid particles (`bulk`: [`analysis::bulk_cluster`]):
/// spray and drops thrown clear of the flow, which leave the weakly-compressible model's range
/// first and alone, do not count.
pub fn mach(ps: &geometry::Particles, bulk: &[bool], c0: f64) -> f64 {
    (0..ps.len())
        .filter(|&i| ps.kind[i] == geometry::FLUID && bulk[i])
        .map(|i| (ps.vel[i][0] as f64).hypot(ps.vel[i][1] as f64))
        .fold(0.0, f64::max)
        / c0
}

fn write_summary(dir: &Path, summary: &RunSummary) -> Result<(), RunError> {
    let json = serde_json::to_string_pretty(summary).expect("summary serialises");
    let path = dir.join("run.json");
    atomic::write_atomic(&path, (json + "\n").as_bytes()).map_err(io_err(&path))
}

fn new_summary(case: &Case, opts: &RunOptions, choice: &BackendChoice, engine: &Engine) -> RunSummary {
    let ps0 = geometry::build(case);
    RunSummary {
        case: case.case.name.clone(),
        case_file: opts.case_file.as_ref().map(|p| p.display().to_string()),
        version: env!("CARGO_PKG_VERSION").to_string(),
        case_version: case.case.version,
        backend: choice.backend,
        backend_requested: choice.requested,
        backend_reason: choice.reason.clone(),
        backend_basis: choice.basis.clone(),
        adapter: engine.adapter(),
        closure: case.closure.kind.name().into(),
        closure_constants: case.closure.in_force(case),
        kernel: case.numerics.kernel.name().into(),
        integrator: case.numerics.integrator.name().into(),
        density_diffusion: case.numerics.density_diffusion.name().into(),
        dr_m: case.numerics.dr_m,
        cell_reach: case.numerics.cell_reach,
        cell_reach_y: case.numerics.reach_y(),
        particles: engine.particles(),
        fluid_particles: ps0.count(geometry::FLUID),
        wall_particles: ps0.count(geometry::WALL),
        t_end_s: case.case.t_end_s,
        t_reached_s: 0.0,
        steps: 0,
        dt_min: 0.0,
        dt_max: 0.0,
        wall_time_s: 0.0,
        particle_steps_per_second: 0.0,
        escaped_particles: 0,
        mach_max: 0.0,
        c0_m_s: case.fluid.c0_m_s,
        snapshots: 0,
        status: "running".into(),
        interruptions: vec![],
        case_hash: checkpoint::case_hash(case),
        host: host::hostname(),
        pid: std::process::id(),
        machine: host::machine(),
    }
}

/// Run a checked case to its end time, writing every output into `opts.out_dir`: run.json
/// first (status "running"), a checkpoint at every output time (and every
/// `opts.checkpoint_every_s` of wall time), run.json again at the end. A first SIGINT or SIGTERM
/// (with [`signals::install`]) stops it at the end of the batch in flight with a checkpoint:
/// [`RunError::Interrupted`], and [`resume`] goes on from there.
pub fn run(case: &Case, opts: &RunOptions) -> Result<RunSummary, RunError> {
    // open the backend before touching the output folder: a run that cannot start writes nothing
    // (and a folder that will be refused is refused before `auto` probes anything)
    if !opts.force && std::fs::read_dir(&opts.out_dir).is_ok_and(|mut d| d.next().is_some()) {
        return Err(RunError::OutputExists(opts.out_dir.clone()));
    }
    let choice = opts.backend.resolve_for(case, true)?;
    if choice.requested == Backend::Auto && opts.progress {
        eprintln!("backend auto: {} ({})", choice.backend.name(), choice.reason);
    }
    let mut engine = Engine::new(case, choice.backend)?;
    if let Engine::Gpu(g) = &engine {
        if gpu::context::is_software(&g.ctx.info) {
            eprintln!("note: running on the software adapter {} (no GPU found)", g.ctx.adapter_name());
        }
    }
    prepare_out_dir(&opts.out_dir, opts.force)?;
    let dir = opts.out_dir.as_path();
    let mut summary = new_summary(case, opts, &choice, &engine);
    write_summary(dir, &summary)?;
    let mut writers = make_writers(case, dir, None)?;
    let part = Part { index: 0, wall_before: 0.0, overrides: opts.overrides.clone() };
    drive(case, opts, &mut engine, &mut summary, dir, &mut writers, part)
}

/// Go on with the interrupted (or killed) run in `dir` from its checkpoint, with the case
/// recorded there: the outputs come out as an uninterrupted run's, byte for byte, on the same
/// backend and adapter. A case file changed since is refused (naming what changed) unless
/// `opts.force`; the checkpoint's backend is taken (`opts.backend` must be it or auto).
pub fn resume(dir: &Path, opts: &RunOptions) -> Result<RunSummary, RunError> {
    let ck_path = dir.join(checkpoint::FILE_NAME);
    let refuse = |message: String| RunError::Resume { dir: dir.to_path_buf(), message };
    if !ck_path.exists() {
        let status = std::fs::read_to_string(dir.join("run.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v.get("status").and_then(|s| s.as_str()).map(str::to_string));
        return Err(refuse(match status {
            Some(s) if s == "completed" => "the run is complete (run.json: completed); nothing to resume".into(),
            Some(s) => format!("no {} there (run.json: {s})", checkpoint::FILE_NAME),
            None => format!("no {} there: not a remous run folder", checkpoint::FILE_NAME),
        }));
    }
    let ck = checkpoint::Checkpoint::read(&ck_path)?;
    let h = &ck.header;
    // what a killed run was writing (`.name.tmp`): never an output, rewritten from here on
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.ends_with(".tmp") {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    let case = h.case.clone();
    if checkpoint::case_hash(&case) != h.case_hash {
        return Err(refuse("the checkpoint's case does not match its own fingerprint".into()));
    }
    if h.version != env!("CARGO_PKG_VERSION") {
        return Err(refuse(format!(
            "the checkpoint was written by remous {}, this is {}",
            h.version,
            env!("CARGO_PKG_VERSION")
        )));
    }
    // the case file as it is now, read with the same overrides
    let overrides: case::Overrides = serde_json::from_value(h.driver["overrides"].clone()).unwrap_or_default();
    if let Some(file) = &h.case_file {
        match Case::load(Path::new(file), &overrides) {
            Ok(now) => {
                let changed = checkpoint::differing_keys(
                    &serde_json::to_value(&case).expect("case"),
                    &serde_json::to_value(&now).expect("case"),
                );
                if !changed.is_empty() && !opts.force {
                    return Err(refuse(format!(
                        "{file} changed since the run started ({}); pass --force to go on with the recorded case",
                        changed.join(", ")
                    )));
                }
                if !changed.is_empty() {
                    eprintln!("note: {file} changed ({}); going on with the recorded case", changed.join(", "));
                }
            }
            Err(e) if !opts.force => {
                return Err(refuse(format!(
                    "{file} no longer reads as the case ({e}); pass --force to go on with the recorded case"
                )))
            }
            Err(_) => {}
        }
    }
    if opts.backend != Backend::Auto && opts.backend != h.backend {
        return Err(refuse(format!(
            "the checkpoint is of the {} path; it resumes on that path only",
            h.backend.name()
        )));
    }
    let choice = BackendChoice {
        backend: h.backend,
        requested: opts.backend,
        reason: format!("resumed on the checkpoint's path ({})", h.backend.name()),
        basis: None,
    };
    let mut engine = Engine::restore(&case, &ck).map_err(|e| match e {
        RunError::Resume { message, .. } => refuse(message),
        e => e,
    })?;
    if engine.adapter() != h.adapter {
        eprintln!(
            "note: the checkpoint was written on {}, this is {}: the outputs will not match an uninterrupted run's bit for bit",
            h.adapter,
            engine.adapter()
        );
    }
    let driver: RunDriver = serde_json::from_value(h.driver["run"].clone())
        .map_err(|e| refuse(format!("the checkpoint's run state does not parse: {e}")))?;
    let mut ropts = opts.clone();
    ropts.case_file = h.case_file.as_ref().map(PathBuf::from);
    let mut summary = new_summary(&case, &ropts, &choice, &engine);
    summary.interruptions = h.interruptions.clone();
    // run.json still saying "running" with no live process: a hard stop (kill -9, a second
    // signal, a lost machine) after the checkpoint's step, which no signal handler recorded
    let before: Option<serde_json::Value> =
        std::fs::read_to_string(dir.join("run.json")).ok().and_then(|t| serde_json::from_str(&t).ok());
    if let Some(js) = before {
        let alive = js["host"].as_str() == Some(host::hostname().as_str())
            && js["pid"]
                .as_u64()
                .is_some_and(|p| p != std::process::id() as u64 && unsafe { libc::kill(p as libc::pid_t, 0) } == 0);
        if js["status"] == "running" && !alive {
            summary.interruptions.push(checkpoint::Interruption {
                signal: "hard stop (no signal recorded; found at resume)".into(),
                step: h.step,
                t_s: h.t,
            });
        }
    }
    summary.snapshots = driver.snapshots;
    summary.mach_max = driver.mach_max;
    write_summary(dir, &summary)?;
    let mut writers = make_writers(&case, dir, Some(&driver.writers))?;
    eprintln!("resuming {} at step {}, t = {:.6} s", dir.display(), h.step, h.t);
    let part = Part { index: h.next_output, wall_before: h.wall_time_s, overrides };
    drive(&case, &ropts, &mut engine, &mut summary, dir, &mut writers, part)
}

/// Where a part of a run starts: the next output's index, the wall time spent before.
struct Part {
    index: usize,
    wall_before: f64,
    overrides: case::Overrides,
}

fn make_writers(
    case: &Case,
    dir: &Path,
    states: Option<&[serde_json::Value]>,
) -> Result<Vec<Box<dyn SnapshotWriter>>, RunError> {
    let mut writers: Vec<Box<dyn SnapshotWriter>> = vec![];
    for f in &case.output.formats {
        match f {
            case::Format::Vtu => writers.push(Box::new(VtuWriter::new(case.output.vtu_encoding.unwrap_or_default()))),
            case::Format::Png => writers.push(Box::new(PngWriter {
                width: case.output.png_width_px,
                speed_max: case.output.png_speed_max_m_s as f32,
            })),
            case::Format::Csv => writers.push(Box::new(SurfaceWriter)),
        }
    }
    let probes = case.output.probes_m.clone();
    match states {
        None => writers.push(Box::new(SeriesWriter::create(dir, probes).map_err(io_err(dir))?)),
        Some(states) => {
            if states.len() != writers.len() + 1 {
                return Err(RunError::Resume {
                    dir: dir.to_path_buf(),
                    message: "the checkpoint's writers do not match the case's outputs".into(),
                });
            }
            for (w, s) in writers.iter_mut().zip(states) {
                w.restore(dir, s).map_err(io_err(dir))?;
            }
            // the series exist: opened where the checkpoint left them, not created afresh
            let last = &states[states.len() - 1];
            writers.push(Box::new(SeriesWriter::reopen(dir, probes, last).map_err(io_err(dir))?));
        }
    }
    Ok(writers)
}

/// The run's loop from `part.index` on, and its end: run.json rewritten with the status, the
/// checkpoint removed once the run is complete.
fn drive(
    case: &Case,
    opts: &RunOptions,
    engine: &mut Engine,
    summary: &mut RunSummary,
    dir: &Path,
    writers: &mut [Box<dyn SnapshotWriter>],
    part: Part,
) -> Result<RunSummary, RunError> {
    let start = Instant::now();
    let wall_before = part.wall_before;
    let result = run_loop(case, opts, engine, summary, dir, writers, part, start);
    summary.reached(engine.status(), wall_before + start.elapsed().as_secs_f64());
    summary.status = match &result {
        Ok(()) => "completed".into(),
        Err(RunError::Interrupted { .. }) => "interrupted".into(),
        Err(e) => format!("failed: {e}"),
    };
    // a failure to record the end must not hide the failure that ended the run
    let wrote = write_summary(dir, summary);
    result?;
    wrote?;
    let ck = dir.join(checkpoint::FILE_NAME);
    if ck.exists() {
        std::fs::remove_file(&ck).map_err(io_err(&ck))?;
    }
    Ok(summary.clone())
}

#[allow(clippy::too_many_arguments)]
fn run_loop(
    case: &Case,
    opts: &RunOptions,
    engine: &mut Engine,
    sum: &mut RunSummary,
    dir: &Path,
    writers: &mut [Box<dyn SnapshotWriter>],
    part: Part,
    start: Instant,
) -> Result<(), RunError> {
    let t_end = case.case.t_end_s;
    let pb = if opts.progress {
        indicatif::ProgressBar::with_draw_target(Some((t_end * 1e6) as u64), indicatif::ProgressDrawTarget::stderr())
    } else {
        indicatif::ProgressBar::hidden()
    };
    pb.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {percent:>3}% {msg} ETA {eta}").expect("valid template"),
    );
    let (_, step0, ..) = engine.status();
    let mut progress = |t: f64, step: u64| {
        pb.set_position((t * 1e6) as u64);
        let rate = (step - step0) as f64 / start.elapsed().as_secs_f64().max(1e-9);
        pb.set_message(format!("t = {t:.4} s, step {step}, {rate:.0} steps/s"));
    };
    let ck_path = dir.join(checkpoint::FILE_NAME);
    let case_hash = checkpoint::case_hash(case);
    // a checkpoint of the engine's state now (fields read beforehand), `next` the next output
    type Status = (f64, u64, usize, f64, f64);
    let header = |st: Status, sum: &RunSummary, next: usize, writers: &[Box<dyn SnapshotWriter>]| {
        let (t, step, escaped, dt_min, dt_max) = st;
        let run = RunDriver {
            writers: writers.iter().map(|w| w.state()).collect(),
            snapshots: sum.snapshots,
            mach_max: sum.mach_max,
        };
        checkpoint::Header {
            version: env!("CARGO_PKG_VERSION").into(),
            case: case.clone(),
            case_hash: case_hash.clone(),
            case_file: opts.case_file.as_ref().map(|p| p.display().to_string()),
            backend: sum.backend,
            adapter: sum.adapter.clone(),
            particles: sum.particles,
            t,
            step,
            escaped,
            dt_min,
            dt_max,
            next_output: next,
            wall_time_s: part.wall_before + start.elapsed().as_secs_f64(),
            interruptions: sum.interruptions.clone(),
            driver: serde_json::json!({ "run": run, "overrides": part.overrides }),
        }
    };
    let write_ck = |ck: checkpoint::Checkpoint| ck.write(&ck_path).map_err(io_err(&ck_path));
    let every = opts.checkpoint_every_s.filter(|s| *s > 0.0);
    let mut last_ck = Instant::now();
    let mut last_good: Option<HostState> = None;
    let times = case.output_times();
    let interrupted = |sum: &mut RunSummary, st: Status, sig: i32| {
        let (t, step, ..) = st;
        sum.interruptions.push(checkpoint::Interruption { signal: signals::name(sig).into(), step, t_s: t });
        RunError::Interrupted { signal: sig, step, t, dir: dir.to_path_buf() }
    };
    for index in part.index..times.len() {
        let t_out = times[index];
        loop {
            let mut stop = |step: u64| {
                signals::fault_step(step);
                signals::requested().is_some() || every.is_some_and(|s| last_ck.elapsed().as_secs_f64() >= s)
            };
            match engine.advance_until(t_out, &mut progress, &mut stop) {
                Ok(true) => break,
                Ok(false) => {
                    // a signal, or a checkpoint due by wall time, between two output times
                    let st = engine.status();
                    let fields = engine.checkpoint_fields();
                    let sig = signals::requested();
                    let err = sig.map(|sig| interrupted(sum, st, sig));
                    write_ck(checkpoint::Checkpoint { header: header(st, sum, index, writers), fields })?;
                    last_ck = Instant::now();
                    if let Some(err) = err {
                        pb.finish_and_clear();
                        return Err(err);
                    }
                }
                Err((field, particle)) => {
                    pb.finish_and_clear();
                    let (t, step, ..) = engine.status();
                    let snapshot = match &last_good {
                        Some(h) => {
                            let (surface, front) = surface_and_front(case, &h.prm, &h.grid, &h.ps);
                            let snap = Snapshot {
                                index,
                                t: h.t,
                                prm: &h.prm,
                                ps: &h.ps,
                                surface: &surface,
                                front,
                                fields: vec![],
                            };
                            let name = "particles_last_good.vtu".to_string();
                            let enc = case.output.vtu_encoding.unwrap_or_default();
                            match output::vtu::write_vtu(&dir.join(&name), &snap, enc) {
                                Ok(()) => format!("{name} (t = {:.6} s)", h.t),
                                Err(_) => "nothing (write failed)".into(),
                            }
                        }
                        None => "nothing (no good state yet)".into(),
                    };
                    return Err(RunError::NonFinite { field, step, t, particle, snapshot });
                }
            }
        }
        let st = engine.status();
        let (t, step, ..) = st;
        if t < t_out - 1e-6 * t_out.max(1.0) {
            pb.finish_and_clear();
            return Err(RunError::Stalled { t, step, t_out });
        }
        // the state of this output time for its checkpoint, read before the GPU sets off
        // towards the next one; the next steps then run while the snapshot is written
        let (pending, ck_now) = engine.begin_output_checkpointed();
        if let Some(&next) = times.get(index + 1) {
            engine.start_towards(next);
        }
        let (h, ck_staged) = engine.finish_output_checkpointed(pending);
        let fields = ck_now.or(ck_staged).expect("a checkpoint's state from one path or the other");
        let (surface, mut front, _, bulk) = surface_and_fronts(case, &h.prm, &h.grid, &h.ps);
        if index == 0 && front.is_none() {
            // before the flow has passed `front_x_min_m`: the front of the water as it stands
            front =
                analysis::front_position_raised(&h.ps, &bulk, case.output.front_layer(), None, 2.0 * h.prm.dr as f64);
        }
        sum.mach_max = sum.mach_max.max(mach(&h.ps, &bulk, h.prm.c0 as f64));
        let snap =
            Snapshot { index, t: h.t, prm: &h.prm, ps: &h.ps, surface: &surface, front, fields: h.fields.clone() };
        for w in writers.iter_mut() {
            if let Err(e) = w.write(dir, &snap) {
                pb.finish_and_clear();
                return Err(RunError::Io { path: dir.to_path_buf(), err: e });
            }
        }
        sum.snapshots += 1;
        // a signal during the snapshot's writing stops the run here, its checkpoint saying so
        let mut err = signals::requested().map(|sig| interrupted(sum, st, sig));
        let ck = checkpoint::Checkpoint { header: header(st, sum, index + 1, writers), fields };
        write_ck(ck.clone())?;
        if err.is_none() {
            // or during the checkpoint's
            if let Some(sig) = signals::requested() {
                err = Some(interrupted(sum, st, sig));
                write_ck(checkpoint::Checkpoint { header: header(st, sum, index + 1, writers), ..ck })?;
            }
        }
        last_ck = Instant::now();
        last_good = Some(h);
        if err.is_none() {
            // how far the run has got, for `remous sweep status` and whoever watches the folder
            sum.reached(st, part.wall_before + start.elapsed().as_secs_f64());
            write_summary(dir, sum)?;
        }
        if let Some(err) = err {
            pb.finish_and_clear();
            return Err(err);
        }
    }
    pb.finish_and_clear();
    for w in writers.iter_mut() {
        w.finish(dir).map_err(io_err(dir))?;
    }
    Ok(())
}
