//! A run of any robot ([`AerialRobot`]: a URDF and its robot data file that are not the paper's
//! closed-form robot) from a scene of any robot ([`AnyScene`]), written into its folder as the
//! paper's runs are ([`crate::run_folder`]): the folder locked, `timeseries.csv` streamed
//! (whole rows, the paper's number format), `summary.json` written atomically whatever the end.
//!
//! The CSV's columns are named by the model: `t`, then for each coordinate (its name from
//! [`uam_model::multibody::Coordinates`]) its value, `<name>_ref` and `<name>_dot`, then
//! `thrust_<i>` per rotor (from 0) and `effort_<coordinate>` per joint coordinate, `1 + 3 nv +
//! n + m` columns; where the scene has a tool frame ([`AnyScene::tool_frame`]), then the
//! frame's position and its reference, `tool_x`, `tool_y`, `tool_z`, `tool_x_ref`,
//! `tool_y_ref`, `tool_z_ref` (m, world), and `summary.json` its tracking error
//! ([`ToolError`]); where the scene has wind, then the wind force held over each period,
//! `wind_x`, `wind_y`, `wind_z` (N, world, at the base origin). With `[outputs] plots`, the
//! figures of [`crate::any_plots`] follow the summary.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, anyhow};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use uam_control::TaskPath;
use uam_control::any_robot::{
    AnyRobotConfig, AnyRobotController, OuterLaw, TaskOptions, ToolTrajectory,
};
use uam_control::error::ControlError;
use uam_control::trajectory::TaskTrajectory;
use uam_model::aerial_robot::AerialRobot;
use uam_model::interface::AerialReferenceSource;
use uam_model::multibody::{Data, forward_kinematics, frame_placement};
use uam_model::wind::Wind;
use uam_sim::aerial_engine::{AerialEngine, AnalyticAerial, RapierAerial};
use uam_sim::aerial_run::{
    AerialFrame, AerialObserver, AerialRunConfig, AerialRunOutput, BodyReference, run_aerial,
};
use uam_sim::run_types::{Stop, StopRequest};

use crate::output;
use crate::run_folder::{FolderError, FolderObserver};
use crate::scene::any_robot::{AnyControllerConfig, AnyGains, AnyScene};
use crate::scene::{EngineKind, FieldError, SceneError};
use crate::summary::SUMMARY_FILE;
use crate::timeseries::{self, TIMESERIES_FILE};

/// A scene of any robot ready to run.
#[derive(Debug, Clone)]
pub struct AnyPrepared {
    /// The scene after overrides.
    pub scene: AnyScene,
    /// The scene file as given.
    pub scene_path: PathBuf,
    /// The robot.
    pub robot: Arc<AerialRobot>,
    /// Its URDF.
    pub robot_path: PathBuf,
    /// Its robot data file.
    pub data_path: PathBuf,
    /// The start (dim nv), at rest: the base at [`AnyScene::body_start`], level, the arm at
    /// its home; or the first tool waypoint's inverse kinematics.
    pub q0: Vec<f64>,
    /// The tool frame's index and name, where the scene has one ([`AnyScene::tool_frame`]).
    pub tool: Option<(usize, String)>,
    /// The tool trajectory (at its start), in a scene of tool waypoints: checked reachable
    /// over the run before it starts.
    pub trajectory: Option<ToolTrajectory>,
    /// The wind at its start, where the scene has one (on the robot data file's `[wind]`
    /// areas, the gust seeded by the scene's seed).
    pub wind: Option<Wind>,
    /// The gains file its gains came from, where one was given ([`AnyOverrides::gains`]).
    pub gains_path: Option<PathBuf>,
}

impl AnyPrepared {
    /// The files the run reads (that its outputs must not overwrite).
    pub fn input_files(&self) -> Vec<(&'static str, PathBuf)> {
        let mut files = vec![
            ("the scene", self.scene_path.clone()),
            ("the robot's URDF", self.robot_path.clone()),
            ("the robot data file", self.data_path.clone()),
        ];
        files.extend(self.gains_path.clone().map(|g| ("the gains file", g)));
        files
    }

