//! One run, a control period at a time: the stepper under [`crate::runner::run`] and under any
//! loop that drives the robot from outside (the Python step API, a policy).
//!
//! Every period is [`Episode::sense`] (the stages **events** -> **sense** -> **reference**),
//! then the caller's control, then [`Episode::act`] (the stages **record** -> **actuate +
//! integrate** -> **check**). Each stage is a method of its own, named after it. The sense
//! stage is one of two models ([`Sensing`]): the paper's sensors, whose measurement the
//! controller reads as it is, or onboard sensors whose readings an estimator turns into the
//! measurement (sense -> estimate). `run` is exactly `sense`, `Controller::step`, `act` in a loop, so a run driven from outside with the
//! built-in controller's outputs is the same run.

use std::sync::Arc;
use std::time::Instant;

use nalgebra::Vector3;
use uam_model::RobotModel;
use uam_model::interface::{ControlOutput, Measurement, ReferencePoint, ReferenceSource};
use uam_model::kinematics::{StateFrames, forward_kinematics_in};
use uam_model::math::{Vector8, wrap_angle};
use uam_model::record::{Event, EventKind, Frame};
use uam_model::wind::Wind;

use crate::disturbance::DisturbanceTruth;
use crate::force_metrics::ForceTracker;
use crate::metrics::{PayloadMetrics, PayloadTracker, RunStats};
use crate::plant::{GripperCommand, Plant, PlantInput, PlantState};
use crate::run_types::{
    DivergenceLimits, MAX_EVENTS, RunConfig, RunObserver, RunOutput, Stop, StopKind, StopRequest,
};
use crate::sensing::{Onboard, Sensing};
use crate::wrist::Wrist;
use uam_model::onboard::{ForceSensor, SensorFrame};
use uam_model::record::{ForceFrame, SensorWrench};

/// The reason of a run that reached its duration.
const COMPLETED: &str = "reached the scene's duration";

/// What a controller gets at the start of a control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Control period index (0 at the start).
    pub step: usize,
    /// Simulated time (s).
    pub time: f64,
    /// The measurement, as a controller sees it: the paper's noisy sensors, or the onboard
    /// estimator's output.
    pub measurement: Measurement,
    /// The reference at this time.
    pub reference: ReferencePoint,
}

/// The parts an episode runs with, owned (`Box<dyn Plant>`) or borrowed (`&mut dyn Plant`
/// is a `Plant` too); the robot is shared. The controller is not a part: the caller's control
/// closes each period (see [`crate::runner`]).
pub struct EpisodeParts<'a> {
    /// The robot.
    pub robot: Arc<RobotModel>,
    /// The engine.
    pub plant: Box<dyn Plant + 'a>,
    /// The reference.
    pub reference: Box<dyn ReferenceSource + 'a>,
    /// The sensing model (the paper's sensors, or onboard sensors and an estimator).
    pub sensing: Sensing,
    /// The wind, if any.
    pub wind: Option<Wind>,
}

/// A run in progress.
pub struct Episode<'a> {
    robot: Arc<RobotModel>,
    plant: Box<dyn Plant + 'a>,
    reference: Box<dyn ReferenceSource + 'a>,
    sensing: Sensing,
    /// The period whose onboard measurement was taken, and that measurement (an estimator
    /// is updated once per period).
    sensed: Option<(usize, Measurement)>,
    wind: Option<Wind>,
    config: RunConfig,
    steps: usize,
    progress_every: usize,
    /// The period `sense` opened and `act` has not closed.
    pending: Option<Observation>,
    /// The next period's index.
    k: usize,
    state: PlantState,
    /// `R_b`, `omega_b` and the arm's frames at `state` (the engine's, or evaluated here).
    frames: StateFrames,
    tracker: PayloadTracker,
    gripper_events: Vec<(f64, GripperCommand)>,
    actuator_events: Vec<(f64, f64)>,
    next_gripper: usize,
    next_actuator: usize,
    was_saturated: bool,
    /// The true lumped disturbance, where the run measures it.
    disturbance: Option<DisturbanceTruth>,
    /// The wrist force sensor and the contact task's figures, where the run has a task.
    force: Option<(Wrist, ForceTracker)>,
    ended: Option<(StopKind, String)>,
    out: RunOutput,
    started: Instant,
}

