//! A contact task: push the tool against a surface with a set normal force over a time
//! window (the scene's `[force]` table). The force controller (`uam_control::force_control`)
//! tracks it; the engine's force metrics (`uam_sim::force_metrics`) score it.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::math::unit_direction;

/// The contact task. `normal` is the direction the tool pushes in (world, unit after
/// [`ForceTask::unit_normal`]); the surface pushes back along `-normal`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceTask {
    /// The normal force to hold (N, > 0).
    pub set_point: f64,
    /// The direction the tool pushes into the surface (world; any finite non-zero length).
    #[serde(deserialize_with = "crate::fixed_len::exact")]
    pub normal: [f64; 3],
    /// When the force loop takes over the approach along the normal (s, >= 0).
    pub start: f64,
    /// When the force loop lets go and the tool withdraws (s, > `start`).
    pub end: f64,
    /// The window the force metrics score (s): `[from, to]` inside `[start, end]`.
    #[serde(deserialize_with = "crate::fixed_len::exact")]
    pub hold: [f64; 2],
}

impl ForceTask {
    /// The push direction as a unit vector (world), by the scaled norm of
    /// [`crate::math::unit_direction`] (zero for a `normal` that [`ForceTask::validate`]
    /// refuses).
    pub fn unit_normal(&self) -> Vector3<f64> {
        unit_direction(&Vector3::from(self.normal)).unwrap_or_else(Vector3::zeros)
    }

    /// Whether the force loop is on at time `t` (s): `start <= t < end`.
    pub fn active(&self, t: f64) -> bool {
        t >= self.start && t < self.end
    }

    /// Whether `t` (s) is inside the scored window.
    pub fn in_hold(&self, t: f64) -> bool {
        t >= self.hold[0] && t <= self.hold[1]
    }

    /// The normal force of a contact force `f` on the tool (N, world): how hard the surface
    /// pushes back against the push direction, `-n . f`.
    pub fn normal_force(&self, f: &Vector3<f64>) -> f64 {
        -self.unit_normal().dot(f)
    }

    /// Checks every field against the run's `duration` (s); the error names the field
    /// (`force.hold`).
    pub fn validate(&self, duration: f64) -> Result<(), ModelError> {
        let bad = |field: &str, detail: String| ModelError::InvalidParameter {
            name: format!("force.{field}"),
            detail,
        };
        if !(self.set_point.is_finite() && self.set_point > 0.0 && self.set_point <= 100.0) {
            return Err(bad(
                "set_point",
                format!("{} N must be in (0, 100]", self.set_point),
            ));
        }
        if unit_direction(&Vector3::from(self.normal)).is_none() {
            return Err(bad(
                "normal",
                format!("{:?} must be a finite, non-zero direction", self.normal),
            ));
        }
        if !(self.start.is_finite() && self.start >= 0.0 && self.start < duration) {
            return Err(bad(
                "start",
                format!("{} s must be in [0, duration = {duration} s)", self.start),
            ));
        }
        if !(self.end.is_finite() && self.end > self.start) {
            return Err(bad(
                "end",
                format!("{} s must be after start ({} s)", self.end, self.start),
            ));
        }
        let [a, b] = self.hold;
        if !(a.is_finite() && b.is_finite() && self.start <= a && a < b && b <= self.end) {
            return Err(bad(
                "hold",
                format!(
                    "[{a}, {b}] s must be an interval inside [start, end] = [{}, {}] s",
                    self.start, self.end
                ),
            ));
        }
        // The scored window must be inside the run, or its figures would score fewer samples
        // (none at all for a window after the run) than it says.
        if b > duration {
            return Err(bad(
                "hold",
                format!("[{a}, {b}] s must end by the run's duration ({duration} s)"),
            ));
        }
        // The force window itself must end inside the run, or the loop never lets go and the
        // withdrawal the waypoints describe after `end` is never flown.
        if self.end > duration {
            return Err(bad(
                "end",
                format!(
                    "{} s must be by the run's duration ({duration} s): the force loop would still hold the tool when the run ends",
                    self.end
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task() -> ForceTask {
        ForceTask {
            set_point: 2.0,
            normal: [0.0, 0.0, -2.0],
            start: 1.0,
            end: 5.0,
            hold: [2.0, 5.0],
        }
    }

    #[test]
    fn the_normal_force_is_the_push_back_along_the_unit_normal() {
        let t = task();
        assert_eq!(t.unit_normal(), Vector3::new(0.0, 0.0, -1.0));
        // A stand under the tool pushes up: 2 N of normal force, the sideways part ignored.
        assert_eq!(t.normal_force(&Vector3::new(0.3, 0.0, 2.0)), 2.0);
        assert!(t.active(1.0) && !t.active(5.0) && !t.active(0.99));
        assert!(t.validate(10.0).is_ok());
    }

    #[test]
    fn a_normal_whose_norm_overflows_keeps_its_direction() {
        let mut t = task();
        t.normal = [0.0, 0.0, -1e308];
        assert_eq!(t.unit_normal(), Vector3::new(0.0, 0.0, -1.0));
        t.normal = [-1e308, -1e308, -1e308];
        assert!(t.validate(10.0).is_ok());
        let s = 1.0 / 3f64.sqrt();
        assert!((t.unit_normal() + Vector3::new(s, s, s)).norm() < 1e-15);
        // A push 1 N straight into a surface along that normal reads 1 N, not 0.
        let f = t.unit_normal() * -1.0;
        assert!((t.normal_force(&f) - 1.0).abs() < 1e-15);
    }

    /// A field's name and an edit that makes the task invalid there.
    type BadCase = (&'static str, fn(&mut ForceTask));

    #[test]
    fn bad_fields_are_named() {
        let cases: [BadCase; 7] = [
            ("force.set_point", |t| t.set_point = 0.0),
            ("force.normal", |t| t.normal = [0.0; 3]),
            ("force.start", |t| t.start = 20.0),
            ("force.end", |t| t.end = 0.5),
            ("force.hold", |t| t.hold = [0.5, 3.0]),
            ("force.hold", |t| {
                t.end = 12.0;
                t.hold = [6.0, 12.0];
            }),
            // The window itself past the 10 s run, its scored part inside it.
            ("force.end", |t| t.end = 12.0),
        ];
        for (field, f) in cases {
            let mut t = task();
            f(&mut t);
            let e = t.validate(10.0).unwrap_err().to_string();
            assert!(e.contains(field), "{field}: {e}");
        }
    }
}
