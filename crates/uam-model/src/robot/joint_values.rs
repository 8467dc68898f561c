//! Which value each URDF joint takes: the arm joints theirs from the coordinates, the finger
//! joints theirs from the gripper opening (the driving finger's value) through their mimic
//! relation to the driving finger, every other joint zero. The kinematics, the engine's joint
//! set-up and its finger coupling all read it from here.

use super::{JointKind, RobotModel};
use crate::math::Vector8;

impl RobotModel {
    /// The relation `value = multiplier * driver + offset` of finger joint `k` to the driving
    /// finger (`gripper.joints[0]`): its URDF `<mimic>` where that names the driving finger,
    /// else `(1, 0)` (it moves with the driving finger).
    pub fn finger_relation(&self, k: usize) -> (f64, f64) {
        let driver = self.gripper.joints[0];
        match self.joints[k].mimic {
            Some(m) if m.joint == driver && k != driver => (m.multiplier, m.offset),
            _ => (1.0, 0.0),
        }
    }

    /// The value (rad or m) of joint `k` at coordinates `q` with the driving finger joint at
    /// `gripper`: `q[6]`, `q[7]` for the arm joints, [`Self::finger_relation`] applied to
    /// `gripper` for a finger joint, zero for any other.
    pub fn joint_value(&self, k: usize, q: &Vector8, gripper: f64) -> f64 {
        if k == self.arm[0].joint {
            q[6]
        } else if k == self.arm[1].joint {
            q[7]
        } else if self.joints[k].kind == JointKind::Fixed || !self.gripper.joints.contains(&k) {
            0.0
        } else {
            let (multiplier, offset) = self.finger_relation(k);
            multiplier * gripper + offset
        }
    }
}
