//! The robot model: the URDF plus its robot data file, checked and reduced to what every
//! algorithm needs (three moving bodies, two arm joints, the tool frame, the rotors).
//!
//! The URDF is the single source: masses, inertias, joint frames and axes all come from it, and
//! the reduction below never adds a number of its own. Fixed-joint children are merged into
//! their parent body; the gripper's finger joints are frozen at their zero position for the
//! 8-DoF model (their links stay available, with their joints, for the engine and the renderer).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::error::ModelError;
use crate::math::{Transform, axis_angle};
use crate::robot_data::{RobotData, WindAreas};
use crate::rotor::RotorSet;

/// URDF name of the quadrotor body (root of the tree).
pub const BASE_LINK: &str = "base_link";
/// URDF name of the first arm joint (axis parallel to x_b).
pub const JOINT_1: &str = "joint_1";
/// URDF name of the second arm joint.
pub const JOINT_2: &str = "joint_2";
/// URDF name of the tool frame link.
pub const END_EFFECTOR: &str = "end_effector";

/// Mass properties of a rigid body, expressed in some frame F.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in F (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, axes of F (kg m^2).
    pub inertia: Matrix3<f64>,
}

impl RigidBody {
    /// A body of zero mass.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The same body expressed in the parent frame of `t` (`t` maps F to the parent).
    pub fn transformed(&self, t: &Transform) -> Self {
        Self {
            mass: self.mass,
            com: t.apply(&self.com),
            inertia: t.r * self.inertia * t.r.transpose(),
        }
    }

    /// The composite of two bodies expressed in the same frame (parallel-axis theorem).
    pub fn combined(&self, other: &RigidBody) -> Self {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Self::zero();
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |b: &RigidBody| {
            let d = b.com - com;
            (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * b.mass
        };
        Self {
            mass,
            com,
            inertia: self.inertia + shift(self) + other.inertia + shift(other),
        }
    }
}

/// A primitive or mesh shape from a URDF `<geometry>`.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Box with full side lengths (m).
    Box {
        /// Side lengths along x, y, z (m).
        size: [f64; 3],
    },
    /// Cylinder along the local z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// Capsule along the local z axis.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the cylindrical part (m).
        length: f64,
    },
    /// Sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// Mesh file (resolved against the URDF's folder).
    Mesh {
        /// File path as written in the URDF.
        filename: String,
        /// Scale factors.
        scale: [f64; 3],
    },
}

/// A visual or collision element of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Element name, if any.
    pub name: Option<String>,
    /// Pose of the shape in the link frame.
    pub origin: Transform,
    /// The shape.
    pub shape: Shape,
    /// RGBA colour (visuals only, from the material).
    pub color: Option<[f32; 4]>,
}

/// A URDF link.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Name.
    pub name: String,
    /// Mass properties in the link frame; `None` for a massless frame.
    pub inertial: Option<RigidBody>,
    /// Visual elements.
    pub visuals: Vec<Geometry>,
    /// Collision elements.
    pub collisions: Vec<Geometry>,
}

/// Joint types the robot may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rigid attachment.
    Fixed,
    /// Rotation about the axis (rad).
    Revolute,
    /// Translation along the axis (m).
    Prismatic,
}

/// Joint limits (URDF `<limit>`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Effort limit (N m or N).
    pub effort: f64,
    /// Velocity limit (rad/s or m/s).
    pub velocity: f64,
}

impl JointLimit {
    /// Whether `value` lies within `[lower, upper]` (with `tol` slack).
    pub fn contains(&self, value: f64, tol: f64) -> bool {
        value >= self.lower - tol && value <= self.upper + tol
    }
}

/// A URDF joint mimicking another: `value = multiplier * other + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index of the mimicked joint in [`RobotModel::joints`].
    pub joint: usize,
    /// Multiplier.
    pub multiplier: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

