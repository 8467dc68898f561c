//! The URDF as a Rapier multibody: one rigid body per URDF link that has mass or collision
//! geometry, one multibody joint per URDF joint, the quadrotor (`base_link`) as the floating
//! root, and the robot state in the paper's coordinates.
//!
//! Facts about Rapier 0.36 this follows (measured, see docs/modelling-choices.md):
//! - each body's mass properties sit on its **one** collider (a compound of its collision
//!   shapes) with an explicit principal frame, so Rapier never sums mass properties (its eigen
//!   solver's absolute threshold gets principal axes wrong for small links);
//! - multibody damping is zeroed after all joints are inserted (Rapier defaults to 0.1 on every
//!   angular DoF, the root's included);
//! - the finger joints are coupled by their URDF `<mimic>` relation (`add_dof_coupling`);
//! - fixed-joint children are merged into their parent's body (link 0 into the quadrotor's):
//!   the bodies are exactly the model's three (plus the fingers when they are free);
//! - the root's generalized linear velocity is the velocity of the root body's **centre of
//!   mass** (measured: with the CoM 0.44 mm below the frame origin, mapping it as the origin's
//!   velocity left a 4e-4 relative error in M; as the CoM's, 3e-16). The state conversion
//!   below maps it to the frame origin's velocity `p_dot = v_com - omega x R c0`.

use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Vector3};
use rapier3d_f64::prelude::*;
use uam_model::kinematics::link_poses;
use uam_model::math::{Vector8, body_to_euler_rates, euler_rates_to_body, euler_zyx, rotation_zyx};
use uam_model::robot::{Geometry, JointKind, MergedBodies, MeshSet, RigidBody as ModelBody, Shape};
use uam_model::{RobotModel, Transform};

use crate::convert::{na_rot, na_vec, pose, quat, scaled_axis, vec};
use crate::error::SimError;

/// Collision group of the robot's colliders.
pub const ROBOT_GROUP: Group = Group::GROUP_1;
/// Collision group of free objects (the payload).
pub const OBJECT_GROUP: Group = Group::GROUP_2;
/// Collision group of the fixed environment (ground, stands).
pub const ENVIRONMENT_GROUP: Group = Group::GROUP_3;

/// How the gripper's finger joints enter the engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FingerMode {
    /// Prismatic joints coupled by their mimic relation (the real gripper).
    Free,
    /// Welded at their zero position (the rigid gripper of the 8-DoF model; for validation).
    Locked,
}

/// One Rapier body of the robot.
#[derive(Debug, Clone)]
pub struct EngineLink {
    /// URDF link index.
    pub urdf_link: usize,
    /// Rapier body.
    pub body: RigidBodyHandle,
    /// Its collider (if the link has collision geometry).
    pub collider: Option<ColliderHandle>,
    /// URDF joint that connects it to its parent body (`None` for the root).
    pub joint: Option<usize>,
    /// Engine link of the parent body (`None` for the root).
    pub parent: Option<usize>,
    /// Kind of that joint in the engine.
    pub kind: JointKind,
    /// Unit joint axis in this link's frame.
    pub axis: Vector3<f64>,
    /// Mass properties, link frame.
    pub inertial: ModelBody,
    /// Index of this body's link in the multibody and of its joint's first DoF in the
    /// generalized velocity (set once the multibody is complete; `(0, 0)` before).
    pub dof: (usize, usize),
}

/// The robot inside a Rapier world.
#[derive(Debug, Clone)]
pub struct RobotBodies {
    /// Every engine body; index 0 is the root.
    pub links: Vec<EngineLink>,
    /// Engine link of joint 1's child.
    pub link1: usize,
    /// Engine link of joint 2's child.
    pub link2: usize,
    /// Engine links of the finger joints' children (driving finger first).
    pub fingers: Vec<usize>,
    /// Multibody index.
    pub multibody: MultibodyIndex,
    /// For every URDF link: (engine link carrying it, its frame in that body's frame).
    pub carrier: Vec<(usize, Transform)>,
}

/// Rotation mapping `e_x` to the unit vector `a`.
pub(crate) fn align_x(a: &Vector3<f64>) -> Matrix3<f64> {
    match Rotation3::rotation_between(&Vector3::x(), a) {
        Some(r) => r.into_inner(),
        None => Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI).into_inner(),
    }
}