    /// The same run with the seed `seed`: the noise and the wind's gusts (rebuilt from the
    /// scene's `[wind]` on the robot's areas, as [`prepare_any`] builds them) are seeded by it;
    /// nothing else depends on the seed, so this is [`prepare_any`] with
    /// [`AnyOverrides::seed`] without reading or checking anything again.
    pub fn with_seed(&self, seed: u64) -> anyhow::Result<AnyPrepared> {
        let mut p = self.clone();
        p.scene.seed = seed;
        if let (Some(w), Some(areas)) = (&p.scene.wind, p.robot.wind) {
            p.wind = Some(Wind::new(w.clone(), areas, seed).map_err(anyhow::Error::from)?);
        }
        Ok(p)
    }

    /// Checks, before the run, that its outputs in `dir` (every file of
    /// [`output::RUN_FILES`]: `timeseries.csv`, `summary.json`, the figures) and the extra
    /// outputs `also` (a recording: what names it, its path)
    /// overwrite none of its inputs ([`Self::input_files`]) nor each other, and that `dir`
    /// can be a run's folder ([`output::check_run_dir`]).
    pub fn check_outputs(&self, dir: &Path, also: &[(&str, &Path)]) -> anyhow::Result<()> {
        // Every file a run folder may hold (`prepare_run_dir` clears them all), as the paper
        // run's check.
        let mut outputs: Vec<(String, PathBuf)> = output::RUN_FILES
            .iter()
            .map(|f| (format!("the run's {f}"), dir.join(f)))
            .collect();
        outputs.extend(also.iter().map(|(w, f)| (w.to_string(), f.to_path_buf())));
        let outputs: Vec<(&str, &PathBuf)> = outputs.iter().map(|(w, f)| (w.as_str(), f)).collect();
        output::check_distinct(&outputs, &self.input_files())?;
        output::check_run_dir(dir)
    }

    /// The controller's settings: the default, with the scene's inertia and, for `dob-task`,
    /// the task-space law on the tool frame.
    fn controller_config(&self) -> AnyRobotConfig {
        let outer = match self.scene.controller {
            AnyControllerConfig::DobTask { .. } => {
                let (frame, _) = self
                    .tool
                    .as_ref()
                    .expect("a dob-task scene has a tool frame (AnyScene::tool_frame)");
                OuterLaw::Task(TaskOptions::new(*frame))
            }
            AnyControllerConfig::DobPd { .. } => OuterLaw::Joint,
            AnyControllerConfig::DobFlc { .. } => OuterLaw::Fuzzy,
        };
        let mut config = AnyRobotConfig {
            outer,
            inertia: self.scene.controller.inertia().nominal(),
            ..AnyRobotConfig::default()
        };
        self.scene.controller.gains().apply(&mut config);
        config
    }

    /// The gains the run's controller flies, as its `summary.json` records them (per
    /// coordinate by name, the damping ratio, DOb-Task's task bandwidths), without running:
    /// the controller built at the start.
    pub fn flown_gains(
        &self,
    ) -> anyhow::Result<(
        BTreeMap<String, CoordinateGains>,
        f64,
        Option<TaskBandwidth>,
    )> {
        let c = self.controller()?;
        let config = self.controller_config();
        Ok((
            coordinate_gains(&c, self.robot.model.coordinates().names()),
            config.damping,
            task_bandwidth(&config.outer),
        ))
    }

    /// The controller at the start.
    pub fn controller(&self) -> anyhow::Result<AnyRobotController> {
        AnyRobotController::new(
            &self.robot,
            &self.q0,
            &self.controller_config(),
            self.scene.control_dt(),
        )
        .with_context(|| format!("the controller of robot `{}`", self.robot.model.name()))
    }

    /// The CSV's columns of the run ([`columns`]: the tool's where it has a tool frame, the
    /// wind's where it has wind).
    pub fn columns(&self) -> Vec<String> {
        columns(&self.robot, self.tool.is_some(), self.wind.is_some())
    }

    /// The reference of a run: the tool trajectory, or the body waypoints with the arm at
    /// `home` (the controller's, [`AnyRobotController::home`]).
    pub fn reference(&self, home: &[f64]) -> Box<dyn AerialReferenceSource> {
        match &self.trajectory {
            Some(t) => {
                let mut t = t.clone();
                t.reset();
                Box::new(t)
            }
            None => Box::new(BodyReference::new(self.scene.body(), home)),
        }
    }
}

/// The error of a scene field checked against the robot, with the scene's line.
fn at_field(text: &str, path: &Path, e: FieldError) -> SceneError {
    e.at(text, path)
}

