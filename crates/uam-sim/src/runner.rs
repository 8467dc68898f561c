//! The staged run loop: every control period, in this order,
//! **events** (gripper, actuator loss) -> **sense** (noisy sensors) -> **reference** ->
//! **control** -> **actuate + integrate** (the plant's physics steps with the wind) ->
//! **record** (statistics every period, a [`Frame`] at the logging rate) -> **check** (NaN,
//! ground, attitude, fly-away).
//!
//! Nothing grows with the duration: frames go to the observer (which streams them to files) and
//! only online statistics stay in memory. Every run ends with a [`Stop`]: completed, diverged,
//! interrupted (the observer asked to stop, e.g. on a signal) or error (the reference or an
//! output failed), and returns everything computed so far.

use std::time::Instant;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use uam_model::RobotModel;
use uam_model::interface::{Controller, ReferenceSource};
use uam_model::kinematics::forward_kinematics;
use uam_model::math::{Vector8, wrap_angle};
use uam_model::record::{Event, EventKind, Frame};
use uam_model::sensors::Sensors;
use uam_model::wind::Wind;

use crate::metrics::{PayloadMetrics, PayloadTracker, RunStats};
use crate::plant::{GripperCommand, Plant, PlantInput};

/// When a run gives up (the `[limits]` table of a scene file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DivergenceLimits {
    /// Largest |roll| or |pitch| (rad).
    pub max_tilt: f64,
    /// Lowest altitude of the body origin (m).
    pub min_altitude: f64,
    /// Largest distance of the body from its reference (m).
    pub max_position_error: f64,
}

impl DivergenceLimits {
    /// Checks the ranges: `max_tilt` in (0, pi/2) rad, `min_altitude` finite and >= 0,
    /// `max_position_error` finite and > 0.
    pub fn validate(&self) -> Result<(), crate::SimError> {
        let err = |f: &str, detail: String| {
            Err(crate::SimError::InvalidConfig {
                field: format!("limits.{f}"),
                detail,
            })
        };
        if !(self.max_tilt > 0.0 && self.max_tilt < std::f64::consts::FRAC_PI_2) {
            return err(
                "max_tilt",
                format!("{} rad must be in (0, pi/2)", self.max_tilt),
            );
        }
        if !(self.min_altitude.is_finite() && self.min_altitude >= 0.0) {
            return err(
                "min_altitude",
                format!("{} m must be finite and >= 0", self.min_altitude),
            );
        }
        if !(self.max_position_error.is_finite() && self.max_position_error > 0.0) {
            return err(
                "max_position_error",
                format!("{} m must be finite and > 0", self.max_position_error),
            );
        }
        Ok(())
    }
}

impl Default for DivergenceLimits {
    fn default() -> Self {
        Self {
            max_tilt: 1.2,
            min_altitude: 0.05,
            max_position_error: 5.0,
        }
    }
}

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Simulated duration (s).
    pub duration: f64,
    /// Control period (s).
    pub control_dt: f64,
    /// A frame is logged every this many control periods.
    pub log_every: usize,
    /// Gripper commands `(time, command)`.
    pub gripper_events: Vec<(f64, GripperCommand)>,
    /// Actuator effectiveness changes `(time, scale)`.
    pub actuator_events: Vec<(f64, f64)>,
    /// Divergence limits.
    pub limits: DivergenceLimits,
    /// Where the payload should end (m, world), for the placement error.
    pub payload_target: Option<Vector3<f64>>,
}

impl RunConfig {
    /// Control periods of the whole run.
    pub fn steps(&self) -> usize {
        // A float beyond usize saturates; callers bound the duration before running.
        (self.duration / self.control_dt).round() as usize
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopKind {
    /// It reached the scene's duration.
    Completed,
    /// The state left the divergence limits (NaN, crash, attitude, fly-away).
    Diverged,
    /// It was asked to stop (a signal) before its end.
    Interrupted,
    /// Something other than the dynamics failed: the reference or an output.
    Error,
}

impl StopKind {
    /// The snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            StopKind::Completed => "completed",
            StopKind::Diverged => "diverged",
            StopKind::Interrupted => "interrupted",
            StopKind::Error => "error",
        }
    }
}

/// How and when a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stop {
    /// Which end.
    pub kind: StopKind,
    /// Why, in words.
    pub reason: String,
    /// Simulated time reached (s).
    pub time_s: f64,
}

impl Stop {
    /// Whether the run reached its end.
    pub fn is_complete(&self) -> bool {
        self.kind == StopKind::Completed
    }
}

/// Why an observer wants the run to stop.
#[derive(Debug, Clone, PartialEq)]
pub enum StopRequest {
    /// Interrupted from outside (a signal); the reason names it.
    Interrupt(String),
    /// An output failed (a full disk, a closed viewer).
    Failure(String),
}

/// Events kept in [`RunOutput::events`]; later ones are counted, not stored, so memory stays
/// bounded however long the run (they still reach the observer).
pub const MAX_EVENTS: usize = 10_000;