/// A URDF joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Name.
    pub name: String,
    /// Type.
    pub kind: JointKind,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// Joint frame in the parent link frame.
    pub origin: Transform,
    /// Unit axis in the joint frame.
    pub axis: Vector3<f64>,
    /// Limits (movable joints only).
    pub limit: Option<JointLimit>,
    /// Mimic relation, if any.
    pub mimic: Option<Mimic>,
}

impl Joint {
    /// Transform from the parent link frame to the child link frame at joint value `value`.
    pub fn transform(&self, value: f64) -> Transform {
        match self.kind {
            JointKind::Fixed => self.origin,
            JointKind::Revolute => Transform {
                r: self.origin.r * axis_angle(&self.axis, value),
                p: self.origin.p,
            },
            JointKind::Prismatic => Transform {
                r: self.origin.r,
                p: self.origin.p + self.origin.r * (self.axis * value),
            },
        }
    }
}

/// The three moving bodies of the 8-DoF model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Body {
    /// The quadrotor with everything rigidly attached to it (link 0).
    Base,
    /// Link 1, moved by joint 1.
    Link1,
    /// Link 2 with the gripper (fingers frozen at zero), moved by joint 2.
    Link2,
}

/// One of the two arm joints, reduced to the body frames of the 8-DoF model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmJoint {
    /// Index into [`RobotModel::joints`].
    pub joint: usize,
    /// Joint frame in the parent body's frame (base frame for joint 1, link-1 frame for joint 2).
    pub origin: Transform,
    /// Unit axis in the joint frame.
    pub axis: Vector3<f64>,
    /// Limits from the URDF.
    pub limit: JointLimit,
}

/// The gripper drive.
#[derive(Debug, Clone, PartialEq)]
pub struct Gripper {
    /// Finger joint indices in [`RobotModel::joints`]; the first is the driving one.
    pub joints: Vec<usize>,
    /// Servo stall torque (N m).
    pub servo_torque_max: f64,
    /// Pinion radius (m).
    pub pinion_radius: f64,
}

impl Gripper {
    /// The largest force each finger can apply (N): `tau_max / (2 r)`.
    pub fn max_finger_force(&self) -> f64 {
        self.servo_torque_max / (2.0 * self.pinion_radius)
    }
}

/// The link lengths of paper Eq. 6, derived from the URDF chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eq6Lengths {
    /// L0: joint 1 below the body origin (m).
    pub l0: f64,
    /// L1: joint 1 to joint 2 (m).
    pub l1: f64,
    /// L2: joint 2 to the tool point (m).
    pub l2: f64,
}

/// The robot: URDF tree, reduced 8-DoF description and rotor data. Immutable once built.
#[derive(Debug, Clone)]
pub struct RobotModel {
    /// Robot name from the URDF.
    pub name: String,
    /// Every URDF link.
    pub links: Vec<Link>,
    /// Every URDF joint, parents before children.
    pub joints: Vec<Joint>,
    /// For each link: the moving body it belongs to.
    pub link_body: Vec<Body>,
    /// For each link: its frame in its body's frame, finger joints at zero.
    pub link_in_body: Vec<Transform>,
    /// Index of `base_link`.
    pub base_link: usize,
    /// Index of `end_effector`.
    pub end_effector_link: usize,
    /// Joint 1 and joint 2.
    pub arm: [ArmJoint; 2],
    /// Mass properties of base, link 1 and link 2 (each in its own body frame).
    pub bodies: [RigidBody; 3],
    /// The tool frame in the link-2 body frame.
    pub tool: Transform,
    /// Rotors.
    pub rotors: RotorSet,
    /// Gripper drive.
    pub gripper: Gripper,
    /// Wind areas (Eq. 37).
    pub wind_areas: WindAreas,
    /// Gravity (m/s^2).
    pub gravity: f64,
    /// Eq. 6 lengths.
    pub lengths: Eq6Lengths,
    /// Folder of the URDF (for meshes), if loaded from a file.
    pub source_dir: Option<PathBuf>,
    /// What loading found usable but worth telling (a visual mesh the video renderer does not
    /// draw), one sentence each; the caller prints them.
    pub warnings: Vec<String>,
}

