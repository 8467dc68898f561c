//! The recorder: opens a Rerun stream (file or viewer), logs the static scene, then each frame
//! down-sampled to the rates of [`RecordOptions`], and the events.
//!
//! Per frame, in order: the 3D state at `transform_rate_hz` (link and payload transforms,
//! thrust and wind arrows, the estimated body pose), the end-effector paths (and the
//! estimated and true body paths) at `path_rate_hz`, the time series at `scalar_rate_hz`
//! (buffered and sent as columns), the input limits at 1 Hz. The estimate's and the rotor
//! speeds' entities are there only where [`RecordOptions`] asks for them. [`Recorder::finish`]
//! logs the last frame in every stream that skipped it, so the recording ends on the final state.

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::Vector3;
use rerun::external::re_log_encoding::FileSinkError;
use rerun::{
    Arrows3D, Color, EntityPath, LineStrip3D, LineStrips3D, RecordingStream,
    RecordingStreamBuilder, RecordingStreamError, Scalars, TextLog, TransformAxes3D,
    ViewCoordinates,
};
use uam_model::kinematics::link_poses;
use uam_model::math::Transform;
use uam_model::record::{Event, EventKind, Frame, SceneLayout};
use uam_model::robot::{Geometry, MeshSet};
use uam_model::{RobotModel, SharedRobot};

use crate::connect::probe_viewer;
use crate::entities::{
    EE_PATH_ACTUAL, EE_PATH_DESIRED, ESTIMATE_PATH, ESTIMATE_POSE, ESTIMATE_TRUE_PATH, EVENTS,
    GROUND, PAYLOAD, SIM_TIME, STANDS, STEP, THRUST, WIND, WORLD, WORLD_AXES, child, link_entity,
};
use crate::error::{RecordError, rerun};
use crate::geometry::{self, ground, payload_box, pose_update, scene_box};
use crate::layout;
use crate::options::RecordOptions;
use crate::scalars::{self, SeriesBuffer, limit_series, limit_values};
use crate::schedule::Schedule;

/// Application id under which recordings appear in the viewer.
pub const APPLICATION_ID: &str = "uam";
/// Viewer URL used by [`RecordSink::Connect`] without a URL (a local `rerun` viewer).
pub const DEFAULT_CONNECT_URL: &str = rerun::DEFAULT_CONNECT_URL;
/// Rate of the constant input-limit series (Hz of simulation time).
const LIMIT_RATE_HZ: f64 = 1.0;
/// How long [`Recorder::finish`] waits for a viewer to take the data (s).
const CONNECT_FLUSH_TIMEOUT_S: u64 = 30;
/// An end-effector path grows only by points at least this far from its last point (m).
const PATH_MIN_SPACING: f64 = 1e-3;
/// Most points of an end-effector path: beyond it the oldest half is dropped, so a long run's
/// memory and recording stay bounded (the path shows the recent flight).
const PATH_MAX_POINTS: usize = 20_000;
/// Length of the world axes (m).
const WORLD_AXIS_LENGTH: f32 = 0.5;
/// Length of the end-effector frame's axes (m).
const EE_AXIS_LENGTH: f32 = 0.05;
/// Length of the estimated body frame's axes (m).
const ESTIMATE_AXIS_LENGTH: f32 = 0.15;

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RecordSink {
    /// An `.rrd` file (created or truncated).
    File(PathBuf),
    /// A running Rerun viewer, by its gRPC proxy URL (`rerun+http://HOST:PORT/proxy`);
    /// `None` for [`DEFAULT_CONNECT_URL`].
    Connect(Option<String>),
}

impl RecordSink {
    /// The file path or URL, for messages.
    pub fn describe(&self) -> String {
        match self {
            RecordSink::File(p) => p.display().to_string(),
            RecordSink::Connect(url) => url.as_deref().unwrap_or(DEFAULT_CONNECT_URL).to_string(),
        }
    }
}

