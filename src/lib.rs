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
//! let opts = RunOptions { out_dir: out.clone(), backend: Backend::Cpu, force: true, progress: false, case_file: None };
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
pub mod bench;
pub mod case;
pub mod closure;
pub mod cpu;
pub mod geometry;
pub mod gpu;
pub mod kernel;
pub mod output;
pub mod params;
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

/// Compute backend.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Backend {
    /// The GPU path on a real GPU, else the CPU path.
    #[default]
    Auto,
    /// The Rust reference path on all CPU cores.
    Cpu,
    /// WGSL compute shaders through wgpu: a real GPU if there is one, else a software adapter.
    Gpu,
}

/// The path a run takes and why: what [`Backend::resolve`] makes of a requested backend.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct BackendChoice {
    /// [`Backend::Cpu`] or [`Backend::Gpu`], never `Auto`.
    pub backend: Backend,
    pub requested: Backend,
    pub reason: String,
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::Auto => "auto",
            Backend::Cpu => "cpu",
            Backend::Gpu => "gpu",
        }
    }

    /// Settle `auto` on a concrete path by looking at the adapter `--backend gpu` would use;
    /// `cpu` and `gpu` stay as asked.
    pub fn resolve(self) -> BackendChoice {
        match self {
            Backend::Auto => {
                let best = gpu::context::best_adapter().map(|a| {
                    let info = a.get_info();
                    (info.device_type, gpu::context::describe(&info))
                });
                choose_auto(best.as_ref().map(|(t, d)| (*t, d.as_str())))
            }
            b => BackendChoice { backend: b, requested: b, reason: "asked for".into() },
        }
    }
}

/// What `auto` picks given the best adapter (its type and description), if any: the GPU path on
/// a real GPU (discrete, integrated or virtual), else the CPU path. On the reference machine the
/// CPU path beat GL llvmpipe and bookworm's lavapipe at every size measured and Mesa 25's
/// lavapipe at 7 250 particles, but not at 25 685 or more (docs/performance.md): so `auto`
/// never runs the shaders on a software adapter, and `--backend gpu` does.
pub fn choose_auto(best: Option<(wgpu::DeviceType, &str)>) -> BackendChoice {
    use wgpu::DeviceType as T;
    let (backend, reason) = match best {
        None => (Backend::Cpu, "no GPU adapter found".to_string()),
        Some((T::DiscreteGpu | T::IntegratedGpu | T::VirtualGpu, name)) => (Backend::Gpu, format!("GPU found: {name}")),
        Some((_, name)) => {
            (Backend::Cpu, format!("only a software adapter found ({name}); --backend gpu runs the shaders on it"))
        }
    };
    BackendChoice { backend, requested: Backend::Auto, reason }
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
    pub snapshots: usize,
    pub status: String,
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
    let (depth, x_min) = (case.output.front_layer_depth_m, case.output.front_x_min_m);
    let front = analysis::front_position(ps, &bulk, depth, x_min, 2.0 * prm.dr as f64);
    let any = analysis::front_position_any(ps, &bulk, depth, x_min);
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
    Cpu(HostState),
    Gpu(gpu::solver::Staged),
}

/// Progress seen by a running engine: (simulated time, steps).
pub type Progress<'a> = &'a mut dyn FnMut(f64, u64);

impl Engine {
    pub fn new(case: &Case, backend: Backend) -> Result<Engine, RunError> {
        Ok(match backend {
            Backend::Cpu => Engine::Cpu(Box::new(CpuSolver::new(case))),
            Backend::Gpu => Engine::Gpu(Box::new(GpuSolver::new(case)?)),
            Backend::Auto => return Engine::new(case, backend.resolve().backend),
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
                }
                match c.find_nan() {
                    Some(bad) => Err(bad),
                    None => Ok(()),
                }
            }
            Engine::Gpu(g) => g.run_to(t_out, &mut |st| progress(st.t(), st.step as u64)).map(|_| ()),
        }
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
                Pending::Cpu(HostState { fields, ..HostState::new(c.t, c.prm, ps) })
            }
            Engine::Gpu(g) => Pending::Gpu(g.stage()),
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
            (_, Pending::Cpu(h)) => h,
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

