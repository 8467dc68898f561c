//! The generalized coordinates by name: uam's convention, generalized to any tree.

/// The names of a model's generalized coordinates `q` (and of the velocities `q_dot`, their
/// plain time derivatives, and of the generalized forces conjugate to them), in order:
///
/// - `x`, `y`, `z`: the root link's origin in the world (m), world z up;
/// - `psi`, `theta`, `phi`: its ZYX Euler angles (rad), `R = Rz(psi) Ry(theta) Rx(phi)`
///   (yaw, pitch, roll); their rates are Euler rates, not the body twist;
/// - then one per moving URDF joint that is neither frozen nor a mimic, named by that joint
///   (rad for revolute and continuous, m for prismatic), in URDF file order (a joint listed
///   before its parent link's joint comes after it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coordinates {
    names: Vec<String>,
}

impl Coordinates {
    /// The floating base's six coordinates.
    pub const BASE: [&'static str; 6] = ["x", "y", "z", "psi", "theta", "phi"];

    pub(super) fn new(names: Vec<String>) -> Self {
        Self { names }
    }

    /// Number of coordinates.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Never: the base's six are always there.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Every name, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The joints' names (the coordinates after the base's six), in order.
    pub fn joints(&self) -> &[String] {
        &self.names[6..]
    }

    /// Index of the coordinate called `name` (a base coordinate or a URDF joint).
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}
