//! The run driver: a checked case run to its end time into its folder (snapshots, series,
//! run.json, checkpoints), resumed from a checkpoint, or continued where a folder stands.

use crate::auto::BackendChoice;
use crate::backend::Backend;
use crate::case::{self, Case};
use crate::engine::{surface_and_front, surface_and_fronts, Engine, HostState};
use crate::error::RunError;
use crate::output::csv::{SeriesWriter, SurfaceWriter};
use crate::output::png::PngWriter;
use crate::output::vtu::VtuWriter;
use crate::output::{Snapshot, SnapshotWriter};
use crate::{analysis, atomic, auto, checkpoint, geometry, gpu, host, output, signals};
use std::path::{Path, PathBuf};
use std::time::Instant;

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
    /// Two phases: the fluid particles of the air (the rest are water); absent for one phase.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub air_particles: Option<usize>,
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
        air_particles: engine.air_particles(),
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
    drive(Driver { case, opts, engine: &mut engine, sum: &mut summary, dir, writers: &mut writers }, part)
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
    drive(
        Driver { case: &case, opts: &ropts, engine: &mut engine, sum: &mut summary, dir, writers: &mut writers },
        part,
    )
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

/// A run's part in progress: the case and options it reads, the engine, summary and writers
/// it advances, the folder it writes.
struct Driver<'a> {
    case: &'a Case,
    opts: &'a RunOptions,
    engine: &'a mut Engine,
    sum: &'a mut RunSummary,
    dir: &'a Path,
    writers: &'a mut [Box<dyn SnapshotWriter>],
}

/// The engine's status as a checkpoint records it: t, step, escaped, dt_min, dt_max.
type Status = (f64, u64, usize, f64, f64);

/// What a run's checkpoints record beside the engine's fields, and where they go.
struct Checkpointer<'a> {
    case: &'a Case,
    opts: &'a RunOptions,
    part: &'a Part,
    start: Instant,
    hash: String,
    path: std::path::PathBuf,
}

impl Checkpointer<'_> {
    /// The header of a checkpoint of the engine's state `st` now, `next` the next output.
    fn header(
        &self,
        st: Status,
        sum: &RunSummary,
        next: usize,
        writers: &[Box<dyn SnapshotWriter>],
    ) -> checkpoint::Header {
        let (t, step, escaped, dt_min, dt_max) = st;
        let run = RunDriver {
            writers: writers.iter().map(|w| w.state()).collect(),
            snapshots: sum.snapshots,
            mach_max: sum.mach_max,
        };
        checkpoint::Header {
            version: env!("CARGO_PKG_VERSION").into(),
            case: self.case.clone(),
            case_hash: self.hash.clone(),
            case_file: self.opts.case_file.as_ref().map(|p| p.display().to_string()),
            backend: sum.backend,
            adapter: sum.adapter.clone(),
            particles: sum.particles,
            t,
            step,
            escaped,
            dt_min,
            dt_max,
            next_output: next,
            wall_time_s: self.part.wall_before + self.start.elapsed().as_secs_f64(),
            interruptions: sum.interruptions.clone(),
            driver: serde_json::json!({ "run": run, "overrides": self.part.overrides }),
        }
    }

    fn write(&self, ck: checkpoint::Checkpoint) -> Result<(), RunError> {
        ck.write(&self.path).map_err(io_err(&self.path))
    }
}

/// The run's loop from `part.index` on, and its end: run.json rewritten with the status, the
/// checkpoint removed once the run is complete.
fn drive(d: Driver, part: Part) -> Result<RunSummary, RunError> {
    let start = Instant::now();
    let wall_before = part.wall_before;
    let Driver { case, opts, engine, sum, dir, writers } = d;
    let result = run_loop(Driver { case, opts, engine: &mut *engine, sum: &mut *sum, dir, writers }, part, start);
    sum.reached(engine.status(), wall_before + start.elapsed().as_secs_f64());
    sum.status = match &result {
        Ok(()) => "completed".into(),
        Err(RunError::Interrupted { .. }) => "interrupted".into(),
        Err(e) => format!("failed: {e}"),
    };
    // a failure to record the end must not hide the failure that ended the run
    let wrote = write_summary(dir, sum);
    result?;
    wrote?;
    let ck = dir.join(checkpoint::FILE_NAME);
    if ck.exists() {
        std::fs::remove_file(&ck).map_err(io_err(&ck))?;
    }
    Ok(sum.clone())
}

