//! `--backend auto`: the path a run takes. A real GPU (discrete, integrated or virtual) takes the
//! GPU path and no adapter at all the CPU path. Between the CPU path and a software adapter
//! (lavapipe, llvmpipe) the one that is faster for the run at hand on this machine, from figures
//! measured here: a short probe of both paths at the start of a long run (at most
//! [`PROBE_SHARE`] of the run's estimated time), cached per adapter, driver, machine and remous
//! version in the user's cache folder ([`cache_path`]) and read back for later runs of about the
//! same size and settings. A run too short to probe, with no figures near it, takes the CPU path.
//!
//! The probe times steps from the case's first state and throws them away: the run itself starts
//! afresh on the path chosen, so its outputs are those of the same run forced onto that path.

use crate::backend::Backend;
use crate::case::Case;
use crate::error::RunError;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The cache's file name in the cache folder.
pub const CACHE_FILE: &str = "auto-backend.json";
/// A probe spends at most this share of the run's estimated time (steps at dt = C h / c0, at the
/// CPU path's probed cost per step).
pub const PROBE_SHARE: f64 = 0.02;
/// Steps timed on each path, after one step of warm-up.
pub const PROBE_STEPS: u32 = 5;
/// Runs of fewer estimated steps are never probed: a probe's 12 steps would pass
/// [`PROBE_SHARE`] of them.
pub const MIN_PROBE_STEPS: u64 = 600;
/// A cached figure stands for runs within this factor of its particle count.
pub const NEAR: f64 = 1.25;
/// Two cached figures on either side of a run, each within this factor of its particle count,
/// give its figure by interpolation (of the log of the cost ratio, in the log of the count).
pub const BRACKET: f64 = 4.0;

/// What `auto` needs to know of an adapter.
#[derive(Clone, Debug, PartialEq)]
pub struct AdapterFacts {
    pub device_type: wgpu::DeviceType,
    /// [`crate::gpu::context::describe`]: name, backend, type and the driver's version.
    pub name: String,
    /// The driver's name and version as the adapter reports them.
    pub driver: String,
}

impl AdapterFacts {
    pub fn of(info: &wgpu::AdapterInfo) -> AdapterFacts {
        AdapterFacts {
            device_type: info.device_type,
            name: crate::gpu::context::describe(info),
            driver: format!("{} {}", info.driver.trim(), info.driver_info.trim()).trim().to_string(),
        }
    }

    /// The adapter `--backend gpu` would use, if any.
    pub fn best() -> Option<AdapterFacts> {
        crate::gpu::context::best_adapter().map(|a| AdapterFacts::of(&a.get_info()))
    }

    fn is_real(&self) -> bool {
        use wgpu::DeviceType as T;
        matches!(self.device_type, T::DiscreteGpu | T::IntegratedGpu | T::VirtualGpu)
    }
}

/// One probe's figures: ms per step on each path, at a particle count and settings.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Figure {
    /// [`RunFacts::settings`]: what changes the paths' relative cost besides the count.
    pub settings: String,
    pub particles: usize,
    pub cpu_ms_per_step: f64,
    pub gpu_ms_per_step: f64,
}

impl Figure {
    /// The GPU path's cost over the CPU path's: below 1 the GPU path is faster.
    pub fn ratio(&self) -> f64 {
        self.gpu_ms_per_step / self.cpu_ms_per_step
    }
}

/// Where figures hold: one adapter with its driver, on one machine (processor and the CPU path's
/// threads, [`crate::host::machine`]), for one version of remous. Figures of another driver or
/// version are stale: measured again, and replaced.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Key {
    pub adapter: String,
    pub driver: String,
    pub machine: String,
    pub version: String,
}

impl Key {
    pub fn here(adapter: &AdapterFacts) -> Key {
        Key {
            adapter: adapter.name.clone(),
            driver: adapter.driver.clone(),
            machine: crate::host::machine(),
            version: env!("CARGO_PKG_VERSION").to_string(),
        }
    }
}

/// The figures measured for one [`Key`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Entry {
    pub key: Key,
    /// Seconds the last probe took to set the adapter up (device, buffers, pipelines).
    pub gpu_setup_s: Option<f64>,
    pub figures: Vec<Figure>,
}

/// The cache file: an entry per adapter and machine.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cache {
    pub entries: Vec<Entry>,
}

