//! The multibody [`Model`]: built once from a URDF tree, immutable afterwards (but for added
//! frames).
//!
//! Bodies: a floating base made of six virtual joints (translations along the world x, y, z,
//! then rotations about the moving z, y, x axes: `R = Rz(psi) Ry(theta) Rx(phi)`, massless
//! intermediate bodies) carrying the root link's body, then one body per moving URDF joint.
//! The virtual bodies give every base coordinate its joint column like any other joint's; the
//! algorithms shortcut them where that is cheaper (forward kinematics writes their frames out,
//! the RNEA starts at the root link's body).
//! A fixed joint welds its child link into its parent's body; so does a frozen joint (at the
//! value the options give it) and a joint that mimics a frozen one. A joint that mimics a
//! moving one starts its own body, driven by the mimicked joint's coordinate through
//! `value = multiplier * q + offset`.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use super::coordinates::Coordinates;
use super::error::MultibodyError;
use super::spatial::Motion;
use crate::error::ModelError;
use crate::math::{Transform, axis_angle};
use crate::robot::{Joint, JointKind, JointLimit, Link, RigidBody, RobotModel};

/// How to build a [`Model`] from a URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelOptions {
    /// The link the floating base carries; `None`: the one link that is no joint's child.
    pub root: Option<String>,
    /// Movable joints welded at a value (rad or m) instead of being coordinates (the paper
    /// robot's gripper fingers, driven by the gripper opening). A joint mimicking a frozen joint
    /// is frozen too, at its mimic value.
    pub frozen: Vec<(String, f64)>,
    /// Gravity along the world's -z (m/s^2).
    pub gravity: f64,
}

impl Default for ModelOptions {
    /// The only root, nothing frozen, standard gravity 9.81 m/s^2.
    fn default() -> Self {
        Self {
            root: None,
            frozen: Vec::new(),
            gravity: 9.81,
        }
    }
}

/// How a body moves relative to its parent: about or along a unit axis of its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointMotion {
    /// Rotation about the axis (unit, body frame) by the joint value (rad).
    Revolute(Vector3<f64>),
    /// Translation along the axis (unit, body frame) by the joint value (m).
    Prismatic(Vector3<f64>),
}

impl JointMotion {
    /// The motion subspace `S`: the body's twist (body frame) per unit joint rate.
    pub fn subspace(&self) -> Motion {
        match *self {
            Self::Revolute(a) => Motion {
                angular: a,
                linear: Vector3::zeros(),
            },
            Self::Prismatic(a) => Motion {
                angular: Vector3::zeros(),
                linear: a,
            },
        }
    }

    /// The joint's own transform at `value` (rad or m): child frame in the joint frame.
    pub fn transform(&self, value: f64) -> Transform {
        match *self {
            Self::Revolute(a) => Transform::new(axis_angle(&a, value), Vector3::zeros()),
            Self::Prismatic(a) => Transform::new(nalgebra::Matrix3::identity(), a * value),
        }
    }
}

/// One body of the tree: a joint and the links it moves rigidly.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The URDF joint that moves it, or the base coordinate's name (`x` ... `phi`) for the six
    /// virtual joints of the floating base.
    pub joint: String,
    /// Parent body (`None` for the first virtual body, whose parent is the world).
    pub parent: Option<usize>,
    /// The joint frame in the parent body's frame (the world for the first body).
    pub origin: Transform,
    /// The joint's motion, axis in the joint (= body) frame.
    pub motion: JointMotion,
    /// The coordinate that drives it.
    pub coordinate: usize,
    /// `joint value = multiplier * q[coordinate] + offset` (1 and 0 unless the joint mimics).
    pub multiplier: f64,
    /// See [`Self::multiplier`] (rad or m).
    pub offset: f64,
    /// Mass properties of its links, in the body frame (zero for the virtual bodies).
    pub inertia: RigidBody,
}

