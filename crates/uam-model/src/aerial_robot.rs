//! Any aerial robot from its URDF and the robot data file beside it (issue 29): the generic
//! multibody [`Model`] of the URDF tree and the checked [`RotorSet`] of the data file's
//! `[rotors]`, with the hover thrusts at rest. What `uam robot` prints.
//!
//! A rotor gives its pose by `position` (and `axis`, default +z) in the base frame, or by
//! `link = "NAME"`: the hub at that URDF link's origin and the thrust along its z, in the base
//! frame with every coordinate at 0. A rotor link must be the base or welded to it; its own
//! propeller joint (Gazebo-style URDFs give each propeller a revolute or continuous joint: one
//! about the link's own z, with nothing moving below it) is not a coordinate: the loader
//! freezes it at 0, which welds the propeller's mass into its parent. Any other movable joint
//! between the base and a rotor link (an arm joint) is refused, naming the rotor and joint. The gripper's finger joints (`[gripper] joints`, where the file has the table) are
//! frozen at 0 too, as in the paper's model. Every rotor set then passes the one check of every loader of rotors
//! ([`RotorSet::new`], [`RotorSet::hover_at_rest`]).

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;

use crate::error::ModelError;
use crate::multibody::{BASE_BODY, Model, ModelOptions, MultibodyError};
use crate::robot::{Geometry, JointKind, MeshSet, PackagePath};
use crate::robot_data::{
    GripperData, RobotDataError, RotorsData, ServosData, WindAreas, check_rotor,
};
use crate::rotor_set::{Hover, RotorSet, RotorSetError, RotorSpec};

/// The robot data file as the generic loader reads it: the paper robot's schema
/// ([`crate::robot_data::RobotData`]) with only `gravity` and `[rotors]` required (a robot
/// without a gripper or wind areas loads).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AerialRobotData {
    /// Gravitational acceleration (m/s^2), along the world's -z.
    pub gravity: f64,
    /// The rotors, any number.
    pub rotors: RotorsData,
    /// The gripper drive, where the robot has one: its finger joints are frozen at 0.
    #[serde(default)]
    pub gripper: Option<GripperData>,
    /// Wind areas (the wind force of a scene of any robot).
    #[serde(default)]
    pub wind: Option<WindAreas>,
    /// Servo dynamics (not used here).
    #[serde(default)]
    pub servos: Option<ServosData>,
    /// Folders where the URDF's `package://` meshes are searched, relative to this file's
    /// folder ([`crate::robot::PackagePath`]).
    #[serde(default)]
    pub package_paths: Vec<PathBuf>,
}

/// Why a robot is refused by [`AerialRobot::load`].
#[derive(Debug, thiserror::Error)]
pub enum AerialRobotError {
    /// The URDF cannot be read or built into a multibody model.
    #[error(transparent)]
    Model(#[from] MultibodyError),
    /// The robot data file cannot be read or parsed.
    #[error(transparent)]
    Input(#[from] ModelError),
    /// A value of the robot data file is unusable (a rotor's, the gravity).
    #[error("invalid robot data file {path}: {problem}")]
    Data {
        /// The robot data file.
        path: PathBuf,
        /// Which rotor or key, and what is wrong.
        problem: RobotDataError,
    },
    /// A rotor's `link` is not a link of the URDF.
    #[error("invalid robot data file {path}: rotor `{rotor}`: link `{link}` is not in the URDF")]
    MissingRotorLink {
        /// The robot data file.
        path: PathBuf,
        /// The rotor.
        rotor: String,
        /// The link it names.
        link: String,
    },
    /// A rotor's `link` moves relative to the base.
    #[error(
        "invalid robot data file {path}: rotor `{rotor}`: link `{link}` moves relative to the base (joint `{joint}`); a rotor sits on the base or on a link fixed to it"
    )]
    RotorOnMovingLink {
        /// The robot data file.
        path: PathBuf,
        /// The rotor.
        rotor: String,
        /// The link it names.
        link: String,
        /// The moving joint between the base and that link.
        joint: String,
    },
    /// The rotor set is refused (rank, yaw, hover).
    #[error("invalid robot data file {path}: {problem}")]
    Rotors {
        /// The robot data file.
        path: PathBuf,
        /// What is wrong with the rotor set.
        problem: RotorSetError,
    },
}

/// One URDF link's mass.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkMass {
    /// The link's name.
    pub name: String,
    /// Its `<inertial>` mass (kg; 0 for a massless frame).
    pub mass: f64,
}