/// What the command line (or Python) changes in a scene of any robot.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AnyOverrides {
    /// The seed of the noise.
    pub seed: Option<u64>,
    /// The duration (s).
    pub duration: Option<f64>,
    /// The engine.
    pub engine: Option<EngineKind>,
    /// The controller's kind (`dob-pd`, `dob-flc` or `dob-task`), the scene's inertia and
    /// gains kept.
    pub controller: Option<String>,
    /// A gains file of any robot ([`AnyGains::read_file`]), its keys over the scene's
    /// `[controller.gains]`.
    pub gains: Option<PathBuf>,
}

/// Reads the scene at `scene_path` for `robot` (loaded from `robot_path` and `data_path`),
/// applies `overrides` and checks everything a run needs before it starts: the scene
/// ([`AnyScene::parse`]), the tool frame, the tool trajectory's reach over the run, the start
/// state and the controller.
pub fn prepare_any(
    scene_path: &Path,
    robot: AerialRobot,
    robot_path: &Path,
    data_path: &Path,
    overrides: &AnyOverrides,
) -> anyhow::Result<AnyPrepared> {
    let text = crate::scene::Scene::read_text(scene_path)?;
    let mut scene = AnyScene::parse(&text, scene_path, robot.model.name())?;
    if let Some(s) = overrides.seed {
        scene.seed = s;
    }
    if let Some(d) = overrides.duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(anyhow!(
                "--duration {d}: must be a positive number of seconds"
            ));
        }
        scene.duration = d;
    }
    if let Some(e) = overrides.engine {
        scene.engine = e;
    }
    if let Some(c) = &overrides.controller {
        scene.controller = AnyControllerConfig::from_name(
            c,
            scene.controller.inertia(),
            scene.controller.gains().clone(),
        )
        .ok_or_else(|| {
            anyhow!(
                "controller `{c}`: robot `{}` flies one of {} (the controllers of any robot)",
                robot.model.name(),
                AnyControllerConfig::NAMES.join(", ")
            )
        })?;
    }
    let model = &robot.model;
    let nv = model.nv();
    let wind = match (&scene.wind, robot.wind) {
        (None, _) => None,
        (Some(w), Some(areas)) => Some(Wind::new(w.clone(), areas, scene.seed).map_err(|e| {
            anyhow::Error::from(at_field(
                &text,
                scene_path,
                FieldError::new("wind", e.to_string()),
            ))
        })?),
        (Some(_), None) => {
            return Err(at_field(
                &text,
                scene_path,
                FieldError::new(
                    "wind",
                    format!(
                        "robot `{}` has no wind areas: its robot data file {} gives no [wind] \
                         (area_1, area_2 in m^2, the effective areas of the wind force)",
                        model.name(),
                        data_path.display()
                    ),
                ),
            )
            .into());
        }
    };
    let tool = match scene.tool_frame() {
        None => None,
        Some(name) => {
            let Some(i) = model.frame_index(name) else {
                let frames: Vec<&str> = model.frames().iter().map(|f| f.name.as_str()).collect();
                return Err(at_field(
                    &text,
                    scene_path,
                    FieldError::new(
                        "tool.frame",
                        format!(
                            "robot `{}` has no frame `{name}` (its frames: {}); name one in \
                             [tool] frame",
                            model.name(),
                            frames.join(", ")
                        ),
                    ),
                )
                .into());
            };
            Some((i, name.to_owned()))
        }
    };
    // The arm's home is the controller's, read from one built at a hover start (a robot no
    // controller flies is refused here, before its gains are looked at).
    let start = hover_start(&robot)?;
    let home = start[6..].to_vec();
    // The gains, each source checked on the robot alone first, so that a fault is named at
    // its own line: the scene's `[controller.gains]`, then the gains file.
    check_gains(
        scene.controller.gains(),
        &robot,
        &start,
        scene.control_dt(),
        &text,
        scene_path,
        "controller.gains.",
    )?;
    if let Some(path) = &overrides.gains {
        let file = read_gains_file(path, &robot)?;
        let merged = scene.controller.gains().merged(&file);
        *scene.controller.gains_mut() = merged;
    }
    let (q0, trajectory) = match scene.body_start() {
        Some((position, yaw)) => {
            let mut q0 = vec![0.0; nv];
            q0[..3].copy_from_slice(&position);
            q0[3] = yaw;
            q0[6..].copy_from_slice(&home);
            (q0, None)
        }
        None => {
            let frame = tool
                .as_ref()
                .expect("a scene of tool waypoints has a tool frame")
                .0;
            let t = tool_trajectory(&scene, &robot, frame, &home)
                .map_err(|e| anyhow::Error::from(at_field(&text, scene_path, e)))?;
            (t.start().to_vec(), Some(t))
        }
    };
    let p = AnyPrepared {
        scene,
        scene_path: scene_path.to_path_buf(),
        robot: Arc::new(robot),
        robot_path: robot_path.to_path_buf(),
        data_path: data_path.to_path_buf(),
        q0,
        tool,
        trajectory,
        wind,
        gains_path: overrides.gains.clone(),
    };
    p.controller()?;
    Ok(p)
}