/// The cache folder: `$REMOUS_CACHE_DIR`, else `$XDG_CACHE_HOME/remous`, else
/// `$HOME/.cache/remous`; None where none is set (then nothing is cached).
pub fn cache_dir() -> Option<PathBuf> {
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty()).map(PathBuf::from);
    var("REMOUS_CACHE_DIR")
        .or_else(|| var("XDG_CACHE_HOME").map(|d| d.join("remous")))
        .or_else(|| var("HOME").map(|d| d.join(".cache").join("remous")))
}

/// The cache file's path ([`cache_dir`] / [`CACHE_FILE`]).
pub fn cache_path() -> Option<PathBuf> {
    cache_dir().map(|d| d.join(CACHE_FILE))
}

impl Cache {
    /// The cache at `path`; empty where there is none, and (with a warning) where it does not parse.
    pub fn load(path: &Path) -> Cache {
        match std::fs::read_to_string(path) {
            Ok(text) => serde_json::from_str(&text).unwrap_or_else(|e| {
                eprintln!("warning: {}: {e}; the backend figures there are measured again", path.display());
                Cache::default()
            }),
            Err(_) => Cache::default(),
        }
    }

    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        let json = serde_json::to_string_pretty(self).expect("the cache serialises");
        crate::atomic::write_atomic(path, (json + "\n").as_bytes())
    }

    /// The entry of exactly this key (adapter, driver, machine and version).
    pub fn entry(&self, key: &Key) -> Option<&Entry> {
        self.entries.iter().find(|e| &e.key == key)
    }

    /// Keep a probe's outcome: its set-up time and its figure (which replaces any of the same
    /// settings and particle count). An entry of the same adapter and machine under another
    /// driver or version is stale and goes.
    pub fn record(&mut self, key: &Key, setup_s: Option<f64>, figure: Option<Figure>) {
        self.entries.retain(|e| {
            e.key == *key || !(e.key.adapter_family() == key.adapter_family() && e.key.machine == key.machine)
        });
        let at = match self.entries.iter().position(|e| &e.key == key) {
            Some(i) => i,
            None => {
                self.entries.push(Entry { key: key.clone(), gpu_setup_s: None, figures: vec![] });
                self.entries.len() - 1
            }
        };
        let e = &mut self.entries[at];
        if setup_s.is_some() {
            e.gpu_setup_s = setup_s;
        }
        if let Some(f) = figure {
            e.figures.retain(|g| !(g.settings == f.settings && g.particles == f.particles));
            e.figures.push(f);
            e.figures.sort_by(|a, b| a.settings.cmp(&b.settings).then(a.particles.cmp(&b.particles)));
        }
    }
}

impl Key {
    /// The adapter without its driver's version: what stays the same when the driver changes.
    fn adapter_family(&self) -> &str {
        self.adapter.split(" (").next().unwrap_or(&self.adapter)
    }
}

/// What `auto` needs to know of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunFacts {
    pub particles: usize,
    /// Kernel, integrator, closure and neighbour grid: they change the paths' relative cost.
    pub settings: String,
    /// Steps to the end time at dt = C h / c0 (the flow's speed adds some).
    pub steps_estimate: u64,
}

impl RunFacts {
    pub fn of(case: &Case) -> RunFacts {
        let n = crate::geometry::build(case).len();
        RunFacts { particles: n, settings: settings(case), steps_estimate: crate::params::steps_estimate(case, n) }
    }
}

/// The settings of [`RunFacts::settings`], as one string.
pub fn settings(case: &Case) -> String {
    let n = &case.numerics;
    format!(
        "{} {} {} cells {}x{}{}",
        n.kernel.name(),
        n.integrator.name(),
        case.closure.kind.name(),
        n.cell_reach,
        n.reach_y(),
        // two phases cost another sum per pair: figures of their own
        if case.two_phase() { " water-air" } else { "" }
    )
}