impl Body {
    /// The body frame in the parent body's frame at coordinates `q` (only `q[coordinate]` is
    /// read).
    pub fn placement_in_parent(&self, q: &[f64]) -> Transform {
        let value = self.multiplier * q[self.coordinate] + self.offset;
        match self.motion {
            JointMotion::Revolute(a) => Transform {
                r: match principal_axis(&a) {
                    Some((k, sign)) => rotated_about_axis(&self.origin.r, k, sign * value),
                    None => self.origin.r * axis_angle(&a, value),
                },
                p: self.origin.p,
            },
            JointMotion::Prismatic(a) => Transform {
                r: self.origin.r,
                p: self.origin.p + self.origin.r * (a * value),
            },
        }
    }
}

/// `Some((k, sign))` where `a` is `sign * e_k`, a coordinate axis (the usual URDF joint axis).
#[inline]
fn principal_axis(a: &Vector3<f64>) -> Option<(usize, f64)> {
    let k = (0..3).find(|&k| a[k] != 0.0)?;
    let others_zero = (0..3).all(|j| j == k || a[j] == 0.0);
    (others_zero && a[k].abs() == 1.0).then_some((k, a[k]))
}

/// `r * R_k(angle)`, `R_k` the rotation about the coordinate axis `e_k` (rad): column `k` of
/// `r` kept, the other two turned (12 products where the full product takes 27).
#[inline]
fn rotated_about_axis(r: &Matrix3<f64>, k: usize, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let (ri, rj) = (r.column(i).into_owned(), r.column(j).into_owned());
    let mut out = *r;
    out.set_column(i, &(ri * c + rj * s));
    out.set_column(j, &(rj * c - ri * s));
    out
}

/// A frame rigidly attached to a body: every URDF link, and any added by [`Model::add_frame`].
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Name (the URDF link's).
    pub name: String,
    /// The body carrying it.
    pub body: usize,
    /// Its pose in the body frame.
    pub placement: Transform,
}

/// The six virtual bodies of the floating base come first; the root link's body is the sixth.
pub const BASE_BODY: usize = 5;

/// A multibody model of a floating-base robot: bodies parents first, frames, coordinates.
/// Built once ([`Model::from_urdf_str`], [`Model::from_robot`]), immutable but for added frames
/// ([`Model::add_frame`]), read by every algorithm with a [`super::Data`] workspace made by
/// [`Model::data`].
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) bodies: Vec<Body>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) coordinates: Coordinates,
    pub(crate) gravity: f64,
    pub(crate) limits: Vec<Option<JointLimit>>,
}

/// What a URDF joint becomes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    /// Welded to its parent at this value (fixed, frozen, or mimicking a frozen joint).
    Welded(f64),
    /// A coordinate of its own.
    Coordinate(usize),
    /// Driven by a coordinate: `multiplier * q + offset`.
    Driven(usize, f64, f64),
}

impl Model {
    /// The model of the URDF text `urdf` (the same checks as [`RobotModel`], any tree, any
    /// joint names; `continuous` joints allowed).
    pub fn from_urdf_str(urdf: &str, options: &ModelOptions) -> Result<Self, MultibodyError> {
        let (name, links, joints) = crate::robot::parse_elements(urdf, Path::new("<urdf>"))?;
        Self::build(name, &links, &joints, options)
    }

    /// The model of the URDF file at `path`, its meshes checked as the robot loaders check
    /// them: searched in `packages`, then in the URDF's folder
    /// ([`crate::robot::resolve_mesh`]), each required to exist.
    pub fn from_urdf_file_with(
        path: impl AsRef<Path>,
        options: &ModelOptions,
        packages: &crate::robot::PackagePath,
    ) -> Result<Self, MultibodyError> {
        let path = path.as_ref();
        let text = crate::robot::read(path)?;
        let (name, links, joints) = crate::robot::parse_elements(&text, path)?;
        crate::robot::check_meshes(&links, path.parent(), packages)?;
        Self::build(name, &links, &joints, options)
    }

