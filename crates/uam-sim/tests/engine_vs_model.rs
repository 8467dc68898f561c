//! The engine against the analytic model on the same URDF: mass properties, states, link
//! poses, mass matrix, accelerations, hover thrust, energy, joint torques.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3, Vector4};
use uam_model::kinematics::link_poses;
use uam_model::{Dynamics, RobotModel, Vector6, Vector8, bundled_robot_path};
use uam_sim::config::{GripperConfig, PhysicsConfig};
use uam_sim::rapier_plant::{RapierPlant, RapierSetup};
use uam_sim::robot_world::{FingerMode, engine_link_poses, set_state};
use uam_sim::validation::validate;
use uam_sim::{GripperCommand, Plant, PlantInput};

fn robot() -> RobotModel {
    RobotModel::load(bundled_robot_path()).unwrap()
}

fn engine(robot: &RobotModel, q0: Vector8, physics: PhysicsConfig, gravity: bool) -> RapierPlant {
    RapierPlant::new(RapierSetup {
        robot: &Arc::new(robot.clone()),
        q0,
        physics,
        stands: &[],
        payload: None,
        gripper: GripperConfig::default(),
        gripper_command: GripperCommand::Close,
        fingers: FingerMode::Locked,
        gravity,
    })
    .unwrap()
}

fn hover_q() -> Vector8 {
    Vector8::from_column_slice(&[
        0.0,
        0.0,
        5.0,
        0.0,
        0.0,
        0.0,
        std::f64::consts::FRAC_PI_2,
        0.0,
    ])
}

#[test]
fn analytic_mass_matrix_and_accelerations_match_the_engine() {
    let robot = robot();
    let r = validate(&robot, 10, 3, &PhysicsConfig::default()).unwrap();
    assert!(r.mass_matrix_max_rel_error <= 1e-9, "{r:#?}");
    assert!(r.acceleration_max_rel_error <= 1e-6, "{r:#?}");
    assert!(r.trajectory.max_position_error_m < 5e-3, "{r:#?}");
}

#[test]
fn engine_bodies_carry_exactly_the_urdf_mass_properties() {
    let robot = robot();
    let p = engine(&robot, hover_q(), PhysicsConfig::default(), true);
    let expected = robot.bodies; // base (with link 0), link 1, link 2 (with the locked fingers)
    assert_eq!(p.bodies().links.len(), 3);
    for (l, b) in p.bodies().links.iter().zip(expected.iter()) {
        let mp = p.world().bodies[l.body].mass_properties().local_mprops;
        let m = mp.reconstruct_inertia_matrix();
        let inertia = Matrix3::from_fn(|i, j| m.col(j)[i]);
        let com = Vector3::new(mp.local_com.x, mp.local_com.y, mp.local_com.z);
        assert!((1.0 / mp.inv_mass - b.mass).abs() < 1e-12);
        assert!((com - b.com).norm() < 1e-12);
        assert!(
            (inertia - b.inertia).norm() < 1e-12 * b.inertia.norm().max(1e-6),
            "{inertia} vs {}",
            b.inertia
        );
    }
}

#[test]
fn states_round_trip_and_link_poses_match_the_model() {
    let robot = robot();
    let mut p = engine(&robot, hover_q(), PhysicsConfig::default(), true);
    let q = Vector8::from_column_slice(&[0.5, -0.2, 9.0, -1.0, 0.3, 0.2, 2.0, -0.5]);
    let qd = Vector8::from_column_slice(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]);
    {
        let (w, r, b) = p.parts_mut();
        set_state(w, r, b, &q, &qd, 0.0);
    }
    p.refresh();
    assert!((p.q() - q).norm() < 1e-12 && (p.qd() - qd).norm() < 1e-12);
    let engine_poses = engine_link_poses(p.world(), p.bodies());
    for (a, b) in engine_poses.iter().zip(link_poses(&robot, &q, 0.0).iter()) {
        assert!((a.p - b.p).norm() < 1e-12 && (a.r - b.r).norm() < 1e-12);
    }
}

#[test]
fn hover_thrust_equals_total_weight_in_the_engine() {
    let robot = robot();
    let mut p = engine(&robot, hover_q(), PhysicsConfig::default(), true);
    let f = robot.rotors.allocate(&Vector4::new(
        robot.total_mass() * robot.gravity,
        0.0,
        0.0,
        0.0,
    ));
    let u = Vector6::new(f[0], f[1], f[2], f[3], 0.0, 0.0);
    for _ in 0..1000 {
        p.step(
            &PlantInput {
                u,
                wind: Vector3::zeros(),
            },
            1e-3,
        )
        .unwrap();
    }
    assert!(
        (p.q() - hover_q()).norm() < 1e-9,
        "drifted {}",
        p.q() - hover_q()
    );
    // and 1 % less thrust falls at 1 % of g
    let mut p = engine(&robot, hover_q(), PhysicsConfig::default(), true);
    p.step(
        &PlantInput {
            u: u * 0.99,
            wind: Vector3::zeros(),
        },
        1e-3,
    )
    .unwrap();
    assert!((p.truth().acceleration.z + 0.01 * robot.gravity).abs() < 1e-6);
}