impl RobotModel {
    /// Loads `urdf_path` and the robot data file beside it (same stem, `.toml`). Every
    /// `<mesh filename=...>` must name an existing file ([`resolve_mesh`]), else
    /// [`ModelError::MissingMesh`]; a visual mesh that exists is kept, with a warning in
    /// [`RobotModel::warnings`] (the video renderer draws primitives only).
    pub fn load(urdf_path: impl AsRef<Path>) -> Result<Self, ModelError> {
        let urdf_path = urdf_path.as_ref();
        let data_path = urdf_path.with_extension("toml");
        let urdf = read(urdf_path)?;
        let data = read(&data_path)?;
        let mut model = Self::build(&urdf, urdf_path, &data, &data_path)?;
        model.source_dir = urdf_path.parent().map(Path::to_path_buf);
        model.warnings = check_meshes(&model.links, model.source_dir.as_deref())?;
        Ok(model)
    }

    /// Builds the model from URDF and robot data texts (for tests and embedded robots).
    pub fn from_strs(urdf: &str, data: &str) -> Result<Self, ModelError> {
        Self::build(urdf, Path::new("<urdf>"), data, Path::new("<robot data>"))
    }

    fn build(
        urdf: &str,
        urdf_path: &Path,
        data: &str,
        data_path: &Path,
    ) -> Result<Self, ModelError> {
        let robot = urdf_rs::read_from_string(urdf).map_err(|e| ModelError::Urdf {
            path: urdf_path.to_path_buf(),
            message: e.to_string(),
        })?;
        let data: RobotData = toml::from_str(data).map_err(|e| ModelError::RobotData {
            path: data_path.to_path_buf(),
            message: e.to_string(),
        })?;
        let (links, joints) = convert(&robot)?;
        reduce(robot.name.clone(), links, joints, &data, data_path)
    }

    /// Index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Total mass of the robot without payload (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// Joint limits of joint 1 and joint 2.
    pub fn arm_limits(&self) -> [JointLimit; 2] {
        [self.arm[0].limit, self.arm[1].limit]
    }

    /// The range of every input `u = [F1..F4, tau_m1, tau_m2]` (N, N m): rotor thrusts from the
    /// robot data, joint torques from the URDF effort limits.
    pub fn input_limits(&self) -> [(f64, f64); 6] {
        let r = &self.rotors;
        let [l1, l2] = self.arm_limits();
        let t = (r.thrust_min, r.thrust_max);
        [t, t, t, t, (-l1.effort, l1.effort), (-l2.effort, l2.effort)]
    }

    /// The range `(lower, upper)` of the driving finger joint's value (m or rad) that keeps
    /// every finger joint, through its mimic relation, within its URDF limits. Lower closes,
    /// upper opens the gripper widest.
    pub fn gripper_range(&self) -> (f64, f64) {
        let driver = self.gripper.joints[0];
        let mut range = (f64::NEG_INFINITY, f64::INFINITY);
        for &k in &self.gripper.joints {
            let j = &self.joints[k];
            let Some(l) = j.limit else { continue };
            let (lo, hi) = match j.mimic.filter(|m| m.joint == driver && k != driver) {
                Some(m) if m.multiplier != 0.0 => {
                    let (a, b) = (
                        (l.lower - m.offset) / m.multiplier,
                        (l.upper - m.offset) / m.multiplier,
                    );
                    (a.min(b), a.max(b))
                }
                _ => (l.lower, l.upper),
            };
            range = (range.0.max(lo), range.1.min(hi));
        }
        range
    }