    /// The model of the URDF file at `path` (its meshes not looked for).
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        options: &ModelOptions,
    ) -> Result<Self, MultibodyError> {
        let path = path.as_ref();
        let text = crate::robot::read(path)?;
        let (name, links, joints) = crate::robot::parse_elements(&text, path)?;
        Self::build(name, &links, &joints, options)
    }

    /// The model of a loaded robot's URDF tree. With [`Self::paper_options`] it has the closed
    /// form's eight coordinates.
    pub fn from_robot(robot: &RobotModel, options: &ModelOptions) -> Result<Self, MultibodyError> {
        Self::build(robot.name.clone(), &robot.links, &robot.joints, options)
    }

    /// The options that reproduce the closed form ([`crate::dynamics`]) on `robot`: its root,
    /// its gravity, its gripper's finger joints frozen at zero.
    pub fn paper_options(robot: &RobotModel) -> ModelOptions {
        ModelOptions {
            root: Some(robot.links[robot.base_link].name.clone()),
            frozen: robot
                .gripper
                .joints
                .iter()
                .map(|&k| (robot.joints[k].name.clone(), 0.0))
                .collect(),
            gravity: robot.gravity,
        }
    }

    /// The model of a URDF's parsed elements ([`crate::robot::parse_elements`]).
    pub(crate) fn from_elements(
        name: String,
        links: &[Link],
        joints: &[Joint],
        options: &ModelOptions,
    ) -> Result<Self, MultibodyError> {
        Self::build(name, links, joints, options)
    }

    fn build(
        name: String,
        links: &[Link],
        joints: &[Joint],
        options: &ModelOptions,
    ) -> Result<Self, MultibodyError> {
        if !options.gravity.is_finite() {
            return Err(MultibodyError::NonFiniteGravity {
                value: options.gravity,
            });
        }
        let root = match &options.root {
            Some(r) => links
                .iter()
                .position(|l| &l.name == r)
                .ok_or_else(|| MultibodyError::UnknownRoot { name: r.clone() })?,
            None => {
                let roots: Vec<usize> = (0..links.len())
                    .filter(|&l| joints.iter().all(|j| j.child != l))
                    .collect();
                match roots[..] {
                    [r] => r,
                    _ => return Err(MultibodyError::AmbiguousRoot { roots: roots.len() }),
                }
            }
        };
        let order = stable_order(links, joints, root)?;
        let roles = roles(joints, &order, options)?;

        let mut bodies = base_bodies();
        let mut names: Vec<String> = Coordinates::BASE.iter().map(|s| s.to_string()).collect();
        let mut limits = vec![None; 6];
        for &k in &order {
            if let Role::Coordinate(_) = roles[k] {
                names.push(joints[k].name.clone());
                limits.push(joints[k].limit);
            }
        }
        let mut carrier: Vec<Option<(usize, Transform)>> = vec![None; links.len()];
        carrier[root] = Some((BASE_BODY, Transform::identity()));
        for &k in &order {
            let j = &joints[k];
            let (parent, in_parent) = carrier[j.parent].expect("parents come first");
            let (coordinate, multiplier, offset) = match roles[k] {
                Role::Welded(value) => {
                    carrier[j.child] = Some((parent, in_parent.compose(&j.transform(value))));
                    continue;
                }
                Role::Coordinate(c) => (c, 1.0, 0.0),
                Role::Driven(c, m, o) => (c, m, o),
            };
            bodies.push(Body {
                joint: j.name.clone(),
                parent: Some(parent),
                origin: in_parent.compose(&j.origin),
                motion: match j.kind {
                    JointKind::Prismatic => JointMotion::Prismatic(j.axis),
                    _ => JointMotion::Revolute(j.axis),
                },
                coordinate,
                multiplier,
                offset,
                inertia: RigidBody::zero(),
            });
            carrier[j.child] = Some((bodies.len() - 1, Transform::identity()));
        }
        let mut frames = Vec::with_capacity(links.len());
        for (l, link) in links.iter().enumerate() {
            let (body, placement) = carrier[l].expect("tree checked: every link is reached");
            if let Some(rb) = &link.inertial {
                bodies[body].inertia = bodies[body].inertia.combined(&rb.transformed(&placement));
            }
            frames.push(Frame {
                name: link.name.clone(),
                body,
                placement,
            });
        }
        Ok(Self {
            name,
            bodies,
            frames,
            coordinates: Coordinates::new(names),
            gravity: options.gravity,
            limits,
        })
    }

    /// Robot name from the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Bodies, parents before children: the six virtual base bodies first ([`BASE_BODY`] is
    /// the root link's).
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Frames: the URDF links in file order, then the added ones.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The generalized coordinates, by name.
    pub fn coordinates(&self) -> &Coordinates {
        &self.coordinates
    }

    /// Gravity along the world's -z (m/s^2).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// The URDF limits of each coordinate's joint (`None` for the base's six and continuous
    /// joints), indexed like the coordinates.
    pub fn limits(&self) -> &[Option<JointLimit>] {
        &self.limits
    }

    /// Number of generalized coordinates (= velocities): 6 + the coordinate joints.
    pub fn nv(&self) -> usize {
        self.coordinates.len()
    }

    /// Whether coordinate `i` is a length (the base's position, a prismatic joint) rather
    /// than an angle: its unit is m where it is, rad where not (its effort's N or N m).
    pub fn is_linear(&self, i: usize) -> bool {
        if i < 3 {
            return true;
        }
        // The coordinate's own joint (bodies that mimic it may move otherwise).
        let name = &self.coordinates.names()[i];
        self.bodies
            .iter()
            .find(|b| b.coordinate == i && b.joint == *name)
            .is_some_and(|b| matches!(b.motion, JointMotion::Prismatic(_)))
    }

    /// Index of the frame called `name`.
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// Adds a frame at `placement` in the frame `parent` (a rotor hub, a tool point); returns
    /// its index.
    pub fn add_frame(
        &mut self,
        name: &str,
        parent: usize,
        placement: Transform,
    ) -> Result<usize, MultibodyError> {
        if self.frame_index(name).is_some() {
            return Err(MultibodyError::DuplicateFrame { name: name.into() });
        }
        let p = &self.frames[parent];
        self.frames.push(Frame {
            name: name.into(),
            body: p.body,
            placement: p.placement.compose(&placement),
        });
        Ok(self.frames.len() - 1)
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.inertia.mass).sum()
    }

    /// Whether body `ancestor` is `body` or one of its ancestors.
    pub fn supports(&self, ancestor: usize, body: usize) -> bool {
        let mut b = Some(body);
        while let Some(i) = b {
            if i == ancestor {
                return true;
            }
            b = self.bodies[i].parent;
        }
        false
    }
}

