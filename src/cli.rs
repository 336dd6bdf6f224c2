//! The command line's definition: its subcommands and their arguments (clap), and the parsers
//! of their values.

use clap::{Args, Parser, Subcommand};
use remous::case::{ClosureKind, Integrator};
use remous::kernel::KernelKind;
use remous::Backend;
use std::path::PathBuf;

/// remous: 2D weakly-compressible SPH for turbulent free-surface flows.
#[derive(Parser)]
#[command(version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub cmd: Cmd,
}

#[derive(Subcommand)]
pub enum Cmd {
    /// Run a case file and write its outputs (VTU+PVD, PNG, CSV, run.json).
    #[command(
        after_help = "Examples:\n  remous run cases/janosi_d38.toml --dr 0.004            the gate case at 4 mm into runs/janosi_d38-laminar/\n  remous run cases/janosi_d38.toml --closure k-epsilon --out runs/ke\n  remous run --resume runs/ke                             go on after an interruption\n  remous run cases/janosi_d38.toml --out runs/ke --continue   resume, skip or start, as a sweep does"
    )]
    Run(RunArgs),
    /// Run the validation suite: every closure on the gate case against the experiment, Stoker,
    /// analytic cases; a table on stdout, report.md and figures in the output folder. Exit
    /// status 1 when a tolerance check fails.
    #[command(
        after_help = "Examples:\n  remous validate                                        the quick suite into validation/quick/\n  remous validate --suite standard --backend cpu\n  remous validate --suite full --emit-sweep full.toml     the full study as a sweep file\n  remous validate --suite full --from sweeps/full --out validation/full"
    )]
    Validate(ValidateArgs),
    /// Time steps of a case after a warm-up: ms per step, particle-steps/s, memory, ms per pass.
    #[command(
        after_help = "Examples:\n  remous bench cases/janosi_d38.toml --dr 0.002 --backend cpu,gpu\n  remous bench cases/janosi_d38.toml --dr 0.004 --closures all --repeat 3 --json bench.json"
    )]
    Bench(BenchArgs),
    /// Print what this build can run on: backends, adapters and limits, kernels, closures, and
    /// the figures `--backend auto` has measured here; with a case, which path `auto` would take
    /// for it and why.
    #[command(
        after_help = "Examples:\n  remous info\n  remous info cases/janosi_d38.toml --dr 0.001             the path --backend auto takes for that run"
    )]
    Info(InfoArgs),
    /// Run a sweep file's runs here (--jobs N) or as a Slurm job array (--slurm); `sweep status
    /// DIR` tells where each run stands.
    #[command(
        after_help = "Examples:\n  remous sweep sweeps/closures-4mm.toml --plan\n  remous sweep sweeps/closures-4mm.toml --jobs 2\n  remous sweep status sweeps/closures-4mm\n  remous sweep sweeps/closures-4mm.toml --slurm --time 01:00:00 --submit"
    )]
    Sweep(SweepArgs),
}

