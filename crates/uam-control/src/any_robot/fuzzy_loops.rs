//! DOb-FLC's outer loops for any robot (issue 30, item 1): the paper's Mamdani fuzzy logic
//! controller ([`crate::fuzzy`], Sec. 5.2, Table 1) on every coordinate, its three scalings
//! per coordinate designed as the paper robot's are ([`crate::config::FuzzyGains::design`]):
//!
//! - `K_u = a_max / u_max` (`u_max = 5/6`, the FLC's largest output), so the loop never asks
//!   more than the coordinate's largest acceleration `a_max` (m/s^2, rad/s^2);
//! - `K_e = w^2 / (K_u s_e)` and `K_de = 2 zeta w / (K_u s_de)`, `s_e`, `s_de` the FLC's
//!   small-signal slopes at the origin ([`crate::fuzzy::origin_slopes`]), so that about zero
//!   error the loop is DOb-PD's with the same bandwidth `w` and damping `zeta`
//!   (`a = w^2 e + 2 zeta w e_dot`).
//!
//! DOb-FLC and DOb-PD built from the same bandwidths are therefore tuned alike: they differ
//! only where an error is large enough for the rule base's nonlinearity and its saturation at
//! `a_max` to act.

use nalgebra::DVector;

use crate::config::{FlcShape, LoopDesign};
use crate::fuzzy;

/// The FLC's scalings of every coordinate (dim nv each).
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzyLoops {
    /// Error scaling `K_e` (1/m, 1/rad).
    pub k_e: DVector<f64>,
    /// Error-rate scaling `K_de` (s/m, s/rad).
    pub k_de: DVector<f64>,
    /// Output scaling `K_u` (m/s^2, rad/s^2).
    pub k_u: DVector<f64>,
    /// The largest accelerations they were designed for (m/s^2, rad/s^2; `K_u u_max` to
    /// rounding).
    pub a_max: DVector<f64>,
}

impl FuzzyLoops {
    /// The scalings from each coordinate's bandwidth `w` (rad/s), the damping ratio `zeta`
    /// and the largest acceleration `a_max` (dim nv each; positive, as the config's check
    /// makes them).
    pub fn design(w: &DVector<f64>, zeta: f64, a_max: &DVector<f64>) -> Self {
        let shape = FlcShape::of_table_1();
        let n = w.len();
        let mut out = Self {
            k_e: DVector::zeros(n),
            k_de: DVector::zeros(n),
            k_u: DVector::zeros(n),
            a_max: a_max.clone(),
        };
        for i in 0..n {
            (out.k_e[i], out.k_de[i], out.k_u[i]) = shape.scalings(&LoopDesign {
                omega: w[i],
                zeta,
                max_acceleration: a_max[i],
            });
        }
        out
    }

    /// The feedback acceleration of coordinate `i` for the error `e` and its rate `de`.
    #[inline]
    pub fn feedback(&self, i: usize, e: f64, de: f64) -> f64 {
        self.k_u[i] * fuzzy::evaluate(self.k_e[i] * e, self.k_de[i] * de)
    }

    /// The largest acceleration the loop of coordinate `i` can ask (`K_u u_max`, as designed).
    pub fn max_acceleration(&self, i: usize) -> f64 {
        self.a_max[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_errors_give_the_pd_of_the_same_bandwidth_and_large_ones_saturate() {
        let w = DVector::from_vec(vec![3.0, 15.0, 10.0]);
        let a_max = DVector::from_vec(vec![4.0, 40.0, 60.0]);
        let zeta = 0.9;
        let f = FuzzyLoops::design(&w, zeta, &a_max);
        for i in 0..3 {
            // The slopes at the origin are the PD's: exactly at the step the design takes them
            // with (`fuzzy::origin_slopes`, 1e-4 of the normalized universe); at a step 100
            // times smaller to 1e-3 (the rule base's centroid is not linear even there;
            // measured 2.7e-4 on kp).
            for (step, tol) in [(1e-4, 1e-9), (1e-6, 1e-3)] {
                let (he, hd) = (step / f.k_e[i], step / f.k_de[i]);
                let kp = (f.feedback(i, he, 0.0) - f.feedback(i, -he, 0.0)) / (2.0 * he);
                let kd = (f.feedback(i, 0.0, hd) - f.feedback(i, 0.0, -hd)) / (2.0 * hd);
                assert!((kp / (w[i] * w[i]) - 1.0).abs() < tol, "kp {kp} at {step}");
                assert!(
                    (kd / (2.0 * zeta * w[i]) - 1.0).abs() < tol,
                    "kd {kd} at {step}"
                );
            }
            // Far from it, the output is a_max and never more.
            assert!((f.feedback(i, 1e3, 1e3) - a_max[i]).abs() < 1e-12);
            assert!((f.feedback(i, -1e3, -1e3) + a_max[i]).abs() < 1e-12);
            assert_eq!(f.max_acceleration(i), a_max[i]);
            assert!((f.k_u[i] * fuzzy::evaluate(1.0, 1.0) - a_max[i]).abs() < 1e-12);
            for k in 0..200 {
                let e = (k as f64 - 100.0) * 0.05;
                assert!(f.feedback(i, e, 0.3 * e).abs() <= a_max[i] * (1.0 + 1e-12));
            }
        }
    }
}
