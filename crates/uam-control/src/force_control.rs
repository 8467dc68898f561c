//! The force loop of a contact task: an admittance on top of the position (or task-space)
//! law, which shifts the reference along the push direction `n` (docs/control.md, "Force
//! control").
//!
//! With `f = -n . F_wrist` the measured normal force and `f_d` the set point, the offset `s`
//! of the reference along `n` (m) follows, while the task is active (`start <= t < end`),
//!
//! ```text
//! M_a s_ddot + D_a s_dot = f_d - f                   (no spring: integral force action)
//! p_r' = p_r + s n,  v_r' = v_r + s_dot n,  a_r' = a_r + s_ddot n
//! ```
//!
//! integrated semi-implicitly once per control period, `|s| <= max_offset`. In free space
//! (`f = 0`) the reference advances at `f_d / D_a`: a guarded approach. In contact, the
//! position loop with its disturbance observer holds the tool where the reference is, so the
//! contact force rises with the offset until `f = f_d`, with no steady-state error (the
//! admittance has no spring). After `end` the offset decays to zero with the time constant
//! `release_time` (the scene's path withdraws the tool). The offset moves the body's position
//! reference, which moves the tool's reference by exactly `s n` (the arm's angles and the yaw
//! are unchanged), so the same shift serves every controller kind.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use uam_model::force_task::ForceTask;
use uam_model::{Measurement, Reference};

use crate::error::ControlError;

/// The admittance's settings (`[controller.force]`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct AdmittanceConfig {
    /// Virtual mass `M_a` (kg, > 0): with `D_a`, the time constant `M_a / D_a` that filters
    /// the sensor's noise.
    pub mass: f64,
    /// Virtual damping `D_a` (N s/m, > 0): the free approach runs at `f_d / D_a`.
    pub damping: f64,
    /// The largest offset of the reference along the normal (m, > 0).
    pub max_offset: f64,
    /// Time constant of the offset's release after the task's end (s, > 0).
    pub release_time: f64,
    /// The guarded approach's speed (m/s, > 0): until the sensor first reads contact, the
    /// offset advances at most this fast; `None` (the default, the loop as first built)
    /// leaves the free approach at `f_d / D_a`.
    pub approach_speed: Option<f64>,
    /// The measured normal force that marks the first contact (N, > 0; read only with
    /// `approach_speed`).
    pub contact_force: f64,
}

impl Default for AdmittanceConfig {
    fn default() -> Self {
        Self {
            mass: 1.0,
            damping: 40.0,
            max_offset: 0.05,
            release_time: 0.3,
            approach_speed: None,
            contact_force: 0.3,
        }
    }
}

impl AdmittanceConfig {
    /// Whether every field is the default (then a scene's `[controller]` prints without it).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Checks every field; the error names it (`force.damping`).
    pub fn validate(&self) -> Result<(), ControlError> {
        for (field, v) in [
            ("mass", self.mass),
            ("damping", self.damping),
            ("max_offset", self.max_offset),
            ("release_time", self.release_time),
            ("approach_speed", self.approach_speed.unwrap_or(1.0)),
            ("contact_force", self.contact_force),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ControlError::InvalidConfig {
                    field: format!("force.{field}"),
                    detail: format!("{v} must be finite and > 0"),
                });
            }
        }
        Ok(())
    }
}

/// The force loop's state.
#[derive(Debug, Clone)]
pub struct Admittance {
    config: AdmittanceConfig,
    task: ForceTask,
    normal: Vector3<f64>,
    dt: f64,
    offset: f64,
    rate: f64,
    /// Whether the sensor has read contact since the task started.
    touched: bool,
}

impl Admittance {
    /// The loop for `task` (valid) with `config` (valid) at control period `dt` (s).
    pub fn new(config: AdmittanceConfig, task: ForceTask, dt: f64) -> Self {
        Self {
            config,
            normal: task.unit_normal(),
            task,
            dt,
            offset: 0.0,
            rate: 0.0,
            touched: false,
        }
    }

    /// Back to no offset.
    pub fn reset(&mut self) {
        self.offset = 0.0;
        self.rate = 0.0;
        self.touched = false;
    }

    /// Whether the sensor has read contact since the task started (the guarded approach's
    /// end).
    pub fn touched(&self) -> bool {
        self.touched
    }

    /// The offset along the normal (m) and its rate (m/s).
    pub fn offset(&self) -> (f64, f64) {
        (self.offset, self.rate)
    }

