//! The loop of any robot (`uam_sim::aerial_run`) on both engines of any robot
//! (`uam_sim::aerial_engine`): with the rotors off the hexarm falls freely and the run ends as
//! diverged when its base passes the lowest altitude, at the time free fall gives
//! (`z0 - g t^2 / 2`); the body reference is minimum jerk between the waypoints (its peak
//! speed 15/8 of the mean, at the middle) and held outside them; a force on the base (the
//! wind's seam) moves the centre of mass as Newton and each engine's integrator say; an
//! `AerialEpisode` stepped by hand is `run_aerial`'s run, to its end and when interrupted.

use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;
use uam_model::aerial_robot::AerialRobot;
use uam_model::interface::{AerialCommand, AerialController, AerialReference};
use uam_model::sensors::NoiseConfig;
use uam_sim::aerial_engine::{AerialEngine, AnalyticAerial, RapierAerial};
use uam_sim::aerial_run::{
    AerialFrame, AerialObserver, AerialRunConfig, BodyReference, BodyWaypoint, body_reference,
    run_aerial,
};
use uam_sim::config::PhysicsConfig;
use uam_sim::run_types::{DivergenceLimits, StopKind};

fn hexarm() -> AerialRobot {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot");
    AerialRobot::load(&d.join("hexarm.urdf"), None).unwrap()
}

/// Every rotor off, every joint unforced.
struct Off {
    thrusts: Vec<f64>,
    efforts: Vec<f64>,
    home: Vec<f64>,
}

