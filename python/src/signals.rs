//! Ctrl-C while Rust runs: the interpreter's pending signals are checked on the main thread
//! every 50 ms of wall time at most, and a `KeyboardInterrupt` stops the run at the next
//! control period (what was computed is kept and returned with the exception).

use std::time::{Duration, Instant};

use pyo3::prelude::*;

/// How often the interpreter is asked.
pub(crate) const EVERY: Duration = Duration::from_millis(50);

/// Checks the interpreter's signals at most every [`EVERY`]; keeps the first error.
pub(crate) struct SignalCheck {
    last: Instant,
    /// The exception a signal handler raised (`KeyboardInterrupt`), if any.
    pub(crate) error: Option<PyErr>,
}

impl SignalCheck {
    pub(crate) fn new() -> Self {
        Self {
            last: Instant::now(),
            error: None,
        }
    }

    /// Whether a signal handler raised; attaches to the interpreter to ask (cheap when the
    /// thread holds it already).
    pub(crate) fn interrupted(&mut self) -> bool {
        if self.error.is_some() {
            return true;
        }
        if self.last.elapsed() < EVERY {
            return false;
        }
        self.last = Instant::now();
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            self.error = Some(e);
            return true;
        }
        false
    }
}
