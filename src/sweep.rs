//! Sweeps: a matrix of runs from one file, run here N at a time or as a Slurm job array.
//!
//! A sweep file (TOML, `[sweep] version = 1`) names groups of runs; each group a base case and
//! the values to vary, by the case key's dotted path (`numerics.dr_m`, `closure.type`,
//! `wall.1.motion.velocity_m_s`; `closure` and `dr` are short for the first two), as lists
//! combined as a product (the default) or zipped, and keys set for every run of the group:
//!
//! ```toml
//! [sweep]
//! version = 1
//! name = "closures-8mm"
//!
//! [[group]]
//! case = "../cases/janosi_d38.toml"   # relative to the sweep file
//! vary = { closure = ["laminar", "k-epsilon"], dr = [0.008, 0.004] }
//! set = { "case.t_end_s" = 0.3 }
//! ```
//!
//! Its folder (`--out`, default `sweeps/<name>`) holds `plan.json` (the runs and their cost),
//! `runs.txt` (their names, one a line: the array index of each), `cases/<run>.toml` (each run's
//! case, whole), one run folder per run named from its varied values, and `logs/`. Each run is
//! `remous run cases/<run>.toml --out <run> --continue`: finished runs are skipped, interrupted
//! ones resume from their checkpoints.

use crate::case::{Case, Overrides};
use crate::checkpoint;
use crate::Backend;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{file}: {message}")]
    File { file: String, message: String },
    #[error("{path}: {err}")]
    Io { path: PathBuf, err: std::io::Error },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |err| SweepError::Io { path: path.to_path_buf(), err }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    sweep: Meta,
    #[serde(default)]
    group: Vec<Group>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Meta {
    version: u32,
    name: String,
    #[serde(default)]
    backend: Option<Backend>,
}

#[derive(Deserialize, Clone, Copy, Default, PartialEq, Debug)]
#[serde(rename_all = "kebab-case")]
enum Mode {
    #[default]
    Product,
    Zip,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Group {
    case: String,
    /// The runs' name prefix (default: the case's name); a group that varies nothing names
    /// its one run so.
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    mode: Mode,
    #[serde(default)]
    vary: toml::Table,
    #[serde(default)]
    set: toml::Table,
}

/// One run of a sweep.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PlannedRun {
    pub name: String,
    /// The base case file, as the sweep names it.
    pub base: String,
    /// (dotted key, value) varied for this run.
    pub varied: Vec<(String, String)>,
    pub particles: usize,
    /// Steps to t_end at the acoustic limit dt = C h / c0 (the flow's speed shortens dt: the
    /// gate case at 8 mm takes 7 % more).
    pub steps_estimate: u64,
    pub t_end_s: f64,
    #[serde(skip)]
    pub case_text: String,
    #[serde(skip)]
    pub case: Option<Case>,
}

impl PlannedRun {
    pub fn cost(&self) -> f64 {
        self.particles as f64 * self.steps_estimate as f64
    }
}

/// A sweep, read and expanded.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plan {
    pub name: String,
    pub backend: Backend,
    pub runs: Vec<PlannedRun>,
}

fn alias(key: &str) -> String {
    match key {
        "closure" => "closure.type".into(),
        "dr" => "numerics.dr_m".into(),
        "t_end" => "case.t_end_s".into(),
        k => k.into(),
    }
}

/// Set `value` at the dotted `path` of a case document (a number segment indexes an array of
/// tables: `wall.1.x_m`); missing tables are made.
fn set_path(doc: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = path.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!("`{path}` is not a dotted key"));
    }
    let mut root = toml::Value::Table(std::mem::take(doc));
    let r = set_in(&mut root, &parts, 0, path, value);
    if let toml::Value::Table(t) = root {
        *doc = t;
    }
    r
}

fn set_in(v: &mut toml::Value, parts: &[&str], k: usize, path: &str, value: toml::Value) -> Result<(), String> {
    let (part, last) = (parts[k], k + 1 == parts.len());
    match v {
        toml::Value::Table(t) => {
            if last {
                t.insert(part.to_string(), value);
                return Ok(());
            }
            let e = t.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
            set_in(e, parts, k + 1, path, value)
        }
        toml::Value::Array(a) => {
            let i: usize = part.parse().map_err(|_| format!("`{path}`: `{part}` indexes an array: a number"))?;
            let len = a.len();
            let slot = a.get_mut(i).ok_or_else(|| format!("`{path}`: index {i} past the {len} entries"))?;
            if last {
                *slot = value;
                return Ok(());
            }
            set_in(slot, parts, k + 1, path, value)
        }
        _ => Err(format!("`{path}`: `{}` is not a table", parts[..k].join("."))),
    }
}

