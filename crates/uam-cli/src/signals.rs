//! SIGINT and SIGTERM: the first one asks the run loop to stop at the next control period (it
//! then flushes its files, writes the summary and plots, and the process exits 130); a second
//! one ends the process at once with 130.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};

use anyhow::Context;
use signal_hook::consts::{SIGINT, SIGTERM};

struct Flags {
    int: Arc<AtomicBool>,
    term: Arc<AtomicBool>,
}

static FLAGS: OnceLock<Flags> = OnceLock::new();
static INSTALL: Mutex<()> = Mutex::new(());

/// Installs the handlers (once per process).
pub(crate) fn install() -> anyhow::Result<()> {
    let _guard = INSTALL.lock().unwrap_or_else(|e| e.into_inner());
    if FLAGS.get().is_some() {
        return Ok(());
    }
    let flags = Flags {
        int: Arc::new(AtomicBool::new(false)),
        term: Arc::new(AtomicBool::new(false)),
    };
    let any = Arc::new(AtomicBool::new(false));
    for (sig, flag) in [(SIGINT, &flags.int), (SIGTERM, &flags.term)] {
        // Order matters: the shutdown check sees the flag as it was before this signal.
        signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(&any))
            .context("cannot install the signal handlers")?;
        signal_hook::flag::register(sig, Arc::clone(&any))
            .context("cannot install the signal handlers")?;
        signal_hook::flag::register(sig, Arc::clone(flag))
            .context("cannot install the signal handlers")?;
    }
    let _ = FLAGS.set(flags);
    Ok(())
}

/// The signal received, if any.
pub(crate) fn received() -> Option<&'static str> {
    let f = FLAGS.get()?;
    if f.int.load(Ordering::Relaxed) {
        Some("SIGINT")
    } else if f.term.load(Ordering::Relaxed) {
        Some("SIGTERM")
    } else {
        None
    }
}
