//! Many runs at once: a rayon pool of `jobs` threads, each run single-threaded and
//! deterministic (its own seeded sensors and wind, nothing shared), so a run's result does not
//! depend on `jobs` or on which runs share the pool. A stop check (a signal, a failed output) is
//! polled every control period: runs not started are skipped, runs in flight stop at their next
//! period.

use anyhow::{Context, anyhow};
use uam_sim::run_types::{RunObserver, RunOutput, StopRequest};

use uam_run::simulate::{Prepared, simulate};

/// Asks runs to stop: `Some(reason)` once a signal (or a failure) arrived.
pub type StopCheck<'a> = &'a (dyn Fn() -> Option<String> + Sync);

/// An observer that writes nothing and stops the run when `stop` says so.
pub struct Quiet<'a> {
    stop: StopCheck<'a>,
}

impl<'a> Quiet<'a> {
    /// An observer polling `stop`.
    pub fn new(stop: StopCheck<'a>) -> Self {
        Self { stop }
    }
}

impl RunObserver for Quiet<'_> {
    fn poll(&mut self) -> Option<StopRequest> {
        (self.stop)().map(StopRequest::Interrupt)
    }
}

/// Runs `p` writing nothing, stopping when `stop` says so.
pub fn run_quiet(p: &Prepared, stop: StopCheck<'_>) -> anyhow::Result<RunOutput> {
    simulate(p, &mut Quiet::new(stop))
}

/// A pool for `requested` threads (0: one per core) to run `runs` runs, capped by
/// [`uam_run::limits::jobs`] (never more threads than runs, nor far more than cores). Returns
/// the pool, its size, and why a request was capped (for a warning), if it was.
pub fn pool(
    requested: usize,
    runs: usize,
) -> anyhow::Result<(rayon::ThreadPool, usize, Option<String>)> {
    let (jobs, capped) = uam_run::limits::jobs(requested, runs, default_jobs());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("uam-run-{i}"))
        .build()
        .context("cannot start the run threads")?;
    Ok((pool, jobs, capped))
}

/// The number of threads `--jobs 0` (the default) means.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Checks that `p` can run at all, by running its first control period: the trajectory
/// through the IK, the plant, the controller, the sensors and the wind are built exactly as a
/// run builds them, so a variant that would fail fails here, before any run starts.
pub fn check_runs(p: &Prepared) -> anyhow::Result<()> {
    let mut one = p.clone();
    one.scene.duration = one.scene.control_dt();
    let out = simulate(&one, &mut uam_sim::run_types::NoObserver)?;
    match out.stop.kind {
        uam_sim::run_types::StopKind::Error => Err(anyhow!("{}", out.stop.reason)),
        _ => Ok(()),
    }
}
