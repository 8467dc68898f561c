//! The paper's closed forms as the oracles of the generic multibody model: on the bundled robot
//! with its fingers frozen at zero (`Model::paper_options`), M, C q_dot, G (Eq. 30), the tool
//! pose (Eq. 1-6), its Jacobian and bias acceleration, forward dynamics, the energies, the
//! centre of mass and the rotors' generalized forces (Eq. 31) equal the closed form's to 1e-12
//! over 100 random states.

mod common;

use nalgebra::{DVector, Vector3, Vector4};
use uam_model::actuation::generalized_forces;
use uam_model::multibody::{
    add_frame_wrench, center_of_mass, crba, forward_dynamics, forward_kinematics,
    frame_bias_acceleration, frame_jacobian, frame_placement, gravity_forces, kinetic_energy,
    nonlinear_effects, potential_energy,
};
use uam_model::rng::Rng;
use uam_model::{Dynamics, Transform, Vector6, Vector8, forward_kinematics as closed_fk};
use uam_model::{tool_differential, tool_jacobian};

const TOL: f64 = 1e-12;
const STATES: usize = 100;

/// `|a - b|` within `TOL` of `max(1, |b|)` (max norms).
fn close(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    assert_eq!(a.len(), b.len());
    err / scale
}

#[track_caller]
fn assert_close(what: &str, a: &[f64], b: &[f64]) {
    let e = close(a, b);
    assert!(e < TOL, "{what}: relative error {e:e}");
}

fn states() -> Vec<(Vector8, Vector8)> {
    let mut rng = Rng::new(29);
    (0..STATES)
        .map(|_| (common::random_q(&mut rng), common::random_qd(&mut rng)))
        .collect()
}

#[test]
fn the_paper_robot_has_the_closed_forms_coordinates() {
    let (_, model) = common::multibody::paper();
    let names: Vec<&str> = model
        .coordinates()
        .names()
        .iter()
        .map(|s| s.as_str())
        .collect();
    assert_eq!(
        names,
        ["x", "y", "z", "psi", "theta", "phi", "joint_1", "joint_2"]
    );
    // Three moving bodies after the six virtual base bodies.
    assert_eq!(model.bodies().len(), 6 + 2);
}

#[test]
fn mass_matrix_coriolis_and_gravity_equal_eq30() {
    let (robot, model) = common::multibody::paper();
    let d = Dynamics::new(&robot);
    let mut data = model.data();
    for (q, qd) in states() {
        let t = d.terms(&q, &qd);
        let m = crba(&model, &mut data, q.as_slice()).clone();
        assert_close("M", m.as_slice(), t.mass_matrix.as_slice());
        let nle = nonlinear_effects(&model, &mut data, q.as_slice(), qd.as_slice()).clone();
        let g = gravity_forces(&model, &mut data, q.as_slice()).clone();
        assert_close("G", g.as_slice(), t.gravity.as_slice());
        assert_close("C qd", (nle - g).as_slice(), t.coriolis.as_slice());
    }
}

#[test]
fn forward_dynamics_equals_the_closed_form() {
    let (robot, model) = common::multibody::paper();
    let d = Dynamics::new(&robot);
    let mut data = model.data();
    let mut rng = Rng::new(30);
    for (q, qd) in states() {
        let tau = Vector8::from_fn(|_, _| rng.uniform_in(-10.0, 10.0));
        let expected = d.accelerations(&q, &qd, &tau).unwrap();
        let got = forward_dynamics(
            &model,
            &mut data,
            q.as_slice(),
            qd.as_slice(),
            tau.as_slice(),
        )
        .unwrap();
        assert_close("q_ddot", got.as_slice(), expected.as_slice());
    }
}

#[test]
fn tool_pose_jacobian_and_bias_equal_eq1_to_6_and_the_closed_jacobian() {
    let (robot, model) = common::multibody::paper();
    let tool = model.frame_index("end_effector").unwrap();
    let mut data = model.data();
    for (q, qd) in states() {
        forward_kinematics(&model, &mut data, q.as_slice());
        let x = frame_placement(&model, &data, tool);
        let pose = closed_fk(&robot, &q);
        assert_close("tool position", x.p.as_slice(), pose.position.as_slice());
        assert_close("tool rotation", x.r.as_slice(), pose.rotation.as_slice());
        let j = frame_jacobian(&model, &mut data, q.as_slice(), tool).clone();
        assert_close("J", j.as_slice(), tool_jacobian(&robot, &q).as_slice());
        let bias = frame_bias_acceleration(&model, &mut data, q.as_slice(), qd.as_slice(), tool);
        let expected = tool_differential(&robot, &q, &qd).bias;
        assert_close("J_dot q_dot", bias.as_slice(), expected.as_slice());
    }
}

#[test]
fn energies_and_centre_of_mass_equal_the_closed_form() {
    let (robot, model) = common::multibody::paper();
    let d = Dynamics::new(&robot);
    let mut data = model.data();
    assert!((model.total_mass() - d.total_mass()).abs() < TOL);
    for (q, qd) in states() {
        let t = kinetic_energy(&model, &mut data, q.as_slice(), qd.as_slice());
        assert_close("T", &[t], &[d.kinetic_energy(&q, &qd)]);
        let v = potential_energy(&model, &mut data, q.as_slice());
        assert_close("V", &[v], &[d.potential_energy(&q)]);
        let c = center_of_mass(&model, &mut data, q.as_slice());
        assert_close("CoM", c.as_slice(), d.center_of_mass(&q).as_slice());
    }
}

#[test]
fn rotor_forces_at_their_hubs_equal_eq31() {
    // Each rotor's thrust along z_b at its hub and its drag torque about z_b, applied through
    // the hub frame's Jacobian, plus the joint torques on their coordinates, equal B(q) u.
    let (robot, mut model) = common::multibody::paper();
    let base = model.frame_index("base_link").unwrap();
    let hubs: Vec<usize> = robot
        .rotors
        .rotors
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let at = Transform::new(nalgebra::Matrix3::identity(), r.position);
            model.add_frame(&format!("rotor_{i}"), base, at).unwrap()
        })
        .collect();
    let joints = [
        model.coordinates().index("joint_1").unwrap(),
        model.coordinates().index("joint_2").unwrap(),
    ];
    let w = robot.rotors.wrench_matrix();
    let mut data = model.data();
    let mut rng = Rng::new(31);
    for (q, _) in states() {
        let u = Vector6::from_fn(|_, _| rng.uniform_in(0.0, 8.0));
        let mut tau = DVector::zeros(model.nv());
        forward_kinematics(&model, &mut data, q.as_slice());
        let r = frame_placement(&model, &data, base).r;
        for (i, &hub) in hubs.iter().enumerate() {
            let mut thrust = Vector4::zeros();
            thrust[i] = u[i];
            let yaw = (w * thrust)[3];
            let force = r * Vector3::new(0.0, 0.0, u[i]);
            let torque = r * Vector3::new(0.0, 0.0, yaw);
            add_frame_wrench(
                &model,
                &mut data,
                q.as_slice(),
                hub,
                &force,
                &torque,
                &mut tau,
            );
        }
        tau[joints[0]] += u[4];
        tau[joints[1]] += u[5];
        let expected = generalized_forces(&robot.rotors, &q, &u, 1.0);
        assert_close("B u", tau.as_slice(), expected.as_slice());
    }
}
