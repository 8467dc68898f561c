//! The checks made before a run starts that may take long (the tool path's reachability,
//! sampled every 10 ms of the part of the path the run flies): bounded by the run's duration,
//! they report their progress when they outlast a second and stop at the first signal. The
//! library knows no signal and prints nothing itself: the program that drives it (the CLI)
//! registers what to ask and where progress goes with [`set_hooks`], once.

use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// What a long check asks and tells.
#[derive(Debug, Clone, Copy)]
pub struct Hooks {
    /// The reason to stop now (`Some("SIGINT")`), if any.
    pub stop: fn() -> Option<&'static str>,
    /// Shown each second once a check has taken a second: what is checked, the fraction done.
    pub progress: fn(&str, f64),
}

static HOOKS: OnceLock<Hooks> = OnceLock::new();

/// Registers the hooks (the first registration stays).
pub fn set_hooks(hooks: Hooks) {
    let _ = HOOKS.set(hooks);
}

/// How often progress is shown once a check has taken [`QUIET`].
const EVERY: Duration = Duration::from_secs(1);
/// How long a check runs before its progress is shown.
const QUIET: Duration = Duration::from_secs(1);

/// A watcher for a check of `what`: `Err` with the reason once the stop hook says so, and
/// progress through the progress hook each second after the first.
pub fn watcher(what: &'static str) -> impl FnMut(f64) -> Result<(), String> {
    let started = Instant::now();
    let mut shown = started;
    move |done: f64| {
        let Some(h) = HOOKS.get() else {
            return Ok(());
        };
        if let Some(why) = (h.stop)() {
            return Err(format!("interrupted by {why}"));
        }
        let now = Instant::now();
        if now.duration_since(started) >= QUIET && now.duration_since(shown) >= EVERY {
            shown = now;
            (h.progress)(what, done);
        }
        Ok(())
    }
}
