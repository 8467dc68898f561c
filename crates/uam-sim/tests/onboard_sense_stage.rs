//! The sense stage with onboard sensing: each period the onboard sensors' readings reach the
//! estimator once, at the period's time, and the controller reads the estimator's output
//! (never the paper's noisy state); frames carry the estimate and the readings; the run's
//! output carries the estimator's statistics, which for an estimator that reads ideal
//! sensors exactly are zero. With the paper's sensors none of it appears. A test-only
//! estimator (it passes the latest pose and encoder readings through): nothing here depends
//! on the estimator crate.

use std::sync::{Arc, Mutex};

use nalgebra::{Matrix3, UnitQuaternion, Vector2, Vector3, Vector4};
use uam_model::interface::{
    ControlOutput, Controller, Measurement, Reference, ReferenceError, ReferencePoint,
    ReferenceSource,
};
use uam_model::math::euler_zyx;
use uam_model::onboard::{EncoderConfig, ImuConfig, MocapConfig, OnboardSensors, SensorsConfig};
use uam_model::readings::{Estimate, Innovation, Readings, StateEstimator};
use uam_model::sensors::{NoiseConfig, Sensors};
use uam_model::{RobotModel, Vector6, Vector8};
use uam_sim::config::GripperConfig;
use uam_sim::episode::{Episode, EpisodeParts};
use uam_sim::run_types::{CollectFrames, DivergenceLimits, RunConfig};
use uam_sim::runner::run;
use uam_sim::sensing::{Onboard, Sensing};
use uam_sim::{AnalyticEngine, GripperCommand};

const DT: f64 = 1e-3;

/// Passes the latest pose and encoder readings through; velocity and biases zero, unit
/// covariances. Logs the time of every update it gets.
struct PassThrough {
    estimate: Estimate,
    updates: Arc<Mutex<Vec<f64>>>,
}

impl PassThrough {
    fn new(updates: Arc<Mutex<Vec<f64>>>) -> Self {
        let i3 = Matrix3::identity();
        let mut pv = [[0.0; 6]; 6];
        for (i, row) in pv.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        Self {
            estimate: Estimate {
                time: 0.0,
                valid: false,
                position: Vector3::zeros(),
                velocity: Vector3::zeros(),
                attitude: UnitQuaternion::identity(),
                gyro_bias: Vector3::zeros(),
                accel_bias: Vector3::zeros(),
                position_std: Vector3::repeat(1.0),
                velocity_std: Vector3::repeat(1.0),
                attitude_std: Vector3::repeat(1.0),
                gyro_bias_std: Vector3::repeat(1.0),
                accel_bias_std: Vector3::repeat(1.0),
                joint_positions: Vector2::zeros(),
                joint_velocities: Vector2::zeros(),
                pv_covariance: pv,
                attitude_covariance: i3,
            },
            updates,
        }
    }
}

impl StateEstimator for PassThrough {
    fn name(&self) -> &str {
        "pass-through"
    }
    fn update(&mut self, r: &Readings) -> Measurement {
        self.updates.lock().unwrap().push(r.time);
        let e = &mut self.estimate;
        e.time = r.time;
        if let Some(p) = r.pose() {
            e.position = p.position;
            e.attitude = p.attitude.unwrap();
            e.valid = true;
        }
        if let Some(enc) = r.encoders() {
            e.joint_positions = enc.angles;
        }
        let [psi, theta, phi] = euler_zyx(e.attitude.to_rotation_matrix().matrix());
        Measurement {
            time: r.time,
            position: e.position,
            euler: Vector3::new(psi, theta, phi),
            velocity: e.velocity,
            gyro: r.imu.gyro,
            specific_force: r.imu.accel,
            joint_positions: e.joint_positions,
            joint_velocities: e.joint_velocities,
            wrist_force: Vector3::zeros(),
            wrist_torque: Vector3::zeros(),
        }
    }
    fn estimate(&self) -> Estimate {
        self.estimate
    }
    fn innovations(&self) -> &[Innovation] {
        &[]
    }
}

/// Hover thrust; logs what it reads.
struct Hover(Vector6, Vec<Measurement>);

