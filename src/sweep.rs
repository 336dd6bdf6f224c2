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

use crate::backend::Backend;
use crate::case::{Case, Overrides};
use crate::checkpoint;
pub use crate::host::{hostname, machine};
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
    /// The sweep file it was planned from.
    #[serde(default)]
    pub file: Option<String>,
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
    if let Some(m) = bad_sweep_name(&f.sweep.name) {
        return Err(err(m));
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
        let base_text = text.clone();
        for (k, v) in &g.set {
            set_path(&mut base, &alias(k), v.clone()).map_err(|m| err(format!("{gname}: set: {m}")))?;
        }
        if let Some(k) = g.vary.keys().find(|k| g.set.keys().any(|s| alias(s) == alias(k))) {
            return Err(err(format!(
                "{gname}: `{k}` is both set and varied: set it for every run, or vary it, not both"
            )));
        }
        if g.vary.is_empty() {
            eprintln!("warning: {file}: {gname} varies nothing (`vary` empty or absent): it is one run");
        }
        let (combos, labels) = combos(g).map_err(|m| err(format!("{gname}: {m}")))?;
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
            let case = match Case::parse(&case_text, &format!("{file}: run {name}"), &Overrides::default()) {
                Ok(c) => c,
                Err(e) => {
                    let at =
                        Culprit { src: &src, group: gi, set: &g.set, vary: &g.vary, combo: &combo, base: &base_text };
                    return Err(SweepError::File { file: file.clone(), message: at.explain(&case_path, &name, e) });
                }
            };
            if runs.iter().any(|r| r.name == name) {
                return Err(err(format!("two runs are named `{name}`; give the groups names")));
            }
            let ps = crate::geometry::build(&case);
            runs.push(PlannedRun {
                name,
                base: g.case.clone(),
                varied: combo.iter().map(|(k, v)| (k.clone(), v.to_string())).collect(),
                particles: ps.len(),
                steps_estimate: crate::params::steps_estimate(&case, ps.len()),
                t_end_s: case.case.t_end_s,
                case_text,
                case: Some(case),
            });
        }
    }
    if let Some(m) = same_runs(&runs) {
        return Err(err(m));
    }
    let file = Some(path.canonicalize().unwrap_or_else(|_| path.to_path_buf()).display().to_string());
    Ok(Plan { name: f.sweep.name, file, backend: f.sweep.backend.unwrap_or_default(), runs })
}

/// Why a sweep's name cannot name its folder, sweeps/<name>; None for a good one.
fn bad_sweep_name(name: &str) -> Option<String> {
    let safe = |c: char| c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '_';
    if !name.is_empty() && name.chars().all(safe) && !name.chars().all(|c| c == '.') {
        return None;
    }
    let suggest: String = name.chars().map(|c| if safe(c) { c } else { '_' }).collect();
    Some(format!(
        "`sweep.name` {name:?}: the sweep's folder is sweeps/<name>, so the name is one path component of \
         letters, digits, `.`, `-` and `_` (not `.` or `..`){}",
        if suggest.chars().all(|c| c == '.' || c == '_') {
            String::new()
        } else {
            format!("; for example {suggest:?}")
        }
    ))
}

