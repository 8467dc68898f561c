//! One run into its folder ([`run_into`]): the folder locked and prepared, `timeseries.csv`
//! streamed, then `summary.json` written whatever the end, and the plots. What a caller adds
//! while the run goes (a Rerun recording, progress, a stop on a signal) comes in through a
//! [`FolderObserver`]. `uam run` and `uam compare` write their runs with it.

use std::path::Path;
use uam_model::onboard::SensorFrame;

use nalgebra::Vector3;
use uam_model::record::{AerialFrame, Event, Frame};
use uam_sim::run_types::{RunObserver, RunOutput, StopRequest};

use crate::estimate_plots::draw_estimate;
use crate::output;
use crate::plots::{Run, draw_all};
use crate::scene::SensingKind;
use crate::simulate::{Prepared, simulate};
use crate::summary::{RunSummary, SUMMARY_FILE};
use crate::timeseries;

/// Points per series in the plots: rows beyond are thinned evenly when read back.
pub const PLOT_POINTS: usize = 20_000;

/// What a caller adds to a run written into a folder. Every method has a default that does
/// nothing.
pub trait FolderObserver {
    /// The folder is locked and ready: start what writes into it (a recording).
    fn begin(&mut self, _dir: &Path) -> anyhow::Result<()> {
        Ok(())
    }
    /// A frame, after the CSV has it.
    fn frame(&mut self, _step: u64, _frame: &Frame) {}
    /// An event of the run.
    fn event(&mut self, _event: &Event) {}
    /// A frame of a run of any robot (`crate::any_run`), after the CSV has it, with the
    /// tool frame's position and its reference (m, world) where the scene has a tool frame.
    fn aerial_frame(
        &mut self,
        _step: u64,
        _frame: &AerialFrame<'_>,
        _tool: Option<&[Vector3<f64>; 2]>,
    ) {
    }
    /// Simulated time (s) of the run so far, of `duration` (s).
    fn progress(&mut self, _time: f64, _duration: f64) {}
    /// Whether to stop (a signal), asked every control period.
    fn poll(&mut self) -> Option<StopRequest> {
        None
    }
    /// The run ended (before its outputs are finished).
    fn run_ended(&mut self) {}
    /// Finishes what `begin` started; returns its first failure in words (it joins the
    /// output failures as `recording failed: ...`).
    fn finish(&mut self) -> Option<String> {
        None
    }
}

/// Nothing added.
pub struct Plain;

impl FolderObserver for Plain {}

/// A run written into its folder.
pub struct Finished {
    /// `summary.json` as written.
    pub summary: RunSummary,
    /// The run's outcome.
    pub out: RunOutput,
}

/// How writing a run's folder failed.
#[derive(Debug)]
pub enum FolderError {
    /// Refused before the run (bad input, a folder in use, an output that cannot be begun).
    Usage(anyhow::Error),
    /// An output failed after the run started (the message names the first failure and what
    /// is kept).
    Output(String),
}

impl From<anyhow::Error> for FolderError {
    fn from(e: anyhow::Error) -> Self {
        FolderError::Usage(e)
    }
}

/// The CSV streamed, the caller's observer told; the first CSV failure stops the run.
struct Sink<'a> {
    csv: Option<timeseries::Writer>,
    extra: &'a mut dyn FolderObserver,
    failure: Option<String>,
}

impl RunObserver for Sink<'_> {
    fn frame(&mut self, step: u64, frame: &Frame) {
        if let Some(csv) = &mut self.csv
            && let Err(e) = csv.write(frame)
        {
            self.failure.get_or_insert(format!("{e:#}"));
        }
        self.extra.frame(step, frame);
    }

    fn event(&mut self, event: &Event) {
        self.extra.event(event);
    }

    fn progress(&mut self, time: f64, duration: f64) {
        self.extra.progress(time, duration);
    }

    fn poll(&mut self) -> Option<StopRequest> {
        if let Some(f) = &self.failure {
            return Some(StopRequest::Failure(f.clone()));
        }
        self.extra.poll()
    }
}

