//! Run statistics (tracking errors, efforts, saturation) and the payload's story (lift-off,
//! slip relative to the fingers, placement), computed every control period.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use uam_model::kinematics::EndEffectorPose;
use uam_model::math::{Vector6, Vector8, euler_zyx, wrap_angle};
use uam_model::record::EventKind;

use crate::environment::PlaceTarget;
use crate::plant::{GripperCommand, PayloadState};

/// Statistics accumulated every control period.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStats {
    /// Periods counted.
    pub count: usize,
    /// Sum of squared errors per coordinate (angles wrapped).
    pub sum_sq: [f64; 8],
    /// Largest |error| per coordinate.
    pub max_abs: [f64; 8],
    /// Sum of squared task-space errors (x_e, y_e, z_e, psi_e, theta_e, phi_e); the angle
    /// errors are the ZYX angles of `R_des^T R` (defined everywhere, also where the tool's
    /// own Euler angles are singular).
    pub task_sum_sq: [f64; 6],
    /// Largest commanded rotor thrust (N).
    pub max_thrust: f64,
    /// Smallest commanded rotor thrust (N).
    pub min_thrust: f64,
    /// Largest |tau_m1| (N m).
    pub max_tau1: f64,
    /// Largest |tau_m2| (N m).
    pub max_tau2: f64,
    /// Periods with an active actuator limit.
    pub saturated_steps: usize,
}

impl Default for RunStats {
    fn default() -> Self {
        Self {
            count: 0,
            sum_sq: [0.0; 8],
            max_abs: [0.0; 8],
            task_sum_sq: [0.0; 6],
            max_thrust: f64::NEG_INFINITY,
            min_thrust: f64::INFINITY,
            max_tau1: 0.0,
            max_tau2: 0.0,
            saturated_steps: 0,
        }
    }
}

impl RunStats {
    /// Adds one period.
    #[allow(clippy::too_many_arguments)]
    pub fn add(
        &mut self,
        q: &Vector8,
        q_des: &Vector8,
        ee: &Vector3<f64>,
        ee_rotation: &Matrix3<f64>,
        ee_des: &Vector3<f64>,
        ee_rotation_des: &Matrix3<f64>,
        u: &Vector6,
        saturated: bool,
    ) {
        self.count += 1;
        for i in 0..8 {
            let e = if (3..6).contains(&i) {
                wrap_angle(q_des[i] - q[i])
            } else {
                q_des[i] - q[i]
            };
            self.sum_sq[i] += e * e;
            self.max_abs[i] = self.max_abs[i].max(e.abs());
        }
        let angles = euler_zyx(&(ee_rotation_des.transpose() * ee_rotation));
        for i in 0..3 {
            let e = ee_des[i] - ee[i];
            self.task_sum_sq[i] += e * e;
            self.task_sum_sq[3 + i] += angles[i] * angles[i];
        }
        for j in 0..4 {
            self.max_thrust = self.max_thrust.max(u[j]);
            self.min_thrust = self.min_thrust.min(u[j]);
        }
        self.max_tau1 = self.max_tau1.max(u[4].abs());
        self.max_tau2 = self.max_tau2.max(u[5].abs());
        self.saturated_steps += usize::from(saturated);
    }

    /// RMS error per coordinate.
    pub fn rms(&self) -> [f64; 8] {
        let n = self.count.max(1) as f64;
        self.sum_sq.map(|s| (s / n).sqrt())
    }

    /// RMS task-space error (m, m, m, rad, rad, rad).
    pub fn task_rms(&self) -> [f64; 6] {
        let n = self.count.max(1) as f64;
        self.task_sum_sq.map(|s| (s / n).sqrt())
    }

    /// RMS length of the tool's position error (m) and of its orientation error (rad): the
    /// root of the mean of `|e_p|^2` and of `|angles(R_des^T R)|^2` (to first order the RMS
    /// of the rotation angle between the tool's frame and its reference).
    pub fn tool_rms(&self) -> [f64; 2] {
        let n = self.count.max(1) as f64;
        let s = &self.task_sum_sq;
        [
            ((s[0] + s[1] + s[2]) / n).sqrt(),
            ((s[3] + s[4] + s[5]) / n).sqrt(),
        ]
    }
}

