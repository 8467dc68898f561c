//! The scene schema of task-space tool paths (`[[path.segment]]`): parsed into
//! `uam_control`'s segment types and checked when the scene is read, each bad key named with
//! its line; a scene without a path reads as before.

use std::path::Path;

use uam_control::TaskPath;
use uam_control::path_segment::{PathSegment, ToolOrientation};
use uam_run::scene::Scene;

/// The shipped hover scene's text (a waypoint scene without a path).
fn hover() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/hover.toml");
    std::fs::read_to_string(path).expect("scenes/hover.toml reads")
}

/// A line to a circle's start, two ramped laps, then a figure-eight, all joined at rest; the
/// figure-eight starts heading 3 pi / 4, so its yaw offset keeps the tool's yaw at 0.
const PATH: &str = r#"
[[path.segment]]
type = "line"
start = [0.0, 0.0, 0.8]
end = [0.3, 0.0, 0.8]
max_speed = 0.2
max_acceleration = 0.5
orientation = { mode = "fixed", euler_zyx = [0.0, 0.0, 0.0] }

[[path.segment]]
type = "circle"
center = [0.0, 0.0, 0.8]
radius = 0.3
normal = [0.0, 0.0, 1.0]
start_direction = [1.0, 0.0, 0.0]
period = 4
laps = 2
ramp = 1.0
orientation = { mode = "fixed", euler_zyx = [0.0, 0.0, 0.0] }

[[path.segment]]
type = "figure-eight"
center = [0.3, 0.0, 0.8]
half_width = 0.2
normal = [0.0, 0.0, 1.0]
long_axis = [0.0, 1.0, 0.0]
period = 6.0
laps = 1
ramp = 1.5
orientation = { mode = "tangent", yaw_offset = -2.356194490192345 }
"#;

fn parse(text: &str) -> Result<Scene, uam_run::scene::SceneError> {
    Scene::parse(text, Path::new("test.toml"))
}

#[test]
fn scenes_without_a_path_read_as_before() {
    let scene = parse(&hover()).expect("hover parses");
    assert_eq!(scene.path, None);
}

#[test]
fn path_segments_parse_into_the_control_types() {
    let text = hover() + PATH;
    let scene = parse(&text).expect("the path scene parses");
    let segments = &scene.path.as_ref().expect("a path").segment;
    assert_eq!(segments.len(), 3);
    let PathSegment::Circle(c) = segments[1] else {
        panic!("segment 1 is a circle: {:?}", segments[1]);
    };
    assert_eq!((c.radius, c.period, c.laps, c.ramp), (0.3, 4.0, 2, 1.0));
    let PathSegment::FigureEight(f) = segments[2] else {
        panic!("segment 2 is a figure-eight");
    };
    assert_eq!(
        f.orientation,
        ToolOrientation::Tangent {
            yaw_offset: -2.356194490192345,
            pitch: 0.0,
            roll: 0.0
        }
    );
    let path = TaskPath::new(segments).expect("the path joins");
    // Circle: 2 laps of 4 s plus the 1 s ramp; figure-eight: 6 s plus 1.5 s.
    let line = path.segment_duration(0).unwrap();
    assert!((path.duration() - (line + 9.0 + 7.5)).abs() < 1e-12);
}

/// Replaces the first `from` after the `nth` segment header with `to`.
fn edit(nth: usize, from: &str, to: &str) -> String {
    let text = hover() + PATH;
    let header = text.match_indices("[[path.segment]]").nth(nth).unwrap().0;
    let at = header + text[header..].find(from).unwrap();
    format!("{}{to}{}", &text[..at], &text[at + from.len()..])
}

fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).unwrap();
    text[..at].matches('\n').count() + 1
}

#[test]
fn bad_numbers_are_named_with_their_line() {
    let text = edit(1, "period = 4", "period = -4");
    let e = parse(&text).unwrap_err();
    assert!(e.message.starts_with("path.segment[1].period:"), "{e}");
    assert_eq!(e.line, Some(line_of(&text, "period = -4")), "{e}");
    let text = edit(0, "max_speed = 0.2", "max_speed = nan");
    let e = parse(&text).unwrap_err();
    assert!(e.message.starts_with("path.segment[0].max_speed:"), "{e}");
    assert_eq!(e.line, Some(line_of(&text, "max_speed = nan")), "{e}");
}

#[test]
fn a_path_that_jumps_is_refused_naming_the_segment() {
    let text = edit(1, "center = [0.0, 0.0, 0.8]", "center = [0.0, 0.1, 0.8]");
    let e = parse(&text).unwrap_err();
    assert!(
        e.message.starts_with("path.segment[1]:") && e.message.contains("position"),
        "{e}"
    );
    assert!(e.line.is_some(), "{e}");
}

#[test]
fn unknown_keys_and_types_are_refused() {
    let e = parse(&edit(0, "max_speed", "max_sped")).unwrap_err();
    assert!(e.message.contains("max_sped"), "{e}");
    let e = parse(&edit(2, "figure-eight", "figure-nine")).unwrap_err();
    assert!(e.message.contains("figure-nine"), "{e}");
    let e = parse(&edit(2, "mode = \"tangent\"", "mode = \"sideways\"")).unwrap_err();
    assert!(e.message.contains("sideways"), "{e}");
}
