//! Scene files (`scenes/*.toml`): typed, `deny_unknown_fields`, with errors that name the file,
//! the line and the field.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use uam_control::trajectory::{JointTrajectory, TaskTrajectory, Waypoint};
use uam_control::{ControlError, ControllerConfig};
use uam_model::kinematics::{finger_gap, forward_kinematics};
use uam_model::math::wrap_angle;
use uam_model::sensors::NoiseConfig;
use uam_model::wind::WindConfig;
use uam_model::{ModelError, RobotModel, Vector8};
use uam_sim::GripperCommand;
use uam_sim::SimError;
use uam_sim::config::{GripperConfig, PayloadConfig, PhysicsConfig, StandConfig};
use uam_sim::run_types::DivergenceLimits;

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
    /// Initial state.
    #[serde(default)]
    pub initial: InitialState,
    /// Controller.
    pub controller: ControllerConfig,
    /// Measurement noise on every signal.
    #[serde(default = "no_noise")]
    pub noise: NoiseConfig,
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
    /// When a run counts as diverged.
    #[serde(default)]
    pub limits: DivergenceLimits,
    /// Outputs.
    #[serde(default)]
    pub outputs: OutputConfig,
}

fn default_control_rate() -> f64 {
    1000.0
}
fn no_noise() -> NoiseConfig {
    NoiseConfig::NONE
}

/// A scene file could not be used.
#[derive(Debug, thiserror::Error)]
#[error("{path}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct SceneError {
    /// The file.
    pub path: PathBuf,
    /// The 1-based line, where known.
    pub line: Option<usize>,
    /// What is wrong (with the field).
    pub message: String,
}

impl SceneError {
    /// The error of field `field` (a dotted path such as `limits.max_tilt` or
    /// `waypoints[0].time`) of the scene text `text` read from `path`: the line found by
    /// [`locate`], the message starting with the field.
    pub fn at_field(text: &str, path: &Path, field: &str, message: &str) -> Self {
        Self {
            path: path.to_path_buf(),
            line: locate(text, field),
            message: if field.is_empty() {
                message.to_string()
            } else {
                format!("{field}: {message}")
            },
        }
    }
}

/// The 1-based line of byte offset `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The line of a dotted field such as `physics.dt`, `stands[1].width`, `initial.q[6]` or
/// `waypoints[2]` in a TOML text, from the spans of the parsed document (`toml_edit`): the line
/// of the last key of the path, of an `[[array]]` item's header, or of an array element. Text
/// after a part's name or index (`bandwidth[2] (z)`) is ignored. `None` when the text does not
/// parse or does not hold the key (a default value); an index beyond the array gives the line
/// of the array's key.
pub fn locate(text: &str, field: &str) -> Option<usize> {
    let doc = toml_edit::Document::parse(text).ok()?;
    let mut item = doc.as_item();
    let mut span = None;
    for part in field.split('.') {
        let (name, indices) = field_part(part)?;
        let (key, value) = item.as_table_like()?.get_key_value(name)?;
        span = key.span().or(span);
        item = value;
        for i in indices {
            let Some(element) = item.get(i) else {
                return span.map(|s| line_of(text, s.start));
            };
            span = element.span().or(span);
            item = element;
        }
    }
    span.map(|s| line_of(text, s.start))
}

/// A TOML parse or type error `e` of `text` (a scene, a gains file) as `(line, message)`: the
/// 1-based line of its span, and its message on one line, naming the key where the message
/// does not: the key whose value holds the error (a type error, an array of another length),
/// or the key or table given twice.
pub fn toml_error(text: &str, e: &toml::de::Error) -> (Option<usize>, String) {
    let line = e.span().map(|s| line_of(text, s.start));
    let mut message = e.message().trim().replace('\n', " ");
    let key = e.span().and_then(|s| {
        key_at(text, s.start).or_else(|| {
            // A duplicate key does not parse, so it is no value's key: its span is the key.
            let k = text.get(s)?.trim();
            (message.starts_with("duplicate key") && !k.is_empty() && !k.contains('\n'))
                .then(|| k.trim_matches(['"', '\'']).to_string())
        })
    });
    if let Some(key) = key.filter(|k| !message.contains(k.as_str())) {
        message = if message.starts_with("duplicate key") {
            format!("{message} `{key}`: a key or table is given once")
        } else {
            format!("field `{key}`: {message}")
        };
    }
    (line, message)
}

