//! A type-2 (ramp-tracking) Q-filter for the hybrid disturbance observer
//! (`[controller.observer] q_filter = "ramp"`): the same two loops as [`crate::observer`],
//! with `Q = g/(s + g)` replaced by the second-order
//!
//! `Q2(s) = (2 g s + g^2) / (s + g)^2`
//!
//! whose `1 - Q2 = s^2 / (s + g)^2` has a double zero at `s = 0`: a disturbance that ramps
//! (a gust building up, the payload's weight shifting as the arm moves) is estimated without
//! steady lag, where the first-order filter lags it by `1/g` s. This is the Q-filter family of
//! Umeno and Hori (1991, IEEE Trans. Ind. Electron. 38(5), "Robust speed control of DC
//! servomotors using modern two degrees-of-freedom controller design") with numerator order 1,
//! and the same transfer as a linear extended-state observer with a disturbance-rate state
//! (Han 2009; Gao 2003) of double pole `-g`. The price is a higher gain at high frequency
//! (`2g/s` instead of `g/s`): more of the measurement noise reaches the estimate.
//!
//! Per coordinate, with input `y = tau - M_n q_dd`, the filter is `x' = A x + B y`,
//! `d_hat = C x`, `A = [[0, 1], [-g^2, -2g]]`, `B = [0, 1]`, `C = [g^2, 2g]`.
//! - Acceleration loop (x, y, z): `q_dd` is the IMU's world acceleration, as in Eq. 40.
//! - Velocity loop (angles and joints): with `z = x + B M_n q_dot` the measured velocity enters
//!   without differentiation, `z' = A z + B tau - A B M_n q_dot`,
//!   `d_hat = C z - C B M_n q_dot` (the first-order loop's `Q [tau + g M_n q_dot] - g M_n q_dot`
//!   is this with `A = -g`, `B = 1`, `C = g`).
//!
//! Both are discretised by Tustin at the control period, which keeps the double zero of
//! `1 - Q2` at `z = 1`: a constant disturbance is estimated without bias and a ramp without
//! steady lag. The input `tau` is the generalized force actually applied after saturation.

use nalgebra::{Matrix2, Vector2};
use uam_model::Vector8;

use crate::observer::{LOOPS, Loop};

/// The observer's state: one second-order filter per coordinate.
#[derive(Debug, Clone)]
pub struct RampObserver {
    bandwidth: Vector8,
    nominal: Vector8,
    /// Tustin state matrix `(I - A T/2)^-1 (I + A T/2)` per coordinate.
    ad: [Matrix2<f64>; 8],
    /// Tustin input matrix `(I - A T/2)^-1 G T/2` per coordinate, `G` the map of the input
    /// pair `w` (acceleration loop: `[tau - M_n q_dd, 0]`; velocity loop: `[tau, M_n q_dot]`).
    bd: [Matrix2<f64>; 8],
    state: [Vector2<f64>; 8],
    last_input: [Vector2<f64>; 8],
    estimate: Vector8,
    initialised: bool,
}

impl RampObserver {
    /// An observer with bandwidths `g_i` (rad/s; the double pole of `Q2`), nominal inertias
    /// `M_n,i` and period `dt` (s).
    pub fn new(bandwidth: Vector8, nominal: Vector8, dt: f64) -> Self {
        let mut ad = [Matrix2::zeros(); 8];
        let mut bd = [Matrix2::zeros(); 8];
        for i in 0..8 {
            let g = bandwidth[i];
            let a = Matrix2::new(0.0, 1.0, -g * g, -2.0 * g);
            let input = match LOOPS[i] {
                // w = [y, 0]: B y.
                Loop::Acceleration => Matrix2::new(0.0, 0.0, 1.0, 0.0),
                // w = [tau, M_n q_dot]: B tau - A B (M_n q_dot), A B = [1, -2g].
                Loop::Velocity => Matrix2::new(0.0, -1.0, 1.0, 2.0 * g),
            };
            let half = a * (dt / 2.0);
            let left = (Matrix2::identity() - half)
                .try_inverse()
                .unwrap_or_else(Matrix2::identity);
            ad[i] = left * (Matrix2::identity() + half);
            bd[i] = left * input * (dt / 2.0);
        }
        Self {
            bandwidth,
            nominal,
            ad,
            bd,
            state: [Vector2::zeros(); 8],
            last_input: [Vector2::zeros(); 8],
            estimate: Vector8::zeros(),
            initialised: false,
        }
    }

