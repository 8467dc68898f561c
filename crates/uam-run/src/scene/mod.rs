//! Scene files (`scenes/*.toml`): typed, `deny_unknown_fields`, with errors that name the file,
//! the line and the field.
//!
//! - this module: the schema (every table and key of a scene file) and reading it;
//! - [`locate`]: the span locator (the line of a dotted field, a TOML error's key);
//! - [`validate`]: the checks that need no robot (ranges, order, times);
//! - [`robot_checks`]: the checks against the robot, and the waypoints' reference;
//! - [`any_robot`]: the scene of a robot other than the paper's ([`any_robot::AnyScene`]: body
//!   waypoints, the arm at its home) and the refusal of the paper's keys on it;
//! - [`error`]: [`SceneError`] (file, line, message) and [`FieldError`] (field, message).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use uam_control::ControllerConfig;
use uam_control::path_segment::PathSegment;
use uam_control::trajectory::Waypoint;
use uam_estimate::EstimatorConfig;
use uam_model::force_task::ForceTask;
use uam_model::onboard::{ForceSensorConfig, SensorsConfig};
use uam_model::sensors::NoiseConfig;
use uam_model::wind::WindConfig;
use uam_sim::GripperCommand;
use uam_sim::config::{GripperConfig, PayloadConfig, PhysicsConfig, StandConfig};
use uam_sim::run_types::DivergenceLimits;

pub mod any_robot;
pub mod error;
pub mod locate;
mod robot_checks;
mod validate;

pub use error::{FieldError, SceneError};
pub use locate::{locate, toml_error};

/// The robot with its payload may weigh at most this share of the rotors' summed maximum
/// thrust, so that the controller keeps authority to accelerate and to reject disturbances.
pub const THRUST_MARGIN: f64 = 0.8;

/// Which plant runs the scene.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum EngineKind {
    /// The Rapier multibody world with a contact grasp.
    Rapier,
    /// The RK4 analytic plant with the payload as a mass step (the paper's own setup).
    Analytic,
}

impl EngineKind {
    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            EngineKind::Rapier => "rapier",
            EngineKind::Analytic => "analytic",
        }
    }

    /// Parses a name (`rapier`, `analytic`).
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "rapier" => Some(EngineKind::Rapier),
            "analytic" => Some(EngineKind::Analytic),
            _ => None,
        }
    }
}

/// How the controller's measurement is made (the `sensing` key).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum SensingKind {
    /// The paper's sensors: every signal, the body velocity included, with the `[noise]`.
    #[default]
    Paper,
    /// Onboard sensors (`[sensors]`: IMU, a pose source, encoders) and the onboard
    /// estimator (`[estimator]`), whose output the controller reads.
    Onboard,
}

impl SensingKind {
    /// The name (`paper`, `onboard`).
    pub fn name(self) -> &'static str {
        match self {
            SensingKind::Paper => "paper",
            SensingKind::Onboard => "onboard",
        }
    }
}

/// How the actuators respond to their commands.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ActuatorMode {
    /// Each thrust and joint torque is what the controller commands, at once (the paper's
    /// model).
    #[default]
    Ideal,
    /// Rotor speeds and joint torques lag their commands (the robot data file's
    /// `[rotors.dynamics]` and `[servos]`), after `command_delay` control periods
    /// (`uam_sim::ActuatedPlant`).
    Dynamic,
}

impl ActuatorMode {
    /// Whether the actuators have dynamics.
    pub fn is_dynamic(self) -> bool {
        self == ActuatorMode::Dynamic
    }

    fn is_ideal(&self) -> bool {
        *self == ActuatorMode::Ideal
    }
}

fn is_zero(n: &i64) -> bool {
    *n == 0
}

/// The longest scene name accepted (characters).
pub const MAX_NAME_CHARS: usize = 200;

/// A timed gripper command.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GripperEvent {
    /// Time (s).
    pub time: f64,
    /// What to do.
    pub action: GripperCommand,
}

