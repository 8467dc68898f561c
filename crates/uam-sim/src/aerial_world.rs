//! Any aerial robot ([`AerialRobot`]: a generic multibody [`Model`] and a [`RotorSet`]) as a
//! Rapier (f64) multibody, with its state in the model's generalized coordinates.
//!
//! The engine's bodies are the model's: one rigid body per body of the [`Model`] from the
//! root link's on ([`BASE_BODY`]; fixed and frozen joints already welded, each body's merged
//! mass properties), the root the floating root of the multibody, one multibody joint per
//! moving joint (revolute or continuous about its axis, prismatic along it), a mimic joint
//! coupled to its coordinate's joint by its relation (`add_dof_coupling`), as
//! [`crate::robot_world`] couples the fingers. It follows the same measured facts of Rapier 0.36
//! (docs/modelling-choices.md, "Engine choices"): each body's mass properties on its one
//! compound collider (or as additional mass properties where it has no collider) with an
//! explicit principal frame; damping zeroed after every joint is inserted; each joint limit
//! switched on only while its joint is beyond it; the root's generalized linear velocity is
//! its centre of mass's, `v_com = p_dot + omega x R c0`.
//!
//! Coordinates, as the model's ([`uam_model::multibody::Coordinates`]): `q = [x, y, z, psi,
//! theta, phi, joints...]`, the root link's origin and ZYX Euler angles, then the coordinates'
//! joints; `q_dot` their time derivatives (Euler rates). The engine's own generalized velocity
//! `nu` is the root's CoM velocity (world), its angular velocity (world), then one rate per
//! moving joint, mimic joints included; [`AerialWorld::velocity_map`] is the map `nu = T q_dot`.
//!
//! Inputs ([`AerialWorld::apply_inputs`]), reset and applied again before every step (Rapier
//! keeps user forces): each rotor's thrust `f_j R a_j` at its hub `p + R r_j` and its drag
//! torque `-s_j (k_m / k_f) f_j R a_j` on the root body (the signs of [`RotorSet::wrench`]),
//! and the rotors' gyroscopic torque `-omega x R h` on it (`omega` the root's angular
//! velocity, the multibody's generalized one, which [`AerialWorld::set_state`] sets, `h` the rotors' angular momentum in the base frame,
//! [`uam_model::aerial_plant::angular_momentum`], zero where the robot data give no rotor
//! inertia);
//! each moving joint's effort `tau` as `+tau a` on the child body and `-tau a` on its parent
//! (a torque for a revolute joint; for a prismatic one a force pair at the child's centre of
//! mass, so no spurious torque).

use nalgebra::{DMatrix, Vector3};
use rapier3d_f64::prelude::*;
use uam_model::Transform;
use uam_model::aerial_plant::angular_momentum;
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::{body_to_euler_rates, euler_rates_to_body, euler_zyx, rotation_zyx, skew};
use uam_model::multibody::{BASE_BODY, JointMotion, Model};
use uam_model::rotor_set::RotorSet;

use crate::config::PhysicsConfig;
use crate::convert::{na_rot, na_vec, pose, scaled_axis, vec};
use crate::error::SimError;
use crate::rapier_plant::configure;
use crate::robot_world::{
    ENVIRONMENT_GROUP, OBJECT_GROUP, ROBOT_GROUP, align_x, limit_only_beyond, mass_properties,
    shape_of,
};

/// How an [`AerialWorld`] is built.
#[derive(Debug, Clone, PartialEq)]
pub struct AerialWorldOptions {
    /// Physics settings (step, solver iterations, contacts, the robot colliders' friction).
    pub physics: PhysicsConfig,
    /// Colliders from the URDF's collision geometry (a mesh as the convex hull of its
    /// vertices, read at load: [`AerialRobot::meshes`]; a mesh that was not read, as for a
    /// robot built from texts, or a hull without volume is refused naming its link); `false`
    /// builds the bodies without colliders, their mass properties given directly (the
    /// validation world, which needs no contacts).
    pub colliders: bool,
    /// Gravity on (the model's, along the world's -z).
    pub gravity: bool,
}

impl Default for AerialWorldOptions {
    /// The default physics, no colliders, gravity on.
    fn default() -> Self {
        Self {
            physics: PhysicsConfig::default(),
            colliders: false,
            gravity: true,
        }
    }
}

