//! The Rapier plant: the robot, the environment and the payload in one f64 world, stepped at
//! the physics rate with the inputs of the control period.
//!
//! Every physics step, forces are reset (Rapier keeps user forces) and applied again:
//! - each rotor's thrust `F_j z_b` at its hub `p + R r_j`;
//! - the rotors' drag torque `sum -s_j gamma_j F_j` about `z_b` and their gyroscopic torque;
//! - each joint torque as `+tau a` on the child body and `-tau a` on its parent (exact: forces
//!   on multibody links are projected through the link Jacobians);
//! - the gripper servo's force as equal and opposite forces on each finger and on link 2 at the
//!   finger's centre of mass (no spurious torque);
//! - the wind force at the body origin.
//!
//! Gravity is Rapier's. The accelerometer sees the mean acceleration of the period
//! (`(v_end - v_start) / dt`), which includes contact and constraint forces.

use std::sync::Arc;

use nalgebra::{Vector3, Vector4};
use rapier3d_f64::prelude::*;
use uam_model::RobotModel;
use uam_model::math::{Vector6, Vector8, wrap_angle};
use uam_model::sensors::TrueState;

use crate::config::{GripperConfig, PayloadConfig, PhysicsConfig, StandConfig};
use crate::convert::{na_rot, na_vec, transform, vec};
use crate::environment::{Environment, build_environment};
use crate::error::SimError;
use crate::plant::{GripperCommand, PayloadState, Plant, PlantInput, PlantState};
use crate::robot_world::{
    FingerMode, RobotBodies, build_robot, get_state, gripper_state, joint_axis_world,
    update_joint_limits,
};

/// The engine's integration parameters from the `[physics]` settings (every Rapier world of a
/// robot: [`RapierPlant`] and [`crate::aerial_world::AerialWorld`]).
pub(crate) fn configure(p: &mut IntegrationParameters, physics: &PhysicsConfig) {
    p.dt = physics.dt;
    p.num_solver_iterations = physics.substeps;
    // Recycled contacts keep their anchors while the pair drifts up to 5 cm (the default
    // threshold), which gave a finger passing 1 cm beside the payload a spurious 1-3 N
    // contact force: every contact is recomputed each step instead.
    p.contact_recycling = false;
    // Speculative contacts reach 2 cm by default; at 1 ms steps nothing moves more than a
    // few millimetres, and each extra contact near a multibody link costs a solve with its
    // mass matrix.
    p.normalized_prediction_distance = 0.003;
    // Continuous collision detection is for bodies that cross a collider's thickness in one
    // step; here nothing moves more than a few millimetres per 1 ms step (the scenes fly
    // below 2 m/s) against colliders at least 5 mm thick. With the default single CCD pass
    // Rapier still sweeps every body each step; 0 passes switches it off.
    p.max_ccd_substeps = 0;
    // The contacts' stiffness and damping (docs/scenes.md, "Contacts"); the damping ratio's
    // default is Rapier's own, for both.
    p.contact_softness =
        SpringCoefficients::new(physics.contact_frequency, physics.contact_damping_ratio);
    p.static_contact_softness = SpringCoefficients::new(
        2.0 * physics.contact_frequency,
        physics.contact_damping_ratio,
    );
}

/// The robot in a Rapier world.
pub struct RapierPlant {
    world: PhysicsWorld,
    robot: Arc<RobotModel>,
    bodies: RobotBodies,
    env: Environment,
    physics: PhysicsConfig,
    gripper_config: GripperConfig,
    command: GripperCommand,
    scale: f64,
    time: f64,
    q: Vector8,
    qd: Vector8,
    gripper: f64,
    gripper_rate: f64,
    acceleration: Vector3<f64>,
    /// Inputs applied over the last period (clamped, scaled).
    applied: Vector6,
    contact_force: f64,
    tool_force: Vector3<f64>,
    tool_moment: Vector3<f64>,
}

/// Everything needed to build a [`RapierPlant`].
#[derive(Debug, Clone)]
pub struct RapierSetup<'a> {
    /// The robot (shared with the plant).
    pub robot: &'a Arc<RobotModel>,
    /// Initial coordinates (at rest).
    pub q0: Vector8,
    /// Physics settings.
    pub physics: PhysicsConfig,
    /// Stands.
    pub stands: &'a [StandConfig],
    /// Payload.
    pub payload: Option<&'a PayloadConfig>,
    /// Gripper servo.
    pub gripper: GripperConfig,
    /// Initial gripper command (the fingers start at the matching position).
    pub gripper_command: GripperCommand,
    /// Free or locked fingers.
    pub fingers: FingerMode,
    /// Gravity on (for validation tests it can be switched off).
    pub gravity: bool,
}

