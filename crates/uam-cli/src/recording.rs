//! `uam run --rerun FILE.rrd` / `--rerun-connect [URL]`: a run's live Rerun recording. With the
//! `rerun` feature it is uam-record's `Recorder`; without it, asking for one is refused before
//! the run starts (exit 2, naming the feature) and no recording can exist. A run of any robot
//! has its own (`AnyRecorder`), sized by the robot's model.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use uam_model::record::{AerialFrame, Event, Frame};
use uam_run::any_run::AnyPrepared;
use uam_run::simulate::Prepared;

use crate::features::Feature;

/// Where the run's recording goes.
#[derive(Debug, Clone)]
#[cfg_attr(not(feature = "rerun"), allow(dead_code))]
pub(crate) enum Target {
    /// `--rerun FILE.rrd`.
    File(PathBuf),
    /// `--rerun-connect [URL]` (`None`: Rerun's default URL).
    Connect(Option<String>),
}

impl Target {
    /// What `--rerun` / `--rerun-connect` (an empty URL: the default) ask for, or nothing;
    /// refused in a build without the `rerun` feature.
    pub(crate) fn from_flags(
        file: Option<&Path>,
        connect: Option<&str>,
    ) -> anyhow::Result<Option<Target>> {
        let (target, flag) = match (file, connect) {
            (Some(f), _) => (Target::File(f.to_path_buf()), "--rerun"),
            (None, Some(url)) => (
                Target::Connect((!url.is_empty()).then(|| url.to_string())),
                "--rerun-connect",
            ),
            (None, None) => return Ok(None),
        };
        Feature::Rerun.require(flag)?;
        Ok(Some(target))
    }
}

/// A run's recording, fed frame by frame.
#[cfg(feature = "rerun")]
pub(crate) struct Recording(uam_record::Recorder);

/// A run's recording: none can exist in a build without the `rerun` feature.
#[cfg(not(feature = "rerun"))]
pub(crate) enum Recording {}

#[cfg(feature = "rerun")]
impl Recording {
    /// Starts the recording of `p`'s run (whose outputs go to `dir`) at its scene's rates.
    pub(crate) fn create(target: Target, p: &Prepared, dir: &Path) -> anyhow::Result<Self> {
        use anyhow::Context;
        use uam_record::{RecordOptions, Recorder};
        let sink = sink(target, dir)?;
        let options = RecordOptions {
            transform_rate_hz: p.scene.outputs.transform_rate,
            scalar_rate_hz: p.scene.outputs.log_rate,
            recording_name: Some(format!("{} ({})", p.scene.name, p.controller.kind.name())),
            estimate: p.scene.sensing == uam_run::scene::SensingKind::Onboard,
            rotor_speeds: p.scene.actuators.is_dynamic(),
            disturbance_true: p.scene.outputs.disturbance,
            force: p.scene.force.is_some(),
            ..RecordOptions::default()
        };
        let what = sink.describe();
        Ok(Recording(
            Recorder::create(sink, &p.robot, &p.layout, options)
                .with_context(|| format!("--rerun {what}"))?,
        ))
    }

    /// Logs one frame.
    pub(crate) fn frame(&mut self, step: u64, frame: &Frame) -> Result<(), String> {
        self.0.log_frame(step, frame).map_err(|e| e.to_string())
    }

    /// Logs one event.
    pub(crate) fn event(&mut self, event: &Event) -> Result<(), String> {
        self.0.log_event(event).map_err(|e| e.to_string())
    }

    /// Flushes and closes the recording.
    pub(crate) fn finish(self) -> Result<(), String> {
        self.0.finish().map(|_| ()).map_err(|e| e.to_string())
    }
}

/// The recording of a run of any robot (uam-record's `AnyRecorder`), fed frame by frame.
#[cfg(feature = "rerun")]
pub(crate) struct AnyRecording(uam_record::AnyRecorder);

