//! The scene of any robot ([`AnyScene`]), flown by `uam run SCENE --robot URDF` on a robot
//! that is not the paper's closed-form robot (`crate::any_run`). Its reference is one of:
//!
//! - body waypoints (`[[body_waypoints]]`: the base's position and yaw by minimum jerk, the
//!   arm held at its home): the scene names nothing robot-specific, so any robot flies it;
//! - tool waypoints and a tool path after them (`[[waypoints]]`, `[path]`, the paper scenes'
//!   keys and checks) of the frame `[tool] frame`, through the numerical inverse kinematics
//!   with the body level (`uam_control::any_robot::ToolTrajectory`), every sample of the run
//!   checked reachable on the robot before it starts.
//!
//! The controller is DOb-PD (`dob-pd`) or DOb-Task (`dob-task`, the task-space law on the tool
//! frame) for any robot, with the diagonal or the full nominal inertia (`inertia`).
//!
//! The keys of the paper's scenes that only the paper robot can fly (its 8-coordinate start
//! state, gains, the gripper, payload and stands, force tasks, actuator models, onboard
//! sensing, randomization) are refused on such a robot by [`refuse_paper_keys`], the one
//! check of them, naming the key and the robot, before the schema is read.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use uam_control::trajectory::Waypoint;
use uam_model::sensors::NoiseConfig;
use uam_model::wind::WindConfig;
use uam_sim::aerial_run::BodyWaypoint;
use uam_sim::config::PhysicsConfig;
use uam_sim::run_types::DivergenceLimits;

use super::{EngineKind, FieldError, PathConfig, SceneError, locate, toml_error};

/// The keys of a paper scene that a robot other than the paper's cannot fly, with what each
/// is (dotted where only a key below a table is the paper's).
const PAPER_ONLY: &[(&str, &str)] = &[
    (
        "robot",
        "the scene's robot file (name the robot with --robot)",
    ),
    ("initial.q", "the paper robot's 8-coordinate start state"),
    ("initial.gripper", "the paper robot's gripper at the start"),
    ("gripper", "the paper robot's gripper servo"),
    ("gripper_events", "the paper robot's gripper commands"),
    ("payload", "a payload grasped by the paper robot's gripper"),
    ("stands", "stands of the paper robot's grasp"),
    ("force", "a force task at the paper robot's tool"),
    ("force_sensor", "the paper robot's wrist force sensor"),
    ("actuator_loss", "the paper robot's actuator-loss events"),
    ("actuators", "the paper robot's actuator dynamics"),
    ("command_delay", "the paper robot's actuator command delay"),
    ("motor_time_constant", "the paper robot's motor lag"),
    ("sensing", "the paper robot's sensing model"),
    ("sensors", "the paper robot's onboard sensors"),
    ("estimator", "the paper robot's onboard estimator"),
    (
        "randomize",
        "domain randomization of the paper robot's scene",
    ),
    (
        "outputs.transform_rate",
        "the paper robot's Rerun transforms",
    ),
    (
        "outputs.disturbance",
        "the paper robot's true lumped disturbance",
    ),
];

/// The keys of `[controller]` a scene of any robot may set besides `type`.
const CONTROLLER_KEYS: &[&str] = &["inertia", "gains"];

/// The inertia the controller's inner loop turns accelerations into forces with.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InertiaConfig {
    /// The diagonal of the mass matrix at the start (the default).
    #[default]
    Diagonal,
    /// The full model at the measured state.
    Full,
}

impl InertiaConfig {
    /// The controller's setting.
    pub fn nominal(self) -> uam_control::any_robot::Nominal {
        match self {
            Self::Diagonal => uam_control::any_robot::Nominal::Diagonal,
            Self::Full => uam_control::any_robot::Nominal::Full,
        }
    }
}

