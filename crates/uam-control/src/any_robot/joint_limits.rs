//! A joint's URDF position limits as bounds on its acceleration, for the task-space law
//! ([`super::task_space`]): the largest and least acceleration that, held over a horizon `T`
//! from the joint's position `q` and rate `q_dot`, keeps it inside its range shrunk by a
//! margin,
//!
//! ```text
//! a_max = 2 (upper' - q - q_dot T) / T^2,   a_min = 2 (lower' - q - q_dot T) / T^2
//! ```
//!
//! (`lower' = lower + m`, `upper' = upper - m`, `m` a fraction of the range; the position
//! bound of the saturation in the null space, Flacco, De Luca and Khatib 2012). Far from a
//! limit the bounds are wide and never bind; a joint moving toward a limit is braked before it;
//! a joint past the shrunk range gets a bound of the other sign, which pushes it back. The
//! bounds never cross (`a_max - a_min = 2 (upper' - lower') / T^2 > 0`).

/// One joint's shrunk range (rad or m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitBox {
    lower: f64,
    upper: f64,
}

impl LimitBox {
    /// The range `[lower, upper]` (rad or m) shrunk at each end by `margin` (a fraction of
    /// `upper - lower`, in [0, 0.5)).
    pub fn new(lower: f64, upper: f64, margin: f64) -> Self {
        let m = margin * (upper - lower);
        Self {
            lower: lower + m,
            upper: upper - m,
        }
    }

    /// The shrunk range `(lower', upper')` (rad or m).
    pub fn range(&self) -> (f64, f64) {
        (self.lower, self.upper)
    }

    /// `(a_min, a_max)` (rad/s^2 or m/s^2) at position `q` and rate `qd` over the horizon
    /// `horizon` (s, > 0); see the module docs.
    pub fn acceleration_bounds(&self, q: f64, qd: f64, horizon: f64) -> (f64, f64) {
        let k = 2.0 / (horizon * horizon);
        let drift = q + qd * horizon;
        (k * (self.lower - drift), k * (self.upper - drift))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Held over the horizon, either bound brings the joint exactly to the shrunk limit
    /// (`q + q_dot T + a T^2 / 2`), whatever its start; past the limit the bound pushes back.
    #[test]
    fn each_bound_reaches_its_limit_at_the_horizon() {
        let b = LimitBox::new(-1.0, 1.0, 0.05);
        assert_eq!(b.range(), (-0.9, 0.9));
        let t = 0.2;
        for (q, qd) in [(0.0, 0.0), (0.8, 1.0), (-0.85, -2.0), (0.95, 0.0)] {
            let (lo, hi) = b.acceleration_bounds(q, qd, t);
            assert!(lo < hi);
            let end = |a: f64| q + qd * t + 0.5 * a * t * t;
            assert!((end(hi) - 0.9).abs() < 1e-12, "{q} {qd}");
            assert!((end(lo) + 0.9).abs() < 1e-12, "{q} {qd}");
        }
        // At rest past the upper limit: even the largest acceleration is negative.
        assert!(b.acceleration_bounds(0.95, 0.0, t).1 < 0.0);
    }
}