impl Controller for Hover {
    fn name(&self) -> &str {
        "hover"
    }
    fn reset(&mut self) {}
    fn step(&mut self, m: &Measurement, _r: &Reference) -> ControlOutput {
        self.1.push(*m);
        ControlOutput {
            u: self.0,
            ..ControlOutput::default()
        }
    }
}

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

fn q0() -> Vector8 {
    Vector8::from_column_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.2708, 0.0])
}

fn setup(sensing: Sensing) -> (Episode<'static>, Hover) {
    let robot = Arc::new(RobotModel::bundled().expect("the bundled robot"));
    let f = robot.rotors.allocate(&Vector4::new(
        robot.total_mass() * robot.gravity,
        0.0,
        0.0,
        0.0,
    ));
    let plant = AnalyticEngine::new(
        robot.clone(),
        q0(),
        &[],
        None,
        &GripperConfig::default(),
        GripperCommand::Close,
    );
    let config = RunConfig {
        duration: 0.2,
        control_dt: DT,
        log_every: 1,
        gripper_events: vec![],
        actuator_events: vec![],
        limits: DivergenceLimits::default(),
        payload_target: None,
        disturbance: None,
        force: None,
    };
    let episode = Episode::new(
        EpisodeParts {
            robot: robot.clone(),
            plant: Box::new(plant),
            reference: Box::new(Hold(q0())),
            sensing,
            wind: None,
        },
        &config,
    );
    (
        episode,
        Hover(Vector6::new(f[0], f[1], f[2], f[3], 0.0, 0.0), Vec::new()),
    )
}

fn ideal() -> SensorsConfig {
    SensorsConfig {
        imu: ImuConfig::IDEAL,
        mocap: Some(MocapConfig {
            rate: 1000.0,
            latency: 0.0,
            position_std: 0.0,
            attitude_std: 0.0,
            dropout: 0.0,
        }),
        gnss: None,
        encoders: EncoderConfig {
            resolution: 0.0,
            rate: None,
            latency: 0.0,
        },
        magnetometer: None,
        barometer: None,
    }
}

fn onboard(config: &SensorsConfig, updates: &Arc<Mutex<Vec<f64>>>) -> Sensing {
    let sensors = OnboardSensors::new(config, 9.81, DT, 3).unwrap();
    Sensing::Onboard(Box::new(Onboard::new(
        sensors,
        Box::new(PassThrough::new(updates.clone())),
    )))
}

#[test]
fn the_estimator_is_updated_once_per_period_and_the_controller_reads_its_output() {
    let updates = Arc::new(Mutex::new(Vec::new()));
    // Mocap at 100 Hz with 5 ms latency: the estimate's position changes only when a
    // sample arrives, so the controller's readings show whose they are.
    let config = SensorsConfig {
        mocap: Some(MocapConfig {
            rate: 100.0,
            latency: 0.005,
            ..MocapConfig::default()
        }),
        ..ideal()
    };
    let (episode, mut hover) = setup(onboard(&config, &updates));
    let mut frames = CollectFrames::default();
    let out = run(episode, &mut hover, &mut frames);
    let times = updates.lock().unwrap().clone();
    assert_eq!(times.len(), out.steps);
    // The plant's clock (a sum of periods) at each period's start.
    for (k, t) in times.iter().enumerate() {
        assert!((t - k as f64 * DT).abs() < 1e-12, "update {k} at {t}");
    }
    assert_eq!(hover.1.len(), out.steps);
    for (m, fr) in hover.1.iter().zip(&frames.0) {
        let ob = fr.onboard.expect("an onboard record in every frame");
        assert_eq!(m, &fr.measured);
        assert_eq!(m.position, ob.estimate.position);
        match ob.pose() {
            // The latest pose arrived 5 ms after it was taken, and the estimate holds it.
            Some(p) => {
                assert!((p.arrival - p.time - 0.005).abs() < 1e-12);
                assert_eq!(p.position, ob.estimate.position);
            }
            None => assert!(fr.time < 0.005 - 1e-12, "no pose at {}", fr.time),
        }
    }
    let stats = out.estimation.expect("onboard statistics");
    assert_eq!(stats.estimator, "pass-through");
    assert_eq!(stats.periods, out.steps);
    assert_eq!(stats.valid_from, Some(0.005));
}

