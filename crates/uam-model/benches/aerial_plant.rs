//! Criterion benchmarks of one RK4 step of the generic analytic plant
//! (`uam_model::aerial_plant::AerialPlant`, the multibody model's forward dynamics) beside the
//! paper's closed-form plant (`uam_model::plant::AnalyticPlant`) on the bundled robot, and of the
//! generic plant on the test fixture `arm5_prismatic` (five joints, one prismatic; eleven
//! velocities) with four rotors on its base. Each plant starts at rest at a hover (its thrusts
//! hovering the pose, its joints held by their gravity torques; on the bundled robot the arm
//! hanging) and steps on from where the last iteration left it (its end evaluation kept, as in
//! a run), put back at the start every 2000 steps (the reset timed too, a small share).
//!
//! Run: `cargo bench -p uam-model --bench aerial_plant -- --warm-up-time 1 --measurement-time 3`.
#![allow(missing_docs)]

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use uam_model::aerial_plant::{AerialInput, AerialPlant};
use uam_model::aerial_robot::AerialRobot;
use uam_model::multibody::{self, Model, ModelOptions};
use uam_model::plant::AnalyticPlant;
use uam_model::rotor_set::{RotorSet, RotorSpec};
use uam_model::{RobotModel, Vector6, Vector8, bundled_robot_path};

/// The generic plant at `q` (at rest), its thrusts hovering that pose and its joints held by
/// their gravity torques, after one step.
fn hovering(robot: AerialRobot, q: &[f64]) -> (AerialPlant, Vec<f64>, Vec<f64>) {
    let model = &robot.model;
    let mut data = model.data();
    let com = multibody::center_of_mass(model, &mut data, q);
    let weight = model.total_mass() * model.gravity();
    let thrusts = robot.rotors.hover(weight, &com).unwrap().thrusts;
    let joints = multibody::gravity_forces(model, &mut data, q).as_slice()[6..].to_vec();
    let mut plant = AerialPlant::new(Arc::new(robot), q).unwrap();
    step(&mut plant, &thrusts, &joints);
    (plant, thrusts, joints)
}

/// Steps between resets to the start: long enough that the reset's cost (and, for the
/// generic plant, the first step's fifth evaluation) is lost in the mean, short enough that
/// a hover at an unstable pose (`arm5_prismatic`'s) does not drift away.
const RESET: u64 = 2000;

/// The time of `iters` calls of `f(k)`, `k` the call's index.
fn timed(iters: u64, mut f: impl FnMut(u64)) -> std::time::Duration {
    let start = std::time::Instant::now();
    for k in 0..iters {
        f(k);
    }
    start.elapsed()
}

fn step(plant: &mut AerialPlant, thrusts: &[f64], joints: &[f64]) {
    let input = AerialInput {
        thrusts,
        joints,
        external: None,
        base_wrench: None,
    };
    plant.step(black_box(&input), 1e-3).unwrap();
}

/// `arm5_prismatic` with a "+" of four rotors, 1 m arms, on its base.
fn arm5() -> AerialRobot {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/arm5_prismatic.urdf");
    let model = Model::from_urdf_file(&path, &ModelOptions::default()).unwrap();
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

fn benches(c: &mut Criterion) {
    // The bundled robot at hover, arm hanging (as `model`'s `analytic_plant_step`).
    let robot = RobotModel::load(bundled_robot_path()).unwrap();
    let mut q = [0.0; 8];
    q[2] = 1.0;
    q[6] = std::f64::consts::FRAC_PI_2;
    let (mut generic, thrusts, joints) =
        hovering(AerialRobot::load(&bundled_robot_path(), None).unwrap(), &q);
    let u = Vector6::new(
        thrusts[0], thrusts[1], thrusts[2], thrusts[3], joints[0], joints[1],
    );
    let mut start = AnalyticPlant::new(&robot, Vector8::from_column_slice(&q));
    start.step(&u, &Vector8::zeros(), 1e-3).unwrap();
    let mut paper = start.clone();
    let mut group = c.benchmark_group("plant_step_paper_nv8");
    group.bench_function("analytic_plant", |b| {
        b.iter_custom(|iters| {
            timed(iters, |k| {
                if k % RESET == 0 {
                    paper = start.clone();
                }
                paper
                    .step(black_box(&u), black_box(&Vector8::zeros()), 1e-3)
                    .unwrap();
            })
        })
    });
    let q0 = generic.q().clone();
    let zero = vec![0.0; q0.len()];
    group.bench_function("aerial_plant", |b| {
        b.iter_custom(|iters| {
            timed(iters, |k| {
                if k % RESET == 0 {
                    generic.set_state(q0.as_slice(), &zero).unwrap();
                }
                step(&mut generic, &thrusts, &joints);
            })
        })
    });
    group.finish();

    let arm = arm5();
    let q = vec![0.0; arm.model.nv()];
    let nv = arm.model.nv();
    let (mut generic, thrusts, joints) = hovering(arm, &q);
    let mut group = c.benchmark_group(format!("plant_step_arm5_prismatic_nv{nv}"));
    let q0 = generic.q().clone();
    let zero = vec![0.0; q0.len()];
    group.bench_function("aerial_plant", |b| {
        b.iter_custom(|iters| {
            timed(iters, |k| {
                if k % RESET == 0 {
                    generic.set_state(q0.as_slice(), &zero).unwrap();
                }
                step(&mut generic, &thrusts, &joints);
            })
        })
    });
    group.finish();
}

criterion_group!(aerial_plant, benches);
criterion_main!(aerial_plant);
