//! What can go wrong while building or evaluating a multibody [`super::Model`].

use crate::error::ModelError;

/// A multibody model that cannot be built, or an evaluation that has no answer.
#[derive(Debug, thiserror::Error)]
pub enum MultibodyError {
    /// The URDF could not be read or parsed, or one of its numbers is unusable.
    #[error(transparent)]
    Robot(#[from] ModelError),
    /// The root link named in the options is not in the URDF.
    #[error("root link `{name}` is not in the URDF")]
    UnknownRoot {
        /// The name given.
        name: String,
    },
    /// No single link is the root (every link a joint's child, or several links nobody's).
    #[error(
        "the URDF has {roots} root links (links that are no joint's child); name one as the root"
    )]
    AmbiguousRoot {
        /// How many links are no joint's child.
        roots: usize,
    },
    /// A joint asked to be frozen is not a movable joint of the URDF.
    #[error("frozen joint `{name}` is not a revolute, continuous or prismatic joint of the URDF")]
    UnknownFrozenJoint {
        /// The name given.
        name: String,
    },
    /// A frozen joint's value is not finite.
    #[error("frozen joint `{name}`: value {value} is not finite")]
    NonFiniteFrozenValue {
        /// The joint.
        name: String,
        /// The value given (rad or m).
        value: f64,
    },
    /// Mimic relations that lead back to themselves.
    #[error("joint `{joint}` mimics itself through a chain of <mimic> relations")]
    MimicLoop {
        /// A joint of the loop.
        joint: String,
    },
    /// A frame's name is taken.
    #[error("frame `{name}` already exists")]
    DuplicateFrame {
        /// The name.
        name: String,
    },
    /// The gravity is not finite.
    #[error("gravity {value} m/s^2 is not finite")]
    NonFiniteGravity {
        /// The value given.
        value: f64,
    },
    /// The mass matrix is not positive definite at the state (a massless subtree moved by a
    /// coordinate, or numbers that are not finite): forward dynamics has no answer.
    #[error("the mass matrix is not positive definite")]
    SingularMassMatrix,
}
