//! The figures of a contact task ([`ForceTask`]), from the engine's true contact force on the
//! tool, one sample per control period:
//!
//! - `rms_error_n`, `max_error_n`, `mean_n`: the true normal force against the set point over
//!   the scored window `hold` (N);
//! - `peak_n`: the largest true normal force of the whole run (N), the touch-down included;
//! - `touchdown_peak_n`: the largest true normal force from the first contact to
//!   [`TOUCHDOWN_WINDOW`] after it (N): the impact of the touch-down alone;
//! - `contact_losses`: how often the contact opened inside the window after it had closed
//!   (the true normal force at or below [`CONTACT_THRESHOLD`]);
//! - `slip_mm`: the largest tangential deviation of the tool from its reference inside the
//!   window, `|(I - n n^T)(p - p_ref)|` (mm): how far the tool slides off where the path puts
//!   it, still or sliding;
//! - `contact_slip_mm`: the same deviation's largest value in any period the tool touches,
//!   over the whole run (mm): the touch-down, the settling before the window and the let-go
//!   included, where a tool can slide far on the surface while the window's figure stays small;
//! - `contact_at_end`, `last_contact_s`: whether the tool still touched at the run's end, and
//!   when it last did (s): withdrawing must end the contact.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use uam_model::force_task::ForceTask;

/// A normal force at or below this (N) is no contact.
pub const CONTACT_THRESHOLD: f64 = 0.01;

/// How long after the first contact the touch-down's peak is taken (s).
pub const TOUCHDOWN_WINDOW: f64 = 0.5;

/// The contact task's figures (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceMetrics {
    /// The normal force to hold (N).
    pub set_point_n: f64,
    /// RMS of the true normal force's error over the window (N).
    pub rms_error_n: f64,
    /// Largest absolute error over the window (N).
    pub max_error_n: f64,
    /// Mean true normal force over the window (N).
    pub mean_n: f64,
    /// Largest true normal force of the run (N).
    pub peak_n: f64,
    /// Largest true normal force within [`TOUCHDOWN_WINDOW`] of the first contact (N; 0 if
    /// the tool never touched; a summary written before it was measured reads 0).
    #[serde(default)]
    pub touchdown_peak_n: f64,
    /// Contact openings inside the window.
    pub contact_losses: u32,
    /// Largest tangential deviation of the tool from its reference over the window (mm).
    pub slip_mm: f64,
    /// Largest tangential deviation of the tool from its reference in any period of the run
    /// in which it touches (mm).
    pub contact_slip_mm: f64,
    /// Whether the tool touched the surface in the run's last period.
    pub contact_at_end: bool,
    /// When the tool last touched (s); `None` if it never did.
    pub last_contact_s: Option<f64>,
}

/// Accumulates [`ForceMetrics`] over a run.
#[derive(Debug, Clone)]
pub struct ForceTracker {
    task: ForceTask,
    normal: Vector3<f64>,
    tangent: Matrix3<f64>,
    sum_sq: f64,
    sum: f64,
    n: u64,
    max_error: f64,
    peak: f64,
    first_contact: Option<f64>,
    touchdown_peak: f64,
    losses: u32,
    slip: f64,
    contact_slip: f64,
    touching: bool,
    last_contact: Option<f64>,
}

impl ForceTracker {
    /// A tracker of `task` (valid).
    pub fn new(task: ForceTask) -> Self {
        let n = task.unit_normal();
        Self {
            task,
            normal: n,
            tangent: Matrix3::identity() - n * n.transpose(),
            sum_sq: 0.0,
            sum: 0.0,
            n: 0,
            max_error: 0.0,
            peak: 0.0,
            first_contact: None,
            touchdown_peak: 0.0,
            losses: 0,
            slip: 0.0,
            contact_slip: 0.0,
            touching: false,
            last_contact: None,
        }
    }

    /// The task.
    pub fn task(&self) -> &ForceTask {
        &self.task
    }

    /// The normal force of a contact force `f` on the tool (N): [`ForceTask::normal_force`]
    /// with the unit normal computed once.
    pub fn normal_force(&self, f: &Vector3<f64>) -> f64 {
        -self.normal.dot(f)
    }

    /// One control period at `t` (s): the true contact force on the tool `force` (N, world),
    /// the tool's position `tool` and its reference `tool_ref` (m, world). Returns the true
    /// normal force.
    pub fn add(
        &mut self,
        t: f64,
        force: &Vector3<f64>,
        tool: &Vector3<f64>,
        tool_ref: &Vector3<f64>,
    ) -> f64 {
        let f = self.normal_force(force);
        self.peak = self.peak.max(f);
        let touching = f > CONTACT_THRESHOLD;
        let slip = (self.tangent * (tool - tool_ref)).norm();
        if touching {
            let first = *self.first_contact.get_or_insert(t);
            if t - first <= TOUCHDOWN_WINDOW {
                self.touchdown_peak = self.touchdown_peak.max(f);
            }
            self.last_contact = Some(t);
            self.contact_slip = self.contact_slip.max(slip);
        }
        if self.task.in_hold(t) {
            let e = f - self.task.set_point;
            self.sum_sq += e * e;
            self.sum += f;
            self.n += 1;
            self.max_error = self.max_error.max(e.abs());
            if self.touching && !touching {
                self.losses += 1;
            }
            self.slip = self.slip.max(slip);
        }
        self.touching = touching;
        f
    }