/// The gains of any robot's controller, keyed by coordinate group (`position`, `attitude`,
/// `joints`) or by the coordinate's name (`uam robot` lists them): a scene's
/// `[controller.gains]` table, or a gains file of the same keys at its top level
/// (`uam run --gains FILE`, [`AnyGains::read_file`]). A key the robot has no coordinate of is
/// refused, naming it, when the controller is built
/// (`uam_control::any_robot::gains::NamedBandwidths::resolve`, the one check of the names).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct AnyGains {
    /// The robot these gains are for (its URDF name; optional): a run of another robot is
    /// refused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    /// Damping ratio of every PD loop (default 1, critical).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// Closed-loop bandwidths of the PD loops (rad/s), over the defaults (position 3,
    /// attitude 15, joints 10).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub loop_bandwidth: BTreeMap<String, f64>,
    /// Bandwidths of the disturbance observer's filters (rad/s), over the defaults
    /// (position 25, attitude 40, joints 40).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub observer_bandwidth: BTreeMap<String, f64>,
    /// DOb-Task's task-space bandwidths (rad/s), over its defaults (position 3, orientation
    /// 4); read by `dob-task` only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task: Option<TaskGains>,
    /// DOb-FLC's largest accelerations (m/s^2, rad/s^2), over its defaults (position 4,
    /// attitude 80, joints 60); read by `dob-flc` only.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub max_acceleration: BTreeMap<String, f64>,
}

/// DOb-Task's bandwidths of the tool frame's rows (rad/s).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct TaskGains {
    /// The position rows' closed-loop bandwidth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// The orientation rows' closed-loop bandwidth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientation: Option<f64>,
}

impl TaskGains {
    /// `options` with these bandwidths on them.
    pub fn apply(&self, options: &mut uam_control::any_robot::TaskOptions) {
        if let Some(w) = self.position {
            options.position_bandwidth = w;
        }
        if let Some(w) = self.orientation {
            options.orientation_bandwidth = w;
        }
    }

    /// These bandwidths checked by the task law's own check (`TaskOptions::check`), a bad one
    /// named as its key here (`task.position`, `task.orientation`).
    pub fn check(&self) -> Result<(), FieldError> {
        let mut o = uam_control::any_robot::TaskOptions::new(0);
        self.apply(&mut o);
        o.check().map_err(|e| {
            let (field, detail) = match e {
                uam_control::error::ControlError::InvalidConfig { field, detail } => {
                    (field, detail)
                }
                other => (String::new(), other.to_string()),
            };
            let key = match field.as_str() {
                "outer.position_bandwidth" => "task.position",
                "outer.orientation_bandwidth" => "task.orientation",
                _ => "task",
            };
            FieldError::new(key, format!("{detail} (rad/s)"))
        })
    }
}

impl AnyGains {
    /// Reads and parses a gains file of any robot (the keys of [`AnyGains`] at its top level),
    /// a fault named with the file's line.
    pub fn read_file(path: &Path) -> Result<(Self, String), SceneError> {
        let text = super::Scene::read_text(path)?;
        if toml::from_str::<toml::Table>(&text).is_ok_and(|t| t.contains_key("controller")) {
            return Err(SceneError::at_field(
                &text,
                path,
                "controller",
                "a [controller] table is a gains file of the paper robot's controllers (as \
                 `uam tune` writes); a gains file of any other robot holds its bandwidths \
                 keyed by coordinate group or name at its top level: [loop_bandwidth], \
                 [observer_bandwidth], [max_acceleration], [task], damping, robot",
            ));
        }
        let gains: AnyGains = toml::from_str(&text).map_err(|e| {
            let (line, message) = toml_error(&text, &e);
            SceneError {
                path: path.to_path_buf(),
                line,
                message,
            }
        })?;
        Ok((gains, text))
    }

    /// These gains as a gains file's text (what [`Self::read_file`] reads back).
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// These gains with `over`'s entries on top (each key of `over` replaces this one's).
    pub fn merged(&self, over: &AnyGains) -> AnyGains {
        let mut out = self.clone();
        if over.robot.is_some() {
            out.robot.clone_from(&over.robot);
        }
        if over.damping.is_some() {
            out.damping = over.damping;
        }
        out.loop_bandwidth.extend(over.loop_bandwidth.clone());
        out.observer_bandwidth
            .extend(over.observer_bandwidth.clone());
        out.max_acceleration.extend(over.max_acceleration.clone());
        if let Some(t) = over.task {
            let mut merged = out.task.unwrap_or_default();
            merged.position = t.position.or(merged.position);
            merged.orientation = t.orientation.or(merged.orientation);
            out.task = Some(merged);
        }
        out
    }

