//! The scene of any robot ([`AnyScene`]): a scene that names nothing robot-specific, flown by
//! `uam run SCENE --robot URDF` on a robot that is not the paper's closed-form robot
//! (`crate::any_run`). The base follows body waypoints (position and yaw) by minimum jerk, the
//! arm held at its home; the controller is DOb-PD for any robot.
//!
//! The keys of the paper's scenes that only the paper robot can fly (its 8-coordinate start
//! state, tool waypoints and paths, gains, the gripper, payload and stands, force tasks,
//! actuator models, onboard sensing, randomization, wind) are refused on such a robot by
//! [`refuse_paper_keys`], the one check of them, naming the key and the robot, before the
//! schema is read.

use std::path::Path;

use serde::{Deserialize, Serialize};
use uam_model::sensors::NoiseConfig;
use uam_sim::aerial_run::BodyWaypoint;
use uam_sim::config::PhysicsConfig;
use uam_sim::run_types::DivergenceLimits;

use super::{EngineKind, FieldError, SceneError, locate, toml_error};

/// The keys of a paper scene that a robot other than the paper's cannot fly, with what each
/// is (dotted where only a key below a table is the paper's).
const PAPER_ONLY: &[(&str, &str)] = &[
    (
        "robot",
        "the scene's robot file (name the robot with --robot)",
    ),
    ("initial.q", "the paper robot's 8-coordinate start state"),
    ("initial.gripper", "the paper robot's gripper at the start"),
    (
        "waypoints",
        "tool waypoints through the paper robot's inverse kinematics",
    ),
    (
        "path",
        "a tool path through the paper robot's inverse kinematics",
    ),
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
        "wind",
        "wind on the paper robot's areas (the generic model reads no wind areas from a robot \
         data file's [wind] yet, so no gust force can be put on this robot's base)",
    ),
    (
        "outputs.transform_rate",
        "the paper robot's Rerun transforms",
    ),
    ("outputs.plots", "the paper robot's plots"),
    (
        "outputs.disturbance",
        "the paper robot's true lumped disturbance",
    ),
];

/// The one controller of any robot.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum AnyControllerConfig {
    /// DOb-PD for any robot (`uam_control::any_robot`), its default settings: the gains follow
    /// from the model's inertia.
    DobPd,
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
}

fn default_log_rate() -> f64 {
    100.0
}

impl Default for AnyOutputs {
    fn default() -> Self {
        Self {
            log_rate: default_log_rate(),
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
    /// Body waypoints (at least one, times increasing from >= 0).
    pub body_waypoints: Vec<BodyWaypointConfig>,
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

/// Whether a scene text is a scene of any robot: it has `body_waypoints`.
pub fn is_any_robot_scene(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("body_waypoints"))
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
        && let Some(k) = t.keys().find(|k| k.as_str() != "type")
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
             it gives [[body_waypoints]] (position, yaw), the arm held at its home \
             (docs/scenes.md, scenes/hover_any.toml)"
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

    /// The body waypoints, for the loop.
    pub fn waypoints(&self) -> Vec<BodyWaypoint> {
        self.body_waypoints
            .iter()
            .map(|w| BodyWaypoint {
                time: w.time,
                position: w.position.into(),
                yaw: w.yaw,
            })
            .collect()
    }

    /// The start's base position (m) and yaw (rad).
    pub fn start(&self) -> ([f64; 3], f64) {
        let first = &self.body_waypoints[0];
        (
            self.initial.position.unwrap_or(first.position),
            self.initial.yaw.unwrap_or(first.yaw),
        )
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
        self.limits.validate()?;
        if self.body_waypoints.is_empty() {
            return err(
                "body_waypoints",
                "needs at least one waypoint (time, position, yaw)".into(),
            );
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