/// What a recording holds, returned by [`Recorder::finish`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecordStats {
    /// Frames given to [`Recorder::log_frame`].
    pub frames: u64,
    /// Frames whose 3D state was logged.
    pub transform_ticks: u64,
    /// Frames whose time series were logged.
    pub scalar_rows: u64,
    /// Updates of the end-effector paths.
    pub path_updates: u64,
    /// Events logged.
    pub events: u64,
    /// Frames whose 3D state was skipped because `q` was not finite (a diverged run).
    pub non_finite_frames: u64,
    /// Time of the first and last frame (s), if any.
    pub time_span: Option<(f64, f64)>,
    /// Size of the `.rrd` file (bytes); `None` when streaming to a viewer.
    pub file_bytes: Option<u64>,
    /// Link visuals that could not be shown (`link: reason`), e.g. an unreadable mesh.
    pub skipped_visuals: Vec<String>,
}

impl RecordStats {
    /// Counts a frame at `time` (s), logged or not.
    pub(crate) fn count_frame(&mut self, time: f64) {
        self.frames += 1;
        self.time_span = Some(match self.time_span {
            Some((t0, _)) => (t0, time),
            None => (time, time),
        });
    }
}

/// The `step` of the frame at `time` (s) as the `step` timeline's index, checked: the time
/// finite and not before the `previous` frame's.
pub(crate) fn frame_step(step: u64, time: f64, previous: Option<f64>) -> Result<i64, RecordError> {
    let invalid = |detail: String| RecordError::InvalidFrame { step, time, detail };
    if !time.is_finite() {
        return Err(invalid("time is not finite".into()));
    }
    if let Some(p) = previous
        && time < p
    {
        return Err(invalid(format!(
            "time goes backwards (previous frame at {p} s)"
        )));
    }
    i64::try_from(step).map_err(|_| invalid("step exceeds i64::MAX".into()))
}

/// Sets both timelines for what is logged next: `sim_time` at `time` (s), `step` at `step`.
pub(crate) fn set_time(rec: &RecordingStream, step: i64, time: f64) {
    rec.set_duration_secs(SIM_TIME, time);
    rec.set_time_sequence(STEP, step);
}

/// The last frame seen, and which streams already logged it.
#[derive(Debug, Clone, Copy)]
struct Last {
    step: i64,
    frame: Frame,
    transforms: bool,
    paths: bool,
    scalars: bool,
    limits: bool,
}

/// An accumulated polyline of the end effector.
#[derive(Debug, Default)]
pub(crate) struct Path {
    points: Vec<[f32; 3]>,
    last: Option<Vector3<f64>>,
}

impl Path {
    /// Appends `p` if it is far enough from the last point; whether it did.
    pub(crate) fn extend(&mut self, p: &Vector3<f64>) -> bool {
        if !p.iter().all(|x| x.is_finite()) {
            return false;
        }
        if self.last.is_some_and(|l| (p - l).norm() < PATH_MIN_SPACING) {
            return false;
        }
        self.last = Some(*p);
        if self.points.len() >= PATH_MAX_POINTS {
            self.points.drain(..PATH_MAX_POINTS / 2);
        }
        self.points.push(geometry::vec3(p));
        true
    }

    pub(crate) fn strips(&self) -> LineStrips3D {
        LineStrips3D::new([LineStrip3D::from_iter(self.points.iter().copied())])
    }
}

/// A recording in progress. Create it, give it every frame and event in time order, then
/// [`finish`](Recorder::finish) it; dropping it without `finish` still closes the stream but
/// loses the last frame's catch-up and any error.
pub struct Recorder {
    rec: RecordingStream,
    sink: RecordSink,
    robot: Arc<RobotModel>,
    options: RecordOptions,
    link_paths: Vec<EntityPath>,
    payload_pose: Option<Transform>,
    payload_logged: bool,
    transforms: Schedule,
    paths: Schedule,
    scalars: Schedule,
    limits: Schedule,
    series: SeriesBuffer,
    /// The estimate's series (`options.estimate`).
    estimate_series: Option<SeriesBuffer>,
    /// The onboard sensors' raw-reading series (`options.estimate`; made at the first
    /// onboard frame, which says which sensors the run configures).
    readings_series: Option<SeriesBuffer>,
    /// The rotor speeds' series (`options.rotor_speeds`).
    rotor_series: Option<SeriesBuffer>,
    /// The true disturbance's series (`options.disturbance_true`).
    disturbance_true_series: Option<SeriesBuffer>,
    /// A contact task's force series (`options.force`).
    force_series: Option<SeriesBuffer>,
    limit_paths: Vec<EntityPath>,
    limit_values: [f64; 6],
    ee_actual: Path,
    ee_desired: Path,
    /// The estimated and the true body paths (`options.estimate`).
    body_estimated: Path,
    body_true: Path,
    last: Option<Last>,
    stats: RecordStats,
}