/// The key whose value holds byte `offset` of a TOML text, the innermost where values nest
/// (inline tables, arrays); `None` when the text does not parse or `offset` lies in no value.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let doc = toml_edit::Document::parse(text).ok()?;
    key_in_table(doc.as_table(), offset).map(str::to_string)
}

fn key_in_table(table: &toml_edit::Table, offset: usize) -> Option<&str> {
    table.iter().find_map(|(key, item)| match item {
        toml_edit::Item::Table(t) => key_in_table(t, offset),
        toml_edit::Item::ArrayOfTables(a) => a.iter().find_map(|t| key_in_table(t, offset)),
        toml_edit::Item::Value(v) => key_in_value(key, v, offset),
        toml_edit::Item::None => None,
    })
}

/// `key` if its value `value` holds `offset`, or the innermost key inside it that does.
fn key_in_value<'a>(key: &'a str, value: &'a toml_edit::Value, offset: usize) -> Option<&'a str> {
    if !value.span().is_some_and(|s| s.contains(&offset)) {
        return None;
    }
    let inner = match value {
        toml_edit::Value::InlineTable(t) => t.iter().find_map(|(k, v)| key_in_value(k, v, offset)),
        toml_edit::Value::Array(a) => a.iter().find_map(|v| key_in_value(key, v, offset)),
        _ => None,
    };
    Some(inner.unwrap_or(key))
}

/// One part of a dotted field: its key and the indices after it (`q[6]` -> `("q", [6])`); what
/// follows the name and the bracketed indices is ignored. `None` for an empty key.
fn field_part(part: &str) -> Option<(&str, Vec<usize>)> {
    let end = part.find(['[', ' ']).unwrap_or(part.len());
    let name = &part[..end];
    let mut indices = Vec::new();
    let mut rest = &part[end..];
    while let Some(inner) = rest.strip_prefix('[') {
        let (index, after) = inner.split_once(']')?;
        indices.push(index.trim().parse().ok()?);
        rest = after;
    }
    (!name.is_empty()).then_some((name, indices))
}

/// A check's failure as `(field, message)`, from the settings' own structured errors.
fn from_sim(e: SimError) -> (String, String) {
    match e {
        SimError::InvalidConfig { field, detail } => (field, detail),
        other => (String::new(), other.to_string()),
    }
}

fn from_model(e: ModelError) -> (String, String) {
    match e {
        ModelError::InvalidParameter { name, detail } => (name, detail),
        other => (String::new(), other.to_string()),
    }
}