impl RapierPlant {
    /// Builds the world.
    pub fn new(s: RapierSetup<'_>) -> Result<Self, SimError> {
        s.physics.validate()?;
        s.gripper.validate(s.robot)?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, if s.gravity { -s.robot.gravity } else { 0.0 });
        configure(&mut world.integration_parameters, &s.physics);
        let opening = match s.gripper_command {
            GripperCommand::Open => s.gripper.open,
            GripperCommand::Close => 0.0,
        };
        let bodies = build_robot(
            &mut world,
            s.robot,
            &s.q0,
            opening,
            s.physics.friction,
            s.fingers,
        )?;
        let env = build_environment(&mut world, s.stands, s.payload, s.physics.friction);
        let mut plant = Self {
            world,
            robot: Arc::clone(s.robot),
            bodies,
            env,
            physics: s.physics,
            gripper_config: s.gripper,
            command: s.gripper_command,
            scale: 1.0,
            time: 0.0,
            q: s.q0,
            qd: Vector8::zeros(),
            gripper: opening,
            gripper_rate: 0.0,
            acceleration: Vector3::zeros(),
            applied: Vector6::zeros(),
            contact_force: 0.0,
            tool_force: Vector3::zeros(),
            tool_moment: Vector3::zeros(),
        };
        plant.read_state();
        plant.q[3] = s.q0[3];
        Ok(plant)
    }

    /// The physics world (for validation and inspection).
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// Mutable physics world (for validation).
    pub fn world_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }

    /// The robot's bodies in the world.
    pub fn bodies(&self) -> &RobotBodies {
        &self.bodies
    }

    /// Mutable bodies and world together (for setting states).
    pub fn parts_mut(&mut self) -> (&mut PhysicsWorld, &RobotModel, &mut RobotBodies) {
        (&mut self.world, &self.robot, &mut self.bodies)
    }

    /// Re-reads the state after an external change (validation).
    pub fn refresh(&mut self) {
        self.read_state();
    }

    /// The engine's generalized mass matrix at the current state (`M + armature`, rebuilt from
    /// Rapier's LU as `P^-1 L U`), in Rapier's coordinates: root linear velocity (world), root
    /// angular velocity (world), joint rates.
    pub fn engine_mass_matrix(&mut self) -> nalgebra::DMatrix<f64> {
        let mb = self
            .world
            .multibody_joints
            .get_multibody_mut(self.bodies.multibody)
            .expect("robot multibody");
        mb.dof_inverse_inertia(&self.world.bodies);
        let lu = mb.inv_augmented_mass();
        let mut m = lu.l() * lu.u();
        lu.p().inv_permute_rows(&mut m);
        m
    }

    /// The free generalized accelerations Rapier computed in its last step (before contact and
    /// joint-limit impulses), in Rapier's coordinates.
    pub fn engine_acceleration(&self) -> Vec<f64> {
        self.world
            .multibody_joints
            .get_multibody(self.bodies.multibody)
            .expect("robot multibody")
            .generalized_acceleration()
            .iter()
            .copied()
            .collect()
    }

    /// Current coordinates (psi continuous over time).
    pub fn q(&self) -> &Vector8 {
        &self.q
    }

    /// Current velocities.
    pub fn qd(&self) -> &Vector8 {
        &self.qd
    }

    fn read_state(&mut self) {
        let (q, qd, g, gd) = get_state(&self.world, &self.bodies);
        let psi_prev = self.q[3];
        self.q = q;
        self.q[3] = psi_prev + wrap_angle(q[3] - psi_prev);
        self.qd = qd;
        self.gripper = g;
        self.gripper_rate = gd;
    }

    /// Applies every force of one physics step (see the module docs).
    fn apply_forces(&mut self, input: &PlantInput) {
        for l in &self.bodies.links {
            let rb = &mut self.world.bodies[l.body];
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        let u = self.robot.clamp_inputs(&input.u) * self.scale;
        self.applied = u;
        let rotors = &self.robot.rotors;
        let base_handle = self.bodies.links[0].body;
        let (r, p) = {
            let rb = &self.world.bodies[base_handle];
            (
                na_rot(rb.position().rotation),
                na_vec(rb.position().translation),
            )
        };
        // The generalized velocity is authoritative (link velocities are refreshed only inside
        // Rapier's step): the root's angular velocity, world frame, is entries 3..6.
        let omega_w = {
            let v = self.world.multibody_joints[self.bodies.multibody].generalized_velocity();
            Vector3::new(v[3], v[4], v[5])
        };
        let z_b = r.column(2).into_owned();
        let thrusts = Vector4::new(u[0], u[1], u[2], u[3]);
        let wrench = rotors.wrench(&thrusts);
        // The gyroscopic torque follows the rotor speeds of the thrusts actually produced.
        let gyro = r * rotors.gyroscopic_torque(&(r.transpose() * omega_w), &thrusts);
        {
            let base = &mut self.world.bodies[base_handle];
            for (j, rotor) in rotors.rotors.iter().enumerate() {
                base.add_force_at_point(
                    vec(&(z_b * thrusts[j])),
                    vec(&(p + r * rotor.position)),
                    false,
                );
            }
            base.add_torque(vec(&(z_b * wrench[3] + gyro)), false);
            base.add_force_at_point(vec(&input.wind), vec(&p), false);
        }
        for (link, tau) in [(self.bodies.link1, u[4]), (self.bodies.link2, u[5])] {
            let l = &self.bodies.links[link];
            let a = joint_axis_world(&self.world, l) * tau;
            let parent = self.bodies.links[l.parent.expect("arm links have parents")].body;
            self.world.bodies[l.body].add_torque(vec(&a), false);
            self.world.bodies[parent].add_torque(vec(&(-a)), false);
        }
        if !self.bodies.fingers.is_empty() {
            let g = &self.gripper_config;
            let lower = self.robot.joints[self.robot.gripper.joints[0]]
                .limit
                .map_or(0.0, |l| l.lower);
            let target = match self.command {
                GripperCommand::Open => g.open,
                GripperCommand::Close => lower,
            };
            let force = (g.stiffness * (target - self.gripper) - g.damping * self.gripper_rate)
                .clamp(-g.grip_force, g.grip_force);
            for &f in &self.bodies.fingers {
                let l = &self.bodies.links[f];
                let a = joint_axis_world(&self.world, l) * force;
                let point = self.world.bodies[l.body].center_of_mass();
                let parent = self.bodies.links[l.parent.expect("fingers have parents")].body;
                self.world.bodies[l.body].add_force_at_point(vec(&a), point, false);
                self.world.bodies[parent].add_force_at_point(vec(&(-a)), point, false);
            }
        }
    }

    /// Normal force (N) between the payload and the fingers in the last physics step.
    fn finger_force(&self) -> f64 {
        let Some(pl) = &self.env.payload else {
            return 0.0;
        };
        self.bodies
            .fingers
            .iter()
            .filter_map(|&f| self.bodies.links[f].collider)
            .filter_map(|c| self.world.narrow_phase.contact_pair(c, pl.collider))
            .map(|pair| pair.total_impulse_magnitude())
            .sum::<f64>()
            / self.physics.dt
    }

    /// The contact force of the stands and the ground on the tool (the fingers and link 2;
    /// N, world) in the last physics step, and its moment about the world's origin (N m): each
    /// pair's normal impulse vector over the step, signed for the tool's side of the pair (the
    /// manifold normal points from the pair's first collider to its second), plus the friction
    /// impulses of its contact points.
    ///
    /// Rapier keeps, per contact point, the normal impulse `impulse` and the friction impulse
    /// `tangent_impulse` on the pair's first collider, the latter in the basis
    /// `t1 = d.orthonormal_vector()`, `t2 = d x t1` of the force direction `d = -normal`
    /// (`contact_constraint::compute_tangent_contact_directions`, deterministic, rebuilt
    /// here with the same function). The normal part is summed as first built (pair by pair,
    /// through `total_impulse`), so a frictionless contact's force keeps its bits; the
    /// moment sums `p x f` over the points, `p` the point on the tool's collider after the
    /// step.
    fn tool_wrench(&self) -> (Vector3<f64>, Vector3<f64>) {
        use rapier3d_f64::utils::OrthonormalBasis;
        let mut total = Vector3::zeros();
        let mut friction = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for tool in self
            .bodies
            .fingers
            .iter()
            .chain([&self.bodies.link2])
            .filter_map(|&l| self.bodies.links[l].collider)
        {
            for s in self.env.stands.iter().copied().chain([self.env.ground]) {
                let Some(pair) = self.world.narrow_phase.contact_pair(tool, s) else {
                    continue;
                };
                let first = pair.collider1 == tool;
                let side = if first { 1.0 } else { -1.0 };
                let on_first = -na_vec(pair.total_impulse());
                total += on_first * side;
                let pose = *self.world.colliders[tool].position();
                for m in pair.solver_manifolds() {
                    let d = -m.data.normal;
                    let t1 = d.orthonormal_vector();
                    let t2 = d.cross(t1);
                    for pt in &m.points {
                        let [a, b] = [pt.data.tangent_impulse.x, pt.data.tangent_impulse.y];
                        let f = na_vec(d * pt.data.impulse + t1 * a + t2 * b) * side;
                        let local = if first { pt.local_p1 } else { pt.local_p2 };
                        moment += na_vec(pose.transform_point(local)).cross(&f);
                        if a != 0.0 || b != 0.0 {
                            friction += na_vec(t1 * a + t2 * b) * side;
                        }
                    }
                }
            }
        }
        // Only a contact with friction adds it: `x + 0.0` would turn a `-0.0` into `0.0`, and a
        // frictionless contact's force keeps its bits.
        if friction != Vector3::zeros() {
            total += friction;
        }
        (total / self.physics.dt, moment / self.physics.dt)
    }

    /// Whether two colliders pushed on each other in the last step. Rapier's "active" contacts
    /// include speculative ones up to the prediction distance (2 cm by default), so contact is
    /// decided by a non-zero normal impulse.
    fn touching(&self, a: ColliderHandle, b: ColliderHandle) -> bool {
        self.world
            .narrow_phase
            .contact_pair(a, b)
            .is_some_and(|p| p.total_impulse_magnitude() > 1e-9)
    }
}

