//! Joint servo dynamics: each arm joint's torque follows its command through a first-order lag
//! (the servo's torque bandwidth), and is cut where it would drive the joint past its speed
//! limit.
//!
//! `tau_s dT/dt = T_cmd - T`, discretised exactly over a period `dt` with the command held:
//! `T(t + dt) = T_cmd + (T(t) - T_cmd) exp(-dt / tau_s)`; `tau_s = 1 / (2 pi f_bw)` for a
//! bandwidth `f_bw` (Hz). The command is clamped to the joint's effort limit first, so the
//! torque stays within it.
//!
//! **Velocity limit** (the URDF's `<limit velocity>`): a servo cannot drive its joint faster than
//! its top speed. Where the joint already turns at or beyond that speed (`|rate| >= v_max`), the
//! torque that pushes it further in the same direction is cut to zero; a torque that brakes it
//! passes. The joint rate is the one at the period's start, held over the period. The lag's own
//! state is not cut (it is the motor's torque; the cut is what reaches the joint).

use crate::motor::lag_factor;

/// A joint servo's parameters (robot data `[servos]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoParams {
    /// Torque time constant `tau_s` (s, >= 0): `1 / (2 pi bandwidth)`.
    pub time_constant: f64,
}

/// One joint's servo: its torque (N m) and the lag that moves it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    time_constant: f64,
    /// Effort limit (N m).
    effort: f64,
    /// Speed limit (rad/s).
    velocity: f64,
    /// The lag's torque now (N m).
    torque: f64,
}

impl Servo {
    /// A servo giving `torque` (N m, clamped to the effort limit) now, with its joint's effort
    /// limit `effort` (N m) and speed limit `velocity` (rad/s).
    pub fn new(params: ServoParams, effort: f64, velocity: f64, torque: f64) -> Self {
        Self {
            time_constant: params.time_constant,
            effort,
            velocity,
            torque: torque.clamp(-effort, effort),
        }
    }

    /// The lag's torque now (N m), before the velocity cut.
    pub fn torque(&self) -> f64 {
        self.torque
    }

    /// Advances `dt` (s) with the torque command `command` (N m; clamped to the effort limit)
    /// held; the torque that reaches the joint turning at `rate` (rad/s): the lag's torque,
    /// cut to zero where it pushes a joint at or past its speed limit further.
    pub fn step(&mut self, command: f64, rate: f64, dt: f64) -> f64 {
        let target = command.clamp(-self.effort, self.effort);
        let a = lag_factor(dt, self.time_constant);
        self.torque = if a == 0.0 {
            target
        } else {
            target + (self.torque - target) * a
        };
        self.applied(rate)
    }

    /// The lag's torque as it reaches a joint turning at `rate` (rad/s): the velocity cut.
    pub fn applied(&self, rate: f64) -> f64 {
        if rate.abs() >= self.velocity && self.torque * rate > 0.0 {
            0.0
        } else {
            self.torque
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_reaches_63_percent_at_the_time_constant() {
        let tau = 0.008;
        let dt = 0.0005;
        let mut s = Servo::new(ServoParams { time_constant: tau }, 0.7, 6.0, 0.0);
        let mut t = 0.0;
        for _ in 0..(tau / dt).round() as usize {
            t = s.step(0.5, 0.0, dt);
        }
        let share = t / 0.5;
        assert!((share - (1.0 - (-1.0f64).exp())).abs() < 1e-9, "{share}");
    }

    #[test]
    fn torque_past_the_speed_limit_is_cut_and_braking_passes() {
        let mut s = Servo::new(ServoParams { time_constant: 0.0 }, 0.7, 6.0, 0.0);
        assert_eq!(s.step(0.3, 5.9, 0.001), 0.3);
        assert_eq!(s.step(0.3, 6.0, 0.001), 0.0);
        assert_eq!(s.step(-0.3, 6.5, 0.001), -0.3);
        assert_eq!(s.step(-0.3, -6.5, 0.001), 0.0);
        assert_eq!(s.step(2.0, 0.0, 0.001), 0.7, "effort limit");
    }
}