/// A group's runs: each combination of its varied values (zip or product), and each varied key's
/// label in the run names (the key as written, its last part).
#[allow(clippy::type_complexity)]
fn combos(g: &Group) -> Result<(Vec<Vec<(String, toml::Value)>>, std::collections::HashMap<String, String>), String> {
    // the varied keys and their lists
    let mut axes: Vec<(String, Vec<toml::Value>)> = vec![];
    let mut labels: std::collections::HashMap<String, String> = Default::default();
    for (k, v) in &g.vary {
        labels.insert(alias(k), k.rsplit('.').next().unwrap_or(k).to_string());
        match v {
            toml::Value::Array(a) if !a.is_empty() => axes.push((alias(k), a.clone())),
            _ => return Err(format!("vary.{k}: a non-empty list of values")),
        }
    }
    let combos: Vec<Vec<(String, toml::Value)>> = match g.mode {
        Mode::Zip => {
            let n = axes.first().map_or(1, |a| a.1.len());
            if let Some(a) = axes.iter().find(|a| a.1.len() != n) {
                return Err(format!("mode zip: `{}` has {} values, not {n}", a.0, a.1.len()));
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
    Ok((combos, labels))
}

/// Two runs that differ only in what their closure does not use would be the same run: the
/// error naming the first such pair.
fn same_runs(runs: &[PlannedRun]) -> Option<String> {
    for (i, a) in runs.iter().enumerate() {
        for b in &runs[i + 1..] {
            let (Some(ca), Some(cb)) = (&a.case, &b.case) else { continue };
            if in_effect(ca) == in_effect(cb) {
                let differ: Vec<String> = a
                    .varied
                    .iter()
                    .filter(|(k, v)| b.varied.iter().any(|(kb, vb)| kb == k && vb != v))
                    .map(|(k, _)| format!("`{k}`"))
                    .collect();
                return Some(format!(
                    "runs {} and {} would be the same run: they differ only in {}, which the {} closure does not use",
                    a.name,
                    b.name,
                    if differ.is_empty() { "keys".to_string() } else { differ.join(", ") },
                    ca.closure.kind.name()
                ));
            }
        }
    }
    None
}

/// A case as far as it changes the run: its closure by its kind and the constants in force.
fn in_effect(case: &Case) -> String {
    let mut v = serde_json::to_value(case).expect("a case serialises");
    v["closure"] = serde_json::json!({ "type": case.closure.kind.name(), "in_force": case.closure.in_force(case) });
    v.to_string()
}

/// What a generated case's refusal is due to: a key the sweep file sets or varies (named by its
/// own line), or the base case (named by the base case file's line).
struct Culprit<'a> {
    src: &'a str,
    group: usize,
    set: &'a toml::Table,
    vary: &'a toml::Table,
    combo: &'a [(String, toml::Value)],
    base: &'a str,
}

impl Culprit<'_> {
    /// The line (1-based) in the sweep file where group `self.group`'s key `key` (as written)
    /// stands: the first line of that group holding it before an `=`, else the group's header.
    fn line_of(&self, key: &str) -> usize {
        let mut group = None;
        let mut header = 1;
        for (i, raw) in self.src.lines().enumerate() {
            let line = raw.trim();
            if line.starts_with("[[group]]") {
                group = Some(group.map_or(0, |g| g + 1));
                if group == Some(self.group) {
                    header = i + 1;
                }
                continue;
            }
            if group != Some(self.group) {
                continue;
            }
            let holds = |k: &str| {
                line.match_indices(k).any(|(at, _)| {
                    let before = line[..at].chars().last();
                    let after = line[at + k.len()..].trim_start();
                    !before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
                        && (after.starts_with('=')
                            || after.starts_with("\"") && after[1..].trim_start().starts_with('='))
                })
            };
            if holds(key) || holds(&format!("\"{key}\"")) {
                return i + 1;
            }
        }
        header
    }

    /// The refusal `e` of a generated case explained for the sweep file's reader.
    fn explain(&self, case_path: &Path, run: &str, e: crate::case::CaseError) -> String {
        use crate::case::CaseError;
        let what = |e: &CaseError| match e {
            CaseError::Invalid { key, message, .. } | CaseError::Override { key, message, .. } => {
                format!("`{key}`: {message}")
            }
            CaseError::Parse { message, .. } => toml_reason(message),
            CaseError::Io { .. } => e.to_string(),
        };
        let g = self.group + 1;
        // the base case alone fails the same way: its own file and line
        if let Err(b) = Case::parse(self.base, &case_path.display().to_string(), &Overrides::default()) {
            if what(&b) == what(&e) {
                return format!("group {g} (run {run}): the base case: {b}");
            }
        }
        // else the first key whose value, put into the base case, makes it fail
        let written = |k: &str| self.vary.keys().find(|w| alias(w) == k).cloned().unwrap_or_else(|| k.to_string());
        let keys = self
            .set
            .iter()
            .map(|(k, v)| (format!("set.{k}"), k.clone(), v.clone()))
            .chain(self.combo.iter().map(|(k, v)| (format!("vary.{}", written(k)), k.clone(), v.clone())));
        let mut doc: toml::Table = toml::from_str(self.base).unwrap_or_default();
        for (shown, k, v) in keys {
            let path = alias(&k);
            let _ = set_path(&mut doc, &path, v.clone());
            let text = toml::to_string(&doc).unwrap_or_default();
            if let Err(ek) = Case::parse(&text, "", &Overrides::default()) {
                let written = shown.split_once('.').map_or(shown.as_str(), |(_, k)| k);
                return format!(
                    "line {}: group {g}, `{shown}` = {v} (run {run}): {}",
                    self.line_of(written),
                    what(&ek)
                );
            }
        }
        format!("group {g} (run {run}): {}", what(&e))
    }
}

/// A TOML error's reason, without the line and column of a generated text.
fn toml_reason(message: &str) -> String {
    let lines: Vec<&str> = message.lines().map(str::trim).collect();
    let reason: Vec<&str> = lines
        .iter()
        .copied()
        .filter(|l| !l.is_empty() && !l.starts_with("TOML parse error") && !l.starts_with('|') && !l.starts_with('^'))
        .filter(|l| !l.split_once('|').is_some_and(|(n, _)| n.trim().chars().all(|c| c.is_ascii_digit())))
        .collect();
    if reason.is_empty() {
        message.to_string()
    } else {
        reason.join(" ")
    }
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

/// Where `dir` holds a sweep already, whether `p` is that sweep: the same runs, each of the same
/// case. Err with what differs (naming both sweep files) where it is another.
pub fn check_same_sweep(p: &Plan, dir: &Path) -> Result<(), String> {
    let Ok(text) = std::fs::read_to_string(dir.join("plan.json")) else { return Ok(()) };
    let old: Option<Plan> = serde_json::from_str(&text).ok();
    let old_file = old.as_ref().and_then(|o| o.file.clone()).unwrap_or_else(|| "a sweep file not recorded".into());
    let old_names: Vec<String> = match &old {
        Some(o) => o.runs.iter().map(|r| r.name.clone()).collect(),
        None => std::fs::read_to_string(dir.join("runs.txt")).unwrap_or_default().lines().map(str::to_string).collect(),
    };
    let new_names: Vec<String> = p.runs.iter().map(|r| r.name.clone()).collect();
    let gone: Vec<&String> = old_names.iter().filter(|n| !new_names.contains(n)).collect();
    let added: Vec<&String> = new_names.iter().filter(|n| !old_names.contains(n)).collect();
    let changed: Vec<&String> = p
        .runs
        .iter()
        .filter(|r| old_names.contains(&r.name))
        .filter(|r| {
            let text = std::fs::read_to_string(dir.join("cases").join(format!("{}.toml", r.name))).unwrap_or_default();
            // the first line names the sweep; the case is the rest
            text.split_once('\n').map(|(_, c)| c) != Some(r.case_text.as_str())
        })
        .map(|r| &r.name)
        .collect();
    if gone.is_empty() && added.is_empty() && changed.is_empty() {
        return Ok(());
    }
    let list = |v: &[&String]| {
        let head: Vec<&str> = v.iter().take(3).map(|s| s.as_str()).collect();
        if v.len() > 3 {
            format!("{} and {} more", head.join(", "), v.len() - 3)
        } else {
            head.join(", ")
        }
    };
    let mut what = vec![];
    if !added.is_empty() {
        what.push(format!("{} runs it does not have ({})", added.len(), list(&added)));
    }
    if !gone.is_empty() {
        what.push(format!("not its {} runs {}", gone.len(), list(&gone)));
    }
    if !changed.is_empty() {
        what.push(format!("other cases for {} of its runs ({})", changed.len(), list(&changed)));
    }
    Err(format!(
        "{} holds the sweep `{}` planned from {old_file}; {} plans {}: choose another --out, or pass --force to \
         plan it there (the other runs' folders stay)",
        dir.display(),
        old.as_ref().map_or("?", |o| o.name.as_str()),
        p.file.as_deref().unwrap_or("this sweep file"),
        what.join(", ")
    ))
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
            crate::atomic::write_atomic(&path, text.as_bytes()).map_err(io(&path))?;
        }
    }
    let names: String = p.runs.iter().map(|r| format!("{}\n", r.name)).collect();
    let path = dir.join("runs.txt");
    crate::atomic::write_atomic(&path, names.as_bytes()).map_err(io(&path))?;
    let path = dir.join("plan.json");
    let json = serde_json::to_string_pretty(p).expect("plan serialises") + "\n";
    crate::atomic::write_atomic(&path, json.as_bytes()).map_err(io(&path))?;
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

/// Options of a Slurm job array.
#[derive(Clone, Debug, Default)]
pub struct Slurm {
    pub partition: Option<String>,
    /// Each task's time limit as Slurm writes it ([`slurm_seconds`] checks it); None: from the
    /// plan ([`default_time_s`]).
    pub time: Option<String>,
    pub gpus_per_task: Option<u32>,
    pub cpus_per_task: Option<u32>,
    /// At most so many tasks at once (`--array=...%N`).
    pub max_parallel: Option<u32>,
}

/// Seconds of a Slurm time limit: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M` or `D-H:M:S`, minutes and
/// seconds below 60, hours below 24 after a day count; Err says what is wrong.
pub fn slurm_seconds(t: &str) -> Result<u64, String> {
    let bad = |why: &str| Err(format!("--time {t:?}: {why} (Slurm's forms: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S)"));
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => match d.parse::<u64>() {
            Ok(d) => (Some(d), r),
            Err(_) => return bad("the days are not a number"),
        },
        None => (None, t),
    };
    let parts: Vec<&str> = rest.split(':').collect();
    if parts.is_empty()
        || parts.len() > 3
        || parts.iter().any(|p| p.is_empty() || !p.chars().all(|c| c.is_ascii_digit()))
    {
        return bad("not a time");
    }
    let n: Vec<u64> = parts.iter().map(|p| p.parse::<u64>().unwrap_or(u64::MAX)).collect();
    let (h, m, sec) = match (days.is_some(), n.len()) {
        (false, 1) => (0, n[0], 0),
        (false, 2) => (0, n[0], n[1]),
        (false, _) => (n[0], n[1], n[2]),
        (true, 1) => (n[0], 0, 0),
        (true, 2) => (n[0], n[1], 0),
        (true, _) => (n[0], n[1], n[2]),
    };
    let minutes_only = days.is_none() && n.len() == 1;
    if (!minutes_only && m >= 60) || sec >= 60 || (days.is_some() && h >= 24) {
        return bad("minutes and seconds run to 59, hours after a day count to 23");
    }
    // a number too large for a time limit (one that overflows the seconds) is refused
    let total = days
        .unwrap_or(0)
        .checked_mul(86_400)
        .and_then(|d| d.checked_add(h.checked_mul(3_600)?))
        .and_then(|t| t.checked_add(m.checked_mul(60)?))
        .and_then(|t| t.checked_add(sec));
    let Some(total) = total else { return bad("too long a time") };
    if total == 0 {
        return bad("a time limit of 0");
    }
    Ok(total)
}

