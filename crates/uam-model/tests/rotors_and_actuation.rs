//! Rotor model and actuation (Eq. 23-32): allocation inverts the wrench map exactly, the spin
//! convention reproduces Eq. 28 and Eq. 20-21, B = H N agrees with the direct generalized
//! forces, and hover thrust equals total weight.

mod common;

use nalgebra::{Vector3, Vector4};
use uam_model::actuation::{control_matrix, frame_matrix, generalized_forces, input_matrix};
use uam_model::rng::Rng;
use uam_model::{Dynamics, Vector6, Vector8};

#[test]
fn allocation_inverts_the_wrench_map_exactly() {
    let robot = common::robot();
    let r = &robot.rotors;
    let prod = r.allocation_matrix() * r.wrench_matrix();
    assert!((prod - nalgebra::Matrix4::identity()).norm() < 1e-12);
    let mut rng = Rng::new(31);
    for _ in 0..100 {
        let w = Vector4::from_fn(|_, _| rng.uniform_in(-3.0, 3.0));
        assert!((r.wrench(&r.allocate(&w)) - w).norm() < 1e-12);
    }
}

#[test]
fn wrench_rows_are_eq25_to_eq28() {
    let robot = common::robot();
    let r = &robot.rotors;
    let d = 0.2235;
    let f = Vector4::new(1.0, 2.0, 3.5, 4.25);
    let w = r.wrench(&f);
    let m: Vec<f64> = (0..4).map(|j| r.rotors[j].gamma() * f[j]).collect();
    assert!((w[0] - f.sum()).abs() < 1e-15); // Eq. 25
    assert!((w[1] - d * (f[3] - f[1])).abs() < 1e-15); // Eq. 26
    assert!((w[2] - d * (f[2] - f[0])).abs() < 1e-15); // Eq. 27
    assert!((w[3] - (-m[0] + m[1] - m[2] + m[3])).abs() < 1e-15); // Eq. 28
    assert!((r.arm_length() - d).abs() < 1e-15);
}

#[test]
fn gyroscopic_torque_is_the_eq20_21_term() {
    let robot = common::robot();
    let r = &robot.rotors;
    let f = Vector4::new(2.5, 3.0, 2.8, 3.3);
    let o: Vec<f64> = (0..4).map(|j| (f[j] / r.rotors[j].k_f).sqrt()).collect();
    let omega_bar = o[0] - o[1] + o[2] - o[3]; // Eq. 29
    assert!((r.omega_bar(&f) - omega_bar).abs() < 1e-12);
    let (p, q) = (0.3, -0.7);
    let t = r.gyroscopic_torque(&Vector3::new(p, q, 0.1), &f);
    assert!((t.x - (-r.inertia * q * omega_bar)).abs() < 1e-15);
    assert!((t.y - (r.inertia * p * omega_bar)).abs() < 1e-15);
    assert_eq!(t.z, 0.0);
}

#[test]
fn thrust_and_speed_are_inverse() {
    let robot = common::robot();
    for rotor in &robot.rotors.rotors {
        for f in [0.0, 0.5, 2.94, 6.0] {
            assert!((rotor.thrust(rotor.speed(f)) - f).abs() < 1e-12);
        }
        assert_eq!(rotor.speed(-1.0), 0.0);
        assert!((rotor.drag(rotor.speed(2.0)) - rotor.gamma() * 2.0).abs() < 1e-15);
    }
}

#[test]
fn input_matrix_equals_direct_generalized_forces() {
    let robot = common::robot();
    let mut rng = Rng::new(32);
    for _ in 0..200 {
        let q = common::random_q(&mut rng);
        let u = Vector6::from_fn(|_, _| rng.uniform_in(0.0, 6.0));
        let b = input_matrix(&robot.rotors, &q);
        assert!((b * u - generalized_forces(&robot.rotors, &q, &u, 1.0)).norm() < 1e-12);
        assert!((frame_matrix(&q) * control_matrix(&robot.rotors) - b).norm() < 1e-15);
    }
}

#[test]
fn rows_one_and_two_of_n_are_zero_so_x_and_y_are_not_directly_actuated() {
    let robot = common::robot();
    let n = control_matrix(&robot.rotors);
    assert_eq!(n.row(0).norm(), 0.0);
    assert_eq!(n.row(1).norm(), 0.0);
}

#[test]
fn hover_thrust_equals_total_weight() {
    let robot = common::robot();
    let d = Dynamics::new(&robot);
    let mut q = Vector8::zeros();
    q[2] = 1.0;
    q[6] = std::f64::consts::FRAC_PI_2; // arm hanging: balanced
    let g = d.gravity_forces(&q);
    // Solve B u = G on the six actuated rows (z, psi, theta, phi, theta1, theta2).
    let b = input_matrix(&robot.rotors, &q);
    let ba = b.fixed_rows::<6>(2).into_owned();
    let u = ba.lu().solve(&g.fixed_rows::<6>(2).into_owned()).unwrap();
    let total: f64 = (0..4).map(|j| u[j]).sum();
    assert!((total - robot.total_mass() * robot.gravity).abs() < 1e-10);
    assert!(u.iter().take(4).all(|f| *f > 2.5 && *f < 3.5), "{u}");
    assert!(u[4].abs() < 1e-12 && u[5].abs() < 1e-12);
    // and the whole B u reproduces G, x and y included
    assert!((b * u - g).norm() < 1e-10);
}