impl Recorder {
    /// Opens the sink and logs the static scene: view coordinates, world axes, ground, stands,
    /// the robot's link visuals, the payload's shape, series legends and the default layout.
    pub fn create(
        sink: RecordSink,
        robot: impl SharedRobot,
        layout: &SceneLayout,
        options: RecordOptions,
    ) -> Result<Self, RecordError> {
        options.validate()?;
        let robot = robot.shared();
        let rec = open(&sink, &options)?;
        rec.set_log_time_enabled(false);
        let mut recorder = Self {
            rec,
            sink,
            link_paths: robot.links.iter().map(|l| link_entity(&l.name)).collect(),
            payload_pose: layout.payload.as_ref().map(|p| p.pose),
            payload_logged: false,
            transforms: Schedule::new(options.transform_rate_hz),
            paths: Schedule::new(options.path_rate_hz),
            scalars: Schedule::new(options.scalar_rate_hz),
            limits: Schedule::new(LIMIT_RATE_HZ),
            series: SeriesBuffer::new(scalars::series()),
            estimate_series: options
                .estimate
                .then(|| SeriesBuffer::new(scalars::estimate_series())),
            readings_series: None,
            rotor_series: options
                .rotor_speeds
                .then(|| SeriesBuffer::new(scalars::rotor_speed_series())),
            disturbance_true_series: options
                .disturbance_true
                .then(|| SeriesBuffer::new(scalars::disturbance_true_series())),
            force_series: options
                .force
                .then(|| SeriesBuffer::new(scalars::force_series())),
            limit_paths: limit_series().into_iter().map(|(p, _)| p.into()).collect(),
            limit_values: limit_values(&robot),
            robot,
            ee_actual: Path::default(),
            ee_desired: Path::default(),
            body_estimated: Path::default(),
            body_true: Path::default(),
            last: None,
            stats: RecordStats::default(),
            options,
        };
        recorder.log_static(layout)?;
        Ok(recorder)
    }

    fn log_static(&mut self, layout: &SceneLayout) -> Result<(), RecordError> {
        let rec = &self.rec;
        log_world(rec, layout)?;
        let mut used = std::collections::HashSet::new();
        for (k, stand) in layout.stands.iter().enumerate() {
            let mut leaf = stand.name.clone();
            if leaf.is_empty() || !used.insert(leaf.clone()) {
                leaf = format!("{}_{k}", stand.name);
                used.insert(leaf.clone());
            }
            rec.log_static(child(STANDS, &leaf), &scene_box(stand))
                .map_err(rerun)?;
        }
        if let Some(payload) = &layout.payload {
            rec.log_static(PAYLOAD, &payload_box(payload))
                .map_err(rerun)?;
        }
        let links = self
            .robot
            .links
            .iter()
            .map(|l| (l.name.as_str(), l.visuals.as_slice()));
        log_visuals(
            rec,
            links,
            &self.link_paths,
            &self.robot.meshes,
            &mut self.stats.skipped_visuals,
        )?;
        let ee = &self.link_paths[self.robot.end_effector_link];
        rec.log_static(ee.clone(), &TransformAxes3D::new(EE_AXIS_LENGTH))
            .map_err(rerun)?;
        log_styles(rec)?;
        if self.options.estimate {
            rec.log_static(ESTIMATE_POSE, &TransformAxes3D::new(ESTIMATE_AXIS_LENGTH))
                .map_err(rerun)?;
            rec.log_static(ESTIMATE_PATH, &strip(Color::from_rgb(230, 160, 20)))
                .map_err(rerun)?;
            rec.log_static(ESTIMATE_TRUE_PATH, &strip(Color::from_rgb(40, 160, 60)))
                .map_err(rerun)?;
        }
        scalars::log_legends(rec)?;
        scalars::log_optional_legends(
            rec,
            self.options.estimate,
            self.options.rotor_speeds,
            self.options.disturbance_true,
            self.options.force,
        )
    }

