//! The RK4 analytic plant: energy is conserved with inputs off, hover is an equilibrium, and
//! a payload is a mass step.

mod common;

use uam_model::actuation::generalized_forces;
use uam_model::plant::AnalyticPlant;
use uam_model::rng::Rng;
use uam_model::{Dynamics, Payload, Vector6, Vector8};

#[test]
fn energy_is_conserved_in_free_flight_with_inputs_off() {
    let robot = common::robot();
    let mut rng = Rng::new(41);
    let q0 = common::random_q(&mut rng);
    let mut plant = AnalyticPlant::new(&robot, q0);
    plant.set_velocity(common::random_qd(&mut rng) * 0.5);
    let d = Dynamics::new(&robot);
    let energy = |p: &AnalyticPlant| d.kinetic_energy(p.q(), p.qd()) + d.potential_energy(p.q());
    let e0 = energy(&plant);
    for _ in 0..1000 {
        plant
            .step(&Vector6::zeros(), &Vector8::zeros(), 1e-3)
            .unwrap();
    }
    let e1 = energy(&plant);
    assert!((e1 - e0).abs() < 1e-8 * (1.0 + e0.abs()), "E {e0} -> {e1}");
    assert!((plant.time() - 1.0).abs() < 1e-12);
}

#[test]
fn hover_inputs_hold_the_robot_still() {
    let robot = common::robot();
    let mut q = Vector8::zeros();
    q[2] = 1.0;
    q[6] = std::f64::consts::FRAC_PI_2;
    let d = Dynamics::new(&robot);
    let w = nalgebra::Vector4::new(robot.total_mass() * robot.gravity, 0.0, 0.0, 0.0);
    let f = robot.rotors.allocate(&w);
    let u = Vector6::new(f[0], f[1], f[2], f[3], 0.0, 0.0);
    assert!((generalized_forces(&robot.rotors, &q, &u, 1.0) - d.gravity_forces(&q)).norm() < 1e-10);
    let mut plant = AnalyticPlant::new(&robot, q);
    for _ in 0..2000 {
        plant.step(&u, &Vector8::zeros(), 1e-3).unwrap();
    }
    assert!((plant.q() - q).norm() < 1e-9, "drifted to {}", plant.q());
    assert!(plant.truth().acceleration.norm() < 1e-9);
}

#[test]
fn holding_a_payload_needs_its_weight_in_extra_thrust() {
    let robot = common::robot();
    let mut q = Vector8::zeros();
    q[2] = 1.0;
    q[6] = std::f64::consts::FRAC_PI_2;
    let mut plant = AnalyticPlant::new(&robot, q);
    plant
        .set_payload(&Payload::cube(0.15, 0.04, nalgebra::Vector3::zeros()))
        .unwrap();
    plant.set_holding(true);
    let w = nalgebra::Vector4::new(robot.total_mass() * robot.gravity, 0.0, 0.0, 0.0);
    let f = robot.rotors.allocate(&w);
    let u = Vector6::new(f[0], f[1], f[2], f[3], 0.0, 0.0);
    plant.step(&u, &Vector8::zeros(), 1e-3).unwrap();
    // unbalanced by the payload weight: a_z = -m_p g / (m + m_p)
    let az = plant.truth().acceleration.z;
    let expected = -0.15 * robot.gravity / (robot.total_mass() + 0.15);
    assert!((az - expected).abs() < 1e-6, "{az} vs {expected}");
}

#[test]
fn inputs_are_clamped_to_the_actuator_limits() {
    let robot = common::robot();
    let plant = AnalyticPlant::new(&robot, Vector8::zeros());
    let u = plant.clamp(&Vector6::new(-1.0, 7.0, 3.0, 3.0, 2.0, -2.0));
    assert_eq!(u, Vector6::new(0.0, 6.0, 3.0, 3.0, 0.7, -0.4));
}

#[test]
fn a_diverging_state_is_an_error_not_a_nan() {
    let robot = common::robot();
    let mut plant = AnalyticPlant::new(&robot, Vector8::zeros());
    let mut f = Vector8::zeros();
    f[0] = f64::NAN;
    assert!(plant.step(&Vector6::zeros(), &f, 1e-3).is_err());
    assert!(plant.q().iter().all(|x| x.is_finite()));
}
