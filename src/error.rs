//! What can stop a run, and the exit status each gives the command line.

use crate::{checkpoint, gpu, signals};
use std::path::PathBuf;

/// A run's failure.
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