#[test]
fn an_estimator_that_reads_ideal_sensors_exactly_has_zero_position_and_attitude_error() {
    let updates = Arc::new(Mutex::new(Vec::new()));
    let (episode, mut hover) = setup(onboard(&ideal(), &updates));
    let out = run(episode, &mut hover, &mut CollectFrames::default());
    let s = out.estimation.unwrap();
    assert_eq!(s.valid_periods, out.steps);
    let rms = s.rms();
    for (i, v) in rms.iter().enumerate().take(3) {
        assert_eq!(*v, 0.0, "position axis {i}");
    }
    for v in &rms[6..9] {
        assert!(*v < 1e-12, "attitude {v}");
    }
    // Joint angles read exactly; joint rates are not measured (the estimate holds zero and
    // the arm is still, so that error is the arm's motion under hover thrust).
    assert_eq!(rms[15], 0.0);
    assert_eq!(rms[16], 0.0);
    // With unit covariances the NEES is the squared velocity error (the estimate says 0).
    assert!(s.mean_nees_pos_vel().is_finite());
    assert!(s.mean_nees_attitude() < 1e-20);
}

#[test]
fn the_paper_sensors_give_no_onboard_records() {
    let sensors = Sensors::new(NoiseConfig::PAPER, 9.81, 7).unwrap();
    let (episode, mut hover) = setup(sensors.into());
    let mut frames = CollectFrames::default();
    let out = run(episode, &mut hover, &mut frames);
    assert!(out.estimation.is_none());
    assert!(frames.0.iter().all(|f| f.onboard.is_none()));
}

/// [`PassThrough`] whose health check fails from `at` (s) on.
struct FailsAt {
    inner: PassThrough,
    at: f64,
    failed: Option<String>,
}

impl StateEstimator for FailsAt {
    fn name(&self) -> &str {
        "fails-at"
    }
    fn update(&mut self, r: &Readings) -> Measurement {
        if r.time >= self.at && self.failed.is_none() {
            self.failed = Some("its covariance is not finite".to_string());
        }
        self.inner.update(r)
    }
    fn estimate(&self) -> Estimate {
        self.inner.estimate()
    }
    fn innovations(&self) -> &[Innovation] {
        &[]
    }
    fn failure(&self) -> Option<&str> {
        self.failed.as_deref()
    }
}

/// An estimator that fails its health check stops the run as diverged in the period it
/// fails, before the controller reads its output, and the stop's reason names the estimator
/// and says why; an estimator that never fails (the trait's default) runs to the end.
#[test]
fn an_estimator_that_fails_its_health_check_stops_the_run_as_diverged() {
    let updates = Arc::new(Mutex::new(Vec::new()));
    let sensors = OnboardSensors::new(&ideal(), 9.81, DT, 3).unwrap();
    let estimator = FailsAt {
        inner: PassThrough::new(updates.clone()),
        at: 0.0495,
        failed: None,
    };
    let sensing = Sensing::Onboard(Box::new(Onboard::new(sensors, Box::new(estimator))));
    let (episode, mut hover) = setup(sensing);
    let out = run(episode, &mut hover, &mut CollectFrames::default());
    assert_eq!(out.stop.kind, uam_sim::run_types::StopKind::Diverged);
    assert_eq!(
        out.stop.reason,
        "the fails-at estimator failed: its covariance is not finite"
    );
    // The controller read the 50 periods before it (0 .. 0.049 s), not the failed one.
    assert_eq!(hover.1.len(), 50);
    assert!((out.stop.time_s - 0.05).abs() < 1e-9, "{}", out.stop.time_s);
    // The same run with an estimator that never fails completes.
    let (episode, mut hover) = setup(onboard(&ideal(), &updates));
    let out = run(episode, &mut hover, &mut CollectFrames::default());
    assert_eq!(out.stop.kind, uam_sim::run_types::StopKind::Completed);
}
