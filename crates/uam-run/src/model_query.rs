//! `uam model` and `uam fk` on any robot: the paper's closed forms where the robot is the
//! paper's arm chain (the fast path, and today's numbers), the generic multibody model
//! ([`uam_model::multibody`]) for any other URDF tree. Either way the answer names the
//! coordinates it is given in and which of the two answered.

use std::path::Path;

use anyhow::{Context, anyhow, bail};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use uam_model::RobotModel;
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::euler_zyx;
use uam_model::multibody::{self, Model, ModelOptions};
use uam_model::robot::PackagePath;

use crate::queries::{self, PointPayload, finite_input, finite_result};

/// A robot loaded for a model query.
pub struct QueryRobot {
    /// The paper's arm chain, where the robot is one: the closed forms answer.
    pub paper: Option<RobotModel>,
    /// Why the paper's loader refused the robot (so the generic model answers), if it did.
    pub closed_form_refused: Option<String>,
    /// The generic multibody model: its coordinates name the inputs, and it answers where
    /// `paper` is `None`.
    pub model: Model,
}

impl QueryRobot {
    /// `"closed-form"` or `"multibody"`: which model answers.
    pub fn method(&self) -> &'static str {
        if self.paper.is_some() {
            "closed-form"
        } else {
            "multibody"
        }
    }

    /// The coordinates' names, in order.
    pub fn coordinates(&self) -> &[String] {
        self.model.coordinates().names()
    }

    /// Refuses `values` unless it has one value per coordinate, naming `arg` (with the values,
    /// for a command-line option `--...`) and the coordinates; then refuses a non-finite value.
    pub fn check_len(&self, arg: &str, values: &[f64]) -> anyhow::Result<()> {
        let names = self.coordinates();
        if values.len() != names.len() {
            // A command-line option is named with the value given, as clap names its own.
            let given = if arg.starts_with("--") {
                let v: Vec<String> = values.iter().map(f64::to_string).collect();
                format!("{arg} {}", v.join(","))
            } else {
                arg.to_owned()
            };
            bail!(
                "{given}: expected {} values, one per coordinate of robot `{}` ({}), got {}",
                names.len(),
                self.model.name(),
                names.join(", "),
                values.len()
            );
        }
        finite_input(arg.trim_start_matches('-'), values)
    }
}

/// Loads the robot at `path` (`None`: the default robot, the paper's) with the robot data
/// file `data` (`None`: the URDF's path with `.toml`, where it exists). Without `data` the
/// paper's loader is tried first; where it refuses the robot (or `data` is given), the generic
/// model is built: with a robot data file through [`AerialRobot::load`] (rotor and gripper
/// joints frozen, the rotors checked), without one from the URDF alone (every movable joint a
/// coordinate, gravity 9.81 m/s^2). The generic model answers only where the paper loader's
/// refusal says the robot is another robot (another tree, joint kinds or names, robot data
/// format, no robot data file); a fault of the files (an unreadable or malformed URDF, a bad
/// mesh, bad inertia or limits) is reported as the paper loader gives it, and an error of the
/// generic loader as that loader gives it. Either loader searches the meshes' `package://`
/// URIs in `packages`, then in the robot data file's `package_paths`, then in the URDF's
/// folder ([`uam_model::robot::resolve_mesh`]).
pub fn load(
    path: Option<&Path>,
    data: Option<&Path>,
    packages: &PackagePath,
) -> anyhow::Result<QueryRobot> {
    if let Some(d) = data {
        let p = path.ok_or_else(|| anyhow!("--data {}: needs --robot", d.display()))?;
        let model = AerialRobot::load_with(p, Some(d), packages)
            .with_context(|| format!("--robot {} --data {}", p.display(), d.display()))?
            .model;
        return Ok(QueryRobot {
            paper: None,
            closed_form_refused: Some("--data given: the generic model answers".into()),
            model,
        });
    }
    let paper = match path {
        None => Ok(crate::simulate::default_robot()?.0),
        Some(p) => RobotModel::load_with(p, packages),
    };
    match paper {
        Ok(robot) => {
            let model = Model::from_robot(&robot, &Model::paper_options(&robot))
                .context("the paper robot's multibody model")?;
            Ok(QueryRobot {
                paper: Some(robot),
                closed_form_refused: None,
                model,
            })
        }
        Err(refused) if !is_another_robot(&refused, path) => {
            let p = path.expect("the default robot is the paper's");
            Err(anyhow::Error::from(refused).context(format!("--robot {}", p.display())))
        }
        Err(refused) => {
            let p = path.expect("the default robot is the paper's");
            let data = p.with_extension("toml");
            let model = if data.exists() {
                AerialRobot::load_with(p, None, packages)
                    .with_context(|| format!("--robot {}", p.display()))?
                    .model
            } else {
                Model::from_urdf_file_with(p, &ModelOptions::default(), packages)
                    .with_context(|| format!("--robot {}", p.display()))?
            };
            Ok(QueryRobot {
                paper: None,
                closed_form_refused: Some(refused.to_string()),
                model,
            })
        }
    }
}