    /// Logs one frame. `step` is the frame's index (the `step` timeline); frame times must not
    /// decrease. The frame is logged in each stream whose rate makes it due.
    pub fn log_frame(&mut self, step: u64, frame: &Frame) -> Result<(), RecordError> {
        let step_i = frame_step(step, frame.time, self.last.as_ref().map(|l| l.frame.time))?;
        set_time(&self.rec, step_i, frame.time);
        let mut last = Last {
            step: step_i,
            frame: *frame,
            transforms: false,
            paths: false,
            scalars: false,
            limits: false,
        };
        if self.transforms.due(frame.time) {
            self.log_state(frame)?;
            last.transforms = true;
        }
        if self.paths.due(frame.time) {
            self.log_paths(frame)?;
            last.paths = true;
        }
        if self.scalars.due(frame.time) {
            self.push_scalars(step_i, frame);
            self.send_buffers(true)?;
            last.scalars = true;
        }
        if self.limits.due(frame.time) {
            self.log_limits()?;
            last.limits = true;
        }
        self.stats.count_frame(frame.time);
        self.last = Some(last);
        Ok(())
    }

    /// Logs an event as a text entry under `events` at its time, on the `step` of the latest
    /// frame logged (none before the first frame).
    pub fn log_event(&mut self, event: &Event) -> Result<(), RecordError> {
        if !event.time.is_finite() {
            return Err(RecordError::InvalidEvent {
                kind: event.kind.name(),
                time: event.time,
            });
        }
        self.rec.set_duration_secs(SIM_TIME, event.time);
        match &self.last {
            Some(last) => self.rec.set_time_sequence(STEP, last.step),
            None => self.rec.disable_timeline(STEP),
        }
        let text = if event.detail.is_empty() {
            event.kind.name().to_string()
        } else {
            format!("{}: {}", event.kind.name(), event.detail)
        };
        let level = match event.kind {
            EventKind::Diverged => "ERROR",
            EventKind::ActuatorLoss | EventKind::SaturationStart => "WARN",
            _ => "INFO",
        };
        self.rec
            .log(EVENTS, &TextLog::new(text).with_level(level))
            .map_err(rerun)?;
        self.stats.events += 1;
        Ok(())
    }

    /// Logs the last frame wherever it was skipped, sends the buffered series, waits until
    /// everything is written (file) or delivered (viewer, at most 30 s) and closes the stream.
    ///
    /// If a viewer stopped taking data, the error is returned and the stream's background
    /// threads are left running until the process exits (closing it would block).
    pub fn finish(mut self) -> Result<RecordStats, RecordError> {
        if let Some(last) = self.last {
            set_time(&self.rec, last.step, last.frame.time);
            if !last.transforms {
                self.log_state(&last.frame)?;
            }
            if !last.paths {
                self.log_paths(&last.frame)?;
            }
            if !last.scalars {
                self.push_scalars(last.step, &last.frame);
            }
            if !last.limits {
                self.log_limits()?;
            }
        }
        self.send_buffers(false)?;
        self.stats.file_bytes = close(self.rec, &self.sink)?;
        Ok(self.stats)
    }

    /// The options in use.
    pub fn options(&self) -> &RecordOptions {
        &self.options
    }

    /// Appends a frame's row to every series buffer it has values for.
    fn push_scalars(&mut self, step: i64, frame: &Frame) {
        self.series
            .push(step, frame.time, scalars::frame_values(frame));
        self.stats.scalar_rows += 1;
        if let (Some(b), Some(v)) = (&mut self.estimate_series, scalars::estimate_values(frame)) {
            b.push(step, frame.time, v);
        }
        if self.options.estimate
            && let Some(ob) = &frame.onboard
        {
            self.readings_series
                .get_or_insert_with(|| SeriesBuffer::new(scalars::readings_series(ob.sensors)))
                .push(step, frame.time, scalars::readings_values(ob));
        }
        if let (Some(b), Some(v)) = (&mut self.rotor_series, scalars::rotor_speed_values(frame)) {
            b.push(step, frame.time, v);
        }
        if let (Some(b), Some(v)) = (
            &mut self.disturbance_true_series,
            scalars::disturbance_true_values(frame),
        ) {
            b.push(step, frame.time, v);
        }
        if let (Some(b), Some(v)) = (&mut self.force_series, scalars::force_values(frame)) {
            b.push(step, frame.time, v);
        }
    }