/// The start of a hover of `robot` at 1 m, level, at rest, the arm at home: the start state
/// the gains of [`hover_gains`] and the checks of [`read_gains_file`] are at.
fn hover_start(robot: &AerialRobot) -> anyhow::Result<Vec<f64>> {
    let nv = robot.model.nv();
    let mut q = vec![0.0; nv];
    q[2] = 1.0;
    let probe = AnyRobotController::new(robot, &q, &AnyRobotConfig::default(), 1e-3)
        .with_context(|| format!("the controller of robot `{}`", robot.model.name()))?;
    q[6..].copy_from_slice(probe.home());
    Ok(q)
}

/// Reads a gains file of any robot ([`AnyGains::read_file`]) and checks it on `robot` alone
/// (its `robot` key, its names and values), a fault named with the file's line.
pub fn read_gains_file(path: &Path, robot: &AerialRobot) -> anyhow::Result<AnyGains> {
    let (file, text) = AnyGains::read_file(path)?;
    check_gains(&file, robot, &hover_start(robot)?, 1e-3, &text, path, "")?;
    Ok(file)
}

/// The gains per coordinate (by name) of the controller of `robot` with `gains` over the
/// model's defaults, at the hover start (level, the arm at home; the nominal inertia is the
/// mass matrix's diagonal there), and its damping ratio: what `uam robot` prints.
pub fn hover_gains(
    robot: &AerialRobot,
    gains: &AnyGains,
) -> anyhow::Result<(BTreeMap<String, CoordinateGains>, f64)> {
    let mut config = AnyRobotConfig::default();
    gains.apply(&mut config);
    let c = AnyRobotController::new(robot, &hover_start(robot)?, &config, 1e-3)
        .with_context(|| format!("the controller of robot `{}`", robot.model.name()))?;
    Ok((
        coordinate_gains(&c, robot.model.coordinates().names()),
        config.damping,
    ))
}

/// DOb-Task's task bandwidths, where `outer` is its law.
fn task_bandwidth(outer: &OuterLaw) -> Option<TaskBandwidth> {
    match outer {
        OuterLaw::Task(o) => Some(TaskBandwidth {
            position: o.position_bandwidth,
            orientation: o.orientation_bandwidth,
        }),
        OuterLaw::Joint | OuterLaw::Fuzzy => None,
    }
}

/// The gains of controller `c` per coordinate of `names` (the model's, in order).
fn coordinate_gains(c: &AnyRobotController, names: &[String]) -> BTreeMap<String, CoordinateGains> {
    let (kp, kd) = c.gains();
    let (w, g) = c.bandwidths();
    let m = c.nominal_inertia();
    names
        .iter()
        .enumerate()
        .map(|(i, n)| {
            (
                n.clone(),
                CoordinateGains {
                    loop_bandwidth: w[i],
                    observer_bandwidth: g[i],
                    nominal_inertia: m[i],
                    kp: kp[i],
                    kd: kd[i],
                    max_acceleration: c.fuzzy_loops().map(|f| f.max_acceleration(i)),
                },
            )
        })
        .collect()
}