/// The figure for a run from cached ones of its settings: the nearest within [`NEAR`] of its
/// particle count, else an interpolation between the nearest on either side within [`BRACKET`].
/// With the figures it came from.
pub fn estimate(figures: &[Figure], run: &RunFacts) -> Option<(Figure, Vec<Figure>)> {
    let n = run.particles.max(1) as f64;
    let same: Vec<&Figure> = figures.iter().filter(|f| f.settings == run.settings && f.particles > 0).collect();
    let dist = |f: &Figure| (f.particles as f64 / n).ln();
    if let Some(f) = same.iter().min_by(|a, b| dist(a).abs().total_cmp(&dist(b).abs())) {
        if dist(f).abs() <= NEAR.ln() + 1e-12 {
            return Some(((*f).clone(), vec![(*f).clone()]));
        }
    }
    let below = same.iter().filter(|f| dist(f) < 0.0).max_by(|a, b| dist(a).total_cmp(&dist(b)));
    let above = same.iter().filter(|f| dist(f) > 0.0).min_by(|a, b| dist(a).total_cmp(&dist(b)));
    let (lo, hi) = (below?, above?);
    if dist(lo).abs() > BRACKET.ln() || dist(hi) > BRACKET.ln() {
        return None;
    }
    // linear in ln N: the ratio's log, and the CPU path's ms per step over N
    let w = -dist(lo) / (dist(hi) - dist(lo));
    let lerp = |a: f64, b: f64| a + w * (b - a);
    let ratio = lerp(lo.ratio().ln(), hi.ratio().ln()).exp();
    let per =
        lerp((lo.cpu_ms_per_step / lo.particles as f64).ln(), (hi.cpu_ms_per_step / hi.particles as f64).ln()).exp();
    let cpu = per * n;
    let f = Figure {
        settings: run.settings.clone(),
        particles: run.particles,
        cpu_ms_per_step: cpu,
        gpu_ms_per_step: cpu * ratio,
    };
    Some((f, vec![(*lo).clone(), (*hi).clone()]))
}

/// How `auto` came to its path: what run.json and `remous info` show.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Basis {
    /// "probe", "cache", "interpolated" or "rule".
    pub source: String,
    /// The figure the choice was made on (for this run's particle count).
    pub figure: Option<Figure>,
    /// The cached figures it came from (cache, interpolated).
    pub from: Vec<Figure>,
    /// Seconds the adapter takes to set up and take its first step (pipelines compiled), counted
    /// against it once per run.
    pub gpu_setup_s: Option<f64>,
    /// The run's estimated seconds on each path: steps x ms per step, plus the set-up on the
    /// adapter.
    pub cpu_estimate_s: Option<f64>,
    pub gpu_estimate_s: Option<f64>,
    /// Seconds the probe took, the adapter's set-up included (probe).
    pub probe_s: Option<f64>,
    pub steps_estimate: u64,
    pub cache: Option<String>,
}

/// `auto`'s verdict before any probe.
#[derive(Clone, Debug, PartialEq)]
pub enum Decision {
    Take(Box<BackendChoice>),
    /// Measure both paths on the case first.
    Probe,
}

fn take(backend: Backend, reason: String, basis: Option<Basis>) -> Decision {
    Decision::Take(Box::new(BackendChoice { backend, requested: Backend::Auto, reason, basis }))
}

fn ms(x: f64) -> String {
    if x >= 10.0 {
        format!("{x:.0} ms")
    } else {
        format!("{x:.2} ms")
    }
}

/// The adapter's set-up (device, buffers, pipelines and its first step) assumed where none has
/// been measured on it: Mesa 25's lavapipe took 0.7-1.0 s on the reference machine with Mesa's
/// shader cache filled. The first start with an empty shader cache compiles every shader (7.2 s
/// there, once per machine and driver), and a first probe there passes its budget by that much.
pub const SETUP_PRIOR_S: f64 = 2.0;

/// The verdict from a figure: the path whose estimated run, the adapter's set-up counted, is
/// shorter.
fn by_figure(adapter: &AdapterFacts, mut basis: Basis) -> Decision {
    let f = basis.figure.clone().expect("a figure");
    let steps = basis.steps_estimate as f64;
    let setup = basis.gpu_setup_s.unwrap_or(0.0);
    let (cpu_s, gpu_s) = (steps * f.cpu_ms_per_step * 1e-3, setup + steps * f.gpu_ms_per_step * 1e-3);
    basis.cpu_estimate_s = Some(cpu_s);
    basis.gpu_estimate_s = Some(gpu_s);
    let backend = if gpu_s < cpu_s { Backend::Gpu } else { Backend::Cpu };
    let how = match basis.source.as_str() {
        "probe" => "probed now".to_string(),
        "interpolated" => format!(
            "interpolated between the cached figures at {} and {} particles",
            basis.from[0].particles, basis.from[1].particles
        ),
        _ => format!("cached figure at {} particles", basis.from[0].particles),
    };
    let reason = format!(
        "software adapter {}: {} a step on the CPU path, {} on the adapter at {} particles ({how}); \
         {} steps estimated: {cpu_s:.1} s against {gpu_s:.1} s with the adapter's {setup:.1} s set-up",
        adapter.name,
        ms(f.cpu_ms_per_step),
        ms(f.gpu_ms_per_step),
        f.particles,
        basis.steps_estimate
    );
    take(backend, reason, Some(basis))
}

