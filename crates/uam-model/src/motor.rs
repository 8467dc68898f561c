//! Rotor motor dynamics: each rotor's speed follows its command through a first-order lag with
//! separate spin-up and spin-down time constants, within a speed range.
//!
//! `tau dOmega/dt = Omega_cmd - Omega`, with `tau = time_constant_up` while the speed rises
//! towards its command and `time_constant_down` while it falls. The command is held over a
//! period `dt` (zero-order hold), so the exact discretisation is
//! `Omega(t + dt) = Omega_cmd + (Omega(t) - Omega_cmd) exp(-dt / tau)`: no integration error, at
//! any period. The command is clamped to `[speed_min, speed_max]` first; the lag's response is a
//! convex combination of its start and its command, so the speed never leaves the range. A time
//! constant of 0 makes the speed equal its command (`exp(-inf) = 0`, taken exactly).
//!
//! The thrust is `K_F Omega^2` of the **actual** speed ([`crate::rotor::Rotor::thrust`]), and so
//! are the drag torque and the rotors' angular momentum (the plant computes them from the
//! thrust it is given).

/// A rotor motor's parameters (robot data `[rotors.dynamics]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorParams {
    /// Time constant while the speed rises towards its command (s, >= 0).
    pub time_constant_up: f64,
    /// Time constant while the speed falls towards its command (s, >= 0).
    pub time_constant_down: f64,
    /// Highest rotor speed (rad/s, > 0).
    pub speed_max: f64,
}

/// `exp(-dt / tau)`: what is left of a first-order lag's error after `dt` (s) with time
/// constant `tau` (s); exactly 0 for `tau = 0`.
pub fn lag_factor(dt: f64, tau: f64) -> f64 {
    if tau > 0.0 { (-dt / tau).exp() } else { 0.0 }
}

/// One rotor's motor: its speed (rad/s) and the lag that moves it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    params: MotorParams,
    /// Lowest speed (rad/s): the speed of the robot's lowest thrust.
    speed_min: f64,
    /// The speed now (rad/s).
    speed: f64,
}

impl Motor {
    /// A motor spinning at `speed` (rad/s, clamped to `[speed_min, params.speed_max]`), with
    /// `speed_min` (rad/s) its lowest speed.
    pub fn new(params: MotorParams, speed_min: f64, speed: f64) -> Self {
        let mut m = Self {
            params,
            speed_min,
            speed: 0.0,
        };
        m.speed = m.limit(speed);
        m
    }

    /// The speed now (rad/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// `command` (rad/s) clamped to the speed range.
    pub fn limit(&self, command: f64) -> f64 {
        command.clamp(self.speed_min, self.params.speed_max)
    }

    /// Advances `dt` (s) with the speed command `command` (rad/s; clamped to the range) held;
    /// the speed reached (rad/s).
    pub fn step(&mut self, command: f64, dt: f64) -> f64 {
        let target = self.limit(command);
        let tau = if target >= self.speed {
            self.params.time_constant_up
        } else {
            self.params.time_constant_down
        };
        let a = lag_factor(dt, tau);
        self.speed = if a == 0.0 {
            target
        } else {
            target + (self.speed - target) * a
        };
        self.speed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: MotorParams = MotorParams {
        time_constant_up: 0.03,
        time_constant_down: 0.05,
        speed_max: 700.0,
    };

    /// The exact discretisation: after n periods the error is `exp(-n dt / tau)` of the start's,
    /// so at t = tau the response is 1 - 1/e = 63.2 % of the step, up and down.
    #[test]
    fn step_response_reaches_63_percent_at_the_time_constant() {
        let dt = 0.001;
        for (from, to, tau) in [(300.0, 500.0, 0.03f64), (500.0, 300.0, 0.05)] {
            let mut m = Motor::new(P, 0.0, from);
            let n = (tau / dt).round() as usize;
            let mut s = from;
            for _ in 0..n {
                s = m.step(to, dt);
            }
            let share = (s - from) / (to - from);
            let expected = 1.0 - (-1.0f64).exp();
            assert!(
                (share - expected).abs() < 1e-9,
                "{from}->{to}: {share} at tau, expected {expected}"
            );
        }
    }

    #[test]
    fn speed_stays_within_its_range() {
        let mut m = Motor::new(P, 100.0, 5000.0);
        assert_eq!(m.speed(), 700.0);
        for k in 0..2000 {
            let s = m.step(if k % 300 < 150 { 1e6 } else { -1e6 }, 0.001);
            assert!((100.0..=700.0).contains(&s), "speed {s} out of range");
        }
    }

    #[test]
    fn zero_time_constants_follow_the_command_exactly() {
        let p = MotorParams {
            time_constant_up: 0.0,
            time_constant_down: 0.0,
            ..P
        };
        let mut m = Motor::new(p, 0.0, 0.0);
        for c in [123.456, 654.321, 0.1, 699.999] {
            assert_eq!(m.step(c, 0.001), c);
        }
    }
}