/// Checks the gains `gains` (of the text `text` at `path`, its keys under `prefix` there) on
/// `robot`: the robot they name, and a controller built with them at `q0`, whose check of the
/// names against the robot's coordinates
/// ([`uam_control::any_robot::NamedBandwidths::resolve`]) and of the values is the one check.
fn check_gains(
    gains: &AnyGains,
    robot: &AerialRobot,
    q0: &[f64],
    dt: f64,
    text: &str,
    path: &Path,
    prefix: &str,
) -> anyhow::Result<()> {
    let at = |field: &str, message: String| -> anyhow::Error {
        at_field(
            text,
            path,
            FieldError::new(format!("{prefix}{field}"), message),
        )
        .into()
    };
    gains
        .check_robot(robot.model.name())
        .map_err(|e| at(&e.field, e.message))?;
    if let Some(t) = &gains.task {
        t.check().map_err(|e| at(&e.field, e.message))?;
    }
    // The fuzzy loops resolve every table of names (DOb-FLC's `max_acceleration` too).
    let mut config = AnyRobotConfig {
        outer: OuterLaw::Fuzzy,
        ..AnyRobotConfig::default()
    };
    gains.apply(&mut config);
    // Only the gains' own keys are located in the gains' text (a fault of the robot is not
    // the gains').
    let gains_key = |f: &str| {
        [
            "loop_bandwidth.",
            "observer_bandwidth.",
            "max_acceleration.",
            "task.",
        ]
        .iter()
        .any(|k| f.starts_with(k))
            || f == "damping"
    };
    match AnyRobotController::new(robot, q0, &config, dt) {
        Err(ControlError::InvalidConfig { field, detail }) if gains_key(&field) => {
            Err(at(&field, detail))
        }
        Err(e) => Err(anyhow::Error::from(e)
            .context(format!("the controller of robot `{}`", robot.model.name()))),
        Ok(_) => Ok(()),
    }
}

/// The tool trajectory of a scene of tool waypoints on `robot` (frame `frame`, the arm's
/// `home` the posture the first waypoint's solution is nearest), checked over the run's
/// duration at its control period, its base above `limits.min_altitude`.
fn tool_trajectory(
    scene: &AnyScene,
    robot: &AerialRobot,
    frame: usize,
    home: &[f64],
) -> Result<ToolTrajectory, FieldError> {
    let task = TaskTrajectory::new(scene.waypoints.clone())?;
    let mut posture = vec![0.0; robot.model.nv()];
    posture[6..].copy_from_slice(home);
    let mut t = ToolTrajectory::new(Arc::new(robot.model.clone()), frame, task, &posture)?;
    if let Some(p) = &scene.path {
        t = t.with_path(TaskPath::new(&p.segment)?)?;
    }
    t.check(
        scene.tool_horizon(),
        scene.control_dt(),
        scene.limits.min_altitude,
        &mut crate::pre_run::watcher("the tool trajectory's reachability check"),
    )?;
    Ok(t)
}

/// The CSV's columns for `robot`, with the tool frame's where `tool` and the wind force's
/// where `wind` (see the module docs).
pub fn columns(robot: &AerialRobot, tool: bool, wind: bool) -> Vec<String> {
    let names = robot.model.coordinates().names();
    let mut out = vec!["t".to_string()];
    for n in names {
        out.push(n.clone());
        out.push(format!("{n}_ref"));
        out.push(format!("{n}_dot"));
    }
    out.extend((0..robot.rotors.len()).map(|i| format!("thrust_{i}")));
    out.extend(names[6..].iter().map(|n| format!("effort_{n}")));
    if tool {
        for suffix in ["", "_ref"] {
            out.extend(["x", "y", "z"].map(|a| format!("tool_{a}{suffix}")));
        }
    }
    if wind {
        out.extend(["x", "y", "z"].map(|a| format!("wind_{a}")));
    }
    out
}

/// One coordinate's tracking error over the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoordinateError {
    /// RMS over every control period (m, rad, or the joint's unit).
    pub rms: f64,
    /// Largest |error|.
    pub max: f64,
}

/// DOb-Task's bandwidths in a run of any robot (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TaskBandwidth {
    /// The tool frame's position rows.
    pub position: f64,
    /// Its orientation rows.
    pub orientation: f64,
}

/// One coordinate's gains in a run of any robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoordinateGains {
    /// The PD loop's closed-loop bandwidth `w` (rad/s).
    pub loop_bandwidth: f64,
    /// The disturbance observer's filter bandwidth (rad/s).
    pub observer_bandwidth: f64,
    /// The nominal inertia `M_n` (kg, kg m^2), the diagonal of the mass matrix at the start.
    pub nominal_inertia: f64,
    /// `M_n w^2` (N/m, N m/rad).
    pub kp: f64,
    /// `2 zeta M_n w` (N s/m, N m s/rad); for `dob-flc`, `kp` and `kd` are its small-signal
    /// slopes about zero error.
    pub kd: f64,
    /// DOb-FLC's largest acceleration (m/s^2, rad/s^2; `dob-flc` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_acceleration: Option<f64>,
}

/// The tool frame's tracking error over the run (every control period, from the start).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToolError {
    /// The frame's name.
    pub frame: String,
    /// RMS of the length of its position error (m).
    pub position_rms: f64,
    /// Largest length of its position error (m).
    pub position_max: f64,
    /// RMS of the angle of the rotation from its reference orientation to its orientation
    /// (rad).
    pub orientation_rms: f64,
    /// Largest such angle (rad).
    pub orientation_max: f64,
}

