//! The task-space controller (`dob-task`) on the analytic engine without noise: it follows a
//! slow circle of the tool to below a millimetre, and it holds the tool's orientation while
//! a steady wind holds the body tilted, where the joint-space controller lets the tool tilt
//! with the body.

mod common;

use uam_model::record::Frame;
use uam_run::simulate::{Overrides, prepare, simulate};
use uam_sim::run_types::{CollectFrames, RunOutput};

/// The hover scene's tool pose (`scenes/hover.toml`): the arm hanging, the tool below it.
const TOOL: &str = "position = [0.0, 0.0, 0.8219226759330487]
euler_zyx = [-1.5707963267948966, 1.2708, 0.0]";

/// A scene on the analytic engine, without noise, with `controller`, `body` appended.
fn scene(name: &str, controller: &str, duration: f64, body: &str) -> String {
    format!(
        "name = \"{name}\"\nduration = {duration}\nseed = 1\nengine = \"analytic\"\n\n\
         [controller]\ntype = \"{controller}\"\n\n\
         [initial]\nq = [0.0, 0.045805088114434206, 1.0, 0.0, 0.0, 0.0, 1.2708, 0.0]\n\n\
         [[waypoints]]\ntime = 0.0\n{TOOL}\n\n{body}"
    )
}

fn run(name: &str, text: &str) -> (RunOutput, Vec<Frame>) {
    let r = common::root();
    let tmp =
        std::env::temp_dir().join(format!("uam-task-space-{}-{name}.toml", std::process::id()));
    std::fs::write(&tmp, text).unwrap();
    let p = prepare(
        &tmp,
        Some(&r.join("robot/aerial_manipulator.urdf")),
        &Overrides::default(),
    );
    std::fs::remove_file(&tmp).ok();
    let p = p.unwrap_or_else(|e| panic!("{name}: {e:#}"));
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    assert!(out.stop.is_complete(), "{name}: {:?}", out.stop);
    (out, frames.0)
}

