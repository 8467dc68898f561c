//! The generic analytic plant (`uam_model::aerial_plant`): energy is conserved with every
//! input off on every robot of the multibody test set; the hover thrusts hold a robot at rest;
//! on the bundled robot its input map equals the paper's force model (`forces.rs`) and its
//! trajectory the paper plant's (`AnalyticPlant`, the closed form) over 20 s of open loop; a
//! non-finite input is refused, named.

mod common;

use std::sync::Arc;

use nalgebra::{DVector, Vector3, Vector6};
use uam_model::aerial_plant::{AerialInput, AerialPlant, AerialPlantError};
use uam_model::aerial_robot::AerialRobot;
use uam_model::forces::InputForces;
use uam_model::multibody::{self, Model};
use uam_model::plant::AnalyticPlant;
use uam_model::rng::Rng;
use uam_model::rotor_set::{RotorSet, RotorSpec};
use uam_model::{Dynamics, RobotModel, Vector8, bundled_robot_path};

/// The bundled robot through the generic loader (its fingers frozen: the paper's eight
/// coordinates).
fn bundled() -> AerialRobot {
    AerialRobot::load(&bundled_robot_path(), None).unwrap()
}

/// A test-set model with four rotors on its base: a "+" of 1 m arms along +z, alternate spins,
/// each rotor up to the robot's whole weight, and a rotor inertia (so the gyroscopic term is
/// on).
fn with_rotors(model: Model) -> AerialRobot {
    let weight = model.total_mass() * model.gravity();
    let specs = [
        (1.0, 0.0, 1),
        (0.0, -1.0, -1),
        (-1.0, 0.0, 1),
        (0.0, 1.0, -1),
    ]
    .iter()
    .enumerate()
    .map(|(j, &(x, y, spin))| RotorSpec {
        name: format!("r{j}"),
        position: Vector3::new(x, y, 0.05),
        axis: Vector3::z(),
        spin,
        k_f: 1.5e-5,
        k_m: 3.0e-7,
        thrust_min: 0.0,
        thrust_max: weight,
    })
    .collect();
    let rotors = RotorSet::new(specs).unwrap();
    let hover = rotors.hover_at_rest(&model).unwrap();
    AerialRobot {
        model,
        rotors,
        hover,
        links: Vec::new(),
        rotor_inertia: 4e-5,
        wind: None,
        collisions: Vec::new(),
        visuals: Vec::new(),
        meshes: Default::default(),
    }
}

/// Every robot of the multibody test set with rotors on its base, then the bundled robot as
/// loaded.
fn robots() -> Vec<(&'static str, AerialRobot)> {
    let mut out: Vec<_> = common::multibody::robots()
        .into_iter()
        .map(|c| (c.label, with_rotors(c.model)))
        .collect();
    out.push(("bundled", bundled()));
    out
}

fn input<'a>(thrusts: &'a [f64], joints: &'a [f64]) -> AerialInput<'a> {
    AerialInput {
        thrusts,
        joints,
        external: None,
        base_wrench: None,
    }
}

fn energy(model: &Model, data: &mut multibody::Data, q: &[f64], qd: &[f64]) -> (f64, f64) {
    (
        multibody::kinetic_energy(model, data, q, qd),
        multibody::potential_energy(model, data, q),
    )
}

/// With thrusts, efforts and external forces off, `T + V` (energy.rs) is constant along the
/// trajectory: over 3 s at 1 ms from a random state (the base tilted within 0.3 rad and turning
/// at up to 0.5 rad/s, so the Euler chart stays regular, the joints at up to 2 rad/s), the
/// drift stays below 1e-10 of the initial kinetic energy (RK4's error and rounding; the
/// fall's energy is not counted in the scale, RK4 integrates a free fall exactly). Measured:
/// at most 4.8e-12 J, 1.8e-12 of the initial kinetic energy, on the bundled robot with its
/// fingers moving (the rest 1.6e-13 to 4.7e-13).
#[test]
fn energy_is_conserved_with_every_input_off() {
    let mut rng = Rng::new(29);
    for (label, robot) in robots() {
        let (mut q, mut qd) = common::multibody::random_state(&robot.model, &mut rng);
        q[4] = rng.uniform_in(-0.3, 0.3);
        q[5] = rng.uniform_in(-0.3, 0.3);
        for v in &mut qd[3..6] {
            *v *= 0.25;
        }
        let model = robot.model.clone();
        let mut data = model.data();
        let (n, joints) = (robot.rotors.len(), model.nv() - 6);
        let mut plant = AerialPlant::new(Arc::new(robot), &q).unwrap();
        plant.set_state(&q, &qd).unwrap();
        let (t0, v0) = energy(&model, &mut data, &q, &qd);
        let (zero_f, zero_j) = (vec![0.0; n], vec![0.0; joints]);
        let mut drift = 0.0_f64;
        for step in 1..=3000 {
            plant.step(&input(&zero_f, &zero_j), 1e-3).unwrap();
            if step % 50 == 0 {
                let (q, qd) = (plant.q().as_slice(), plant.qd().as_slice());
                assert!(
                    q[4].abs() < 1.4,
                    "{label}: theta {} nears the chart's edge",
                    q[4]
                );
                let (t, v) = energy(&model, &mut data, q, qd);
                drift = drift.max(((t + v) - (t0 + v0)).abs());
            }
        }
        println!(
            "{label}: energy drift {drift:.3e} J, relative {:.3e}",
            drift / t0
        );
        assert!(drift <= 1e-10 * t0, "{label}: drift {drift:e} J of {t0} J");
    }
}