/// `auto`'s verdict from what is known without running anything: the adapter, the figures cached
/// for it (the entry of its [`Key`]) and the run; `may_probe` false never asks for a probe.
pub fn decide(adapter: Option<&AdapterFacts>, entry: Option<&Entry>, run: &RunFacts, may_probe: bool) -> Decision {
    let Some(a) = adapter else {
        return take(Backend::Cpu, "no GPU adapter found".into(), None);
    };
    if a.is_real() {
        return take(Backend::Gpu, format!("GPU found: {}", a.name), None);
    }
    let figures = entry.map_or(&[][..], |e| &e.figures[..]);
    let setup = entry.and_then(|e| e.gpu_setup_s);
    if let Some((figure, from)) = estimate(figures, run) {
        let source = if from.len() == 2 { "interpolated" } else { "cache" };
        let basis = Basis {
            source: source.into(),
            figure: Some(figure),
            from,
            gpu_setup_s: Some(setup.unwrap_or(SETUP_PRIOR_S)),
            steps_estimate: run.steps_estimate,
            ..Basis::default()
        };
        return by_figure(a, basis);
    }
    if may_probe && run.steps_estimate >= MIN_PROBE_STEPS {
        return Decision::Probe;
    }
    let why = if may_probe {
        format!("a run of {} steps is too short to probe", run.steps_estimate)
    } else if run.steps_estimate >= MIN_PROBE_STEPS {
        format!("no probe made here (a run of its {} steps may probe)", run.steps_estimate)
    } else {
        format!("its {} steps are too few to probe", run.steps_estimate)
    };
    let reason = format!(
        "software adapter {} with no figures near {} particles ({} settings) and {why}: the CPU path",
        a.name, run.particles, run.settings
    );
    let basis =
        Basis { source: "rule".into(), gpu_setup_s: setup, steps_estimate: run.steps_estimate, ..Basis::default() };
    take(Backend::Cpu, reason, Some(basis))
}

/// Settle `auto` for a case: [`decide`], then the probe where it asks for one (its figures kept
/// in the cache). `may_probe` false (bench, info) decides from the cache alone.
pub fn choose(case: &Case, may_probe: bool) -> Result<BackendChoice, RunError> {
    choose_with(case, may_probe, cache_path())
}

/// [`choose`] with the cache file at `path` (None: nothing cached).
pub fn choose_with(case: &Case, may_probe: bool, path: Option<PathBuf>) -> Result<BackendChoice, RunError> {
    let adapter = AdapterFacts::best();
    let run = RunFacts::of(case);
    let mut cache = path.as_deref().map(Cache::load).unwrap_or_default();
    let key = adapter.as_ref().map(Key::here);
    let entry = key.as_ref().and_then(|k| cache.entry(k)).cloned();
    let mut decision = decide(adapter.as_ref(), entry.as_ref(), &run, may_probe);
    if decision == Decision::Probe {
        let a = adapter.as_ref().expect("a probe needs an adapter");
        let key = key.as_ref().expect("a key with the adapter");
        let known = entry.as_ref().and_then(|e| e.gpu_setup_s);
        let p = probe(case, &run, known)?;
        cache.record(key, p.setup_s, p.figure.clone());
        if let Some(path) = &path {
            if let Err(e) = cache.save(path) {
                eprintln!("warning: the backend figures could not be cached: {e}");
            }
        }
        let basis = Basis {
            source: "probe".into(),
            figure: p.figure.clone(),
            gpu_setup_s: p.setup_s.or(known),
            probe_s: Some(p.spent_s),
            steps_estimate: run.steps_estimate,
            ..Basis::default()
        };
        decision = match (&p.figure, p.why_not) {
            (Some(_), _) => by_figure(a, basis),
            (None, why) => take(
                Backend::Cpu,
                format!("software adapter {}: {}: the CPU path", a.name, why.unwrap_or_default()),
                Some(basis),
            ),
        };
    }
    let Decision::Take(choice) = decision else { unreachable!("a probe ends in a choice") };
    let mut choice = *choice;
    if let Some(b) = choice.basis.as_mut() {
        b.cache = path.as_ref().map(|p| p.display().to_string());
    }
    Ok(choice)
}