/// What happened to the payload (the `payload` section of `summary.json`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PayloadMetrics {
    /// Whether the scene has a payload (not serialized: a summary has no payload section
    /// without one).
    #[serde(skip)]
    pub present: bool,
    /// Lifted, then held until the gripper opened (never dropped).
    pub held: bool,
    /// When it left its stand (s).
    pub lift_off_s: Option<f64>,
    /// Largest displacement relative to the tool frame while held (mm).
    pub max_slip_mm: Option<f64>,
    /// Distance of its final position from the target (mm).
    pub placement_error_mm: Option<f64>,
    /// Released, and at the end of the run resting on the target stand: touching it, not
    /// touching a finger, still (below [`PLACED_SPEED`]), its centre over the stand's top and
    /// within [`PLACED_HEIGHT`] of the resting height (false in summaries written before it
    /// existed).
    #[serde(default)]
    pub placed: bool,
    /// When it came to rest on a stand after release (s), whether it stayed there or not.
    pub placed_s: Option<f64>,
    /// Largest finger contact force while held (N).
    pub max_contact_force_n: Option<f64>,
    /// Mean finger contact force while held (N).
    pub mean_contact_force_n: Option<f64>,
}

/// Follows the payload through a run.
#[derive(Debug, Clone)]
pub struct PayloadTracker {
    target: Option<PlaceTarget>,
    start_z: Option<f64>,
    closed: bool,
    released: bool,
    lift_off: Option<f64>,
    offset: Option<Vector3<f64>>,
    max_slip: f64,
    lost_steps: usize,
    dropped: bool,
    still_since: Option<f64>,
    placed: Option<f64>,
    force_sum: f64,
    force_max: f64,
    force_n: usize,
    present: bool,
}

/// Periods without finger contact after which a lifted payload counts as dropped.
const LOST_STEPS: usize = 100;

/// Largest speed of a payload that counts as resting (m/s), for `placed_s` and `placed`.
pub const PLACED_SPEED: f64 = 2e-3;

/// Largest distance of a placed payload's centre from its resting height on the target
/// stand (m): a cube standing on its stand, not lying on the ground against it.
pub const PLACED_HEIGHT: f64 = 5e-3;

impl PayloadTracker {
    /// A tracker; `target` is where the payload should end.
    pub fn new(target: Option<PlaceTarget>) -> Self {
        Self {
            target,
            start_z: None,
            closed: false,
            released: false,
            lift_off: None,
            offset: None,
            max_slip: 0.0,
            lost_steps: 0,
            dropped: false,
            still_since: None,
            placed: None,
            force_sum: 0.0,
            force_max: 0.0,
            force_n: 0,
            present: false,
        }
    }

    /// A gripper command.
    pub fn command(&mut self, c: GripperCommand) {
        match c {
            GripperCommand::Close => self.closed = true,
            GripperCommand::Open => {
                if self.lift_off.is_some() {
                    self.released = true;
                }
            }
        }
    }

    /// One period; returns an event when one happens.
    pub fn update(
        &mut self,
        t: f64,
        payload: &Option<PayloadState>,
        tool: &EndEffectorPose,
    ) -> Option<EventKind> {
        let p = payload.as_ref()?;
        self.present = true;
        let z0 = *self.start_z.get_or_insert(p.pose.p.z);
        let rel = tool.rotation.transpose() * (p.pose.p - tool.position);
        if self.closed && self.lift_off.is_none() && !self.released {
            if p.on_stand.is_none() && p.held && p.pose.p.z > z0 + 0.002 {
                self.lift_off = Some(t);
                self.offset = Some(rel);
                return Some(EventKind::LiftOff);
            }
            return None;
        }
        if let (Some(offset), false) = (self.offset, self.released) {
            self.max_slip = self.max_slip.max((rel - offset).norm());
            self.lost_steps = if p.held { 0 } else { self.lost_steps + 1 };
            if self.lost_steps > LOST_STEPS {
                self.dropped = true;
            }
            return None;
        }
        if self.released && self.placed.is_none() {
            let still = p.on_stand.is_some() && p.velocity.norm() < PLACED_SPEED && !p.held;
            match (still, self.still_since) {
                (true, None) => self.still_since = Some(t),
                (true, Some(s)) if t - s >= 0.2 => {
                    self.placed = Some(s);
                    return Some(EventKind::Placed);
                }
                (false, _) => self.still_since = None,
                _ => {}
            }
        }
        None
    }