/// At the hover thrusts (`AerialRobot::hover`, computed from the weight and the centre of mass
/// alone), the joints held by their gravity torques, at rest at the hover pose (every
/// coordinate 0), every acceleration is zero to 1e-12 (measured: 1.8e-13 at most, the paper reduction with
/// the 1 m rotor cross; 2.1e-14 on the bundled robot with its own rotors).
#[test]
fn the_hover_thrusts_hold_the_robot_at_rest() {
    for (label, robot) in robots() {
        let model = robot.model.clone();
        let q = vec![0.0; model.nv()];
        let g = multibody::gravity_forces(&model, &mut model.data(), &q).clone();
        let thrusts = robot.hover.thrusts.clone();
        let mut plant = AerialPlant::new(Arc::new(robot), &q).unwrap();
        plant
            .step(&input(&thrusts, &g.as_slice()[6..]), 1e-3)
            .unwrap();
        assert_eq!(
            plant.thrusts(),
            thrusts.as_slice(),
            "{label}: a hover thrust was clamped"
        );
        let a = plant.qdd().amax();
        println!("{label}: largest acceleration at hover {a:.3e}");
        assert!(a < 1e-12, "{label}: {}", plant.qdd());
    }
}

/// The base wrench (the rotors' and an added one) enters through the base frame's Jacobian:
/// on every robot of the test set, at a random state with random thrusts, efforts, base wrench
/// and external force (no rotor inertia, so no gyroscopic term), the plant's generalized forces
/// equal `J_b^T [R F; R T]` from `multibody::add_frame_wrench` at the root link's frame plus
/// the efforts and the external force, to 1e-12 (measured below 1e-14).
#[test]
fn the_base_wrench_enters_through_the_base_jacobian() {
    let mut rng = Rng::new(5);
    for (label, mut robot) in robots() {
        robot.rotor_inertia = 0.0;
        let model = robot.model.clone();
        let nv = model.nv();
        let (q, qd) = common::multibody::random_state(&model, &mut rng);
        let thrusts: Vec<f64> = robot
            .rotors
            .rotors()
            .iter()
            .map(|r| rng.uniform_in(r.thrust_min, r.thrust_max))
            .collect();
        let joints: Vec<f64> = (6..nv).map(|_| rng.uniform_in(-0.01, 0.01)).collect();
        let external: Vec<f64> = (0..nv).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
        let base = Vector6::from_fn(|_, _| rng.uniform_in(-1.0, 1.0));
        let wrench = robot.rotors.wrench(&thrusts) + base;
        let mut plant = AerialPlant::new(Arc::new(robot), &q).unwrap();
        plant.set_state(&q, &qd).unwrap();
        let tau = plant
            .generalized_forces(&AerialInput {
                thrusts: &thrusts,
                joints: &joints,
                external: Some(&external),
                base_wrench: Some(&base),
            })
            .unwrap()
            .clone();
        let root = model
            .frames()
            .iter()
            .position(|f| f.body == multibody::BASE_BODY && f.placement.p == Vector3::zeros())
            .unwrap();
        let r = uam_model::math::rotation_zyx(q[3], q[4], q[5]);
        let mut expected = DVector::from_column_slice(&external);
        for (k, j) in joints.iter().enumerate() {
            expected[6 + k] += j;
        }
        multibody::add_frame_wrench(
            &model,
            &mut model.data(),
            &q,
            root,
            &(r * wrench.fixed_rows::<3>(0)),
            &(r * wrench.fixed_rows::<3>(3)),
            &mut expected,
        );
        let diff = (&tau - &expected).amax();
        println!("{label}: base Jacobian difference {diff:.3e}");
        assert!(diff < 1e-12, "{label}: {tau} against {expected}");
    }
}

