//! Runs `n` steps of the any-robot controller: the workload to check for allocation
//! (`valgrind` counts the heap blocks: the same for every `n` once the robot and the controller
//! are built, so a step allocates nothing) and to profile (`valgrind --tool=callgrind`).
//!
//! ```text
//! cargo run --release -p uam-control --example any_robot_loop -- <URDF> [DATA | -] [n]
//! ```
//!
//! The state walks around the hover reference (up to 5 cm and 0.05 rad off it, moving), so
//! that the steps meet both the allocation's interior path and, where the request goes past a
//! rotor's limits, its active set; the last line counts each.
#![allow(missing_docs)]

use std::hint::black_box;
use std::path::Path;

use nalgebra::Vector3;
use uam_control::any_robot::{AnyRobotConfig, AnyRobotController};
use uam_model::aerial_robot::AerialRobot;

/// How far the walk goes off the reference (m, rad).
const AMPLITUDE: f64 = 0.01;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let urdf = args
        .first()
        .ok_or("usage: any_robot_loop <URDF> [DATA | -] [n]")?;
    let data = args.get(1).filter(|d| d.as_str() != "-").map(Path::new);
    let n: usize = args.get(2).map_or(Ok(1000), |s| s.parse())?;
    let robot = AerialRobot::load(Path::new(urdf), data)?;
    let nv = robot.model.nv();
    let config = AnyRobotConfig::default();
    let reference = AnyRobotController::new(&robot, &vec![0.0; nv], &config, 1e-3)?
        .hover_reference(Vector3::new(0.0, 0.0, 1.0), 0.0);
    let at: Vec<f64> = reference.q.iter().copied().collect();
    let mut ctl = AnyRobotController::new(&robot, &at, &config, 1e-3)?;
    let mut q = at.clone();
    let mut qd = vec![0.0; nv];
    let (mut interior, mut active) = (0usize, 0usize);
    let mut sum = 0.0;
    for k in 0..n {
        let t = k as f64 * 1e-3;
        for i in 0..nv {
            let w = 3.0 + i as f64;
            let amp = AMPLITUDE * if i < 3 { 1.0 } else { (i % 3) as f64 - 1.0 };
            q[i] = at[i] + amp * (w * t).sin();
            qd[i] = amp * w * (w * t).cos();
        }
        let report = ctl.step(black_box(&q), black_box(&qd), black_box(&reference));
        if report.interior {
            interior += 1;
        } else {
            active += 1;
        }
        sum += ctl.thrusts()[0];
    }
    println!("{n} steps: {interior} interior, {active} by the active set (sum {sum:.3})");
    Ok(())
}