/// A timed change of the actuators' effectiveness (the paper: N becomes 0.9 N at 15 s).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ActuatorEvent {
    /// Time (s).
    pub time: f64,
    /// Factor on every element of N (1 = nominal).
    pub scale: f64,
}

/// A task-space tool path (`[[path.segment]]`, see `uam_control::path`), flown after the last
/// waypoint from its time and pose: every controller follows it (the joint-space ones through
/// the IK with the body level, `dob-task` through the differential kinematics at the measured
/// attitude).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PathConfig {
    /// The segments in the order they are flown (`type = "line" | "arc" | "circle" |
    /// "figure-eight"`).
    pub segment: Vec<PathSegment>,
}

/// The initial state.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// Generalized coordinates at rest; default: the IK of the first waypoint.
    #[serde(default, deserialize_with = "uam_model::fixed_len::exact_opt")]
    pub q: Option<[f64; 8]>,
    /// Whether the gripper starts open.
    #[serde(default = "default_open")]
    pub gripper: GripperCommand,
}

fn default_open() -> GripperCommand {
    GripperCommand::Open
}

impl Default for InitialState {
    fn default() -> Self {
        Self {
            q: None,
            gripper: GripperCommand::Open,
        }
    }
}

/// Output settings.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Rate of logged frames: CSV rows, plot points, recorded scalars (Hz).
    #[serde(default = "default_log_rate")]
    pub log_rate: f64,
    /// Rate of recorded transforms in Rerun (Hz).
    #[serde(default = "default_transform_rate")]
    pub transform_rate: f64,
    /// Whether `uam run` draws PNG plots.
    #[serde(default = "default_true")]
    pub plots: bool,
    /// Whether the run measures the true lumped disturbance the observer estimates: the
    /// `dist_true_*` columns of `timeseries.csv` and `disturbance_error` in `summary.json`
    /// (`uam_sim::disturbance`). Off by default (the files stay as they were).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub disturbance: bool,
}

fn default_log_rate() -> f64 {
    100.0
}
fn default_transform_rate() -> f64 {
    100.0
}
fn default_true() -> bool {
    true
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self {
            log_rate: default_log_rate(),
            transform_rate: default_transform_rate(),
            plots: true,
            disturbance: false,
        }
    }
}

