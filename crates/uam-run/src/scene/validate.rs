//! The checks of a scene that need no robot: every value's range (docs/scenes.md), the
//! waypoints' order, the events' times, the tool path's segments.

use nalgebra::Vector3;
use uam_control::trajectory::{PATH_CHECK_BATCH, PATH_CHECK_STEP, TaskTrajectory, Waypoint};
use uam_control::{ControlError, TaskPath};
use uam_model::math::wrap_angle;

use uam_model::sensors::NoiseConfig;

use super::{EngineKind, FieldError, MAX_NAME_CHARS, PathConfig, Scene, SensingKind};

/// The longest rotor time constant a scene may set (`motor_time_constant`, s).
const MAX_MOTOR_TIME_CONSTANT: f64 = 1.0;

/// How far (m) the tool's reference may move along a contact task's normal while the force
/// loop holds the tool (`[force.start, force.end]`): the loop owns that axis, so the path must
/// stay in the surface's plane.
pub(super) const FORCE_PLANE_TOLERANCE: f64 = 1e-3;

impl Scene {
    /// The contact task's checks: `[force]` within the run, Rapier only (the analytic engine
    /// has no contacts, so a wrist sensor there would read nothing); `[force_sensor]` only
    /// with a task.
    pub fn validate_force(&self) -> Result<(), FieldError> {
        match (&self.force, &self.force_sensor) {
            (None, None) => Ok(()),
            (None, Some(_)) => Err(FieldError::new(
                "force_sensor",
                "a wrist force sensor needs a contact task ([force])".to_string(),
            )),
            (Some(task), sensor) => {
                self.validate_force_engine()?;
                task.validate(self.duration)?;
                sensor
                    .unwrap_or_default()
                    .validate(self.duration, self.control_dt())?;
                Ok(())
            }
        }
    }

    /// With a contact task, the tool's reference stays in the surface's plane while the force
    /// loop holds it: over `[force.start, force.end]` (cut at the run's duration) its position
    /// along the task's normal stays within `FORCE_PLANE_TOLERANCE` (1 mm) of its value at
    /// `force.start`. The waypoints are checked exactly (each blend runs straight from one
    /// waypoint to the next, so its extremes are at the waypoints and the window's ends); the
    /// tool path `path` (flown from the last waypoint's time) every `PATH_CHECK_STEP` s of
    /// the window and at each segment's end, calling `watch` every `PATH_CHECK_BATCH`
    /// samples like the path's reachability check (at most as many samples as it). The error
    /// names the waypoint or the segment, and the time.
    pub fn check_force_plane(
        &self,
        path: Option<&TaskPath>,
        watch: &mut dyn FnMut(f64) -> Result<(), String>,
    ) -> Result<(), FieldError> {
        let Some(task) = &self.force else {
            return Ok(());
        };
        let n = task.unit_normal();
        let waypoints = TaskTrajectory::new(self.waypoints.clone())?;
        let (start, end) = (task.start, task.end.min(self.duration));
        let t_path = self.waypoints.last().map_or(0.0, |w| w.time);
        let reference = |t: f64| match path {
            Some(p) if t >= t_path => p.sample(t - t_path).position,
            _ => waypoints.sample(t).position,
        };
        let plane = n.dot(&reference(start));
        let off = |field: String, t: f64, position: &Vector3<f64>| {
            let d = n.dot(position) - plane;
            if d.abs() <= FORCE_PLANE_TOLERANCE {
                return Ok(());
            }
            Err(FieldError::new(
                field,
                format!(
                    "the tool's reference moves {d:+.4} m along the force normal at t = {t} s, inside the force window [force.start, force.end] = [{}, {}] s: the force loop owns that axis, so the path must stay in the surface's plane (within {FORCE_PLANE_TOLERANCE} m of where it is at force.start)",
                    task.start, task.end
                ),
            ))
        };
        // The waypoints: each one inside the window, and the blend cut by the window's end.
        for (i, w) in self.waypoints.iter().enumerate() {
            if w.time > start && w.time <= end {
                off(
                    format!("waypoints[{i}].position"),
                    w.time,
                    &Vector3::from(w.position),
                )?;
            }
            if i > 0 && self.waypoints[i - 1].time < end && end < w.time && end > start {
                off(
                    format!("waypoints[{i}].position"),
                    end,
                    &waypoints.sample(end).position,
                )?;
            }
        }
        let Some(p) = path else {
            return Ok(());
        };
        // The path, in its own time: the window's part of it that the run flies.
        let (from, to) = ((start - t_path).max(0.0), (end - t_path).min(p.duration()));
        if to < from {
            return Ok(());
        }
        let count = ((to - from) / PATH_CHECK_STEP).ceil() as usize;
        let mut k = 0;
        let check = |k: usize, tau: f64| {
            off(
                format!("path.segment[{k}]"),
                t_path + tau,
                &p.sample(tau).position,
            )
        };
        for i in 0..=count {
            if i % PATH_CHECK_BATCH == 0
                && i > 0
                && let Err(why) = watch(i as f64 / count as f64)
            {
                return Err(FieldError::new(
                    "force",
                    format!("the force window's plane check stopped: {why}"),
                ));
            }
            let tau = (from + i as f64 * PATH_CHECK_STEP).min(to);
            // Each segment ending before this sample is checked at its end too.
            while let Some(next) = p.segment_start(k + 1).filter(|&s| s <= tau) {
                if next > from {
                    check(k, next)?;
                }
                k += 1;
            }
            check(k, tau)?;
        }
        Ok(())
    }