impl<'a> Episode<'a> {
    /// An episode at t = 0, before its first period.
    pub fn new(parts: EpisodeParts<'a>, config: &RunConfig) -> Self {
        let EpisodeParts {
            robot,
            plant,
            reference,
            sensing,
            wind,
        } = parts;
        let mut gripper_events = config.gripper_events.clone();
        gripper_events.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut actuator_events = config.actuator_events.clone();
        actuator_events.sort_by(|a, b| a.0.total_cmp(&b.0));
        // The engine's state, read once per period: after each step (and again after an
        // event, which may change it: the analytic plant attaches the payload when the gripper
        // closes).
        let state = plant.state();
        let frames = frames_of(&*plant, &robot, &state);
        let disturbance = config
            .disturbance
            .map(|nominal| DisturbanceTruth::new(robot.rotors.clone(), nominal));
        Self {
            robot,
            plant,
            reference,
            sensing,
            sensed: None,
            wind,
            steps: config.steps(),
            progress_every: ((0.1 / config.control_dt).round() as usize).max(1),
            config: config.clone(),
            pending: None,
            k: 0,
            state,
            frames,
            tracker: PayloadTracker::new(config.payload_target),
            gripper_events,
            actuator_events,
            next_gripper: 0,
            next_actuator: 0,
            was_saturated: false,
            disturbance,
            force: config.force.map(|f| {
                (
                    Wrist::new(ForceSensor::new(&f.sensor, config.control_dt, f.seed)),
                    ForceTracker::new(f.task),
                )
            }),
            ended: None,
            out: RunOutput {
                events: Vec::new(),
                events_dropped: 0,
                steps: 0,
                frames_logged: 0,
                sim_time: 0.0,
                wall_time: 0.0,
                stop: Stop {
                    kind: StopKind::Completed,
                    reason: COMPLETED.into(),
                    time_s: 0.0,
                },
                stats: RunStats::default(),
                payload: PayloadMetrics::default(),
                estimation: None,
                disturbance: None,
                force: None,
            },
            started: Instant::now(),
        }
    }

    /// Whether the episode has ended (its duration reached, a divergence, a failure or a stop
    /// request).
    pub fn is_over(&self) -> bool {
        self.ended.is_some() || self.k >= self.steps
    }

    /// How it ended so far: `None` while running.
    pub fn stop_kind(&self) -> Option<StopKind> {
        match &self.ended {
            Some((k, _)) => Some(*k),
            None if self.k >= self.steps => Some(StopKind::Completed),
            None => None,
        }
    }

    /// Control periods completed.
    pub fn steps_done(&self) -> usize {
        self.out.steps
    }

    /// Control periods of the whole episode.
    pub fn steps_total(&self) -> usize {
        self.steps
    }

