//! Criterion benchmarks of one `AnyRobotController` step (observer, PD, the outer loop, the
//! wrench map, the WLS allocation, the joint efforts): the hexarm (six coplanar rotors, the
//! cascade, nv 9), the tilted hexarm (fully actuated, the direct wrench, nv 9), the model
//! crate's 5-joint fixture with six rotors (nv 11) and the paper robot as an `AerialRobot`
//! (nv 8), each at its hover reference and at a state a little off it, and each one's
//! allocation of a wrench beyond its limits, warm (the working sets of the last call) and cold;
//! and the 11-coordinate robot's step with DOb-FLC's fuzzy loops (`OuterLaw::Fuzzy`) and with
//! the full model in the inner loop (`Nominal::Full`:
//! CRBA and the nonlinear effects at the measured state, `M(q) a`); and one period of the
//! trajectory generator of any robot (`ToolTrajectory::sample`: the warm-started IK, the
//! least-norm rates and their derivative) along `scenes/hexarm_circle.toml`'s circle on the
//! hexarm.
#![allow(missing_docs)]

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use std::sync::Arc;

use uam_control::TaskPath;
use uam_control::any_robot::{
    AnyRobotConfig, AnyRobotController, Nominal, OuterLaw, ToolTrajectory,
};
use uam_control::path_segment::PathSegment;
use uam_control::trajectory::{TaskTrajectory, Waypoint};
use uam_model::aerial_robot::AerialRobot;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn benches(c: &mut Criterion) {
    let r = root();
    let fixtures = r.join("crates/uam-model/tests/fixtures");
    let robots = [
        ("hexarm", r.join("robot/hexarm.urdf"), None),
        (
            "hexarm_tilted",
            r.join("robot/hexarm.urdf"),
            Some(r.join("robot/hexarm_tilted.toml")),
        ),
        (
            "arm5_six_rotors",
            fixtures.join("arm5_prismatic.urdf"),
            Some(fixtures.join("six_rotors.toml")),
        ),
        ("paper", r.join("robot/aerial_manipulator.urdf"), None),
    ];
    for (label, urdf, data) in robots {
        let robot = AerialRobot::load(&urdf, data.as_deref()).unwrap();
        let nv = robot.model.nv();
        let zero = vec![0.0; nv];
        let config = AnyRobotConfig::default();
        let reference = AnyRobotController::new(&robot, &zero, &config, 1e-3)
            .unwrap()
            .hover_reference(Vector3::new(0.0, 0.0, 1.0), 0.0);
        // Two states: at the hover reference (the allocation within the limits) and a little
        // off it (1 cm, 0.01 rad, 0.01 rad/s or m/s).
        let at: Vec<f64> = reference.q.iter().copied().collect();
        let ctl = AnyRobotController::new(&robot, &at, &config, 1e-3).unwrap();
        let mut off = at.clone();
        for (i, x) in off.iter_mut().enumerate() {
            *x += 0.01 * ((i % 3) as f64 - 1.0);
        }
        let still = vec![0.0; nv];
        let moving: Vec<f64> = (0..nv).map(|i| 0.01 * (i as f64 - 3.0)).collect();
        // A wrench beyond the limits: the hover's with 1.8 times its force and large torques.
        // Warm: repeated, so the working sets of the last call serve (a saturated stretch of
        // a flight); cold: each from a copy that never met a limit (the active set in every
        // stage, and the working sets factorised for the next call).
        let mut beyond = ctl.clone().step(&at, &still, &reference).achieved;
        beyond[2] *= 1.8;
        beyond[3] += 2.0;
        beyond[4] -= 1.0;
        beyond[5] += 0.5;
        let fresh = ctl.allocator().clone();
        let report = fresh.clone().allocate(&beyond);
        eprintln!(
            "{label} beyond: unmet {:?}, interior {}, {} active-set iterations, {} rotors at a limit",
            report.unmet, report.interior, report.iterations, report.rotors_at_limit
        );
        let mut warm = fresh.clone();
        warm.allocate(&beyond);
        eprintln!(
            "{label} beyond, again: {} active-set iterations",
            warm.allocate(&beyond).iterations
        );
        c.bench_function(&format!("any_robot_allocation_{label}_beyond"), |b| {
            b.iter(|| warm.allocate(black_box(&beyond)))
        });
        c.bench_function(&format!("any_robot_allocation_{label}_beyond_cold"), |b| {
            b.iter_batched_ref(
                || fresh.clone(),
                |a| a.allocate(black_box(&beyond)),
                BatchSize::SmallInput,
            )
        });
        for (state, q, qd) in [("hover", &at, &still), ("offset", &off, &moving)] {
            let mut probe = ctl.clone();
            let report = probe.step(q, qd, &reference);
            eprintln!(
                "{label} {state}: unmet {:?}, interior {}, {} active-set iterations, {} rotors at a limit",
                report.unmet, report.interior, report.iterations, report.rotors_at_limit
            );
            // Each timed step from the same controller state (its copy made outside the
            // timing): repeated steps at a fixed state off the reference would wind the
            // observer up and time a saturated allocation instead.
            probe.step(q, qd, &reference);
            c.bench_function(&format!("any_robot_step_{label}_nv{nv}_{state}"), |b| {
                b.iter_batched_ref(
                    || probe.clone(),
                    |p| p.step(black_box(q), black_box(qd), black_box(&reference)),
                    BatchSize::SmallInput,
                )
            });
            // The allocation alone, of the wrench this step met (its request, where no axis
            // is unmet): the step's own cost is the difference.
            let mut allocator = probe.allocator().clone();
            c.bench_function(&format!("any_robot_allocation_{label}_{state}"), |b| {
                b.iter(|| allocator.allocate(black_box(&report.achieved)))
            });
            if label == "arm5_six_rotors" {
                // The same step with DOb-FLC's fuzzy loops in place of the PD (OuterLaw::Fuzzy),
                // timed as above.
                let flc = AnyRobotConfig {
                    outer: OuterLaw::Fuzzy,
                    ..config.clone()
                };
                let mut probe = AnyRobotController::new(&robot, &at, &flc, 1e-3).unwrap();
                probe.step(q, qd, &reference);
                probe.step(q, qd, &reference);
                c.bench_function(&format!("any_robot_step_flc_{label}_nv{nv}_{state}"), |b| {
                    b.iter_batched_ref(
                        || probe.clone(),
                        |p| p.step(black_box(q), black_box(qd), black_box(&reference)),
                        BatchSize::SmallInput,
                    )
                });
                // The same step with the full model, timed as above.
                let full = AnyRobotConfig {
                    inertia: Nominal::Full,
                    ..config.clone()
                };
                let mut probe = AnyRobotController::new(&robot, &at, &full, 1e-3).unwrap();
                let report = probe.step(q, qd, &reference);
                eprintln!(
                    "{label} {state}, full M: unmet {:?}, interior {}",
                    report.unmet, report.interior
                );
                probe.step(q, qd, &reference);
                c.bench_function(
                    &format!("any_robot_step_full_{label}_nv{nv}_{state}"),
                    |b| {
                        b.iter_batched_ref(
                            || probe.clone(),
                            |p| p.step(black_box(q), black_box(qd), black_box(&reference)),
                            BatchSize::SmallInput,
                        )
                    },
                );
            }
        }
    }
}