/// `summary.json` of a run of any robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnySummary {
    /// The scene's name.
    pub scene: String,
    /// The robot's name (its URDF's).
    pub robot: String,
    /// Its URDF.
    pub robot_path: String,
    /// Its robot data file.
    pub data_path: String,
    /// `analytic` or `rapier`.
    pub engine: String,
    /// The controller (`dob-pd`, `dob-flc`, `dob-task`).
    pub controller: String,
    /// The seed of the noise.
    pub seed: u64,
    /// Duration asked for (s).
    pub duration_s: f64,
    /// The model's coordinates, in order.
    pub coordinates: Vec<String>,
    /// Rotors.
    pub rotors: usize,
    /// How the run ended.
    pub stop: Stop,
    /// Whether it reached its duration.
    pub complete: bool,
    /// Control periods run.
    pub periods: u64,
    /// Rows of `timeseries.csv`.
    pub frames_logged: u64,
    /// Per coordinate (by name): its tracking error against the reference (roll and pitch
    /// against level).
    pub errors: BTreeMap<String, CoordinateError>,
    /// Per coordinate (by name): the gains the controller flew (the model's defaults with the
    /// scene's and the gains file's entries over them).
    pub gains: BTreeMap<String, CoordinateGains>,
    /// The PD loops' damping ratio.
    pub damping: f64,
    /// DOb-Task's bandwidths of the tool frame's rows (rad/s; `dob-task` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task_bandwidth: Option<TaskBandwidth>,
    /// The tool frame's tracking error, where the scene has a tool frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tool: Option<ToolError>,
    /// Control periods in which the rotors could not give the wrench asked for.
    pub thrust_saturated_periods: u64,
    /// Wall-clock time of the loop (s).
    pub wall_time_s: f64,
    /// Simulated over wall-clock time (null when too short to measure).
    pub real_time_factor: Option<f64>,
    /// The files written.
    pub files: Vec<String>,
}

/// A run of any robot written into its folder.
#[derive(Debug, Clone)]
pub struct AnyFinished {
    /// `summary.json` as written.
    pub summary: AnySummary,
}

/// The tool frame's placement and error, every control period.
struct ToolMeter<'a> {
    robot: &'a AerialRobot,
    frame: usize,
    data: Data,
    /// The last period's position and its reference (m).
    position: [Vector3<f64>; 2],
    sum_sq: [f64; 2],
    max: [f64; 2],
    periods: u64,
}

impl ToolMeter<'_> {
    fn placement(&mut self, q: &[f64]) -> (Vector3<f64>, Matrix3<f64>) {
        forward_kinematics(&self.robot.model, &mut self.data, q);
        let t = frame_placement(&self.robot.model, &self.data, self.frame);
        (t.p, t.r)
    }

    fn period(&mut self, q: &[f64], q_ref: &[f64]) {
        let (p, r) = self.placement(q);
        let (p_ref, r_ref) = self.placement(q_ref);
        let e = [(p_ref - p).norm(), rotation_angle(&(r_ref.transpose() * r))];
        for k in 0..2 {
            self.sum_sq[k] += e[k] * e[k];
            self.max[k] = self.max[k].max(e[k]);
        }
        self.position = [p, p_ref];
        self.periods += 1;
    }

    fn error(&self, name: &str) -> ToolError {
        let n = self.periods.max(1) as f64;
        ToolError {
            frame: name.to_owned(),
            position_rms: (self.sum_sq[0] / n).sqrt(),
            position_max: self.max[0],
            orientation_rms: (self.sum_sq[1] / n).sqrt(),
            orientation_max: self.max[1],
        }
    }
}

/// The angle of rotation `r` (rad, in [0, pi]): the length of its rotation vector.
fn rotation_angle(r: &Matrix3<f64>) -> f64 {
    uam_model::math::rotation_log(r).norm()
}

/// The CSV streamed; the caller's observer asked for progress and stops.
struct Sink<'a> {
    csv: Option<timeseries::Writer>,
    row: Vec<f64>,
    /// Whether the rows carry the wind force.
    wind: bool,
    tool: Option<ToolMeter<'a>>,
    extra: &'a mut dyn FolderObserver,
    failure: Option<String>,
    /// Control periods begun (the latest period's index + 1): a frame's `step`.
    periods: u64,
}