/// A robot for the engine's check (`uam validate-dynamics`): the paper's, or any other robot
/// with its rotors.
pub enum EngineRobot {
    /// The paper's robot (its closed forms and its own engine world answer).
    Paper(Box<RobotModel>),
    /// Any other robot: the generic multibody model and its rotors.
    Aerial {
        /// The robot.
        robot: Box<AerialRobot>,
        /// Why the paper's loader was not used (its refusal, or `--data` given).
        closed_form_refused: String,
    },
}

/// Loads the robot at `path` (`None`: the default robot, the paper's) for the engine's check,
/// choosing as [`load`] does: with `data`, or where the paper loader's refusal says the robot
/// is another robot, the generic loader ([`AerialRobot::load_with`]) with the robot data file
/// `data` (`None`: the URDF's path with `.toml`, which must exist: the engine needs the
/// rotors); any other refusal is reported as the paper loader gives it.
pub fn load_engine_robot(
    path: Option<&Path>,
    data: Option<&Path>,
    packages: &PackagePath,
) -> anyhow::Result<EngineRobot> {
    if let Some(d) = data {
        let p = path.ok_or_else(|| anyhow!("--data {}: needs --robot", d.display()))?;
        let robot = AerialRobot::load_with(p, Some(d), packages)
            .with_context(|| format!("--robot {} --data {}", p.display(), d.display()))?;
        return Ok(EngineRobot::Aerial {
            robot: Box::new(robot),
            closed_form_refused: "--data given: the generic model answers".into(),
        });
    }
    let Some(p) = path else {
        return Ok(EngineRobot::Paper(Box::new(
            crate::simulate::default_robot()?.0,
        )));
    };
    match RobotModel::load_with(p, packages) {
        Ok(robot) => Ok(EngineRobot::Paper(Box::new(robot))),
        Err(refused) if !is_another_robot(&refused, path) => {
            Err(anyhow::Error::from(refused).context(format!("--robot {}", p.display())))
        }
        Err(refused) => {
            let data = p.with_extension("toml");
            if !data.exists() {
                bail!(
                    "--robot {}: no robot data file {} (the engine needs the robot's rotors); \
                     name one with --data FILE",
                    p.display(),
                    data.display()
                );
            }
            let robot = AerialRobot::load_with(p, None, packages)
                .with_context(|| format!("--robot {}", p.display()))?;
            Ok(EngineRobot::Aerial {
                robot: Box::new(robot),
                closed_form_refused: refused.to_string(),
            })
        }
    }
}

/// `M(q)`, `C(q, q_dot) q_dot` and `G(q)`, with the method that computed them.
pub struct Terms {
    /// `"closed-form"` or `"multibody"`.
    pub method: &'static str,
    /// The mass matrix (n x n).
    pub mass_matrix: DMatrix<f64>,
    /// `C(q, q_dot) q_dot` (n).
    pub coriolis: DVector<f64>,
    /// `G(q)` (n).
    pub gravity: DVector<f64>,
}

/// A link's world pose, with the method that computed it.
pub struct Pose {
    /// `"closed-form"` or `"multibody"`.
    pub method: &'static str,
    /// Position (m, world).
    pub position: Vector3<f64>,
    /// Rotation (world <- link).
    pub rotation: Matrix3<f64>,
    /// Its ZYX Euler angles `[psi, theta, phi]` (rad).
    pub euler_zyx: [f64; 3],
}