    /// The robot name check: `robot`, where the gains name one, must be `name`.
    pub fn check_robot(&self, name: &str) -> Result<(), FieldError> {
        match &self.robot {
            Some(r) if r != name => Err(FieldError::new(
                "robot",
                format!("these gains are robot `{r}`'s, and the run flies robot `{name}`"),
            )),
            _ => Ok(()),
        }
    }

    /// The controller's settings: `base` with these gains on it.
    pub fn apply(&self, base: &mut uam_control::any_robot::AnyRobotConfig) {
        use uam_control::any_robot::NamedBandwidths;
        let named = |m: &BTreeMap<String, f64>| {
            NamedBandwidths(m.iter().map(|(k, v)| (k.clone(), *v)).collect())
        };
        if let Some(d) = self.damping {
            base.damping = d;
        }
        base.loop_by_name = named(&self.loop_bandwidth);
        base.observer_by_name = named(&self.observer_bandwidth);
        base.max_acceleration_by_name = named(&self.max_acceleration);
        if let (Some(t), uam_control::any_robot::OuterLaw::Task(options)) =
            (&self.task, &mut base.outer)
        {
            t.apply(options);
        }
    }
}

/// The controller of any robot (`uam_control::any_robot`), its gains following from the
/// model's inertia ([`AnyGains`] over them by group or coordinate).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum AnyControllerConfig {
    /// DOb-PD: a PD per coordinate toward the coordinate reference.
    DobPd {
        /// The inner loop's nominal inertia.
        #[serde(default)]
        inertia: InertiaConfig,
        /// Gains over the model's defaults.
        #[serde(default)]
        gains: AnyGains,
    },
    /// DOb-FLC: the paper's fuzzy logic controller per coordinate toward the coordinate
    /// reference, scaled so its small-signal slopes are DOb-PD's of the same bandwidths, its
    /// output saturating at the gains' `max_acceleration`.
    DobFlc {
        /// The inner loop's nominal inertia.
        #[serde(default)]
        inertia: InertiaConfig,
        /// Gains over the model's defaults.
        #[serde(default)]
        gains: AnyGains,
    },
    /// DOb-Task: the tool frame's pose (`[tool] frame`) through the whole robot's Jacobian,
    /// the redundancy to the arm's home in its null space, within the joint limits.
    DobTask {
        /// The inner loop's nominal inertia.
        #[serde(default)]
        inertia: InertiaConfig,
        /// Gains over the model's defaults.
        #[serde(default)]
        gains: AnyGains,
    },
}

impl AnyControllerConfig {
    /// The names of the controllers of any robot, as a scene's `type` writes them.
    pub const NAMES: [&'static str; 3] = ["dob-pd", "dob-flc", "dob-task"];

    /// The controller named `name` ([`Self::NAMES`]: the scene's `type`, `--controller`,
    /// Python's `controller`) with the nominal inertia `inertia` and the gains `gains`;
    /// `None` for another name.
    pub fn from_name(name: &str, inertia: InertiaConfig, gains: AnyGains) -> Option<Self> {
        match name {
            "dob-pd" => Some(Self::DobPd { inertia, gains }),
            "dob-flc" => Some(Self::DobFlc { inertia, gains }),
            "dob-task" => Some(Self::DobTask { inertia, gains }),
            _ => None,
        }
    }

    /// Its name (`dob-pd`, `dob-flc`, `dob-task`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::DobPd { .. } => "dob-pd",
            Self::DobFlc { .. } => "dob-flc",
            Self::DobTask { .. } => "dob-task",
        }
    }

    /// Its nominal inertia.
    pub fn inertia(&self) -> InertiaConfig {
        match *self {
            Self::DobPd { inertia, .. }
            | Self::DobFlc { inertia, .. }
            | Self::DobTask { inertia, .. } => inertia,
        }
    }

    /// Its gains over the model's defaults.
    pub fn gains(&self) -> &AnyGains {
        match self {
            Self::DobPd { gains, .. }
            | Self::DobFlc { gains, .. }
            | Self::DobTask { gains, .. } => gains,
        }
    }

    /// Its gains, to change.
    pub fn gains_mut(&mut self) -> &mut AnyGains {
        match self {
            Self::DobPd { gains, .. }
            | Self::DobFlc { gains, .. }
            | Self::DobTask { gains, .. } => gains,
        }
    }
}