#[derive(Args)]
pub struct InfoArgs {
    /// A case file: say which path `--backend auto` would take for it (from the cached figures;
    /// a run may probe where none is near).
    pub case: Option<PathBuf>,
    #[command(flatten)]
    pub over: OverrideArgs,
}

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub cmd: Option<SweepCmd>,
    /// The sweep file (TOML, `[sweep] version = 1`).
    #[arg(required = true)]
    pub file: Option<PathBuf>,
    /// Print the runs and their cost (particles x steps); run and write nothing (so not with
    /// --slurm).
    #[arg(long, conflicts_with = "slurm")]
    pub plan: bool,
    /// The sweep's folder (default sweeps/<name>/).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Runs at a time on this machine (not with --slurm, whose tasks Slurm places).
    #[arg(long, default_value_t = 1, value_parser = at_least_one, conflicts_with = "slurm")]
    pub jobs: u64,
    /// Compute backend of every run (default: the sweep file's, else auto).
    #[arg(long, value_enum)]
    pub backend: Option<Backend>,
    /// Write a Slurm job-array script (sweep.sbatch in the sweep's folder) instead of running.
    #[arg(long)]
    pub slurm: bool,
    /// Plan the sweep into a folder that holds another sweep (its runs' folders stay).
    #[arg(long)]
    pub force: bool,
    /// Slurm partition.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// Slurm time limit of each task (M, H:M:S, D-H:M:S, ...); default: the largest run's
    /// particle-steps at 2.5e5 a second a CPU, at least 10 minutes. A run longer than the limit
    /// checkpoints before it and requeues its task.
    #[arg(long, requires = "slurm", value_name = "H:M:S")]
    pub time: Option<String>,
    /// GPUs per task.
    #[arg(long, requires = "slurm", value_name = "N", value_parser = at_least_one_u32)]
    pub gpus_per_task: Option<u32>,
    /// CPUs per task (default 1; each run's threads).
    #[arg(long, requires = "slurm", value_name = "N", value_parser = at_least_one_u32)]
    pub cpus_per_task: Option<u32>,
    /// At most N tasks of the array at once (`--array=...%N`).
    #[arg(long, requires = "slurm", value_name = "N", value_parser = at_least_one_u32)]
    pub max_parallel: Option<u32>,
    /// Submit the script with sbatch and print the job id.
    #[arg(long, requires = "slurm")]
    pub submit: bool,
    /// One line per run only at its end.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Subcommand)]
pub enum SweepCmd {
    /// The runs of a sweep's folder: pending, running, interrupted, completed or failed, with
    /// the time reached and the wall time. Exit status 0 only when all completed.
    Status {
        /// The sweep's folder.
        dir: PathBuf,
    },
}

/// A case file and the options that change it (bench).
#[derive(Args, Clone)]
pub struct CaseArgs {
    /// The case file (TOML, `[case] version = 1`).
    pub case: PathBuf,
    #[command(flatten)]
    pub over: OverrideArgs,
}

/// Options that change the case (run and bench).
#[derive(Args, Clone)]
pub struct OverrideArgs {
    /// Turbulence closure, overriding `[closure] type`.
    #[arg(long, value_enum)]
    pub closure: Option<ClosureKind>,
    /// SPH kernel, overriding `numerics.kernel`.
    #[arg(long, value_enum)]
    pub kernel: Option<KernelKind>,
    /// Time integrator, overriding `numerics.integrator`.
    #[arg(long, value_enum)]
    pub integrator: Option<Integrator>,
    /// Particle spacing in metres, overriding `numerics.dr_m` (the geometry is re-latticed).
    #[arg(long, value_name = "METRES", allow_negative_numbers = true)]
    pub dr: Option<f64>,
    /// End time in seconds, overriding `case.t_end_s`.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// Cells per kernel support each way (1 to 4; along x alone with --cell-reach-y), overriding
    /// `numerics.cell_reach`: cells of R / N, neighbours sought in 2 N + 1 rows of 2 N + 1 cells.
    #[arg(long, value_name = "N")]
    pub cell_reach: Option<u32>,
    /// Cells per kernel support along y alone (1 to 4), overriding `numerics.cell_reach_y`:
    /// cells R / N tall, neighbours sought in 2 N + 1 rows.
    #[arg(long, value_name = "N")]
    pub cell_reach_y: Option<u32>,
}

#[derive(Args)]
pub struct RunArgs {
    /// The case file (TOML, `[case] version = 1`).
    #[arg(required_unless_present = "resume")]
    pub case: Option<PathBuf>,
    #[command(flatten)]
    pub over: OverrideArgs,
    /// Go on with the interrupted run in DIR from its checkpoint, with the case recorded there
    /// (a case file changed since is refused unless --force).
    #[arg(long, value_name = "DIR", conflicts_with = "case")]
    pub resume: Option<PathBuf>,
    /// Also write a checkpoint every so many seconds of wall time (one is written at every
    /// output time; the run folder keeps the latest).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub checkpoint_every: Option<f64>,
    /// Resume this case's run from the output folder's checkpoint, or do nothing where the folder
    /// holds this case's completed run, or start afresh where it is empty or holds this case's
    /// unfinished run without a checkpoint (what each run of a sweep does). A folder holding
    /// anything else is refused (exit 2) unless --force, which starts afresh there.
    #[arg(long = "continue", conflicts_with = "resume")]
    pub continue_: bool,
    /// Compute backend: auto takes a real GPU when there is one, else the CPU path.
    #[arg(long, value_enum, default_value = "auto")]
    pub backend: Backend,
    /// Output folder (default runs/<case>-<closure>/).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Overwrite the outputs in an existing non-empty folder.
    #[arg(long)]
    pub force: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Args)]
