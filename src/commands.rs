//! The commands of the `remous` command line, each from its parsed arguments (crate::cli) to
//! an exit status: run, sweep, validate, bench, info.

use anyhow::Context;
use remous::case::{Case, CaseError, ClosureKind, Overrides};
use remous::kernel::KernelKind;
use remous::{Backend, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;

use crate::cli::*;

impl CaseArgs {
    pub fn load(&self) -> Result<Case, CaseError> {
        Case::load(&self.case, &self.over.overrides()).inspect(warn)
    }
}

/// Whether a file can be written at `path` (its folder there, the file not a folder), without
/// leaving it behind where it was not there.
fn writable(path: &std::path::Path) -> Result<(), String> {
    if path.is_dir() {
        return Err("is a folder".into());
    }
    let existed = path.exists();
    match std::fs::OpenOptions::new().create(true).append(true).open(path) {
        Ok(_) => {
            if !existed {
                let _ = std::fs::remove_file(path);
            }
            Ok(())
        }
        Err(e) => Err(e.to_string()),
    }
}

/// An output folder that names a file: refused (exit 2) before anything runs.
fn not_a_folder(out: &std::path::Path) -> Option<ExitCode> {
    (out.exists() && !out.is_dir()).then(|| {
        eprintln!("error: --out {}: a file, not a folder", out.display());
        ExitCode::from(2)
    })
}

/// A case's warnings (what its checks let through but its user should hear of), on stderr.
fn warn(case: &Case) {
    for w in &case.warnings {
        eprintln!("warning: {w}");
    }
}

impl OverrideArgs {
    fn overrides(&self) -> Overrides {
        Overrides {
            dr_m: self.dr,
            t_end_s: self.t_end,
            kernel: self.kernel,
            integrator: self.integrator,
            closure: self.closure,
            cell_reach: self.cell_reach,
            cell_reach_y: self.cell_reach_y,
        }
    }
}

/// `remous bench`: each closure's cost per step on each path, timed in rounds (crate::bench).
pub fn bench(a: BenchArgs) -> ExitCode {
    let case = match a.case.load() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let closures: Vec<ClosureKind> = match a.closures.as_deref() {
        None => vec![case.closure.kind],
        Some(list) => match parse_closures(list) {
            Ok(v) => v,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        },
    };
    // a JSON file that cannot be written is refused before anything is timed
    if let Some(path) = &a.json {
        if let Err(e) = writable(path) {
            eprintln!("error: --json {}: {e}", path.display());
            return ExitCode::from(2);
        }
    }
    // `auto` settles once, before any row is timed
    let mut backends: Vec<Backend> = vec![];
    for b in &a.backend {
        let choice = match b.resolve_for(&case, false) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(e.exit_code().max(1));
            }
        };
        if choice.requested == Backend::Auto {
            eprintln!("backend auto: {} ({})", choice.backend.name(), choice.reason);
        }
        if !backends.contains(&choice.backend) {
            backends.push(choice.backend);
        }
    }
    let rows = match remous::bench::rounds(&case, &closures, &backends, a.repeat, a.steps, a.warmup) {
        Ok(rows) => rows,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    println!("{} (dr = {} m, cell reach {}):", case.case.name, case.numerics.dr_m, case.numerics.reach_label());
    let mut seen = vec![];
    for r in &rows {
        if !seen.contains(&r.backend) {
            match r.backend {
                Backend::Cpu => println!("  cpu path: {} threads", rayon::current_num_threads()),
                _ => println!("  gpu path: {}", r.adapter),
            }
            seen.push(r.backend);
        }
    }
    print!("{}", remous::bench::table(&rows));
    let mut rows = rows;
    // two phases: the same case without its air beside it
    if case.two_phase() {
        let one = match remous::bench::rounds(&case.without_air(), &closures, &backends, a.repeat, a.steps, a.warmup) {
            Ok(rows) => rows,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
        };
        println!("the same case without its air:");
        print!("{}", remous::bench::table(&one));
        print!("{}", remous::bench::against_single_phase(&rows, &one));
        rows.extend(one);
    }
    if let Some(path) = &a.json {
        let json = serde_json::to_string_pretty(&rows).expect("rows serialise");
        if let Err(e) = std::fs::write(path, json + "\n") {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(1);
        }
    }
    ExitCode::SUCCESS
}