/// What a probe found.
struct Probed {
    figure: Option<Figure>,
    /// The adapter's set-up and first step, where it got that far.
    setup_s: Option<f64>,
    spent_s: f64,
    /// Why there is no figure.
    why_not: Option<String>,
}

/// Time [`PROBE_STEPS`] steps of the case on each path after a step of warm-up, within
/// [`PROBE_SHARE`] of the run's estimated time at the CPU path's cost. The adapter is tried only
/// where its set-up (as last measured on it, else [`SETUP_PRIOR_S`]) leaves room in that budget;
/// its set-up and first step are timed apart from the steps (a cold start compiles the shaders).
fn probe(case: &Case, run: &RunFacts, setup_known: Option<f64>) -> Result<Probed, RunError> {
    let t0 = Instant::now();
    let spent = || t0.elapsed().as_secs_f64();
    let mut cpu = crate::cpu::CpuSolver::new(case);
    cpu.advance(f64::MAX);
    let t = Instant::now();
    for _ in 0..PROBE_STEPS {
        cpu.advance(f64::MAX);
    }
    let cpu_ms = t.elapsed().as_secs_f64() * 1e3 / PROBE_STEPS as f64;
    drop(cpu);
    let run_s = run.steps_estimate as f64 * cpu_ms * 1e-3;
    let budget = PROBE_SHARE * run_s;
    // the adapter's part, as far as known: its set-up, and steps at best twice as fast as the CPU's
    let setup_guess = setup_known.unwrap_or(SETUP_PRIOR_S);
    let steps_guess = PROBE_STEPS as f64 * cpu_ms * 1e-3 * 0.5;
    let over = |what: &str| {
        format!("{what} would pass {:.0} % of the run's estimated {run_s:.0} s on the CPU path", PROBE_SHARE * 100.0)
    };
    if spent() + setup_guess + steps_guess > budget {
        let what = match setup_known {
            Some(s) => format!("a probe of the adapter (its set-up measured at {s:.1} s)"),
            None => format!("a first probe of the adapter (its set-up taken as {SETUP_PRIOR_S:.0} s)"),
        };
        return Ok(Probed { figure: None, setup_s: None, spent_s: spent(), why_not: Some(over(&what)) });
    }
    let ts = Instant::now();
    let mut gpu = crate::gpu::solver::GpuSolver::new(case)?;
    gpu.set_t_out(1e30);
    gpu.advance_batch(1);
    let setup = ts.elapsed().as_secs_f64();
    if spent() + steps_guess > budget {
        let why = over(&format!("the adapter's steps after its {setup:.1} s set-up"));
        return Ok(Probed { figure: None, setup_s: Some(setup), spent_s: spent(), why_not: Some(why) });
    }
    let tg = Instant::now();
    gpu.advance_batch(PROBE_STEPS);
    let gpu_ms = tg.elapsed().as_secs_f64() * 1e3 / PROBE_STEPS as f64;
    let figure = Figure {
        settings: run.settings.clone(),
        particles: run.particles,
        cpu_ms_per_step: cpu_ms,
        gpu_ms_per_step: gpu_ms,
    };
    Ok(Probed { figure: Some(figure), setup_s: Some(setup), spent_s: spent(), why_not: None })
}

