//! Trapezoidal time scaling: a path parameter `s(t)` that covers a distance `D` from rest to
//! rest with constant acceleration `a`, an optional cruise at rate `v`, and constant
//! deceleration `a` (a triangle when `D < v^2 / a`). `s_dot` is continuous and bounded by `v`;
//! `s_ddot` is piecewise constant (`+a`, `0`, `-a`), so the jerk is not limited. The one
//! exception, [`Trapezoid::cruising`] with no ramp, moves at `v` from its start to its end.
//!
//! Units follow the parameter: metres of arc length for lines and arcs, radians of phase for
//! the periodic segments (then `v` is rad/s and `a` rad/s^2).

/// `s(t)` and its first two time derivatives at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaled {
    /// The parameter `s` (its unit).
    pub s: f64,
    /// `ds/dt` (unit/s).
    pub rate: f64,
    /// `d2s/dt2` (unit/s^2).
    pub accel: f64,
}

/// A trapezoidal velocity profile over `[0, duration]` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    distance: f64,
    peak: f64,
    accel: f64,
    ramp: f64,
    duration: f64,
}

impl Trapezoid {
    /// The fastest profile over `distance > 0` with rate at most `max_rate > 0` and
    /// acceleration at most `max_accel > 0` (the caller checks the signs and finiteness).
    pub fn fastest(distance: f64, max_rate: f64, max_accel: f64) -> Self {
        let peak = if distance >= max_rate * max_rate / max_accel {
            max_rate
        } else {
            (distance * max_accel).sqrt()
        };
        let ramp = peak / max_accel;
        Self {
            distance,
            peak,
            accel: max_accel,
            ramp,
            duration: ramp + distance / peak,
        }
    }

    /// A profile that cruises at exactly `rate > 0` and reaches it in `ramp >= 0` s (`ramp = 0`:
    /// it starts and stops at full rate). Needs `ramp <= distance / rate`.
    pub fn cruising(distance: f64, rate: f64, ramp: f64) -> Self {
        Self {
            distance,
            peak: rate,
            accel: if ramp > 0.0 {
                rate / ramp
            } else {
                f64::INFINITY
            },
            ramp,
            duration: ramp + distance / rate,
        }
    }

    /// Total time (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The distance covered.
    pub fn distance(&self) -> f64 {
        self.distance
    }

    /// The highest rate reached.
    pub fn peak_rate(&self) -> f64 {
        self.peak
    }

    /// `s(t)`, held at `0` before `t = 0` and at exactly `distance` from `t = duration` on.
    pub fn at(&self, t: f64) -> Scaled {
        let (d, v, a, tr, tf) = (
            self.distance,
            self.peak,
            self.accel,
            self.ramp,
            self.duration,
        );
        if t <= 0.0 {
            Scaled {
                s: 0.0,
                rate: if tr > 0.0 { 0.0 } else { v },
                accel: 0.0,
            }
        } else if t >= tf {
            Scaled {
                s: d,
                rate: if tr > 0.0 { 0.0 } else { v },
                accel: 0.0,
            }
        } else if t < tr {
            Scaled {
                s: 0.5 * a * t * t,
                rate: a * t,
                accel: a,
            }
        } else if t <= tf - tr {
            Scaled {
                s: v * (t - 0.5 * tr),
                rate: v,
                accel: 0.0,
            }
        } else {
            let r = tf - t;
            Scaled {
                s: d - 0.5 * a * r * r,
                rate: a * r,
                accel: -a,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covers_the_distance_within_the_limits_and_ends_exactly() {
        for &(d, v, a) in &[(2.0, 0.5, 1.0), (0.1, 0.5, 1.0), (1.0, 1.0, 1.0)] {
            let p = Trapezoid::fastest(d, v, a);
            assert_eq!(p.at(p.duration()).s, d);
            assert!(p.peak_rate() <= v);
            let mut prev = 0.0;
            for k in 0..=10_000 {
                let x = p.at(p.duration() * k as f64 / 10_000.0);
                assert!(x.rate <= v && x.rate >= 0.0 && x.accel.abs() <= a);
                assert!(x.s >= prev - 1e-15);
                prev = x.s;
            }
        }
    }

    #[test]
    fn cruising_rate_is_exact_between_the_ramps() {
        let p = Trapezoid::cruising(4.0 * std::f64::consts::PI, 2.0, 0.5);
        assert_eq!(p.duration(), 0.5 + 2.0 * std::f64::consts::PI);
        assert_eq!(p.at(1.0).rate, 2.0);
        let s = p.at(p.duration() - 0.25);
        assert!((s.s - (p.distance() - 0.5 * 4.0 * 0.25 * 0.25)).abs() < 1e-12);
    }
}