/// Rapier mass properties of a body (link frame), with an explicit principal frame.
pub(crate) fn mass_properties(b: &ModelBody) -> MassProperties {
    let m = &b.inertia;
    let diagonal = m[(0, 1)] == 0.0 && m[(0, 2)] == 0.0 && m[(1, 2)] == 0.0;
    let (principal, frame) = if diagonal {
        (
            Vector3::new(m[(0, 0)], m[(1, 1)], m[(2, 2)]),
            Matrix3::identity(),
        )
    } else {
        let e = SymmetricEigen::new(*m);
        let mut v = e.eigenvectors;
        if v.determinant() < 0.0 {
            v.set_column(2, &(-v.column(2)));
        }
        (e.eigenvalues, v)
    };
    MassProperties::with_principal_inertia_frame(vec(&b.com), b.mass, vec(&principal), quat(&frame))
}

/// The Rapier shape of one collision element and its pose in the link frame. A mesh becomes
/// the convex hull of its vertices (parry's `SharedShape::convex_hull`; a concave mesh collides
/// as its hull), in the mesh's origin with its scale; the triangles come from `meshes`, read
/// at load. A hull without volume (a flat or degenerate mesh) is refused naming the link.
pub(crate) fn shape_of(
    g: &Geometry,
    link: &str,
    meshes: &MeshSet,
) -> Result<(Transform, SharedShape), SimError> {
    let mut origin = g.origin;
    let shape = match &g.shape {
        Shape::Box { size } => SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
        Shape::Cylinder { radius, length } => {
            // URDF cylinders run along z, parry's along y.
            origin = origin.compose(&Transform::new(
                uam_model::math::rot_x(std::f64::consts::FRAC_PI_2),
                Vector3::zeros(),
            ));
            SharedShape::cylinder(length / 2.0, *radius)
        }
        Shape::Capsule { radius, length } => SharedShape::capsule_z(length / 2.0, *radius),
        Shape::Sphere { radius } => SharedShape::ball(*radius),
        Shape::Mesh { filename, .. } => {
            let Some(mesh) = meshes.of(g) else {
                return Err(SimError::Build {
                    detail: format!(
                        "link `{link}`: collision mesh `{filename}` was not read (load the robot \
                         from its files)"
                    ),
                });
            };
            let points: Vec<_> = mesh.vertices.iter().map(vec).collect();
            let hull = SharedShape::convex_hull(&points).filter(|h| {
                // A flat hull has no volume: nothing for the contacts to push against.
                h.mass_properties(1.0).mass() > 0.0
            });
            hull.ok_or_else(|| SimError::Build {
                detail: format!(
                    "link `{link}`: collision mesh `{filename}` has no convex hull with volume \
                     (its vertices are flat or degenerate)"
                ),
            })?
        }
    };
    Ok((origin, shape))
}

/// Builds the hull of every collision mesh of `robot` as [`build_robot`] does, so that a mesh
/// without a hull with volume is refused (naming the link) before a run starts.
pub fn check_collision_meshes(robot: &RobotModel) -> Result<(), SimError> {
    for link in &robot.links {
        for g in &link.collisions {
            if matches!(g.shape, Shape::Mesh { .. }) {
                shape_of(g, &link.name, &robot.meshes)?;
            }
        }
    }
    Ok(())
}