    /// The contact task's engine check alone (Rapier: the analytic engine has no contacts),
    /// for a run built after an `--engine` override. The task's times are checked against the
    /// scene's duration (and again against a `--duration` override) when the scene is
    /// prepared, not here: a run's first-period check (`uam study`, `uam sweep`) builds the
    /// run with a one-period duration.
    pub fn validate_force_engine(&self) -> Result<(), FieldError> {
        if self.force.is_some() && self.engine != EngineKind::Rapier {
            return Err(FieldError::new(
                "force",
                format!(
                    "a contact task needs engine = \"rapier\": the {} engine has no contacts",
                    self.engine.name()
                ),
            ));
        }
        Ok(())
    }

    /// `motor_time_constant`'s rule: its value's range ([`Scene::check_motor_time_constant`],
    /// which each end of a `[randomize]` range goes through too), and only with
    /// `actuators = "dynamic"`.
    pub fn validate_motor_time_constant(&self) -> Result<(), FieldError> {
        let Some(tau) = self.motor_time_constant else {
            return Ok(());
        };
        Self::check_motor_time_constant(tau)?;
        if !self.actuators.is_dynamic() {
            return Err(FieldError::new(
                "motor_time_constant",
                format!("{tau} s needs actuators = \"dynamic\" (ideal rotors have no lag)"),
            ));
        }
        Ok(())
    }

    /// A `motor_time_constant` value's range: finite, in `0..=MAX_MOTOR_TIME_CONSTANT` s (the
    /// scene's value and each end of a `[randomize]` range).
    pub fn check_motor_time_constant(tau: f64) -> Result<(), FieldError> {
        if tau.is_finite() && (0.0..=MAX_MOTOR_TIME_CONSTANT).contains(&tau) {
            Ok(())
        } else {
            Err(FieldError::new(
                "motor_time_constant",
                format!("{tau} s must be finite and in 0..={MAX_MOTOR_TIME_CONSTANT} s"),
            ))
        }
    }