/// The floating base: translations along world x, y, z, then rotations about z, y, x.
fn base_bodies() -> Vec<Body> {
    let axes = [Vector3::x(), Vector3::y(), Vector3::z()];
    (0..6)
        .map(|i| Body {
            joint: Coordinates::BASE[i].to_string(),
            parent: i.checked_sub(1),
            origin: Transform::identity(),
            motion: if i < 3 {
                JointMotion::Prismatic(axes[i])
            } else {
                JointMotion::Revolute(axes[5 - i])
            },
            coordinate: i,
            multiplier: 1.0,
            offset: 0.0,
            inertia: RigidBody::zero(),
        })
        .collect()
}

/// The joints in URDF file order, except that a joint listed before the joint of its parent
/// link moves after it (a sweep in file order, repeated until every joint is placed). Checks
/// that the links form a tree hanging from `root`: one parent joint per link, none for the
/// root, every link reached.
fn stable_order(
    links: &[Link],
    joints: &[Joint],
    root: usize,
) -> Result<Vec<usize>, MultibodyError> {
    let topology = |detail: String| MultibodyError::Robot(ModelError::Topology { detail });
    let mut parent_joint = vec![None; links.len()];
    for (k, j) in joints.iter().enumerate() {
        if parent_joint[j.child].replace(k).is_some() {
            return Err(topology(format!(
                "link `{}` has more than one parent joint",
                links[j.child].name
            )));
        }
    }
    if let Some(k) = parent_joint[root] {
        return Err(topology(format!(
            "the root link `{}` is the child of joint `{}`",
            links[root].name, joints[k].name
        )));
    }
    let mut reached = vec![false; links.len()];
    reached[root] = true;
    let mut placed = vec![false; joints.len()];
    let mut order = Vec::with_capacity(joints.len());
    loop {
        let before = order.len();
        for (k, j) in joints.iter().enumerate() {
            if !placed[k] && reached[j.parent] {
                placed[k] = true;
                reached[j.child] = true;
                order.push(k);
            }
        }
        if order.len() == before {
            break;
        }
    }
    match reached.iter().position(|r| !r) {
        Some(l) => Err(topology(format!(
            "link `{}` is not connected to the root link `{}`",
            links[l].name, links[root].name
        ))),
        None => Ok(order),
    }
}