    /// The figures so far.
    pub fn metrics(&self) -> ForceMetrics {
        let n = self.n.max(1) as f64;
        ForceMetrics {
            set_point_n: self.task.set_point,
            rms_error_n: (self.sum_sq / n).sqrt(),
            max_error_n: self.max_error,
            mean_n: self.sum / n,
            peak_n: self.peak,
            touchdown_peak_n: self.touchdown_peak,
            contact_losses: self.losses,
            slip_mm: 1e3 * self.slip,
            contact_slip_mm: 1e3 * self.contact_slip,
            contact_at_end: self.touching,
            last_contact_s: self.last_contact,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 N push down between 0 and 10 s, scored over 1-3 s.
    fn task() -> ForceTask {
        ForceTask {
            set_point: 2.0,
            normal: [0.0, 0.0, -1.0],
            start: 0.0,
            end: 10.0,
            hold: [1.0, 3.0],
        }
    }

    /// Constant pushes: the error figures are the arithmetic of the samples; a gap in the
    /// window counts one loss; sideways motion is slip, motion along the normal is not; a
    /// slide while touching outside the window counts in the run's contact slip only, one
    /// off the surface in neither.
    #[test]
    fn the_figures_follow_the_samples() {
        let task = task();
        let mut tr = ForceTracker::new(task);
        let zero = Vector3::zeros();
        // Before the window: a 5 N impact (peak), not scored, 7 mm off sideways; then 20 mm
        // off sideways but off the surface.
        tr.add(
            0.5,
            &Vector3::new(0.0, 0.0, 5.0),
            &Vector3::new(0.0, 0.007, 0.0),
            &zero,
        );
        tr.add(0.6, &zero, &Vector3::new(0.02, 0.0, 0.0), &zero);
        // In the window: 2.5 N twice, then a loss, then 2.5 N; the tool 3 mm off sideways,
        // 9 mm off along the normal.
        let off = Vector3::new(0.003, 0.0, -0.009);
        for (t, fz) in [(1.0, 2.5), (1.5, 2.5), (2.0, 0.0), (2.5, 2.5)] {
            tr.add(t, &Vector3::new(0.1, 0.0, fz), &off, &zero);
        }
        // After the window, off the surface.
        tr.add(4.0, &zero, &zero, &zero);
        let m = tr.metrics();
        assert_eq!(m.peak_n, 5.0);
        // The first contact at 0.5 s: its window ends at 1.0 s, so the 2.5 N push at 1.0 s
        // counts and the 5 N impact is its peak.
        assert_eq!(m.touchdown_peak_n, 5.0);
        assert_eq!(m.contact_losses, 1);
        assert!((m.mean_n - 7.5 / 4.0).abs() < 1e-12);
        assert!((m.max_error_n - 2.0).abs() < 1e-12);
        assert!((m.rms_error_n - ((3.0 * 0.25 + 4.0) / 4.0f64).sqrt()).abs() < 1e-12);
        assert!((m.slip_mm - 3.0).abs() < 1e-9, "{}", m.slip_mm);
        assert!(
            (m.contact_slip_mm - 7.0).abs() < 1e-9,
            "{}",
            m.contact_slip_mm
        );
        assert!(!m.contact_at_end);
        assert_eq!(m.last_contact_s, Some(2.5));
    }

    /// The touch-down's peak is taken over the first contact's window only: a larger push
    /// later (a slide's chatter) is the run's peak, not the touch-down's.
    #[test]
    fn the_touchdown_peak_ends_with_its_window() {
        let task = task();
        let mut tr = ForceTracker::new(task);
        let zero = Vector3::zeros();
        let push = |f: f64| Vector3::new(0.0, 0.0, f);
        tr.add(0.2, &zero, &zero, &zero);
        tr.add(0.3, &push(2.6), &zero, &zero);
        tr.add(0.8, &push(2.9), &zero, &zero);
        tr.add(0.81, &push(9.0), &zero, &zero);
        let m = tr.metrics();
        assert_eq!((m.touchdown_peak_n, m.peak_n), (2.9, 9.0));
        assert_eq!(ForceTracker::new(task).metrics().touchdown_peak_n, 0.0);
    }
}
