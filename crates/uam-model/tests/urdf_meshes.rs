//! Meshes in the URDF: a `<mesh filename=...>` that does not exist is an error naming the link
//! and the file, for visuals and collisions alike; one that exists is kept, and a visual one is
//! a warning (the video renderer draws primitives only). Paths resolve against the URDF's folder.

use std::path::{Path, PathBuf};

use uam_model::robot::resolve_mesh;
use uam_model::{ModelError, RobotModel, bundled_robot_path};

/// A copy of the bundled robot in a fresh folder, with `extra` (a `<visual>` or `<collision>`)
/// added to `finger_left` after its element of the same kind.
fn robot_with(name: &str, extra: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("uam-model-mesh-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let urdf = std::fs::read_to_string(bundled_robot_path()).unwrap();
    let start = urdf.find("<link name=\"finger_left\">").unwrap();
    let close = if extra.starts_with("<visual>") {
        "</visual>"
    } else {
        "</collision>"
    };
    let at = start + urdf[start..].find(close).unwrap() + close.len();
    let urdf = format!("{}\n    {extra}{}", &urdf[..at], &urdf[at..]);
    let path = dir.join("robot.urdf");
    std::fs::write(&path, urdf).unwrap();
    std::fs::copy(
        bundled_robot_path().with_extension("toml"),
        dir.join("robot.toml"),
    )
    .unwrap();
    path
}

fn visual(filename: &str) -> String {
    format!("<visual><geometry><mesh filename=\"{filename}\"/></geometry></visual>")
}

fn collision(filename: &str) -> String {
    format!("<collision><geometry><mesh filename=\"{filename}\"/></geometry></collision>")
}

#[test]
fn a_missing_visual_mesh_is_an_error_naming_link_and_file() {
    let path = robot_with("visual", &visual("meshes/finger.stl"));
    let e = RobotModel::load(&path).unwrap_err();
    match &e {
        ModelError::MissingMesh {
            link,
            element,
            filename,
            path: looked,
        } => {
            assert_eq!(link, "finger_left");
            assert_eq!(*element, "visual");
            assert_eq!(filename, "meshes/finger.stl");
            assert_eq!(looked, &path.parent().unwrap().join("meshes/finger.stl"));
        }
        other => panic!("expected MissingMesh, got {other}"),
    }
    assert!(e.to_string().contains("meshes/finger.stl"), "{e}");
}

#[test]
fn a_missing_collision_mesh_is_an_error_too() {
    let path = robot_with("collision", &collision("package://uam/meshes/pad.stl"));
    let e = RobotModel::load(&path).unwrap_err();
    assert!(
        matches!(&e, ModelError::MissingMesh { element: "collision", filename, .. } if filename == "package://uam/meshes/pad.stl"),
        "{e}"
    );
}

#[test]
fn an_existing_visual_mesh_loads_with_a_warning() {
    let path = robot_with("present", &visual("package://uam/meshes/finger.stl"));
    std::fs::write(
        path.parent().unwrap().join("meshes/finger.stl"),
        "solid f\nendsolid f\n",
    )
    .unwrap();
    let robot = RobotModel::load(&path).expect("the mesh exists");
    assert_eq!(robot.warnings.len(), 1, "{:?}", robot.warnings);
    assert!(
        robot.warnings[0].contains("finger_left") && robot.warnings[0].contains("finger.stl"),
        "{}",
        robot.warnings[0]
    );
}

#[test]
fn the_bundled_robot_loads_without_warnings() {
    let robot = RobotModel::load(bundled_robot_path()).unwrap();
    assert!(robot.warnings.is_empty(), "{:?}", robot.warnings);
}

#[test]
fn mesh_paths_resolve_against_the_urdf_folder() {
    let dir = Path::new("/robots/r");
    assert_eq!(
        resolve_mesh("package://r/meshes/a.stl", Some(dir)),
        dir.join("meshes/a.stl")
    );
    assert_eq!(
        resolve_mesh("meshes/a.stl", Some(dir)),
        dir.join("meshes/a.stl")
    );
    assert_eq!(
        resolve_mesh("file:///abs/a.stl", Some(dir)),
        Path::new("/abs/a.stl")
    );
}