/// A robot of any tree and rotor layout, loaded and checked.
#[derive(Debug, Clone)]
pub struct AerialRobot {
    /// The multibody model (rotor joints frozen at 0).
    pub model: Model,
    /// The rotors, checked.
    pub rotors: RotorSet,
    /// The hover thrusts at rest ([`RotorSet::hover_at_rest`]).
    pub hover: Hover,
    /// Every URDF link's mass, in file order.
    pub links: Vec<LinkMass>,
    /// Each rotor's inertia about its spin axis (kg m^2, `[rotors] inertia`, the same for every
    /// rotor; 0 for rotors without gyroscopic torque): the rotors' angular momentum
    /// ([`crate::aerial_plant`]).
    pub rotor_inertia: f64,
    /// Every URDF link's collision elements (link frame), in file order: link `l` is the
    /// model's frame `l` (what the engine's colliders are built from).
    pub collisions: Vec<Vec<Geometry>>,
    /// Every URDF link's visual elements (link frame), in file order, indexed as
    /// [`Self::collisions`] (what a recording draws).
    pub visuals: Vec<Vec<Geometry>>,
    /// The triangles of every `<mesh>` the links name, read at load (empty for a robot built
    /// from texts, whose meshes are not read): the engine's hull colliders.
    pub meshes: MeshSet,
    /// The effective areas of the wind force (the robot data file's `[wind]`,
    /// [`crate::wind`]); `None` where it gives none (a scene cannot put wind on the robot).
    pub wind: Option<WindAreas>,
}

impl AerialRobot {
    /// Loads the URDF at `urdf_path` and the robot data file `data_path` (`None`: the file
    /// beside the URDF with its stem, `.toml`), resolves the rotor links and checks the rotor
    /// set against the robot; its meshes are searched with the environment's package path
    /// ([`PackagePath::from_env`]: `ROS_PACKAGE_PATH`), as [`Self::load_with`] says.
    pub fn load(urdf_path: &Path, data_path: Option<&Path>) -> Result<Self, AerialRobotError> {
        Self::load_with(urdf_path, data_path, &PackagePath::from_env(&[]))
    }

    /// [`Self::load`], every `<mesh filename=...>` searched in `packages`, then in the data
    /// file's `package_paths`, then in the URDF's folder ([`crate::robot::resolve_mesh`]), and
    /// required to exist, as the paper's loader requires ([`crate::RobotModel::load_with`]).
    pub fn load_with(
        urdf_path: &Path,
        data_path: Option<&Path>,
        packages: &PackagePath,
    ) -> Result<Self, AerialRobotError> {
        let data_path =
            data_path.map_or_else(|| urdf_path.with_extension("toml"), Path::to_path_buf);
        let urdf = crate::robot::read(urdf_path)?;
        let text = crate::robot::read(&data_path)?;
        Self::build(&urdf, urdf_path, &text, &data_path, Some(packages))
    }

    /// [`Self::load`] from the two files' texts; errors name `urdf_path` and `data_path`.
    /// Meshes are not looked for.
    pub fn from_strs(
        urdf: &str,
        urdf_path: &Path,
        data: &str,
        data_path: &Path,
    ) -> Result<Self, AerialRobotError> {
        Self::build(urdf, urdf_path, data, data_path, None)
    }