/// The paper plant and the generic one on the bundled robot.
fn both(q0: &Vector8, qd0: &Vector8) -> (AnalyticPlant, AerialPlant) {
    let robot = Arc::new(RobotModel::bundled().unwrap());
    let mut a = AnalyticPlant::new(Arc::clone(&robot), *q0);
    a.set_velocity(*qd0);
    let mut g = AerialPlant::new(Arc::new(bundled()), q0.as_slice()).unwrap();
    g.set_state(q0.as_slice(), qd0.as_slice()).unwrap();
    (a, g)
}

/// The two plants' input maps coincide: at one state, turning and with every rotor at its own
/// thrust, the generic plant's generalized forces (the rotor wrench through the base
/// Jacobian, the drag torques, the gyroscopic torque, the joint torques) equal the paper force
/// model's `B(q) N u + tau_gyro + f_ext` (forces.rs) to 1e-12 N (measured 2.8e-17).
#[test]
fn the_input_map_is_the_paper_force_model_on_the_bundled_robot() {
    let q = Vector8::from_column_slice(&[0.4, -1.0, 3.0, 0.7, -0.4, 0.5, 1.1, -0.6]);
    let qd = Vector8::from_column_slice(&[0.3, 0.1, -0.2, 0.8, -1.3, 0.9, 1.5, -2.0]);
    let f_ext = Vector8::from_column_slice(&[0.1, -0.2, 0.3, 0.01, -0.02, 0.03, 0.004, -0.005]);
    let u = uam_model::Vector6::new(2.1, 3.4, 2.7, 3.9, 0.05, -0.03);
    let (_, mut g) = both(&q, &qd);
    let tau = g
        .generalized_forces(&AerialInput {
            thrusts: &u.as_slice()[..4],
            joints: &u.as_slice()[4..],
            external: Some(f_ext.as_slice()),
            base_wrench: None,
        })
        .unwrap()
        .clone();
    let robot = RobotModel::bundled().unwrap();
    let e = Dynamics::new(&robot).evaluate(&q, &qd).unwrap();
    let paper = InputForces::new(&robot.rotors, &u, &f_ext, 1.0).at(&e);
    let diff = (0..8)
        .map(|i| (tau[i] - paper[i]).abs())
        .fold(0.0, f64::max);
    println!("input map difference {diff:.3e}");
    assert!(diff < 1e-12, "generic {tau} paper {paper}");
    // Not vacuous: without the rotor inertia (no gyroscopic torque) the maps differ.
    let mut no_gyro = bundled();
    no_gyro.rotor_inertia = 0.0;
    let mut g0 = AerialPlant::new(Arc::new(no_gyro), q.as_slice()).unwrap();
    g0.set_state(q.as_slice(), qd.as_slice()).unwrap();
    let tau0 = g0
        .generalized_forces(&AerialInput {
            thrusts: &u.as_slice()[..4],
            joints: &u.as_slice()[4..],
            external: Some(f_ext.as_slice()),
            base_wrench: None,
        })
        .unwrap();
    let gyro = (0..8)
        .map(|i| (tau0[i] - paper[i]).abs())
        .fold(0.0, f64::max);
    assert!(gyro > 1e-6, "the gyroscopic torque is {gyro:e} N m");
}