/// `remous sweep status DIR`: where each run of a sweep stands; 0 when every run completed.
fn sweep_status(dir: &std::path::Path) -> ExitCode {
    match remous::sweep::status(dir) {
        Ok(states) => {
            print!("{}", remous::sweep::status_table(&states));
            if states.iter().all(|s| s.status == "completed") {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

pub fn sweep(a: SweepArgs) -> ExitCode {
    use remous::sweep;
    if let Some(SweepCmd::Status { dir }) = &a.cmd {
        return sweep_status(dir);
    }
    let file = a.file.clone().expect("clap requires the sweep file");
    let plan = match sweep::plan(&file) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    // a bad Slurm option is refused before anything is written
    if let Some(t) = &a.time {
        if let Err(e) = sweep::slurm_seconds(t) {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    }
    if a.plan {
        print!("{}", sweep::plan_table(&plan));
        return ExitCode::SUCCESS;
    }
    let dir = a.out.clone().unwrap_or_else(|| PathBuf::from("sweeps").join(&plan.name));
    if let Some(code) = not_a_folder(&dir) {
        return code;
    }
    let backend = a.backend.unwrap_or(plan.backend);
    let fail = |e: &dyn std::fmt::Display| {
        eprintln!("error: {e}");
        ExitCode::from(1)
    };
    if !a.force {
        if let Err(e) = sweep::check_same_sweep(&plan, &dir) {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    }
    if let Err(e) = sweep::materialise(&plan, &dir) {
        return fail(&e);
    }
    // absolute paths: the runs and the job script may start elsewhere
    let dir = match dir.canonicalize() {
        Ok(d) => d,
        Err(e) => return fail(&e),
    };
    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => return fail(&e),
    };
    if a.slurm {
        if a.gpus_per_task.is_some() && backend == Backend::Cpu {
            eprintln!(
                "warning: --gpus-per-task with the CPU path (backend cpu): the runs will not use the GPUs asked for"
            );
        }
        let o = sweep::Slurm {
            partition: a.partition.clone(),
            time: a.time.clone(),
            gpus_per_task: a.gpus_per_task,
            cpus_per_task: a.cpus_per_task,
            max_parallel: a.max_parallel,
        };
        if a.time.is_none() {
            let t = sweep::default_time_s(&plan, a.cpus_per_task.unwrap_or(1));
            eprintln!(
                "no --time: each task gets {} (the largest run's particle-steps at {:.1e} a second a CPU, at least 10 minutes); a run that needs longer checkpoints and requeues itself",
                sweep::slurm_time(t),
                sweep::SLURM_RATE_PER_CPU
            );
        }
        let path = dir.join("sweep.sbatch");
        let script = sweep::slurm_script(&plan, &dir, &exe, backend, &o);
        if let Err(e) = remous::atomic::write_atomic(&path, script.as_bytes()) {
            return fail(&e);
        }
        eprintln!("{} runs; job-array script: {}", plan.runs.len(), path.display());
        if a.submit {
            match std::process::Command::new("sbatch").arg("--parsable").arg(&path).output() {
                Ok(o) if o.status.success() => {
                    let id = String::from_utf8_lossy(&o.stdout).trim().to_string();
                    println!("{id}");
                    eprintln!("submitted as job {id}; `remous sweep status {}` follows it", dir.display());
                }
                Ok(o) => return fail(&format!("sbatch: {}", String::from_utf8_lossy(&o.stderr).trim())),
                Err(e) => return fail(&format!("sbatch: {e}")),
            }
        }
        return ExitCode::SUCCESS;
    }
    remous::signals::install();
    match sweep::run_local(&plan, &dir, &exe, backend, a.jobs as usize, a.quiet) {
        Ok(end) => {
            print!("{}", sweep::status_table(&end.states));
            if let Some(sig) = end.signal {
                eprintln!(
                    "interrupted by {}: the runs in flight wrote their checkpoints; the same command goes on from there",
                    remous::signals::name(sig)
                );
                return ExitCode::from((128 + sig) as u8);
            }
            if end.states.iter().all(|s| s.status == "completed") {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(e) => fail(&e),
    }
}

pub fn run(a: RunArgs) -> ExitCode {
    remous::signals::install();
    if let Some(t) = a.checkpoint_every {
        if !(t.is_finite() && t > 0.0) {
            eprintln!("error: --checkpoint-every takes a positive number of seconds, not {t}");
            return ExitCode::from(2);
        }
    }
    let overrides = a.over.overrides();
    let mut out_dir: Option<PathBuf> = a.resume.clone();
    let result = if let Some(dir) = &a.resume {
        if overrides != Overrides::default() {
            eprintln!("error: --resume goes on with the case recorded in {}; it takes no case options", dir.display());
            return ExitCode::from(2);
        }
        if let Some(out) = &a.out {
            eprintln!(
                "error: --resume goes on in {} itself, its outputs there; it takes no --out (asked: {})",
                dir.display(),
                out.display()
            );
            return ExitCode::from(2);
        }
        let opts = RunOptions {
            out_dir: dir.clone(),
            backend: a.backend,
            force: a.force,
            progress: !a.quiet,
            case_file: None,
            overrides,
            checkpoint_every_s: a.checkpoint_every,
        };
        remous::resume(dir, &opts).with_context(|| format!("resume of {}", dir.display())).map(|s| (s, dir.clone()))
    } else {
        let file = a.case.clone().expect("clap requires a case without --resume");
        // a bad case: message, exit status 2, nothing written
        let case = match Case::load(&file, &overrides).inspect(warn) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
        let out = a
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("runs").join(format!("{}-{}", case.case.name, case.closure.kind.name())));
        out_dir = Some(out.clone());
        if let Some(code) = not_a_folder(&out) {
            return code;
        }
        // --continue: only this case's run is resumed, skipped or started over; with --force a
        // folder holding anything else is started afresh, as `run --force` does
        let continued = match a.continue_ {
            false => None,
            true => match remous::continue_in(&out, &case) {
                Ok(c) => Some(c),
                Err(e) if a.force && matches!(e, remous::RunError::ContinueRefused { .. }) => None,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(e.exit_code());
                }
            },
        };
        match continued {
            Some(remous::Continue::Resume) => {
                let opts = RunOptions {
                    progress: !a.quiet,
                    checkpoint_every_s: a.checkpoint_every,
                    ..RunOptions::new(&out, a.backend)
                };
                return report(
                    remous::resume(&out, &opts)
                        .with_context(|| format!("resume of {}", out.display()))
                        .map(|s| (s, out.clone())),
                    Some(out),
                );
            }
            Some(remous::Continue::Done) => {
                eprintln!("{}: complete already (run.json); nothing to do", out.display());
                return ExitCode::SUCCESS;
            }
            Some(remous::Continue::Start) | None => {}
        }
        let opts = RunOptions {
            out_dir: out.clone(),
            backend: a.backend,
            force: a.force || a.continue_,
            progress: !a.quiet,
            case_file: Some(file.clone()),
            overrides,
            checkpoint_every_s: a.checkpoint_every,
        };
        remous::run(&case, &opts).with_context(|| format!("run of {}", file.display())).map(|s| (s, out))
    };
    report(result, out_dir)
}

/// A run's end on the terminal, and its exit status.
fn report(result: anyhow::Result<(remous::RunSummary, PathBuf)>, out_dir: Option<PathBuf>) -> ExitCode {
    match result {
        Ok((s, out)) => {
            eprintln!(
                "{}: {} particles, {} steps to t = {:.4} s in {:.1} s ({:.3e} particle-steps/s), {} escaped; outputs in {}",
                s.case,
                s.particles,
                s.steps,
                s.t_reached_s,
                s.wall_time_s,
                s.particle_steps_per_second,
                s.escaped_particles,
                out.display()
            );
            if s.mach_max > remous::MACH_WARN {
                eprintln!(
                    "warning: the largest Mach number at the output times was {:.3} (|u| / c0 with c0 = {} m/s), above {}: \
                     the weakly-compressible model's density errors grow as Ma^2; raise fluid.c0_m_s to at least 10 times the largest speed{}",
                    s.mach_max,
                    s.c0_m_s,
                    remous::MACH_WARN,
                    if s.escaped_particles > 0 { format!(" ({} particles escaped)", s.escaped_particles) } else { String::new() }
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            let code = e.downcast_ref::<remous::RunError>().map_or(1, |r| r.exit_code());
            match e.downcast_ref::<remous::RunError>() {
                // not a failure: what happened, and how to go on
                Some(r @ remous::RunError::Interrupted { .. }) => eprintln!("{r}"),
                _ => eprintln!("error: {e:#}"),
            }
            if let (Some(remous::RunError::Io { .. }), Some(dir)) = (e.downcast_ref::<remous::RunError>(), &out_dir) {
                if dir.join(remous::checkpoint::FILE_NAME).exists() {
                    eprintln!(
                        "the outputs written so far and their checkpoint are intact: `remous run --resume {}` goes on from there",
                        dir.display()
                    );
                }
            }
            ExitCode::from(code)
        }
    }
}

pub fn validate(a: ValidateArgs) -> ExitCode {
    let all_choices = remous::validate::sensitivity_choices();
    let choice_labels: Vec<&str> = all_choices.iter().map(|c| c.label).filter(|l| *l != "baseline").collect();
    if a.choices.is_some() && a.suite != remous::validate::Suite::Sensitivity {
        eprintln!("error: --choices is for the sensitivity suite (--suite sensitivity)");
        return ExitCode::from(2);
    }
    let list = a.closures.clone().unwrap_or_else(|| {
        if matches!(a.suite, remous::validate::Suite::Sensitivity | remous::validate::Suite::TwoPhase) {
            "laminar,k-epsilon".into()
        } else {
            "all".into()
        }
    });
    let closures = match parse_closures(&list) {
        Ok(v) if !v.is_empty() => v,
        Ok(_) => {
            eprintln!("error: --closures is empty");
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    // emitting a sweep file renders no report: its scratch folder is a temporary one
    let scratch =
        a.emit_sweep.as_ref().map(|_| std::env::temp_dir().join(format!("remous-emit-{}", std::process::id())));
    let out = scratch.clone().or(a.out.clone()).unwrap_or_else(|| PathBuf::from("validation").join(a.suite.name()));
    if let Some(code) = not_a_folder(&out) {
        return code;
    }
    if let Err(e) = remous::validate::prepare(&out) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let opts = remous::validate::Options {
        suite: a.suite,
        backend: a.backend,
        closures,
        out_dir: out.clone(),
        fresh: a.fresh,
        report_only: a.report_only,
        progress: !a.quiet,
        from: a.from.clone(),
        emit_sweep: a.emit_sweep.clone(),
        choices: a.choices.as_ref().map(|l| l.split(',').map(|x| x.trim().to_string()).collect()),
        runs: a.runs.as_ref().map(|l| l.split(',').map(|x| x.trim().to_string()).filter(|x| !x.is_empty()).collect()),
    };
    if let Err(e) = check_selection(&a, &opts, &choice_labels) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    if let Some(file) = &a.emit_sweep {
        let r = remous::validate::validate(opts);
        if let Some(d) = &scratch {
            let _ = std::fs::remove_dir_all(d);
        }
        return match r {
            Ok(_) => {
                eprintln!("sweep file of the {} suite: {}", a.suite.name(), file.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(e.exit_code().max(1))
            }
        };
    }
    remous::signals::install();
    eprintln!("remous validate --suite {} into {}", a.suite.name(), out.display());
    outcome(remous::validate::validate(opts))
}

/// `--runs` and `--choices` against the suite's runs and choices.
fn check_selection(a: &ValidateArgs, opts: &remous::validate::Options, choice_labels: &[&str]) -> Result<(), String> {
    if let Some(runs) = &opts.runs {
        let labels: Vec<String> =
            remous::validate::suite_runs(&remous::validate::Plan::of(a.suite), a.suite, &opts.closures)
                .into_iter()
                .map(|p| p.label)
                .collect();
        // the sensitivity suite's runs are named once its first stage has run: any `sens-` label
        let known = |l: &String| {
            labels.contains(l) || (a.suite == remous::validate::Suite::Sensitivity && l.starts_with("sens-"))
        };
        if let Some(bad) = runs.iter().find(|l| !known(l)) {
            return Err(format!(
                "--runs: the {} suite has no run `{bad}` (its runs: {})",
                a.suite.name(),
                labels.join(", ")
            ));
        }
        if runs.is_empty() {
            return Err("--runs is empty".into());
        }
    }
    if let Some(bad) = opts.choices.iter().flatten().find(|x| !choice_labels.contains(&x.as_str())) {
        return Err(format!("--choices: no choice `{bad}` (choices: {})", choice_labels.join(", ")));
    }
    Ok(())
}

/// The suite's checks on stdout and the exit status: 1 when a tolerance fails, the error's
/// status when it stopped (130 or 143 when interrupted, its checkpoint written).
fn outcome(result: Result<remous::validate::Outcome, remous::RunError>) -> ExitCode {
    match result {
        Ok(o) => {
            println!("{:<36} {:<60} {:>14} {:>11} result", "item", "quantity", "value", "limit");
            for c in &o.checks {
                println!(
                    "{:<36} {:<60} {:>14} {:>11} {}",
                    c.item,
                    c.quantity,
                    c.value_text(),
                    c.limit_text(),
                    c.verdict()
                );
            }
            println!("{} tolerance checks failed; report: {} ({:.0} s)", o.failed(), o.report.display(), o.wall_time_s);
            if o.failed() > 0 {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            }
        }
        Err(e @ remous::RunError::Interrupted { .. }) => {
            // the run in flight left its checkpoint; the same command goes on from there
            let remous::RunError::Interrupted { signal, step, t, .. } = &e else { unreachable!() };
            eprintln!(
                "interrupted by {} at step {step}, t = {t:.6} s; checkpoint written: the same command goes on from there",
                remous::signals::name(*signal)
            );
            ExitCode::from(e.exit_code())
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code().max(1))
        }
    }
}

pub fn info(case: Option<&Case>) -> ExitCode {
    println!("remous {}", env!("CARGO_PKG_VERSION"));
    println!("backends:");
    println!("  cpu  Rust reference path, {} threads (rayon)", rayon::current_num_threads());
    print!("{}", remous::gpu::context::report());
    let auto = Backend::Auto.resolve();
    println!("--backend auto (the default) takes: {} ({})", auto.backend.name(), auto.reason);
    print!("{}", remous::auto::report());
    let names = |v: Vec<&str>| v.join(", ");
    println!("kernels: {}", names(KernelKind::ALL.iter().map(|k| k.name()).collect()));
    println!("integrators: symplectic (default), symplectic-euler");
    println!("density diffusion: none (default), molteni, fourtakas");
    println!("closures: {}", names(ClosureKind::ALL.iter().map(|c| c.name()).collect()));
    if let Some(case) = case {
        let n = remous::auto::RunFacts::of(case).particles;
        match Backend::Auto.resolve_for(case, false) {
            Ok(c) => {
                println!("--backend auto for {} ({n} particles): {} ({})", case.case.name, c.backend.name(), c.reason)
            }
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(e.exit_code().max(1));
            }
        }
    }
    ExitCode::SUCCESS
}