impl AerialObserver for Sink<'_> {
    fn period(&mut self, _time: f64, q: &[f64], q_ref: &[f64]) {
        if let Some(m) = &mut self.tool {
            m.period(q, q_ref);
        }
        self.periods += 1;
    }

    fn frame(&mut self, f: &AerialFrame<'_>) {
        self.row.clear();
        self.row.push(f.time);
        for i in 0..f.q.len() {
            self.row.extend([f.q[i], f.q_ref[i], f.qd[i]]);
        }
        self.row.extend_from_slice(f.thrusts);
        self.row.extend_from_slice(f.efforts);
        if let Some(m) = &self.tool {
            self.row
                .extend(m.position.iter().flat_map(|p| p.iter().copied()));
        }
        if self.wind {
            self.row.extend(f.wind.iter().copied());
        }
        if let Some(csv) = &mut self.csv
            && let Err(e) = csv.write_values(&self.row)
        {
            self.failure.get_or_insert(format!("{e:#}"));
        }
        // Its step: the control period's index, as the paper run's recording has it.
        let tool = self.tool.as_ref().map(|m| &m.position);
        self.extra
            .aerial_frame(self.periods.saturating_sub(1), f, tool);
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

/// Runs `p` with its outputs in `dir` (locked under `command_line`): `timeseries.csv`
/// streamed, then `summary.json` whatever the end, then (with `[outputs] plots` and a whole
/// CSV) the figures, `summary.json` rewritten to list them. `extra` gets the progress and is asked
/// whether to stop, and each frame after the CSV has it (`FolderObserver::aerial_frame`: a
/// recording).
pub fn run_any_into(
    p: &AnyPrepared,
    dir: &Path,
    command_line: &str,
    extra: &mut dyn FolderObserver,
) -> Result<AnyFinished, FolderError> {
    let controller = p.controller()?;
    let mut engine = p.engine()?;
    let _lock = output::lock_folder(dir, command_line)?;
    output::prepare_run_dir(dir)?;
    let csv_path = dir.join(TIMESERIES_FILE);
    extra.begin(dir)?;
    let csv = timeseries::Writer::create_columns(&csv_path, &p.columns())?;
    let (mut summary, mut failed, record_error) =
        fly(p, controller, engine.as_mut(), Some(csv), extra);
    summary.files = vec![TIMESERIES_FILE.to_string(), SUMMARY_FILE.to_string()];
    let write_summary = |s: &AnySummary| {
        serde_json::to_string_pretty(s)
            .map_err(anyhow::Error::from)
            .and_then(|text| output::write_atomic(&dir.join(SUMMARY_FILE), text.as_bytes()))
    };
    let written = write_summary(&summary);
    if let Err(e) = &written {
        failed.push(format!("{e:#}"));
    }
    // The figures need the summary's room and a whole CSV, as the paper run's do.
    if p.scene.outputs.plots && summary.frames_logged > 0 && written.is_ok() && failed.is_empty() {
        let title = format!(
            "{} ({}, {}, {})",
            p.scene.name, summary.robot, summary.controller, summary.engine
        );
        match crate::any_plots::draw_any(
            dir,
            &csv_path,
            &p.robot,
            p.tool.is_some(),
            &title,
            crate::run_folder::PLOT_POINTS,
        ) {
            Ok(drawn) => {
                summary.files.extend(
                    drawn
                        .iter()
                        .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().to_string())),
                );
                if let Err(e) = write_summary(&summary) {
                    failed.push(format!("{e:#}"));
                }
            }
            Err(e) => failed.push(format!("plots: {e:#}")),
        }
    }
    failed.extend(record_error);
    crate::run_folder::kept_outputs(&failed, written.is_ok(), dir)?;
    Ok(AnyFinished { summary })
}

/// Runs `p` without a folder (no file written, `files` empty): its summary, for a batch of
/// runs that keeps only their figures (`uam study` of any robot). `extra` is asked whether
/// to stop, as in [`run_any_into`].
pub fn run_any_quiet(
    p: &AnyPrepared,
    extra: &mut dyn FolderObserver,
) -> anyhow::Result<AnySummary> {
    let controller = p.controller()?;
    let mut engine = p.engine()?;
    let (summary, mut failed, record_error) = fly(p, controller, engine.as_mut(), None, extra);
    failed.extend(record_error);
    match failed.first() {
        Some(why) => Err(anyhow!("{why}")),
        None => Ok(summary),
    }
}