fn from_control(e: ControlError) -> (String, String) {
    match e {
        ControlError::InvalidConfig { field, detail } => (format!("controller.{field}"), detail),
        ControlError::UnreachableWaypoint { index, .. } => {
            (format!("waypoints[{index}]"), e.to_string())
        }
        other => ("waypoints".to_string(), other.to_string()),
    }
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
        let scene: Scene = toml::from_str(text).map_err(|e| {
            let (line, message) = toml_error(text, &e);
            SceneError {
                path: path.to_path_buf(),
                line,
                message,
            }
        })?;
        scene
            .validate()
            .map_err(|(field, message)| SceneError::at_field(text, path, &field, &message))?;
        Ok(scene)
    }

    /// Semantic checks that need no robot (ranges in docs/scenes.md); the error is
    /// `(field, message)`, the field a dotted path such as `limits.max_tilt`.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        let chars = self.name.chars().count();
        if chars > MAX_NAME_CHARS || self.name.chars().any(char::is_control) {
            return err(
                "name",
                format!(
                    "must be one line of at most {MAX_NAME_CHARS} characters (it titles plots, progress lines and recordings), not {chars} characters{}",
                    if self.name.chars().any(char::is_control) {
                        " with control characters"
                    } else {
                        ""
                    }
                ),
            );
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return err(
                "duration",
                format!("{} s must be finite and > 0", self.duration),
            );
        }
        if !(self.control_rate.is_finite() && self.control_rate > 0.0) {
            return err(
                "control_rate",
                format!("{} Hz must be finite and > 0", self.control_rate),
            );
        }
        self.physics.validate().map_err(from_sim)?;
        let control_dt = 1.0 / self.control_rate;
        let ratio = control_dt / self.physics.dt;
        if self.engine == EngineKind::Rapier && (ratio.round() - ratio).abs() > 1e-6 {
            return err(
                "physics.dt",
                format!(
                    "the control period {control_dt} s must be a whole number of physics steps of {} s",
                    self.physics.dt
                ),
            );
        }
        let o = &self.outputs;
        if !(o.log_rate.is_finite() && o.log_rate > 0.0 && o.log_rate <= self.control_rate) {
            return err(
                "outputs.log_rate",
                format!("{} Hz must be in (0, control_rate]", o.log_rate),
            );
        }
        if !(o.transform_rate.is_finite() && o.transform_rate > 0.0) {
            return err(
                "outputs.transform_rate",
                format!("{} Hz must be finite and > 0", o.transform_rate),
            );
        }
        self.limits.validate().map_err(from_sim)?;
        self.controller.validate().map_err(from_control)?;
        self.noise.validate().map_err(from_model)?;
        if let Some(w) = &self.wind {
            w.validate().map_err(from_model)?;
        }
        for (i, s) in self.stands.iter().enumerate() {
            s.validate(i).map_err(from_sim)?;
        }
        if let Some(p) = &self.payload {
            p.validate(self.stands.len()).map_err(from_sim)?;
        }
        // Events: within the scene file's own duration (a shorter --duration may cut them).
        let in_run = |t: f64| t.is_finite() && (0.0..=self.duration).contains(&t);
        for (i, a) in self.actuator_loss.iter().enumerate() {
            if !in_run(a.time) {
                return err(
                    &format!("actuator_loss[{i}].time"),
                    format!(
                        "{} s must be within [0, {}] s (duration)",
                        a.time, self.duration
                    ),
                );
            }
            if !(a.scale.is_finite() && a.scale > 0.0 && a.scale <= 2.0) {
                return err(
                    &format!("actuator_loss[{i}].scale"),
                    format!("{} must be in (0, 2]", a.scale),
                );
            }
        }
        for (i, g) in self.gripper_events.iter().enumerate() {
            if !in_run(g.time) {
                return err(
                    &format!("gripper_events[{i}].time"),
                    format!(
                        "{} s must be within [0, {}] s (duration)",
                        g.time, self.duration
                    ),
                );
            }
        }
        if self.waypoints.is_empty() {
            return err("waypoints", "needs at least one waypoint".into());
        }
        for (i, w) in self.waypoints.iter().enumerate() {
            let f = |k: &str| format!("waypoints[{i}].{k}");
            if !(w.time.is_finite() && w.time >= 0.0) {
                return err(&f("time"), format!("{} s must be finite and >= 0", w.time));
            }
            if let Some(prev) = i.checked_sub(1).map(|p| self.waypoints[p].time)
                && w.time <= prev
            {
                return err(
                    &f("time"),
                    format!(
                        "{} s must be after waypoint {} ({prev} s): times increase strictly",
                        w.time,
                        i - 1
                    ),
                );
            }
            if w.position.iter().any(|x| !x.is_finite()) {
                return err(&f("position"), "contains a non-finite number".into());
            }
            if w.position[2] <= 0.0 {
                return err(
                    &f("position"),
                    format!(
                        "the tool point at z = {} m must be above the ground (z > 0)",
                        w.position[2]
                    ),
                );
            }
            if w.euler_zyx.iter().any(|x| !x.is_finite()) {
                return err(&f("euler_zyx"), "contains a non-finite number".into());
            }
        }
        if let Some(q) = &self.initial.q {
            if let Some(i) = q.iter().position(|x| !x.is_finite()) {
                return err(
                    &format!("initial.q[{i}]"),
                    format!("{} must be finite", q[i]),
                );
            }
            for (i, name) in [(4, "pitch"), (5, "roll")] {
                if wrap_angle(q[i]).abs() >= self.limits.max_tilt {
                    return err(
                        &format!("initial.q[{i}]"),
                        format!(
                            "{name} {} rad must be below limits.max_tilt = {} rad",
                            q[i], self.limits.max_tilt
                        ),
                    );
                }
            }
        }
        Ok(())
    }

    /// The joint-space reference of the waypoints (IK of each within the joint limits); the
    /// error names the waypoint.
    pub fn trajectory(&self, robot: &RobotModel) -> Result<JointTrajectory, (String, String)> {
        let task = TaskTrajectory::new(self.waypoints.clone()).map_err(from_control)?;
        JointTrajectory::new(robot, task).map_err(from_control)
    }

    /// The starting coordinates: `initial.q`, else the IK of the first waypoint.
    pub fn start(&self, robot: &RobotModel) -> Result<Vector8, (String, String)> {
        match self.initial.q {
            Some(q) => Ok(Vector8::from_column_slice(&q)),
            None => Ok(self.reference_at_start(robot)?),
        }
    }

    /// The reference coordinates at t = 0.
    fn reference_at_start(&self, robot: &RobotModel) -> Result<Vector8, (String, String)> {
        let sample = self.trajectory(robot)?.sample(0.0).map_err(|e| {
            (
                "waypoints[0]".to_string(),
                format!("the reference at t = 0 fails: {e}"),
            )
        })?;
        Ok(sample.reference.q)
    }

    /// Checks that need the robot, with `q0` the starting coordinates ([`Scene::start`]):
    /// the start within the joint limits, above the ground and `limits.min_altitude`, near its
    /// reference; the payload between the fingers' closed and widest gap and liftable with
    /// [`THRUST_MARGIN`]; the gripper settings within the servo's and finger joints' limits.
    /// The error is `(field, message)` like [`Scene::validate`]'s.
    pub fn check_against_robot(
        &self,
        robot: &RobotModel,
        q0: &Vector8,
    ) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        // Where the start comes from, for messages.
        let given = self.initial.q.is_some();
        let from = if given { "initial.q" } else { "waypoints[0]" };
        let from_q = |i: usize| {
            if given {
                format!("initial.q[{i}]")
            } else {
                from.to_string()
            }
        };
        let reference = self.reference_at_start(robot)?;
        let names = ["joint_1", "joint_2"];
        for (k, limit) in robot.arm_limits().iter().enumerate() {
            let v = q0[6 + k];
            if !limit.contains(v, 0.0) {
                return err(
                    &from_q(6 + k),
                    format!(
                        "{} = {v} rad is outside its URDF limits [{}, {}] rad",
                        names[k], limit.lower, limit.upper
                    ),
                );
            }
        }
        let z = q0[2];
        if z <= 0.0 {
            return err(
                &from_q(2),
                format!("the body starts at z = {z} m, not above the ground (z > 0)"),
            );
        }
        let tool = forward_kinematics(robot, q0).position;
        if tool.z <= 0.0 {
            return err(
                from,
                format!(
                    "the tool point starts at z = {:.4} m, not above the ground (z > 0)",
                    tool.z
                ),
            );
        }
        if self.limits.min_altitude >= z {
            return err(
                "limits.min_altitude",
                format!(
                    "{} m must be below the starting body altitude {z:.4} m ({})",
                    self.limits.min_altitude,
                    from_q(2)
                ),
            );
        }
        let e = (q0.fixed_rows::<3>(0) - reference.fixed_rows::<3>(0)).norm();
        if e >= self.limits.max_position_error {
            return err(
                "limits.max_position_error",
                format!(
                    "{} m must exceed the start's {e:.3} m distance from its reference ({from})",
                    self.limits.max_position_error
                ),
            );
        }
        let (lower, upper) = robot.gripper_range();
        let payload_mass = self.payload.as_ref().map_or(0.0, |p| p.mass);
        let weight = (robot.total_mass() + payload_mass) * robot.gravity;
        let thrust: f64 = robot.input_limits()[..4].iter().map(|l| l.1).sum();
        if weight > THRUST_MARGIN * thrust {
            let (field, what) = match &self.payload {
                Some(p) => (
                    "payload.mass",
                    format!("{} kg with the {:.3} kg robot", p.mass, robot.total_mass()),
                ),
                None => ("", format!("the {:.3} kg robot", robot.total_mass())),
            };
            return err(
                field,
                format!(
                    "{what} weighs {weight:.2} N, more than {:.0} % of the rotors' {thrust:.2} N maximum thrust ({:.2} N): it cannot be lifted with a margin",
                    THRUST_MARGIN * 100.0,
                    THRUST_MARGIN * thrust
                ),
            );
        }
        if let Some(p) = &self.payload {
            if let Some(widest) = finger_gap(robot, upper)
                && p.size >= widest
            {
                return err(
                    "payload.size",
                    format!(
                        "a {} m cube does not fit the gripper: the fingers open to at most {widest:.4} m (finger joint limit {upper})",
                        p.size
                    ),
                );
            }
            if let Some(closed) = finger_gap(robot, lower)
                && p.size <= closed
            {
                return err(
                    "payload.size",
                    format!(
                        "a {} m cube slips through the gripper: the fingers close to {closed:.4} m (finger joint limit {lower})",
                        p.size
                    ),
                );
            }
        }
        self.gripper.validate(robot).map_err(from_sim)
    }

    /// The control period (s).
    pub fn control_dt(&self) -> f64 {
        1.0 / self.control_rate
    }

    /// Control periods per logged frame.
    pub fn log_every(&self) -> usize {
        (self.control_rate / self.outputs.log_rate).round().max(1.0) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_finds_keys_in_tables_and_arrays() {
        let t = "name = \"a\"\n[physics]\ndt = 1\n[[stands]]\nname = \"a\"\nwidth = [1, 1]\n[[stands]]\nname = \"b\"\nwidth = [0, 1]\n";
        assert_eq!(locate(t, "name"), Some(1));
        assert_eq!(locate(t, "physics.dt"), Some(3));
        assert_eq!(locate(t, "stands[1].width"), Some(9));
        assert_eq!(locate(t, "stands[0].width"), Some(6));
        assert_eq!(locate(t, "stands[1]"), Some(7));
        assert_eq!(locate(t, "stands[0].width[1] (y)"), Some(6));
        assert_eq!(locate(t, "stands[5].width"), Some(4));
        assert_eq!(locate(t, "physics.friction"), None);
        assert_eq!(locate(t, ""), None);
    }

    #[test]
    fn locate_follows_the_document_not_the_layout() {
        // Dotted keys, inline tables, a multi-line array and a header with a comment.
        let t = "physics.dt = 1\nwind = { mean_speed = 2 }\n[initial]\nq = [\n  0,\n  1,\n]\n[[waypoints]]   # lift\ntime = 0\n";
        assert_eq!(locate(t, "physics.dt"), Some(1));
        assert_eq!(locate(t, "wind.mean_speed"), Some(2));
        assert_eq!(locate(t, "initial.q"), Some(4));
        assert_eq!(locate(t, "initial.q[1]"), Some(6));
        assert_eq!(locate(t, "initial.q[7]"), Some(4));
        assert_eq!(locate(t, "waypoints[0]"), Some(8));
        assert_eq!(locate(t, "waypoints[0].time"), Some(9));
    }

    #[test]
    fn a_type_error_names_the_key_of_its_value() {
        let at = |t: &str, needle: &str| key_at(t, t.find(needle).unwrap());
        let t = "name = \"a\"\n[physics]\ndt = \"x\"\nwind = { mean_speed = \"y\", gust_std = 1 }\n[[waypoints]]\nposition = [0, \"z\", 1]\n";
        assert_eq!(at(t, "\"x\"").as_deref(), Some("dt"));
        assert_eq!(at(t, "\"y\"").as_deref(), Some("mean_speed"));
        assert_eq!(at(t, "{").as_deref(), Some("wind"));
        assert_eq!(at(t, "\"z\"").as_deref(), Some("position"));
        assert_eq!(at(t, "[physics]"), None);
    }
}
