//! Criterion benchmarks: one FLC evaluation, one whole controller step per kind (DOB, the
//! outer loops, Eq. 33-34 and allocation), and one allocation with limits (`allocation_wls`)
//! for the paper's four rotors (beside today's closed-form allocator) and a six-rotor Borinot
//! hexarotor, on a wrench within the limits and one beyond them; the force loop's shift of the
//! reference alone and a DOb-FLC step with it on top.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector3, Vector6};
use uam_control::allocation::Allocator;
use uam_control::allocation_wls::{WlsAllocator, WlsConfig};
use uam_control::force_control::{Admittance, AdmittanceConfig};
use uam_control::{ControllerConfig, ControllerKind, DobController, fuzzy};
use uam_model::robot_data::RobotData;
use uam_model::rotor_set::{RotorSet, RotorSpec};
use uam_model::{Controller, Measurement, Reference, RobotModel, bundled_robot_path};

fn benches(c: &mut Criterion) {
    c.bench_function("fuzzy_evaluate", |b| {
        let mut x = 0.0_f64;
        b.iter(|| {
            x = (x + 0.123_456_7) % 2.0;
            fuzzy::evaluate(black_box(x - 1.0), black_box(0.37 - x * 0.5))
        })
    });
    let robot = RobotModel::load(bundled_robot_path()).unwrap();
    let m = Measurement {
        time: 0.0,
        position: Vector3::new(0.01, -0.02, 1.0),
        euler: Vector3::new(0.05, 0.02, -0.01),
        velocity: Vector3::new(0.1, 0.0, -0.05),
        gyro: Vector3::new(0.01, -0.02, 0.03),
        specific_force: Vector3::new(0.1, -0.1, 9.8),
        joint_positions: Vector2::new(1.5, 0.1),
        joint_velocities: Vector2::new(0.2, -0.1),
        wrist_force: Vector3::zeros(),
        wrist_torque: Vector3::zeros(),
    };
    let mut r = Reference::default();
    r.q[2] = 1.0;
    r.q[6] = 1.57;
    for kind in [
        ControllerKind::DobFlc,
        ControllerKind::DobPd,
        ControllerKind::DobTask,
    ] {
        let mut ctl = DobController::new(&robot, &ControllerConfig::new(kind), 1e-3).unwrap();
        c.bench_function(&format!("controller_step_{}", kind.name()), |b| {
            b.iter(|| ctl.step(black_box(&m), black_box(&r)))
        });
    }
    // The force loop alone (the admittance's shift of the reference, with the guarded
    // approach on), and a whole DOb-FLC step with it on top: the difference is the loop's
    // cost on top of its position law.
    let task = uam_model::force_task::ForceTask {
        set_point: 2.0,
        normal: [0.0, 0.0, -1.0],
        start: 0.0,
        end: 1e9,
        hold: [0.0, 1e9],
    };
    let config = AdmittanceConfig {
        mass: 4.0,
        approach_speed: Some(0.01),
        ..AdmittanceConfig::default()
    };
    let mut contact = m;
    contact.wrist_force = Vector3::new(0.3, -0.1, 1.9);
    let mut loop_only = Admittance::new(config, task, 1e-3);
    c.bench_function("force_loop_shift", |b| {
        b.iter(|| loop_only.shift(black_box(&contact), black_box(&r)))
    });
    let mut with_force =
        DobController::new(&robot, &ControllerConfig::new(ControllerKind::DobFlc), 1e-3)
            .unwrap()
            .with_force(Admittance::new(config, task, 1e-3));
    c.bench_function("controller_step_dob-flc_with_force_loop", |b| {
        b.iter(|| with_force.step(black_box(&contact), black_box(&r)))
    });
}

/// Borinot: six rotors at 0.185 m every 60 deg, alternating spin, 0-10 N.
fn hexarotor() -> RotorSet {
    RotorSet::new(
        (0..6)
            .map(|j| {
                let th = j as f64 * std::f64::consts::FRAC_PI_3;
                RotorSpec {
                    name: format!("rotor_{}", j + 1),
                    position: Vector3::new(th.cos(), th.sin(), 0.0) * 0.185,
                    axis: Vector3::z(),
                    spin: if j % 2 == 0 { 1 } else { -1 },
                    k_f: 4.138e-6,
                    k_m: 6.99e-8,
                    thrust_min: 0.0,
                    thrust_max: 10.0,
                }
            })
            .collect(),
    )
    .unwrap()
}

fn allocation_benches(c: &mut Criterion) {
    let robot = RobotModel::load(bundled_robot_path()).unwrap();
    let old = Allocator::new(&robot);
    c.bench_function("allocation_closed_form_4", |b| {
        b.iter(|| {
            old.allocate(
                black_box(12.0),
                black_box(&Vector3::new(0.1, -0.2, 0.01)),
                [0.0; 2],
            )
        })
    });
    let data: RobotData = toml::from_str(uam_model::BUNDLED_DATA).unwrap();
    let quad = RotorSet::from_data(&data.rotors).unwrap();
    for (n, set, hover) in [(4, quad, 12.0), (6, hexarotor(), 20.0)] {
        let mut a = WlsAllocator::new(&set, &WlsConfig::default()).unwrap();
        for (label, v) in [
            ("within", Vector6::new(0.0, 0.0, hover, 0.1, -0.2, 0.01)),
            (
                "beyond",
                Vector6::new(0.0, 0.0, 1.8 * hover, 2.0, -1.0, 0.5),
            ),
        ] {
            c.bench_function(&format!("allocation_wls_{n}_{label}"), |b| {
                b.iter(|| a.allocate(black_box(&v)))
            });
        }
    }
}

criterion_group!(control, benches, allocation_benches);
criterion_main!(control);