    /// The simulated time now (s): the start of the next period.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.config.control_dt
    }

    /// The engine's state now (ground truth: never give it to a controller).
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// The robot.
    pub fn robot(&self) -> &RobotModel {
        &self.robot
    }

    /// The last gripper command of the scene's events so far (`None` before the first).
    pub fn last_gripper_command(&self) -> Option<GripperCommand> {
        self.next_gripper
            .checked_sub(1)
            .map(|i| self.gripper_events[i].1)
    }

    /// The run's settings.
    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// Ends the episode now on a request from outside.
    pub fn request_stop(&mut self, request: StopRequest) {
        if self.ended.is_none() {
            self.ended = Some(match request {
                StopRequest::Interrupt(why) => (StopKind::Interrupted, why),
                StopRequest::Failure(why) => (StopKind::Error, why),
            });
        }
    }

    /// The wrist sensor's latest reading (world frame) into `m` (zero without a sensor).
    fn put_wrist(&self, m: &mut Measurement) {
        let w = self
            .force
            .as_ref()
            .map(|(w, _)| w.world())
            .unwrap_or_default();
        m.wrist_force = w.force;
        m.wrist_torque = w.torque;
    }

    /// Reads the engine's state again (after an event, which may change it).
    fn read_state(&mut self) {
        self.state = self.plant.state();
        self.frames = frames_of(&*self.plant, &self.robot, &self.state);
    }

    fn emit(&mut self, observer: &mut dyn RunObserver, time: f64, kind: EventKind, detail: String) {
        let e = Event { time, kind, detail };
        observer.event(&e);
        if self.out.events.len() < MAX_EVENTS {
            self.out.events.push(e);
        } else {
            self.out.events_dropped += 1;
        }
    }

    /// Opens the next control period: its events (gripper, actuator loss), the measurement
    /// and the reference. `None` when the episode is over (also when the reference fails,
    /// which ends it with an error, and when the onboard estimator fails its health check,
    /// [`uam_model::readings::StateEstimator::failure`], which ends it as diverged). Calling it again before [`Episode::act`] gives the same
    /// observation.
    pub fn sense(&mut self, observer: &mut dyn RunObserver) -> Option<Observation> {
        if let Some(p) = self.pending {
            return Some(p);
        }
        if self.is_over() {
            return None;
        }
        let t = self.time();
        self.events(t, observer);
        let mut measurement = self.measure();
        if let Sensing::Onboard(onboard) = &self.sensing
            && let Some(why) = onboard.estimator().failure()
        {
            // The estimator's health check failed: what the controller would read is no
            // estimate, so the run stops as diverged.
            let reason = format!("the {} estimator failed: {why}", onboard.estimator().name());
            self.ended = Some((StopKind::Diverged, reason));
            return None;
        }
        if let Some((wrist, _)) = &mut self.force {
            let (q, f) = (&self.state.truth.q, &self.frames);
            let tool = forward_kinematics_in(&self.robot, q, &f.rotation, &f.arm);
            wrist.sense(t, &self.robot, &self.state, &tool, &measurement.q());
        }
        self.put_wrist(&mut measurement);
        let reference = match self.reference.sample(t) {
            Ok(r) => r,
            Err(e) => {
                self.ended = Some((StopKind::Error, e.to_string()));
                return None;
            }
        };
        let o = Observation {
            step: self.k,
            time: t,
            measurement,
            reference,
        };
        self.pending = Some(o);
        Some(o)
    }

    /// Stage **events**: the scene's gripper and actuator events due at `t` reach the engine
    /// (the state is read again after each: the analytic plant attaches the payload when the
    /// gripper closes) and the observer.
    fn events(&mut self, t: f64, observer: &mut dyn RunObserver) {
        while self.next_gripper < self.gripper_events.len()
            && self.gripper_events[self.next_gripper].0 <= t + 1e-9
        {
            let cmd = self.gripper_events[self.next_gripper].1;
            self.plant.command_gripper(cmd);
            self.read_state();
            let (kind, what) = match cmd {
                GripperCommand::Close => (EventKind::Grasp, "gripper closes"),
                GripperCommand::Open => (EventKind::Release, "gripper opens"),
            };
            self.tracker.command(cmd);
            self.emit(observer, t, kind, what.into());
            self.next_gripper += 1;
        }
        while self.next_actuator < self.actuator_events.len()
            && self.actuator_events[self.next_actuator].0 <= t + 1e-9
        {
            let s = self.actuator_events[self.next_actuator].1;
            self.plant.set_actuator_scale(s);
            self.read_state();
            self.emit(
                observer,
                t,
                EventKind::ActuatorLoss,
                format!("actuator effectiveness x{s}"),
            );
            self.next_actuator += 1;
        }
    }

    /// Stage **sense** (and, onboard, **estimate**): the paper's sensors' noisy measurement
    /// of the state now (draws noise), or the onboard sensors' readings now fed to the
    /// estimator, whose output is the measurement (once per period: asked again in the same
    /// period, it gives the same measurement).
    fn measure(&mut self) -> Measurement {
        let (truth, rotation, omega_b) = (
            &self.state.truth,
            &self.frames.rotation,
            &self.frames.omega_b,
        );
        match &mut self.sensing {
            Sensing::Paper(sensors) => sensors.measure_in(truth, rotation, omega_b),
            Sensing::Onboard(onboard) => match self.sensed {
                Some((k, m)) if k == self.k => m,
                _ => {
                    let m = onboard.sense(truth, rotation, omega_b);
                    self.sensed = Some((self.k, m));
                    m
                }
            },
        }
    }

    /// Onboard sensing's state (its sensors, estimator and statistics); `None` with the
    /// paper's sensors.
    pub fn onboard(&self) -> Option<&Onboard> {
        match &self.sensing {
            Sensing::Onboard(o) => Some(o),
            Sensing::Paper(_) => None,
        }
    }

    /// What a controller would see now, without opening a period: the open period's
    /// observation, else a fresh measurement of the state now and the reference at this time
    /// (`None` if the reference has none). For the last observation of an episode that ended;
    /// it draws sensor noise, so a run that calls it is no longer the same run.
    pub fn observe_now(&mut self) -> Option<Observation> {
        if let Some(p) = self.pending {
            return Some(p);
        }
        let t = self.time();
        let reference = self.reference.sample(t).ok()?;
        let mut measurement = self.measure();
        self.put_wrist(&mut measurement);
        Some(Observation {
            step: self.k,
            time: t,
            measurement,
            reference,
        })
    }

    /// Closes the period [`Episode::sense`] opened with the controller's output `c`: records
    /// it, holds `c.u` over the period in the engine (which clamps it to the actuator limits),
    /// then checks the new state. Does nothing if no period is open.
    pub fn act(&mut self, c: &ControlOutput, observer: &mut dyn RunObserver) {
        let Some(o) = self.pending.take() else {
            return;
        };
        let wind_force = match &self.wind {
            Some(w) => w.force_at(o.time, self.state.truth.q[2], &self.frames.attitude),
            None => Vector3::zeros(),
        };
        self.record(&o, c, wind_force, observer);
        if self.actuate(c, wind_force) {
            self.check(&o, observer);
        }
    }

    /// Stage **record**: the state at the period's start and the input applied over it, into
    /// the run's statistics, the payload tracker, the events and (at the logging rate) a frame.
    fn record(
        &mut self,
        o: &Observation,
        c: &ControlOutput,
        wind_force: Vector3<f64>,
        observer: &mut dyn RunObserver,
    ) {
        let (k, t) = (self.k, o.time);
        let r = &o.reference;
        let d = &c.diagnostics;
        let q = self.state.truth.q;
        let mut q_des = r.reference.q;
        q_des[4] = d.theta_des;
        q_des[5] = d.phi_des;
        let fk = forward_kinematics_in(&self.robot, &q, &self.frames.rotation, &self.frames.arm);
        let ee_euler = Vector3::from(fk.euler_zyx);
        let payload = self.state.payload;
        if let Some(f) = self.state.contact_force {
            self.tracker.add_force(f);
        }
        let state = &self.state;
        let force = self.force.as_mut().map(|(wrist, tr)| {
            let truth = Wrist::true_world(state, &fk);
            let true_force = truth.force;
            let true_normal = tr.add(t, &true_force, &fk.position, &r.ee_position);
            let task = tr.task();
            ForceFrame {
                true_force,
                measured: o.measurement.wrist_force,
                set_point: if task.active(t) { task.set_point } else { 0.0 },
                true_normal,
                measured_normal: tr.normal_force(&o.measurement.wrist_force),
                true_torque: truth.torque,
                measured_torque: o.measurement.wrist_torque,
                sensor: (wrist.frame() == SensorFrame::Tool).then(|| SensorWrench {
                    truth: wrist.in_sensor_frame(truth, &fk.rotation),
                    reading: wrist.reading(),
                }),
            }
        });
        self.out.stats.add(
            &q,
            &q_des,
            &fk.position,
            &fk.rotation,
            &r.ee_position,
            &r.ee_rotation,
            &c.u,
            d.saturated,
        );
        if let Some(kind) = self.tracker.update(t, &payload, &fk) {
            let detail = match kind {
                EventKind::LiftOff => "payload leaves its stand".to_string(),
                EventKind::Placed => "payload rests on a stand".to_string(),
                _ => String::new(),
            };
            self.emit(observer, t, kind, detail);
        }
        if d.saturated && !self.was_saturated {
            self.emit(
                observer,
                t,
                EventKind::SaturationStart,
                "an actuator limit is active".into(),
            );
        }
        self.was_saturated = d.saturated;
        if let Some(truth) = &mut self.disturbance {
            truth.compare(c);
        }
        if let Sensing::Onboard(o) = &mut self.sensing {
            o.record(&self.state.truth, &self.frames.rotation);
        }
        if k % self.config.log_every.max(1) == 0 {
            let onboard = self.onboard().and_then(Onboard::frame);
            let frame = Frame {
                time: t,
                q,
                q_des,
                gripper: self.state.gripper,
                ee_position: fk.position,
                ee_euler,
                ee_position_des: r.ee_position,
                ee_euler_des: r.ee_euler,
                u: c.u,
                disturbance: d.disturbance,
                disturbance_true: self.disturbance.as_ref().and_then(DisturbanceTruth::last),
                wind_force,
                payload: payload.map(|p| p.pose),
                contact_force: self.state.contact_force,
                saturated: d.saturated,
                measured: o.measurement,
                onboard,
                rotor_speeds: self.state.rotor_speeds,
                force,
            };
            observer.frame(k as u64, &frame);
            self.out.frames_logged += 1;
        }
    }

    /// Stage **actuate + integrate**: the engine holds `c.u` and the wind force over one control
    /// period, and the wind advances. `false` if the engine failed (the episode has ended).
    fn actuate(&mut self, c: &ControlOutput, wind_force: Vector3<f64>) -> bool {
        let dt = self.config.control_dt;
        // The period's start, kept only where the run measures the true disturbance.
        let start = match self.disturbance {
            Some(_) => Some((self.state.truth.qd, self.frames)),
            None => None,
        };
        self.k += 1;
        self.out.steps = self.k;
        match self.plant.step(
            &PlantInput {
                u: c.u,
                wind: wind_force,
            },
            dt,
        ) {
            Ok(s) => {
                self.state = s;
                self.frames = frames_of(&*self.plant, &self.robot, &self.state);
                if let (Some(truth), Some((qd, frames))) = (&mut self.disturbance, &start) {
                    let end = (&self.state.truth.qd, &self.frames);
                    truth.measure(&c.u, (qd, frames), end, dt);
                }
            }
            Err(e) => {
                let kind = match e {
                    crate::SimError::Diverged { .. } => StopKind::Diverged,
                    _ => StopKind::Error,
                };
                self.ended = Some((kind, e.to_string()));
                return false;
            }
        }
        if let Some(w) = &mut self.wind {
            w.advance(dt);
        }
        true
    }

    /// Stage **check**: the new state against the divergence limits (a breach ends the
    /// episode), and the observer's progress about every simulated 0.1 s.
    fn check(&mut self, o: &Observation, observer: &mut dyn RunObserver) {
        if let Some(reason) = breach(
            &self.state.truth.q,
            &o.reference.reference.q,
            &self.config.limits,
        ) {
            self.ended = Some((StopKind::Diverged, reason));
            return;
        }
        if o.step.is_multiple_of(self.progress_every) {
            observer.progress(o.time, self.config.duration);
        }
    }

    /// Ends the episode (where it is, if it is not over) and gives everything it produced.
    pub fn finish(mut self, observer: &mut dyn RunObserver) -> RunOutput {
        if self.ended.is_none() && self.k < self.steps {
            self.ended = Some((StopKind::Interrupted, "ended before its duration".into()));
        }
        if let Some((StopKind::Diverged, reason)) = &self.ended {
            let (t, reason) = (
                self.out.steps as f64 * self.config.control_dt,
                reason.clone(),
            );
            self.emit(observer, t, EventKind::Diverged, reason);
        }
        self.output()
    }

    /// Why the episode ended (`None` while it runs).
    pub fn stop_reason(&self) -> Option<&str> {
        match &self.ended {
            Some((_, reason)) => Some(reason),
            None if self.k >= self.steps => Some(COMPLETED),
            None => None,
        }
    }

    /// The run's output so far, without ending it (the payload's results as if it ended now).
    pub fn output(&self) -> RunOutput {
        let mut out = self.out.clone();
        out.sim_time = out.steps as f64 * self.config.control_dt;
        out.stop.time_s = out.sim_time;
        if let Some((kind, reason)) = &self.ended {
            out.stop.kind = *kind;
            out.stop.reason = reason.clone();
        }
        out.payload = self.tracker.finish(self.state.payload.as_ref());
        out.estimation = self.onboard().map(|o| o.stats().clone());
        out.disturbance = self.disturbance.as_ref().map(|t| t.stats().clone());
        out.force = self.force.as_ref().map(|(_, tr)| tr.metrics());
        out.wall_time = self.started.elapsed().as_secs_f64();
        out
    }
}

/// The frames at `state`: the engine's where it has them, else evaluated from the state.
fn frames_of(plant: &dyn Plant, robot: &RobotModel, state: &PlantState) -> StateFrames {
    match plant.frames() {
        Some(f) => *f,
        None => StateFrames::new(robot, &state.truth.q, &state.truth.qd),
    }
}

fn breach(q: &Vector8, q_ref: &Vector8, limits: &DivergenceLimits) -> Option<String> {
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