/// The recording of a run of any robot: none can exist in a build without the `rerun`
/// feature.
#[cfg(not(feature = "rerun"))]
pub(crate) enum AnyRecording {}

/// The recording's file (or viewer) for `target`, its folder made where it lies in `dir`.
#[cfg(feature = "rerun")]
fn sink(target: Target, dir: &Path) -> anyhow::Result<uam_record::RecordSink> {
    use anyhow::Context;
    use uam_record::RecordSink;
    let sink = match target {
        Target::File(f) => RecordSink::File(f),
        Target::Connect(url) => RecordSink::Connect(url),
    };
    // A recording inside the output folder may sit in a subfolder of it.
    if let RecordSink::File(f) = &sink
        && let Some(parent) = f.parent().filter(|d| d.starts_with(dir))
    {
        uam_run::nofollow::create_dir_all(parent)
            .with_context(|| format!("--rerun: cannot create {}", parent.display()))?;
    }
    Ok(sink)
}

#[cfg(feature = "rerun")]
impl AnyRecording {
    /// Starts the recording of `p`'s run (whose outputs go to `dir`): the 3D state at 100 Hz,
    /// the series at the scene's `log_rate`.
    pub(crate) fn create(target: Target, p: &AnyPrepared, dir: &Path) -> anyhow::Result<Self> {
        use anyhow::Context;
        use uam_record::{AnyRecorder, RecordOptions};
        let sink = sink(target, dir)?;
        let options = RecordOptions {
            scalar_rate_hz: p.scene.outputs.log_rate,
            recording_name: Some(format!(
                "{} ({}, {})",
                p.scene.name,
                p.robot.model.name(),
                p.scene.controller.name()
            )),
            ..RecordOptions::default()
        };
        let what = sink.describe();
        let tool = p.tool.as_ref().map(|(frame, _)| *frame);
        Ok(AnyRecording(
            AnyRecorder::create(sink, std::sync::Arc::clone(&p.robot), tool, options)
                .with_context(|| format!("--rerun {what}"))?,
        ))
    }

    /// Logs one frame.
    pub(crate) fn frame(
        &mut self,
        step: u64,
        frame: &AerialFrame<'_>,
        tool: Option<&[Vector3<f64>; 2]>,
    ) -> Result<(), String> {
        self.0
            .log_frame(step, frame, tool)
            .map_err(|e| e.to_string())
    }

    /// Flushes and closes the recording.
    pub(crate) fn finish(self) -> Result<(), String> {
        self.0.finish().map(|_| ()).map_err(|e| e.to_string())
    }
}

#[cfg(not(feature = "rerun"))]
impl AnyRecording {
    /// Refuses: [`Target::from_flags`] already did, before the run.
    pub(crate) fn create(_: Target, _: &AnyPrepared, _: &Path) -> anyhow::Result<Self> {
        Err(Feature::Rerun.missing("--rerun"))
    }

    /// Never called: no recording exists.
    pub(crate) fn frame(
        &mut self,
        _: u64,
        _: &AerialFrame<'_>,
        _: Option<&[Vector3<f64>; 2]>,
    ) -> Result<(), String> {
        match *self {}
    }

    /// Never called: no recording exists.
    pub(crate) fn finish(self) -> Result<(), String> {
        match self {}
    }
}

#[cfg(not(feature = "rerun"))]
impl Recording {
    /// Refuses: [`Target::from_flags`] already did, before the run.
    pub(crate) fn create(_: Target, _: &Prepared, _: &Path) -> anyhow::Result<Self> {
        Err(Feature::Rerun.missing("--rerun"))
    }

    /// Never called: no recording exists.
    pub(crate) fn frame(&mut self, _: u64, _: &Frame) -> Result<(), String> {
        match *self {}
    }

    /// Never called: no recording exists.
    pub(crate) fn event(&mut self, _: &Event) -> Result<(), String> {
        match *self {}
    }

    /// Never called: no recording exists.
    pub(crate) fn finish(self) -> Result<(), String> {
        match self {}
    }
}