/// A horizontal circle of the tool, radius 0.1 m, 20 s a lap (3 cm/s), 4 s of ramp at
/// each end, the tool's orientation fixed.
const SLOW_CIRCLE: &str = "[[path.segment]]
type = \"circle\"
center = [-0.1, 0.0, 0.8219226759330487]
radius = 0.1
normal = [0.0, 0.0, 1.0]
start_direction = [1.0, 0.0, 0.0]
period = 20.0
laps = 1
ramp = 4.0
orientation = { mode = \"fixed\", euler_zyx = [-1.5707963267948966, 1.2708, 0.0] }
";

/// RMS of the tool's position error (m) over the frames after `from` s.
fn tool_position_rms(frames: &[Frame], from: f64) -> f64 {
    let e: Vec<f64> = frames
        .iter()
        .filter(|f| f.time >= from)
        .map(|f| (f.ee_position_des - f.ee_position).norm_squared())
        .collect();
    (e.iter().sum::<f64>() / e.len() as f64).sqrt()
}

/// The angle (rad) between the tool's orientation and its reference, frame by frame.
fn tool_angle(f: &Frame) -> f64 {
    use uam_model::math::rotation_zyx;
    let (a, b) = (f.ee_euler_des, f.ee_euler);
    let d = rotation_zyx(a.x, a.y, a.z).transpose() * rotation_zyx(b.x, b.y, b.z);
    ((d.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
}

/// A steady 10 m/s wind, no gusts: a constant lateral force the body leans into.
const STEADY_WIND: &str = "[wind]
reference_altitude = 1.0
mean_speed = 10.0
gust_std = 0.0
gust_time_constant = 2.0
direction = [[0.0, 0.0]]
";

/// The body's mean tilt and the tool's mean orientation error (rad) over 4 s onwards, when
/// a steady wind's tilt has settled.
fn settled_tilt_and_tool_angle(frames: &[Frame]) -> (f64, f64) {
    let late: Vec<&Frame> = frames.iter().filter(|f| f.time >= 4.0).collect();
    let n = late.len() as f64;
    let tilt = late
        .iter()
        .map(|f| (f.q[4] * f.q[4] + f.q[5] * f.q[5]).sqrt())
        .sum::<f64>()
        / n;
    let angle = late.iter().map(|f| tool_angle(f)).sum::<f64>() / n;
    (tilt, angle)
}

/// On the slow circle, after 3 s of hover at its start, the tool stays within 1 mm RMS
/// (measured over the circle: dob-task 0.082 mm, dob-flc 0.223 mm).
#[test]
fn dob_task_follows_a_slow_circle_to_below_a_millimetre() {
    // Hover 3 s at the circle's start (the observer settles), then the circle.
    let body = format!("[[waypoints]]\ntime = 3.0\n{TOOL}\n\n{SLOW_CIRCLE}");
    let (out, frames) = run(
        "slow-circle",
        &scene("slow circle", "dob-task", 24.0, &body),
    );
    let rms = tool_position_rms(&frames, 3.0);
    assert!(rms < 1e-3, "tool position RMS {rms} m");
    // The circle was flown: the reference went round (x from 0 to -0.2 m).
    let min_x = frames
        .iter()
        .map(|f| f.ee_position_des.x)
        .fold(f64::INFINITY, f64::min);
    assert!((min_x + 0.2).abs() < 1e-3, "{min_x}");
    assert_eq!(out.stats.saturated_steps, 0);
}

/// A steady 10 m/s wind, no gusts: a constant lateral force that the body leans into. Measured
/// over 4-8 s, when the tilt has settled: the body leans 0.081 rad under both controllers;
/// dob-flc lets the tool tilt with it (tool angle error 80.8 mrad, mean), dob-task turns the
/// arm against the tilt (0.0011 mrad). The bound, 10 mrad, sits between them; the test also
/// checks that the body leans under both.
#[test]
fn dob_task_holds_the_tool_orientation_while_the_body_is_held_tilted() {
    let wind = STEADY_WIND;
    let measure = |controller: &str| {
        let (_, frames) = run(controller, &scene("tilted", controller, 8.0, wind));
        settled_tilt_and_tool_angle(&frames)
    };
    let (tilt_joint, angle_joint) = measure("dob-flc");
    let (tilt_task, angle_task) = measure("dob-task");
    let bound = 0.01;
    assert!(
        tilt_joint > 0.02 && tilt_task > 0.02,
        "the wind tilts the body: {tilt_joint} / {tilt_task} rad"
    );
    assert!(
        angle_joint > bound,
        "the joint-space controller lets the tool tilt: {angle_joint} rad"
    );
    assert!(
        angle_task < bound,
        "the task-space controller holds it: {angle_task} rad (joint space {angle_joint})"
    );
}

/// With `[controller.task] body_cancels_arm = false` the law keeps both properties: the slow
/// circle within 1 mm RMS, and the tool's orientation held (below the same 10 mrad) while
/// the wind holds the body tilted (the orientation rows are the full solve's).
#[test]
fn without_arm_cancelling_dob_task_still_follows_the_circle_and_holds_the_tilted_tool() {
    const OPTION: &str = "[controller.task]\nbody_cancels_arm = false\n";
    let body = format!("[[waypoints]]\ntime = 3.0\n{TOOL}\n\n{SLOW_CIRCLE}\n{OPTION}");
    let (out, frames) = run(
        "slow-circle-body-only",
        &scene("slow circle", "dob-task", 24.0, &body),
    );
    let rms = tool_position_rms(&frames, 3.0);
    assert!(rms < 1e-3, "tool position RMS {rms} m");
    assert_eq!(out.stats.saturated_steps, 0);
    // The scene's option reached the law: the same scene without it flies differently.
    let full = format!("[[waypoints]]\ntime = 3.0\n{TOOL}\n\n{SLOW_CIRCLE}");
    let (_, frames_full) = run(
        "slow-circle-full",
        &scene("slow circle", "dob-task", 24.0, &full),
    );
    let rms_full = tool_position_rms(&frames_full, 3.0);
    assert!(
        (rms - rms_full).abs() > 1e-3 * rms_full,
        "the option changed nothing: {rms} vs {rms_full} m"
    );
    let wind = format!("{STEADY_WIND}\n{OPTION}");
    let (_, frames) = run("tilted-body-only", &scene("tilted", "dob-task", 8.0, &wind));
    let (tilt, angle) = settled_tilt_and_tool_angle(&frames);
    assert!(tilt > 0.02, "the wind tilts the body: {tilt} rad");
    assert!(angle < 0.01, "the tool's orientation is held: {angle} rad");
}