/// The oracle: 20 s of open loop at 1 ms from the same state (the arm hanging, the base level,
/// yawing at 0.2 rad/s and drifting), the hover thrusts of that pose plus zero-mean cosine
/// imbalances (0.02 N per rotor, four frequencies) and the joints' holding torques plus
/// 0.005 N m cosines (cosines, so that the attitude they drive stays bounded instead of
/// drifting: an open loop that tumbles amplifies rounding exponentially): every coordinate of
/// the generic plant stays within 1e-9 (m, rad) of the closed form's. Measured, the largest
/// difference over the 20 s: x 1.6e-11, y 3.5e-11, z 3.8e-11 m; psi 2.7e-12, theta 2.1e-12,
/// phi 1.4e-12, joint_1 1.8e-13, joint_2 1.5e-13 rad; growing as the flight departs (the
/// base tilts to about 1 rad and travels hundreds of metres): 3.1e-16 by 1 s, 2.0e-14 by 5 s,
/// 1.5e-12 by 10 s, 1.3e-11 by 15 s, 3.8e-11 by 20 s.
#[test]
fn the_generic_plant_follows_the_paper_plant_on_the_bundled_robot() {
    // The arm hanging straight down (its stable equilibrium: joint 1 at +pi/2, joint 2 at 0),
    // the base level, yawing and drifting.
    let pose = [
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        std::f64::consts::FRAC_PI_2,
        0.0,
    ];
    let mut q0 = Vector8::from_column_slice(&pose);
    (q0[2], q0[3]) = (10.0, 0.3);
    let qd0 = Vector8::from_column_slice(&[0.1, -0.1, 0.05, 0.2, 0.0, 0.0, 0.0, 0.0]);
    let (mut a, mut g) = both(&q0, &qd0);
    let model = g.robot().model.clone();
    let mut data = model.data();
    let com = multibody::center_of_mass(&model, &mut data, &pose);
    let weight = model.total_mass() * model.gravity();
    let hover = g.robot().rotors.hover(weight, &com).unwrap().thrusts;
    let hold = multibody::gravity_forces(&model, &mut data, &pose).clone();
    let dt = 1e-3;
    let mut worst = [0.0_f64; 8];
    let mut report = Vec::new();
    for step in 0..20_000 {
        let t = step as f64 * dt;
        let u = uam_model::Vector6::new(
            hover[0] + 0.02 * (2.1 * t).cos(),
            hover[1] - 0.02 * (3.3 * t).cos(),
            hover[2] + 0.02 * (1.7 * t).cos(),
            hover[3] - 0.02 * (2.9 * t).cos(),
            hold[6] + 0.005 * (1.3 * t).cos(),
            hold[7] - 0.005 * (2.3 * t).cos(),
        );
        a.step(&u, &Vector8::zeros(), dt).unwrap();
        g.step(&input(&u.as_slice()[..4], &u.as_slice()[4..]), dt)
            .unwrap();
        for (i, w) in worst.iter_mut().enumerate() {
            *w = w.max((a.q()[i] - g.q()[i]).abs());
        }
        if (step + 1) % 5000 == 0 || step + 1 == 1000 {
            report.push((t + dt, worst.iter().copied().fold(0.0, f64::max)));
        }
    }
    println!("largest difference per coordinate over 20 s: {worst:?}");
    println!("largest so far at (s, m|rad): {report:?}");
    println!("final q: {:?}", g.q().as_slice());
    // Not vacuous: the robot has turned, tilted and travelled.
    let q = g.q();
    assert!(
        (q[3] - q0[3]).abs() > 1.0 && q[4].abs() > 0.1 && q[0].abs() > 10.0,
        "{q}"
    );
    for (i, w) in worst.iter().enumerate() {
        assert!(*w < 1e-9, "coordinate {i}: {w:e}");
    }
}

/// A non-finite input is refused before anything is integrated, named by its rotor, joint,
/// coordinate or axis; the state is left as it was.
#[test]
fn a_non_finite_input_is_refused_naming_it() {
    let robot = bundled();
    let hover = robot.hover.thrusts.clone();
    let mut plant = AerialPlant::new(Arc::new(robot), &[0.0; 8]).unwrap();
    let joints = [0.0, 0.0];
    let mut thrusts = hover.clone();
    thrusts[1] = f64::NAN;
    let e = plant.step(&input(&thrusts, &joints), 1e-3).unwrap_err();
    assert!(matches!(e, AerialPlantError::NonFiniteInput { .. }));
    assert_eq!(
        e.to_string(),
        "thrust of rotor `rotor_2` is NaN, not a finite number"
    );
    let e = plant
        .step(&input(&hover, &[0.0, f64::INFINITY]), 1e-3)
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "effort of joint `joint_2` is inf, not a finite number"
    );
    let mut f = [0.0; 8];
    f[4] = f64::NEG_INFINITY;
    let e = plant
        .step(
            &AerialInput {
                external: Some(&f),
                ..input(&hover, &joints)
            },
            1e-3,
        )
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "external generalized force on `theta` is -inf, not a finite number"
    );
    let w = Vector6::new(0.0, 0.0, 0.0, 0.0, f64::NAN, 0.0);
    let e = plant
        .step(
            &AerialInput {
                base_wrench: Some(&w),
                ..input(&hover, &joints)
            },
            1e-3,
        )
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "base wrench torque y is NaN, not a finite number"
    );
    let e = plant.step(&input(&hover[..3], &joints), 1e-3).unwrap_err();
    assert_eq!(e.to_string(), "thrusts has 3 values, the robot takes 4");
    let e = plant.step(&input(&hover, &joints), f64::NAN).unwrap_err();
    assert!(matches!(e, AerialPlantError::TimeStep { .. }));
    assert_eq!(plant.time(), 0.0);
    assert_eq!(plant.q(), &DVector::zeros(8));
    // A finite but absurd force drives the state out of the numbers: an error, the state kept.
    let mut huge = [0.0; 8];
    huge[6] = 1e308;
    let e = plant
        .step(
            &AerialInput {
                external: Some(&huge),
                ..input(&hover, &joints)
            },
            1e-3,
        )
        .unwrap_err();
    assert!(
        matches!(&e, AerialPlantError::NonFiniteState { what: "q_dot", .. }),
        "{e}"
    );
    assert!(
        e.to_string().starts_with(
            "the plant's state became non-finite in the step from t = 0.000000 s: q_dot of `"
        ),
        "{e}"
    );
    assert_eq!(plant.q(), &DVector::zeros(8));
}