/// Run a checked case to its end time, writing every output into `opts.out_dir`.
pub fn run(case: &Case, opts: &RunOptions) -> Result<RunSummary, RunError> {
    // open the backend before touching the output folder: a run that cannot start writes nothing
    let choice = opts.backend.resolve();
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
    let start = Instant::now();
    let ps0 = geometry::build(case);
    let mut summary = RunSummary {
        case: case.case.name.clone(),
        case_file: opts.case_file.as_ref().map(|p| p.display().to_string()),
        version: env!("CARGO_PKG_VERSION").to_string(),
        case_version: case.case.version,
        backend: choice.backend,
        backend_requested: choice.requested,
        backend_reason: choice.reason,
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
        snapshots: 0,
        status: "running".into(),
    };
    let result = run_loop(case, opts, &mut engine, &mut summary, dir);
    let (t, steps, escaped, dt_min, dt_max) = engine.status();
    summary.t_reached_s = t;
    summary.steps = steps;
    summary.escaped_particles = escaped;
    summary.dt_min = dt_min;
    summary.dt_max = dt_max;
    summary.wall_time_s = start.elapsed().as_secs_f64();
    summary.particle_steps_per_second = summary.particles as f64 * steps as f64 / summary.wall_time_s.max(1e-9);
    summary.status = match &result {
        Ok(()) => "completed".into(),
        Err(e) => format!("failed: {e}"),
    };
    let json = serde_json::to_string_pretty(&summary).expect("summary serialises");
    let path = dir.join("run.json");
    std::fs::write(&path, json + "\n").map_err(io_err(&path))?;
    result.map(|_| summary)
}

fn run_loop(
    case: &Case,
    opts: &RunOptions,
    engine: &mut Engine,
    sum: &mut RunSummary,
    dir: &Path,
) -> Result<(), RunError> {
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
    writers.push(Box::new(SeriesWriter::create(dir, case.output.probes_m.clone()).map_err(io_err(dir))?));
    let t_end = case.case.t_end_s;
    let pb = if opts.progress {
        indicatif::ProgressBar::with_draw_target(Some((t_end * 1e6) as u64), indicatif::ProgressDrawTarget::stderr())
    } else {
        indicatif::ProgressBar::hidden()
    };
    pb.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {percent:>3}% {msg} ETA {eta}").expect("valid template"),
    );
    let wall = Instant::now();
    let mut progress = |t: f64, step: u64| {
        pb.set_position((t * 1e6) as u64);
        let rate = step as f64 / wall.elapsed().as_secs_f64().max(1e-9);
        pb.set_message(format!("t = {t:.4} s, step {step}, {rate:.0} steps/s"));
    };
    let mut last_good: Option<HostState> = None;
    let mut result = Ok(());
    let times = case.output_times();
    for (index, &t_out) in times.iter().enumerate() {
        if let Err((field, particle)) = engine.advance_to(t_out, &mut progress) {
            let (t, step, ..) = engine.status();
            let snapshot = match &last_good {
                Some(h) => {
                    let (surface, front) = surface_and_front(case, &h.prm, &h.grid, &h.ps);
                    let snap =
                        Snapshot { index, t: h.t, prm: &h.prm, ps: &h.ps, surface: &surface, front, fields: vec![] };
                    let name = "particles_last_good.vtu".to_string();
                    match output::vtu::write_vtu(&dir.join(&name), &snap, case.output.vtu_encoding.unwrap_or_default())
                    {
                        Ok(()) => format!("{name} (t = {:.6} s)", h.t),
                        Err(_) => "nothing (write failed)".into(),
                    }
                }
                None => "nothing (no good state yet)".into(),
            };
            result = Err(RunError::NonFinite { field, step, t, particle, snapshot });
            break;
        }
        let (t, step, ..) = engine.status();
        if t < t_out - 1e-6 * t_out.max(1.0) {
            result = Err(RunError::Stalled { t, step, t_out });
            break;
        }
        // the next steps run on the GPU while this snapshot is analysed and written
        let pending = engine.begin_output();
        if let Some(&next) = times.get(index + 1) {
            engine.start_towards(next);
        }
        let h = engine.finish_output(pending);
        let (surface, front) = surface_and_front(case, &h.prm, &h.grid, &h.ps);
        let snap =
            Snapshot { index, t: h.t, prm: &h.prm, ps: &h.ps, surface: &surface, front, fields: h.fields.clone() };
        let written: Result<(), RunError> =
            writers.iter_mut().try_for_each(|w| w.write(dir, &snap).map_err(io_err(dir)));
        if let Err(e) = written {
            result = Err(e);
            break;
        }
        sum.snapshots += 1;
        last_good = Some(h);
    }
    pb.finish_and_clear();
    for w in writers.iter_mut() {
        w.finish(dir).map_err(io_err(dir))?;
    }
    result
}