pub struct BenchArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Backends to time (repeat or comma-separate); auto takes a real GPU, else the CPU path.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "auto")]
    pub backend: Vec<Backend>,
    /// Timed steps (at least 1).
    #[arg(long, default_value_t = 200, value_parser = at_least_one)]
    pub steps: u64,
    /// Untimed steps first.
    #[arg(long, default_value_t = 20)]
    pub warmup: u64,
    /// Closures to time, one row each: names comma-separated, or `all` (overrides --closure).
    #[arg(long, value_name = "LIST")]
    pub closures: Option<String>,
    /// Also write the figures as JSON (a list of objects).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Rounds: each times every row once; the table gives medians (and each row's range).
    #[arg(long, default_value_t = 1, value_parser = at_least_one)]
    pub repeat: u64,
}

#[derive(Args)]
pub struct ValidateArgs {
    /// Which suite: quick (coarse, minutes on a laptop), standard (gate case at 2 mm), full (1 mm);
    /// closures, sensitivity, geometry, two-phase (water and air) as docs/validation.md lists them.
    #[arg(long, value_enum, default_value = "quick")]
    pub suite: remous::validate::Suite,
    /// Compute backend: auto takes a real GPU when there is one, else the CPU path.
    #[arg(long, value_enum, default_value = "auto")]
    pub backend: Backend,
    /// Closures of the gate cases: names comma-separated, or `all` (the default; the
    /// sensitivity and two-phase suites' default is laminar,k-epsilon).
    #[arg(long, value_name = "LIST")]
    pub closures: Option<String>,
    /// The sensitivity suite: run only these of its choices (labels comma-separated, as its
    /// report names them, for example "wall law,gate 20 m/s2 to 1.5 m/s") beside the baseline.
    #[arg(long, value_name = "LIST")]
    pub choices: Option<String>,
    /// Run only these of the suite's runs (labels comma-separated, as the report's last table
    /// names them, for example "d38-sps-2mm-cells4x1,d18-sps-2mm"): every other run is taken
    /// from its record, or reported as not run.
    #[arg(long, value_name = "LIST", conflicts_with_all = ["report_only", "emit_sweep", "from"])]
    pub runs: Option<String>,
    /// Output folder (default validation/<suite>/). Records of an earlier run of the same suite
    /// there are reused.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Rerun everything, ignoring the records of an earlier run in the output folder.
    #[arg(long, conflicts_with = "report_only")]
    pub fresh: bool,
    /// Run nothing: render the report from the records in the output folder (a run without a
    /// record is reported as not run).
    #[arg(long)]
    pub report_only: bool,
    /// Take each run from the folder of a sweep made from the suite's sweep file
    /// (--emit-sweep) instead of running it: its snapshots are read back and analysed.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["report_only", "emit_sweep"])]
    pub from: Option<PathBuf>,
    /// Run nothing: write the sweep file of the suite's runs (`remous sweep FILE` runs them,
    /// here or on Slurm), their cases beside it.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["report_only", "fresh"])]
    pub emit_sweep: Option<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `all` or a comma-separated list of closure names.
pub fn parse_closures(list: &str) -> Result<Vec<ClosureKind>, String> {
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

pub fn at_least_one_u32(v: &str) -> Result<u32, String> {
    at_least_one(v).and_then(|n| u32::try_from(n).map_err(|_| "too large".to_string()))
}

/// A count of at least 1, said so where it is not.
pub fn at_least_one(v: &str) -> Result<u64, String> {
    match v.parse::<u64>() {
        Ok(n) if n >= 1 => Ok(n),
        Ok(_) => Err("at least 1".into()),
        Err(_) => Err(format!("a whole number, at least 1 (not {v:?})")),
    }
}
