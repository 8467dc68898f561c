//! The recording of a run of any robot ([`AerialRobot`]: a URDF and its robot data file that
//! are not the paper's closed-form robot), from the plain records of that run
//! ([`AerialFrame`]): sized by the robot's model, named by its coordinates, links and rotors.
//!
//! | Entity path | Archetype | Logged | Content |
//! |---|---|---|---|
//! | `world`, `world/axes`, `world/ground` | as the paper robot's | static | z up; the ground at 0 |
//! | `world/robot/<link>` | Transform3D | `transform_rate_hz` | world pose of every URDF link, from the generic model's forward kinematics |
//! | `world/robot/<link>/visual_<k>` | as the paper robot's | static | the link's k-th URDF visual |
//! | `world/robot/<tool frame>` | TransformAxes3D | static | the tool frame's axes, 5 cm (a run with a tool frame that is a URDF link) |
//! | `world/robot/thrust` | Arrows3D | `transform_rate_hz` | each rotor's thrust from its hub along its own axis, `thrust_scale_m_per_n` |
//! | `world/wind` | Arrows3D | `transform_rate_hz` | the wind force at the base origin, `wind_scale_m_per_n` |
//! | `world/ee_path/actual`, `world/ee_path/desired` | LineStrips3D | `path_rate_hz` | the tool frame's path and its reference's (a run with a tool frame) |
//! | `plots/q/<coordinate>`, `plots/q_ref/<coordinate>`, `plots/q_dot/<coordinate>` | Scalars | `scalar_rate_hz` | each coordinate by its name (`uam robot` lists them), its reference and its rate (m, rad; m/s, rad/s) |
//! | `plots/thrust/rotor_<i>` | Scalars | `scalar_rate_hz` | each rotor's thrust (N), rotors from 0 |
//! | `plots/effort/<joint>` | Scalars | `scalar_rate_hz` | each joint's effort (N m, or N for a prismatic joint) |
//! | `plots/tool/error` | Scalars | `scalar_rate_hz` | the length of the tool frame's position error (m; a run with a tool frame) |
//!
//! Timelines, rates, the last frame's catch-up and the series' chunks are the paper robot's
//! recording's (the crate docs).

use std::sync::Arc;

use nalgebra::Vector3;
use rerun::blueprint::{Blueprint, ContainerLike, Horizontal, Spatial3DView, Tabs, TimePanel};
use rerun::{EntityPath, RecordingStream, TransformAxes3D};
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::{Transform, rotation_zyx};
use uam_model::multibody::{Data, forward_kinematics, frame_placement};
use uam_model::record::{AerialFrame, SceneLayout};

use crate::entities::{EE_PATH_ACTUAL, EE_PATH_DESIRED, SIM_TIME, WORLD, link_entity, plot_path};
use crate::error::{RecordError, rerun};
use crate::geometry::{self, pose_update};
use crate::options::RecordOptions;
use crate::recorder::{
    Path, RecordSink, close, frame_step, log_arrows, log_styles, log_visuals, log_world, open_with,
    set_time,
};
use crate::scalars::{SeriesBuffer, log_names};
use crate::schedule::Schedule;
use crate::{RecordStats, layout};

/// Length of the tool frame's axes (m).
const TOOL_AXIS_LENGTH: f32 = 0.05;

/// The last frame given, owned, and which streams logged it.
#[derive(Debug, Default)]
struct Last {
    step: i64,
    time: f64,
    q: Vec<f64>,
    q_ref: Vec<f64>,
    qd: Vec<f64>,
    thrusts: Vec<f64>,
    efforts: Vec<f64>,
    wind: Vector3<f64>,
    tool: Option<[Vector3<f64>; 2]>,
    transforms: bool,
    paths: bool,
    scalars: bool,
}

impl Last {
    fn frame(&self) -> AerialFrame<'_> {
        AerialFrame {
            time: self.time,
            q: &self.q,
            q_ref: &self.q_ref,
            qd: &self.qd,
            thrusts: &self.thrusts,
            efforts: &self.efforts,
            wind: self.wind,
        }
    }
}

/// A recording of a run of any robot in progress: create it, give it every frame in time
/// order, then [`finish`](AnyRecorder::finish) it.
pub struct AnyRecorder {
    rec: RecordingStream,
    sink: RecordSink,
    robot: Arc<AerialRobot>,
    data: Data,
    options: RecordOptions,
    link_paths: Vec<EntityPath>,
    tool: bool,
    transforms: Schedule,
    paths: Schedule,
    scalars: Schedule,
    series: SeriesBuffer,
    tool_actual: Path,
    tool_desired: Path,
    last: Option<Last>,
    stats: RecordStats,
}