/// Everything a run produced, complete or not. Frames are not kept: the observer receives them.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Events, in time order (the first [`MAX_EVENTS`]).
    pub events: Vec<Event>,
    /// Events that happened beyond [`MAX_EVENTS`].
    pub events_dropped: usize,
    /// Control periods simulated.
    pub steps: usize,
    /// Frames given to the observer.
    pub frames_logged: usize,
    /// Simulated time reached (s).
    pub sim_time: f64,
    /// Wall-clock time of the loop (s).
    pub wall_time: f64,
    /// How the run ended.
    pub stop: Stop,
    /// Tracking, effort and saturation statistics over every control period.
    pub stats: RunStats,
    /// Payload results.
    pub payload: PayloadMetrics,
}

/// Callbacks of a run (outputs, progress, live recording, interruption).
pub trait RunObserver {
    /// Called with every logged frame.
    fn frame(&mut self, _step: u64, _frame: &Frame) {}
    /// Called with every event.
    fn event(&mut self, _event: &Event) {}
    /// Called about every simulated 0.1 s.
    fn progress(&mut self, _time: f64, _duration: f64) {}
    /// Called once every control period, before it starts: `Some` stops the run there.
    fn poll(&mut self) -> Option<StopRequest> {
        None
    }
}

/// An observer that does nothing.
pub struct NoObserver;

impl RunObserver for NoObserver {}

/// An observer that keeps every frame in memory: for tests and short runs only (a long run
/// streams its frames instead).
#[derive(Debug, Default)]
pub struct CollectFrames(pub Vec<Frame>);

impl RunObserver for CollectFrames {
    fn frame(&mut self, _step: u64, frame: &Frame) {
        self.0.push(*frame);
    }
}

/// The parts of a run.
pub struct RunParts<'a> {
    /// The robot.
    pub robot: &'a RobotModel,
    /// The engine.
    pub plant: &'a mut dyn Plant,
    /// The controller (sees only measurements).
    pub controller: &'a mut dyn Controller,
    /// The reference.
    pub reference: &'a mut dyn ReferenceSource,
    /// The sensors.
    pub sensors: Sensors,
    /// The wind, if any.
    pub wind: Option<Wind>,
}