/// A scene file.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name: one line of at most [`MAX_NAME_CHARS`] characters.
    pub name: String,
    /// What the scene is about.
    #[serde(default)]
    pub description: String,
    /// URDF of the robot, relative to the scene file (default: the bundled robot, found from
    /// the working directory as `robot/aerial_manipulator.urdf`).
    #[serde(default)]
    pub robot: Option<PathBuf>,
    /// Simulated time (s).
    pub duration: f64,
    /// Seed of every random process (noise, gusts).
    pub seed: u64,
    /// `rapier` or `analytic`.
    pub engine: EngineKind,
    /// Sensing and control rate (Hz).
    #[serde(default = "default_control_rate")]
    pub control_rate: f64,
    /// Engine settings.
    #[serde(default)]
    pub physics: PhysicsConfig,
    /// `ideal` (default: thrusts and torques as commanded) or `dynamic` (actuator dynamics).
    #[serde(default, skip_serializing_if = "ActuatorMode::is_ideal")]
    pub actuators: ActuatorMode,
    /// Control periods between a command and the actuators receiving it (`dynamic` only;
    /// 0..=`uam_sim::actuated_plant::MAX_COMMAND_DELAY`).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub command_delay: i64,
    /// The rotor motors' time constant (s), up and down alike, in place of the robot data
    /// file's `[rotors.dynamics]` ones (`dynamic` only; 0..=1 s): what a sweep over the motor
    /// lag varies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_time_constant: Option<f64>,
    /// Initial state.
    #[serde(default)]
    pub initial: InitialState,
    /// Controller.
    pub controller: ControllerConfig,
    /// `paper` (default) or `onboard`.
    #[serde(default)]
    pub sensing: SensingKind,
    /// Measurement noise on every signal (`sensing = "paper"` only).
    #[serde(default = "no_noise")]
    pub noise: NoiseConfig,
    /// The onboard sensors (`sensing = "onboard"` only; there it must name a pose source).
    #[serde(default)]
    pub sensors: Option<SensorsConfig>,
    /// Overrides of the onboard estimator's settings (`sensing = "onboard"` only); see
    /// [`Scene::estimator_config`].
    #[serde(default)]
    pub estimator: Option<EstimatorConfig>,
    /// The keys the file sets under `[estimator]` (dotted below it: `imu.gyro_noise_density`),
    /// found when the file is read: [`Scene::estimator_config`] fills the others from the
    /// scene's sensors.
    #[serde(skip)]
    pub estimator_keys: Vec<String>,
    /// Wind (Eq. 35-37), if any.
    #[serde(default)]
    pub wind: Option<WindConfig>,
    /// Actuator-loss events.
    #[serde(default)]
    pub actuator_loss: Vec<ActuatorEvent>,
    /// Stands.
    #[serde(default)]
    pub stands: Vec<StandConfig>,
    /// The payload, if any.
    #[serde(default)]
    pub payload: Option<PayloadConfig>,
    /// The gripper servo.
    #[serde(default)]
    pub gripper: GripperConfig,
    /// Gripper commands.
    #[serde(default)]
    pub gripper_events: Vec<GripperEvent>,
    /// End-effector waypoints.
    pub waypoints: Vec<Waypoint>,
    /// A task-space tool path flown after the waypoints (none by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<PathConfig>,
    /// A contact task (`[force]`: push the tool on a surface with a set normal force), which
    /// the controller's force loop (`[controller.force]`) tracks; Rapier only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<ForceTask>,
    /// The wrist force sensor of a contact task (`[force_sensor]`; its defaults where absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_sensor: Option<ForceSensorConfig>,
    /// When a run counts as diverged.
    #[serde(default)]
    pub limits: DivergenceLimits,
    /// Outputs.
    #[serde(default)]
    pub outputs: OutputConfig,
    /// Domain randomization: `key = [low, high]` ranges drawn from each run's seed
    /// ([`crate::randomization`]; dotted keys such as `payload.mass` nest as TOML tables).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub randomize: Option<toml::Table>,
}

fn default_control_rate() -> f64 {
    1000.0
}
fn no_noise() -> NoiseConfig {
    NoiseConfig::NONE
}

