//! Scene files (`scenes/*.toml`): typed, `deny_unknown_fields`, with errors that name the file,
//! the line and the field.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use uam_control::ControllerConfig;
use uam_control::trajectory::Waypoint;
use uam_model::sensors::NoiseConfig;
use uam_model::wind::WindConfig;
use uam_sim::config::{GripperConfig, PayloadConfig, PhysicsConfig, StandConfig};
use uam_sim::runner::DivergenceLimits;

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
}

/// Open or closed.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum GripperAction {
    /// Open.
    Open,
    /// Close.
    Close,
}

/// A timed gripper command.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GripperEvent {
    /// Time (s).
    pub time: f64,
    /// What to do.
    pub action: GripperAction,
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
    #[serde(default)]
    pub q: Option<[f64; 8]>,
    /// Whether the gripper starts open.
    #[serde(default = "default_open")]
    pub gripper: GripperAction,
}

fn default_open() -> GripperAction {
    GripperAction::Open
}

impl Default for InitialState {
    fn default() -> Self {
        Self {
            q: None,
            gripper: GripperAction::Open,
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
    /// Short name.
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
    pub limits: Limits,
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

/// Divergence limits (serde mirror of [`DivergenceLimits`]).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Largest |roll| or |pitch| (rad).
    #[serde(default = "d_tilt")]
    pub max_tilt: f64,
    /// Lowest body altitude (m).
    #[serde(default = "d_alt")]
    pub min_altitude: f64,
    /// Largest distance from the reference (m).
    #[serde(default = "d_err")]
    pub max_position_error: f64,
}

fn d_tilt() -> f64 {
    DivergenceLimits::default().max_tilt
}
fn d_alt() -> f64 {
    DivergenceLimits::default().min_altitude
}
fn d_err() -> f64 {
    DivergenceLimits::default().max_position_error
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_tilt: d_tilt(),
            min_altitude: d_alt(),
            max_position_error: d_err(),
        }
    }
}

impl Limits {
    /// As the runner's type.
    pub fn to_runner(&self) -> DivergenceLimits {
        DivergenceLimits {
            max_tilt: self.max_tilt,
            min_altitude: self.min_altitude,
            max_position_error: self.max_position_error,
        }
    }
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

/// The 1-based line of byte offset `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Finds the line of a dotted field such as `physics.dt` or `stands[1].width` in a TOML text
/// (best effort: table headers and keys at the start of a line).
pub fn locate(text: &str, field: &str) -> Option<usize> {
    let mut parts: Vec<(String, Option<usize>)> = field
        .split('.')
        .map(|p| match p.find('[') {
            Some(i) => (
                p[..i].to_string(),
                p[i + 1..]
                    .trim_end_matches(']')
                    .split(']')
                    .next()
                    .and_then(|n| n.parse().ok()),
            ),
            None => (p.to_string(), None),
        })
        .collect();
    let key = parts.pop()?.0;
    let table = parts
        .iter()
        .map(|(n, _)| n.as_str())
        .collect::<Vec<_>>()
        .join(".");
    let index = parts.last().and_then(|(_, i)| *i);
    let mut in_table = table.is_empty();
    let mut seen = 0usize;
    for (n, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if l.starts_with('[') {
            let header = l.trim_matches(|c| c == '[' || c == ']').trim();
            in_table = false;
            if header == table {
                if l.starts_with("[[") {
                    in_table = index.is_none_or(|i| i == seen);
                    seen += 1;
                } else {
                    in_table = true;
                }
            }
            continue;
        }
        if in_table && l.split('=').next().map(str::trim) == Some(key.as_str()) {
            return Some(n + 1);
        }
    }
    None
}

impl Scene {
    /// Reads and checks a scene file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            path: path.to_path_buf(),
            line: None,
            message: format!("cannot read: {e}"),
        })?;
        Self::parse(&text, path)
    }

    /// Parses and checks a scene text (`path` for messages).
    pub fn parse(text: &str, path: &Path) -> Result<Self, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|s| line_of(text, s.start));
            let mut message = e.message().trim().replace('\n', " ");
            // Name the field when the message does not (type errors): the key on that line.
            if let Some(key) = line
                .and_then(|l| text.lines().nth(l - 1))
                .and_then(|l| l.split_once('='))
                .map(|(k, _)| k.trim().to_string())
                .filter(|k| !k.is_empty() && !k.starts_with('[') && !message.contains(k.as_str()))
            {
                message = format!("field `{key}`: {message}");
            }
            SceneError {
                path: path.to_path_buf(),
                line,
                message,
            }
        })?;
        scene.validate().map_err(|(field, message)| SceneError {
            path: path.to_path_buf(),
            line: locate(text, &field),
            message: format!("{field}: {message}"),
        })?;
        Ok(scene)
    }

    /// Semantic checks; the error is `(field, message)`.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return err("duration", format!("{} s must be positive", self.duration));
        }
        if !(self.control_rate.is_finite() && self.control_rate > 0.0) {
            return err(
                "control_rate",
                format!("{} Hz must be positive", self.control_rate),
            );
        }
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
        if !(self.outputs.log_rate > 0.0 && self.outputs.log_rate <= self.control_rate) {
            return err(
                "outputs.log_rate",
                format!("{} Hz must be in (0, control_rate]", self.outputs.log_rate),
            );
        }
        if !(self.outputs.transform_rate > 0.0 && self.outputs.transform_rate.is_finite()) {
            return err("outputs.transform_rate", "must be positive".into());
        }
        fn split(e: impl std::fmt::Display) -> (String, String) {
            let s = e.to_string();
            match (s.find('`'), s.rfind('`')) {
                (Some(a), Some(b)) if b > a => (s[a + 1..b].to_string(), s),
                _ => (String::new(), s),
            }
        }
        self.physics.validate().map_err(split)?;
        self.controller.validate().map_err(|e| {
            let (f, m) = split(e);
            (format!("controller.{f}"), m)
        })?;
        self.noise
            .validate()
            .map_err(|e| ("noise".to_string(), e.to_string()))?;
        if let Some(w) = &self.wind {
            w.validate().map_err(split)?;
        }
        for (i, s) in self.stands.iter().enumerate() {
            s.validate(i).map_err(split)?;
        }
        if let Some(p) = &self.payload {
            p.validate(self.stands.len()).map_err(split)?;
        }
        for (i, a) in self.actuator_loss.iter().enumerate() {
            if !(a.scale.is_finite() && a.scale > 0.0 && a.scale <= 2.0 && a.time.is_finite()) {
                return err(
                    &format!("actuator_loss[{i}].scale"),
                    format!("{} must be in (0, 2]", a.scale),
                );
            }
        }
        for (i, g) in self.gripper_events.iter().enumerate() {
            if !g.time.is_finite() || g.time < 0.0 {
                return err(
                    &format!("gripper_events[{i}].time"),
                    format!("{} s must be >= 0", g.time),
                );
            }
        }
        if self.waypoints.is_empty() {
            return err("waypoints", "needs at least one waypoint".into());
        }
        if let Some(q) = &self.initial.q
            && q.iter().any(|x| !x.is_finite())
        {
            return err("initial.q", "contains a non-finite number".into());
        }
        Ok(())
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
    }
}
