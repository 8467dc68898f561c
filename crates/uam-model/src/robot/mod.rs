//! The robot model: the URDF plus its robot data file, checked and reduced to what every
//! algorithm needs (three moving bodies, two arm joints, the tool frame, the rotors).
//!
//! The URDF is the single source: masses, inertias, joint frames and axes all come from it, and
//! the reduction below never adds a number of its own. Fixed-joint children are merged into
//! their parent body; the gripper's finger joints are frozen at their zero position for the
//! 8-DoF model (their links stay available, with their joints, for the engine and the renderer).

mod elements;
mod joint_values;
mod merge;
mod mesh;
mod meshes;
mod package_path;
mod reduction;
mod shared;
mod tree;
mod urdf;
mod xml_scan;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

pub use elements::{Geometry, Joint, JointKind, JointLimit, Link, Mimic, RigidBody, Shape};
pub use merge::{MergedBodies, MergedBody, merge_links};
pub use mesh::{
    MAX_MESH_TRIANGLES, MeshError, MeshProblem, MeshSet, TriangleMesh, parse_mesh, read_mesh,
};
pub use meshes::MAX_MESH_BYTES;
pub(crate) use meshes::check_meshes;
pub use package_path::{PackagePath, ROS_PACKAGE_PATH, resolve_mesh};
pub use shared::SharedRobot;
pub use urdf::check_inertia;

use crate::error::ModelError;
use crate::math::Transform;
use crate::robot_data::{RobotData, WindAreas};
use crate::rotor::RotorSet;
use crate::servo::ServoParams;

/// URDF name of the quadrotor body (root of the tree).
pub const BASE_LINK: &str = "base_link";
/// URDF name of the first arm joint (axis parallel to x_b).
pub const JOINT_1: &str = "joint_1";
/// URDF name of the second arm joint.
pub const JOINT_2: &str = "joint_2";
/// URDF name of the tool frame link.
pub const END_EFFECTOR: &str = "end_effector";
/// The deepest nesting of XML elements a URDF may have (`<robot>` is level 1; the bundled
/// robot's deepest, `<robot><link><visual><geometry><box/>`, is 5). Checked on the text before
/// it is parsed, since the XML parser recurses once per level.
pub const MAX_URDF_DEPTH: usize = 64;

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
    /// The arm joints' servo dynamics (robot data `[servos]`), if given; their speed limits are
    /// the arm joints' URDF `<limit velocity>`.
    pub servos: Option<ServoParams>,
    /// Gravity (m/s^2).
    pub gravity: f64,
    /// Eq. 6 lengths.
    pub lengths: Eq6Lengths,
    /// Folder of the URDF (for meshes), if loaded from a file.
    pub source_dir: Option<PathBuf>,
    /// Where its meshes' `package://` URIs were searched: the loader's folders, then the
    /// robot data file's `package_paths` ([`RobotModel::mesh_path`]).
    pub package_path: PackagePath,
    /// The triangles of every `<mesh>` its links name, read at load ([`MeshSet::of`]; empty
    /// for a model built from texts).
    pub meshes: MeshSet,
    /// What loading found usable but worth telling, one sentence each; the caller prints them.
    pub warnings: Vec<String>,
}

impl RobotModel {
    /// Loads `urdf_path` and the robot data file beside it (same stem, `.toml`), with the
    /// package search path of the environment ([`PackagePath::from_env`]: `ROS_PACKAGE_PATH`);
    /// [`Self::load_with`] names more folders.
    pub fn load(urdf_path: impl AsRef<Path>) -> Result<Self, ModelError> {
        Self::load_with(urdf_path, &PackagePath::from_env(&[]))
    }