/// Entity path and legend of each series, in the order [`AnyRecorder`] pushes them.
fn series(robot: &AerialRobot, tool: bool) -> Vec<(String, String)> {
    let model = &robot.model;
    let names = model.coordinates().names();
    let mut s = Vec::new();
    for (group, rate) in [("q", ""), ("q_ref", ""), ("q_dot", "/s")] {
        for (i, n) in names.iter().enumerate() {
            let unit = if model.is_linear(i) { "m" } else { "rad" };
            s.push((plot_path(group, n), format!("{group} {n} ({unit}{rate})")));
        }
    }
    for i in 0..robot.rotors.len() {
        let n = format!("rotor_{i}");
        s.push((plot_path("thrust", &n), format!("thrust {n} (N)")));
    }
    for (j, n) in names[6..].iter().enumerate() {
        let unit = if model.is_linear(6 + j) { "N" } else { "N m" };
        s.push((plot_path("effort", n), format!("effort {n} ({unit})")));
    }
    if tool {
        s.push((plot_path("tool", "error"), "tool position error (m)".into()));
    }
    s
}

/// The default viewer layout: the 3D scene beside a tab per group of series.
fn blueprint(tool: bool) -> Blueprint {
    let mut tabs: Vec<ContainerLike> = vec![
        layout::plot("q", &["q"]),
        layout::plot("q_ref", &["q_ref"]),
        layout::plot("q_dot", &["q_dot"]),
        layout::plot("thrust", &["thrust"]),
        layout::plot("effort", &["effort"]),
    ];
    if tool {
        tabs.push(layout::plot("tool", &["tool"]));
    }
    let root = Horizontal::new([
        Spatial3DView::new("scene").with_origin(WORLD).into(),
        Tabs::new(tabs).into(),
    ]);
    Blueprint::new(root)
        .with_auto_views(false)
        .with_time_panel(TimePanel::new().with_timeline(SIM_TIME))
}

impl AnyRecorder {
    /// Opens the sink and logs the static scene: view coordinates, world axes, the ground,
    /// the robot's link visuals, the tool frame's axes (`tool`: the frame's index in the
    /// robot's model, where the run has one), series legends and the default layout.
    pub fn create(
        sink: RecordSink,
        robot: Arc<AerialRobot>,
        tool: Option<usize>,
        options: RecordOptions,
    ) -> Result<Self, RecordError> {
        options.validate()?;
        let rec = open_with(
            &sink,
            options.recording_name.as_deref(),
            blueprint(tool.is_some()),
        )?;
        rec.set_log_time_enabled(false);
        let frames = robot.model.frames();
        let links = robot.visuals.len().min(frames.len());
        let link_paths: Vec<EntityPath> = frames[..links]
            .iter()
            .map(|f| link_entity(&f.name))
            .collect();
        let mut stats = RecordStats::default();
        log_world(&rec, &SceneLayout::default())?;
        let visuals = frames[..links]
            .iter()
            .zip(&robot.visuals)
            .map(|(f, v)| (f.name.as_str(), v.as_slice()));
        log_visuals(
            &rec,
            visuals,
            &link_paths,
            &robot.meshes,
            &mut stats.skipped_visuals,
        )?;
        if let Some(path) = tool.and_then(|t| link_paths.get(t)) {
            rec.log_static(path.clone(), &TransformAxes3D::new(TOOL_AXIS_LENGTH))
                .map_err(rerun)?;
        }
        log_styles(&rec)?;
        let series = series(&robot, tool.is_some());
        log_names(&rec, series.iter().cloned())?;
        Ok(Self {
            rec,
            sink,
            data: robot.model.data(),
            robot,
            link_paths,
            tool: tool.is_some(),
            transforms: Schedule::new(options.transform_rate_hz),
            paths: Schedule::new(options.path_rate_hz),
            scalars: Schedule::new(options.scalar_rate_hz),
            series: SeriesBuffer::new(series),
            tool_actual: Path::default(),
            tool_desired: Path::default(),
            last: None,
            stats,
            options,
        })
    }

