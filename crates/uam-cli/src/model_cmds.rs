//! `uam fk`, `uam ik`, `uam model`: the analytic model from the command line, JSON on stdout.
//! `uam fk` and `uam model` take any URDF ([`uam_run::model_query`]): the paper's closed forms
//! on its arm chain, the generic multibody model on any other tree; `uam ik` is the paper
//! chain's closed form.

use serde_json::{Value, json};
use uam_run::{model_query, queries};

use crate::args::{RobotArg, list};

/// `uam fk`: forward kinematics of the end effector (or of any link).
#[derive(Debug, clap::Args)]
pub(crate) struct FkArgs {
    /// Generalized coordinates, one per coordinate of the robot (m, rad): x,y,z,psi,theta,phi,
    /// then its joints (the paper's robot: theta1,theta2); `uam robot URDF` lists them.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = numbers)]
    q: Numbers,
    /// The link whose pose is printed (any URDF link); default: the paper chain's end effector
    /// (required on any other robot).
    #[arg(long, value_name = "LINK")]
    frame: Option<String>,
    /// The robot data file of `--robot` (rotors, gripper, gravity; default: the URDF's path with
    /// `.toml` where it exists); given, the generic multibody model answers.
    #[arg(long, value_name = "FILE", requires = "robot")]
    data: Option<std::path::PathBuf>,
    #[command(flatten)]
    robot: RobotArg,
}

/// `uam ik`: every analytic inverse-kinematics solution (phi = theta = 0) on the paper's arm
/// chain; the numerical one (damped least squares within the joint limits) of any link on any
/// robot.
#[derive(Debug, clap::Args)]
pub(crate) struct IkArgs {
    /// End-effector pose xe,ye,ze,psi_e,theta_e,phi_e (m, rad; R_e = Rz Ry Rx).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = list::<6>)]
    pose: [f64; 6],
    /// Exit 1 (after printing the solutions) when no solution lies within the joint limits
    /// (the numerical solver: when it did not converge).
    #[arg(long)]
    require_within_limits: bool,
    /// The link whose pose is asked: the numerical solver answers (required on a robot that is
    /// not the paper's arm chain).
    #[arg(long, value_name = "LINK")]
    frame: Option<String>,
    /// The numerical solver's starting posture, one value per coordinate; the nearest
    /// solution to it comes first (default: all zero but z, the pose's height).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = numbers,
          requires = "frame")]
    posture: Option<Numbers>,
    /// Coordinates the numerical solver keeps at the posture's values (default `theta,phi`:
    /// the level hover of a multirotor whose rotors are parallel; `none` on a fully actuated
    /// one).
    #[arg(
        long,
        value_name = "NAMES",
        default_value = "theta,phi",
        requires = "frame"
    )]
    hold: String,
    /// The robot data file of `--robot` (see `uam model --help`).
    #[arg(long, value_name = "FILE", requires = "robot")]
    data: Option<std::path::PathBuf>,
    #[command(flatten)]
    robot: RobotArg,
}

/// `uam model`: M(q), C(q, qd) qd and G(q).
#[derive(Debug, clap::Args)]
pub(crate) struct ModelArgs {
    /// Generalized coordinates (m, rad), one per coordinate of the robot (the paper's: 8).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = numbers)]
    q: Numbers,
    /// Generalized velocities (m/s, rad/s), one per coordinate.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = numbers)]
    qd: Numbers,
    /// The robot data file of `--robot` (rotors, gripper, gravity; default: the URDF's path with
    /// `.toml` where it exists); given, the generic multibody model answers.
    #[arg(long, value_name = "FILE", requires = "robot")]
    data: Option<std::path::PathBuf>,
    /// Payload held at the end effector, as a point mass (kg; the paper's arm chain only).
    #[arg(long, value_name = "KG", allow_hyphen_values = true, value_parser = crate::args::finite)]
    payload_mass: Option<f64>,
    /// Payload centre of mass in the end-effector frame (m), 3 values.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = list::<3>,
          default_value = "0,0,0", requires = "payload_mass")]
    payload_offset: [f64; 3],
    #[command(flatten)]
    robot: RobotArg,
}

/// A list of finite numbers of any length (its length is checked against the robot).
#[derive(Debug, Clone)]
pub(crate) struct Numbers(Vec<f64>);

/// A clap value parser for [`Numbers`].
fn numbers(s: &str) -> Result<Numbers, String> {
    let n = s.split(',').count();
    crate::args::parse_list(s, n).map(Numbers)
}

fn rows(m: impl Iterator<Item = Vec<f64>>) -> Value {
    Value::from(m.map(Value::from).collect::<Vec<_>>())
}

