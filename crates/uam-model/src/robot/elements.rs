//! The URDF's elements as the model holds them: links with their mass properties and
//! geometry, joints with their frames, axes, limits and mimic relations.

use nalgebra::{Matrix3, Vector3};

use crate::math::{Transform, axis_angle};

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
    /// Limits (movable joints only; `None` also for a `continuous` joint, which only
    /// [`super::urdf_elements`] reads, as a revolute one).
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
