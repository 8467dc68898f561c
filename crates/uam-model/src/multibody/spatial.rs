//! The spatial algebra the algorithms share (Featherstone's, in Pinocchio's conventions):
//! motions (twists) and forces (wrenches) as pairs of 3-vectors expressed in one frame at its
//! origin, moved between frames by a [`Transform`], and a rigid body's inertia acting on them.
//! Everything is a stack value: no algorithm allocates.

use nalgebra::{Matrix3, Vector3};

use crate::math::Transform;
use crate::robot::RigidBody;

/// A spatial motion (a twist or a spatial acceleration) in some frame F: the angular part and
/// the linear part of the point of the body at F's origin, both in F's axes (rad/s, m/s or
/// their rates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Angular part (rad/s, or rad/s^2).
    pub angular: Vector3<f64>,
    /// Linear part at F's origin (m/s, or m/s^2).
    pub linear: Vector3<f64>,
}

/// A spatial force (a wrench or a momentum) in some frame F: the force and the moment about
/// F's origin, both in F's axes (N, N m, or their momenta).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Force {
    /// Force (N).
    pub force: Vector3<f64>,
    /// Moment about F's origin (N m).
    pub moment: Vector3<f64>,
}

impl Motion {
    /// The zero motion.
    #[inline]
    pub fn zero() -> Self {
        Self {
            angular: Vector3::zeros(),
            linear: Vector3::zeros(),
        }
    }

    /// The same motion seen from `x`'s parent frame (`x` maps the child frame F to it).
    #[inline]
    pub fn to_parent(&self, x: &Transform) -> Self {
        let angular = x.r * self.angular;
        Self {
            angular,
            linear: x.r * self.linear + x.p.cross(&angular),
        }
    }

    /// The same motion seen from `x`'s child frame (`self` is in `x`'s parent frame).
    #[inline]
    pub fn to_child(&self, x: &Transform) -> Self {
        let rt = x.r.transpose();
        Self {
            angular: rt * self.angular,
            linear: rt * (self.linear - x.p.cross(&self.angular)),
        }
    }

    /// The motion cross product `self x m` (the rate of `m` carried by the motion `self`).
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.angular.cross(&m.angular),
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        }
    }

    /// The force cross product `self x* f` (the rate of `f` carried by the motion `self`).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            force: self.angular.cross(&f.force),
            moment: self.angular.cross(&f.moment) + self.linear.cross(&f.force),
        }
    }

    /// The power `self . f` of a force on this motion (W, or the scalar product).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(&f.moment) + self.linear.dot(&f.force)
    }

    /// `self * s`.
    #[inline]
    pub fn scaled(&self, s: f64) -> Motion {
        Motion {
            angular: self.angular * s,
            linear: self.linear * s,
        }
    }

    /// `self + m`.
    #[inline]
    pub fn plus(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.angular + m.angular,
            linear: self.linear + m.linear,
        }
    }

    /// The linear velocity (m/s, F's axes) of the point `p` (m, in F) moving with this twist.
    #[inline]
    pub fn point_velocity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.linear + self.angular.cross(p)
    }
}

impl Force {
    /// The zero force.
    #[inline]
    pub fn zero() -> Self {
        Self {
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
        }
    }

    /// The same force seen from `x`'s parent frame (`x` maps the child frame F to it).
    #[inline]
    pub fn to_parent(&self, x: &Transform) -> Self {
        let force = x.r * self.force;
        Self {
            force,
            moment: x.r * self.moment + x.p.cross(&force),
        }
    }

    /// `self + f`.
    #[inline]
    pub fn plus(&self, f: &Force) -> Force {
        Force {
            force: self.force + f.force,
            moment: self.moment + f.moment,
        }
    }
}

/// The momentum `I v` (kg m/s, kg m^2/s, frame F) of a body with mass properties `body` (frame
/// F) moving with the twist `v` (frame F): `h = m (v + w x c)`, `n = I_c w + c x h`.
#[inline]
pub fn momentum(body: &RigidBody, v: &Motion) -> Force {
    let force = (v.linear + v.angular.cross(&body.com)) * body.mass;
    Force {
        force,
        moment: body.inertia * v.angular + body.com.cross(&force),
    }
}

/// A rigid body's (or a composite's) spatial inertia about the origin of the frame F it is
/// expressed in: its mass (kg), first moment `h = m c` (kg m, F) and rotational inertia about
/// F's origin (kg m^2, F's axes). In one frame, composites are sums (the CRBA's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Inertia {
    mass: f64,
    first_moment: Vector3<f64>,
    rotational: Matrix3<f64>,
}

impl Inertia {
    /// No mass.
    pub(crate) fn zero() -> Self {
        Self {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// `body` (mass properties in `x`'s child frame) in `x`'s parent frame, about its origin:
    /// `c' = x c`, `I_o = R I_c R^T + m (|c'|^2 1 - c' c'^T)` (parallel axes).
    pub(crate) fn of(body: &RigidBody, x: &Transform) -> Self {
        let c = x.apply(&body.com);
        let m = body.mass;
        let shift = Matrix3::from_diagonal_element(c.norm_squared()) - c * c.transpose();
        Self {
            mass: m,
            first_moment: c * m,
            rotational: x.r * body.inertia * x.r.transpose() + shift * m,
        }
    }

    /// Adds `other` (expressed in the same frame).
    pub(crate) fn add(&mut self, other: &Inertia) {
        self.mass += other.mass;
        self.first_moment += other.first_moment;
        self.rotational += other.rotational;
    }

    /// Mass (kg).
    pub(crate) fn mass(&self) -> f64 {
        self.mass
    }

    /// The momentum `I v` (frame F) of the twist `v` (frame F): `f = m v + w x h`,
    /// `n = I_o w + h x v`.
    pub(crate) fn momentum(&self, v: &Motion) -> Force {
        Force {
            force: v.linear * self.mass + v.angular.cross(&self.first_moment),
            moment: self.rotational * v.angular + self.first_moment.cross(&v.linear),
        }
    }
}
