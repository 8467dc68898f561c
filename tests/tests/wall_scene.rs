//! The wall scene (`scenes/wall.toml`) on Rapier: the tool, pushed into a vertical panel by the
//! force loop, draws a circle and a line in the wall's plane. What is checked is what the
//! scene side owns (the panel where the scene puts it, the path in its plane, a run that
//! completes), not the force law's quality (its figures are reported, docs/scenes.md).

mod common;

use uam_run::simulate::{Overrides, prepare, simulate};
use uam_sim::run_types::CollectFrames;

/// The scene loads, its path passes the plane check, and the run completes; the tool touches
/// the wall only at the wall's face (the upper fingertip reaches about 3 cm past the tool
/// point, so the tool point is then 2 to 4 cm in front of the face), and the drawn path's
/// sideways and vertical motion is followed to within 3 cm RMS.
#[test]
fn the_tool_touches_the_wall_at_its_face_and_the_run_completes() {
    let r = common::root();
    let p = prepare(
        &r.join("scenes/wall.toml"),
        Some(&r.join("robot/aerial_manipulator.urdf")),
        &Overrides::default(),
    )
    .unwrap_or_else(|e| panic!("{e:#}"));
    let wall = &p.scene.stands[0];
    assert_eq!(wall.unit_normal().as_slice(), &[-1.0, 0.0, 0.0]);
    let face_x = wall.top[0];
    let task = p.scene.force.expect("a contact task");
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    assert!(out.stop.is_complete(), "{:?}", out.stop);
    let m = out.force.expect("force figures");
    let last = m.last_contact_s.expect("the tool touched the wall");
    assert!(last > task.start, "{m:?}");
    let touching: Vec<f64> = frames
        .0
        .iter()
        .filter(|f| f.force.is_some_and(|ff| ff.true_normal > 0.05))
        .map(|f| f.ee_position.x)
        .collect();
    assert!(!touching.is_empty());
    for x in &touching {
        assert!(
            (face_x - 0.04..=face_x - 0.02).contains(x),
            "the tool point at x = {x} m while touching the wall's face at {face_x} m"
        );
    }
    let rms = |k: usize| {
        let e: Vec<f64> = frames
            .0
            .iter()
            .filter(|f| f.time >= 6.0)
            .map(|f| f.ee_position[k] - f.ee_position_des[k])
            .collect();
        (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
    };
    let (y, z) = (rms(1), rms(2));
    println!("while drawing: RMS y {y:.4} m, z {z:.4} m; force {m:?}");
    assert!(y < 0.03 && z < 0.03, "y {y} m, z {z} m");
}
