//! Criterion benchmarks of one whole 1 ms control period, as the run loop stages it: sense
//! (noisy sensors) -> control (the DOb-FLC controller of `uam-control`, a dev-dependency only)
//! -> actuate + integrate (one `Plant::step`), on each engine: Rapier flying, Rapier holding
//! the payload on its stand, and the analytic RK4 plant flying. The controller holds the
//! initial pose, so every period times the same work.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use uam_control::{ControllerConfig, ControllerKind, DobController};
use uam_model::interface::{Controller, Reference};
use uam_model::sensors::{NoiseConfig, Sensors};
use uam_sim::config::{GripperConfig, PhysicsConfig};
use uam_sim::robot_world::FingerMode;
use uam_sim::{
    AnalyticEngine, GripperCommand, Plant, PlantInput, PlantState, RapierPlant, RapierSetup,
};

const DT: f64 = 1e-3;

/// One control period: sense, control, actuate + integrate.
#[inline(never)]
fn period(
    plant: &mut dyn Plant,
    state: &mut PlantState,
    sensors: &mut Sensors,
    controller: &mut DobController,
    reference: &Reference,
) {
    let measurement = sensors.measure(&state.truth);
    let c = controller.step(&measurement, reference);
    *state = plant
        .step(
            &PlantInput {
                u: c.u,
                wind: Vector3::zeros(),
            },
            DT,
        )
        .expect("the period stays finite");
}

mod common;

fn benches(c: &mut Criterion) {
    let common::BenchWorld {
        robot,
        stands,
        payload,
        q0,
        ..
    } = common::bench_world();
    let reference = Reference {
        q: q0,
        ..Reference::default()
    };
    let rapier = |with_payload: bool| -> Box<dyn Plant> {
        Box::new(
            RapierPlant::new(RapierSetup {
                robot: &robot,
                q0,
                physics: PhysicsConfig::default(),
                stands: if with_payload { &stands } else { &[] },
                payload: with_payload.then_some(&payload),
                gripper: GripperConfig::default(),
                gripper_command: if with_payload {
                    GripperCommand::Close
                } else {
                    GripperCommand::Open
                },
                fingers: FingerMode::Free,
                gravity: true,
            })
            .expect("world"),
        )
    };
    let cases: [(&str, Box<dyn Plant>); 3] = [
        ("period_rapier_flying", rapier(false)),
        ("period_rapier_grasping", rapier(true)),
        (
            "period_analytic_flying",
            Box::new(AnalyticEngine::new(
                &robot,
                q0,
                &[],
                None,
                &GripperConfig::default(),
                GripperCommand::Open,
            )),
        ),
    ];
    for (name, mut plant) in cases {
        let config = ControllerConfig::new(ControllerKind::DobFlc);
        let mut controller = DobController::new(&robot, &config, DT).expect("controller");
        let mut sensors = Sensors::new(NoiseConfig::PAPER, robot.gravity, 2025).expect("noise");
        let mut state = plant.state();
        // Settle the loop first (observer, grip).
        for _ in 0..500 {
            period(
                plant.as_mut(),
                &mut state,
                &mut sensors,
                &mut controller,
                &reference,
            );
        }
        c.bench_function(name, |b| {
            b.iter(|| {
                period(
                    plant.as_mut(),
                    &mut state,
                    &mut sensors,
                    &mut controller,
                    black_box(&reference),
                )
            })
        });
        let q = state.truth.q;
        let drift = (q - q0).fixed_rows::<3>(0).norm();
        assert!(
            drift < 0.05,
            "{name}: the loop drifted {drift} m from its pose"
        );
    }
}

criterion_group!(period_benches, benches);
criterion_main!(period_benches);