/// Builds the robot into `world` with the root at `q0` (joint angles too; fingers at
/// `gripper`). Friction `friction` on every robot collider.
pub fn build_robot(
    world: &mut PhysicsWorld,
    robot: &RobotModel,
    q0: &Vector8,
    gripper: f64,
    friction: f64,
    finger_mode: FingerMode,
) -> Result<RobotBodies, SimError> {
    let gripper_joints = &robot.gripper.joints;
    let kind_of = |k: usize| {
        if gripper_joints.contains(&k) && finger_mode == FingerMode::Locked {
            JointKind::Fixed
        } else {
            robot.joints[k].kind
        }
    };
    // 1. Partition: fixed joints merge a link into its parent's body; movable joints start a
    //    new body. `carrier[l]` = (body index, link frame in the body frame).
    let MergedBodies {
        bodies: merged,
        carrier,
    } = robot.merged_bodies(|k| kind_of(k) != JointKind::Fixed);

    // 2. Bodies: summed mass properties and one compound collider each.
    let mut q_zero = *q0;
    q_zero[6] = 0.0;
    q_zero[7] = 0.0;
    let poses = link_poses(robot, &q_zero, 0.0);
    let mut links: Vec<EngineLink> = Vec::new();
    for m in &merged {
        let (joint, frame_link, inertial) = (&m.joint, m.frame_link, m.inertial);
        let mut shapes: Vec<(Pose, SharedShape)> = Vec::new();
        for (l, t, g) in m.collisions(&robot.links) {
            let (o, shape) = shape_of(g, &robot.links[l].name, &robot.meshes)?;
            shapes.push((pose(&t.compose(&o)), shape));
        }
        if inertial.mass <= 0.0 {
            return Err(SimError::Build {
                detail: format!(
                    "the body of link `{}` has no mass",
                    robot.links[frame_link].name
                ),
            });
        }
        let mut rb = RigidBodyBuilder::dynamic()
            .pose(pose(&poses[frame_link]))
            .can_sleep(false);
        if shapes.is_empty() {
            rb = rb.additional_mass_properties(mass_properties(&inertial));
        }
        let body = world.insert_body(rb);
        let collider = if shapes.is_empty() {
            None
        } else {
            // One compound collider per body, in the body frame, carrying all its mass.
            let builder = ColliderBuilder::compound(shapes)
                .friction(friction)
                .collision_groups(InteractionGroups::new(
                    ROBOT_GROUP,
                    OBJECT_GROUP | ENVIRONMENT_GROUP,
                    InteractionTestMode::And,
                ))
                .mass_properties(mass_properties(&inertial));
            Some(world.insert_collider(builder, Some(body)))
        };
        let (kind, axis, parent) = match joint {
            Some(k) => (
                robot.joints[*k].kind,
                robot.joints[*k].axis,
                Some(carrier[robot.joints[*k].parent].0),
            ),
            None => (JointKind::Fixed, Vector3::zeros(), None),
        };
        links.push(EngineLink {
            urdf_link: frame_link,
            body,
            collider,
            joint: *joint,
            parent,
            kind,
            axis,
            inertial,
            dof: (0, 0),
        });
    }

    // 3. Multibody joints.
    for e in 1..links.len() {
        let k = links[e].joint.expect("non-root bodies have a joint");
        let j = &robot.joints[k];
        let (parent_engine, parent_in_body) = carrier[j.parent];
        let frame1 = parent_in_body.compose(&j.origin);
        let align = align_x(&j.axis);
        let f1 = Transform::new(frame1.r * align, frame1.p);
        let f2 = Transform::new(align, Vector3::zeros());
        let (mask, axis) = if links[e].kind == JointKind::Revolute {
            (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX)
        } else {
            (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX)
        };
        let lim = j.limit.expect("movable joints carry limits");
        let joint = GenericJointBuilder::new(mask)
            .local_frame1(pose(&f1))
            .local_frame2(pose(&f2))
            .limits(axis, [lim.lower, lim.upper])
            .contacts_enabled(false)
            .build();
        world
            .multibody_joints
            .insert(links[parent_engine].body, links[e].body, joint, true)
            .ok_or_else(|| SimError::Build {
                detail: format!("Rapier refused joint `{}`", j.name),
            })?;
    }

    let find = |joint: usize| links.iter().position(|l| l.joint == Some(joint));
    let link1 = find(robot.arm[0].joint).ok_or_else(|| SimError::Build {
        detail: "joint_1 has no body".into(),
    })?;
    let link2 = find(robot.arm[1].joint).ok_or_else(|| SimError::Build {
        detail: "joint_2 has no body".into(),
    })?;
    let fingers: Vec<usize> = if finger_mode == FingerMode::Free {
        gripper_joints.iter().filter_map(|&k| find(k)).collect()
    } else {
        Vec::new()
    };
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
    let mut bodies = RobotBodies {
        links,
        link1,
        link2,
        fingers,
        multibody,
        carrier,
    };
    {
        let mb = world
            .multibody_joints
            .get_multibody_mut(multibody)
            .expect("robot multibody");
        mb.damping_mut().fill(0.0);
        // Couple the fingers by their mimic relation.
        if bodies.fingers.len() > 1 {
            let driver = &bodies.links[bodies.fingers[0]];
            let driver_id = world
                .multibody_joints
                .rigid_body_link(driver.body)
                .expect("in multibody")
                .id;
            for &f in &bodies.fingers[1..] {
                let link = &bodies.links[f];
                let (coeff, offset) =
                    robot.finger_relation(link.joint.expect("finger has a joint"));
                let id = world
                    .multibody_joints
                    .rigid_body_link(link.body)
                    .expect("in multibody")
                    .id;
                world
                    .multibody_joints
                    .get_multibody_mut(multibody)
                    .expect("robot multibody")
                    .add_dof_coupling(MultibodyDofCoupling {
                        link1: driver_id,
                        dof1: 0,
                        axis1: 0,
                        link2: id,
                        dof2: 0,
                        axis2: 0,
                        coeff,
                        offset,
                    });
            }
        }
    }
    // Take the root pose from its rigid body once, then set the joints.
    world
        .multibody_joints
        .get_multibody_mut(multibody)
        .expect("robot multibody")
        .forward_kinematics(&world.bodies, true);
    set_state(world, robot, &mut bodies, q0, &Vector8::zeros(), gripper);
    Ok(bodies)
}

