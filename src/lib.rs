//! remous: 2D weakly-compressible SPH for turbulent free-surface flows.
//!
//! Public API: a [`case::Case`] (TOML) -> a solver ([`cpu::CpuSolver`], the reference path) ->
//! snapshots written by [`run`] into a run folder.

pub mod analysis;
pub mod case;
pub mod cpu;
pub mod geometry;
pub mod gpu;
pub mod kernel;
pub mod output;
pub mod params;

use case::Case;
use cpu::CpuSolver;
use output::csv::{SeriesWriter, SurfaceWriter};
use output::png::PngWriter;
use output::vtu::VtuWriter;
use output::{Snapshot, SnapshotWriter};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Compute backend.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Backend {
    /// The Rust reference path on all CPU cores.
    Cpu,
    /// WGSL compute shaders through wgpu (not in this build yet).
    Gpu,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("output folder {0} exists and is not empty (pass --force to overwrite)")]
    OutputExists(PathBuf),
    #[error("the GPU backend is not part of this build yet; use --backend cpu")]
    NoGpu,
    #[error("non-finite {field} at step {step}, t = {t:.6} s (particle {particle}); last good snapshot written as {snapshot}")]
    NonFinite { field: &'static str, step: u64, t: f64, particle: usize, snapshot: String },
    #[error("i/o error in {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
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
    pub backend: Backend,
    pub adapter: String,
    pub closure: String,
    pub kernel: String,
    pub integrator: String,
    pub density_diffusion: String,
    pub dr_m: f64,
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
    move |source| RunError::Io { path: path.to_path_buf(), source }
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

/// Free-surface flags and front position of the current state.
pub fn surface_and_front(case: &Case, s: &CpuSolver) -> (Vec<bool>, Option<f64>) {
    let div = analysis::position_divergence(&s.prm, &s.grid, &s.ps);
    let surface: Vec<bool> =
        (0..s.ps.len()).map(|i| s.ps.kind[i] == geometry::FLUID && div[i] < analysis::SURFACE_DIV).collect();
    let bulk = analysis::bulk_cluster(&s.prm, &s.grid, &s.ps);
    let front = analysis::front_position(&s.ps, &bulk, case.output.front_layer_depth_m, case.output.front_x_min_m);
    (surface, front)
}

/// Run a checked case to its end time, writing every output into `opts.out_dir`.
pub fn run(case: &Case, opts: &RunOptions) -> Result<RunSummary, RunError> {
    if opts.backend == Backend::Gpu {
        return Err(RunError::NoGpu);
    }
    prepare_out_dir(&opts.out_dir, opts.force)?;
    let dir = opts.out_dir.as_path();
    let start = Instant::now();
    let mut s = CpuSolver::new(case);
    let mut summary = RunSummary {
        case: case.case.name.clone(),
        case_file: opts.case_file.as_ref().map(|p| p.display().to_string()),
        version: env!("CARGO_PKG_VERSION").to_string(),
        case_version: case.case.version,
        backend: opts.backend,
        adapter: "cpu".into(),
        closure: case.closure.kind.name().into(),
        kernel: case.numerics.kernel.name().into(),
        integrator: case.numerics.integrator.name().into(),
        density_diffusion: case.numerics.density_diffusion.name().into(),
        dr_m: case.numerics.dr_m,
        particles: s.ps.len(),
        fluid_particles: s.ps.count(geometry::FLUID),
        wall_particles: s.ps.count(geometry::WALL),
        t_end_s: case.case.t_end_s,
        t_reached_s: 0.0,
        steps: 0,
        dt_min: f64::INFINITY,
        dt_max: 0.0,
        wall_time_s: 0.0,
        particle_steps_per_second: 0.0,
        escaped_particles: 0,
        snapshots: 0,
        status: "running".into(),
    };
    let result = run_loop(case, opts, &mut s, &mut summary, dir);
    summary.t_reached_s = s.t;
    summary.steps = s.step;
    summary.escaped_particles = s.escaped;
    summary.wall_time_s = start.elapsed().as_secs_f64();
    summary.particle_steps_per_second = summary.particles as f64 * s.step as f64 / summary.wall_time_s.max(1e-9);
    if !summary.dt_min.is_finite() {
        summary.dt_min = 0.0;
    }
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
    s: &mut CpuSolver,
    sum: &mut RunSummary,
    dir: &Path,
) -> Result<(), RunError> {
    let mut writers: Vec<Box<dyn SnapshotWriter>> = vec![];
    for f in &case.output.formats {
        match f {
            case::Format::Vtu => writers.push(Box::new(VtuWriter::default())),
            case::Format::Png => writers.push(Box::new(PngWriter {
                width: case.output.png_width_px,
                speed_max: case.output.png_speed_max_m_s as f32,
            })),
            case::Format::Csv => writers.push(Box::new(SurfaceWriter)),
        }
    }
    writers.push(Box::new(SeriesWriter::create(dir, case.output.probes_m.clone()).map_err(io_err(dir))?));
    let times = case.output_times();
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
    let write = |s: &CpuSolver, index: usize, writers: &mut Vec<Box<dyn SnapshotWriter>>| -> Result<(), RunError> {
        let (surface, front) = surface_and_front(case, s);
        let snap = Snapshot { index, t: s.t, prm: &s.prm, ps: &s.ps, surface: &surface, front, fields: vec![] };
        for w in writers.iter_mut() {
            w.write(dir, &snap).map_err(io_err(dir))?;
        }
        Ok(())
    };
    let mut last_good = (s.ps.clone(), s.t);
    let check_every = 50u64;
    let mut result = Ok(());
    'outer: for (index, &t_out) in times.iter().enumerate() {
        let eps = 1e-9 * t_out.max(1.0);
        while s.t < t_out - eps {
            let dt = s.advance(t_out - s.t);
            sum.dt_min = sum.dt_min.min(dt);
            sum.dt_max = sum.dt_max.max(dt);
            if s.step % check_every == 0 {
                if let Some(e) = nan_check(case, s, &last_good, dir, index) {
                    result = Err(e);
                    break 'outer;
                }
                last_good = (s.ps.clone(), s.t);
                pb.set_position((s.t * 1e6) as u64);
                let rate = s.step as f64 / wall.elapsed().as_secs_f64().max(1e-9);
                pb.set_message(format!("t = {:.4} s, step {}, {:.0} steps/s", s.t, s.step, rate));
            }
        }
        if let Some(e) = nan_check(case, s, &last_good, dir, index) {
            result = Err(e);
            break;
        }
        last_good = (s.ps.clone(), s.t);
        if let Err(e) = write(s, index, &mut writers) {
            result = Err(e);
            break;
        }
        sum.snapshots += 1;
    }
    pb.finish_and_clear();
    for w in writers.iter_mut() {
        w.finish(dir).map_err(io_err(dir))?;
    }
    result
}

/// On a non-finite field: write the last good state as a snapshot and return the error.
fn nan_check(
    case: &Case,
    s: &CpuSolver,
    last_good: &(geometry::Particles, f64),
    dir: &Path,
    index: usize,
) -> Option<RunError> {
    let (field, particle) = s.find_nan()?;
    let mut good = CpuSolver::from_particles(case, last_good.0.clone(), s.prm);
    good.t = last_good.1;
    let (surface, front) = surface_and_front(case, &good);
    let snap = Snapshot { index, t: good.t, prm: &good.prm, ps: &good.ps, surface: &surface, front, fields: vec![] };
    let _ = index;
    let name = "particles_last_good.vtu".to_string();
    let written = output::vtu::write_vtu(&dir.join(&name), &snap).is_ok();
    Some(RunError::NonFinite {
        field,
        step: s.step,
        t: s.t,
        particle,
        snapshot: if written { name } else { "nothing (write failed)".into() },
    })
}
