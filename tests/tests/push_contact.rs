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