    /// Sends every series buffer (with `only_full`, those spanning a full chunk).
    fn send_buffers(&mut self, only_full: bool) -> Result<(), RecordError> {
        let rec = &self.rec;
        let buffers = std::iter::once(&mut self.series)
            .chain(self.estimate_series.as_mut())
            .chain(self.readings_series.as_mut())
            .chain(self.rotor_series.as_mut())
            .chain(self.disturbance_true_series.as_mut())
            .chain(self.force_series.as_mut());
        for b in buffers {
            if !only_full || b.is_full() {
                b.send(rec)?;
            }
        }
        Ok(())
    }

    /// Link and payload transforms, thrust and wind arrows.
    fn log_state(&mut self, frame: &Frame) -> Result<(), RecordError> {
        if !frame.q.iter().all(|x| x.is_finite()) {
            self.stats.non_finite_frames += 1;
            return Ok(());
        }
        let poses = link_poses(&self.robot, &frame.q, frame.gripper);
        for (path, pose) in self.link_paths.iter().zip(&poses) {
            self.rec
                .log(path.clone(), &pose_update(pose))
                .map_err(rerun)?;
        }
        let base = &poses[self.robot.base_link];
        let z = base.r.column(2).into_owned();
        let rotors = &self.robot.rotors.rotors;
        let scale = self.options.thrust_scale_m_per_n;
        let origins = rotors
            .iter()
            .map(|r| geometry::vec3(&base.apply(&r.position)));
        let vectors = (0..4).map(|j| geometry::vec3(&(z * (frame.u[j] * scale))));
        let wind = frame.wind_force * self.options.wind_scale_m_per_n;
        log_arrows(&self.rec, origins, vectors, &base.p, &wind)?;
        let payload = frame.payload.or(if self.payload_logged {
            None
        } else {
            self.payload_pose
        });
        if let Some(pose) = payload {
            self.rec.log(PAYLOAD, &pose_update(&pose)).map_err(rerun)?;
            self.payload_logged = true;
        }
        if self.options.estimate
            && let Some(ob) = &frame.onboard
        {
            let e = &ob.estimate;
            let pose = Transform::new(e.attitude.to_rotation_matrix().into_inner(), e.position);
            if pose.p.iter().chain(pose.r.iter()).all(|x| x.is_finite()) {
                self.rec
                    .log(ESTIMATE_POSE, &pose_update(&pose))
                    .map_err(rerun)?;
            }
        }
        self.stats.transform_ticks += 1;
        Ok(())
    }

    /// Extends the end-effector paths and re-logs those that grew.
    fn log_paths(&mut self, frame: &Frame) -> Result<(), RecordError> {
        let mut grew = false;
        if self.ee_actual.extend(&frame.ee_position) {
            self.rec
                .log(EE_PATH_ACTUAL, &self.ee_actual.strips())
                .map_err(rerun)?;
            grew = true;
        }
        if self.ee_desired.extend(&frame.ee_position_des) {
            self.rec
                .log(EE_PATH_DESIRED, &self.ee_desired.strips())
                .map_err(rerun)?;
            grew = true;
        }
        if self.options.estimate
            && let Some(ob) = &frame.onboard
        {
            if self.body_estimated.extend(&ob.estimate.position) {
                self.rec
                    .log(ESTIMATE_PATH, &self.body_estimated.strips())
                    .map_err(rerun)?;
                grew = true;
            }
            let body = Vector3::new(frame.q[0], frame.q[1], frame.q[2]);
            if self.body_true.extend(&body) {
                self.rec
                    .log(ESTIMATE_TRUE_PATH, &self.body_true.strips())
                    .map_err(rerun)?;
                grew = true;
            }
        }
        if grew {
            self.stats.path_updates += 1;
        }
        Ok(())
    }