    /// Loads `urdf_path` and the robot data file beside it (same stem, `.toml`), searching
    /// `package://` meshes in `packages`, then in the data file's `package_paths`, then in the
    /// URDF's folder ([`resolve_mesh`]). Every `<mesh filename=...>` must name an existing
    /// file, else [`ModelError::PackageNotFound`] or [`ModelError::MissingMesh`], that parses
    /// ([`read_mesh`], else [`ModelError::InvalidMesh`]); its triangles are kept in
    /// [`RobotModel::meshes`].
    pub fn load_with(
        urdf_path: impl AsRef<Path>,
        packages: &PackagePath,
    ) -> Result<Self, ModelError> {
        let urdf_path = urdf_path.as_ref();
        let data_path = urdf_path.with_extension("toml");
        let urdf = read(urdf_path)?;
        let data = read(&data_path)?;
        let (mut model, package_paths) = Self::build(&urdf, urdf_path, &data, &data_path)?;
        model.source_dir = urdf_path.parent().map(Path::to_path_buf);
        model.package_path = packages.then_data_file(&data_path, &package_paths);
        model.meshes = meshes::check_meshes(
            &model.links,
            model.source_dir.as_deref(),
            &model.package_path,
        )?;
        Ok(model)
    }

    /// Where the mesh `filename` of one of its links lies ([`resolve_mesh`] with the URDF's
    /// folder and [`RobotModel::package_path`]).
    pub fn mesh_path(&self, filename: &str) -> Result<PathBuf, ModelError> {
        resolve_mesh(filename, self.source_dir.as_deref(), &self.package_path)
    }

    /// Builds the model from URDF and robot data texts (for tests and embedded robots).
    pub fn from_strs(urdf: &str, data: &str) -> Result<Self, ModelError> {
        Self::build(urdf, Path::new("<urdf>"), data, Path::new("<robot data>")).map(|(m, _)| m)
    }

