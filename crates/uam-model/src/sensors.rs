//! Sensor model: the plant's true state turned into [`Measurement`]s, with Gaussian noise
//! `N(mean, std)` added to every measured signal (paper Sec. 6.1: mean 1e-3, std 5e-3).
//! The noise comes from a seeded [`Rng`], drawn in a fixed channel order, so a run is
//! reproducible from its seed.

use nalgebra::{Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::interface::Measurement;
use crate::math::{Vector8, euler_rates_to_body, rotation_zyx};
use crate::rng::Rng;

/// The largest `|mean|` and `std` of the paper's noise, in each signal's own SI unit (m, rad,
/// m/s, rad/s): 200 times the paper's std; beyond it the noise is no longer a sensor's error
/// on an attitude (rad) or a position within an arena (m).
pub const MAX_NOISE: f64 = 1.0;

/// Measurement noise, the same for every signal (in the signal's own unit).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NoiseConfig {
    /// Mean (bias) of the noise.
    pub mean: f64,
    /// Standard deviation.
    pub std: f64,
}

impl NoiseConfig {
    /// No noise.
    pub const NONE: Self = Self {
        mean: 0.0,
        std: 0.0,
    };
    /// The paper's noise, N(1e-3, 5e-3).
    pub const PAPER: Self = Self {
        mean: 1e-3,
        std: 5e-3,
    };

    /// Checks the numbers: `mean` finite, `std` finite and >= 0, both at most [`MAX_NOISE`] in
    /// magnitude; the error names the field.
    pub fn validate(&self) -> Result<(), ModelError> {
        if !(self.mean.is_finite() && self.mean.abs() <= MAX_NOISE) {
            return Err(ModelError::InvalidParameter {
                name: "noise.mean".into(),
                detail: format!(
                    "{} must be finite, at most {MAX_NOISE} in magnitude (a physical bound, docs/scenes.md)",
                    self.mean
                ),
            });
        }
        if !(self.std.is_finite() && (0.0..=MAX_NOISE).contains(&self.std)) {
            return Err(ModelError::InvalidParameter {
                name: "noise.std".into(),
                detail: format!(
                    "{} must be finite and >= 0, at most {MAX_NOISE} (a physical bound, docs/scenes.md)",
                    self.std
                ),
            });
        }
        Ok(())
    }
}

/// The true state the sensors see.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrueState {
    /// Time (s).
    pub time: f64,
    /// Generalized coordinates.
    pub q: Vector8,
    /// Generalized velocities.
    pub qd: Vector8,
    /// World acceleration of the body origin (m/s^2).
    pub acceleration: Vector3<f64>,
}

/// Mocap, IMU and encoders with additive Gaussian noise.
#[derive(Debug, Clone)]
pub struct Sensors {
    noise: NoiseStream,
    gravity: f64,
}

/// The paper's noise as a stream of draws: `N(mean, std)` from the sensors' stream of a seed
/// (exactly `mean` where `std` is 0). [`Sensors`] reads every signal through one; the loop of
/// any robot (`uam_sim::aerial_run`) adds it to each coordinate and rate the same way.
#[derive(Debug, Clone)]
pub struct NoiseStream {
    noise: NoiseConfig,
    rng: Rng,
}

impl NoiseStream {
    /// The stream of `noise` seeded from `seed` (not validated: see [`NoiseConfig::validate`]).
    pub fn new(noise: NoiseConfig, seed: u64) -> Self {
        Self {
            noise,
            rng: Rng::stream(seed, 0x53454E53),
        }
    }

    /// The next draw.
    pub fn draw(&mut self) -> f64 {
        if self.noise.std == 0.0 {
            self.noise.mean
        } else {
            self.rng.normal(self.noise.mean, self.noise.std)
        }
    }
}

impl Sensors {
    /// Sensors with `noise`, gravity `gravity` (m/s^2) and a stream seeded from `seed`.
    pub fn new(noise: NoiseConfig, gravity: f64, seed: u64) -> Result<Self, ModelError> {
        noise.validate()?;
        Ok(Self {
            noise: NoiseStream::new(noise, seed),
            gravity,
        })
    }

    fn n(&mut self) -> f64 {
        self.noise.draw()
    }

    fn v3(&mut self, v: Vector3<f64>) -> Vector3<f64> {
        Vector3::new(v.x + self.n(), v.y + self.n(), v.z + self.n())
    }

    /// Reads every sensor once.
    pub fn measure(&mut self, s: &TrueState) -> Measurement {
        let q = &s.q;
        let r = rotation_zyx(q[3], q[4], q[5]);
        let omega_b = euler_rates_to_body(q[4], q[5]) * Vector3::new(s.qd[3], s.qd[4], s.qd[5]);
        self.measure_in(s, &r, &omega_b)
    }

    /// [`Self::measure`] with the state's `R_b` and body angular velocity `omega_b` (rad/s)
    /// already evaluated (see [`crate::kinematics::StateFrames`]): the same readings.
    pub fn measure_in(
        &mut self,
        s: &TrueState,
        r: &Matrix3<f64>,
        omega_b: &Vector3<f64>,
    ) -> Measurement {
        let q = &s.q;
        let omega_b = *omega_b;
        let specific = r.transpose() * (s.acceleration + Vector3::new(0.0, 0.0, self.gravity));
        Measurement {
            time: s.time,
            position: self.v3(Vector3::new(q[0], q[1], q[2])),
            euler: self.v3(Vector3::new(q[3], q[4], q[5])),
            velocity: self.v3(Vector3::new(s.qd[0], s.qd[1], s.qd[2])),
            gyro: self.v3(omega_b),
            specific_force: self.v3(specific),
            joint_positions: Vector2::new(q[6] + self.n(), q[7] + self.n()),
            joint_velocities: Vector2::new(s.qd[6] + self.n(), s.qd[7] + self.n()),
            wrist_force: Vector3::zeros(),
            wrist_torque: Vector3::zeros(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noiseless_sensors_return_the_truth_in_their_frames() {
        let mut s = Sensors::new(NoiseConfig::NONE, 9.81, 1).unwrap();
        let q = Vector8::from_column_slice(&[1.0, 2.0, 3.0, 0.3, 0.2, -0.1, 1.0, 0.5]);
        let qd = Vector8::from_column_slice(&[0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.7, -0.8]);
        let truth = TrueState {
            time: 0.5,
            q,
            qd,
            acceleration: Vector3::new(0.5, -0.25, 1.0),
        };
        let m = s.measure(&truth);
        assert!((m.q() - q).norm() < 1e-12);
        assert!((m.qd() - qd).norm() < 1e-12);
        assert!((m.world_acceleration(9.81) - truth.acceleration).norm() < 1e-12);
    }

    #[test]
    fn hovering_accelerometer_reads_plus_g_along_body_z() {
        let mut s = Sensors::new(NoiseConfig::NONE, 9.81, 1).unwrap();
        let truth = TrueState {
            time: 0.0,
            q: Vector8::zeros(),
            qd: Vector8::zeros(),
            acceleration: Vector3::zeros(),
        };
        let m = s.measure(&truth);
        assert!((m.specific_force - Vector3::new(0.0, 0.0, 9.81)).norm() < 1e-15);
    }
}
