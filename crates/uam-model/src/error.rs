//! The model crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong while building or evaluating the analytic model.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A file could not be read.
    #[error("cannot read {path}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An input file is not a regular file, or is too large to read ([`crate::input`]).
    #[error("{} {problem}", path.display())]
    InputFile {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: crate::input::InputProblem,
    },
    /// The URDF's elements nest deeper than [`crate::robot::MAX_URDF_DEPTH`] (checked before
    /// it is parsed: the XML parser recurses once per level).
    #[error("invalid URDF {path}: line {line}: elements nest deeper than {limit} levels")]
    UrdfTooDeep {
        /// The file (or `<urdf>`).
        path: PathBuf,
        /// The line of the first element beyond the limit.
        line: usize,
        /// [`crate::robot::MAX_URDF_DEPTH`].
        limit: usize,
    },
    /// The URDF could not be parsed.
    #[error("invalid URDF {path}: {message}")]
    Urdf {
        /// The file (or `<string>`).
        path: PathBuf,
        /// What urdf-rs reported.
        message: String,
    },
    /// The robot data file (rotors, gripper, wind) could not be parsed.
    #[error("invalid robot data file {path}: {message}")]
    RobotData {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line and field where known.
        message: String,
    },
    /// The robot data file parsed but a value is unusable (a rotor, the gravity, the gripper
    /// drive, the wind areas).
    #[error("invalid robot data file {path}: {problem}")]
    InvalidRobotData {
        /// The file.
        path: PathBuf,
        /// Which rotor or key, and what is wrong.
        problem: crate::robot_data::RobotDataError,
    },
    /// The rotors parsed and each is usable, but the set is not: rank below 4, a yaw that
    /// contradicts the spins, or no hover within the thrust limits
    /// ([`crate::rotor_set::RotorSetError`]).
    #[error("invalid robot data file {path}: {problem}")]
    InvalidRotorSet {
        /// The file.
        path: PathBuf,
        /// What is wrong with the rotor set.
        problem: crate::rotor_set::RotorSetError,
    },
    /// A `<mesh filename=...>` names something that is not a mesh file uam reads: not a
    /// regular file (a folder, a FIFO, a device such as `/dev/zero`), or larger than
    /// [`crate::robot::MAX_MESH_BYTES`].
    #[error("link `{link}`: {element} mesh `{filename}` ({}) {problem}", path.display())]
    BadMesh {
        /// The link.
        link: String,
        /// `visual` or `collision`.
        element: &'static str,
        /// The file name as written in the URDF.
        filename: String,
        /// Where it was found.
        path: PathBuf,
        /// What is wrong with it.
        problem: String,
    },
    /// A `<mesh filename=...>` names a file that is not a mesh uam reads: it does not parse as
    /// STL, OBJ or Collada, holds no triangle, has a non-finite vertex, or holds more than
    /// [`crate::robot::MAX_MESH_TRIANGLES`] triangles ([`crate::robot::read_mesh`]).
    #[error("link `{link}`: {element} mesh `{filename}` ({}) {problem}", path.display())]
    InvalidMesh {
        /// The link.
        link: String,
        /// `visual` or `collision`.
        element: &'static str,
        /// The file name as written in the URDF.
        filename: String,
        /// Where it was found.
        path: PathBuf,
        /// What is wrong with its content (boxed: the error stays small).
        problem: Box<crate::robot::MeshProblem>,
    },
    /// A `<mesh filename=...>` of a visual or collision names a file that does not exist.
    #[error("link `{link}`: {element} mesh `{filename}` does not exist (looked for {})", path.display())]
    MissingMesh {
        /// The link.
        link: String,
        /// `visual` or `collision`.
        element: &'static str,
        /// The file name as written in the URDF.
        filename: String,
        /// Where it was looked for (resolved against the URDF's folder).
        path: PathBuf,
    },
    /// A mesh's `package://NAME/...` names a package found in no folder of the package search
    /// path nor in the URDF's folder ([`crate::robot::resolve_mesh`]).
    #[error(
        "package `{package}` (in {uri}) not found in: {} (set --package-path or ROS_PACKAGE_PATH)",
        searched.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(", ")
    )]
    PackageNotFound {
        /// The package's name.
        package: String,
        /// The mesh URI as written in the URDF.
        uri: String,
        /// Every folder searched, in order (the URDF's folder last).
        searched: Vec<PathBuf>,
    },
    /// A link the model needs is missing from the URDF.
    #[error("URDF has no link named `{name}`")]
    MissingLink {
        /// The missing link.
        name: String,
    },
    /// A joint the model needs is missing from the URDF.
    #[error("URDF has no joint named `{name}`")]
    MissingJoint {
        /// The missing joint.
        name: String,
    },
    /// A link (or payload) has a zero, negative or non-finite mass.
    #[error("link `{link}` has non-positive mass {mass} kg")]
    NonPositiveMass {
        /// The link.
        link: String,
        /// Its mass (kg).
        mass: f64,
    },
    /// A link that a moving joint carries (or the root link) has no `<inertial>`: a moving body
    /// needs mass (docs/robot.md).
    #[error(
        "link `{link}` has no <inertial>, but {}: a moving body needs mass",
        carried_by(joint)
    )]
    MasslessLink {
        /// The link.
        link: String,
        /// The revolute or prismatic joint whose child it is (`None` for the root link).
        joint: Option<String>,
    },
    /// A link's inertia tensor is not symmetric positive definite (or violates the triangle
    /// inequality of principal moments).
    #[error("link `{link}` has an inertia tensor that is not positive definite: {detail}")]
    InertiaNotPositiveDefinite {
        /// The link.
        link: String,
        /// Eigenvalues or the violated inequality.
        detail: String,
    },
    /// A joint has a type the model cannot use where it appears.
    #[error("joint `{joint}` has type {kind}, expected {expected}")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
        /// What the model needs there.
        expected: String,
    },
    /// A joint's limits are unusable (lower > upper, a revolute joint locked at lower = upper,
    /// a non-positive effort).
    #[error("joint `{joint}` has invalid limits: {detail}")]
    InvalidLimit {
        /// The joint.
        joint: String,
        /// What is wrong.
        detail: String,
    },
    /// The kinematic tree does not have the expected shape
    /// (base_link -> joint_1 -> joint_2 -> end_effector, gripper joints below joint_2).
    #[error("robot topology does not match the aerial manipulator: {detail}")]
    Topology {
        /// What is wrong.
        detail: String,
    },
    /// The URDF chain does not reproduce paper Eq. 6.
    #[error("URDF chain does not reproduce paper Eq. 6 ({detail})")]
    NotEq6Chain {
        /// Where it deviates.
        detail: String,
    },
    /// A number that must be finite is not (NaN or infinite input).
    #[error("{what} is not finite")]
    NonFinite {
        /// The quantity.
        what: String,
    },
    /// A rotation given to the inverse kinematics is not a proper rotation.
    #[error(
        "rotation is not orthonormal with det +1 (|R^T R - I| = {orthogonality_error:.3e}, det = {det:.6})"
    )]
    NotOrthonormal {
        /// Frobenius norm of `R^T R - I`.
        orthogonality_error: f64,
        /// Determinant.
        det: f64,
    },
    /// The mass matrix could not be factorised (it is not positive definite at this state).
    #[error("mass matrix is not positive definite at the given state")]
    SingularMassMatrix,
    /// An invalid model or scene parameter.
    #[error("invalid parameter `{name}`: {detail}")]
    InvalidParameter {
        /// The parameter.
        name: String,
        /// What is wrong.
        detail: String,
    },
}

/// What makes a link of [`ModelError::MasslessLink`] move.
fn carried_by(joint: &Option<String>) -> String {
    match joint {
        Some(j) => format!("the moving joint `{j}` carries it"),
        None => "it is the root of the tree (the free-flying body)".into(),
    }
}