/// What each joint becomes: the coordinates numbered in `order` from 6.
fn roles(
    joints: &[Joint],
    order: &[usize],
    options: &ModelOptions,
) -> Result<Vec<Role>, MultibodyError> {
    let mut frozen: Vec<Option<f64>> = vec![None; joints.len()];
    for (name, value) in &options.frozen {
        let k = joints
            .iter()
            .position(|j| &j.name == name && j.kind != JointKind::Fixed)
            .ok_or_else(|| MultibodyError::UnknownFrozenJoint { name: name.clone() })?;
        if !value.is_finite() {
            return Err(MultibodyError::NonFiniteFrozenValue {
                name: name.clone(),
                value: *value,
            });
        }
        frozen[k] = Some(*value);
    }
    let mut roles = vec![Role::Welded(0.0); joints.len()];
    let mut next = 6;
    for &k in order {
        let j = &joints[k];
        if j.kind == JointKind::Fixed {
            continue;
        }
        roles[k] = match frozen[k] {
            Some(v) => Role::Welded(v),
            None if j.mimic.is_some() => continue,
            None => {
                next += 1;
                Role::Coordinate(next - 1)
            }
        };
    }
    // Mimic chains resolved to their end: a coordinate or a welded value.
    for &k in order {
        if frozen[k].is_some() || joints[k].kind == JointKind::Fixed || joints[k].mimic.is_none() {
            continue;
        }
        let (mut m, mut o, mut at) = (1.0, 0.0, k);
        let mut steps = 0;
        roles[k] = loop {
            let j = &joints[at];
            match (frozen[at], j.mimic) {
                (None, Some(mimic)) if j.kind != JointKind::Fixed => {
                    o += m * mimic.offset;
                    m *= mimic.multiplier;
                    at = mimic.joint;
                }
                _ => match roles[at] {
                    Role::Coordinate(c) => break Role::Driven(c, m, o),
                    Role::Welded(v) => break Role::Welded(m * v + o),
                    Role::Driven(c, m2, o2) => break Role::Driven(c, m * m2, m * o2 + o),
                },
            }
            steps += 1;
            if steps > joints.len() {
                return Err(MultibodyError::MimicLoop {
                    joint: joints[k].name.clone(),
                });
            }
        };
    }
    Ok(roles)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rotation_rpy;

    /// The coordinate-axis shortcut is the full product `r * axis_angle(a, angle)` for every
    /// signed coordinate axis, and only those take it.
    #[test]
    fn a_rotation_about_a_coordinate_axis_equals_the_full_product() {
        let r = rotation_rpy([0.3, -1.1, 2.4]);
        for k in 0..3 {
            for sign in [1.0, -1.0] {
                let mut a = Vector3::zeros();
                a[k] = sign;
                assert_eq!(principal_axis(&a), Some((k, sign)));
                for angle in [0.0, 0.7, -2.9] {
                    let full = r * axis_angle(&a, angle);
                    let short = rotated_about_axis(&r, k, sign * angle);
                    assert!(
                        (full - short).abs().max() < 1e-15,
                        "axis {a:?}, angle {angle}"
                    );
                }
            }
        }
        assert_eq!(principal_axis(&Vector3::new(0.6, 0.8, 0.0)), None);
        assert_eq!(principal_axis(&Vector3::new(0.0, 0.0, 0.0)), None);
    }
}
