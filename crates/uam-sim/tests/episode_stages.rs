//! The episode's stages, driven directly: `sense` (events -> sense -> reference) opens a
//! period once, `act` (record -> actuate + integrate -> check) closes it, a frame holds the
//! state before the engine steps, a breach of the limits ends the episode, a poll request
//! interrupts it, and `runner::run` is exactly `sense`, `Controller::step`, `act` in a loop.
//! The analytic engine and a test-only controller that commands hover thrust: nothing here
//! depends on the control crate.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3, Vector4};
use uam_model::interface::{
    ControlOutput, Controller, Measurement, Reference, ReferenceError, ReferencePoint,
    ReferenceSource,
};
use uam_model::record::{Event, EventKind, Frame};
use uam_model::sensors::{NoiseConfig, Sensors};
use uam_model::{RobotModel, Vector6, Vector8};
use uam_sim::config::GripperConfig;
use uam_sim::episode::{Episode, EpisodeParts};
use uam_sim::run_types::{
    CollectFrames, DivergenceLimits, RunConfig, RunObserver, StopKind, StopRequest,
};
use uam_sim::runner::run;
use uam_sim::{AnalyticEngine, GripperCommand};

const DT: f64 = 1e-3;

/// Hover thrust on every rotor, whatever it reads.
struct Hover(Vector6);

impl Controller for Hover {
    fn name(&self) -> &str {
        "hover"
    }
    fn reset(&mut self) {}
    fn step(&mut self, _m: &Measurement, _r: &Reference) -> ControlOutput {
        ControlOutput {
            u: self.0,
            ..ControlOutput::default()
        }
    }
}

/// The start pose, held.
struct Hold(Vector8);

impl ReferenceSource for Hold {
    fn sample(&mut self, _t: f64) -> Result<ReferencePoint, ReferenceError> {
        Ok(ReferencePoint {
            reference: Reference {
                q: self.0,
                ..Reference::default()
            },
            ee_position: Vector3::zeros(),
            ee_euler: Vector3::zeros(),
            ee_rotation: Matrix3::identity(),
        })
    }
}

fn robot() -> Arc<RobotModel> {
    Arc::new(RobotModel::bundled().expect("the bundled robot"))
}

fn q0() -> Vector8 {
    Vector8::from_column_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.2708, 0.0])
}

fn hover(robot: &RobotModel) -> Hover {
    let f = robot.rotors.allocate(&Vector4::new(
        robot.total_mass() * robot.gravity,
        0.0,
        0.0,
        0.0,
    ));
    Hover(Vector6::new(f[0], f[1], f[2], f[3], 0.0, 0.0))
}

fn config(duration: f64) -> RunConfig {
    RunConfig {
        duration,
        control_dt: DT,
        log_every: 1,
        gripper_events: vec![],
        actuator_events: vec![],
        limits: DivergenceLimits::default(),
        payload_target: None,
        disturbance: None,
        force: None,
    }
}

fn episode(robot: &Arc<RobotModel>, config: &RunConfig) -> Episode<'static> {
    let plant = AnalyticEngine::new(
        robot.clone(),
        q0(),
        &[],
        None,
        &GripperConfig::default(),
        GripperCommand::Close,
    );
    Episode::new(
        EpisodeParts {
            robot: robot.clone(),
            plant: Box::new(plant),
            reference: Box::new(Hold(q0())),
            sensing: Sensors::new(
                NoiseConfig {
                    mean: 0.0,
                    std: 1e-3,
                },
                robot.gravity,
                7,
            )
            .expect("noise")
            .into(),
            wind: None,
        },
        config,
    )
}

/// Frames and events, in the order they came.
#[derive(Default)]
struct Log {
    frames: Vec<Frame>,
    events: Vec<Event>,
    polls: usize,
    stop_at_poll: Option<usize>,
}

impl RunObserver for Log {
    fn frame(&mut self, _step: u64, frame: &Frame) {
        self.frames.push(*frame);
    }
    fn event(&mut self, event: &Event) {
        self.events.push(event.clone());
    }
    fn poll(&mut self) -> Option<StopRequest> {
        self.polls += 1;
        (Some(self.polls) == self.stop_at_poll).then(|| StopRequest::Interrupt("test".into()))
    }
}

#[test]
fn sense_opens_a_period_once_and_draws_its_noise_once() {
    let robot = robot();
    let c = config(0.01);
    let (mut a, mut b) = (episode(&robot, &c), episode(&robot, &c));
    let mut ctl = hover(&robot);
    let first = a.sense(&mut Log::default()).expect("open");
    assert_eq!(
        a.sense(&mut Log::default()),
        Some(first),
        "a second sense is the same"
    );
    let once = b.sense(&mut Log::default()).expect("open");
    assert_eq!(first, once);
    let u = ctl.step(&first.measurement, &first.reference.reference);
    a.act(&u, &mut Log::default());
    b.act(&u, &mut Log::default());
    // The noise stream was not advanced by the repeated sense.
    assert_eq!(a.sense(&mut Log::default()), b.sense(&mut Log::default()));
}