fn value_label(v: &toml::Value) -> String {
    let s = match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Array(a) => a.iter().map(value_label).collect::<Vec<_>>().join("x"),
        other => other.to_string(),
    };
    s.chars().map(|c| if c.is_ascii_alphanumeric() || c == '.' || c == '-' { c } else { '_' }).collect()
}

/// Read a sweep file and expand it into runs, each case checked.
pub fn plan(path: &Path) -> Result<Plan, SweepError> {
    let file = path.display().to_string();
    let err = |message: String| SweepError::File { file: file.clone(), message };
    let src = std::fs::read_to_string(path).map_err(io(path))?;
    let f: File = toml::from_str(&src).map_err(|e| err(e.to_string().trim_end().replace('\n', "\n  ")))?;
    if f.sweep.version != 1 {
        return Err(err(format!("`sweep.version` {}: this build reads sweep files of version 1", f.sweep.version)));
    }
    if f.group.is_empty() {
        return Err(err("no `[[group]]`: nothing to run".into()));
    }
    let base_dir = path.parent().unwrap_or(Path::new("."));
    let mut runs: Vec<PlannedRun> = vec![];
    for (gi, g) in f.group.iter().enumerate() {
        let gname = format!("group {}", gi + 1);
        let case_path = base_dir.join(&g.case);
        let text =
            std::fs::read_to_string(&case_path).map_err(|e| err(format!("{gname}: {}: {e}", case_path.display())))?;
        let mut base: toml::Table =
            toml::from_str(&text).map_err(|e| err(format!("{gname}: {}: {e}", case_path.display())))?;
        for (k, v) in &g.set {
            set_path(&mut base, &alias(k), v.clone()).map_err(|m| err(format!("{gname}: set: {m}")))?;
        }
        // the varied keys and their lists
        let mut axes: Vec<(String, Vec<toml::Value>)> = vec![];
        // each axis's label in the run names: the key as written, its last part
        let mut labels: std::collections::HashMap<String, String> = Default::default();
        for (k, v) in &g.vary {
            labels.insert(alias(k), k.rsplit('.').next().unwrap_or(k).to_string());
            match v {
                toml::Value::Array(a) if !a.is_empty() => axes.push((alias(k), a.clone())),
                _ => return Err(err(format!("{gname}: vary.{k}: a non-empty list of values"))),
            }
        }
        let combos: Vec<Vec<(String, toml::Value)>> = match g.mode {
            Mode::Zip => {
                let n = axes.first().map_or(1, |a| a.1.len());
                if let Some(a) = axes.iter().find(|a| a.1.len() != n) {
                    return Err(err(format!("{gname}: mode zip: `{}` has {} values, not {n}", a.0, a.1.len())));
                }
                (0..n).map(|i| axes.iter().map(|a| (a.0.clone(), a.1[i].clone())).collect()).collect()
            }
            Mode::Product => axes.iter().fold(vec![vec![]], |acc, (k, vals)| {
                acc.iter()
                    .flat_map(|c| {
                        vals.iter().map(move |v| {
                            let mut c = c.clone();
                            c.push((k.clone(), v.clone()));
                            c
                        })
                    })
                    .collect()
            }),
        };
        for combo in combos {
            let mut doc = base.clone();
            for (k, v) in &combo {
                set_path(&mut doc, k, v.clone()).map_err(|m| err(format!("{gname}: vary: {m}")))?;
            }
            let case_text = toml::to_string(&doc).map_err(|e| err(format!("{gname}: {e}")))?;
            let prefix = g.name.clone().unwrap_or_else(|| {
                doc.get("case").and_then(|c| c.get("name")).and_then(|n| n.as_str()).unwrap_or("run").to_string()
            });
            let mut name = value_label(&toml::Value::String(prefix));
            for (k, v) in &combo {
                name.push_str(&format!("_{}-{}", labels[k], value_label(v)));
            }
            let case = Case::parse(&case_text, &format!("{file}: run {name}"), &Overrides::default())
                .map_err(|e| err(format!("{gname}: {e}")))?;
            if runs.iter().any(|r| r.name == name) {
                return Err(err(format!("two runs are named `{name}`; give the groups names")));
            }
            let ps = crate::geometry::build(&case);
            runs.push(PlannedRun {
                name,
                base: g.case.clone(),
                varied: combo.iter().map(|(k, v)| (k.clone(), v.to_string())).collect(),
                particles: ps.len(),
                steps_estimate: crate::auto::steps_estimate(&case, ps.len()),
                t_end_s: case.case.t_end_s,
                case_text,
                case: Some(case),
            });
        }
    }
    Ok(Plan { name: f.sweep.name, backend: f.sweep.backend.unwrap_or_default(), runs })
}