/// The generalized coordinate of an engine link's joint (rad or m).
fn joint_coord(mb: &Multibody, link: &EngineLink) -> f64 {
    let l = mb.link(link.dof.0).expect("link exists");
    match link.kind {
        JointKind::Revolute => l.joint().coords()[3],
        JointKind::Prismatic => l.joint().coords()[0],
        JointKind::Fixed => 0.0,
    }
}

/// Switches each joint limit on only while its joint is beyond it. Rapier builds a limit
/// constraint, with a solve against the multibody's mass matrix, for every enabled limit at
/// every step; one whose joint is inside its range has impulse bounds `[0, 0]` and cannot push,
/// so leaving it out changes nothing but the cost (Rapier decides from the same coordinates at
/// the start of the step). Call before each physics step.
pub fn update_joint_limits(world: &mut PhysicsWorld, bodies: &RobotBodies) {
    let mb = world
        .multibody_joints
        .get_multibody_mut(bodies.multibody)
        .expect("robot multibody");
    for l in &bodies.links[1..] {
        let axis = match l.kind {
            JointKind::Revolute => JointAxis::AngX,
            JointKind::Prismatic => JointAxis::LinX,
            JointKind::Fixed => continue,
        };
        limit_only_beyond(&mut mb.link_mut(l.dof.0).expect("link exists").joint, axis);
    }
}

/// Enables the limit of `joint`'s `axis` only while the joint is beyond it
/// ([`update_joint_limits`]).
pub(crate) fn limit_only_beyond(joint: &mut MultibodyJoint, axis: JointAxis) {
    let i = axis as usize;
    let (position, limits) = (joint.coords()[i], joint.data.limits[i]);
    let beyond = position < limits.min || position > limits.max;
    joint.data.limit_axes.set(axis.into(), beyond);
}

/// The driving finger's opening (m) and rate (m/s); zeros without free fingers.
pub fn gripper_state(world: &PhysicsWorld, bodies: &RobotBodies) -> (f64, f64) {
    match bodies.fingers.first() {
        Some(&f) => {
            let mb = &world.multibody_joints[bodies.multibody];
            let l = &bodies.links[f];
            (joint_coord(mb, l), mb.generalized_velocity()[l.dof.1])
        }
        None => (0.0, 0.0),
    }
}

/// The robot's state in the paper's coordinates: `(q, q_dot, gripper opening, gripper rate)`.
/// `psi` is in `(-pi, pi]`; the caller unwraps it if it needs continuity.
pub fn get_state(world: &PhysicsWorld, bodies: &RobotBodies) -> (Vector8, Vector8, f64, f64) {
    let root = &world.bodies[bodies.links[0].body];
    let p = root.position();
    let r = na_rot(p.rotation);
    let e = euler_zyx(&r);
    let mb = &world.multibody_joints[bodies.multibody];
    let v = mb.generalized_velocity();
    let omega_w = Vector3::new(v[3], v[4], v[5]);
    let p_dot = Vector3::new(v[0], v[1], v[2]) - omega_w.cross(&(r * bodies.links[0].inertial.com));
    let rates = body_to_euler_rates(e[1], e[2], &(r.transpose() * omega_w));
    let (l1, l2) = (&bodies.links[bodies.link1], &bodies.links[bodies.link2]);
    let (g, gd) = gripper_state(world, bodies);
    let q = Vector8::from_column_slice(&[
        p.translation.x,
        p.translation.y,
        p.translation.z,
        e[0],
        e[1],
        e[2],
        joint_coord(mb, l1),
        joint_coord(mb, l2),
    ]);
    let qd = Vector8::from_column_slice(&[
        p_dot.x,
        p_dot.y,
        p_dot.z,
        rates.x,
        rates.y,
        rates.z,
        v[l1.dof.1],
        v[l2.dof.1],
    ]);
    (q, qd, g, gd)
}