/// The frame a scene's tool reference, DOb-Task and the tool's metrics are of.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct ToolConfig {
    /// A frame of the robot (a URDF link's name).
    #[serde(default = "default_tool_frame")]
    pub frame: String,
}

/// The tool frame where a scene names none: the bundled robots' `tool_frame`.
pub const DEFAULT_TOOL_FRAME: &str = "tool_frame";

fn default_tool_frame() -> String {
    DEFAULT_TOOL_FRAME.to_owned()
}

/// The start: where the base is, at rest, level, the arm at its home.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct AnyInitial {
    /// Position of the base origin (m, world); default the first body waypoint's.
    #[serde(default)]
    pub position: Option<[f64; 3]>,
    /// Yaw (rad); default the first body waypoint's.
    #[serde(default)]
    pub yaw: Option<f64>,
}

/// A body waypoint as the scene writes it.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodyWaypointConfig {
    /// Time (s).
    pub time: f64,
    /// Position of the base origin (m, world).
    pub position: [f64; 3],
    /// Yaw (rad).
    #[serde(default)]
    pub yaw: f64,
}

/// Output settings of a run of any robot.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AnyOutputs {
    /// Rate of the CSV's rows (Hz).
    #[serde(default = "default_log_rate")]
    pub log_rate: f64,
    /// Whether `uam run` draws the PNG figures of the run (`crate::any_plots`).
    #[serde(default = "super::default_true")]
    pub plots: bool,
}

fn default_log_rate() -> f64 {
    100.0
}

impl Default for AnyOutputs {
    fn default() -> Self {
        Self {
            log_rate: default_log_rate(),
            plots: true,
        }
    }
}

fn default_control_rate() -> f64 {
    1000.0
}

/// A scene of any robot (see the module docs).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AnyScene {
    /// Short name: one line of at most [`super::MAX_NAME_CHARS`] characters.
    pub name: String,
    /// What the scene is about.
    #[serde(default)]
    pub description: String,
    /// Simulated time (s).
    pub duration: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// `rapier` or `analytic`.
    pub engine: EngineKind,
    /// Sensing and control rate (Hz).
    #[serde(default = "default_control_rate")]
    pub control_rate: f64,
    /// Engine settings (the step; Rapier's solver settings).
    #[serde(default)]
    pub physics: PhysicsConfig,
    /// The start.
    #[serde(default)]
    pub initial: AnyInitial,
    /// The controller.
    pub controller: AnyControllerConfig,
    /// Measurement noise on every coordinate and rate.
    #[serde(default = "no_noise")]
    pub noise: NoiseConfig,
    /// The wind on the base (the paper scenes' `[wind]`, on the robot data file's `[wind]`
    /// areas; none by default).
    #[serde(default)]
    pub wind: Option<WindConfig>,
    /// Body waypoints (times increasing from >= 0); either these or tool waypoints.
    #[serde(default)]
    pub body_waypoints: Vec<BodyWaypointConfig>,
    /// Tool waypoints of the tool frame: position and ZYX Euler angles (checked as a paper
    /// scene's, `super::validate::validate_tool_reference`); either these or body waypoints.
    #[serde(default)]
    pub waypoints: Vec<Waypoint>,
    /// A tool path flown after the tool waypoints.
    #[serde(default)]
    pub path: Option<PathConfig>,
    /// The tool frame (default [`DEFAULT_TOOL_FRAME`] where the scene uses one).
    #[serde(default)]
    pub tool: Option<ToolConfig>,
    /// When a run counts as diverged.
    #[serde(default)]
    pub limits: DivergenceLimits,
    /// Outputs.
    #[serde(default)]
    pub outputs: AnyOutputs,
}

fn no_noise() -> NoiseConfig {
    NoiseConfig::NONE
}

/// Whether a scene text is a scene of any robot whatever the robot: it has `body_waypoints`
/// or a `[tool]` frame (the paper's scenes have neither; a scene of tool waypoints for another
/// robot names its frame, so that without `--robot` the paper robot's generic model reports
/// that frame missing rather than the paper's schema an unknown key).
pub fn is_any_robot_scene(text: &str) -> bool {
    toml::from_str::<toml::Table>(text)
        .is_ok_and(|t| t.contains_key("body_waypoints") || t.contains_key("tool"))
}