/// The plan as a table: run, particles, steps, particle-steps.
pub fn plan_table(p: &Plan) -> String {
    let mut s = format!("{:<48} {:>10} {:>10} {:>14}\n", "run", "particles", "steps", "particle-steps");
    for r in &p.runs {
        s.push_str(&format!("{:<48} {:>10} {:>10} {:>14.3e}\n", r.name, r.particles, r.steps_estimate, r.cost()));
    }
    let total: f64 = p.runs.iter().map(|r| r.cost()).sum();
    s.push_str(&format!(
        "{} runs, {:.3e} particle-steps in all (steps at dt = C h / c0; the flow's speed adds some)\n",
        p.runs.len(),
        total
    ));
    s
}

/// Write the sweep's folder: `plan.json`, `runs.txt`, `cases/<run>.toml`, `logs/`.
pub fn materialise(p: &Plan, dir: &Path) -> Result<(), SweepError> {
    for d in [dir.to_path_buf(), dir.join("cases"), dir.join("logs")] {
        std::fs::create_dir_all(&d).map_err(io(&d))?;
    }
    for r in &p.runs {
        let path = dir.join("cases").join(format!("{}.toml", r.name));
        let text = format!("# run {} of sweep {}: {} with {:?}\n{}", r.name, p.name, r.base, r.varied, r.case_text);
        let unchanged = std::fs::read_to_string(&path).is_ok_and(|t| t == text);
        if !unchanged {
            checkpoint::write_atomic(&path, text.as_bytes()).map_err(io(&path))?;
        }
    }
    let names: String = p.runs.iter().map(|r| format!("{}\n", r.name)).collect();
    let path = dir.join("runs.txt");
    checkpoint::write_atomic(&path, names.as_bytes()).map_err(io(&path))?;
    let path = dir.join("plan.json");
    let json = serde_json::to_string_pretty(p).expect("plan serialises") + "\n";
    checkpoint::write_atomic(&path, json.as_bytes()).map_err(io(&path))?;
    Ok(())
}

/// What a run's folder says: (status, t reached, t_end, steps, wall time s).
#[derive(Clone, Debug, Serialize)]
pub struct RunState {
    pub name: String,
    pub status: String,
    pub t_reached_s: Option<f64>,
    pub t_end_s: f64,
    pub steps: Option<u64>,
    pub wall_time_s: Option<f64>,
}

fn alive(pid: u64) -> bool {
    unsafe { libc::kill(pid as libc::pid_t, 0) == 0 }
}

/// The state of every run of the sweep in `dir` (from plan.json and each run.json). A run whose
/// run.json says running, on this host, with no process of its pid, was killed: "interrupted"
/// when its checkpoint is there (it resumes), else "failed".
pub fn status(dir: &Path) -> Result<Vec<RunState>, SweepError> {
    let path = dir.join("plan.json");
    let text = std::fs::read_to_string(&path).map_err(io(&path))?;
    let p: Plan = serde_json::from_str(&text)
        .map_err(|e| SweepError::File { file: path.display().to_string(), message: e.to_string() })?;
    let host = hostname();
    Ok(p.runs
        .iter()
        .map(|r| {
            let rd = dir.join(&r.name);
            let js = std::fs::read_to_string(rd.join("run.json"))
                .ok()
                .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
            let mut st = RunState {
                name: r.name.clone(),
                status: "pending".into(),
                t_reached_s: None,
                t_end_s: r.t_end_s,
                steps: None,
                wall_time_s: None,
            };
            if let Some(js) = js {
                let s = js["status"].as_str().unwrap_or("?").to_string();
                st.t_reached_s = js["t_reached_s"].as_f64();
                st.steps = js["steps"].as_u64();
                st.wall_time_s = js["wall_time_s"].as_f64();
                st.status = if s == "running" {
                    let ours = js["host"].as_str() == Some(host.as_str());
                    let gone = ours && js["pid"].as_u64().is_some_and(|p| !alive(p));
                    if !gone {
                        "running".into()
                    } else if rd.join(checkpoint::FILE_NAME).exists() {
                        "interrupted".into()
                    } else {
                        "failed".into()
                    }
                } else if s.starts_with("failed") {
                    "failed".into()
                } else {
                    s
                };
            }
            st
        })
        .collect())
}