impl AerialController for Off {
    fn name(&self) -> &str {
        "off"
    }
    fn home(&self) -> &[f64] {
        &self.home
    }
    fn step(&mut self, _q: &[f64], _qd: &[f64], _r: &AerialReference<'_>) -> AerialCommand<'_> {
        AerialCommand {
            thrusts: &self.thrusts,
            efforts: &self.efforts,
            saturated: false,
        }
    }
}

struct Count(u64);

impl AerialObserver for Count {
    fn frame(&mut self, _f: &AerialFrame<'_>) {
        self.0 += 1;
    }
}

#[test]
fn with_the_rotors_off_the_run_ends_diverged_when_free_fall_reaches_the_floor() {
    let robot = hexarm();
    let nv = robot.model.nv();
    let mut q0 = vec![0.0; nv];
    q0[2] = 1.0;
    let physics = PhysicsConfig::default();
    let limits = DivergenceLimits::default();
    let g = robot.model.gravity();
    let expected = (2.0 * (q0[2] - limits.min_altitude) / g).sqrt();
    let engines: Vec<Box<dyn AerialEngine>> = vec![
        Box::new(AnalyticAerial::new(Arc::new(robot.clone()), &q0, &physics).unwrap()),
        Box::new(RapierAerial::new(&robot, &q0, &physics, false).unwrap()),
    ];
    for mut engine in engines {
        let mut c = Off {
            thrusts: vec![0.0; robot.rotors.len()],
            efforts: vec![0.0; nv - 6],
            home: vec![0.0; nv - 6],
        };
        let config = AerialRunConfig {
            duration: 2.0,
            control_dt: 1e-3,
            noise: NoiseConfig::NONE,
            seed: 1,
            limits,
            wind: None,
            log_every: 10,
        };
        let mut reference = BodyReference::new(
            vec![BodyWaypoint {
                time: 0.0,
                position: Vector3::new(0.0, 0.0, 1.0),
                yaw: 0.0,
            }],
            &c.home,
        );
        let mut frames = Count(0);
        let out = run_aerial(
            engine.as_mut(),
            &mut c,
            &mut reference,
            nv,
            &config,
            &mut frames,
        );
        let name = engine.name();
        assert_eq!(out.stop.kind, StopKind::Diverged, "{name}: {:?}", out.stop);
        assert!(
            out.stop.reason.contains("altitude"),
            "{name}: {}",
            out.stop.reason
        );
        // The first period end past the floor: within a period (and Rapier's semi-implicit
        // step, which falls ahead by g dt t / 2 = 2 mm here) of the free-fall time.
        assert!(
            (out.stop.time_s - expected).abs() < 2e-3,
            "{name}: stopped at {} s, free fall reaches the floor at {expected} s",
            out.stop.time_s
        );
        // The base fell 0.95 m: its z error is the fall.
        assert!(
            (out.max_error[2] - (1.0 - limits.min_altitude)).abs() < 0.02,
            "{name}"
        );
        assert_eq!(frames.0, out.frames_logged);
        assert_eq!(out.frames_logged, out.periods.div_ceil(10));
    }
}

#[test]
fn the_body_reference_is_minimum_jerk_between_waypoints_and_held_outside() {
    let a = BodyWaypoint {
        time: 1.0,
        position: Vector3::new(0.0, 0.0, 1.0),
        yaw: 0.0,
    };
    let b = BodyWaypoint {
        time: 3.0,
        position: Vector3::new(0.4, -0.2, 1.6),
        yaw: 1.0,
    };
    let w = [a, b];
    let ([p, v, acc], [y, yd, _]) = body_reference(&w, 0.5);
    assert_eq!(
        (p, v, acc, y, yd),
        (a.position, Vector3::zeros(), Vector3::zeros(), 0.0, 0.0)
    );
    let ([p, v, _], [y, yd, _]) = body_reference(&w, 2.0);
    let mean = (b.position - a.position) / 2.0;
    assert!((p - (a.position + b.position) / 2.0).norm() < 1e-12);
    assert!((v - mean * 1.875).norm() < 1e-12, "{v}");
    assert!((y - 0.5).abs() < 1e-12 && (yd - 0.5 * 1.875).abs() < 1e-12);
    let ([p, v, acc], [y, _, _]) = body_reference(&w, 3.5);
    assert_eq!(
        (p, v, acc, y),
        (b.position, Vector3::zeros(), Vector3::zeros(), 1.0)
    );
    // Continuous at the end of the blend.
    let ([p, v, _], _) = body_reference(&w, 3.0 - 1e-9);
    assert!((p - b.position).norm() < 1e-9 && v.norm() < 1e-6);
}

#[test]
fn a_base_force_moves_the_centre_of_mass_by_newton_on_both_engines() {
    // The wind's seam (`AerialEngine::advance`'s `base_force`, world frame, at the base
    // origin): the hexarm at rest at its hover thrusts, arm hanging, under 1 N along x and
    // 0.5 N along -y for 0.03 s (30 steps of 1 ms). The centre of mass moves by Newton's
    // F t^2 / (2 m) on the analytic engine (RK4, exact for a constant force) and by
    // F dt^2 N (N + 1) / (2 m) on Rapier (semi-implicit Euler: 3.3 % more at N = 30). The force
    // also turns the body, whose tilted thrust adds a second-order part: bound 0.5 %.
    // Measured: within 0.02 % (x) and 0.14 % (y) on both.
    let robot = hexarm();
    let model = &robot.model;
    let nv = model.nv();
    let mut q0 = vec![0.0; nv];
    q0[2] = 1.0;
    let physics = PhysicsConfig::default();
    let force = Vector3::new(1.0, -0.5, 0.0);
    let (t, dt): (f64, f64) = (0.03, 1e-3);
    let m = robot.total_mass();
    let engines: Vec<Box<dyn AerialEngine>> = vec![
        Box::new(AnalyticAerial::new(Arc::new(robot.clone()), &q0, &physics).unwrap()),
        Box::new(RapierAerial::new(&robot, &q0, &physics, false).unwrap()),
    ];
    let mut data = model.data();
    let com0 = uam_model::multibody::center_of_mass(model, &mut data, &q0);
    for mut engine in engines {
        let efforts = vec![0.0; nv - 6];
        for _ in 0..(t / dt).round() as usize {
            engine
                .advance(&robot.hover.thrusts, &efforts, &force, dt)
                .unwrap();
        }
        let (mut q, mut qd) = (vec![0.0; nv], vec![0.0; nv]);
        engine.state(&mut q, &mut qd);
        let moved = uam_model::multibody::center_of_mass(model, &mut data, &q) - com0;
        let name = engine.name();
        let n = (t / dt).round();
        let integrator = if name == "rapier" { (n + 1.0) / n } else { 1.0 };
        let want = force * (t * t / (2.0 * m) * integrator);
        eprintln!(
            "{name}: centre of mass off Newton by {:.2e} (x), {:.2e} (y), relative",
            moved.x / want.x - 1.0,
            moved.y / want.y - 1.0
        );
        for k in 0..2 {
            assert!(
                (moved[k] - want[k]).abs() < 0.005 * want[k].abs(),
                "{name}: the centre of mass moved {:?}, Newton gives {want:?}",
                moved
            );
        }
        // Thrust balances weight: the vertical motion is the tilt's, second order.
        assert!(moved.z.abs() < 0.01 * want.x.abs(), "{name}: {moved:?}");
    }
}

/// An interrupt after `.1` periods, as an observer of `run_aerial` asks for one.
struct InterruptAt(u64, u64);

impl AerialObserver for InterruptAt {
    fn frame(&mut self, _f: &AerialFrame<'_>) {}
    fn poll(&mut self) -> Option<uam_sim::run_types::StopRequest> {
        self.0 += 1;
        (self.0 > self.1).then(|| uam_sim::run_types::StopRequest::Interrupt("asked".into()))
    }
}

#[test]
fn an_episode_stepped_by_hand_is_run_aerials_run() {
    // The hexarm in free fall with noise on: `AerialEpisode` stepped by hand (sense, the
    // controller, act) gives `run_aerial`'s output field for field, to the end (diverged) and
    // when interrupted; a stop request after the end changes nothing.
    let robot = hexarm();
    let nv = robot.model.nv();
    let mut q0 = vec![0.0; nv];
    q0[2] = 1.0;
    let physics = PhysicsConfig::default();
    let config = AerialRunConfig {
        duration: 2.0,
        control_dt: 1e-3,
        noise: NoiseConfig {
            mean: 0.0,
            std: 1e-3,
        },
        seed: 9,
        limits: DivergenceLimits::default(),
        wind: None,
        log_every: 10,
    };
    let off = || Off {
        thrusts: vec![0.0; robot.rotors.len()],
        efforts: vec![0.0; nv - 6],
        home: vec![0.0; nv - 6],
    };
    let reference = |home: &[f64]| {
        BodyReference::new(
            vec![BodyWaypoint {
                time: 0.0,
                position: Vector3::new(0.0, 0.0, 1.0),
                yaw: 0.0,
            }],
            home,
        )
    };
    for interrupt in [None, Some(300)] {
        let engine = || AnalyticAerial::new(Arc::new(robot.clone()), &q0, &physics).unwrap();
        let (mut e1, mut c1) = (engine(), off());
        let mut r1 = reference(&c1.home.clone());
        let mut o1 = InterruptAt(0, interrupt.unwrap_or(u64::MAX));
        let run = run_aerial(&mut e1, &mut c1, &mut r1, nv, &config, &mut o1);

        let (mut e2, mut c2) = (engine(), off());
        let mut r2 = reference(&c2.home.clone());
        let mut o2 = InterruptAt(0, interrupt.unwrap_or(u64::MAX));
        let mut episode = uam_sim::aerial_run::AerialEpisode::new(&e2, nv, &config);
        let mut periods = 0_u64;
        while episode.stopped().is_none() {
            if let Some(r) = o2.poll() {
                episode.request_stop(r);
                break;
            }
            let Some(s) = episode.sense(&mut r2) else {
                break;
            };
            let command = c2.step(s.q, s.qd, &s.reference);
            episode.act(&mut e2, &command, &mut o2);
            periods += 1;
        }
        let stop = episode.stopped().expect("ended");
        episode.request_stop(uam_sim::run_types::StopRequest::Interrupt("late".into()));
        assert_eq!(episode.stopped(), Some(stop), "{interrupt:?}");
        assert_eq!(episode.output(), run, "{interrupt:?}");
        assert_eq!(periods, run.periods);
        match interrupt {
            None => assert_eq!(run.stop.kind, StopKind::Diverged),
            Some(k) => {
                assert_eq!(run.stop.kind, StopKind::Interrupted);
                assert_eq!(run.periods, k);
                assert!((run.stop.time_s - k as f64 * 1e-3).abs() < 1e-12);
            }
        }
    }
}