    /// Adds the finger force of a period while held.
    pub fn add_force(&mut self, f: f64) {
        if self.offset.is_some() && !self.released {
            self.force_sum += f;
            self.force_max = self.force_max.max(f);
            self.force_n += 1;
        }
    }

    /// The results, with the payload's final state.
    pub fn finish(&self, last: Option<&PayloadState>) -> PayloadMetrics {
        PayloadMetrics {
            present: self.present,
            held: self.lift_off.is_some() && !self.dropped,
            lift_off_s: self.lift_off,
            max_slip_mm: self.offset.map(|_| self.max_slip * 1e3),
            placement_error_mm: match (last, self.target, self.released) {
                (Some(p), Some(target), true) => Some((p.pose.p - target.position).norm() * 1e3),
                _ => None,
            },
            placed: match (last, self.target, self.released) {
                (Some(p), Some(target), true) => {
                    p.on_stand == Some(target.stand)
                        && !p.held
                        && p.velocity.norm() < PLACED_SPEED
                        && target.is_over_top(&p.pose.p, PLACED_HEIGHT)
                }
                _ => false,
            },
            placed_s: self.placed,
            max_contact_force_n: (self.force_n > 0).then_some(self.force_max),
            mean_contact_force_n: (self.force_n > 0).then(|| self.force_sum / self.force_n as f64),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use uam_model::Transform;

    fn target() -> PlaceTarget {
        PlaceTarget {
            stand: 1,
            position: Vector3::new(1.0, 0.6, 0.42),
            half_width: [0.015, 0.015],
        }
    }

    fn state(p: Vector3<f64>, on_stand: Option<usize>, held: bool) -> PayloadState {
        PayloadState {
            pose: Transform::new(Matrix3::identity(), p),
            velocity: Vector3::zeros(),
            on_stand,
            held,
        }
    }

    /// Picks at `start`, then releases and ends in `last`: whether the payload is placed.
    fn placed_after(last: PayloadState) -> bool {
        let start = Vector3::new(0.0, 0.0, 0.52);
        let tool = |p: Vector3<f64>| EndEffectorPose {
            position: p,
            rotation: Matrix3::identity(),
            euler_zyx: [0.0; 3],
        };
        let mut t = PayloadTracker::new(Some(target()));
        t.update(0.0, &Some(state(start, Some(0), false)), &tool(start));
        t.command(GripperCommand::Close);
        let up = start + Vector3::new(0.0, 0.0, 0.01);
        t.update(1.0, &Some(state(up, None, true)), &tool(up));
        t.command(GripperCommand::Open);
        t.update(2.0, &Some(last), &tool(last.pose.p));
        t.finish(Some(&last)).placed
    }

    #[test]
    fn placed_means_resting_on_the_target_stands_top_at_the_end() {
        let on_top = Vector3::new(1.006, 0.6, 0.42);
        assert!(placed_after(state(on_top, Some(1), false)));
        // on another stand, still touching a finger, or moving
        assert!(!placed_after(state(on_top, Some(0), false)));
        assert!(!placed_after(state(on_top, Some(1), true)));
        let mut moving = state(on_top, Some(1), false);
        moving.velocity.x = 0.01;
        assert!(!placed_after(moving));
        // off the stand's top: on the ground beside it, touching its side
        assert!(!placed_after(state(
            Vector3::new(0.953, 0.594, 0.02),
            Some(1),
            false
        )));
        assert!(!placed_after(state(
            Vector3::new(1.02, 0.6, 0.42),
            Some(1),
            false
        )));
    }
}