    /// `u` clamped to [`Self::input_limits`].
    pub fn clamp_inputs(&self, u: &crate::math::Vector6) -> crate::math::Vector6 {
        let l = self.input_limits();
        crate::math::Vector6::from_fn(|i, _| u[i].clamp(l[i].0, l[i].1))
    }
}

/// The robot shipped in this repository (`robot/aerial_manipulator.urdf`), located from the
/// crate's source folder. For tests, benchmarks and examples.
pub fn bundled_robot_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot/aerial_manipulator.urdf")
}

/// Where a URDF mesh `filename` lies: `file://` stripped, `package://NAME/` read as the URDF's
/// folder `source_dir`, relative paths against `source_dir` (the working directory if `None`).
pub fn resolve_mesh(filename: &str, source_dir: Option<&Path>) -> PathBuf {
    let base = source_dir.unwrap_or_else(|| Path::new("."));
    if let Some(rest) = filename.strip_prefix("file://") {
        return base.join(rest);
    }
    if let Some(rest) = filename.strip_prefix("package://") {
        let inside = rest.split_once('/').map_or(rest, |(_, p)| p);
        return base.join(inside);
    }
    base.join(filename)
}

/// Every mesh of every link must exist; visual meshes that do are returned as warnings (the
/// video renderer draws only boxes, cylinders, capsules and spheres).
fn check_meshes(links: &[Link], source_dir: Option<&Path>) -> Result<Vec<String>, ModelError> {
    let mut warnings = Vec::new();
    for link in links {
        for (element, geometries) in [("visual", &link.visuals), ("collision", &link.collisions)] {
            for g in geometries {
                let Shape::Mesh { filename, .. } = &g.shape else {
                    continue;
                };
                let path = resolve_mesh(filename, source_dir);
                if !path.is_file() {
                    return Err(ModelError::MissingMesh {
                        link: link.name.clone(),
                        element,
                        filename: filename.clone(),
                        path,
                    });
                }
                if element == "visual" {
                    warnings.push(format!(
                        "link `{}`: visual mesh `{filename}` is not drawn by the video renderer \
                         (it draws box, cylinder, capsule and sphere only)",
                        link.name
                    ));
                }
            }
        }
    }
    Ok(warnings)
}

fn read(path: &Path) -> Result<String, ModelError> {
    std::fs::read_to_string(path).map_err(|source| ModelError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn finite3(v: [f64; 3], what: &str) -> Result<[f64; 3], ModelError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(ModelError::NonFinite {
            what: what.to_string(),
        })
    }
}

fn pose(p: &urdf_rs::Pose, what: &str) -> Result<Transform, ModelError> {
    Ok(Transform::from_xyz_rpy(
        finite3(p.xyz.0, what)?,
        finite3(p.rpy.0, what)?,
    ))
}

fn shape(g: &urdf_rs::Geometry, what: &str) -> Result<Shape, ModelError> {
    let positive = |x: f64, field: &str| {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(ModelError::InvalidParameter {
                name: format!("{what} {field}"),
                detail: format!("must be positive, got {x}"),
            })
        }
    };
    Ok(match g {
        urdf_rs::Geometry::Box { size } => Shape::Box {
            size: [
                positive(size.0[0], "box size x")?,
                positive(size.0[1], "box size y")?,
                positive(size.0[2], "box size z")?,
            ],
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: positive(*radius, "radius")?,
            length: positive(*length, "length")?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: positive(*radius, "radius")?,
            length: positive(*length, "length")?,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere {
            radius: positive(*radius, "radius")?,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => Shape::Mesh {
            filename: filename.clone(),
            scale: scale.map(|s| s.0).unwrap_or([1.0; 3]),
        },
    })
}

fn inertial(link: &urdf_rs::Link) -> Result<Option<RigidBody>, ModelError> {
    let i = &link.inertial;
    let m = i.mass.value;
    let t = [
        i.inertia.ixx,
        i.inertia.ixy,
        i.inertia.ixz,
        i.inertia.iyy,
        i.inertia.iyz,
        i.inertia.izz,
    ];
    if !m.is_finite() || t.iter().any(|x| !x.is_finite()) {
        return Err(ModelError::NonFinite {
            what: format!("inertial of link `{}`", link.name),
        });
    }
    if m == 0.0 && t.iter().all(|x| *x == 0.0) {
        return Ok(None); // a massless frame (no <inertial>)
    }
    if m <= 0.0 {
        return Err(ModelError::NonPositiveMass {
            link: link.name.clone(),
            mass: m,
        });
    }
    let tensor = Matrix3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5]);
    check_inertia(&link.name, &tensor)?;
    let origin = pose(&i.origin, &format!("inertial origin of `{}`", link.name))?;
    Ok(Some(
        RigidBody {
            mass: m,
            com: Vector3::zeros(),
            inertia: tensor,
        }
        .transformed(&origin),
    ))
}