    /// The loader; with `packages`, the meshes are checked against the files.
    fn build(
        urdf: &str,
        urdf_path: &Path,
        data: &str,
        data_path: &Path,
        packages: Option<&PackagePath>,
    ) -> Result<Self, AerialRobotError> {
        let bad = |problem: RobotDataError| AerialRobotError::Data {
            path: data_path.to_path_buf(),
            problem,
        };
        let data: AerialRobotData = toml::from_str(data).map_err(|e| ModelError::RobotData {
            path: data_path.to_path_buf(),
            message: crate::robot::toml_error_without_text(data, &e),
        })?;
        if !(data.gravity.is_finite() && data.gravity > 0.0) {
            return Err(bad(RobotDataError::Gravity {
                gravity: data.gravity,
            }));
        }
        data.rotors.check_any_count().map_err(bad)?;
        if let Some(w) = &data.wind {
            w.check().map_err(bad)?;
        }

        let mut rotor_links = Vec::new();
        for r in &data.rotors.rotor {
            if let Some(link) = r.check_pose().map_err(bad)? {
                rotor_links.push(link);
            }
        }
        let (name, links, joints) =
            crate::robot::parse_elements_with_rotor_links(urdf, urdf_path, &rotor_links)?;
        let meshes = match packages {
            Some(packages) => crate::robot::check_meshes(
                &links,
                urdf_path.parent(),
                &packages.then_data_file(data_path, &data.package_paths),
            )?,
            None => MeshSet::default(),
        };
        // The gripper's finger joints, driven by the gripper opening, are not coordinates (as
        // in the paper's model): frozen at 0, closed.
        let mut frozen: Vec<(String, f64)> = Vec::new();
        for name in data.gripper.iter().flat_map(|g| &g.joints) {
            if !joints
                .iter()
                .any(|j| &j.name == name && j.kind != JointKind::Fixed)
            {
                return Err(bad(RobotDataError::UnknownGripperJoint {
                    joint: name.clone(),
                }));
            }
            frozen.push((name.clone(), 0.0));
        }
        // A rotor link's own movable joint is frozen at 0 (its mass welded into its parent).
        for r in &data.rotors.rotor {
            let Some(link) = r.check_pose().map_err(bad)? else {
                continue;
            };
            let Some(l) = links.iter().position(|x| x.name == link) else {
                return Err(AerialRobotError::MissingRotorLink {
                    path: data_path.to_path_buf(),
                    rotor: r.name.clone(),
                    link: link.to_owned(),
                });
            };
            // A propeller's joint: revolute or continuous about the link's own z, nothing
            // moving below it. Any other movable joint stays a coordinate, and the rotor is
            // refused below as one on a moving link.
            let carries_motion = |l: usize| {
                joints
                    .iter()
                    .any(|j| j.parent == l && j.kind != JointKind::Fixed)
            };
            if let Some(j) = joints
                .iter()
                .find(|j| j.child == l && j.kind == JointKind::Revolute)
                && (j.axis.z.abs() - 1.0).abs() < 1e-9
                && !carries_motion(l)
                && !frozen.iter().any(|(n, _)| n == &j.name)
            {
                frozen.push((j.name.clone(), 0.0));
            }
        }
        let options = ModelOptions {
            root: None,
            frozen,
            gravity: data.gravity,
        };
        let model = Model::from_elements(name, &links, &joints, &options)?;

        let (lo, hi) = (data.rotors.thrust_min, data.rotors.thrust_max);
        let mut specs = Vec::with_capacity(data.rotors.rotor.len());
        for r in &data.rotors.rotor {
            let (position, axis) = match r.check_pose().map_err(bad)? {
                Some(link) => {
                    let f = model
                        .frame_index(link)
                        .expect("every URDF link is a frame of the model");
                    let frame = &model.frames()[f];
                    if frame.body != BASE_BODY {
                        return Err(AerialRobotError::RotorOnMovingLink {
                            path: data_path.to_path_buf(),
                            rotor: r.name.clone(),
                            link: link.to_owned(),
                            joint: model.bodies()[frame.body].joint.clone(),
                        });
                    }
                    let p = frame.placement.p;
                    let z = frame.placement.r.column(2).into_owned();
                    // The coefficients' and spin's check, and a unit axis (rounding).
                    let axis = check_rotor(&r.name, p.into(), Some(z.into()), r.k_f, r.k_m, r.spin)
                        .map_err(bad)?;
                    (p, Vector3::from(axis))
                }
                None => {
                    let (p, a) = data.rotors.rotor_pose(r).map_err(bad)?;
                    (Vector3::from(p), Vector3::from(a))
                }
            };
            specs.push(RotorSpec {
                name: r.name.clone(),
                position,
                axis,
                spin: r.spin,
                k_f: r.k_f,
                k_m: r.k_m,
                thrust_min: lo,
                thrust_max: hi,
            });
        }
        let rotors_error = |problem: RotorSetError| AerialRobotError::Rotors {
            path: data_path.to_path_buf(),
            problem,
        };
        let rotors = RotorSet::new(specs).map_err(rotors_error)?;
        let hover = rotors.hover_at_rest(&model).map_err(rotors_error)?;
        let link_masses = links
            .iter()
            .map(|l| LinkMass {
                name: l.name.clone(),
                mass: l.inertial.as_ref().map_or(0.0, |i| i.mass),
            })
            .collect();
        let collisions = links.iter().map(|l| l.collisions.clone()).collect();
        let visuals = links.iter().map(|l| l.visuals.clone()).collect();
        Ok(Self {
            model,
            rotors,
            hover,
            links: link_masses,
            rotor_inertia: data.rotors.inertia,
            collisions,
            visuals,
            meshes,
            wind: data.wind,
        })
    }

    /// Total mass (kg): every link's.
    pub fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }
}
