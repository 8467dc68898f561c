//! Physics facts about the Lagrangian model of Eq. 30, each checked against something
//! independent of the implementation (finite differences, the URDF's links directly).

mod common;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use uam_model::kinematics::link_poses;
use uam_model::math::Matrix8;
use uam_model::rng::Rng;
use uam_model::{Dynamics, Payload, RobotModel, Vector8};

const H: f64 = 1e-6;

/// Kinetic and potential energy summed over the URDF's links, link velocities from central
/// differences of their world poses along `qd` (gripper at zero).
fn urdf_energies(robot: &RobotModel, q: &Vector8, qd: &Vector8) -> (f64, f64) {
    let (p0, pp, pm) = (
        link_poses(robot, q, 0.0),
        link_poses(robot, &(q + qd * H), 0.0),
        link_poses(robot, &(q - qd * H), 0.0),
    );
    let (mut t, mut v) = (0.0, 0.0);
    for (l, link) in robot.links.iter().enumerate() {
        let Some(b) = &link.inertial else { continue };
        let c = |p: &uam_model::Transform| p.apply(&b.com);
        let vel = (c(&pp[l]) - c(&pm[l])) / (2.0 * H);
        let r_dot = (pp[l].r - pm[l].r) / (2.0 * H);
        let w = r_dot * p0[l].r.transpose();
        let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let inertia = p0[l].r * b.inertia * p0[l].r.transpose();
        t += 0.5 * b.mass * vel.norm_squared() + 0.5 * omega.dot(&(inertia * omega));
        v += b.mass * robot.gravity * c(&p0[l]).z;
    }
    (t, v)
}

fn fd_mass_matrix_rate(d: &Dynamics, q: &Vector8, qd: &Vector8) -> Matrix8 {
    (d.mass_matrix(&(q + qd * H)) - d.mass_matrix(&(q - qd * H))) / (2.0 * H)
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let robot = common::robot();
    let d = Dynamics::new(&robot);
    let mut rng = Rng::new(21);
    for _ in 0..500 {
        let q = common::random_q(&mut rng);
        let m = d.mass_matrix(&q);
        assert!((m - m.transpose()).norm() < 1e-15);
        let eig = SymmetricEigen::new(m).eigenvalues;
        assert!(eig.min() > 1e-7, "min eigenvalue {} at {q:?}", eig.min());
    }
}

#[test]
fn kinetic_energy_equals_sum_over_urdf_links() {
    let robot = common::robot();
    let d = Dynamics::new(&robot);
    let mut rng = Rng::new(22);
    for _ in 0..200 {
        let q = common::random_q(&mut rng);
        let qd = common::random_qd(&mut rng);
        let (t_urdf, v_urdf) = urdf_energies(&robot, &q, &qd);
        let t = d.kinetic_energy(&q, &qd);
        assert!((t - t_urdf).abs() < 1e-8 * (1.0 + t), "T {t} vs {t_urdf}");
        assert!((d.potential_energy(&q) - v_urdf).abs() < 1e-12);
    }
}

#[test]
fn mdot_minus_two_c_is_skew_symmetric() {
    let robot = common::robot();
    let d = Dynamics::new(&robot);
    let mut rng = Rng::new(23);
    for _ in 0..200 {
        let q = common::random_q(&mut rng);
        let qd = common::random_qd(&mut rng);
        let n = fd_mass_matrix_rate(&d, &q, &qd) - d.coriolis_matrix(&q, &qd) * 2.0;
        let scale = 1.0 + d.coriolis_matrix(&q, &qd).norm();
        assert!(
            (n + n.transpose()).norm() < 1e-7 * scale,
            "{}",
            (n + n.transpose()).norm()
        );
    }
}

#[test]
fn coriolis_matrix_times_qd_equals_the_newton_euler_vector() {
    let robot = common::robot();
    let d = Dynamics::new(&robot);
    let mut rng = Rng::new(24);
    for _ in 0..500 {
        let q = common::random_q(&mut rng);
        let qd = common::random_qd(&mut rng);
        let a = d.coriolis_matrix(&q, &qd) * qd;
        let b = d.coriolis_forces(&q, &qd);
        assert!((a - b).norm() < 1e-12 * (1.0 + b.norm()), "{a} vs {b}");
    }
}

#[test]
fn coriolis_forces_match_the_finite_difference_lagrangian() {
    // d/dt dT/dqd - dT/dq = M qdd + Mdot qd - dT/dq, so C qd = Mdot qd - dT/dq.
    let robot = common::robot();
    let d = Dynamics::new(&robot);
    let mut rng = Rng::new(25);
    for _ in 0..200 {
        let q = common::random_q(&mut rng);
        let qd = common::random_qd(&mut rng);
        let mut dt_dq = Vector8::zeros();
        for i in 0..8 {
            let mut e = Vector8::zeros();
            e[i] = H;
            dt_dq[i] =
                (d.kinetic_energy(&(q + e), &qd) - d.kinetic_energy(&(q - e), &qd)) / (2.0 * H);
        }
        let expected = fd_mass_matrix_rate(&d, &q, &qd) * qd - dt_dq;
        let c = d.coriolis_forces(&q, &qd);
        assert!(
            (c - expected).norm() < 1e-6 * (1.0 + c.norm()),
            "{c} vs {expected}"
        );
    }
}

