//! Progress of a long run on stderr: nothing for runs that end within a few seconds of wall
//! time; then an indicatif bar with an ETA on a terminal, or a plain line every few seconds
//! when stderr is not a terminal (a log file, a batch job).

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use uam_run::simulate::RunSize;

/// Wall time before anything is shown.
const QUIET_FOR: Duration = Duration::from_secs(2);
/// Interval of the plain lines.
const LINE_EVERY: Duration = Duration::from_secs(5);
/// Resolution of the bar.
const TICKS: u64 = 1000;

/// The progress of one run.
pub(crate) struct Progress {
    label: String,
    size: RunSize,
    started: Instant,
    terminal: bool,
    bar: Option<ProgressBar>,
    last_line: Option<Instant>,
}

impl Progress {
    /// Progress of the run `label` of the given size.
    pub(crate) fn new(label: &str, size: RunSize) -> Self {
        Self {
            label: label.to_string(),
            size,
            started: Instant::now(),
            terminal: std::io::stderr().is_terminal(),
            bar: None,
            last_line: None,
        }
    }

    /// Simulated `time` of `duration` (s).
    pub(crate) fn update(&mut self, time: f64, duration: f64) {
        let elapsed = self.started.elapsed();
        if elapsed < QUIET_FOR || duration <= 0.0 {
            return;
        }
        let fraction = (time / duration).clamp(0.0, 1.0);
        if self.terminal {
            let bar = self.bar.get_or_insert_with(|| {
                let b = ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::stderr());
                b.set_style(
                    ProgressStyle::with_template(
                        "{msg} [{bar:30}] {percent:>3}% elapsed {elapsed}, ETA {eta}",
                    )
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("#>-"),
                );
                b.set_message(self.label.clone());
                b.println(format!("{}: {}", self.label, self.size.describe()));
                b
            });
            bar.set_position((fraction * TICKS as f64) as u64);
            return;
        }
        if self.last_line.is_none() {
            eprintln!("{}: {}", self.label, self.size.describe());
        }
        if self.last_line.is_some_and(|t| t.elapsed() < LINE_EVERY) {
            return;
        }
        self.last_line = Some(Instant::now());
        let eta = if fraction > 0.0 {
            format!(
                "{:.0} s",
                elapsed.as_secs_f64() * (1.0 - fraction) / fraction
            )
        } else {
            "unknown".into()
        };
        eprintln!(
            "{}: t = {time:.2} of {duration} s ({:.1} %), {:.0} s elapsed, ETA {eta}",
            self.label,
            fraction * 100.0,
            elapsed.as_secs_f64()
        );
    }

    /// Clears the bar.
    pub(crate) fn end(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}