/// Checks that an inertia tensor is positive definite and physically realisable.
pub fn check_inertia(link: &str, tensor: &Matrix3<f64>) -> Result<(), ModelError> {
    let eig = SymmetricEigen::new(*tensor).eigenvalues;
    let mut e = [eig[0], eig[1], eig[2]];
    e.sort_by(f64::total_cmp);
    if e[0] <= 0.0 {
        return Err(ModelError::InertiaNotPositiveDefinite {
            link: link.to_string(),
            detail: format!("eigenvalues {:.3e}, {:.3e}, {:.3e}", e[0], e[1], e[2]),
        });
    }
    if e[0] + e[1] < e[2] * (1.0 - 1e-9) {
        return Err(ModelError::InertiaNotPositiveDefinite {
            link: link.to_string(),
            detail: format!(
                "principal moments {:.3e} + {:.3e} < {:.3e} violate the triangle inequality",
                e[0], e[1], e[2]
            ),
        });
    }
    Ok(())
}

fn geometries(
    link: &str,
    items: impl Iterator<
        Item = (
            Option<String>,
            urdf_rs::Pose,
            urdf_rs::Geometry,
            Option<[f32; 4]>,
        ),
    >,
) -> Result<Vec<Geometry>, ModelError> {
    items
        .map(|(name, origin, geometry, color)| {
            let what = format!("geometry of link `{link}`");
            Ok(Geometry {
                name,
                origin: pose(&origin, &what)?,
                shape: shape(&geometry, &what)?,
                color,
            })
        })
        .collect()
}