#[test]
fn gravity_is_the_gradient_of_the_urdf_potential() {
    let robot = common::robot();
    let d = Dynamics::new(&robot);
    let mut rng = Rng::new(26);
    let zero = Vector8::zeros();
    for _ in 0..200 {
        let q = common::random_q(&mut rng);
        let g = d.gravity_forces(&q);
        for i in 0..8 {
            let mut e = Vector8::zeros();
            e[i] = H;
            let dv = (urdf_energies(&robot, &(q + e), &zero).1
                - urdf_energies(&robot, &(q - e), &zero).1)
                / (2.0 * H);
            assert!((g[i] - dv).abs() < 1e-7, "G[{i}] = {} vs {dv}", g[i]);
        }
    }
}

#[test]
fn terms_agree_with_the_separate_functions() {
    let robot = common::robot();
    let d = Dynamics::new(&robot);
    let mut rng = Rng::new(27);
    let q = common::random_q(&mut rng);
    let qd = common::random_qd(&mut rng);
    let t = d.terms(&q, &qd);
    assert_eq!(t.mass_matrix, d.mass_matrix(&q));
    assert_eq!(t.coriolis, d.coriolis_forces(&q, &qd));
    assert_eq!(t.gravity, d.gravity_forces(&q));
}

#[test]
fn total_mass_and_vertical_gravity_match_table_2() {
    let robot = common::robot();
    let d = Dynamics::new(&robot);
    // m + m0 + m1 + m2 = 1 + 0.030 + 0.055 + 0.112 kg.
    assert!((robot.total_mass() - 1.197).abs() < 1e-12);
    let mut rng = Rng::new(28);
    for _ in 0..50 {
        let q = common::random_q(&mut rng);
        let g = d.gravity_forces(&q);
        assert!(g[0].abs() < 1e-12 && g[1].abs() < 1e-12);
        assert!((g[2] - 1.197 * robot.gravity).abs() < 1e-12);
        assert!((d.mass_matrix(&q)[(0, 0)] - 1.197).abs() < 1e-12);
    }
}

#[test]
fn a_payload_adds_its_mass_and_energy_at_the_tool_point() {
    let robot = common::robot();
    let payload = Payload::cube(0.15, 0.04, Vector3::zeros());
    let d = Dynamics::with_payload(&robot, &payload).unwrap();
    let bare = Dynamics::new(&robot);
    let mut rng = Rng::new(29);
    for _ in 0..100 {
        let q = common::random_q(&mut rng);
        let qd = common::random_qd(&mut rng);
        let ee = |q: &Vector8| uam_model::forward_kinematics(&robot, q);
        let v = (ee(&(q + qd * H)).position - ee(&(q - qd * H)).position) / (2.0 * H);
        let r_dot = (ee(&(q + qd * H)).rotation - ee(&(q - qd * H)).rotation) / (2.0 * H);
        let w = r_dot * ee(&q).rotation.transpose();
        let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let r = ee(&q).rotation;
        let t_payload = 0.5 * 0.15 * v.norm_squared()
            + 0.5 * omega.dot(&(r * payload.inertia * r.transpose() * omega));
        let dt = d.kinetic_energy(&q, &qd) - bare.kinetic_energy(&q, &qd);
        assert!((dt - t_payload).abs() < 1e-8 * (1.0 + t_payload));
        let dv = d.potential_energy(&q) - bare.potential_energy(&q);
        assert!((dv - 0.15 * robot.gravity * ee(&q).position.z).abs() < 1e-12);
    }
    assert!(Dynamics::with_payload(&robot, &Payload::point(-0.1, Vector3::zeros())).is_err());
}

#[test]
fn body_inertias_are_positive_definite_after_merging() {
    let robot = common::robot();
    for b in &robot.bodies {
        let e = SymmetricEigen::new(b.inertia).eigenvalues;
        assert!(e.min() > 0.0);
        assert!((b.inertia - b.inertia.transpose()).norm() < 1e-18);
    }
    // The base body is the quadrotor plus link 0: CoM slightly below the body origin.
    let base = &robot.bodies[0];
    assert!((base.mass - 1.03).abs() < 1e-12);
    assert!((base.com - Vector3::new(0.0, 0.0, -0.015 * 0.03 / 1.03)).norm() < 1e-15);
    let _ = Matrix3::<f64>::identity();
}