    fn build(
        urdf: &str,
        urdf_path: &Path,
        data: &str,
        data_path: &Path,
    ) -> Result<(Self, Vec<PathBuf>), ModelError> {
        let robot = parse_urdf(urdf, urdf_path)?;
        // The error's line and message only: toml's own text quotes the offending line, which
        // for a file that is not robot data at all (a `robot` pointing at a secret) would echo
        // its content.
        let data: RobotData = toml::from_str(data).map_err(|e| ModelError::RobotData {
            path: data_path.to_path_buf(),
            message: toml_error_without_text(data, &e),
        })?;
        let (links, joints) = urdf::convert(&robot, urdf::Continuous::Refuse, &[])?;
        let model = reduction::reduce(robot.name.clone(), links, joints, &data, data_path)?;
        // The generic rotor set's check, the one every loader of rotors runs: rank, yaw, hover.
        let invalid = |problem| ModelError::InvalidRotorSet {
            path: data_path.to_path_buf(),
            problem,
        };
        let multibody = crate::multibody::Model::from_robot(
            &model,
            &crate::multibody::Model::paper_options(&model),
        )
        .map_err(|e| ModelError::Topology {
            detail: e.to_string(),
        })?;
        crate::rotor_set::RotorSet::from_data(&data.rotors)
            .and_then(|set| set.hover_at_rest(&multibody))
            .map_err(invalid)?;
        Ok((model, data.package_paths))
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
        let mut range = (f64::NEG_INFINITY, f64::INFINITY);
        for &k in &self.gripper.joints {
            let Some(l) = self.joints[k].limit else {
                continue;
            };
            let (lo, hi) = match self.finger_relation(k) {
                (m, o) if m != 0.0 => {
                    let (a, b) = ((l.lower - o) / m, (l.upper - o) / m);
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

/// The robot shipped in this repository, compiled in: its URDF
/// (`robot/aerial_manipulator.urdf`).
pub const BUNDLED_URDF: &str = include_str!("../../../../robot/aerial_manipulator.urdf");
/// Its robot data file (`robot/aerial_manipulator.toml`).
pub const BUNDLED_DATA: &str = include_str!("../../../../robot/aerial_manipulator.toml");
/// What summaries call the compiled-in robot.
pub const BUNDLED_LABEL: &str = "<bundled>/robot/aerial_manipulator.urdf";

impl RobotModel {
    /// The compiled-in robot ([`BUNDLED_URDF`], [`BUNDLED_DATA`]): usable wherever the
    /// program runs, without the repository's `robot/` folder.
    pub fn bundled() -> Result<Self, ModelError> {
        Self::from_strs(BUNDLED_URDF, BUNDLED_DATA)
    }
}

/// The robot shipped in this repository (`robot/aerial_manipulator.urdf`), located from the
/// crate's source folder. For tests, benchmarks and examples.
pub fn bundled_robot_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot/aerial_manipulator.urdf")
}

/// The URDF text parsed by urdf-rs, its nesting depth checked first.
fn parse_urdf(urdf: &str, urdf_path: &Path) -> Result<urdf_rs::Robot, ModelError> {
    xml_scan::check_depth(urdf, MAX_URDF_DEPTH).map_err(|line| ModelError::UrdfTooDeep {
        path: urdf_path.to_path_buf(),
        line,
        limit: MAX_URDF_DEPTH,
    })?;
    urdf_rs::read_from_string(urdf).map_err(|e| {
        let message = e.to_string();
        ModelError::Urdf {
            path: urdf_path.to_path_buf(),
            // urdf-rs names a malformed vector's value only: add its joint or link.
            message: match xml_scan::locate_bad_vector(urdf, &message) {
                Some(at) => format!("{at}: {message}"),
                None => message,
            },
        }
    })
}

/// The URDF text's name, links and joints (joints in file order), every number checked as for
/// [`RobotModel`], for the generic multibody model ([`crate::multibody`]): any tree, any joint
/// names, no robot data file; a `continuous` joint becomes a [`JointKind::Revolute`] without
/// [`Joint::limit`].
pub fn urdf_elements(urdf: &str) -> Result<(String, Vec<Link>, Vec<Joint>), ModelError> {
    parse_elements(urdf, Path::new("<urdf>"))
}

/// [`urdf_elements`] of a file's text, errors naming `urdf_path`.
pub(crate) fn parse_elements(
    urdf: &str,
    urdf_path: &Path,
) -> Result<(String, Vec<Link>, Vec<Joint>), ModelError> {
    parse_elements_with_rotor_links(urdf, urdf_path, &[])
}

/// [`parse_elements`] for the generic loader of a robot whose rotors sit on `rotor_links`:
/// the `<limit>` of a revolute joint whose child is a rotor link is not read (a propeller
/// joint, frozen by the loader; its [`Joint::limit`] is `None`).
pub(crate) fn parse_elements_with_rotor_links(
    urdf: &str,
    urdf_path: &Path,
    rotor_links: &[&str],
) -> Result<(String, Vec<Link>, Vec<Joint>), ModelError> {
    let robot = parse_urdf(urdf, urdf_path)?;
    let (links, joints) = urdf::convert(&robot, urdf::Continuous::Unlimited, rotor_links)?;
    Ok((robot.name, links, joints))
}

/// Reads a robot input file (size-capped, regular files only) as text.
pub(crate) fn read(path: &Path) -> Result<String, ModelError> {
    crate::input::read_text(path).map_err(|problem| match problem {
        crate::input::InputProblem::Io(source) => ModelError::Io {
            path: path.to_path_buf(),
            source,
        },
        problem => ModelError::InputFile {
            path: path.to_path_buf(),
            problem,
        },
    })
}

/// A TOML parse error as its line, the bare key of that line (when it is one: letters, digits,
/// `_` and `-`) and the parser's message, without the quoted source line that toml's own text
/// carries.
pub(crate) fn toml_error_without_text(data: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim_end();
    let Some(span) = e.span() else {
        return message.to_string();
    };
    let at = span.start.min(data.len());
    let bytes = data.as_bytes();
    let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
    let start = bytes[..at]
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let end = bytes[at..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |i| at + i);
    let text = String::from_utf8_lossy(&bytes[start..end]);
    let key = text.split_once('=').map(|(k, _)| k.trim()).filter(|k| {
        !k.is_empty()
            && k.len() <= 64
            && k.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
    });
    match key {
        Some(k) => format!("line {line}, key `{k}`: {message}"),
        None => format!("line {line}: {message}"),
    }
}