/// One reference sample per control period along the hexarm's circle (`hexarm_circle.toml`:
/// the tool 0.3 rad forward of down on a 0.2 m circle at 0.21 m/s), the time advancing 1 ms a
/// sample as in a run (the warm start is the last sample's), from the start again at the end.
fn tool_trajectory_benches(c: &mut Criterion) {
    let robot = AerialRobot::load(&root().join("robot/hexarm.urdf"), None).unwrap();
    let model = Arc::new(robot.model.clone());
    let frame = model.frame_index("tool_frame").unwrap();
    let nv = model.nv();
    let pose = |time: f64| Waypoint {
        time,
        position: [0.0, 0.0, 0.75],
        euler_zyx: [0.0, 1.2708, 0.0],
    };
    let task = TaskTrajectory::new(vec![pose(0.0), pose(2.0)]).unwrap();
    let circle: PathSegment = toml::from_str(
        r#"
        type = "circle"
        center = [-0.2, 0.0, 0.75]
        radius = 0.2
        normal = [0.0, 0.0, 1.0]
        start_direction = [1.0, 0.0, 0.0]
        period = 6.0
        laps = 2
        ramp = 2.0
        orientation = { mode = "fixed", euler_zyx = [0.0, 1.2708, 0.0] }
        "#,
    )
    .unwrap();
    let mut home = vec![0.0; nv];
    home[8] = 0.05;
    let mut traj = ToolTrajectory::new(model, frame, task, &home)
        .unwrap()
        .with_path(TaskPath::new(&[circle]).unwrap())
        .unwrap();
    let end = traj.end();
    let (mut q, mut qd, mut qdd) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    let mut k = 0_u64;
    c.bench_function("tool_trajectory_sample_hexarm_circle", |b| {
        b.iter(|| {
            let t = k as f64 * 1e-3;
            k += 1;
            if t > end {
                k = 0;
                traj.reset();
            }
            traj.sample(black_box(t), &mut q, &mut qd, &mut qdd)
                .unwrap();
        })
    });
}

criterion_group!(any_robot, benches, tool_trajectory_benches);
criterion_main!(any_robot);
