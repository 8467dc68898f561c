//! The encoder filter: one constant-velocity Kalman filter per joint, estimating the joint's
//! angle (rad) and rate (rad/s) from its quantised encoder readings.
//!
//! The model is `theta_dot = omega`, `omega_dot = w` with `w` white of density
//! `q = acceleration_density` (rad/s^2/sqrt(Hz)); over `dt` (s) the transition is
//! `F = [1 dt; 0 1]` and the process noise
//! `Q = q^2 [dt^3/3 dt^2/2; dt^2/2 dt]`. A reading is the angle with variance
//! `resolution^2 / 12 + noise_std^2` (the quantisation's uniform error plus the configured
//! noise). Each reading is fused at the time it was **taken**, and the output at a later
//! instant is the prediction `theta + omega (t - t_taken)`, so a fixed latency costs no lag
//! on a ramp: a constant-velocity filter follows a ramp with no steady-state error.
//! Readings older than the last one fused are ignored. Until the first reading the output is
//! the initial angle and zero rate.

use nalgebra::{Matrix2, Vector2};
use uam_model::readings::EncoderSample;

use crate::config::JointFilterConfig;

/// One joint's filter state: `[angle (rad), rate (rad/s)]` at `time` with its covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
struct JointState {
    x: Vector2<f64>,
    p: Matrix2<f64>,
}

/// The encoder filter for both joints.
#[derive(Debug, Clone, PartialEq)]
pub struct JointFilter {
    config: JointFilterConfig,
    /// The time of the last reading fused (s); `None` before the first.
    time: Option<f64>,
    joints: [JointState; 2],
}

impl JointFilter {
    /// A filter holding `initial` (rad) until its first reading.
    pub fn new(config: &JointFilterConfig, initial: &Vector2<f64>) -> Self {
        let rate_var = config.initial_rate_std * config.initial_rate_std;
        let joint = |angle: f64| JointState {
            x: Vector2::new(angle, 0.0),
            p: Matrix2::new(0.0, 0.0, 0.0, rate_var),
        };
        Self {
            config: *config,
            time: None,
            joints: [joint(initial.x), joint(initial.y)],
        }
    }

    /// Fuses one encoder reading at its time `sample.time`.
    pub fn update(&mut self, sample: &EncoderSample) {
        let r = sample.resolution * sample.resolution / 12.0 + self.config.noise_std.powi(2);
        let Some(last) = self.time else {
            // The first reading sets the angle (with its own variance); the rate keeps its
            // initial uncertainty.
            for (j, joint) in self.joints.iter_mut().enumerate() {
                joint.x = Vector2::new(sample.angles[j], 0.0);
                joint.p[(0, 0)] = r;
            }
            self.time = Some(sample.time);
            return;
        };
        let dt = sample.time - last;
        if dt < 0.0 {
            return;
        }
        let q = self.config.acceleration_density.powi(2);
        let f = Matrix2::new(1.0, dt, 0.0, 1.0);
        let qd = Matrix2::new(
            q * dt.powi(3) / 3.0,
            q * dt * dt / 2.0,
            q * dt * dt / 2.0,
            q * dt,
        );
        for (j, joint) in self.joints.iter_mut().enumerate() {
            let x = f * joint.x;
            let p = f * joint.p * f.transpose() + qd;
            let s = p[(0, 0)] + r;
            if !(s > 0.0) {
                joint.x = x;
                joint.p = p;
                continue;
            }
            let k = Vector2::new(p[(0, 0)], p[(1, 0)]) / s;
            let nu = sample.angles[j] - x[0];
            joint.x = x + k * nu;
            // Joseph form for H = [1 0]: (I - K H) P (I - K H)^T + K r K^T.
            let a = Matrix2::new(1.0 - k[0], 0.0, -k[1], 1.0);
            let updated = a * p * a.transpose() + k * k.transpose() * r;
            joint.p = (updated + updated.transpose()) * 0.5;
        }
        self.time = Some(sample.time);
    }

    /// The angles (rad) and rates (rad/s) predicted to `time` (s).
    pub fn output(&self, time: f64) -> (Vector2<f64>, Vector2<f64>) {
        let dt = self.time.map_or(0.0, |t| (time - t).max(0.0));
        let angle = Vector2::new(
            self.joints[0].x[0] + self.joints[0].x[1] * dt,
            self.joints[1].x[0] + self.joints[1].x[1] * dt,
        );
        let rate = Vector2::new(self.joints[0].x[1], self.joints[1].x[1]);
        (angle, rate)
    }
}
