//! Runs engine control periods of the bench states (`benches/engine.rs`) for a profiler (perf,
//! valgrind's callgrind) or a quick timing that tolerates a busy machine:
//! `cargo run --release -p uam-sim --example engine_steps -- flying|grasping [windows]`
//! times `windows` windows of 250 periods, each from the warmed state, and prints the minimum
//! and the median time per period (the minimum is the least disturbed by other processes).
#![allow(missing_docs)]

use std::time::Instant;

use uam_sim::config::{GripperConfig, PhysicsConfig};
use uam_sim::robot_world::FingerMode;
use uam_sim::{GripperCommand, Plant, RapierPlant, RapierSetup};

const WINDOW: usize = 250;

#[path = "../benches/common/mod.rs"]
mod common;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let grasping = args.get(1).is_some_and(|a| a == "grasping");
    let windows: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(40);
    let common::BenchWorld {
        robot,
        stands,
        payload,
        q0,
        hover: input,
    } = common::bench_world();
    let mut per_period = Vec::with_capacity(windows);
    for _ in 0..windows {
        let mut plant = RapierPlant::new(RapierSetup {
            robot: &robot,
            q0,
            physics: PhysicsConfig::default(),
            stands: if grasping { &stands } else { &[] },
            payload: grasping.then_some(&payload),
            gripper: GripperConfig::default(),
            gripper_command: if grasping {
                GripperCommand::Close
            } else {
                GripperCommand::Open
            },
            fingers: FingerMode::Free,
            gravity: true,
        })
        .expect("world");
        for _ in 0..200 {
            plant.step(&input, 1e-3).expect("step");
        }
        let started = Instant::now();
        for _ in 0..WINDOW {
            plant.step(&input, 1e-3).expect("step");
        }
        per_period.push(started.elapsed().as_secs_f64() * 1e6 / WINDOW as f64);
    }
    per_period.sort_by(f64::total_cmp);
    println!(
        "{}: {windows} windows of {WINDOW} periods: min {:.2} us, median {:.2} us per period",
        if grasping { "grasping" } else { "flying" },
        per_period[0],
        per_period[windows / 2]
    );
}