/// One engine body: a body of the model from the root link's on.
#[derive(Debug, Clone)]
pub struct AerialLink {
    /// The model's body index ([`BASE_BODY`] for the root).
    pub model_body: usize,
    /// Rapier body.
    pub body: RigidBodyHandle,
    /// Its compound collider, where it has collision geometry and colliders were asked for.
    pub collider: Option<ColliderHandle>,
    /// Engine link of the parent body (`None` for the root).
    pub parent: Option<usize>,
    /// The joint's motion, axis in the body frame (`None` for the root).
    pub motion: Option<JointMotion>,
    /// Index of this body's link in the multibody and of its joint's DoF in the engine's
    /// generalized velocity (the root's six from 0).
    pub dof: (usize, usize),
}

/// A robot of any tree and rotor layout in its own Rapier world (no environment).
pub struct AerialWorld {
    world: PhysicsWorld,
    model: Model,
    rotors: RotorSet,
    links: Vec<AerialLink>,
    multibody: MultibodyIndex,
    /// For each coordinate from 6 on, the engine link of its own joint.
    coordinate_links: Vec<usize>,
    /// The root body's centre of mass in the root link frame (m).
    root_com: Vector3<f64>,
    /// Each rotor's inertia about its spin axis (kg m^2; [`AerialRobot::rotor_inertia`]).
    rotor_inertia: f64,
    /// One effort per engine joint (`links()[1..]`), written by
    /// [`Self::apply_coordinate_inputs`] (kept so that no step allocates).
    link_efforts: Vec<f64>,
}

impl std::fmt::Debug for AerialWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AerialWorld")
            .field("robot", &self.model.name())
            .field("links", &self.links.len())
            .finish_non_exhaustive()
    }
}

/// The Rapier axis a joint moves on (revolute about the local x, prismatic along it: each
/// joint frame's x is turned onto the joint axis).
fn rapier_axis(motion: &JointMotion) -> JointAxis {
    match motion {
        JointMotion::Revolute(_) => JointAxis::AngX,
        JointMotion::Prismatic(_) => JointAxis::LinX,
    }
}

fn unit_axis(motion: &JointMotion) -> Vector3<f64> {
    match *motion {
        JointMotion::Revolute(a) | JointMotion::Prismatic(a) => a,
    }
}