fn convert(robot: &urdf_rs::Robot) -> Result<(Vec<Link>, Vec<Joint>), ModelError> {
    let materials: HashMap<&str, [f32; 4]> = robot
        .materials
        .iter()
        .filter_map(|m| {
            m.color
                .as_ref()
                .map(|c| (m.name.as_str(), c.rgba.0.map(|x| x as f32)))
        })
        .collect();
    let color_of = |m: &Option<urdf_rs::Material>| -> Option<[f32; 4]> {
        let m = m.as_ref()?;
        m.color
            .as_ref()
            .map(|c| c.rgba.0.map(|x| x as f32))
            .or_else(|| materials.get(m.name.as_str()).copied())
    };

    let mut links = Vec::with_capacity(robot.links.len());
    let mut index = HashMap::new();
    for l in &robot.links {
        if index.insert(l.name.clone(), links.len()).is_some() {
            return Err(ModelError::Topology {
                detail: format!("link `{}` is defined twice", l.name),
            });
        }
        links.push(Link {
            name: l.name.clone(),
            inertial: inertial(l)?,
            visuals: geometries(
                &l.name,
                l.visual.iter().map(|v| {
                    (
                        v.name.clone(),
                        v.origin.clone(),
                        v.geometry.clone(),
                        color_of(&v.material),
                    )
                }),
            )?,
            collisions: geometries(
                &l.name,
                l.collision
                    .iter()
                    .map(|c| (c.name.clone(), c.origin.clone(), c.geometry.clone(), None)),
            )?,
        });
    }

    let link_of = |name: &str| {
        index
            .get(name)
            .copied()
            .ok_or_else(|| ModelError::MissingLink {
                name: name.to_string(),
            })
    };
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut joint_names = HashMap::new();
    for j in &robot.joints {
        if joint_names.insert(j.name.clone(), joints.len()).is_some() {
            return Err(ModelError::Topology {
                detail: format!("joint `{}` is defined twice", j.name),
            });
        }
        let kind = match j.joint_type {
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref other => {
                return Err(ModelError::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: format!("{other:?}").to_lowercase(),
                    expected: "fixed, revolute or prismatic".into(),
                });
            }
        };
        let what = format!("joint `{}`", j.name);
        let axis = Vector3::from(finite3(j.axis.xyz.0, &what)?);
        let limit = if kind == JointKind::Fixed {
            None
        } else {
            if axis.norm() < 1e-9 {
                return Err(ModelError::InvalidParameter {
                    name: format!("{what} axis"),
                    detail: "axis has zero length".into(),
                });
            }
            let l = &j.limit;
            let lim = JointLimit {
                lower: l.lower,
                upper: l.upper,
                effort: l.effort,
                velocity: l.velocity,
            };
            if !(lim.lower.is_finite() && lim.upper.is_finite()) || lim.lower >= lim.upper {
                return Err(ModelError::InvalidLimit {
                    joint: j.name.clone(),
                    detail: format!(
                        "lower = {} and upper = {} (a missing <limit> locks the joint at 0)",
                        lim.lower, lim.upper
                    ),
                });
            }
            if !(lim.effort > 0.0 && lim.velocity > 0.0) {
                return Err(ModelError::InvalidLimit {
                    joint: j.name.clone(),
                    detail: format!(
                        "effort = {} and velocity = {} must be positive",
                        lim.effort, lim.velocity
                    ),
                });
            }
            Some(lim)
        };
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            parent: link_of(&j.parent.link)?,
            child: link_of(&j.child.link)?,
            origin: pose(&j.origin, &what)?,
            axis: if kind == JointKind::Fixed {
                axis
            } else {
                axis.normalize()
            },
            limit,
            mimic: None,
        });
    }
    for (k, j) in robot.joints.iter().enumerate() {
        if let Some(m) = &j.mimic {
            let target = *joint_names
                .get(&m.joint)
                .ok_or_else(|| ModelError::MissingJoint {
                    name: m.joint.clone(),
                })?;
            joints[k].mimic = Some(Mimic {
                joint: target,
                multiplier: m.multiplier.unwrap_or(1.0),
                offset: m.offset.unwrap_or(0.0),
            });
        }
    }
    Ok((links, joints))
}

/// Sorts joints parents-first and checks the link graph is a tree rooted at `base_link`.
fn tree_order(links: &[Link], joints: &[Joint], base: usize) -> Result<Vec<usize>, ModelError> {
    let mut parent_joint = vec![None; links.len()];
    for (k, j) in joints.iter().enumerate() {
        if parent_joint[j.child].replace(k).is_some() {
            return Err(ModelError::Topology {
                detail: format!(
                    "link `{}` has more than one parent joint",
                    links[j.child].name
                ),
            });
        }
    }
    if let Some(k) = parent_joint[base] {
        return Err(ModelError::Topology {
            detail: format!(
                "`{BASE_LINK}` must be the root, but joint `{}` has it as child",
                joints[k].name
            ),
        });
    }
    let mut order = Vec::with_capacity(joints.len());
    let mut reached = vec![false; links.len()];
    reached[base] = true;
    let mut frontier = vec![base];
    while let Some(l) = frontier.pop() {
        for (k, j) in joints.iter().enumerate() {
            if j.parent == l {
                if reached[j.child] {
                    return Err(ModelError::Topology {
                        detail: format!("link `{}` closes a loop", links[j.child].name),
                    });
                }
                reached[j.child] = true;
                order.push(k);
                frontier.push(j.child);
            }
        }
    }
    if let Some(l) = reached.iter().position(|r| !r) {
        return Err(ModelError::Topology {
            detail: format!("link `{}` is not connected to `{BASE_LINK}`", links[l].name),
        });
    }
    Ok(order)
}