impl RapierPlant {
    /// The true state now.
    pub fn truth(&self) -> TrueState {
        TrueState {
            time: self.time,
            q: self.q,
            qd: self.qd,
            acceleration: self.acceleration,
        }
    }

    /// Opening of the driving finger (m).
    pub fn gripper(&self) -> f64 {
        self.gripper
    }

    fn payload(&self) -> Option<PayloadState> {
        let pl = self.env.payload?;
        let rb = &self.world.bodies[pl.body];
        let held = self
            .bodies
            .fingers
            .iter()
            .filter_map(|&f| self.bodies.links[f].collider)
            .any(|c| self.touching(c, pl.collider));
        Some(PayloadState {
            pose: transform(rb.position()),
            velocity: na_vec(rb.linvel()),
            on_stand: self
                .env
                .stands
                .iter()
                .position(|&s| self.touching(s, pl.collider)),
            held,
        })
    }
}

impl Plant for RapierPlant {
    fn state(&self) -> PlantState {
        PlantState {
            truth: self.truth(),
            gripper: self.gripper,
            payload: self.payload(),
            contact_force: Some(self.contact_force),
            tool_force: Some(self.tool_force),
            tool_moment: Some(self.tool_moment),
            applied: self.applied,
            rotor_speeds: None,
        }
    }

    fn set_actuator_scale(&mut self, scale: f64) {
        self.scale = scale;
    }

    fn command_gripper(&mut self, command: GripperCommand) {
        self.command = command;
    }

    fn step(&mut self, input: &PlantInput, dt: f64) -> Result<PlantState, SimError> {
        let n = (dt / self.physics.dt).round().max(1.0) as usize;
        let v0 = Vector3::new(self.qd[0], self.qd[1], self.qd[2]);
        for _ in 0..n {
            self.apply_forces(input);
            update_joint_limits(&mut self.world, &self.bodies);
            self.world.step();
            (self.gripper, self.gripper_rate) = gripper_state(&self.world, &self.bodies);
        }
        let time = self.time + n as f64 * self.physics.dt;
        self.read_state();
        self.contact_force = self.finger_force();
        (self.tool_force, self.tool_moment) = self.tool_wrench();
        if self.q.iter().chain(self.qd.iter()).any(|x| !x.is_finite()) {
            return Err(SimError::Diverged {
                time,
                reason: "non-finite state in the physics engine".into(),
            });
        }
        self.acceleration =
            (Vector3::new(self.qd[0], self.qd[1], self.qd[2]) - v0) / (time - self.time);
        self.time = time;
        Ok(self.state())
    }
}