/// Runs `p` with its outputs in `dir` (locked under `command_line`): prepares the folder,
/// streams `timeseries.csv` (and whatever `extra` adds), then writes `summary.json` whatever
/// the end, and the plots if `plots`. Output errors after the run still leave the summary of
/// what was computed.
pub fn run_into(
    p: &Prepared,
    dir: &Path,
    command_line: &str,
    extra: &mut dyn FolderObserver,
    plots: bool,
) -> Result<Finished, FolderError> {
    let _lock = output::lock_folder(dir, command_line)?;
    output::prepare_run_dir(dir)?;
    let csv_path = dir.join(timeseries::TIMESERIES_FILE);
    let onboard =
        (p.scene.sensing == SensingKind::Onboard).then(|| p.scene.sensors_config().configured());
    extra.begin(dir)?;
    let mut sink = Sink {
        csv: Some(timeseries::Writer::create_with(
            &csv_path,
            timeseries::ColumnSet {
                rotor_speeds: p.scene.actuators.is_dynamic(),
                onboard,
                disturbance: p.scene.outputs.disturbance,
                force: p.scene.force.is_some(),
                wrench: p.scene.force.is_some()
                    && p.scene
                        .force_sensor
                        .is_some_and(|f| f.frame == SensorFrame::Tool),
            },
        )?),
        extra,
        failure: None,
    };
    let out = simulate(p, &mut sink)?;
    sink.extra.run_ended();
    let mut summary = RunSummary::new(p, &out);
    let mut files = vec![timeseries::TIMESERIES_FILE.to_string()];
    // Output failures in the order they happened: the first is what stopped the run (the CSV
    // during the run) and what the user has to fix.
    let mut failed: Vec<String> = sink.failure.take().into_iter().collect();
    let note = |why: String, failed: &mut Vec<String>| {
        if !failed.contains(&why) {
            failed.push(why);
        }
    };
    if let Some(csv) = sink.csv.take()
        && let Err(e) = csv.finish()
    {
        note(format!("{e:#}"), &mut failed);
    }
    let record_error = sink.extra.finish();
    let write_summary = |s: &RunSummary| -> anyhow::Result<()> {
        let text = serde_json::to_string_pretty(s)?;
        output::write_atomic(&dir.join(SUMMARY_FILE), text.as_bytes())
    };
    files.push(SUMMARY_FILE.to_string());
    summary.files = files.clone();
    let summary_written = match write_summary(&summary) {
        Ok(()) => true,
        Err(e) => {
            note(format!("{e:#}"), &mut failed);
            false
        }
    };
    // The plots need the summary's room and a whole CSV.
    if plots && out.frames_logged > 0 && summary_written && failed.is_empty() {
        let drawn = timeseries::read_for_plots(&csv_path, Some(PLOT_POINTS)).and_then(|frames| {
            let title = format!(
                "{} ({}, {})",
                p.scene.name,
                p.controller.kind.name(),
                p.scene.engine.name()
            );
            let mut written = draw_all(
                dir,
                &[Run {
                    label: p.controller.kind.name(),
                    frames: &frames,
                }],
                &out.events,
                &p.robot,
                &title,
            )?;
            if onboard.is_some() {
                written.push(draw_estimate(dir, &csv_path, &out.events, &title)?);
            }
            Ok(written)
        });
        match drawn {
            Ok(written) => {
                files.extend(
                    written
                        .iter()
                        .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().to_string())),
                );
                summary.files = files;
                if let Err(e) = write_summary(&summary) {
                    note(format!("{e:#}"), &mut failed);
                }
            }
            Err(e) => note(format!("plots: {e:#}"), &mut failed),
        }
    }
    if let Some(e) = record_error {
        note(format!("recording failed: {e}"), &mut failed);
    }
    kept_outputs(&failed, summary_written, dir)?;
    Ok(Finished { summary, out })
}

/// The end of a run into its folder (this one's, and `any_run`'s): the output failures in the
/// order they happened, if any, as one [`FolderError::Output`] that says what the folder still
/// holds (the summary, if `summary_written`, and the CSV's whole rows).
pub(crate) fn kept_outputs(
    failed: &[String],
    summary_written: bool,
    dir: &Path,
) -> Result<(), FolderError> {
    if failed.is_empty() {
        return Ok(());
    }
    let kept = if summary_written {
        "summary.json and the whole rows of timeseries.csv are"
    } else {
        "the whole rows of timeseries.csv are (no summary.json)"
    };
    Err(FolderError::Output(format!(
        "{} ({kept} in {})",
        failed.join("; then "),
        dir.display()
    )))
}
