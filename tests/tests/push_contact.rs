//! The push scenes on Rapier: the closed gripper touches the top of a stand, the admittance
//! force loop holds the set point through a still hold and a 10 cm slide, and the tool
//! withdraws at the end (`scenes/push_frictionless.toml`, the frictionless top, as first
//! built); the six-axis wrist sensor reads the friction too (`scenes/push.toml`, friction
//! 0.5). The force figures come from the engine's true
//! contact force on the tool (`uam_sim::force_metrics`), not from the sensor the controller
//! reads.

mod common;

use uam_run::simulate::{Overrides, prepare, simulate};
use uam_sim::run_types::CollectFrames;

/// Over the scored window (from 2 s after the force loop took over to its end, the slide
/// included) the true normal force stays within 10 % of its set point, the contact never
/// opens, and after the withdrawal the tool touches nothing.
#[test]
fn the_push_holds_its_force_within_ten_percent_and_withdrawing_ends_the_contact() {
    let r = common::root();
    let p = prepare(
        &r.join("scenes/push_frictionless.toml"),
        Some(&r.join("robot/aerial_manipulator.urdf")),
        &Overrides::default(),
    )
    .unwrap_or_else(|e| panic!("{e:#}"));
    let task = p.scene.force.expect("the push scene has a contact task");
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    assert!(out.stop.is_complete(), "{:?}", out.stop);
    let m = out.force.expect("force figures");
    assert!(
        m.max_error_n <= 0.1 * task.set_point,
        "normal force off its {} N set point by up to {:.3} N in the window: {m:?}",
        task.set_point,
        m.max_error_n
    );
    assert_eq!(m.contact_losses, 0, "{m:?}");
    // The window lies inside the contact (no loss), so the run's slip while touching
    // bounds the window's.
    assert!(m.contact_slip_mm >= m.slip_mm, "{m:?}");
    assert!(!m.contact_at_end, "{m:?}");
    let last = m.last_contact_s.expect("the tool touched the surface");
    assert!(
        last > task.end && last < p.scene.duration - 0.5,
        "the contact ended at {last} s, expected soon after the force loop's end ({} s): {m:?}",
        task.end
    );
    // The logged frames carry the same story: no contact force after the withdrawal.
    let after: Vec<f64> = frames
        .0
        .iter()
        .filter(|f| f.time > last)
        .filter_map(|f| f.force.map(|ff| ff.true_normal))
        .collect();
    assert!(
        !after.is_empty() && after.iter().all(|&f| f <= 0.01),
        "{after:?}"
    );
}

/// The wrist force is the engine's contact force on the tool, checked against a quantity
/// computed without it: the true lumped disturbance on z (`uam_sim::disturbance`, from the
/// engine's own accelerations: `B u - M_n q_dd` and the rest of the model) drops by exactly
/// the surface's push when the tool touches down, since nothing else changes on z (no wind;
/// the noise does not enter the truth). Means over the free flight before the touch-down
/// (1-2.9 s) and over the scored window.
#[test]
fn the_contact_force_is_what_the_true_disturbance_loses_on_contact() {
    let r = common::root();
    let mut p = prepare(
        &r.join("scenes/push_frictionless.toml"),
        Some(&r.join("robot/aerial_manipulator.urdf")),
        &Overrides::default(),
    )
    .unwrap_or_else(|e| panic!("{e:#}"));
    p.scene.outputs.disturbance = true;
    let hold = p.scene.force.expect("a contact task").hold;
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    assert!(out.stop.is_complete(), "{:?}", out.stop);
    let mean = |a: f64, b: f64, f: &dyn Fn(&uam_model::record::Frame) -> f64| {
        let v: Vec<f64> = frames
            .0
            .iter()
            .filter(|fr| fr.time >= a && fr.time <= b)
            .map(f)
            .collect();
        assert!(v.len() > 50, "{} frames in [{a}, {b}] s", v.len());
        v.iter().sum::<f64>() / v.len() as f64
    };
    let dist_z = |fr: &uam_model::record::Frame| fr.disturbance_true.expect("measured")[2];
    let force_z = |fr: &uam_model::record::Frame| fr.force.expect("a task").true_force.z;
    assert_eq!(
        mean(1.0, 2.9, &force_z),
        0.0,
        "no contact before the touch-down"
    );
    let push = mean(hold[0], hold[1], &force_z);
    let drop = mean(1.0, 2.9, &dist_z) - mean(hold[0], hold[1], &dist_z);
    assert!((push - 2.0).abs() < 0.05, "push {push} N");
    assert!(
        (drop - push).abs() < 0.01,
        "the true disturbance dropped by {drop} N, the contact force is {push} N"
    );
}

