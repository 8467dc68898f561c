//! Control allocation with saturation (paper Eq. 31-32): the actuated generalized forces to
//! `u = [F1..F4, tau_m1, tau_m2]` through `B = H N`, keeping every rotor thrust in its range and
//! every joint torque within its effort limit.
//!
//! Priorities when the rotors cannot give everything: total thrust first (clamped to what four
//! rotors can give with zero torque), then roll and pitch torque (scaled down together), then
//! yaw torque (scaled down). Each scale is the largest that keeps all four thrusts feasible,
//! found in closed form because thrusts are linear in each part of the wrench.

use nalgebra::{Vector3, Vector4};
use uam_model::{RobotModel, RotorSet, Vector6};

/// Result of one allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Actuator inputs within limits.
    pub u: Vector6,
    /// Body wrench `[T, tau_x, tau_y, tau_z]` the thrusts produce (N, N m).
    pub wrench: Vector4<f64>,
    /// Whether any limit was active.
    pub saturated: bool,
}

/// The allocator (immutable).
#[derive(Debug, Clone)]
pub struct Allocator {
    rotors: RotorSet,
    joint_limits: [f64; 2],
}

/// Largest `s` in `[0, 1]` with `base + s * dir` inside `[lo, hi]` componentwise (`base`
/// assumed inside).
fn max_scale(base: &Vector4<f64>, dir: &Vector4<f64>, lo: f64, hi: f64) -> f64 {
    let mut s: f64 = 1.0;
    for j in 0..4 {
        let d = dir[j];
        if d > 0.0 {
            s = s.min((hi - base[j]) / d);
        } else if d < 0.0 {
            s = s.min((lo - base[j]) / d);
        }
    }
    s.max(0.0)
}

impl Allocator {
    /// The allocator of a robot (its rotors and joint effort limits).
    pub fn new(robot: &RobotModel) -> Self {
        let [l1, l2] = robot.arm_limits();
        Self {
            rotors: robot.rotors.clone(),
            joint_limits: [l1.effort, l2.effort],
        }
    }

    /// The rotors.
    pub fn rotors(&self) -> &RotorSet {
        &self.rotors
    }

    /// Allocates thrust `thrust` (N, along z_b), body torque `torque` (N m, body frame) and
    /// joint torques `joints` (N m).
    pub fn allocate(&self, thrust: f64, torque: &Vector3<f64>, joints: [f64; 2]) -> Allocation {
        let a = self.rotors.allocation_matrix();
        let (lo, hi) = (self.rotors.thrust_min, self.rotors.thrust_max);
        let per_thrust: Vector4<f64> = a.column(0).into_owned();
        let roll_pitch: Vector4<f64> = a.column(1) * torque.x + a.column(2) * torque.y;
        let yaw: Vector4<f64> = a.column(3) * torque.z;

        // Thrust range with zero torque: every rotor's share inside [lo, hi].
        let (mut t_lo, mut t_hi) = (0.0_f64, f64::INFINITY);
        for j in 0..4 {
            t_lo = t_lo.max(lo / per_thrust[j]);
            t_hi = t_hi.min(hi / per_thrust[j]);
        }
        let t = if thrust.is_finite() {
            thrust.clamp(t_lo, t_hi)
        } else {
            t_lo
        };
        let mut saturated = t != thrust;
        let base = per_thrust * t;
        let s_rp = max_scale(&base, &roll_pitch, lo, hi);
        let base = base + roll_pitch * s_rp;
        let s_y = max_scale(&base, &yaw, lo, hi);
        let f = (base + yaw * s_y).map(|x| x.clamp(lo, hi));
        saturated |= s_rp < 1.0 || s_y < 1.0;

        let mut u = Vector6::zeros();
        u.fixed_rows_mut::<4>(0).copy_from(&f);
        for k in 0..2 {
            let lim = self.joint_limits[k];
            u[4 + k] = joints[k].clamp(-lim, lim);
            saturated |= u[4 + k] != joints[k];
        }
        Allocation {
            u,
            wrench: self.rotors.wrench(&f),
            saturated,
        }
    }
}
