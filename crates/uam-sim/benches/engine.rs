//! Criterion benchmarks of one full engine control period (1 ms: forces, one Rapier step,
//! state read-back, contact forces): flying, and holding the payload on its stand.
//!
//! The inputs are open loop (hover thrusts, zero joint torques), so the state drifts: within
//! 10 s the flying robot is metres away and the grasping one has let go and fallen over. Each
//! measured window therefore starts again from the warmed-up state (200 periods) and lasts
//! [`WINDOW`] periods (0.25 s), so every sample times the state the bench is named after. The
//! MuJoCo comparison (`scripts/bench_vs_mujoco.py`) times the same windows.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use uam_sim::config::{GripperConfig, PhysicsConfig};
use uam_sim::robot_world::FingerMode;
use uam_sim::{GripperCommand, Plant, RapierPlant, RapierSetup};

/// Periods per measured window.
const WINDOW: u64 = 250;

mod common;

fn benches(c: &mut Criterion) {
    let common::BenchWorld {
        robot,
        stands,
        payload,
        q0,
        hover: input,
    } = common::bench_world();
    for (name, with_payload, command) in [
        ("engine_step_flying", false, GripperCommand::Open),
        ("engine_step_grasping", true, GripperCommand::Close),
    ] {
        let warmed = || {
            let mut plant = RapierPlant::new(RapierSetup {
                robot: &robot,
                q0,
                physics: PhysicsConfig::default(),
                stands: if with_payload { &stands } else { &[] },
                payload: with_payload.then_some(&payload),
                gripper: GripperConfig::default(),
                gripper_command: command,
                fingers: FingerMode::Free,
                gravity: true,
            })
            .unwrap();
            for _ in 0..200 {
                plant.step(&input, 1e-3).unwrap();
            }
            plant
        };
        c.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut left = iters;
                while left > 0 {
                    let mut plant = warmed();
                    let n = left.min(WINDOW);
                    let started = Instant::now();
                    for _ in 0..n {
                        plant.step(black_box(&input), 1e-3).unwrap();
                    }
                    total += started.elapsed();
                    left -= n;
                }
                total
            })
        });
    }
}

criterion_group!(engine, benches);
criterion_main!(engine);