/// Runs the scene to its end or to divergence.
pub fn run(parts: RunParts<'_>, config: &RunConfig, observer: &mut dyn RunObserver) -> RunOutput {
    let RunParts {
        robot,
        plant,
        controller,
        reference,
        mut sensors,
        mut wind,
    } = parts;
    let dt = config.control_dt;
    let steps = config.steps();
    let progress_every = ((0.1 / dt).round() as usize).max(1);
    let mut out = RunOutput {
        events: Vec::new(),
        events_dropped: 0,
        steps: 0,
        frames_logged: 0,
        sim_time: 0.0,
        wall_time: 0.0,
        stop: Stop {
            kind: StopKind::Completed,
            reason: "reached the scene's duration".into(),
            time_s: 0.0,
        },
        stats: RunStats::default(),
        payload: PayloadMetrics::default(),
    };
    let mut ended: Option<(StopKind, String)> = None;
    let mut tracker = PayloadTracker::new(config.payload_target);
    let mut gripper_events = config.gripper_events.clone();
    gripper_events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut actuator_events = config.actuator_events.clone();
    actuator_events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut next_gripper, mut next_actuator) = (0, 0);
    let mut was_saturated = false;
    // The engine's state, read once per period: after each step (and again after an event,
    // which may change it: the analytic plant attaches the payload when the gripper closes).
    let mut state = plant.state();
    let started = Instant::now();
    let emit = |out: &mut RunOutput,
                observer: &mut dyn RunObserver,
                time: f64,
                kind: EventKind,
                detail: String| {
        let e = Event { time, kind, detail };
        observer.event(&e);
        if out.events.len() < MAX_EVENTS {
            out.events.push(e);
        } else {
            out.events_dropped += 1;
        }
    };

    for k in 0..steps {
        let t = k as f64 * dt;
        // 0. stop requests (signals, failed outputs)
        if let Some(request) = observer.poll() {
            ended = Some(match request {
                StopRequest::Interrupt(why) => (StopKind::Interrupted, why),
                StopRequest::Failure(why) => (StopKind::Error, why),
            });
            break;
        }
        // 1. events
        while next_gripper < gripper_events.len() && gripper_events[next_gripper].0 <= t + 1e-9 {
            let cmd = gripper_events[next_gripper].1;
            plant.command_gripper(cmd);
            state = plant.state();
            let (kind, what) = match cmd {
                GripperCommand::Close => (EventKind::Grasp, "gripper closes"),
                GripperCommand::Open => (EventKind::Release, "gripper opens"),
            };
            tracker.command(cmd);
            emit(&mut out, observer, t, kind, what.into());
            next_gripper += 1;
        }
        while next_actuator < actuator_events.len() && actuator_events[next_actuator].0 <= t + 1e-9
        {
            let s = actuator_events[next_actuator].1;
            plant.set_actuator_scale(s);
            state = plant.state();
            emit(
                &mut out,
                observer,
                t,
                EventKind::ActuatorLoss,
                format!("actuator effectiveness x{s}"),
            );
            next_actuator += 1;
        }
        // 2. sense
        let truth = state.truth;
        let measurement = sensors.measure(&truth);
        // 3. reference
        let r = match reference.sample(t) {
            Ok(r) => r,
            Err(e) => {
                ended = Some((StopKind::Error, e.to_string()));
                break;
            }
        };
        // 4. control
        let c = controller.step(&measurement, &r.reference);
        let d = &c.diagnostics;
        // 5. actuate + integrate
        let q = truth.q;
        let wind_force = match &wind {
            Some(w) => w.force(t, q[2], q[4], q[5]),
            None => Vector3::zeros(),
        };
        // 6. record (the state at t and the input applied over [t, t + dt))
        let mut q_des = r.reference.q;
        q_des[4] = d.theta_des;
        q_des[5] = d.phi_des;
        let fk = forward_kinematics(robot, &q);
        let ee_euler = Vector3::from(fk.euler_zyx);
        let payload = state.payload;
        if let Some(f) = state.contact_force {
            tracker.add_force(f);
        }
        out.stats.add(
            &q,
            &q_des,
            &fk.position,
            &fk.rotation,
            &r.ee_position,
            &r.ee_rotation,
            &c.u,
            d.saturated,
        );
        if let Some(kind) = tracker.update(t, &payload, &fk) {
            let detail = match kind {
                EventKind::LiftOff => "payload leaves its stand".to_string(),
                EventKind::Placed => "payload rests on a stand".to_string(),
                _ => String::new(),
            };
            emit(&mut out, observer, t, kind, detail);
        }
        if d.saturated && !was_saturated {
            emit(
                &mut out,
                observer,
                t,
                EventKind::SaturationStart,
                "an actuator limit is active".into(),
            );
        }
        was_saturated = d.saturated;
        if k % config.log_every.max(1) == 0 {
            let frame = Frame {
                time: t,
                q,
                q_des,
                gripper: state.gripper,
                ee_position: fk.position,
                ee_euler,
                ee_position_des: r.ee_position,
                ee_euler_des: r.ee_euler,
                u: c.u,
                disturbance: d.disturbance,
                wind_force,
                payload: payload.map(|p| p.pose),
                contact_force: state.contact_force,
                saturated: d.saturated,
                measured: measurement,
            };
            observer.frame(k as u64, &frame);
            out.frames_logged += 1;
        }
        match plant.step(
            &PlantInput {
                u: c.u,
                wind: wind_force,
            },
            dt,
        ) {
            Ok(s) => state = s,
            Err(e) => {
                out.steps = k + 1;
                let kind = match e {
                    crate::SimError::Diverged { .. } => StopKind::Diverged,
                    _ => StopKind::Error,
                };
                ended = Some((kind, e.to_string()));
                break;
            }
        }
        if let Some(w) = &mut wind {
            w.advance(dt);
        }
        out.steps = k + 1;
        // 7. check
        if let Some(reason) = check(&state.truth.q, &r.reference.q, &config.limits) {
            ended = Some((StopKind::Diverged, reason));
            break;
        }
        if k % progress_every == 0 {
            observer.progress(t, config.duration);
        }
    }
    out.sim_time = out.steps as f64 * dt;
    if let Some((kind, reason)) = ended {
        if kind == StopKind::Diverged {
            let t = out.sim_time;
            emit(&mut out, observer, t, EventKind::Diverged, reason.clone());
        }
        out.stop.kind = kind;
        out.stop.reason = reason;
    }
    out.stop.time_s = out.sim_time;
    out.payload = tracker.finish(state.payload.as_ref());
    out.wall_time = started.elapsed().as_secs_f64();
    out
}

fn check(q: &Vector8, q_ref: &Vector8, limits: &DivergenceLimits) -> Option<String> {
    if q.iter().any(|x| !x.is_finite()) {
        return Some("non-finite state".into());
    }
    if q[2] < limits.min_altitude {
        return Some(format!(
            "crashed: body at z = {:.3} m is below {} m",
            q[2], limits.min_altitude
        ));
    }
    for (i, name) in [(4, "pitch"), (5, "roll")] {
        if wrap_angle(q[i]).abs() > limits.max_tilt {
            return Some(format!(
                "{name} {:.3} rad beyond {} rad",
                q[i], limits.max_tilt
            ));
        }
    }
    let e = (q.fixed_rows::<3>(0) - q_ref.fixed_rows::<3>(0)).norm();
    if e > limits.max_position_error {
        return Some(format!(
            "body {e:.2} m from its reference (more than {} m)",
            limits.max_position_error
        ));
    }
    None
}
