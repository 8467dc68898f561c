//! Meshes in the URDF: a `<mesh filename=...>` that does not exist is an error naming the link
//! and the file, for visuals and collisions alike; one that exists is kept, and a visual one is
//! a warning (the video renderer draws primitives only). Paths resolve against the URDF's folder;
//! `package://` URIs through the package search path, then the URDF's folder.

use std::path::{Path, PathBuf};

use uam_model::robot::{PackagePath, resolve_mesh};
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
    // The URDF's folder is package `uam` (its package.xml says so): the package is found, the
    // file is not.
    std::fs::write(
        path.parent().unwrap().join("package.xml"),
        "<package format=\"3\"><name>uam</name></package>",
    )
    .unwrap();
    let e = RobotModel::load_with(&path, &PackagePath::default()).unwrap_err();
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
        resolve_mesh(
            "package://r/meshes/a.stl",
            Some(dir),
            &PackagePath::default()
        )
        .unwrap(),
        dir.join("meshes/a.stl")
    );
    assert_eq!(
        resolve_mesh("meshes/a.stl", Some(dir), &PackagePath::default()).unwrap(),
        dir.join("meshes/a.stl")
    );
    assert_eq!(
        resolve_mesh("file:///abs/a.stl", Some(dir), &PackagePath::default()).unwrap(),
        Path::new("/abs/a.stl")
    );
}

/// A URI of the example-robot-data layout, in a package no folder holds.
const ERD_MESH: &str = "package://example-robot-data/robots/r_description/meshes/r.stl";

#[test]
fn a_package_found_nowhere_is_refused_naming_the_package_the_uri_and_the_folders() {
    let path = robot_with("no-package", &visual(ERD_MESH));
    let dir = path.parent().unwrap();
    let elsewhere = dir.join("share");
    let e = RobotModel::load_with(&path, &PackagePath::new(vec![elsewhere.clone()])).unwrap_err();
    match &e {
        ModelError::PackageNotFound {
            package,
            uri,
            searched,
        } => {
            assert_eq!(package, "example-robot-data");
            assert_eq!(uri, ERD_MESH);
            assert_eq!(searched, &[elsewhere, dir.to_path_buf()]);
        }
        other => panic!("expected PackageNotFound, got {other}"),
    }
    assert!(
        e.to_string().starts_with(&format!(
            "package `example-robot-data` (in {ERD_MESH}) not found in: "
        )),
        "{e}"
    );
}

#[test]
fn a_package_on_the_search_path_holds_the_mesh() {
    let path = robot_with("on-path", &visual(ERD_MESH));
    let share = path.parent().unwrap().join("share");
    let mesh = share.join("example-robot-data/robots/r_description/meshes/r.stl");
    std::fs::create_dir_all(mesh.parent().unwrap()).unwrap();
    std::fs::write(&mesh, "solid r\nendsolid r\n").unwrap();
    let robot = RobotModel::load_with(&path, &PackagePath::new(vec![share.clone()]))
        .expect("the package is on the path");
    assert_eq!(robot.mesh_path(ERD_MESH).unwrap(), mesh);
    assert_eq!(robot.warnings.len(), 1, "{:?}", robot.warnings);
    assert!(
        robot.warnings[0].contains(ERD_MESH),
        "{}",
        robot.warnings[0]
    );
}

#[test]
fn the_robot_data_files_package_paths_are_searched_relative_to_it() {
    let path = robot_with("data-paths", &visual(ERD_MESH));
    let dir = path.parent().unwrap();
    let mesh = dir.join("vendor/example-robot-data/robots/r_description/meshes/r.stl");
    std::fs::create_dir_all(mesh.parent().unwrap()).unwrap();
    std::fs::write(&mesh, "solid r\nendsolid r\n").unwrap();
    let data = dir.join("robot.toml");
    let text = std::fs::read_to_string(&data).unwrap();
    std::fs::write(&data, format!("package_paths = [\"vendor\"]\n{text}")).unwrap();
    let robot =
        RobotModel::load_with(&path, &PackagePath::default()).expect("found by the data file");
    assert_eq!(robot.mesh_path(ERD_MESH).unwrap(), mesh);
    // The command line's folder comes first: a copy of the package there wins.
    let first = dir.join("first");
    let copy = first.join("example-robot-data/robots/r_description/meshes/r.stl");
    std::fs::create_dir_all(copy.parent().unwrap()).unwrap();
    std::fs::write(&copy, "solid r\nendsolid r\n").unwrap();
    let robot = RobotModel::load_with(&path, &PackagePath::new(vec![first])).unwrap();
    assert_eq!(robot.mesh_path(ERD_MESH).unwrap(), copy);
}