/// Slurm's form H:MM:SS of `s` seconds.
pub fn slurm_time(s: u64) -> String {
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// The particle-steps a second a task's CPU is taken to make when no `--time` is given: a quarter
/// of what one core of the reference machine makes on the CPU path (about 5e5), so a margin of
/// two for a slower core or a busier node on top of the estimate's own.
pub const SLURM_RATE_PER_CPU: f64 = 2.5e5;

/// A task's time limit from the plan where `--time` is not given: the largest run's
/// particle-steps at [`SLURM_RATE_PER_CPU`] a CPU, at least 10 minutes, in whole minutes. A run
/// that needs longer checkpoints and requeues itself at the limit (the script's USR1 trap).
pub fn default_time_s(p: &Plan, cpus: u32) -> u64 {
    let cost = p.runs.iter().map(|r| r.cost()).fold(0.0, f64::max);
    let s = cost / (SLURM_RATE_PER_CPU * cpus.max(1) as f64);
    ((s.max(600.0) / 60.0).ceil() * 60.0) as u64
}

/// Each task's memory where the plan says it (MiB): the largest run's particle estimate at the
/// host bytes a particle a run needs (the case check's figure), half again for a margin, at
/// least 1 GiB.
pub fn task_mem_mib(p: &Plan) -> u64 {
    let n = p.runs.iter().filter_map(|r| r.case.as_ref()).map(|c| c.particle_estimate()).fold(0.0, f64::max);
    let bytes = n * crate::case::HOST_BYTES_PER_PARTICLE * 1.5;
    ((bytes / (1u64 << 20) as f64).ceil() as u64).max(1024)
}

fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// The job-array script of a materialised sweep: one task per run, each `remous run ...
/// --continue`, so that a requeued or preempted task goes on from its checkpoint. Slurm's warning
/// signal (USR1 to the batch shell a quarter of the time limit, at most 120 s and at least 10 s,
/// before it) makes the script stop remous with SIGTERM (a checkpoint) and requeue its own task,
/// so a run longer than one time limit goes on in the next; a cancel or a requeue by hand (SIGTERM
/// from Slurm to every process of the task) stops remous with its checkpoint, without a requeue.
pub fn slurm_script(p: &Plan, dir: &Path, exe: &Path, backend: Backend, o: &Slurm) -> String {
    let d = dir.display().to_string();
    let cpus = o.cpus_per_task.unwrap_or(1);
    let limit = o.time.as_deref().and_then(|t| slurm_seconds(t).ok()).unwrap_or_else(|| default_time_s(p, cpus));
    let lead = (limit / 4).clamp(10, 120);
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!("#SBATCH --job-name={}\n", quote(&format!("remous-{}", p.name))));
    let throttle = o.max_parallel.map_or(String::new(), |n| format!("%{n}"));
    s.push_str(&format!("#SBATCH --array=0-{}{throttle}\n", p.runs.len().saturating_sub(1)));
    s.push_str(&format!("#SBATCH --output={}\n", quote(&format!("{d}/logs/task-%a.out"))));
    s.push_str(&format!("#SBATCH --open-mode=append\n#SBATCH --requeue\n#SBATCH --signal=B:USR1@{lead}\n"));
    s.push_str(&format!("#SBATCH --cpus-per-task={cpus}\n"));
    s.push_str(&format!("#SBATCH --time={}\n", o.time.clone().unwrap_or_else(|| slurm_time(limit))));
    s.push_str(&format!("#SBATCH --mem={}M\n", task_mem_mib(p)));
    if let Some(x) = &o.partition {
        s.push_str(&format!("#SBATCH --partition={}\n", quote(x)));
    }
    if let Some(x) = o.gpus_per_task {
        s.push_str(&format!("#SBATCH --gpus-per-task={x}\n"));
    }
    s.push_str("set -uo pipefail\n");
    s.push_str("export RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
    s.push_str(&format!("SWEEP={}\n", quote(&d)));
    s.push_str("RUN=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$SWEEP/runs.txt\")\n");
    s.push_str("echo \"task $SLURM_ARRAY_TASK_ID: $RUN (restart ${SLURM_RESTART_COUNT:-0}) on $(hostname)\"\n");
    s.push_str(&format!(
        "{} run \"$SWEEP/cases/$RUN.toml\" --out \"$SWEEP/$RUN\" --continue --quiet --backend {} &\n",
        quote(&exe.display().to_string()),
        backend.name()
    ));
    s.push_str(
        "CHILD=$!\n\
         # the time limit near: a checkpoint (SIGTERM to remous), then this task again, from it\n\
         near_limit() {\n\
         \x20   echo \"task $SLURM_ARRAY_TASK_ID: time limit near; checkpointing and requeueing\"\n\
         \x20   kill -TERM \"$CHILD\" 2>/dev/null\n\
         \x20   wait \"$CHILD\"\n\
         \x20   rc=$?\n\
         \x20   if [ \"$rc\" = 143 ] || [ \"$rc\" = 0 ]; then\n\
         \x20       [ \"$rc\" = 0 ] || scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n\
         \x20   fi\n\
         \x20   exit \"$rc\"\n\
         }\n\
         # cancelled, requeued by hand or at the limit: Slurm sends SIGTERM to every process of\n\
         # the task, remous too (a second from here would stop it without its checkpoint)\n\
         stopped() {\n\
         \x20   wait \"$CHILD\"\n\
         \x20   exit $?\n\
         }\n\
         trap near_limit USR1\n\
         trap stopped TERM INT\n\
         wait \"$CHILD\"\n\
         exit $?\n",
    );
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
                            // as `sweep status` tells it: with its checkpoint the run resumes
                            use std::os::unix::process::ExitStatusExt;
                            let sig = st.signal().map_or("a signal".to_string(), |s| format!("signal {s}"));
                            if dir.join(&p.runs[k].name).join(checkpoint::FILE_NAME).exists() {
                                format!("interrupted (killed by {sig}; its checkpoint resumes)")
                            } else {
                                bad += 1;
                                format!("failed (killed by {sig}, no checkpoint; logs/{}.log)", p.runs[k].name)
                            }
                        }
                    };
                    // one line per run at its end, also with --quiet
                    {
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
