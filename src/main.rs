//! The `remous` command line: run, validate, bench, info.

use anyhow::Context;
use clap::{Args, Parser, Subcommand};
use remous::case::{Case, CaseError, ClosureKind, Integrator, Overrides};
use remous::kernel::KernelKind;
use remous::{Backend, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;

/// remous: 2D weakly-compressible SPH for turbulent free-surface flows.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a case file and write its outputs (VTU+PVD, PNG, CSV, run.json).
    Run(RunArgs),
    /// Run the validation suite: every closure on the gate case against the experiment, Stoker,
    /// analytic cases; a table on stdout, report.md and figures in the output folder. Exit
    /// status 1 when a tolerance check fails.
    Validate(ValidateArgs),
    /// Time steps of a case after a warm-up: ms per step, particle-steps/s, memory, ms per pass.
    Bench(BenchArgs),
    /// Print what this build can run on: backends, adapters and limits, kernels, closures, and
    /// the figures `--backend auto` has measured here; with a case, which path `auto` would take
    /// for it and why.
    Info(InfoArgs),
    /// Run a sweep file's runs here (--jobs N) or as a Slurm job array (--slurm); `sweep status
    /// DIR` tells where each run stands.
    Sweep(SweepArgs),
}

#[derive(Args)]
struct InfoArgs {
    /// A case file: say which path `--backend auto` would take for it (from the cached figures;
    /// a run may probe where none is near).
    case: Option<PathBuf>,
    #[command(flatten)]
    over: OverrideArgs,
}

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
struct SweepArgs {
    #[command(subcommand)]
    cmd: Option<SweepCmd>,
    /// The sweep file (TOML, `[sweep] version = 1`).
    #[arg(required = true)]
    file: Option<PathBuf>,
    /// Print the runs and their cost (particles x steps); run nothing.
    #[arg(long)]
    plan: bool,
    /// The sweep's folder (default sweeps/<name>/).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Runs at a time on this machine.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    jobs: u64,
    /// Compute backend of every run (default: the sweep file's, else auto).
    #[arg(long, value_enum)]
    backend: Option<Backend>,
    /// Write a Slurm job-array script (sweep.sbatch in the sweep's folder) instead of running.
    #[arg(long)]
    slurm: bool,
    /// Slurm partition.
    #[arg(long, requires = "slurm")]
    partition: Option<String>,
    /// Slurm time limit of each task (HH:MM:SS).
    #[arg(long, requires = "slurm", value_name = "HH:MM:SS")]
    time: Option<String>,
    /// GPUs per task.
    #[arg(long, requires = "slurm", value_name = "N")]
    gpus_per_task: Option<u32>,
    /// CPUs per task (default 1; each run's threads).
    #[arg(long, requires = "slurm", value_name = "N")]
    cpus_per_task: Option<u32>,
    /// Submit the script with sbatch and print the job id.
    #[arg(long, requires = "slurm")]
    submit: bool,
    /// One line per run only at its end.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Subcommand)]
enum SweepCmd {
    /// The runs of a sweep's folder: pending, running, interrupted, completed or failed, with
    /// the time reached and the wall time. Exit status 0 only when all completed.
    Status {
        /// The sweep's folder.
        dir: PathBuf,
    },
}

/// A case file and the options that change it (bench).
#[derive(Args, Clone)]
struct CaseArgs {
    /// The case file (TOML, `[case] version = 1`).
    case: PathBuf,
    #[command(flatten)]
    over: OverrideArgs,
}

/// Options that change the case (run and bench).
#[derive(Args, Clone)]
struct OverrideArgs {
    /// Turbulence closure, overriding `[closure] type`.
    #[arg(long, value_enum)]
    closure: Option<ClosureKind>,
    /// SPH kernel, overriding `numerics.kernel`.
    #[arg(long, value_enum)]
    kernel: Option<KernelKind>,
    /// Time integrator, overriding `numerics.integrator`.
    #[arg(long, value_enum)]
    integrator: Option<Integrator>,
    /// Particle spacing in metres, overriding `numerics.dr_m` (the geometry is re-latticed).
    #[arg(long, value_name = "METRES")]
    dr: Option<f64>,
    /// End time in seconds, overriding `case.t_end_s`.
    #[arg(long, value_name = "SECONDS")]
    t_end: Option<f64>,
    /// Cells per kernel support each way (1 to 4; along x alone with --cell-reach-y), overriding
    /// `numerics.cell_reach`: cells of R / N, neighbours sought in 2 N + 1 rows of 2 N + 1 cells.
    #[arg(long, value_name = "N")]
    cell_reach: Option<u32>,
    /// Cells per kernel support along y alone (1 to 4), overriding `numerics.cell_reach_y`:
    /// cells R / N tall, neighbours sought in 2 N + 1 rows.
    #[arg(long, value_name = "N")]
    cell_reach_y: Option<u32>,
}

#[derive(Args)]
struct RunArgs {
    /// The case file (TOML, `[case] version = 1`).
    #[arg(required_unless_present = "resume")]
    case: Option<PathBuf>,
    #[command(flatten)]
    over: OverrideArgs,
    /// Go on with the interrupted run in DIR from its checkpoint, with the case recorded there
    /// (a case file changed since is refused unless --force).
    #[arg(long, value_name = "DIR", conflicts_with = "case")]
    resume: Option<PathBuf>,
    /// Also write a checkpoint every so many seconds of wall time (one is written at every
    /// output time; the run folder keeps the latest).
    #[arg(long, value_name = "SECONDS")]
    checkpoint_every: Option<f64>,
    /// Whatever the output folder holds: resume from its checkpoint, or do nothing when it
    /// holds this case's completed run, or start afresh (what each run of a sweep does).
    #[arg(long = "continue", conflicts_with_all = ["resume", "force"])]
    continue_: bool,
    /// Compute backend: auto takes a real GPU when there is one, else the CPU path.
    #[arg(long, value_enum, default_value = "auto")]
    backend: Backend,
    /// Output folder (default runs/<case>-<closure>/).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Overwrite the outputs in an existing non-empty folder.
    #[arg(long)]
    force: bool,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args)]
