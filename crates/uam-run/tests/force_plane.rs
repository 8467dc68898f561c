//! A contact task's tool path stays in the surface's plane (`Scene::check_force_plane`): over
//! `[force.start, force.end]` the reference may move at most 1 mm along the force normal,
//! checked exactly at the waypoints and along a tool path; the error names the waypoint or the
//! segment and the time.

use std::path::Path;

use uam_model::RobotModel;
use uam_run::scene::Scene;

fn scene_text(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name);
    std::fs::read_to_string(path).expect("scene reads")
}

fn robot() -> RobotModel {
    RobotModel::load(uam_model::bundled_robot_path()).unwrap()
}

/// The push scene with its slide's end waypoint (t = 11 s, inside the force window [3, 12] s)
/// raised by `dz` (m) off the stand's top.
fn push_with_slide_raised(dz: f64) -> Result<(), String> {
    let text = scene_text("push.toml").replace(
        "time = 11.0\nposition = [0.05, 0.0, 0.545]",
        &format!("time = 11.0\nposition = [0.05, 0.0, {}]", 0.545 + dz),
    );
    let scene = Scene::parse(&text, Path::new("push.toml")).map_err(|e| e.to_string())?;
    scene
        .trajectory(&robot())
        .map(|_| ())
        .map_err(|e| format!("{}: {}", e.field, e.message))
}

#[test]
fn a_waypoint_may_leave_the_plane_by_up_to_a_millimetre_during_the_force_window() {
    push_with_slide_raised(0.0).expect("the shipped push scene passes");
    push_with_slide_raised(0.0009).expect("0.9 mm off the plane passes");
    let e = push_with_slide_raised(0.0011).unwrap_err();
    assert!(
        e.starts_with("waypoints[3].position: the tool's reference moves -0.0011 m")
            && e.contains("at t = 11 s"),
        "{e}"
    );
}

/// The wall scene's path with its line's end pulled `dx` (m) off the wall's plane.
fn wall_with_line_end_off(dx: f64) -> Result<(), String> {
    let text = scene_text("wall.toml").replace(
        "end = [0.06, -0.1, 0.85]",
        &format!("end = [{}, -0.1, 0.85]", 0.06 + dx),
    );
    let scene = Scene::parse(&text, Path::new("wall.toml")).map_err(|e| e.to_string())?;
    scene
        .trajectory(&robot())
        .map(|_| ())
        .map_err(|e| format!("{}: {}", e.field, e.message))
}

#[test]
fn a_tool_path_stays_in_the_wall_plane_or_is_refused_naming_its_segment() {
    wall_with_line_end_off(0.0).expect("the shipped wall scene passes");
    wall_with_line_end_off(-0.0009).expect("0.9 mm off the plane passes");
    let e = wall_with_line_end_off(-0.002).unwrap_err();
    assert!(
        e.starts_with("path.segment[1]: the tool's reference moves -0.0010"),
        "{e}"
    );
    // The first sample past 1 mm is refused (the line starts after the circle, 6 s + 10 s).
    assert!(e.contains("at t = 1"), "{e}");
    assert!(e.contains("inside the force window [force.start, force.end] = [3, 23] s"));
}