/// Refuses the keys of [`PAPER_ONLY`] in a scene text for robot `robot` (its name), the first
/// one found named with its line. A text that is not TOML passes (the schema reports it).
pub fn refuse_paper_keys(text: &str, path: &Path, robot: &str) -> Result<(), SceneError> {
    let Ok(doc) = toml::from_str::<toml::Table>(text) else {
        return Ok(());
    };
    let has = |key: &str| {
        let mut parts = key.split('.');
        let first = parts.next().expect("a key");
        let mut v = doc.get(first);
        for p in parts {
            v = v.and_then(|v| v.as_table()).and_then(|t| t.get(p));
        }
        v.is_some()
    };
    let mut found: Vec<(String, &str)> = PAPER_ONLY
        .iter()
        .filter(|(k, _)| has(k))
        .map(|(k, what)| (k.to_string(), *what))
        .collect();
    if let Some(t) = doc.get("controller").and_then(|c| c.as_table())
        && let Some(k) = t
            .keys()
            .find(|k| k.as_str() != "type" && !CONTROLLER_KEYS.contains(&k.as_str()))
    {
        found.push((
            format!("controller.{k}"),
            "a setting of the paper robot's controllers",
        ));
    }
    let Some((key, what)) = found
        .into_iter()
        .min_by_key(|(k, _)| locate(text, k).unwrap_or(usize::MAX))
    else {
        return Ok(());
    };
    Err(SceneError::at_field(
        text,
        path,
        &key,
        &format!(
            "{what}: robot `{robot}` is flown by the generic model, whose scene cannot use it; \
             it gives [[body_waypoints]] (the base's position and yaw, the arm at its home) or \
             tool [[waypoints]] and a [path] of its [tool] frame (docs/scenes.md, \
             scenes/hover_any.toml, scenes/hexarm_circle.toml)"
        ),
    ))
}

impl AnyScene {
    /// Parses and checks a scene text of robot `robot` (its name; `path` for messages):
    /// the paper's keys refused first ([`refuse_paper_keys`]), then the schema, then the
    /// ranges ([`Self::validate`]).
    pub fn parse(text: &str, path: &Path, robot: &str) -> Result<Self, SceneError> {
        refuse_paper_keys(text, path, robot)?;
        let scene: AnyScene = toml::from_str(text).map_err(|e| {
            let (line, message) = toml_error(text, &e);
            SceneError {
                path: path.to_path_buf(),
                line,
                message,
            }
        })?;
        scene.validate().map_err(|e| e.at(text, path))?;
        Ok(scene)
    }

    /// The control period (s).
    pub fn control_dt(&self) -> f64 {
        1.0 / self.control_rate
    }

    /// Control periods per CSV row.
    pub fn log_every(&self) -> usize {
        (self.control_rate / self.outputs.log_rate).round().max(1.0) as usize
    }

    /// The body waypoints, for the loop (none in a scene of tool waypoints).
    pub fn body(&self) -> Vec<BodyWaypoint> {
        self.body_waypoints
            .iter()
            .map(|w| BodyWaypoint {
                time: w.time,
                position: w.position.into(),
                yaw: w.yaw,
            })
            .collect()
    }

    /// The start's base position (m) and yaw (rad) of a scene of body waypoints; `None` in a
    /// scene of tool waypoints (it starts at the first waypoint's inverse kinematics).
    pub fn body_start(&self) -> Option<([f64; 3], f64)> {
        let first = self.body_waypoints.first()?;
        Some((
            self.initial.position.unwrap_or(first.position),
            self.initial.yaw.unwrap_or(first.yaw),
        ))
    }

    /// The tool frame's name, where the scene uses one: `[tool] frame` where given, else
    /// [`DEFAULT_TOOL_FRAME`] for tool waypoints or `dob-task`; `None` otherwise.
    pub fn tool_frame(&self) -> Option<&str> {
        match &self.tool {
            Some(t) => Some(&t.frame),
            None if !self.waypoints.is_empty()
                || matches!(self.controller, AnyControllerConfig::DobTask { .. }) =>
            {
                Some(DEFAULT_TOOL_FRAME)
            }
            None => None,
        }
    }