/// The six-axis wrist sensor on the friction top (`scenes/push.toml`, friction 0.5), checked
/// against quantities computed without it: the true lumped disturbance (from the engine's own
/// accelerations) of the body's x, y and z loses exactly the contact force, friction included,
/// and that of each arm joint loses the contact wrench's torque about the joint's axis,
/// `a . (tau + (p_tool - o_joint) x F)`, with `tau` the torque about the tool point. Means over
/// the free flight before the touch-down (1-2.9 s) and over the slide (7.5-11 s, the tool
/// dragged 10 cm against friction; the joints' over the still hold before it, 4.5-7.5 s). The sensor's own reading (tool frame, noise and latency
/// on), turned to the world by the true tool rotation, has the same mean within 4 standard
/// errors of its per-frame difference from the truth (the reading is 2-4 ms old, and the force
/// of the slide changes fast).
#[test]
fn the_wrist_wrench_is_what_the_true_disturbance_loses_while_sliding_with_friction() {
    use nalgebra::Vector3;
    use uam_model::kinematics::{ArmFrames, base_transform, forward_kinematics};
    let r = common::root();
    let mut p = prepare(
        &r.join("scenes/push.toml"),
        Some(&r.join("robot/aerial_manipulator.urdf")),
        &Overrides::default(),
    )
    .unwrap_or_else(|e| panic!("{e:#}"));
    assert!(
        p.scene.physics.friction >= 0.5,
        "the push scene has friction"
    );
    p.scene.outputs.disturbance = true;
    // Every period logged: the slide's contact chatters at about 160 Hz, and means over 10 ms
    // rows would alias the force (the step's last impulse) against the disturbance (the
    // period's mean acceleration).
    p.scene.outputs.log_rate = 1000.0;
    let robot = p.robot.clone();
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    assert!(out.stop.is_complete(), "{:?}", out.stop);
    // Per logged frame: the contact force (world), the torque of the contact wrench about
    // each arm joint's axis, the true disturbance of x, y, z and the joints, and the sensor's
    // reading turned to the world.
    struct Row {
        t: f64,
        force: Vector3<f64>,
        joint_torque: [f64; 2],
        dist: [f64; 5],
        read_world: Vector3<f64>,
    }
    let rows: Vec<Row> = frames
        .0
        .iter()
        .filter_map(|fr| {
            let ff = fr.force?;
            let d = fr.disturbance_true?;
            let s = ff.sensor.expect("a tool-frame sensor");
            let base = base_transform(&fr.q);
            let arm = ArmFrames::new(&robot, fr.q[6], fr.q[7]);
            let tool = forward_kinematics(&robot, &fr.q);
            let about = |a: &Vector3<f64>, o: &Vector3<f64>| {
                let (a, o) = (base.r * a, base.apply(o));
                a.dot(&(ff.true_torque + (tool.position - o).cross(&ff.true_force)))
            };
            Some(Row {
                t: fr.time,
                force: ff.true_force,
                joint_torque: [about(&arm.a1, &arm.j1), about(&arm.a2, &arm.o2)],
                dist: [d[0], d[1], d[2], d[6], d[7]],
                read_world: tool.rotation * s.reading.force,
            })
        })
        .collect();
    let mean = |a: f64, b: f64, f: &dyn Fn(&Row) -> f64| {
        let v: Vec<f64> = rows
            .iter()
            .filter(|x| x.t >= a && x.t <= b)
            .map(f)
            .collect();
        assert!(v.len() > 50, "{} frames in [{a}, {b}] s", v.len());
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (slide_a, slide_b) = (7.5, 11.0);
    // The joints' torques over the still hold: over the slide the contact chatters, and the
    // disturbance of a joint (a small torque, under 0.1 N m) then also holds the mean of the
    // velocity products the observer's model leaves out (5 mN m here).
    let (hold_a, hold_b) = (4.5, 7.5);
    let friction = mean(slide_a, slide_b, &|x| x.force.x);
    assert!(
        friction < -0.2,
        "the slide along +x drags against friction: mean force x {friction} N"
    );
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        assert_eq!(mean(1.0, 2.9, &|x| x.force[k]), 0.0, "free flight");
        let push = mean(slide_a, slide_b, &|x| x.force[k]);
        let drop = mean(1.0, 2.9, &|x| x.dist[k]) - mean(slide_a, slide_b, &|x| x.dist[k]);
        assert!(
            (drop - push).abs() < 0.02 + 0.02 * push.abs(),
            "{axis}: the true disturbance dropped by {drop} N, the contact force is {push} N"
        );
        let diff: Vec<f64> = rows
            .iter()
            .filter(|x| x.t >= slide_a && x.t <= slide_b)
            .map(|x| x.read_world[k] - x.force[k])
            .collect();
        let n = diff.len() as f64;
        let m = diff.iter().sum::<f64>() / n;
        let sd = (diff.iter().map(|d| (d - m) * (d - m)).sum::<f64>() / (n - 1.0)).sqrt();
        assert!(
            m.abs() < 4.0 * sd / n.sqrt() + 0.01,
            "{axis}: the sensor reads {m} N off the contact force on average (std {sd} N over \
             {n} frames)"
        );
    }
    for j in 0..2 {
        let torque = mean(hold_a, hold_b, &|x| x.joint_torque[j]);
        let drop = mean(1.0, 2.9, &|x| x.dist[3 + j]) - mean(hold_a, hold_b, &|x| x.dist[3 + j]);
        assert!(
            torque.abs() > 1e-3 && (drop - torque).abs() < 1e-3 + 0.02 * torque.abs(),
            "joint {}: the true disturbance dropped by {drop} N m, the contact's torque about \
             its axis is {torque} N m",
            j + 1
        );
    }
}