    /// Logs one frame, with the tool frame's position and its reference (m, world) in a run
    /// with a tool frame. `step` is its index on the `step` timeline (a run's control period,
    /// as the paper robot's recording has it); times must not decrease, and the frame's sizes
    /// must be the robot's.
    pub fn log_frame(
        &mut self,
        step: u64,
        frame: &AerialFrame<'_>,
        tool: Option<&[Vector3<f64>; 2]>,
    ) -> Result<(), RecordError> {
        let index = frame_step(step, frame.time, self.last.as_ref().map(|l| l.time))?;
        let invalid = |detail: String| RecordError::InvalidFrame {
            step,
            time: frame.time,
            detail,
        };
        let nv = self.robot.model.nv();
        let sizes = [
            ("q", frame.q.len(), nv),
            ("q_ref", frame.q_ref.len(), nv),
            ("q_dot", frame.qd.len(), nv),
            ("thrusts", frame.thrusts.len(), self.robot.rotors.len()),
            ("efforts", frame.efforts.len(), nv - 6),
        ];
        if let Some((what, got, want)) = sizes.into_iter().find(|(_, g, w)| g != w) {
            return Err(invalid(format!(
                "{what} has {got} values, the robot {want}"
            )));
        }
        if self.tool != tool.is_some() {
            return Err(invalid(
                if self.tool {
                    "the recording has a tool frame, the frame gives no tool position"
                } else {
                    "the recording has no tool frame, the frame gives a tool position"
                }
                .into(),
            ));
        }
        set_time(&self.rec, index, frame.time);
        let mut last = self.last.take().unwrap_or_default();
        last.step = index;
        last.time = frame.time;
        for (to, from) in [
            (&mut last.q, frame.q),
            (&mut last.q_ref, frame.q_ref),
            (&mut last.qd, frame.qd),
            (&mut last.thrusts, frame.thrusts),
            (&mut last.efforts, frame.efforts),
        ] {
            to.clear();
            to.extend_from_slice(from);
        }
        last.wind = frame.wind;
        last.tool = tool.copied();
        last.transforms = self.transforms.due(frame.time);
        if last.transforms {
            self.log_state(frame)?;
        }
        last.paths = self.paths.due(frame.time);
        if last.paths {
            self.log_paths(tool)?;
        }
        last.scalars = self.scalars.due(frame.time);
        if last.scalars {
            self.push_scalars(index, frame, tool);
            if self.series.is_full() {
                self.series.send(&self.rec)?;
            }
        }
        self.stats.count_frame(frame.time);
        self.last = Some(last);
        Ok(())
    }

    /// Logs the last frame wherever it was skipped, sends the buffered series, waits until
    /// everything is written (file) or delivered (viewer) and closes the stream, as
    /// [`crate::Recorder::finish`] does.
    pub fn finish(mut self) -> Result<RecordStats, RecordError> {
        if let Some(last) = self.last.take() {
            set_time(&self.rec, last.step, last.time);
            let frame = last.frame();
            if !last.transforms {
                self.log_state(&frame)?;
            }
            if !last.paths {
                self.log_paths(last.tool.as_ref())?;
            }
            if !last.scalars {
                self.push_scalars(last.step, &frame, last.tool.as_ref());
            }
        }
        self.series.send(&self.rec)?;
        self.stats.file_bytes = close(self.rec, &self.sink)?;
        Ok(self.stats)
    }

    /// Link transforms, thrust and wind arrows.
    fn log_state(&mut self, frame: &AerialFrame<'_>) -> Result<(), RecordError> {
        if !frame.q.iter().all(|x| x.is_finite()) {
            self.stats.non_finite_frames += 1;
            return Ok(());
        }
        let model = &self.robot.model;
        forward_kinematics(model, &mut self.data, frame.q);
        for (l, path) in self.link_paths.iter().enumerate() {
            let pose = frame_placement(model, &self.data, l);
            self.rec
                .log(path.clone(), &pose_update(&pose))
                .map_err(rerun)?;
        }
        let q = frame.q;
        let base = Transform::new(
            rotation_zyx(q[3], q[4], q[5]),
            Vector3::new(q[0], q[1], q[2]),
        );
        let rotors = self.robot.rotors.rotors();
        let scale = self.options.thrust_scale_m_per_n;
        let origins = rotors
            .iter()
            .map(|r| geometry::vec3(&base.apply(&r.position)));
        let vectors = rotors
            .iter()
            .zip(frame.thrusts)
            .map(|(r, f)| geometry::vec3(&(base.r * r.axis * (f * scale))));
        let wind = frame.wind * self.options.wind_scale_m_per_n;
        log_arrows(&self.rec, origins, vectors, &base.p, &wind)?;
        self.stats.transform_ticks += 1;
        Ok(())
    }

    /// Extends the tool frame's paths and re-logs those that grew.
    fn log_paths(&mut self, tool: Option<&[Vector3<f64>; 2]>) -> Result<(), RecordError> {
        let Some([actual, desired]) = tool else {
            return Ok(());
        };
        let mut grew = false;
        for (path, p, entity) in [
            (&mut self.tool_actual, actual, EE_PATH_ACTUAL),
            (&mut self.tool_desired, desired, EE_PATH_DESIRED),
        ] {
            if path.extend(p) {
                self.rec.log(entity, &path.strips()).map_err(rerun)?;
                grew = true;
            }
        }
        if grew {
            self.stats.path_updates += 1;
        }
        Ok(())
    }

    /// Appends the frame's row to the series.
    fn push_scalars(
        &mut self,
        step: i64,
        frame: &AerialFrame<'_>,
        tool: Option<&[Vector3<f64>; 2]>,
    ) {
        let error = tool.map(|[p, r]| (r - p).norm());
        let values = frame
            .q
            .iter()
            .chain(frame.q_ref)
            .chain(frame.qd)
            .chain(frame.thrusts)
            .chain(frame.efforts)
            .copied()
            .chain(error);
        self.series.push(step, frame.time, values);
        self.stats.scalar_rows += 1;
    }
}