fn run_loop(d: Driver, part: Part, start: Instant) -> Result<(), RunError> {
    let Driver { case, opts, engine, sum, dir, writers } = d;
    let t_end = case.case.t_end_s;
    let pb = progress_bar(opts.progress, t_end);
    let (_, step0, ..) = engine.status();
    let mut progress = |t: f64, step: u64| {
        pb.set_position((t * 1e6) as u64);
        let rate = (step - step0) as f64 / start.elapsed().as_secs_f64().max(1e-9);
        pb.set_message(format!("t = {t:.4} s, step {step}, {rate:.0} steps/s"));
    };
    let ck = Checkpointer {
        case,
        opts,
        part: &part,
        start,
        hash: checkpoint::case_hash(case),
        path: dir.join(checkpoint::FILE_NAME),
    };
    let header = |st: Status, sum: &RunSummary, next: usize, writers: &[Box<dyn SnapshotWriter>]| {
        ck.header(st, sum, next, writers)
    };
    let write_ck = |c: checkpoint::Checkpoint| ck.write(c);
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
                    let snapshot = write_last_good(case, dir, index, last_good.as_ref());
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
        if let Err(e) = write_snapshot(case, dir, index, &h, sum, writers) {
            pb.finish_and_clear();
            return Err(e);
        }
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

/// The progress bar of a run to `t_end` (hidden unless `shown`; drawn only on a terminal).
fn progress_bar(shown: bool, t_end: f64) -> indicatif::ProgressBar {
    let pb = if shown {
        indicatif::ProgressBar::with_draw_target(Some((t_end * 1e6) as u64), indicatif::ProgressDrawTarget::stderr())
    } else {
        indicatif::ProgressBar::hidden()
    };
    pb.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {percent:>3}% {msg} ETA {eta}").expect("valid template"),
    );
    pb
}

/// After a non-finite value: the last good state written as `particles_last_good.vtu`, and
/// what the error says of it.
fn write_last_good(case: &Case, dir: &Path, index: usize, last_good: Option<&HostState>) -> String {
    match last_good {
        Some(h) => {
            let (surface, front) = surface_and_front(case, &h.prm, &h.grid, &h.ps);
            // the phase where there is air, as the snapshots carry it
            let fields = h.fields.iter().filter(|f| f.0 == "phase").cloned().collect();
            let snap = Snapshot { index, t: h.t, prm: &h.prm, ps: &h.ps, surface: &surface, front, fields };
            let name = "particles_last_good.vtu".to_string();
            let enc = case.output.vtu_encoding.unwrap_or_default();
            match output::vtu::write_vtu(&dir.join(&name), &snap, enc) {
                Ok(()) => format!("{name} (t = {:.6} s)", h.t),
                Err(_) => "nothing (write failed)".into(),
            }
        }
        None => "nothing (no good state yet)".into(),
    }
}

/// One output time's snapshot through every writer, its Mach number into the summary.
fn write_snapshot(
    case: &Case,
    dir: &Path,
    index: usize,
    h: &HostState,
    sum: &mut RunSummary,
    writers: &mut [Box<dyn SnapshotWriter>],
) -> Result<(), RunError> {
    let (surface, mut front, _, bulk) = surface_and_fronts(case, &h.prm, &h.grid, &h.ps);
    if index == 0 && front.is_none() {
        // before the flow has passed `front_x_min_m`: the front of the water as it stands
        front = analysis::front_position_raised(&h.ps, &bulk, case.output.front_layer(), None, 2.0 * h.prm.dr as f64);
    }
    sum.mach_max = sum.mach_max.max(mach(&h.ps, &bulk, h.prm.c0 as f64));
    let snap = Snapshot { index, t: h.t, prm: &h.prm, ps: &h.ps, surface: &surface, front, fields: h.fields.clone() };
    for w in writers.iter_mut() {
        w.write(dir, &snap).map_err(|e| RunError::Io { path: dir.to_path_buf(), err: e })?;
    }
    sum.snapshots += 1;
    Ok(())
}