impl Scene {
    /// Reads and checks a scene file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        Self::parse(&Self::read_text(path)?, path)
    }

    /// Reads a scene file's text (for [`Scene::parse`] and [`SceneError::at_field`]): a
    /// regular file of at most [`uam_model::input::MAX_INPUT_BYTES`].
    pub fn read_text(path: &Path) -> Result<String, SceneError> {
        uam_model::input::read_text(path).map_err(|e| SceneError {
            path: path.to_path_buf(),
            line: None,
            message: e.to_string(),
        })
    }

    /// Parses and checks a scene text (`path` for messages).
    pub fn parse(text: &str, path: &Path) -> Result<Self, SceneError> {
        let mut scene: Scene = toml::from_str(text).map_err(|e| {
            let (line, message) = toml_error(text, &e);
            SceneError {
                path: path.to_path_buf(),
                line,
                message,
            }
        })?;
        scene.estimator_keys = estimator_keys(text);
        scene.validate().map_err(|e| e.at(text, path))?;
        Ok(scene)
    }

    /// The `[randomize]` table's ranges as `(dotted key, values)`, in key order (none
    /// without the table); an entry that is not an array of numbers is an error naming it.
    pub fn randomize_ranges(&self) -> Result<Vec<(String, Vec<f64>)>, FieldError> {
        fn walk(
            table: &toml::Table,
            prefix: &str,
            out: &mut Vec<(String, Vec<f64>)>,
        ) -> Result<(), FieldError> {
            for (key, value) in table {
                let name = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                let numbers = match value {
                    toml::Value::Table(t) => {
                        walk(t, &name, out)?;
                        continue;
                    }
                    toml::Value::Array(a) => a
                        .iter()
                        .map(|v| match v {
                            toml::Value::Float(x) => Some(*x),
                            toml::Value::Integer(n) => Some(*n as f64),
                            _ => None,
                        })
                        .collect::<Option<Vec<f64>>>(),
                    _ => None,
                };
                let Some(numbers) = numbers else {
                    return Err(FieldError::new(
                        format!("randomize.{name}"),
                        "expected a range [low, high] of two numbers",
                    ));
                };
                out.push((name, numbers));
            }
            Ok(())
        }
        let mut out = Vec::new();
        if let Some(t) = &self.randomize {
            walk(t, "", &mut out)?;
        }
        Ok(out)
    }

    /// The control period (s).
    pub fn control_dt(&self) -> f64 {
        1.0 / self.control_rate
    }

    /// The onboard sensors (the `[sensors]` tables, their defaults where absent).
    pub fn sensors_config(&self) -> SensorsConfig {
        self.sensors.unwrap_or_default()
    }

    /// The onboard estimator's settings: the `[estimator]` table's keys where the file sets
    /// them; else the filter's IMU noise follows the scene's IMU (`[sensors.imu]`:
    /// `gyro_noise_density`, `gyro_random_walk` as `gyro_bias_walk`, and the accelerometer's)
    /// and its initial bias stds follow the IMU's turn-on bias stds (where those are > 0); every
    /// other key keeps [`EstimatorConfig::default`].
    pub fn estimator_config(&self) -> EstimatorConfig {
        let mut c = self.estimator.unwrap_or_default();
        let imu = self.sensors_config().imu;
        let given = |k: &str| self.estimator_keys.iter().any(|g| g == k);
        let follow = |key: &str, slot: &mut f64, value: f64| {
            if !given(key) {
                *slot = value;
            }
        };
        follow(
            "imu.gyro_noise_density",
            &mut c.imu.gyro_noise_density,
            imu.gyro_noise_density,
        );
        follow(
            "imu.gyro_bias_walk",
            &mut c.imu.gyro_bias_walk,
            imu.gyro_random_walk,
        );
        follow(
            "imu.accel_noise_density",
            &mut c.imu.accel_noise_density,
            imu.accel_noise_density,
        );
        follow(
            "imu.accel_bias_walk",
            &mut c.imu.accel_bias_walk,
            imu.accel_random_walk,
        );
        if imu.gyro_turn_on_bias_std > 0.0 {
            follow(
                "initial_std.gyro_bias",
                &mut c.initial_std.gyro_bias,
                imu.gyro_turn_on_bias_std,
            );
        }
        if imu.accel_turn_on_bias_std > 0.0 {
            follow(
                "initial_std.accel_bias",
                &mut c.initial_std.accel_bias,
                imu.accel_turn_on_bias_std,
            );
        }
        c
    }

    /// Control periods per logged frame.
    pub fn log_every(&self) -> usize {
        (self.control_rate / self.outputs.log_rate).round().max(1.0) as usize
    }
}

/// The keys set under `[estimator]` in a scene text, dotted below it (`horizon`,
/// `imu.gyro_noise_density`); empty where there is no such table.
fn estimator_keys(text: &str) -> Vec<String> {
    fn walk(prefix: &str, t: &toml::Table, out: &mut Vec<String>) {
        for (k, v) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v.as_table() {
                Some(sub) => walk(&key, sub, out),
                None => out.push(key),
            }
        }
    }
    let mut out = Vec::new();
    if let Ok(doc) = toml::from_str::<toml::Table>(text)
        && let Some(t) = doc.get("estimator").and_then(toml::Value::as_table)
    {
        walk("", t, &mut out);
    }
    out
}
