//! The analytic model's queries as the CLI (`uam fk`, `ik`, `model`) and the Python package
//! answer them: inputs checked, every result finite or an error naming it.

use anyhow::anyhow;
use nalgebra::Vector3;
use uam_model::math::rotation_zyx;
use uam_model::{
    Dynamics, DynamicsTerms, EndEffectorPose, IkSolutions, Payload, RobotModel, Vector8,
    forward_kinematics, inverse_kinematics,
};

/// Refuses a result with a non-finite number (inputs too large for f64), naming the output.
pub fn finite_result(name: &str, values: &[f64]) -> anyhow::Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(anyhow!(
            "the result `{name}[{i}]` is not finite ({}): the inputs are too large",
            values[i]
        )),
    }
}

/// Refuses a non-finite input, naming it and its index.
pub fn finite_input(name: &str, values: &[f64]) -> anyhow::Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(anyhow!("{name}[{i}] = {}: must be finite", values[i])),
    }
}

/// The end effector's pose at `q = [x, y, z, psi, theta, phi, theta1, theta2]` (m, rad).
pub fn fk(robot: &RobotModel, q: &[f64; 8]) -> anyhow::Result<EndEffectorPose> {
    finite_input("q", q)?;
    let pose = forward_kinematics(robot, &Vector8::from_column_slice(q));
    finite_result("position", pose.position.as_slice())?;
    finite_result("rotation", pose.rotation.as_slice())?;
    finite_result("euler_zyx", &pose.euler_zyx)?;
    Ok(pose)
}

/// Every analytic inverse-kinematics solution (phi = theta = 0) of the end-effector pose
/// `[xe, ye, ze, psi_e, theta_e, phi_e]` (m, rad; R_e = Rz Ry Rx).
pub fn ik(robot: &RobotModel, pose: &[f64; 6]) -> anyhow::Result<IkSolutions> {
    finite_input("pose", pose)?;
    let [x, y, z, psi, theta, phi] = *pose;
    let sol = inverse_kinematics(
        robot,
        &Vector3::new(x, y, z),
        &rotation_zyx(psi, theta, phi),
    )?;
    for s in sol.as_slice() {
        finite_result("q", s.q.as_slice())?;
    }
    Ok(sol)
}

/// A payload held at the end effector as a point mass: `(kg, offset in the end-effector
/// frame, m)`.
pub type PointPayload = (f64, [f64; 3]);

/// The dynamics of `robot`, with a point payload if given (a zero mass is none).
pub fn dynamics_model(
    robot: &RobotModel,
    payload: Option<PointPayload>,
) -> Result<Dynamics, uam_model::ModelError> {
    match payload {
        None | Some((0.0, _)) => Ok(Dynamics::new(robot)),
        Some((m, offset)) => {
            Dynamics::with_payload(robot, &Payload::point(m, Vector3::from(offset)))
        }
    }
}

/// M(q), C(q, qd) qd and G(q) of `d`.
pub fn terms(d: &Dynamics, q: &[f64; 8], qd: &[f64; 8]) -> anyhow::Result<DynamicsTerms> {
    finite_input("q", q)?;
    finite_input("qd", qd)?;
    let t = d.terms(
        &Vector8::from_column_slice(q),
        &Vector8::from_column_slice(qd),
    );
    finite_result("mass_matrix", t.mass_matrix.as_slice())?;
    finite_result("coriolis", t.coriolis.as_slice())?;
    finite_result("gravity", t.gravity.as_slice())?;
    Ok(t)
}