/// The `remous info` lines: where figures are cached, and those of the adapter a run would use
/// on this machine.
pub fn report() -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let Some(path) = cache_path() else {
        let _ = writeln!(o, "  auto's figures: not cached (no REMOUS_CACHE_DIR, XDG_CACHE_HOME or HOME)");
        return o;
    };
    let Some(adapter) = AdapterFacts::best().filter(|a| !a.is_real()) else {
        let _ = writeln!(o, "  auto's figures: {} (used only with a software adapter)", path.display());
        return o;
    };
    let cache = Cache::load(&path);
    match cache.entry(&Key::here(&adapter)) {
        Some(e) if !e.figures.is_empty() => {
            let setup = e.gpu_setup_s.map_or(String::new(), |s| format!("; adapter set-up {s:.2} s"));
            let _ = writeln!(o, "  auto's figures for this adapter and machine ({}{setup}):", path.display());
            let _ = writeln!(
                o,
                "    {:<44} {:>10} {:>12} {:>12}  faster",
                "settings", "particles", "cpu ms/step", "gpu ms/step"
            );
            for f in &e.figures {
                let faster = if f.ratio() < 1.0 { "gpu" } else { "cpu" };
                let _ = writeln!(
                    o,
                    "    {:<44} {:>10} {:>12.3} {:>12.3}  {faster} ({:.2}x)",
                    f.settings,
                    f.particles,
                    f.cpu_ms_per_step,
                    f.gpu_ms_per_step,
                    f.ratio().recip().max(f.ratio())
                );
            }
        }
        _ => {
            let _ = writeln!(
                o,
                "  auto's figures: none yet for this adapter and machine in {} (a run of {MIN_PROBE_STEPS} steps or more probes)",
                path.display()
            );
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fig(n: usize, cpu: f64, gpu: f64) -> Figure {
        Figure { settings: "s".into(), particles: n, cpu_ms_per_step: cpu, gpu_ms_per_step: gpu }
    }

    fn run(n: usize, steps: u64) -> RunFacts {
        RunFacts { particles: n, settings: "s".into(), steps_estimate: steps }
    }

    #[test]
    fn interpolation_is_linear_in_the_logs() {
        let figs = [fig(1000, 1.0, 2.0), fig(4000, 4.0, 2.0)];
        let (f, from) = estimate(&figs, &run(2000, 10)).expect("bracketed");
        assert_eq!(from.len(), 2);
        // halfway in ln N: ratio sqrt(2 * 0.5) = 1, CPU cost per particle constant
        assert!((f.ratio() - 1.0).abs() < 1e-12, "{f:?}");
        assert!((f.cpu_ms_per_step - 2.0).abs() < 1e-12, "{f:?}");
        // within NEAR of a figure: that figure, alone
        let (f, from) = estimate(&figs, &run(1200, 10)).expect("near");
        assert_eq!((from.len(), f.particles), (1, 1000));
        // past the figures on one side only, or too far from one: nothing
        assert!(estimate(&figs, &run(9000, 10)).is_none());
        assert!(estimate(&[fig(1000, 1.0, 2.0), fig(100_000, 1.0, 2.0)], &run(10_000, 10)).is_none());
        // other settings do not count
        let other = Figure { settings: "t".into(), ..fig(2000, 1.0, 0.5) };
        assert!(estimate(&[other], &run(2000, 10)).is_none());
    }
}

/// The path a run takes and why: what [`Backend::resolve`] makes of a requested backend.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BackendChoice {
    /// [`Backend::Cpu`] or [`Backend::Gpu`], never `Auto`.
    pub backend: Backend,
    pub requested: Backend,
    pub reason: String,
    /// How `auto` weighed a software adapter against the CPU path: the figures it used.
    pub basis: Option<Basis>,
}

impl Backend {
    /// Settle `auto` for `case` ([`choose`]: a real GPU, else the faster of the CPU path
    /// and a software adapter for this run, from cached figures or, where `may_probe`, a short
    /// probe); `cpu` and `gpu` stay as asked.
    pub fn resolve_for(self, case: &Case, may_probe: bool) -> Result<BackendChoice, RunError> {
        match self {
            Backend::Auto => choose(case, may_probe),
            b => Ok(b.resolve()),
        }
    }

    /// [`Self::resolve_for`] without a case: `auto` by the adapter's kind alone (a real GPU, else
    /// the CPU path); `cpu` and `gpu` stay as asked.
    pub fn resolve(self) -> BackendChoice {
        match self {
            Backend::Auto => choose_auto(AdapterFacts::best().as_ref()),
            b => BackendChoice { backend: b, requested: b, reason: "asked for".into(), basis: None },
        }
    }
}

/// What `auto` picks knowing only the best adapter, if any: the GPU path on a real GPU
/// (discrete, integrated or virtual), else the CPU path. A run refines this for a software
/// adapter with figures for its own size ([`choose`]).
pub fn choose_auto(best: Option<&AdapterFacts>) -> BackendChoice {
    let run = RunFacts { particles: 0, settings: String::new(), steps_estimate: 0 };
    match decide(best, None, &run, false) {
        Decision::Take(c) => {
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
        Decision::Probe => unreachable!("no probe without a run"),
    }
}
