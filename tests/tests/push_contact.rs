//! The push scene (`scenes/push.toml`) on Rapier: the closed gripper touches the top of a
//! stand, the admittance force loop holds the set point through a still hold and a 10 cm
//! slide, and the tool withdraws at the end. The force figures come from the engine's true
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
        &r.join("scenes/push.toml"),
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
        &r.join("scenes/push.toml"),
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