impl AnyPrepared {
    /// The loop's settings of the run: duration, control period, noise and its seed, the
    /// divergence limits, the wind at its start, the rows' rate.
    pub fn run_config(&self) -> AerialRunConfig {
        AerialRunConfig {
            duration: self.scene.duration,
            control_dt: self.scene.control_dt(),
            noise: self.scene.noise,
            seed: self.scene.seed,
            limits: self.scene.limits,
            wind: self.wind.clone(),
            log_every: self.scene.log_every(),
        }
    }

    /// The engine at the start.
    pub fn engine(&self) -> anyhow::Result<Box<dyn AerialEngine>> {
        let physics = &self.scene.physics;
        Ok(match self.scene.engine {
            EngineKind::Analytic => Box::new(
                AnalyticAerial::new(Arc::clone(&self.robot), &self.q0, physics)
                    .map_err(anyhow::Error::from)?,
            ),
            EngineKind::Rapier => Box::new(
                RapierAerial::new(&self.robot, &self.q0, physics, false)
                    .map_err(anyhow::Error::from)?,
            ),
        })
    }
}

/// Flies `p` with `controller` on `engine`, the rows streamed into `csv` where given: the
/// summary (`files` empty) and what failed on the way (the CSV's or the observer's faults).
fn fly(
    p: &AnyPrepared,
    mut controller: AnyRobotController,
    engine: &mut dyn AerialEngine,
    csv: Option<timeseries::Writer>,
    extra: &mut dyn FolderObserver,
) -> (AnySummary, Vec<String>, Option<String>) {
    let mut sink = Sink {
        csv,
        row: Vec::with_capacity(p.columns().len()),
        wind: p.wind.is_some(),
        tool: p.tool.as_ref().map(|(frame, _)| ToolMeter {
            robot: &p.robot,
            frame: *frame,
            data: p.robot.model.data(),
            position: [Vector3::zeros(); 2],
            sum_sq: [0.0; 2],
            max: [0.0; 2],
            periods: 0,
        }),
        extra,
        failure: None,
        periods: 0,
    };
    let config = p.run_config();
    let nv = p.robot.model.nv();
    let start = Instant::now();
    let mut reference = p.reference(controller.home());
    let out: AerialRunOutput = run_aerial(
        engine,
        &mut controller,
        reference.as_mut(),
        nv,
        &config,
        &mut sink,
    );
    let wall = start.elapsed().as_secs_f64();
    sink.extra.run_ended();
    let mut failed: Vec<String> = sink.failure.take().into_iter().collect();
    if let Some(csv) = sink.csv.take()
        && let Err(e) = csv.finish()
    {
        let why = format!("{e:#}");
        if !failed.contains(&why) {
            failed.push(why);
        }
    }
    // The recording's failure is noted after the figures, which do not need it (as the paper
    // run's).
    let record_error = sink
        .extra
        .finish()
        .map(|e| format!("recording failed: {e}"));
    let names = p.robot.model.coordinates().names();
    let sim_time = out.periods as f64 * config.control_dt;
    let summary = AnySummary {
        scene: p.scene.name.clone(),
        robot: p.robot.model.name().to_owned(),
        robot_path: p.robot_path.display().to_string(),
        data_path: p.data_path.display().to_string(),
        engine: p.scene.engine.name().to_owned(),
        controller: p.scene.controller.name().into(),
        seed: p.scene.seed,
        duration_s: p.scene.duration,
        coordinates: names.to_vec(),
        rotors: p.robot.rotors.len(),
        complete: out.stop.is_complete(),
        stop: out.stop.clone(),
        periods: out.periods,
        frames_logged: out.frames_logged,
        errors: names
            .iter()
            .zip(out.rms_error.iter().zip(&out.max_error))
            .map(|(n, (&rms, &max))| (n.clone(), CoordinateError { rms, max }))
            .collect(),
        gains: coordinate_gains(&controller, names),
        damping: p.controller_config().damping,
        task_bandwidth: task_bandwidth(&p.controller_config().outer),
        tool: sink
            .tool
            .as_ref()
            .zip(p.tool.as_ref())
            .map(|(m, (_, name))| m.error(name)),
        thrust_saturated_periods: out.saturated_periods,
        wall_time_s: wall,
        real_time_factor: (wall > 1e-6)
            .then(|| sim_time / wall)
            .filter(|r| r.is_finite()),
        files: Vec::new(),
    };
    (summary, failed, record_error)
}
