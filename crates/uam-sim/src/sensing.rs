//! Stage **sense** of an episode, in one of two models (the scene's `sensing`):
//!
//! - [`Sensing::Paper`]: the paper's sensors ([`uam_model::sensors`]): every signal, the
//!   body velocity included, with additive noise; the controller reads that;
//! - [`Sensing::Onboard`]: the onboard sensors ([`uam_model::onboard`]: IMU, a pose source,
//!   encoders, magnetometer, barometer: each registered sensor with its own rate, latency
//!   and noise) deliver raw readings and a
//!   [`StateEstimator`] turns them into the measurement the controller reads. The estimator
//!   is given as a trait object: this crate knows no estimator.

use nalgebra::{Matrix3, Vector2, Vector3};
use uam_model::interface::Measurement;
use uam_model::onboard::OnboardSensors;
use uam_model::readings::{ImuSample, Sample, StateEstimator, StationarySample};
use uam_model::record::OnboardFrame;
use uam_model::sensors::{Sensors, TrueState};

use crate::estimation_metrics::{EstimationStats, TruthForEstimate};

/// The std (m/s per axis) of the zero velocity the ground pre-roll tells the estimator every
/// control period ([`Onboard::pre_roll`]): a vehicle on its pad rocks by millimetres per
/// second in a breeze.
pub const STATIONARY_VELOCITY_STD: f64 = 0.1;

/// Which sensing model a run uses, with its state.
pub enum Sensing {
    /// The paper's additive-noise sensors.
    Paper(Sensors),
    /// Onboard sensors and an estimator.
    Onboard(Box<Onboard>),
}

impl From<Sensors> for Sensing {
    fn from(s: Sensors) -> Self {
        Sensing::Paper(s)
    }
}

/// Onboard sensing: the sensors, the estimator, the latest readings and the estimator's
/// statistics.
pub struct Onboard {
    sensors: OnboardSensors,
    estimator: Box<dyn StateEstimator>,
    imu: Option<ImuSample>,
    /// The body's true velocity at the last period sensed (m/s, world), for the records.
    true_velocity: Vector3<f64>,
    stats: EstimationStats,
}

impl Onboard {
    /// Onboard sensing with these sensors and this estimator (which must start at the run's
    /// initial time, t = 0, or at the start of a [`Onboard::pre_roll`]).
    pub fn new(sensors: OnboardSensors, estimator: Box<dyn StateEstimator>) -> Self {
        let stats = EstimationStats::new(estimator.name());
        Self {
            sensors,
            estimator,
            imu: None,
            true_velocity: Vector3::zeros(),
            stats,
        }
    }

    /// The ground pre-roll (`[estimator] pre_roll`): for `duration` s before the run's
    /// `t = 0`, on the control grid (`steps` periods of `dt` s, the last ending at t = 0),
    /// the body rests at `rest` (the run's initial coordinates: zero velocity and
    /// acceleration, so the accelerometer reads gravity's reaction) and every sensor, with its
    /// noise, biases and latency, is read and, with a stationary sample each period (the
    /// vehicle knows it rests: [`STATIONARY_VELOCITY_STD`]), feeds the estimator, which must start at
    /// `-steps * dt`. The statistics keep the pre-roll's length and the first time the
    /// estimate was valid (`valid_from`, negative: during the pre-roll); their errors cover
    /// the run only.
    pub fn pre_roll(&mut self, rest: &uam_model::Vector8, steps: usize, dt: f64) {
        let rotation = uam_model::math::rotation_zyx(rest[3], rest[4], rest[5]);
        let omega_b = Vector3::zeros();
        for k in 0..steps {
            let truth = TrueState {
                time: -((steps - k) as f64) * dt,
                q: *rest,
                qd: uam_model::Vector8::zeros(),
                acceleration: Vector3::zeros(),
            };
            let mut readings = self.sensors.read(&truth, &rotation, &omega_b);
            // The vehicle knows it rests: no sensor's sample, PX4's at-rest flag.
            let _ = readings.samples.push(Sample::Stationary(StationarySample {
                time: truth.time,
                arrival: truth.time,
                velocity_std: STATIONARY_VELOCITY_STD,
            }));
            self.imu = Some(readings.imu);
            self.estimator.update(&readings);
            let e = self.estimator.estimate();
            if e.valid && self.stats.valid_from.is_none() {
                self.stats.valid_from = Some(e.time);
            }
        }
        self.stats.pre_roll = steps as f64 * dt;
    }

    /// Reads the sensors for the period at `truth.time` and updates the estimator with the
    /// readings; returns the estimator's measurement.
    pub fn sense(
        &mut self,
        truth: &TrueState,
        rotation: &Matrix3<f64>,
        omega_b: &Vector3<f64>,
    ) -> Measurement {
        let readings = self.sensors.read(truth, rotation, omega_b);
        self.true_velocity = Vector3::new(truth.qd[0], truth.qd[1], truth.qd[2]);
        self.imu = Some(readings.imu);
        self.estimator.update(&readings)
    }

    /// Adds the estimate of the period just sensed, against the truth then, to the
    /// statistics.
    pub fn record(&mut self, truth: &TrueState, rotation: &Matrix3<f64>) {
        let imu = self.sensors.imu();
        let t = TruthForEstimate {
            position: Vector3::new(truth.q[0], truth.q[1], truth.q[2]),
            velocity: Vector3::new(truth.qd[0], truth.qd[1], truth.qd[2]),
            rotation: *rotation,
            gyro_bias: imu.gyro_bias(),
            accel_bias: imu.accel_bias(),
            joint_positions: Vector2::new(truth.q[6], truth.q[7]),
            joint_velocities: Vector2::new(truth.qd[6], truth.qd[7]),
        };
        self.stats
            .add(&self.estimator.estimate(), &t, self.estimator.innovations());
    }

    /// The sensing stage's record of the period just sensed (`None` before the first).
    pub fn frame(&self) -> Option<OnboardFrame> {
        let imu = self.imu?;
        Some(OnboardFrame {
            estimate: self.estimator.estimate(),
            imu,
            sensors: self.sensors.set(),
            latest: *self.sensors.latest(),
            gyro_bias: self.sensors.imu().gyro_bias(),
            accel_bias: self.sensors.imu().accel_bias(),
            true_velocity: self.true_velocity,
        })
    }

    /// The estimator's statistics so far.
    pub fn stats(&self) -> &EstimationStats {
        &self.stats
    }

    /// The sensors (their sample counts, the IMU's true biases).
    pub fn sensors(&self) -> &OnboardSensors {
        &self.sensors
    }

    /// The estimator.
    pub fn estimator(&self) -> &dyn StateEstimator {
        &*self.estimator
    }
}