    /// The constant input limits (drawn as lines across the input plot).
    fn log_limits(&self) -> Result<(), RecordError> {
        for (path, value) in self.limit_paths.iter().zip(self.limit_values) {
            self.rec
                .log(path.clone(), &Scalars::single(value))
                .map_err(rerun)?;
        }
        Ok(())
    }
}

/// Opens the Rerun stream for `sink`, with the paper robot's default layout.
fn open(sink: &RecordSink, options: &RecordOptions) -> Result<RecordingStream, RecordError> {
    let blueprint = layout::blueprint(
        options.estimate,
        options.rotor_speeds,
        options.disturbance_true,
        options.force,
    );
    open_with(sink, options.recording_name.as_deref(), blueprint)
}

/// Opens the Rerun stream for `sink` named `name`, with `blueprint` as the default layout.
pub(crate) fn open_with(
    sink: &RecordSink,
    name: Option<&str>,
    blueprint: rerun::blueprint::Blueprint,
) -> Result<RecordingStream, RecordError> {
    let mut builder = RecordingStreamBuilder::new(APPLICATION_ID)
        .enabled(true)
        .with_default_blueprint(blueprint);
    if let Some(name) = name {
        builder = builder.recording_name(name.to_owned());
    }
    match sink {
        RecordSink::File(path) => builder.save(path).map_err(|e| match e {
            RecordingStreamError::FileSink(FileSinkError::CreateFile { source, .. }) => {
                RecordError::Create {
                    path: path.clone(),
                    source,
                }
            }
            e => RecordError::Write {
                path: path.clone(),
                detail: e.to_string(),
            },
        }),
        RecordSink::Connect(url) => {
            let url = url.as_deref().unwrap_or(DEFAULT_CONNECT_URL);
            probe_viewer(url)?;
            builder
                .connect_grpc_opts(url)
                .map_err(|e| RecordError::Connect {
                    url: url.to_string(),
                    detail: e.to_string(),
                })
        }
    }
}

/// The error of a write to `sink` that failed with `detail`.
fn sink_error(sink: &RecordSink, detail: String) -> RecordError {
    match sink {
        RecordSink::File(path) => RecordError::Write {
            path: path.clone(),
            detail,
        },
        RecordSink::Connect(_) => RecordError::Connect {
            url: sink.describe(),
            detail,
        },
    }
}

/// Waits until everything logged to `rec` is written (file) or delivered (viewer, at most
/// [`CONNECT_FLUSH_TIMEOUT_S`]) and closes the stream; the file's size (`None` for a
/// viewer). If a viewer stopped taking data, the error is returned and the stream's threads
/// are left running until the process exits (closing it would block).
pub(crate) fn close(rec: RecordingStream, sink: &RecordSink) -> Result<Option<u64>, RecordError> {
    let flushed = match sink {
        RecordSink::File(_) => rec.flush_blocking(),
        RecordSink::Connect(_) => {
            rec.flush_with_timeout(std::time::Duration::from_secs(CONNECT_FLUSH_TIMEOUT_S))
        }
    };
    if let Err(e) = flushed {
        let err = sink_error(sink, e.to_string());
        if matches!(sink, RecordSink::Connect(_)) {
            // The viewer went away: closing the stream would block until it comes back.
            // Leave the stream's threads to the end of the process instead.
            std::mem::forget(rec);
        }
        return Err(err);
    }
    // A file's footer is written when its sink closes.
    rec.finalize_deferred_sinks();
    rec.disconnect();
    match sink {
        RecordSink::File(path) => {
            std::fs::metadata(path)
                .map(|m| Some(m.len()))
                .map_err(|e| RecordError::Write {
                    path: path.clone(),
                    detail: e.to_string(),
                })
        }
        RecordSink::Connect(_) => Ok(None),
    }
}

/// The view coordinates (z up), the world axes and the ground of `layout` (static).
pub(crate) fn log_world(rec: &RecordingStream, layout: &SceneLayout) -> Result<(), RecordError> {
    rec.log_static(WORLD, &ViewCoordinates::RIGHT_HAND_Z_UP())
        .map_err(rerun)?;
    let l = WORLD_AXIS_LENGTH;
    let axes = Arrows3D::from_vectors([[l, 0.0, 0.0], [0.0, l, 0.0], [0.0, 0.0, l]])
        .with_colors([
            Color::from_rgb(230, 40, 40),
            Color::from_rgb(40, 200, 40),
            Color::from_rgb(40, 80, 230),
        ])
        .with_labels(["x", "y", "z"]);
    rec.log_static(WORLD_AXES, &axes).map_err(rerun)?;
    rec.log_static(GROUND, &ground(layout)).map_err(rerun)
}