/// Sets the robot's state (coordinates and velocities in the paper's coordinates, every finger
/// at `gripper` through its mimic relation, at rest) and updates the bodies' poses.
pub fn set_state(
    world: &mut PhysicsWorld,
    robot: &RobotModel,
    bodies: &mut RobotBodies,
    q: &Vector8,
    qd: &Vector8,
    gripper: f64,
) {
    let root_pose = *world.bodies[bodies.links[0].body].position();
    let r_now = na_rot(root_pose.rotation);
    let r_target = rotation_zyx(q[3], q[4], q[5]);
    let targets: Vec<(usize, f64)> = bodies
        .links
        .iter()
        .enumerate()
        .filter(|(_, l)| l.kind != JointKind::Fixed)
        .map(|(i, l)| {
            let k = l.joint.expect("movable link has a joint");
            (i, robot.joint_value(k, q, gripper))
        })
        .collect();
    let mb = &world.multibody_joints[bodies.multibody];
    let current: Vec<f64> = targets
        .iter()
        .map(|(i, _)| joint_coord(mb, &bodies.links[*i]))
        .collect();
    let dofs: Vec<usize> = targets
        .iter()
        .map(|(i, _)| bodies.links[*i].dof.1)
        .collect();

    let mb = world
        .multibody_joints
        .get_multibody_mut(bodies.multibody)
        .expect("robot multibody");
    let n = mb.ndofs();
    let mut disp = vec![0.0; n];
    let dp = Vector3::new(q[0], q[1], q[2]) - na_vec(root_pose.translation);
    let dr = scaled_axis(&(r_target * r_now.transpose()));
    disp[..3].copy_from_slice(dp.as_slice());
    disp[3..6].copy_from_slice(dr.as_slice());
    for (k, (_, value)) in targets.iter().enumerate() {
        disp[dofs[k]] = value - current[k];
    }
    mb.apply_displacements(&disp);
    let omega_w = r_target * euler_rates_to_body(q[4], q[5]) * Vector3::new(qd[3], qd[4], qd[5]);
    let v_com = Vector3::new(qd[0], qd[1], qd[2])
        + omega_w.cross(&(r_target * bodies.links[0].inertial.com));
    let mut v = mb.generalized_velocity_mut();
    v.fill(0.0);
    for i in 0..3 {
        v[i] = v_com[i];
        v[3 + i] = omega_w[i];
    }
    for (k, (i, _)) in targets.iter().enumerate() {
        let link = &bodies.links[*i];
        let joint = link.joint.expect("movable");
        if joint == robot.arm[0].joint {
            v[dofs[k]] = qd[6];
        } else if joint == robot.arm[1].joint {
            v[dofs[k]] = qd[7];
        }
    }
    let mb = world
        .multibody_joints
        .get_multibody_mut(bodies.multibody)
        .expect("robot multibody");
    mb.forward_kinematics(&world.bodies, false);
    mb.update_rigid_bodies(&mut world.bodies, true);
}

/// World pose of every URDF link in the engine (massless frames through their carrier).
pub fn engine_link_poses(world: &PhysicsWorld, bodies: &RobotBodies) -> Vec<Transform> {
    bodies
        .carrier
        .iter()
        .map(|(e, t)| {
            crate::convert::transform(world.bodies[bodies.links[*e].body].position()).compose(t)
        })
        .collect()
}

/// The world axis of an engine link's joint.
pub(crate) fn joint_axis_world(world: &PhysicsWorld, link: &EngineLink) -> Vector3<f64> {
    na_vec(world.bodies[link.body].position().rotation * vec(&link.axis))
}
