//! What the drivers of many runs (`study_driver`, `tune_driver`, the CLI's `uam sweep`) share:
//! how they fail ([`DriverError`]: bad input, an output that failed after the work started, or
//! stopped by a signal), what they tell their
//! caller while they run ([`Progress`]: the CLI prints it, Python stays quiet), and a sweep run
//! with its progress ([`run_sweep`]).

use std::path::Path;

use crate::batch::{self, StopCheck};
use crate::sweep_exec::{RunEnd, SweepEnd, SweepRequest, SweepSetup};

/// How a driver failed.
#[derive(Debug)]
pub enum DriverError {
    /// Bad input, refused before the work started (the CLI's exit 2).
    Usage(anyhow::Error),
    /// An output that failed after the work started (a full disk; the CLI's exit 4), marked
    /// by [`uam_run::output::output_failed`]; what could be written is, whole rows only.
    Output(anyhow::Error),
    /// Stopped by a signal after writing what it had (the CLI's exit 130); the message says
    /// what is kept and how to resume.
    Interrupted(String),
}

impl From<anyhow::Error> for DriverError {
    fn from(e: anyhow::Error) -> Self {
        if uam_run::output::is_output_failure(&e) {
            DriverError::Output(e)
        } else {
            DriverError::Usage(e)
        }
    }
}

impl std::fmt::Display for DriverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DriverError::Usage(e) | DriverError::Output(e) => write!(f, "{e:#}"),
            DriverError::Interrupted(m) => write!(f, "{m}"),
        }
    }
}

/// What a driver tells its caller while it runs. Every method has a silent default; the
/// methods are called from the pool's threads too.
pub trait Progress: Sync {
    /// A line for the user (the CLI prints it on stderr).
    fn note(&self, _line: &str) {}
    /// A batch of `total` runs begins, `before` of them done by an earlier command.
    fn runs_begin(&self, _label: &str, _total: usize, _before: usize) {}
    /// One run of the batch ended.
    fn run_ended(&self, _end: &RunEnd<'_>) {}
    /// The batch ended.
    fn runs_end(&self) {}
}

/// No progress at all (Python).
pub struct Silent;

impl Progress for Silent {}

/// Prepares and runs a sweep on `jobs` threads (0: one per core), telling `progress`;
/// `label` names it in the lines (`sweep`, `study`).
pub fn run_sweep(
    req: &SweepRequest,
    jobs: usize,
    label: &str,
    stop: StopCheck<'_>,
    progress: &dyn Progress,
) -> anyhow::Result<(SweepSetup, SweepEnd)> {
    let mut setup = SweepSetup::prepare(req)?;
    let total = setup.manifest.progress.total;
    let before = setup.manifest.progress.finished;
    let (pool, jobs, capped) = batch::pool(jobs, setup.pending())?;
    if let Some(why) = capped {
        progress.note(&format!("warning: {why}"));
    }
    if before > 0 {
        progress.note(&format!(
            "{label}: resuming {}: {before} of {total} runs already done, {} to run",
            req.out.display(),
            setup.pending()
        ));
    } else {
        progress.note(&format!("{label}: {total} runs on {jobs} threads"));
    }
    progress.runs_begin(label, total, before);
    let end = setup.execute(&req.out, &pool, stop, &|e| progress.run_ended(e));
    progress.runs_end();
    Ok((setup, end?))
}

/// The error of a sweep that a signal stopped, saying what is kept.
pub fn check_interrupted(end: &SweepEnd, out: &Path) -> Result<(), DriverError> {
    if let Some(why) = &end.interrupted {
        return Err(DriverError::Interrupted(format!(
            "{why}: {} of {} runs finished (rows in {}); the same command resumes",
            end.finished,
            end.total,
            out.display()
        )));
    }
    Ok(())
}
