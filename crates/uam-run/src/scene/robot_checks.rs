//! The checks of a scene against its robot: the start within the joint limits and above the
//! ground, the payload between the fingers and liftable, the gripper within its servo; and the
//! waypoints' and the tool path's joint-space reference (inverse kinematics within the joint
//! limits).

use uam_control::TaskPath;
use uam_control::trajectory::{JointTrajectory, TaskTrajectory};
use uam_model::kinematics::{finger_gap, forward_kinematics};
use uam_model::robot::{JOINT_1, JOINT_2, SharedRobot};
use uam_model::{RobotModel, Vector8};

use super::{FieldError, Scene, THRUST_MARGIN};

impl Scene {
    /// The joint-space reference of the waypoints (IK of each within the joint limits), then of
    /// the tool path if any (reachable all along, see `JointTrajectory::with_path`), with a
    /// contact task's window in the surface's plane ([`Scene::check_force_plane`]); the
    /// error names the waypoint or the path's segment. The robot is shared if given as an
    /// `Arc` (a run's build), copied once if given as a reference.
    pub fn trajectory(&self, robot: impl SharedRobot) -> Result<JointTrajectory, FieldError> {
        let task = TaskTrajectory::new(self.waypoints.clone())?;
        let joint = JointTrajectory::new(robot, task)?;
        let path = match &self.path {
            None => None,
            Some(p) => Some(TaskPath::new(&p.segment)?),
        };
        self.check_force_plane(
            path.as_ref(),
            &mut crate::pre_run::watcher("the force window's plane check"),
        )?;
        match path {
            None => Ok(joint),
            Some(path) => Ok(joint.with_path_within(
                path,
                self.path_horizon(),
                &mut crate::pre_run::watcher("the tool path's reachability check"),
            )?),
        }
    }

    /// How much of the tool path (s from its start, after the last waypoint) a run of the
    /// scene's duration flies: what the path's reachability check samples.
    pub fn path_horizon(&self) -> f64 {
        let start = self.waypoints.last().map_or(0.0, |w| w.time);
        (self.duration - start).max(0.0)
    }

    /// The starting coordinates: `initial.q`, else the IK of the first waypoint.
    pub fn start(&self, robot: &RobotModel) -> Result<Vector8, FieldError> {
        match self.initial.q {
            Some(q) => Ok(Vector8::from_column_slice(&q)),
            None => Ok(self.reference_at_start(robot)?),
        }
    }

    /// The reference coordinates at t = 0.
    fn reference_at_start(&self, robot: &RobotModel) -> Result<Vector8, FieldError> {
        let sample = self.trajectory(robot)?.sample(0.0).map_err(|e| {
            FieldError::new("waypoints[0]", format!("the reference at t = 0 fails: {e}"))
        })?;
        Ok(sample.reference.q)
    }

    /// Checks that need the robot, with `q0` the starting coordinates ([`Scene::start`]):
    /// the start within the joint limits, above the ground and `limits.min_altitude`, near its
    /// reference; the payload between the fingers' closed and widest gap and liftable with
    /// [`THRUST_MARGIN`]; the gripper settings within the servo's and finger joints' limits;
    /// with `actuators = "dynamic"`, the robot data's `[rotors.dynamics]` and `[servos]`.
    /// The error names the field like [`Scene::validate`]'s.
    pub fn check_against_robot(&self, robot: &RobotModel, q0: &Vector8) -> Result<(), FieldError> {
        let err = |f: &str, m: String| Err(FieldError::new(f, m));
        // Where the start comes from, for messages.
        let given = self.initial.q.is_some();
        let from = if given { "initial.q" } else { "waypoints[0]" };
        let from_q = |i: usize| {
            if given {
                format!("initial.q[{i}]")
            } else {
                from.to_string()
            }
        };
        let reference = self.reference_at_start(robot)?;
        let names = [JOINT_1, JOINT_2];
        for (k, limit) in robot.arm_limits().iter().enumerate() {
            let v = q0[6 + k];
            if !limit.contains(v, 0.0) {
                return err(
                    &from_q(6 + k),
                    format!(
                        "{} = {v} rad is outside its URDF limits [{}, {}] rad",
                        names[k], limit.lower, limit.upper
                    ),
                );
            }
        }
        let z = q0[2];
        if z <= 0.0 {
            return err(
                &from_q(2),
                format!("the body starts at z = {z} m, not above the ground (z > 0)"),
            );
        }
        let tool = forward_kinematics(robot, q0).position;
        if tool.z <= 0.0 {
            return err(
                from,
                format!(
                    "the tool point starts at z = {:.4} m, not above the ground (z > 0)",
                    tool.z
                ),
            );
        }
        if self.limits.min_altitude >= z {
            return err(
                "limits.min_altitude",
                format!(
                    "{} m must be below the starting body altitude {z:.4} m ({})",
                    self.limits.min_altitude,
                    from_q(2)
                ),
            );
        }
        let e = (q0.fixed_rows::<3>(0) - reference.fixed_rows::<3>(0)).norm();
        if e >= self.limits.max_position_error {
            return err(
                "limits.max_position_error",
                format!(
                    "{} m must exceed the start's {e:.3} m distance from its reference ({from})",
                    self.limits.max_position_error
                ),
            );
        }
        if self.actuators.is_dynamic() {
            // The delay's range was checked with the scene; what is left is the robot's data.
            let delay = usize::try_from(self.command_delay).unwrap_or(usize::MAX);
            uam_sim::ActuatorModel::of_robot(robot, delay)?;
        }
        let (lower, upper) = robot.gripper_range();
        let payload_mass = self.payload.as_ref().map_or(0.0, |p| p.mass);
        let weight = (robot.total_mass() + payload_mass) * robot.gravity;
        let thrust: f64 = robot.input_limits()[..4].iter().map(|l| l.1).sum();
        if weight > THRUST_MARGIN * thrust {
            let (field, what) = match &self.payload {
                Some(p) => (
                    "payload.mass",
                    format!("{} kg with the {:.3} kg robot", p.mass, robot.total_mass()),
                ),
                None => ("", format!("the {:.3} kg robot", robot.total_mass())),
            };
            return err(
                field,
                format!(
                    "{what} weighs {weight:.2} N, more than {:.0} % of the rotors' {thrust:.2} N maximum thrust ({:.2} N): it cannot be lifted with a margin",
                    THRUST_MARGIN * 100.0,
                    THRUST_MARGIN * thrust
                ),
            );
        }
        if let Some(p) = &self.payload {
            if let Some(widest) = finger_gap(robot, upper)
                && p.size >= widest
            {
                return err(
                    "payload.size",
                    format!(
                        "a {} m cube does not fit the gripper: the fingers open to at most {widest:.4} m (finger joint limit {upper})",
                        p.size
                    ),
                );
            }
            if let Some(closed) = finger_gap(robot, lower)
                && p.size <= closed
            {
                return err(
                    "payload.size",
                    format!(
                        "a {} m cube slips through the gripper: the fingers close to {closed:.4} m (finger joint limit {lower})",
                        p.size
                    ),
                );
            }
        }
        Ok(self.gripper.validate(robot)?)
    }
}