impl AerialWorld {
    /// Builds the robot at `q0` (one value per coordinate of `robot.model`), at rest.
    pub fn new(
        robot: &AerialRobot,
        q0: &[f64],
        options: &AerialWorldOptions,
    ) -> Result<Self, SimError> {
        options.physics.validate()?;
        let model = &robot.model;
        if q0.len() != model.nv() {
            return Err(SimError::Build {
                detail: format!(
                    "{} initial coordinates given, robot `{}` has {}",
                    q0.len(),
                    model.name(),
                    model.nv()
                ),
            });
        }
        let mut world = PhysicsWorld::new();
        let g = if options.gravity {
            model.gravity()
        } else {
            0.0
        };
        world.gravity = Vector::new(0.0, 0.0, -g);
        configure(&mut world.integration_parameters, &options.physics);

        let bodies = model.bodies();
        // Collision shapes per model body, in the body frame.
        let mut shapes: Vec<Vec<(Pose, SharedShape)>> = vec![Vec::new(); bodies.len()];
        if options.colliders {
            for (l, frame) in model.frames().iter().enumerate() {
                for geometry in robot.collisions.get(l).into_iter().flatten() {
                    let (origin, shape) = shape_of(geometry, &frame.name, &robot.meshes)?;
                    shapes[frame.body].push((pose(&frame.placement.compose(&origin)), shape));
                }
            }
        }
        // Bodies, at the root pose of q0 with every joint at 0 (the multibody's joints start
        // there; `set_state` then moves them).
        let root_pose = Transform::new(
            rotation_zyx(q0[3], q0[4], q0[5]),
            Vector3::new(q0[0], q0[1], q0[2]),
        );
        let mut world_pose = vec![Transform::identity(); bodies.len()];
        let mut engine_of = vec![usize::MAX; bodies.len()];
        let mut links: Vec<AerialLink> = Vec::new();
        for (i, b) in bodies.iter().enumerate().skip(BASE_BODY) {
            let (parent, motion) = if i == BASE_BODY {
                world_pose[i] = root_pose;
                (None, None)
            } else {
                let p = b.parent.expect("every body after the base has a parent");
                world_pose[i] = world_pose[p].compose(&b.origin);
                (Some(engine_of[p]), Some(b.motion))
            };
            let mut rb = RigidBodyBuilder::dynamic()
                .pose(pose(&world_pose[i]))
                .can_sleep(false);
            let own = std::mem::take(&mut shapes[i]);
            if own.is_empty() {
                rb = rb.additional_mass_properties(mass_properties(&b.inertia));
            }
            let body = world.insert_body(rb);
            let collider = if own.is_empty() {
                None
            } else {
                let builder = ColliderBuilder::compound(own)
                    .friction(options.physics.friction)
                    .collision_groups(InteractionGroups::new(
                        ROBOT_GROUP,
                        OBJECT_GROUP | ENVIRONMENT_GROUP,
                        InteractionTestMode::And,
                    ))
                    .mass_properties(mass_properties(&b.inertia));
                Some(world.insert_collider(builder, Some(body)))
            };
            // Additional mass properties reach the body at the first step only: apply them now,
            // so the mass matrix is right before any step.
            world.bodies[body].recompute_mass_properties_from_colliders(&world.colliders);
            engine_of[i] = links.len();
            links.push(AerialLink {
                model_body: i,
                body,
                collider,
                parent,
                motion,
                dof: (0, 0),
            });
        }

        // Multibody joints, parents first; limits from the coordinate's, mapped through a mimic
        // joint's relation.
        for e in 1..links.len() {
            let b = &bodies[links[e].model_body];
            let motion = links[e].motion.expect("non-root links have a joint");
            let align = align_x(&unit_axis(&motion));
            let f1 = Transform::new(b.origin.r * align, b.origin.p);
            let f2 = Transform::new(align, Vector3::zeros());
            let mask = match motion {
                JointMotion::Revolute(_) => JointAxesMask::LOCKED_REVOLUTE_AXES,
                JointMotion::Prismatic(_) => JointAxesMask::LOCKED_PRISMATIC_AXES,
            };
            let mut builder = GenericJointBuilder::new(mask)
                .local_frame1(pose(&f1))
                .local_frame2(pose(&f2))
                .contacts_enabled(false);
            if let Some(lim) = model.limits()[b.coordinate] {
                let (a, c) = (
                    b.multiplier * lim.lower + b.offset,
                    b.multiplier * lim.upper + b.offset,
                );
                builder = builder.limits(rapier_axis(&motion), [a.min(c), a.max(c)]);
            }
            let parent = links[links[e].parent.expect("has a parent")].body;
            world
                .multibody_joints
                .insert(parent, links[e].body, builder.build(), true)
                .ok_or_else(|| SimError::Build {
                    detail: format!("Rapier refused joint `{}`", b.joint),
                })?;
        }
        if links.len() == 1 {
            // No moving joint (a plain multirotor, or every propeller joint frozen): a massless
            // body welded to the root makes the root a multibody root all the same (a fixed
            // multibody joint has no DoF, and a body without mass adds nothing to `M`), so the
            // state and the mass matrix are read as for any other robot.
            let anchor = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .pose(pose(&root_pose))
                    .can_sleep(false),
            );
            let weld = GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
                .contacts_enabled(false)
                .build();
            world
                .multibody_joints
                .insert(links[0].body, anchor, weld, true)
                .ok_or_else(|| SimError::Build {
                    detail: "Rapier refused the root's anchor".into(),
                })?;
        }
        let multibody = world
            .multibody_joints
            .rigid_body_link(links[0].body)
            .ok_or_else(|| SimError::Build {
                detail: "the root is not in a multibody".into(),
            })?
            .multibody;
        for l in &mut links {
            let id = world
                .multibody_joints
                .rigid_body_link(l.body)
                .expect("every robot body is in the multibody");
            let link = world.multibody_joints[id.multibody]
                .link(id.id)
                .expect("link exists");
            l.dof = (id.id, link.assembly_id());
        }
        // Each coordinate's own joint: the moving body named after it.
        let names = model.coordinates().names();
        let mut coordinate_links = Vec::with_capacity(names.len() - 6);
        for name in &names[6..] {
            let e = links
                .iter()
                .position(|l| l.motion.is_some() && &bodies[l.model_body].joint == name)
                .ok_or_else(|| SimError::Build {
                    detail: format!("coordinate `{name}` has no joint of its own"),
                })?;
            coordinate_links.push(e);
        }
        {
            let mb = world
                .multibody_joints
                .get_multibody_mut(multibody)
                .expect("robot multibody");
            mb.damping_mut().fill(0.0);
            // Mimic joints coupled to their coordinate's joint: `q2 = coeff q1 + offset`.
            for l in &links[1..] {
                let b = &bodies[l.model_body];
                let driver = &links[coordinate_links[b.coordinate - 6]];
                if driver.body == l.body {
                    continue;
                }
                let axis = |m: &Option<JointMotion>| rapier_axis(&m.expect("moving")) as usize;
                mb.add_dof_coupling(MultibodyDofCoupling {
                    link1: driver.dof.0,
                    dof1: 0,
                    axis1: axis(&driver.motion),
                    link2: l.dof.0,
                    dof2: 0,
                    axis2: axis(&l.motion),
                    coeff: b.multiplier,
                    offset: b.offset,
                });
            }
            // Take the root pose from its rigid body once.
            mb.forward_kinematics(&world.bodies, true);
        }
        let links_len = links.len();
        let mut out = Self {
            world,
            model: model.clone(),
            rotors: robot.rotors.clone(),
            links,
            multibody,
            coordinate_links,
            root_com: bodies[BASE_BODY].inertia.com,
            rotor_inertia: robot.rotor_inertia,
            link_efforts: vec![0.0; links_len - 1],
        };
        out.set_state(q0, &vec![0.0; model.nv()]);
        Ok(out)
    }

    /// The model the world was built from.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The rotors.
    pub fn rotors(&self) -> &RotorSet {
        &self.rotors
    }

    /// The engine's bodies; index 0 is the root.
    pub fn links(&self) -> &[AerialLink] {
        &self.links
    }

    /// The physics world.
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// Mutable physics world (to add an environment).
    pub fn world_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }

    /// Number of the engine's generalized velocities: 6 + one per moving joint (mimic joints
    /// included).
    pub fn engine_dofs(&self) -> usize {
        self.multibody().ndofs()
    }

    fn multibody(&self) -> &Multibody {
        &self.world.multibody_joints[self.multibody]
    }

    /// The joint value (rad or m) of engine link `e` (not the root).
    fn joint_value(&self, e: usize) -> f64 {
        let l = &self.links[e];
        let axis = rapier_axis(&l.motion.expect("a moving link")) as usize;
        self.multibody()
            .link(l.dof.0)
            .expect("link exists")
            .joint()
            .coords()[axis]
    }

    /// For each coordinate from 6 on, the engine link (index into [`Self::links`]) of its own
    /// joint; the other moving links are mimic joints.
    pub fn coordinate_links(&self) -> &[usize] {
        &self.coordinate_links
    }

    /// The state `(q, q_dot)` in the model's coordinates; `psi` in `(-pi, pi]`.
    pub fn state(&self) -> (Vec<f64>, Vec<f64>) {
        let nv = self.model.nv();
        let (mut q, mut qd) = (vec![0.0; nv], vec![0.0; nv]);
        self.state_into(&mut q, &mut qd);
        (q, qd)
    }

    /// [`Self::state`] written into `q` and `q_dot` (one value per coordinate each), without
    /// allocating.
    ///
    /// # Panics
    /// If `q` or `q_dot` has not one value per coordinate.
    pub fn state_into(&self, q: &mut [f64], qd: &mut [f64]) {
        let nv = self.model.nv();
        assert!(q.len() == nv && qd.len() == nv, "one value per coordinate");
        let root = self.world.bodies[self.links[0].body].position();
        let r = na_rot(root.rotation);
        let e = euler_zyx(&r);
        let v = self.multibody().generalized_velocity();
        let omega_w = Vector3::new(v[3], v[4], v[5]);
        let p_dot = Vector3::new(v[0], v[1], v[2]) - omega_w.cross(&(r * self.root_com));
        let rates = body_to_euler_rates(e[1], e[2], &(r.transpose() * omega_w));
        let p = na_vec(root.translation);
        for i in 0..3 {
            q[i] = p[i];
            q[3 + i] = e[i];
            qd[i] = p_dot[i];
            qd[3 + i] = rates[i];
        }
        for (c, &l) in self.coordinate_links.iter().enumerate() {
            q[6 + c] = self.joint_value(l);
            qd[6 + c] = v[self.links[l].dof.1];
        }
    }

    /// Sets the state (`q`, `q_dot` in the model's coordinates; every mimic joint at and
    /// moving with its relation) and updates the bodies' poses.
    ///
    /// # Panics
    /// If `q` or `q_dot` has not one value per coordinate.
    pub fn set_state(&mut self, q: &[f64], qd: &[f64]) {
        let nv = self.model.nv();
        assert!(q.len() == nv && qd.len() == nv, "one value per coordinate");
        let bodies = self.model.bodies();
        let targets: Vec<(usize, f64)> = (1..self.links.len())
            .map(|e| {
                let b = &bodies[self.links[e].model_body];
                let value = b.multiplier * q[b.coordinate] + b.offset;
                (self.links[e].dof.1, value - self.joint_value(e))
            })
            .collect();
        let r_target = rotation_zyx(q[3], q[4], q[5]);
        let root_pose = *self.world.bodies[self.links[0].body].position();
        let mb = self
            .world
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .expect("robot multibody");
        let mut disp = vec![0.0; mb.ndofs()];
        let dp = Vector3::new(q[0], q[1], q[2]) - na_vec(root_pose.translation);
        let dr = scaled_axis(&(r_target * na_rot(root_pose.rotation).transpose()));
        disp[..3].copy_from_slice(dp.as_slice());
        disp[3..6].copy_from_slice(dr.as_slice());
        for (dof, d) in &targets {
            disp[*dof] = *d;
        }
        mb.apply_displacements(&disp);
        let omega_w =
            r_target * euler_rates_to_body(q[4], q[5]) * Vector3::new(qd[3], qd[4], qd[5]);
        let v_com = Vector3::new(qd[0], qd[1], qd[2]) + omega_w.cross(&(r_target * self.root_com));
        let mut v = mb.generalized_velocity_mut();
        for i in 0..3 {
            v[i] = v_com[i];
            v[3 + i] = omega_w[i];
        }
        for l in &self.links[1..] {
            let b = &bodies[l.model_body];
            v[l.dof.1] = b.multiplier * qd[b.coordinate];
        }
        mb.forward_kinematics(&self.world.bodies, false);
        mb.update_rigid_bodies(&mut self.world.bodies, true);
    }

    /// `T` (engine DoFs x coordinates) at `q`: `nu = T q_dot`, `nu` the engine's generalized
    /// velocity (root CoM velocity and angular velocity, world; each moving joint's rate):
    /// `[[I, -[R c0]x R W, 0], [0, R W, 0], [0, 0, P]]`, `W` the Euler-rate map, `P` one row per
    /// moving joint with its multiplier in its coordinate's column.
    pub fn velocity_map(&self, q: &[f64]) -> DMatrix<f64> {
        let (ne, nv) = (self.engine_dofs(), self.model.nv());
        let mut t = DMatrix::zeros(ne, nv);
        let r = rotation_zyx(q[3], q[4], q[5]);
        let rw = r * euler_rates_to_body(q[4], q[5]);
        let top = -skew(&(r * self.root_com)) * rw;
        for i in 0..3 {
            t[(i, i)] = 1.0;
            for j in 0..3 {
                t[(i, 3 + j)] = top[(i, j)];
                t[(3 + i, 3 + j)] = rw[(i, j)];
            }
        }
        let bodies = self.model.bodies();
        for l in &self.links[1..] {
            let b = &bodies[l.model_body];
            t[(l.dof.1, b.coordinate)] += b.multiplier;
        }
        t
    }

    /// Resets every user force and applies the inputs of one step (see the module docs):
    /// `thrusts` one per rotor (N), `efforts` one per moving joint in the engine's link order
    /// (`links()[1..]`; N m or N).
    ///
    /// # Panics
    /// If the lengths do not match the rotors and the moving joints.
    pub fn apply_inputs(&mut self, thrusts: &[f64], efforts: &[f64]) {
        assert_eq!(thrusts.len(), self.rotors.len(), "one thrust per rotor");
        assert_eq!(efforts.len(), self.links.len() - 1, "one effort per joint");
        for l in &self.links {
            let rb = &mut self.world.bodies[l.body];
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        let base = self.links[0].body;
        let (r, p) = {
            let pose = self.world.bodies[base].position();
            (na_rot(pose.rotation), na_vec(pose.translation))
        };
        for (spec, &f) in self.rotors.rotors().iter().zip(thrusts) {
            let a = r * spec.axis;
            let drag = -f64::from(spec.spin) * (spec.k_m / spec.k_f) * f;
            let rb = &mut self.world.bodies[base];
            rb.add_force_at_point(vec(&(a * f)), vec(&(p + r * spec.position)), false);
            rb.add_torque(vec(&(a * drag)), false);
        }
        // The rotors' gyroscopic torque, -omega x h (world frame; `uam_model::aerial_plant`).
        let h = r * angular_momentum(&self.rotors, self.rotor_inertia, thrusts);
        let omega = {
            let v = self.multibody().generalized_velocity();
            Vector3::new(v[3], v[4], v[5])
        };
        self.world.bodies[base].add_torque(vec(&(-omega.cross(&h))), false);
        for (l, &tau) in self.links[1..].iter().zip(efforts) {
            let motion = l.motion.expect("moving");
            let parent = self.links[l.parent.expect("has a parent")].body;
            let child = &self.world.bodies[l.body];
            let a = na_vec(child.position().rotation * vec(&unit_axis(&motion))) * tau;
            match motion {
                JointMotion::Revolute(_) => {
                    self.world.bodies[l.body].add_torque(vec(&a), false);
                    self.world.bodies[parent].add_torque(vec(&(-a)), false);
                }
                JointMotion::Prismatic(_) => {
                    let point = child.center_of_mass();
                    self.world.bodies[l.body].add_force_at_point(vec(&a), point, false);
                    self.world.bodies[parent].add_force_at_point(vec(&(-a)), point, false);
                }
            }
        }
    }

    /// [`Self::apply_inputs`] with `efforts` one per joint coordinate (nv - 6, in the
    /// coordinates' order; N m or N): each on its coordinate's own engine joint
    /// ([`Self::coordinate_links`]), none on a mimic joint.
    ///
    /// # Panics
    /// If the lengths do not match the rotors and the joint coordinates.
    pub fn apply_coordinate_inputs(&mut self, thrusts: &[f64], efforts: &[f64]) {
        assert_eq!(
            efforts.len(),
            self.coordinate_links.len(),
            "one effort per joint coordinate"
        );
        let mut link_efforts = std::mem::take(&mut self.link_efforts);
        link_efforts.fill(0.0);
        for (&link, &effort) in self.coordinate_links.iter().zip(efforts) {
            link_efforts[link - 1] = effort;
        }
        self.apply_inputs(thrusts, &link_efforts);
        self.link_efforts = link_efforts;
    }

    /// Adds `force` (N, world frame) at the base origin to the forces of the next step (after
    /// [`Self::apply_inputs`], which resets them): the wind's.
    pub fn add_base_force(&mut self, force: &Vector3<f64>) {
        let base = self.links[0].body;
        let p = na_vec(self.world.bodies[base].position().translation);
        self.world.bodies[base].add_force_at_point(vec(force), vec(&p), false);
    }

    /// One physics step (the joint limits switched on only where a joint is beyond one).
    pub fn step(&mut self) {
        let links = &self.links;
        let mb = self
            .world
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .expect("robot multibody");
        for l in &links[1..] {
            let axis = rapier_axis(&l.motion.expect("moving"));
            limit_only_beyond(&mut mb.link_mut(l.dof.0).expect("link exists").joint, axis);
        }
        self.world.step();
    }

    /// The engine's generalized mass matrix at the current state (`M + armature`, rebuilt
    /// from Rapier's LU as `P^-1 L U`), in the engine's coordinates `nu`.
    pub fn mass_matrix(&mut self) -> DMatrix<f64> {
        let mb = self
            .world
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .expect("robot multibody");
        mb.dof_inverse_inertia(&self.world.bodies);
        let lu = mb.inv_augmented_mass();
        let mut m = lu.l() * lu.u();
        lu.p().inv_permute_rows(&mut m);
        m
    }

    /// The free generalized accelerations of the last step (before contact, joint-limit and
    /// mimic-coupling impulses), in the engine's coordinates `nu`.
    pub fn free_acceleration(&self) -> Vec<f64> {
        self.multibody()
            .generalized_acceleration()
            .iter()
            .copied()
            .collect()
    }
}