/// `M`, `C q_dot` and `G` of `r` at `(q, q_dot)`: the closed form (with the point `payload`,
/// if any) on the paper's chain, the generic model elsewhere (where a payload is refused).
/// `q` and `q_dot` are checked first (one value per coordinate, finite), named in errors by
/// `names` (the CLI's `["--q", "--qd"]`, Python's `["q", "qd"]`).
pub fn dynamics(
    r: &QueryRobot,
    q: &[f64],
    qd: &[f64],
    payload: Option<PointPayload>,
    names: [&str; 2],
) -> anyhow::Result<Terms> {
    r.check_len(names[0], q)?;
    r.check_len(names[1], qd)?;
    if let Some(robot) = &r.paper {
        let d =
            queries::dynamics_model(robot, payload).map_err(|e| anyhow!("--payload-mass: {e}"))?;
        let t = queries::terms(&d, &eight(q), &eight(qd))?;
        return Ok(Terms {
            method: r.method(),
            mass_matrix: DMatrix::from_column_slice(8, 8, t.mass_matrix.as_slice()),
            coriolis: DVector::from_column_slice(t.coriolis.as_slice()),
            gravity: DVector::from_column_slice(t.gravity.as_slice()),
        });
    }
    if payload.is_some_and(|(m, _)| m != 0.0) {
        bail!(
            "--payload-mass: a point payload is modelled only on the paper's arm chain; \
             robot `{}` is not it",
            r.model.name()
        );
    }
    let model = &r.model;
    let mut data = model.data();
    // M and `C q_dot + G` on one kinematic pass; G, printed apart, needs its own.
    let (m, nle) = multibody::crba_and_nonlinear_effects(model, &mut data, q, qd);
    let (m, nle) = (m.clone(), nle.clone());
    let g = multibody::gravity_forces(model, &mut data, q).clone();
    let c = &nle - &g;
    finite_result("mass_matrix", m.as_slice())?;
    finite_result("coriolis", c.as_slice())?;
    finite_result("gravity", g.as_slice())?;
    Ok(Terms {
        method: "multibody",
        mass_matrix: m,
        coriolis: c,
        gravity: g,
    })
}

/// The world pose at `q` of the link `frame` (the generic model), or without one of the paper
/// chain's end effector (the closed form; refused on any other robot, which has no default
/// tool frame). An unknown link is refused with the robot's link names. `q` is checked first,
/// named `q_name` in errors.
pub fn pose(r: &QueryRobot, q: &[f64], frame: Option<&str>, q_name: &str) -> anyhow::Result<Pose> {
    r.check_len(q_name, q)?;
    let model = &r.model;
    let Some(frame) = frame else {
        let Some(robot) = &r.paper else {
            bail!(
                "--frame: robot `{}` is not the paper's arm chain, so it has no default tool \
                 frame; name one of its links",
                model.name()
            );
        };
        let p = queries::fk(robot, &eight(q))?;
        return Ok(Pose {
            method: "closed-form",
            position: p.position,
            rotation: p.rotation,
            euler_zyx: p.euler_zyx,
        });
    };
    let f = frame_index(r, frame)?;
    let mut data = model.data();
    multibody::forward_kinematics(model, &mut data, q);
    let t = multibody::frame_placement(model, &data, f);
    let euler = euler_zyx(&t.r);
    finite_result("position", t.p.as_slice())?;
    finite_result("rotation", t.r.as_slice())?;
    finite_result("euler_zyx", &euler)?;
    Ok(Pose {
        method: "multibody",
        position: t.p,
        rotation: t.r,
        euler_zyx: euler,
    })
}

/// The index of the link `frame` in `r`'s model; an unknown link is refused with the robot's
/// link names.
fn frame_index(r: &QueryRobot, frame: &str) -> anyhow::Result<usize> {
    let model = &r.model;
    model.frame_index(frame).ok_or_else(|| {
        let names: Vec<&str> = model.frames().iter().map(|f| f.name.as_str()).collect();
        anyhow!(
            "--frame `{frame}`: robot `{}` has no such link (its links: {})",
            model.name(),
            names.join(", ")
        )
    })
}

/// The link `frame`'s Jacobian at `q` (6 x n, the generic model on every robot, which equals
/// the closed form on the paper's chain): column `i` maps coordinate `i`'s rate (`q_dot`, the
/// Euler angles' plain time derivatives) to the link origin's velocity (rows 0-2, m/s) and the
/// link's angular velocity (rows 3-5, rad/s), both in world axes
/// ([`multibody::frame_jacobian`]). `q` is checked first, named `q_name` in errors; an unknown
/// link is refused with the robot's link names.
pub fn jacobian(
    r: &QueryRobot,
    q: &[f64],
    frame: &str,
    q_name: &str,
) -> anyhow::Result<DMatrix<f64>> {
    r.check_len(q_name, q)?;
    let f = frame_index(r, frame)?;
    let model = &r.model;
    let j = multibody::frame_jacobian(model, &mut model.data(), q, f).clone();
    finite_result("jacobian", j.as_slice())?;
    Ok(j)
}