    /// One control period: advances the offset from the measured wrist force `m.wrist_force`
    /// at `m.time` and returns `r` shifted along the normal.
    pub fn shift(&mut self, m: &Measurement, r: &Reference) -> Reference {
        let c = &self.config;
        let t = m.time;
        let mut acc = 0.0;
        if self.task.active(t) {
            let f = -self.normal.dot(&m.wrist_force);
            acc = (self.task.set_point - f - c.damping * self.rate) / c.mass;
            self.rate += acc * self.dt;
            self.touched |= f >= c.contact_force;
            if let Some(v) = c.approach_speed
                && !self.touched
                && self.rate > v
            {
                // The guarded approach: no faster than `v` until the first contact.
                acc -= (self.rate - v) / self.dt;
                self.rate = v;
            }
            self.offset += self.rate * self.dt;
            if self.offset.abs() > c.max_offset {
                self.offset = self.offset.clamp(-c.max_offset, c.max_offset);
                self.rate = 0.0;
                acc = 0.0;
            }
        } else if t >= self.task.end {
            self.rate = -self.offset / c.release_time;
            self.offset += self.rate * self.dt;
        }
        let mut out = *r;
        for i in 0..3 {
            out.q[i] += self.offset * self.normal[i];
            out.qd[i] += self.rate * self.normal[i];
            out.qdd[i] += acc * self.normal[i];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task() -> ForceTask {
        ForceTask {
            set_point: 2.0,
            normal: [0.0, 0.0, -1.0],
            start: 0.0,
            end: 5.0,
            hold: [1.0, 5.0],
        }
    }

    fn at(t: f64, fz: f64) -> Measurement {
        Measurement {
            time: t,
            wrist_force: Vector3::new(0.0, 0.0, fz),
            ..Measurement::default()
        }
    }

    /// In free space the reference approaches along the normal at `f_d / D_a` (after the
    /// virtual mass's time constant); against a spring surface it settles where the force is
    /// the set point (no steady-state error); after the end the offset decays to zero.
    #[test]
    fn free_approach_speed_and_zero_steady_state_error_on_a_spring() {
        let c = AdmittanceConfig::default();
        let dt = 1e-3;
        let mut a = Admittance::new(c, task(), dt);
        let r = Reference::default();
        for k in 0..500 {
            a.shift(&at(k as f64 * dt, 0.0), &r);
        }
        let (_, rate) = a.offset();
        assert!((rate - 2.0 / c.damping).abs() < 1e-6, "{rate}");
        // A 500 N/m surface 2 mm below the reference.
        let mut a = Admittance::new(c, task(), dt);
        let mut f = 0.0;
        for k in 0..5000 {
            let shifted = a.shift(&at(k as f64 * dt, f), &r);
            f = (500.0 * (-shifted.q[2] - 0.002)).max(0.0);
        }
        assert!((f - 2.0).abs() < 1e-3, "{f}");
        let shifted = a.shift(&at(4.999, f), &r);
        assert!((shifted.q[2] + 0.006).abs() < 1e-4, "{}", shifted.q[2]);
        for k in 0..3000 {
            a.shift(&at(5.0 + k as f64 * dt, 0.0), &r);
        }
        assert!(a.offset().0.abs() < 1e-5, "{:?}", a.offset());
    }

    /// With a guarded approach the free approach runs at `approach_speed` (not `f_d / D_a`)
    /// until the sensor reads `contact_force`; after that the admittance runs as without it.
    #[test]
    fn the_guarded_approach_is_slow_until_the_first_contact() {
        let c = AdmittanceConfig {
            approach_speed: Some(0.005),
            ..Default::default()
        };
        let dt = 1e-3;
        let mut a = Admittance::new(c, task(), dt);
        let r = Reference::default();
        for k in 0..500 {
            a.shift(&at(k as f64 * dt, 0.0), &r);
        }
        assert!(!a.touched());
        assert!((a.offset().1 - 0.005).abs() < 1e-12, "{:?}", a.offset());
        // A contact reading of 0.5 N ends the guard: the rate then grows past the guard's
        // speed (still short of the set point, the admittance advances).
        a.shift(&at(0.5, 0.5), &r);
        assert!(a.touched());
        for k in 1..200 {
            a.shift(&at(0.5 + k as f64 * dt, 0.5), &r);
        }
        assert!(a.offset().1 > 0.01, "{:?}", a.offset());
        let bad = AdmittanceConfig {
            approach_speed: Some(0.0),
            ..Default::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("force.approach_speed"), "{e}");
    }

    #[test]
    fn bad_settings_name_their_field() {
        let c = AdmittanceConfig {
            damping: 0.0,
            ..Default::default()
        };
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .contains("force.damping")
        );
    }
}