struct BenchArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Backends to time (repeat or comma-separate); auto takes a real GPU, else the CPU path.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "auto")]
    backend: Vec<Backend>,
    /// Timed steps (at least 1).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u64).range(1..))]
    steps: u64,
    /// Untimed steps first.
    #[arg(long, default_value_t = 20)]
    warmup: u64,
    /// Closures to time, one row each: names comma-separated, or `all` (overrides --closure).
    #[arg(long, value_name = "LIST")]
    closures: Option<String>,
    /// Also write the figures as JSON (a list of objects).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Rounds: each times every row once; the table gives medians (and each row's range).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    repeat: u64,
}

#[derive(Args)]
struct ValidateArgs {
    /// Which suite: quick (coarse, minutes on a laptop), standard (gate case at 2 mm), full (1 mm).
    #[arg(long, value_enum, default_value = "quick")]
    suite: remous::validate::Suite,
    /// Compute backend: auto takes a real GPU when there is one, else the CPU path.
    #[arg(long, value_enum, default_value = "auto")]
    backend: Backend,
    /// Closures of the gate cases: names comma-separated, or `all` (the default; the
    /// sensitivity suite's default is laminar,k-epsilon).
    #[arg(long, value_name = "LIST")]
    closures: Option<String>,
    /// Output folder (default validation/<suite>/). Records of an earlier run of the same suite
    /// there are reused.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Rerun everything, ignoring the records of an earlier run in the output folder.
    #[arg(long, conflicts_with = "report_only")]
    fresh: bool,
    /// Run nothing: render the report from the records in the output folder (a run without a
    /// record is reported as not run).
    #[arg(long)]
    report_only: bool,
    /// Take each run from the folder of a sweep made from the suite's sweep file
    /// (--emit-sweep) instead of running it: its snapshots are read back and analysed.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["report_only", "emit_sweep"])]
    from: Option<PathBuf>,
    /// Run nothing: write the sweep file of the suite's runs (`remous sweep FILE` runs them,
    /// here or on Slurm), their cases beside it.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["report_only", "fresh"])]
    emit_sweep: Option<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

/// `all` or a comma-separated list of closure names.
fn parse_closures(list: &str) -> Result<Vec<ClosureKind>, String> {
    if list == "all" {
        return Ok(ClosureKind::ALL.to_vec());
    }
    let mut v = vec![];
    for name in list.split(',') {
        match <ClosureKind as clap::ValueEnum>::from_str(name.trim(), false) {
            Ok(c) => v.push(c),
            Err(_) => {
                let valid: Vec<&str> = ClosureKind::ALL.iter().map(|c| c.name()).collect();
                return Err(format!("unknown closure `{name}`; valid: all, {}", valid.join(", ")));
            }
        }
    }
    Ok(v)
}

impl CaseArgs {
    fn load(&self) -> Result<Case, CaseError> {
        Case::load(&self.case, &self.over.overrides())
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Info(a) => {
            let case = match a.case {
                None => None,
                Some(path) => match (CaseArgs { case: path, over: a.over }).load() {
                    Ok(c) => Some(c),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                },
            };
            info(case.as_ref())
        }
        Cmd::Bench(a) => {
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
            let mut rounds = vec![];
            for round in 0..a.repeat {
                if a.repeat > 1 {
                    eprintln!("round {} of {}", round + 1, a.repeat);
                }
                let mut rows: Vec<remous::bench::BenchRow> = vec![];
                // with laminar among the rows, each other row's cost relative to laminar comes
                // from a laminar row timed just before it on the same backend (this machine's
                // speed moves in phases longer than a row)
                let paired = closures.contains(&ClosureKind::Laminar);
                let mut lam = case.clone();
                lam.closure.kind = ClosureKind::Laminar;
                for &c in &closures {
                    let mut cc = case.clone();
                    cc.closure.kind = c;
                    for b in &backends {
                        let reference = if paired && c != ClosureKind::Laminar {
                            match remous::bench::bench(&lam, *b, a.steps, a.warmup) {
                                Ok(r) => Some(r.ms_per_step),
                                Err(e) => {
                                    eprintln!("error: {e}");
                                    return ExitCode::from(1);
                                }
                            }
                        } else {
                            None
                        };
                        match remous::bench::bench(&cc, *b, a.steps, a.warmup) {
                            Ok(mut r) => {
                                r.cost_vs_laminar = reference.map(|l| r.ms_per_step / l);
                                rows.push(r)
                            }
                            Err(e) => {
                                eprintln!("error: {e}");
                                return ExitCode::from(1);
                            }
                        }
                    }
                }
                rounds.push(rows);
            }
            let rows = remous::bench::combine_rounds(rounds);
            println!("{} (dr = {} m, cell reach {}):", case.case.name, case.numerics.dr_m, case.numerics.reach_label());
            let mut seen = vec![];
            for r in &rows {
                if !seen.contains(&r.backend) {
                    println!("  {:?}: {}", r.backend, r.adapter);
                    seen.push(r.backend);
                }
            }
            print!("{}", remous::bench::table(&rows));
            if let Some(path) = &a.json {
                let json = serde_json::to_string_pretty(&rows).expect("rows serialise");
                if let Err(e) = std::fs::write(path, json + "\n") {
                    eprintln!("error: cannot write {}: {e}", path.display());
                    return ExitCode::from(1);
                }
            }
            ExitCode::SUCCESS
        }
        Cmd::Validate(a) => validate(a),
        Cmd::Run(a) => run(a),
        Cmd::Sweep(a) => sweep(a),
    }
}

fn sweep(a: SweepArgs) -> ExitCode {
    use remous::sweep;
    if let Some(SweepCmd::Status { dir }) = &a.cmd {
        return match sweep::status(dir) {
            Ok(states) => {
                print!("{}", sweep::status_table(&states));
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
        };
    }
    let file = a.file.clone().expect("clap requires the sweep file");
    let plan = match sweep::plan(&file) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if a.plan {
        print!("{}", sweep::plan_table(&plan));
        return ExitCode::SUCCESS;
    }
    let dir = a.out.clone().unwrap_or_else(|| PathBuf::from("sweeps").join(&plan.name));
    let backend = a.backend.unwrap_or(plan.backend);
    let fail = |e: &dyn std::fmt::Display| {
        eprintln!("error: {e}");
        ExitCode::from(1)
    };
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
        let o = sweep::Slurm {
            partition: a.partition.clone(),
            time: a.time.clone(),
            gpus_per_task: a.gpus_per_task,
            cpus_per_task: a.cpus_per_task,
        };
        let path = dir.join("sweep.sbatch");
        let script = sweep::slurm_script(&plan, &dir, &exe, backend, &o);
        if let Err(e) = remous::checkpoint::write_atomic(&path, script.as_bytes()) {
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

fn run(a: RunArgs) -> ExitCode {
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
        let case = match Case::load(&file, &overrides) {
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
        if a.continue_ {
            if out.join(remous::checkpoint::FILE_NAME).exists() {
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
            let done = std::fs::read_to_string(out.join("run.json"))
                .ok()
                .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                .is_some_and(|v| {
                    v["status"] == "completed" && v["case_hash"] == remous::checkpoint::case_hash(&case).as_str()
                });
            if done {
                eprintln!("{}: complete already (run.json); nothing to do", out.display());
                return ExitCode::SUCCESS;
            }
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

fn validate(a: ValidateArgs) -> ExitCode {
    let list = a.closures.clone().unwrap_or_else(|| {
        if a.suite == remous::validate::Suite::Sensitivity {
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
    let out = scratch.clone().or(a.out).unwrap_or_else(|| PathBuf::from("validation").join(a.suite.name()));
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
    };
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
    match remous::validate::validate(opts) {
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

fn info(case: Option<&Case>) -> ExitCode {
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
            Ok(c) => println!("--backend auto for {} ({n} particles): {} ({})", case.case.name, c.backend.name(), c.reason),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(e.exit_code().max(1));
            }
        }
    }
    ExitCode::SUCCESS
}