/// The keys every answer of `fk` and `model` carries: the coordinates and which model answered
/// (with the paper loader's reason where it refused the robot).
fn provenance(r: &model_query::QueryRobot, method: &str, v: &mut Value) {
    v["coordinates"] = json!(r.coordinates());
    v["method"] = json!(method);
    if let Some(why) = &r.closed_form_refused {
        v["closed_form_refused"] = json!(why);
    }
}

pub(crate) fn fk(a: &FkArgs) -> anyhow::Result<Value> {
    let r = model_query::load(
        a.robot.robot.as_deref(),
        a.data.as_deref(),
        &a.robot.packages.path(),
    )?;
    let p = model_query::pose(&r, &a.q.0, a.frame.as_deref(), "--q")?;
    let mut v = json!({
        "position": p.position.as_slice(),
        "rotation": rows((0..3).map(|i| p.rotation.row(i).iter().copied().collect())),
        "euler_zyx": p.euler_zyx,
    });
    if let Some(frame) = &a.frame {
        v["frame"] = json!(frame);
    }
    provenance(&r, p.method, &mut v);
    Ok(v)
}

pub(crate) fn ik(a: &IkArgs) -> Result<Value, crate::Failure> {
    if a.frame.is_some() || a.data.is_some() {
        return numerical_ik(a);
    }
    let r = model_query::load(a.robot.robot.as_deref(), None, &a.robot.packages.path())?;
    let Some(robot) = &r.paper else {
        return Err(anyhow::anyhow!(
            "--frame: robot `{}` is not the paper's arm chain, so it has no closed-form IK and no \
             default tool frame; name one of its links for the numerical solver",
            r.model.name()
        )
        .into());
    };
    let sol = queries::ik(robot, &a.pose).map_err(|e| anyhow::anyhow!("--pose: {e:#}"))?;
    let solutions: Vec<Value> = sol
        .as_slice()
        .iter()
        .map(|s| json!({"q": s.q.as_slice(), "within_limits": s.within_limits}))
        .collect();
    let within = sol.as_slice().iter().filter(|s| s.within_limits).count();
    let v = json!({"case": sol.case as u8, "solutions": solutions, "within_limits": within});
    if a.require_within_limits && within == 0 {
        crate::print_json(&v);
        return Err(crate::Failure::Tolerance(
            "no IK solution lies within the joint limits".into(),
        ));
    }
    Ok(v)
}

/// `uam ik --frame LINK`: the numerical solver on any robot.
fn numerical_ik(a: &IkArgs) -> Result<Value, crate::Failure> {
    let r = model_query::load(
        a.robot.robot.as_deref(),
        a.data.as_deref(),
        &a.robot.packages.path(),
    )?;
    let frame = a.frame.as_deref().ok_or_else(|| {
        anyhow::anyhow!(
            "--frame: name the link whose pose is asked (with --data, the numerical solver answers)"
        )
    })?;
    let hold: Vec<String> = match a.hold.trim() {
        "" | "none" => Vec::new(),
        h => h.split(',').map(|n| n.trim().to_owned()).collect(),
    };
    let posture = a.posture.as_ref().map(|p| p.0.as_slice());
    let ik = model_query::numerical_ik(&r, frame, &a.pose, posture, &hold)?;
    let converged = ik.solutions.iter().any(|s| s.converged);
    let solutions: Vec<Value> = ik
        .solutions
        .iter()
        .map(|s| json!({"q": s.q, "error": s.error, "distance": s.distance, "converged": s.converged}))
        .collect();
    let mut v =
        json!({"frame": frame, "held": ik.held, "converged": converged, "solutions": solutions});
    provenance(&r, "numerical", &mut v);
    if a.require_within_limits && !converged {
        crate::print_json(&v);
        return Err(crate::Failure::Tolerance(format!(
            "the numerical IK did not converge within the joint limits (error {:.3e})",
            ik.solutions[0].error
        )));
    }
    Ok(v)
}

pub(crate) fn model(a: &ModelArgs) -> anyhow::Result<Value> {
    let r = model_query::load(
        a.robot.robot.as_deref(),
        a.data.as_deref(),
        &a.robot.packages.path(),
    )?;
    let payload = a.payload_mass.map(|m| (m, a.payload_offset));
    let t = model_query::dynamics(&r, &a.q.0, &a.qd.0, payload, ["--q", "--qd"])?;
    let n = t.mass_matrix.nrows();
    let mut v = json!({
        "mass_matrix": rows((0..n).map(|i| t.mass_matrix.row(i).iter().copied().collect())),
        "coriolis": t.coriolis.as_slice(),
        "gravity": t.gravity.as_slice(),
    });
    provenance(&r, t.method, &mut v);
    Ok(v)
}