fn reduce(
    name: String,
    links: Vec<Link>,
    joints: Vec<Joint>,
    data: &RobotData,
    data_path: &Path,
) -> Result<RobotModel, ModelError> {
    let find_link = |n: &str| {
        links
            .iter()
            .position(|l| l.name == n)
            .ok_or_else(|| ModelError::MissingLink {
                name: n.to_string(),
            })
    };
    let find_joint = |n: &str| {
        joints
            .iter()
            .position(|j| j.name == n)
            .ok_or_else(|| ModelError::MissingJoint {
                name: n.to_string(),
            })
    };
    let base = find_link(BASE_LINK)?;
    let ee = find_link(END_EFFECTOR)?;
    let j1 = find_joint(JOINT_1)?;
    let j2 = find_joint(JOINT_2)?;
    for &k in &[j1, j2] {
        if joints[k].kind != JointKind::Revolute {
            return Err(ModelError::UnsupportedJoint {
                joint: joints[k].name.clone(),
                kind: format!("{:?}", joints[k].kind).to_lowercase(),
                expected: "revolute".into(),
            });
        }
    }
    let order = tree_order(&links, &joints, base)?;
    // Reorder joints parents-first, remapping mimic indices.
    let mut remap = vec![0; joints.len()];
    for (new, &old) in order.iter().enumerate() {
        remap[old] = new;
    }
    let mut joints: Vec<Joint> = order.iter().map(|&k| joints[k].clone()).collect();
    for j in &mut joints {
        if let Some(m) = &mut j.mimic {
            m.joint = remap[m.joint];
        }
    }
    let (j1, j2) = (remap[j1], remap[j2]);

    let mut gripper_joints = Vec::new();
    for n in &data.gripper.joints {
        let k = joints
            .iter()
            .position(|j| &j.name == n)
            .ok_or_else(|| ModelError::RobotData {
                path: data_path.to_path_buf(),
                message: format!("gripper joint `{n}` is not in the URDF"),
            })?;
        if joints[k].kind == JointKind::Fixed {
            return Err(ModelError::UnsupportedJoint {
                joint: n.clone(),
                kind: "fixed".into(),
                expected: "prismatic or revolute (gripper)".into(),
            });
        }
        gripper_joints.push(k);
    }

    // Assign bodies and body-frame transforms, parents first.
    let mut link_body = vec![Body::Base; links.len()];
    let mut link_in_body = vec![Transform::identity(); links.len()];
    for (k, j) in joints.iter().enumerate() {
        let parent_body = link_body[j.parent];
        let (body, t) = if k == j1 {
            if parent_body != Body::Base {
                return Err(ModelError::Topology {
                    detail: format!("`{JOINT_1}` must hang from the quadrotor body"),
                });
            }
            (Body::Link1, Transform::identity())
        } else if k == j2 {
            if parent_body != Body::Link1 {
                return Err(ModelError::Topology {
                    detail: format!(
                        "`{JOINT_2}` must follow `{JOINT_1}` (its parent is not link 1)"
                    ),
                });
            }
            (Body::Link2, Transform::identity())
        } else {
            if j.kind != JointKind::Fixed {
                if parent_body != Body::Link2 {
                    return Err(ModelError::Topology {
                        detail: format!(
                            "movable joint `{}` is not below `{JOINT_2}`: only the gripper may add joints",
                            j.name
                        ),
                    });
                }
                if !gripper_joints.contains(&k) {
                    return Err(ModelError::Topology {
                        detail: format!(
                            "movable joint `{}` is not listed in the robot data's gripper joints",
                            j.name
                        ),
                    });
                }
            }
            (
                parent_body,
                link_in_body[j.parent].compose(&j.transform(0.0)),
            )
        };
        link_body[j.child] = body;
        link_in_body[j.child] = t;
    }
    if link_body[ee] != Body::Link2 {
        return Err(ModelError::Topology {
            detail: format!("`{END_EFFECTOR}` must be rigidly attached below `{JOINT_2}`"),
        });
    }
    // end_effector must hang on fixed joints from joint_2's child (not on a finger).
    let mut l = ee;
    while l != joints[j2].child {
        let k = joints
            .iter()
            .position(|j| j.child == l)
            .expect("tree checked: every non-root link has a parent joint");
        if joints[k].kind != JointKind::Fixed {
            return Err(ModelError::Topology {
                detail: format!(
                    "`{END_EFFECTOR}` must not move with joint `{}`",
                    joints[k].name
                ),
            });
        }
        l = joints[k].parent;
    }

    let mut bodies = [RigidBody::zero(); 3];
    for (l, link) in links.iter().enumerate() {
        if let Some(rb) = &link.inertial {
            let slot = match link_body[l] {
                Body::Base => 0,
                Body::Link1 => 1,
                Body::Link2 => 2,
            };
            bodies[slot] = bodies[slot].combined(&rb.transformed(&link_in_body[l]));
        }
    }
    for (b, what) in bodies.iter().zip(["quadrotor body", "link 1", "link 2"]) {
        if b.mass <= 0.0 {
            return Err(ModelError::NonPositiveMass {
                link: what.to_string(),
                mass: b.mass,
            });
        }
    }

    let arm_joint = |k: usize| ArmJoint {
        joint: k,
        origin: link_in_body[joints[k].parent].compose(&joints[k].origin),
        axis: joints[k].axis,
        limit: joints[k].limit.expect("revolute joints carry limits"),
    };
    let arm = [arm_joint(j1), arm_joint(j2)];
    let tool = link_in_body[ee];

    let rotors = RotorSet::from_data(&data.rotors).map_err(|message| ModelError::RobotData {
        path: data_path.to_path_buf(),
        message,
    })?;
    let bad = |message: String| ModelError::RobotData {
        path: data_path.to_path_buf(),
        message,
    };
    if !(data.gravity.is_finite() && data.gravity > 0.0) {
        return Err(bad(format!(
            "gravity must be positive, got {}",
            data.gravity
        )));
    }
    let g = &data.gripper;
    if !(g.servo_torque_max > 0.0 && g.pinion_radius > 0.0) {
        return Err(bad(
            "gripper servo_torque_max and pinion_radius must be positive".into(),
        ));
    }
    if gripper_joints.is_empty() {
        return Err(bad(
            "gripper.joints must name at least one finger joint".into()
        ));
    }
    let w = &data.wind;
    if !(w.area_1 >= 0.0 && w.area_2 >= 0.0 && w.area_1.is_finite() && w.area_2.is_finite()) {
        return Err(bad("wind areas must be non-negative".into()));
    }

    let lengths = Eq6Lengths {
        l0: -arm[0].origin.p.z,
        l1: arm[1].origin.p.norm(),
        l2: tool.p.norm(),
    };
    let model = RobotModel {
        name,
        links,
        joints,
        link_body,
        link_in_body,
        base_link: base,
        end_effector_link: ee,
        arm,
        bodies,
        tool,
        rotors,
        gripper: Gripper {
            joints: gripper_joints,
            servo_torque_max: g.servo_torque_max,
            pinion_radius: g.pinion_radius,
        },
        wind_areas: *w,
        gravity: data.gravity,
        lengths,
        source_dir: None,
        warnings: Vec::new(),
    };
    crate::kinematics::check_eq6(&model)?;
    Ok(model)
}