    /// How much of the tool reference a run of the scene's duration flies (s from 0).
    pub fn tool_horizon(&self) -> f64 {
        self.duration
    }

    /// Every value in range, the first bad one named.
    pub fn validate(&self) -> Result<(), FieldError> {
        let err = |f: &str, m: String| Err(FieldError::new(f, m));
        super::validate::validate_header(&self.name, self.duration, self.control_rate)?;
        self.physics.validate()?;
        if let Err(e) = uam_sim::aerial_engine::physics_steps(self.control_dt(), self.physics.dt) {
            return err(
                "physics.dt",
                format!(
                    "the control period {} s must be a whole number of physics steps ({e})",
                    self.control_dt()
                ),
            );
        }
        let steps = self.duration / self.physics.dt;
        if steps > crate::limits::MAX_PLAN_PHYSICS_STEPS {
            return err(
                "duration",
                format!(
                    "{} s is {steps:.3e} physics steps, more than {:.0e}",
                    self.duration,
                    crate::limits::MAX_PLAN_PHYSICS_STEPS
                ),
            );
        }
        if !(self.outputs.log_rate.is_finite()
            && self.outputs.log_rate > 0.0
            && self.outputs.log_rate <= self.control_rate)
        {
            return err(
                "outputs.log_rate",
                format!(
                    "{} Hz must be finite, > 0 and at most the control rate",
                    self.outputs.log_rate
                ),
            );
        }
        self.noise.validate()?;
        if let Some(w) = &self.wind {
            w.validate()?;
        }
        self.limits.validate()?;
        match (self.body_waypoints.is_empty(), self.waypoints.is_empty()) {
            (true, true) => {
                return err(
                    "body_waypoints",
                    "a scene of any robot needs a reference: [[body_waypoints]] (time, the \
                     base's position and yaw) or tool [[waypoints]] (time, position, euler_zyx)"
                        .into(),
                );
            }
            (false, false) => {
                return err(
                    "waypoints",
                    "give body waypoints or tool waypoints, not both ([[body_waypoints]] is \
                     set too)"
                        .into(),
                );
            }
            (true, false) => {
                super::validate::validate_tool_reference(&self.waypoints, self.path.as_ref())?;
                if self.initial != AnyInitial::default() {
                    return err(
                        "initial",
                        "a scene of tool waypoints starts at rest at the first waypoint's \
                         inverse kinematics: give no [initial]"
                            .into(),
                    );
                }
            }
            (false, true) => {
                if self.path.is_some() {
                    return err(
                        "path",
                        "a tool path is flown after tool [[waypoints]], which this scene of \
                         body waypoints has none of"
                            .into(),
                    );
                }
            }
        }
        let mut previous: Option<f64> = None;
        for (i, w) in self.body_waypoints.iter().enumerate() {
            let field = |k: &str| format!("body_waypoints[{i}].{k}");
            if !(w.time.is_finite() && w.time >= 0.0) {
                return err(
                    &field("time"),
                    format!("{} s must be finite and >= 0", w.time),
                );
            }
            if let Some(p) = previous
                && w.time <= p
            {
                return err(
                    &field("time"),
                    format!("{} s must be after the previous waypoint's {p} s", w.time),
                );
            }
            previous = Some(w.time);
            if let Some(x) = w.position.iter().find(|x| !x.is_finite()) {
                return err(
                    &field("position"),
                    format!("{x} is not a finite number (m)"),
                );
            }
            if w.position[2] < self.limits.min_altitude {
                return err(
                    &field("position"),
                    format!(
                        "the altitude {} m is below limits.min_altitude {} m",
                        w.position[2], self.limits.min_altitude
                    ),
                );
            }
            if !w.yaw.is_finite() {
                return err(
                    &field("yaw"),
                    format!("{} is not a finite number (rad)", w.yaw),
                );
            }
        }
        if let Some(p) = self.initial.position
            && let Some(x) = p.iter().find(|x| !x.is_finite())
        {
            return err(
                "initial.position",
                format!("{x} is not a finite number (m)"),
            );
        }
        if let Some(y) = self.initial.yaw
            && !y.is_finite()
        {
            return err("initial.yaw", format!("{y} is not a finite number (rad)"));
        }
        Ok(())
    }
}