    /// Forgets all history.
    pub fn reset(&mut self) {
        self.state = [Vector2::zeros(); 8];
        self.last_input = [Vector2::zeros(); 8];
        self.estimate = Vector8::zeros();
        self.initialised = false;
    }

    /// The filter's input pair of coordinate `i` (see [`RampObserver::bd`]).
    fn input(&self, i: usize, applied: f64, qdd: f64, qd: f64) -> Vector2<f64> {
        let m = self.nominal[i];
        match LOOPS[i] {
            Loop::Acceleration => Vector2::new(applied - m * qdd, 0.0),
            Loop::Velocity => Vector2::new(applied, m * qd),
        }
    }

    /// The steady state of coordinate `i` under a constant input pair `w` (`A z + G w = 0`).
    fn steady(&self, i: usize, w: &Vector2<f64>) -> Vector2<f64> {
        let g = self.bandwidth[i];
        Vector2::new(w[0] / (g * g), w[1])
    }

    /// The estimate of coordinate `i` from its state and input pair.
    fn output(&self, i: usize, z: &Vector2<f64>, w: &Vector2<f64>) -> f64 {
        let g = self.bandwidth[i];
        let cz = g * g * z[0] + 2.0 * g * z[1];
        match LOOPS[i] {
            Loop::Acceleration => cz,
            Loop::Velocity => cz - 2.0 * g * w[1],
        }
    }

    /// Starts the filters in the steady state of a known disturbance (e.g. gravity at hover)
    /// held with velocities `qd`.
    pub fn preset(&mut self, disturbance: &Vector8, qd: &Vector8) {
        for i in 0..8 {
            // At rest the applied force equals the disturbance.
            let w = self.input(i, disturbance[i], 0.0, qd[i]);
            self.state[i] = self.steady(i, &w);
            self.last_input[i] = w;
        }
        self.estimate = *disturbance;
        self.initialised = true;
    }

    /// The current estimate `tau_dis_hat` (N, N m).
    pub fn estimate(&self) -> &Vector8 {
        &self.estimate
    }

    /// One update, as [`crate::observer::DisturbanceObserver::update`].
    pub fn update(&mut self, applied: &Vector8, qdd: &Vector8, qd: &Vector8) -> &Vector8 {
        for i in 0..8 {
            let w = self.input(i, applied[i], qdd[i], qd[i]);
            self.state[i] = if self.initialised {
                self.ad[i] * self.state[i] + self.bd[i] * (w + self.last_input[i])
            } else {
                self.steady(i, &w)
            };
            self.last_input[i] = w;
            self.estimate[i] = self.output(i, &self.state[i], &w);
        }
        self.initialised = true;
        &self.estimate
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::DisturbanceObserver;

    /// Plant `M q_dd = tau - d(t)` with `tau` held, measured exactly; returns the last errors
    /// of the first-order and the ramp observer.
    fn run(d: impl Fn(f64) -> Vector8) -> (Vector8, Vector8) {
        let nominal = Vector8::repeat(2.0);
        let g = Vector8::repeat(30.0);
        let dt = 1e-3;
        let mut first = DisturbanceObserver::new(g, nominal, dt);
        let mut ramp = RampObserver::new(g, nominal, dt);
        let tau = Vector8::repeat(1.0);
        let mut qd = Vector8::zeros();
        let mut t = 0.0;
        for _ in 0..3000 {
            // The mean acceleration over the period, and the velocity at its end.
            let dm = (d(t) + d(t + dt)) / 2.0;
            let qdd = (tau - dm).component_div(&nominal);
            qd += qdd * dt;
            t += dt;
            first.update(&tau, &qdd, &qd);
            ramp.update(&tau, &qdd, &qd);
        }
        (first.estimate() - d(t), ramp.estimate() - d(t))
    }

    #[test]
    fn a_constant_disturbance_is_estimated_exactly_in_steady_state() {
        let d0 = Vector8::from_fn(|i, _| 0.1 * i as f64 - 0.3);
        let (_, e) = run(|_| d0);
        assert!(e.norm() < 1e-6, "{e}");
    }

    #[test]
    fn a_ramp_is_tracked_without_the_first_order_lag() {
        // d = r t: the first-order filter lags by r / g = 0.5 / 30 in every coordinate; the
        // ramp filter by at most the half period the mean acceleration stands for (r T / 2).
        let r = 0.5;
        let (first, ramp) = run(|t| Vector8::repeat(r * t));
        for i in 0..8 {
            assert!((first[i] + r / 30.0).abs() < 1e-3, "first order {first}");
            assert!(ramp[i].abs() < r * 1e-3, "ramp {ramp}");
        }
    }
}
