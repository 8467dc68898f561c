//! Progress of a batch of runs (a sweep, a study) on stderr: an indicatif bar over runs with
//! its ETA on a terminal, or a plain line at most every few seconds (and at the end) when
//! stderr is not a terminal (a log file, a batch job). Safe to update from the run threads.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use uam_sim::run_types::StopKind;
use uam_study::sweep_exec::RunEnd;

/// Interval of the plain lines.
const LINE_EVERY: Duration = Duration::from_secs(5);

struct State {
    done: usize,
    diverged: usize,
    last_line: Instant,
}

/// The progress of `total` runs of which some were done before.
pub(crate) struct RunsProgress {
    label: String,
    total: usize,
    before: usize,
    started: Instant,
    bar: Option<ProgressBar>,
    state: Mutex<State>,
}

impl RunsProgress {
    /// Progress of `label`'s `total` runs, `before` of them already done.
    pub(crate) fn new(label: &str, total: usize, before: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::with_draw_target(
                Some((total - before) as u64),
                ProgressDrawTarget::stderr(),
            );
            b.set_style(
                ProgressStyle::with_template(
                    "{msg} [{bar:30}] {pos}/{len} runs, elapsed {elapsed}, ETA {eta}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("#>-"),
            );
            b.set_message(label.to_string());
            b
        });
        Self {
            label: label.to_string(),
            total,
            before,
            started: Instant::now(),
            bar,
            state: Mutex::new(State {
                done: 0,
                diverged: 0,
                last_line: Instant::now(),
            }),
        }
    }

    /// One run ended.
    pub(crate) fn run_ended(&self, e: &RunEnd<'_>) {
        if e.stop == StopKind::Interrupted {
            return;
        }
        let mut s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        s.done += 1;
        if e.stop == StopKind::Diverged {
            s.diverged += 1;
        }
        if let Some(b) = &self.bar {
            b.inc(1);
            if e.stop != StopKind::Completed {
                b.set_message(format!("{} ({} diverged)", self.label, s.diverged));
            }
            return;
        }
        if s.last_line.elapsed() >= LINE_EVERY || s.done + self.before == self.total {
            s.last_line = Instant::now();
            eprintln!("{}", self.line(&s));
        }
    }

    fn line(&self, s: &State) -> String {
        let elapsed = self.started.elapsed().as_secs_f64();
        let left = self.total - self.before - s.done;
        let eta = if s.done > 0 {
            format!("{:.0} s", elapsed / s.done as f64 * left as f64)
        } else {
            "unknown".into()
        };
        format!(
            "{}: {}/{} runs ({} diverged), {elapsed:.0} s elapsed, ETA {eta}",
            self.label,
            s.done + self.before,
            self.total,
            s.diverged
        )
    }

    /// Clears the bar.
    pub(crate) fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// The drivers' progress on stderr: their lines printed, each batch of runs with a
/// [`RunsProgress`].
#[derive(Default)]
pub(crate) struct StderrProgress {
    runs: Mutex<Option<RunsProgress>>,
}

impl uam_study::driver::Progress for StderrProgress {
    fn note(&self, line: &str) {
        eprintln!("{line}");
    }

    fn runs_begin(&self, label: &str, total: usize, before: usize) {
        *self.runs.lock().unwrap_or_else(|e| e.into_inner()) =
            Some(RunsProgress::new(label, total, before));
    }

    fn run_ended(&self, end: &RunEnd<'_>) {
        if let Some(p) = &*self.runs.lock().unwrap_or_else(|e| e.into_inner()) {
            p.run_ended(end);
        }
    }

    fn runs_end(&self) {
        if let Some(p) = self.runs.lock().unwrap_or_else(|e| e.into_inner()).take() {
            p.finish();
        }
    }
}