/// The guarded approach bounds the touch-down: on the frictionless top, the free approach at
/// `f_d / D_a = 5 cm/s` meets the surface with one period of about 20-37 N; at 1 cm/s until the
/// sensor first reads 0.3 N, the largest normal force over the first 0.5 s of contact (every
/// period) is a few newtons, and the scored window is held as before.
#[test]
fn the_guarded_approach_bounds_the_touch_down_peak() {
    let r = common::root();
    let run = |speed: Option<f64>| {
        let mut p = prepare(
            &r.join("scenes/push_frictionless.toml"),
            Some(&r.join("robot/aerial_manipulator.urdf")),
            &Overrides::default(),
        )
        .unwrap_or_else(|e| panic!("{e:#}"));
        p.controller.force.approach_speed = speed;
        let out = simulate(&p, &mut CollectFrames::default()).unwrap();
        assert!(out.stop.is_complete(), "{:?}", out.stop);
        out.force.expect("force figures")
    };
    let free = run(None);
    let guarded = run(Some(0.01));
    assert!(free.touchdown_peak_n > 15.0, "{free:?}");
    assert!(
        guarded.touchdown_peak_n < 6.0 && guarded.touchdown_peak_n < 0.3 * free.touchdown_peak_n,
        "guarded {guarded:?}, free {free:?}"
    );
    assert!(guarded.touchdown_peak_n <= guarded.peak_n);
    assert_eq!(guarded.contact_losses, 0, "{guarded:?}");
    assert!(guarded.rms_error_n < 0.1, "{guarded:?}");
}
