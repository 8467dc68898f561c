//! `uam fk`, `uam ik`, `uam model`: the analytic model from the command line, JSON on stdout.

use serde_json::{Value, json};
use uam_run::queries;

use crate::args::{RobotArg, list};

/// `uam fk`: forward kinematics of the end effector.
#[derive(Debug, clap::Args)]
pub(crate) struct FkArgs {
    /// Generalized coordinates x,y,z,psi,theta,phi,theta1,theta2 (m, rad).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = list::<8>)]
    q: [f64; 8],
    #[command(flatten)]
    robot: RobotArg,
}

/// `uam ik`: every analytic inverse-kinematics solution (phi = theta = 0).
#[derive(Debug, clap::Args)]
pub(crate) struct IkArgs {
    /// End-effector pose xe,ye,ze,psi_e,theta_e,phi_e (m, rad; R_e = Rz Ry Rx).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = list::<6>)]
    pose: [f64; 6],
    /// Exit 1 (after printing the solutions) when no solution lies within the joint limits.
    #[arg(long)]
    require_within_limits: bool,
    #[command(flatten)]
    robot: RobotArg,
}

/// `uam model`: M(q), C(q, qd) qd and G(q).
#[derive(Debug, clap::Args)]
pub(crate) struct ModelArgs {
    /// Generalized coordinates (m, rad), 8 values.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = list::<8>)]
    q: [f64; 8],
    /// Generalized velocities (m/s, rad/s), 8 values.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = list::<8>)]
    qd: [f64; 8],
    /// Payload held at the end effector, as a point mass (kg).
    #[arg(long, value_name = "KG", allow_hyphen_values = true, value_parser = crate::args::finite)]
    payload_mass: Option<f64>,
    /// Payload centre of mass in the end-effector frame (m), 3 values.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, value_parser = list::<3>,
          default_value = "0,0,0", requires = "payload_mass")]
    payload_offset: [f64; 3],
    #[command(flatten)]
    robot: RobotArg,
}

fn rows(m: impl Iterator<Item = Vec<f64>>) -> Value {
    Value::from(m.map(Value::from).collect::<Vec<_>>())
}

pub(crate) fn fk(a: &FkArgs) -> anyhow::Result<Value> {
    let robot = a.robot.load()?;
    let pose = queries::fk(&robot, &a.q)?;
    Ok(json!({
        "position": pose.position.as_slice(),
        "rotation": rows((0..3).map(|i| pose.rotation.row(i).iter().copied().collect())),
        "euler_zyx": pose.euler_zyx,
    }))
}

pub(crate) fn ik(a: &IkArgs) -> Result<Value, crate::Failure> {
    let robot = a.robot.load()?;
    let sol = queries::ik(&robot, &a.pose).map_err(|e| anyhow::anyhow!("--pose: {e:#}"))?;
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

pub(crate) fn model(a: &ModelArgs) -> anyhow::Result<Value> {
    let robot = a.robot.load()?;
    let payload = a.payload_mass.map(|m| (m, a.payload_offset));
    let d = queries::dynamics_model(&robot, payload)
        .map_err(|e| anyhow::anyhow!("--payload-mass: {e}"))?;
    let t = queries::terms(&d, &a.q, &a.qd)?;
    Ok(json!({
        "mass_matrix": rows((0..8).map(|i| t.mass_matrix.row(i).iter().copied().collect())),
        "coriolis": t.coriolis.as_slice(),
        "gravity": t.gravity.as_slice(),
    }))
}
