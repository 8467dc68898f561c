//! Differential kinematics: the tool Jacobian and its bias acceleration agree with finite
//! differences of forward kinematics (an independent computation) at tilted attitudes.

mod common;

use nalgebra::{Matrix3, Vector3};
use uam_model::math::euler_rates_to_body;
use uam_model::rng::Rng;
use uam_model::{RobotModel, Vector8, forward_kinematics, tool_differential, tool_jacobian};

/// Random states with the body tilted up to 0.5 rad in pitch and roll, any yaw, any joint angle.
fn tilted_states(seed: u64, n: usize) -> Vec<(Vector8, Vector8, Vector8)> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let mut q = common::random_q(&mut rng);
            q[4] = rng.uniform_in(-0.5, 0.5);
            q[5] = rng.uniform_in(-0.5, 0.5);
            let qd = common::random_qd(&mut rng);
            let qdd = common::random_qd(&mut rng);
            (q, qd, qdd)
        })
        .collect()
}

/// The world-frame rotation vector `log(a b^T)`: for `a = R(t + h)`, `b = R(t - h)` it is
/// `2 h omega` to second order, omega the world angular velocity.
fn log_world(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Vector3<f64> {
    // The SO(3) log, well conditioned for small angles: atan2 of sin and cos of the angle.
    let m = a * b.transpose();
    let v = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) / 2.0;
    let sin = v.norm();
    let cos = (m.trace() - 1.0) / 2.0;
    if sin == 0.0 {
        return Vector3::zeros();
    }
    v * (sin.atan2(cos) / sin)
}

fn pose(robot: &RobotModel, q: &Vector8) -> (Vector3<f64>, Matrix3<f64>) {
    let fk = forward_kinematics(robot, q);
    (fk.position, fk.rotation)
}

/// Worst entry of `J - J_fd` over 200 tilted states, `J_fd` the central difference (h = 1e-6)
/// of the FK position and of the FK rotation's world log, column by column. J's entries are of
/// order 0.1 to 1 (m/rad, unit axes): the bound 1e-8 absolute is below 1e-7 relative.
#[test]
fn jacobian_matches_central_differences_of_forward_kinematics() {
    let robot = common::robot();
    let h = 1e-6;
    let mut worst = 0.0_f64;
    for (q, _, _) in tilted_states(11, 200) {
        let j = tool_jacobian(&robot, &q);
        for i in 0..8 {
            let mut qp = q;
            let mut qm = q;
            qp[i] += h;
            qm[i] -= h;
            let (pp, rp) = pose(&robot, &qp);
            let (pm, rm) = pose(&robot, &qm);
            let v = (pp - pm) / (2.0 * h);
            let w = log_world(&rp, &rm) / (2.0 * h);
            for k in 0..3 {
                worst = worst.max((j[(k, i)] - v[k]).abs());
                worst = worst.max((j[(3 + k, i)] - w[k]).abs());
            }
        }
    }
    println!("worst |J - J_fd| = {worst:.3e}");
    assert!(worst < 1e-8, "worst |J - J_fd| = {worst:.3e}");
}

/// `J_dot q_dot` against the central difference (h = 1e-6) of `J(q + s q_dot) q_dot` in `s`.
#[test]
fn bias_matches_central_differences_of_the_jacobian_along_q_dot() {
    let robot = common::robot();
    let h = 1e-6;
    let mut worst = 0.0_f64;
    for (q, qd, _) in tilted_states(12, 200) {
        let d = tool_differential(&robot, &q, &qd);
        let fd = (tool_jacobian(&robot, &(q + qd * h)) * qd
            - tool_jacobian(&robot, &(q - qd * h)) * qd)
            / (2.0 * h);
        let err = (d.bias - fd).amax() / d.bias.amax().max(1.0);
        worst = worst.max(err);
    }
    println!("worst |Jdot qd - fd| / max(|Jdot qd|, 1) = {worst:.3e}");
    assert!(worst < 1e-8, "worst relative bias error {worst:.3e}");
}

/// The tool's acceleration along `q(t) = q + qd t + qdd t^2 / 2` from FK alone (second
/// differences of the position, differences of the rotation's world log, h = 1e-4) equals
/// `J qdd + J_dot qd`: checks the bias without using `J` at all.
#[test]
fn tool_acceleration_is_jacobian_times_qdd_plus_bias() {
    let robot = common::robot();
    let h = 1e-4;
    let mut worst = 0.0_f64;
    for (q, qd, qdd) in tilted_states(13, 100) {
        let at = |t: f64| pose(&robot, &(q + qd * t + qdd * (t * t / 2.0)));
        let (p0, r0) = at(0.0);
        let (pp, _) = at(h);
        let (pm, _) = at(-h);
        let (_, rpp) = at(2.0 * h);
        let (_, rmm) = at(-2.0 * h);
        let a = (pp - 2.0 * p0 + pm) / (h * h);
        // omega at t = +h and t = -h, then their central difference.
        let w_plus = log_world(&rpp, &r0) / (2.0 * h);
        let w_minus = log_world(&r0, &rmm) / (2.0 * h);
        let alpha = (w_plus - w_minus) / (2.0 * h);
        let d = tool_differential(&robot, &q, &qd);
        let predicted = d.jacobian * qdd + d.bias;
        let scale = predicted.amax().max(1.0);
        for k in 0..3 {
            worst = worst.max((predicted[k] - a[k]).abs() / scale);
            worst = worst.max((predicted[3 + k] - alpha[k]).abs() / scale);
        }
    }
    println!("worst relative |J qdd + Jdot qd - fd| = {worst:.3e}");
    assert!(
        worst < 1e-6,
        "worst relative acceleration error {worst:.3e}"
    );
}

/// The angular rows of the Euler-angle columns, brought into the body frame, are `W` of
/// `uam_model::math::euler_rates_to_body`; the position columns are the identity (linear) and
/// zero (angular); the twist is `J q_dot`.
#[test]
fn angular_rows_agree_with_euler_rates_to_body() {
    let robot = common::robot();
    for (q, qd, _) in tilted_states(14, 100) {
        let j = tool_jacobian(&robot, &q);
        let rb = uam_model::math::rotation_zyx(q[3], q[4], q[5]);
        let w = rb.transpose() * j.fixed_view::<3, 3>(3, 3);
        assert!((w - euler_rates_to_body(q[4], q[5])).amax() < 1e-14);
        assert!((j.fixed_view::<3, 3>(0, 0) - Matrix3::identity()).amax() == 0.0);
        assert!(j.fixed_view::<3, 3>(3, 0).amax() == 0.0);
        let d = tool_differential(&robot, &q, &qd);
        assert!((d.jacobian - j).amax() == 0.0);
        assert!((d.twist - j * qd).amax() < 1e-14);
    }
}