    /// Semantic checks that need no robot (ranges in docs/scenes.md); the error names the
    /// field as a dotted path such as `limits.max_tilt`.
    pub fn validate(&self) -> Result<(), FieldError> {
        let err = |f: &str, m: String| Err(FieldError::new(f, m));
        validate_header(&self.name, self.duration, self.control_rate)?;
        self.physics.validate()?;
        let max_delay = uam_sim::actuated_plant::MAX_COMMAND_DELAY;
        if !(0..=max_delay as i64).contains(&self.command_delay) {
            return err(
                "command_delay",
                format!(
                    "{} must be a whole number of control periods in 0..={max_delay}",
                    self.command_delay
                ),
            );
        }
        if self.command_delay > 0 && !self.actuators.is_dynamic() {
            return err(
                "command_delay",
                format!(
                    "{} periods needs actuators = \"dynamic\" (the delay is part of the actuator dynamics)",
                    self.command_delay
                ),
            );
        }
        self.validate_motor_time_constant()?;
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
        self.limits.validate()?;
        self.controller.validate()?;
        self.noise.validate()?;
        self.validate_sensing()?;
        if let Some(w) = &self.wind {
            w.validate()?;
        }
        self.validate_force()?;
        for (i, s) in self.stands.iter().enumerate() {
            s.validate(i)?;
        }
        if let Some(p) = &self.payload {
            p.validate(self.stands.len())?;
            for (key, i) in [
                ("payload.stand", p.stand),
                ("payload.target_stand", p.target_stand),
            ] {
                let s = &self.stands[i];
                if !s.is_level() {
                    return err(
                        key,
                        format!(
                            "stand {i} (\"{}\") is a panel with normal {:?}, not level: a payload rests and is placed only on a level stand (normal +z)",
                            s.name,
                            s.normal.unwrap_or([0.0, 0.0, 1.0])
                        ),
                    );
                }
            }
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
        validate_tool_reference(&self.waypoints, self.path.as_ref())?;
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
        crate::randomization::Randomization::of_scene(self)?;
        Ok(())
    }

    /// The sensing model's checks (docs/scenes.md): with `sensing = "paper"` no `[sensors]`
    /// or `[estimator]` table (they would be ignored); with `"onboard"` a pose source, no
    /// `[noise]` (the paper's model), every sensor key in range against the duration and the
    /// control period (`sensors.mocap.latency`), and the estimator's settings valid.
    pub fn validate_sensing(&self) -> Result<(), FieldError> {
        match self.sensing {
            SensingKind::Paper => {
                for (given, table) in [
                    (self.sensors.is_some(), "sensors"),
                    (self.estimator.is_some(), "estimator"),
                ] {
                    if given {
                        return Err(FieldError::new(
                            table,
                            "is read only with sensing = \"onboard\" (this scene's sensing is \"paper\")",
                        ));
                    }
                }
                Ok(())
            }
            SensingKind::Onboard => {
                if self.noise != NoiseConfig::NONE {
                    return Err(FieldError::new(
                        "noise",
                        "is the paper's sensor model; with sensing = \"onboard\" the [sensors] tables set the noise",
                    ));
                }
                let sensors = self.sensors_config();
                if !sensors.has_pose_source() {
                    return Err(FieldError::new(
                        "sensing",
                        "\"onboard\" needs a pose source: add [sensors.mocap] or [sensors.gnss]",
                    ));
                }
                sensors.validate(self.duration, self.control_dt())?;
                sensors.validate_heading()?;
                self.estimator_config().validate()?;
                Ok(())
            }
        }
    }
}

/// The one check of a scene's tool waypoints and tool path (the paper's scenes and the scenes
/// of any robot, [`super::any_robot::AnyScene`]): at least one waypoint, times finite, >= 0
/// and strictly increasing, positions and angles finite, the tool above the ground; the path
/// within [`crate::limits::MAX_PATH_SEGMENTS`] segments and a valid chain
/// ([`TaskPath::new`]).
pub(super) fn validate_tool_reference(
    waypoints: &[Waypoint],
    path: Option<&PathConfig>,
) -> Result<(), FieldError> {
    let err = |f: &str, m: String| Err(FieldError::new(f, m));
    if waypoints.is_empty() {
        return err("waypoints", "needs at least one waypoint".into());
    }
    for (i, w) in waypoints.iter().enumerate() {
        let f = |k: &str| format!("waypoints[{i}].{k}");
        if !(w.time.is_finite() && w.time >= 0.0) {
            return err(&f("time"), format!("{} s must be finite and >= 0", w.time));
        }
        if let Some(prev) = i.checked_sub(1).map(|p| waypoints[p].time)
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
    if let Some(p) = path {
        if p.segment.len() > crate::limits::MAX_PATH_SEGMENTS {
            return err(
                "path.segment",
                format!(
                    "{} segments, more than the limit of {}: join them into fewer, longer segments",
                    p.segment.len(),
                    crate::limits::MAX_PATH_SEGMENTS
                ),
            );
        }
        TaskPath::new(&p.segment).map_err(path_error)?;
    }
    Ok(())
}

/// The checks every scene kind runs on its header (the paper robot's scenes and the scenes of
/// any robot, [`super::any_robot::AnyScene`]): the name is one line of at most
/// [`MAX_NAME_CHARS`] characters, the duration and the control rate are finite and positive.
pub(super) fn validate_header(
    name: &str,
    duration: f64,
    control_rate: f64,
) -> Result<(), FieldError> {
    let err = |f: &str, m: String| Err(FieldError::new(f, m));
    let chars = name.chars().count();
    if chars > MAX_NAME_CHARS || name.chars().any(char::is_control) {
        return err(
            "name",
            format!(
                "must be one line of at most {MAX_NAME_CHARS} characters (it titles plots, progress lines and recordings), not {chars} characters{}",
                if name.chars().any(char::is_control) {
                    " with control characters"
                } else {
                    ""
                }
            ),
        );
    }
    if !(duration.is_finite() && duration > 0.0) {
        return err("duration", format!("{} s must be finite and > 0", duration));
    }
    if !(control_rate.is_finite() && control_rate > 0.0) {
        return err(
            "control_rate",
            format!("{} Hz must be finite and > 0", control_rate),
        );
    }
    Ok(())
}

/// A tool path's error as the failure of its field under `path.`.
fn path_error(e: ControlError) -> FieldError {
    match e {
        ControlError::InvalidPath { field, detail } => {
            FieldError::new(format!("path.{field}"), detail)
        }
        ControlError::PathDiscontinuity { segment, .. } => {
            FieldError::new(format!("path.segment[{segment}]"), e.to_string())
        }
        other => FieldError::new("path", other.to_string()),
    }
}