/// The forward dynamics `q_ddot = M^-1 (tau - C q_dot - G)` at `(q, q_dot)` under the
/// generalized forces `tau` (one per coordinate: N along x, y, z, N m conjugate to the Euler
/// angles and the revolute joints, N along the prismatic ones), the generic model on every
/// robot ([`multibody::forward_dynamics`]). `q`, `q_dot` and `tau` are checked first, named in
/// errors by `names` (Python's `["q", "qd", "tau"]`).
pub fn forward_dynamics(
    r: &QueryRobot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    names: [&str; 3],
) -> anyhow::Result<DVector<f64>> {
    r.check_len(names[0], q)?;
    r.check_len(names[1], qd)?;
    r.check_len(names[2], tau)?;
    let model = &r.model;
    let qdd = multibody::forward_dynamics(model, &mut model.data(), q, qd, tau)
        .with_context(|| format!("robot `{}`", model.name()))?
        .clone();
    finite_result("q_ddot", qdd.as_slice())?;
    Ok(qdd)
}

/// The paper's eight values (checked to be eight by [`QueryRobot::check_len`]).
fn eight(v: &[f64]) -> [f64; 8] {
    std::array::from_fn(|i| v[i])
}

/// The numerical inverse kinematics' answer ([`multibody::inverse_kinematics`]).
pub struct NumericalIk {
    /// The coordinates held at the posture's values, by name.
    pub held: Vec<String>,
    /// The distinct converged solutions, nearest the posture first; where none converged, the
    /// best attempt alone.
    pub solutions: Vec<multibody::IkSolution>,
}

/// The link `frame`'s world pose `pose = [x, y, z, psi, theta, phi]` (m, rad; `R = Rz Ry Rx`)
/// by the numerical inverse kinematics from `posture` (one value per coordinate; `None`: all
/// zero but `z` = the target's height), the coordinates named in `hold` kept at the posture's
/// values. Every name, the posture and the pose are checked first.
pub fn numerical_ik(
    r: &QueryRobot,
    frame: &str,
    pose: &[f64; 6],
    posture: Option<&[f64]>,
    hold: &[String],
) -> anyhow::Result<NumericalIk> {
    finite_input("pose", pose)?;
    let model = &r.model;
    let f = frame_index(r, frame)?;
    let mut held = Vec::new();
    for name in hold {
        let Some(i) = model.coordinates().index(name) else {
            bail!(
                "--hold `{name}`: robot `{}` has no such coordinate (its coordinates: {})",
                model.name(),
                r.coordinates().join(", ")
            );
        };
        held.push(i);
    }
    let posture = match posture {
        Some(p) => {
            r.check_len("--posture", p)?;
            p.to_vec()
        }
        None => {
            let mut p = vec![0.0; model.nv()];
            p[2] = pose[2];
            p
        }
    };
    let target = uam_model::math::Transform {
        r: uam_model::math::rotation_zyx(pose[3], pose[4], pose[5]),
        p: Vector3::new(pose[0], pose[1], pose[2]),
    };
    let options = multibody::IkOptions {
        held,
        ..multibody::IkOptions::default()
    };
    let solutions =
        multibody::inverse_kinematics(model, &mut model.data(), f, &target, &posture, &options);
    for s in &solutions {
        finite_result("q", &s.q)?;
    }
    Ok(NumericalIk {
        held: hold.to_vec(),
        solutions,
    })
}

/// Whether the paper loader's refusal `e` of the URDF at `path` says the robot is another
/// robot (another tree, joint kinds, link names or robot data format; a missing robot data
/// file), which the generic model then answers, rather than a fault of the files themselves
/// (unreadable or malformed URDF, a bad mesh, bad inertia or limits), which is reported as is.
fn is_another_robot(e: &uam_model::ModelError, path: Option<&Path>) -> bool {
    use uam_model::ModelError as E;
    match e {
        E::Topology { .. }
        | E::NotEq6Chain { .. }
        | E::UnsupportedJoint { .. }
        | E::MissingLink { .. }
        | E::MissingJoint { .. }
        | E::NonPositiveMass { .. }
        | E::MasslessLink { .. }
        | E::RobotData { .. }
        | E::InvalidRobotData { .. }
        | E::InvalidRotorSet { .. } => true,
        // The robot data file is missing: the URDF alone answers.
        E::Io { path: p, .. } => path.is_some_and(|u| p != u),
        _ => false,
    }
}