pub fn status_table(states: &[RunState]) -> String {
    let mut s = format!("{:<48} {:<12} {:>16} {:>8} {:>10}\n", "run", "status", "t / t_end (s)", "steps", "wall (s)");
    for r in states {
        let t = r.t_reached_s.map_or("-".into(), |t| format!("{t:.4} / {}", r.t_end_s));
        let steps = r.steps.map_or("-".into(), |x| x.to_string());
        let wall = r.wall_time_s.map_or("-".into(), |w| format!("{w:.1}"));
        s.push_str(&format!("{:<48} {:<12} {:>16} {:>8} {:>10}\n", r.name, r.status, t, steps, wall));
    }
    let count = |k: &str| states.iter().filter(|r| r.status == k).count();
    s.push_str(&format!(
        "{} runs: {} completed, {} running, {} interrupted, {} failed, {} pending\n",
        states.len(),
        count("completed"),
        count("running"),
        count("interrupted"),
        count("failed"),
        count("pending")
    ));
    s
}

/// What this machine computes with, for run.json and the reports: the processor's model (from
/// /proc/cpuinfo where there is one), the threads the CPU path runs on and the logical CPUs there
/// are, and the operating system and architecture; a GPU run names its adapter beside it.
pub fn machine() -> String {
    let model =
        crate::cpu::work::cpuinfo("model name").filter(|m| !m.is_empty()).unwrap_or_else(|| "unknown processor".into());
    let cpus = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    format!(
        "{model}, {} of {cpus} logical CPUs, {} {}",
        rayon::current_num_threads(),
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

/// This machine's name (for run.json and the status of killed runs).
pub fn hostname() -> String {
    let mut buf = [0u8; 256];
    let ok = unsafe { libc::gethostname(buf.as_mut_ptr() as *mut libc::c_char, buf.len()) } == 0;
    if !ok {
        return String::new();
    }
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    String::from_utf8_lossy(&buf[..end]).into_owned()
}

/// Options of a Slurm job array.
#[derive(Clone, Debug, Default)]
pub struct Slurm {
    pub partition: Option<String>,
    pub time: Option<String>,
    pub gpus_per_task: Option<u32>,
    pub cpus_per_task: Option<u32>,
}

fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// The job-array script of a materialised sweep: one task per run, each `exec remous run
/// ... --continue`, so that a requeued or preempted task goes on from its checkpoint; Slurm's
/// warning signal (SIGTERM to the task, 120 s before its time limit) makes remous checkpoint.
pub fn slurm_script(p: &Plan, dir: &Path, exe: &Path, backend: Backend, o: &Slurm) -> String {
    let d = dir.display().to_string();
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!("#SBATCH --job-name={}\n", quote(&format!("remous-{}", p.name))));
    s.push_str(&format!("#SBATCH --array=0-{}\n", p.runs.len().saturating_sub(1)));
    s.push_str(&format!("#SBATCH --output={}\n", quote(&format!("{d}/logs/task-%a.out"))));
    s.push_str("#SBATCH --open-mode=append\n#SBATCH --requeue\n#SBATCH --signal=B:TERM@120\n");
    s.push_str(&format!("#SBATCH --cpus-per-task={}\n", o.cpus_per_task.unwrap_or(1)));
    if let Some(x) = &o.partition {
        s.push_str(&format!("#SBATCH --partition={}\n", quote(x)));
    }
    if let Some(x) = &o.time {
        s.push_str(&format!("#SBATCH --time={x}\n"));
    }
    if let Some(x) = o.gpus_per_task {
        s.push_str(&format!("#SBATCH --gpus-per-task={x}\n"));
    }
    s.push_str("set -euo pipefail\n");
    s.push_str("export RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
    s.push_str(&format!("SWEEP={}\n", quote(&d)));
    s.push_str("RUN=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$SWEEP/runs.txt\")\n");
    s.push_str("echo \"task $SLURM_ARRAY_TASK_ID: $RUN (restart ${SLURM_RESTART_COUNT:-0}) on $(hostname)\"\n");
    s.push_str(&format!(
        "exec {} run \"$SWEEP/cases/$RUN.toml\" --out \"$SWEEP/$RUN\" --continue --quiet --backend {}\n",
        quote(&exe.display().to_string()),
        backend.name()
    ));
    s
}

/// Whether `dir` holds the completed run of `r`'s case.
fn complete(dir: &Path, r: &PlannedRun) -> bool {
    let Some(case) = &r.case else { return false };
    std::fs::read_to_string(dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v["status"] == "completed" && v["case_hash"] == checkpoint::case_hash(case).as_str())
}

/// How a local sweep ended.
pub struct LocalEnd {
    pub states: Vec<RunState>,
    /// The signal that stopped the sweep, if one did.
    pub signal: Option<i32>,
}

/// Run the materialised sweep in `dir` here, `jobs` runs at a time, each a `remous run
/// --continue` process of its own (its stderr in `logs/<run>.log`; RAYON_NUM_THREADS = cores /
/// jobs), a line per run as it starts and ends and one for the sweep. A SIGINT or SIGTERM
/// (with [`crate::signals::install`]) is passed on to the runs in flight, which checkpoint, and
/// no further run starts; the same command goes on from there.
pub fn run_local(
    p: &Plan,
    dir: &Path,
    exe: &Path,
    backend: Backend,
    jobs: usize,
    quiet: bool,
) -> Result<LocalEnd, SweepError> {
    use std::os::unix::process::CommandExt;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = jobs.max(1);
    let threads = (cores / jobs).max(1);
    let total = p.runs.len();
    let mut next = 0usize;
    let mut running: Vec<(usize, std::process::Child, std::time::Instant)> = vec![];
    let (mut ok, mut bad) = (0usize, 0usize);
    let mut forwarded = false;
    loop {
        let sig = crate::signals::requested();
        if let (Some(sig), false) = (sig, forwarded) {
            for (_, child, _) in &running {
                unsafe { libc::kill(child.id() as libc::pid_t, sig) };
            }
            forwarded = true;
        }
        while sig.is_none() && running.len() < jobs && next < total {
            let r = &p.runs[next];
            if complete(&dir.join(&r.name), r) {
                ok += 1;
                if !quiet {
                    eprintln!("[{}/{total}] {}: complete already", next + 1, r.name);
                }
                next += 1;
                continue;
            }
            let log = dir.join("logs").join(format!("{}.log", r.name));
            let file = std::fs::OpenOptions::new().create(true).append(true).open(&log).map_err(io(&log))?;
            let child = std::process::Command::new(exe)
                .arg("run")
                .arg(dir.join("cases").join(format!("{}.toml", r.name)))
                .arg("--out")
                .arg(dir.join(&r.name))
                .args(["--continue", "--quiet", "--backend", backend.name()])
                .env("RAYON_NUM_THREADS", threads.to_string())
                .stdout(std::process::Stdio::null())
                .stderr(file)
                // a group of its own: a Ctrl-C reaches the sweep, which passes it on once
                .process_group(0)
                .spawn()
                .map_err(io(exe))?;
            if !quiet {
                eprintln!("[{}/{total}] {}: started", next + 1, r.name);
            }
            running.push((next, child, std::time::Instant::now()));
            next += 1;
        }
        if running.is_empty() {
            break;
        }
        let mut i = 0;
        while i < running.len() {
            let done = running[i].1.try_wait().map_err(io(exe))?;
            match done {
                None => i += 1,
                Some(st) => {
                    let (k, _, t0) = running.remove(i);
                    let what = match st.code() {
                        Some(0) => {
                            ok += 1;
                            "completed".to_string()
                        }
                        Some(130) | Some(143) => "interrupted (checkpoint written)".to_string(),
                        Some(c) => {
                            bad += 1;
                            format!("failed (exit {c}; logs/{}.log)", p.runs[k].name)
                        }
                        None => {
                            bad += 1;
                            "killed".to_string()
                        }
                    };
                    if !quiet {
                        eprintln!(
                            "[{}/{total}] {}: {what} in {:.1} s; sweep: {ok} completed, {bad} failed, {} running, {} to start",
                            k + 1,
                            p.runs[k].name,
                            t0.elapsed().as_secs_f64(),
                            running.len(),
                            total - next
                        );
                    }
                }
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    Ok(LocalEnd { states: status(dir)?, signal: crate::signals::requested() })
}