#[test]
fn act_without_an_open_period_does_nothing() {
    let robot = robot();
    let mut e = episode(&robot, &config(0.01));
    let before = *e.state();
    e.act(
        &hover(&robot).step(&Measurement::default(), &Reference::default()),
        &mut Log::default(),
    );
    assert_eq!(e.steps_done(), 0);
    assert_eq!(e.time(), 0.0);
    assert_eq!(*e.state(), before);
}

#[test]
fn events_due_now_reach_the_engine_before_the_measurement() {
    let robot = robot();
    let mut c = config(0.01);
    c.gripper_events = vec![(0.002, GripperCommand::Open)];
    let mut e = episode(&robot, &c);
    let mut ctl = hover(&robot);
    let mut log = Log::default();
    for k in 0..3 {
        let o = e.sense(&mut log).expect("open");
        let opened = log.events.iter().any(|ev| ev.kind == EventKind::Release);
        // The release is due at 2 ms: it has happened when (and only when) that period opens.
        assert_eq!(opened, k == 2, "period {k}");
        assert_eq!(
            e.last_gripper_command(),
            (k == 2).then_some(GripperCommand::Open)
        );
        e.act(&ctl.step(&o.measurement, &o.reference.reference), &mut log);
    }
    assert_eq!(log.events.len(), 1);
    assert!((log.events[0].time - 0.002).abs() < 1e-12);
}

#[test]
fn a_frame_records_the_state_before_the_engine_steps() {
    let robot = robot();
    let mut e = episode(&robot, &config(0.01));
    let mut ctl = hover(&robot);
    let mut log = Log::default();
    let mut before = Vec::new();
    for _ in 0..5 {
        let o = e.sense(&mut log).expect("open");
        before.push(e.state().truth.q);
        e.act(&ctl.step(&o.measurement, &o.reference.reference), &mut log);
    }
    assert_eq!(e.steps_done(), 5);
    assert!((e.time() - 5.0 * DT).abs() < 1e-15);
    for (k, (f, q)) in log.frames.iter().zip(&before).enumerate() {
        assert_eq!(f.q, *q, "frame {k} holds the state at its start");
        assert!((f.time - k as f64 * DT).abs() < 1e-15);
    }
    // The engine did step: the arm, unpowered, moves under gravity.
    assert_ne!(e.state().truth.q, before[0]);
}

#[test]
fn a_state_beyond_the_limits_ends_the_episode_as_diverged() {
    let robot = robot();
    let mut c = config(1.0);
    c.limits.min_altitude = 1.5; // the body starts at z = 1 m
    let mut e = episode(&robot, &c);
    let mut ctl = hover(&robot);
    let mut log = Log::default();
    let o = e.sense(&mut log).expect("open");
    e.act(&ctl.step(&o.measurement, &o.reference.reference), &mut log);
    assert!(e.is_over());
    assert_eq!(e.stop_kind(), Some(StopKind::Diverged));
    assert!(e.sense(&mut log).is_none(), "no period opens after the end");
    let out = e.finish(&mut log);
    assert_eq!(out.stop.kind, StopKind::Diverged);
    assert!(
        out.stop.reason.contains("below 1.5 m"),
        "{}",
        out.stop.reason
    );
    assert_eq!(out.steps, 1);
    assert_eq!(
        log.events.last().map(|ev| ev.kind),
        Some(EventKind::Diverged)
    );
}

#[test]
fn a_poll_request_interrupts_the_run_before_its_period() {
    let robot = robot();
    let e = episode(&robot, &config(1.0));
    let mut log = Log {
        stop_at_poll: Some(6),
        ..Log::default()
    };
    let out = run(e, &mut hover(&robot), &mut log);
    assert_eq!(out.stop.kind, StopKind::Interrupted);
    assert_eq!(out.stop.reason, "test");
    assert_eq!(out.steps, 5);
    assert_eq!(log.frames.len(), 5);
}

#[test]
fn run_is_sense_control_act_in_a_loop() {
    let robot = robot();
    let mut c = config(0.2);
    c.gripper_events = vec![(0.05, GripperCommand::Open)];
    c.log_every = 10;
    let mut by_run = CollectFrames::default();
    let out = run(episode(&robot, &c), &mut hover(&robot), &mut by_run);
    let mut e = episode(&robot, &c);
    let mut ctl = hover(&robot);
    let mut by_hand = CollectFrames::default();
    while let Some(o) = e.sense(&mut by_hand) {
        e.act(
            &ctl.step(&o.measurement, &o.reference.reference),
            &mut by_hand,
        );
    }
    let hand = e.finish(&mut by_hand);
    assert_eq!(out.stop.kind, StopKind::Completed);
    assert_eq!(out.steps, 200);
    assert_eq!(by_run.0.len(), 20);
    assert_eq!(by_run.0, by_hand.0);
    assert_eq!(out.steps, hand.steps);
    assert_eq!(out.events.len(), hand.events.len());
    assert_eq!(format!("{:?}", out.stats), format!("{:?}", hand.stats));
    assert_eq!(out.payload, hand.payload);
}