#[test]
fn energy_is_conserved_with_inputs_and_damping_off() {
    let robot = robot();
    let physics = PhysicsConfig {
        dt: 1e-4,
        ..PhysicsConfig::default()
    };
    let q0 = Vector8::from_column_slice(&[0.0, 0.0, 50.0, 0.3, 0.2, -0.1, 0.8, 0.6]);
    let mut p = engine(&robot, q0, physics, true);
    let qd0 = Vector8::from_column_slice(&[0.2, -0.1, 0.0, 0.5, -0.3, 0.4, 1.5, -1.0]);
    {
        let (w, r, b) = p.parts_mut();
        set_state(w, r, b, &q0, &qd0, 0.0);
    }
    p.refresh();
    let d = Dynamics::new(&robot);
    let energy = |p: &RapierPlant| d.kinetic_energy(p.q(), p.qd()) + d.potential_energy(p.q());
    let e0 = energy(&p);
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        p.step(
            &PlantInput {
                u: Vector6::zeros(),
                wind: Vector3::zeros(),
            },
            1e-2,
        )
        .unwrap();
        worst = worst.max((energy(&p) - e0).abs());
    }
    // 1 s of free flight with spinning joints: Rapier's first-order integrator at 0.1 ms.
    assert!(worst < 1e-3 * e0.abs(), "energy drift {worst} J of {e0} J");
}

#[test]
fn joint_torque_pairs_produce_the_analytic_joint_acceleration() {
    let robot = robot();
    let d = Dynamics::new(&robot);
    let physics = PhysicsConfig {
        dt: 1e-8,
        ..PhysicsConfig::default()
    };
    for (k, tau) in [(4usize, 0.3), (5, -0.2)] {
        let mut p = engine(&robot, hover_q(), physics.clone(), false);
        let mut u = Vector6::zeros();
        u[k] = tau;
        p.step(
            &PlantInput {
                u,
                wind: Vector3::zeros(),
            },
            1e-8,
        )
        .unwrap();
        let a = p.engine_acceleration();
        let mut f = Vector8::zeros();
        f[k + 2] = tau;
        let qdd = d.accelerations(&hover_q(), &Vector8::zeros(), &f).unwrap();
        assert!(
            (a[6] - qdd[6]).abs() < 1e-6 * qdd[6].abs().max(1.0),
            "{} vs {}",
            a[6],
            qdd[6]
        );
        assert!(
            (a[7] - qdd[7]).abs() < 1e-6 * qdd[7].abs().max(1.0),
            "{} vs {}",
            a[7],
            qdd[7]
        );
    }
}

/// Both engines mean the same by the IMU's acceleration (the mean over the period just
/// simulated), apply only what their actuators allow, and report a contact force only where
/// they have contacts.
#[test]
fn both_engines_report_the_same_signals_with_the_same_meaning() {
    use uam_sim::AnalyticEngine;
    let robot = robot();
    let hover = Vector4::from_element(robot.total_mass() * robot.gravity / 4.0);
    let u = Vector6::new(hover[0], hover[1], hover[2], hover[3], 0.0, 0.0) * 0.97;
    let mut rapier = engine(&robot, hover_q(), PhysicsConfig::default(), true);
    let mut analytic = AnalyticEngine::new(
        &robot,
        hover_q(),
        &[],
        None,
        &GripperConfig::default(),
        GripperCommand::Close,
    );
    let input = PlantInput {
        u,
        wind: Vector3::zeros(),
    };
    let (mut a, mut b) = (rapier.state(), analytic.state());
    for _ in 0..5 {
        let (v0a, v0b) = (a.truth.qd, b.truth.qd);
        a = rapier.step(&input, 1e-3).unwrap();
        b = analytic.step(&input, 1e-3).unwrap();
        for (s, v0) in [(&a, v0a), (&b, v0b)] {
            let mean = (s.truth.qd.fixed_rows::<3>(0) - v0.fixed_rows::<3>(0)) / 1e-3;
            assert!((s.truth.acceleration - mean).norm() < 1e-9, "{s:?}");
        }
        // 3 % less than hover thrust: both fall at 3 % of g.
        assert!((a.truth.acceleration.z + 0.03 * robot.gravity).abs() < 1e-5);
        assert!((b.truth.acceleration.z + 0.03 * robot.gravity).abs() < 1e-5);
    }
    assert!(a.contact_force.is_some() && b.contact_force.is_none());

    // Inputs far outside the limits: what each engine applied is within them.
    let wild = PlantInput {
        u: Vector6::new(50.0, -3.0, 7.0, 1e6, -9.0, 9.0),
        wind: Vector3::zeros(),
    };
    for applied in [
        rapier.step(&wild, 1e-3).unwrap().applied,
        analytic.step(&wild, 1e-3).unwrap().applied,
    ] {
        for (k, (lo, hi)) in robot.input_limits().iter().enumerate() {
            assert!(
                applied[k] >= *lo - 1e-12 && applied[k] <= *hi + 1e-12,
                "input {k}: {} outside [{lo}, {hi}]",
                applied[k]
            );
        }
        assert_eq!(applied[3], robot.input_limits()[3].1);
    }
}