/// Each link's visuals (`(name, visuals)`, one per entity of `paths`) under its entity,
/// `visual_<k>` (static); a visual that cannot be shown goes to `skipped` as `link: reason`.
pub(crate) fn log_visuals<'a>(
    rec: &RecordingStream,
    links: impl Iterator<Item = (&'a str, &'a [Geometry])>,
    paths: &[EntityPath],
    meshes: &MeshSet,
    skipped: &mut Vec<String>,
) -> Result<(), RecordError> {
    for ((name, visuals), path) in links.zip(paths) {
        for (k, g) in visuals.iter().enumerate() {
            match geometry::visual(g, meshes) {
                Ok(v) => {
                    let vp = path.join(&EntityPath::from(format!("visual_{k}")));
                    rec.log_static(vp.clone(), &v.origin).map_err(rerun)?;
                    rec.log_static(vp, v.shape.as_components()).map_err(rerun)?;
                }
                Err(reason) => skipped.push(format!("{name}: {reason}")),
            }
        }
    }
    Ok(())
}

/// The thrust arrows (from `origins` along `vectors`, m) and the wind's arrow (`wind`, m,
/// at the base origin `base`), world frame.
pub(crate) fn log_arrows(
    rec: &RecordingStream,
    origins: impl IntoIterator<Item = [f32; 3]>,
    vectors: impl IntoIterator<Item = [f32; 3]>,
    base: &Vector3<f64>,
    wind: &Vector3<f64>,
) -> Result<(), RecordError> {
    rec.log(
        THRUST,
        &Arrows3D::from_vectors(vectors).with_origins(origins),
    )
    .map_err(rerun)?;
    rec.log(
        WIND,
        &Arrows3D::from_vectors([geometry::vec3(wind)]).with_origins([geometry::vec3(base)]),
    )
    .map_err(rerun)
}

/// A path's line style (static).
pub(crate) fn strip(c: Color) -> LineStrips3D {
    LineStrips3D::update_fields()
        .with_colors([c])
        .with_radii([0.002])
}

/// The styles of the thrust and wind arrows and of the end-effector paths (static).
pub(crate) fn log_styles(rec: &RecordingStream) -> Result<(), RecordError> {
    let style = |c: Color, r: f32| Arrows3D::update_fields().with_colors([c]).with_radii([r]);
    rec.log_static(THRUST, &style(Color::from_rgb(255, 140, 0), 0.004))
        .map_err(rerun)?;
    rec.log_static(WIND, &style(Color::from_rgb(80, 180, 255), 0.006))
        .map_err(rerun)?;
    rec.log_static(EE_PATH_ACTUAL, &strip(Color::from_rgb(220, 50, 50)))
        .map_err(rerun)?;
    rec.log_static(EE_PATH_DESIRED, &strip(Color::from_rgb(50, 120, 220)))
        .map_err(rerun)
}

/// Records a whole run at once: creates a [`Recorder`], logs the frames (their index as `step`)
/// with the events interleaved by time (an event goes after the frames at or before its time),
/// and finishes.
pub fn record_run(
    sink: RecordSink,
    robot: impl SharedRobot,
    layout: &SceneLayout,
    frames: &[Frame],
    events: &[Event],
    options: RecordOptions,
) -> Result<RecordStats, RecordError> {
    let mut recorder = Recorder::create(sink, robot, layout, options)?;
    let mut events: Vec<&Event> = events.iter().collect();
    events.sort_by(|a, b| a.time.total_cmp(&b.time));
    let mut pending = events.into_iter().peekable();
    for (i, frame) in frames.iter().enumerate() {
        while let Some(e) = pending.next_if(|e| e.time < frame.time) {
            recorder.log_event(e)?;
        }
        recorder.log_frame(i as u64, frame)?;
    }
    for e in pending {
        recorder.log_event(e)?;
    }
    recorder.finish()
}
