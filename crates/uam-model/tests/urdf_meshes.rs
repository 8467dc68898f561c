//! Meshes in the URDF: a `<mesh filename=...>` that does not exist, or does not parse as a mesh,
//! is an error naming the link and the file, for visuals and collisions alike; one that parses
//! is kept as triangles with its scale (STL, OBJ and Collada alike). Paths resolve against the
//! URDF's folder; `package://` URIs through the package search path, then the URDF's folder.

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

/// The fixture meshes (a unit cube centred on the origin in each format, and broken ones).
fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/meshes")
        .join(name)
}

/// Writes the STL cube fixture at `to`.
fn write_cube(to: &Path) {
    std::fs::copy(fixture("cube.stl"), to).unwrap();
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
fn an_existing_visual_mesh_loads_with_its_triangles() {
    let path = robot_with("present", &visual("package://uam/meshes/finger.stl"));
    write_cube(&path.parent().unwrap().join("meshes/finger.stl"));
    let robot = RobotModel::load(&path).expect("the mesh exists");
    assert!(robot.warnings.is_empty(), "{:?}", robot.warnings);
    let mesh = robot
        .meshes
        .get("package://uam/meshes/finger.stl", [1.0; 3])
        .expect("read at load");
    assert_eq!(mesh.triangles.len(), 12);
}

/// A cube of side 1 in each format, scaled by the URDF's `scale`: 12 triangles whose box is the
/// scaled cube's, centred on the origin (to f32's precision of the file's numbers).
#[test]
fn stl_obj_and_collada_cubes_are_read_with_the_urdf_scale() {
    for file in ["cube.stl", "cube.obj", "cube.dae"] {
        let name = format!("meshes/{file}");
        let path = robot_with(
            &format!("format-{file}"),
            &format!(
                "<collision><geometry><mesh filename=\"{name}\" scale=\"0.14 0.14 0.05\"/></geometry></collision>"
            ),
        );
        std::fs::copy(fixture(file), path.parent().unwrap().join(&name)).unwrap();
        let robot = RobotModel::load(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        let mesh = robot.meshes.get(&name, [0.14, 0.14, 0.05]).unwrap();
        assert_eq!(mesh.triangles.len(), 12, "{file}");
        let (lo, hi) = mesh.bounds();
        let half = nalgebra::Vector3::new(0.07, 0.07, 0.025);
        assert!(
            (hi - half).norm() < 1e-9 && (lo + half).norm() < 1e-9,
            "{file}: {lo} {hi}"
        );
        assert!(
            robot.meshes.get(&name, [1.0; 3]).is_none(),
            "keyed by scale"
        );
    }
}

/// A mesh that does not parse, or holds no triangle, is refused at load naming the link, the
/// URI and the file.
#[test]
fn a_mesh_that_does_not_parse_or_is_empty_is_refused_naming_link_uri_and_file() {
    let cases = [
        ("malformed.stl", "does not parse as a mesh"),
        ("empty.stl", "holds no triangle"),
    ];
    for (file, says) in cases {
        let name = format!("meshes/{file}");
        let path = robot_with(&format!("bad-{file}"), &collision(&name));
        let on_disk = path.parent().unwrap().join(&name);
        if file == "empty.stl" {
            std::fs::write(&on_disk, "solid e\nendsolid e\n").unwrap();
        } else {
            std::fs::copy(fixture(file), &on_disk).unwrap();
        }
        let e = RobotModel::load(&path).unwrap_err();
        match &e {
            ModelError::InvalidMesh {
                link,
                element,
                filename,
                path: at,
                ..
            } => {
                assert_eq!(link, "finger_left");
                assert_eq!(*element, "collision");
                assert_eq!(filename, &name);
                assert_eq!(at, &on_disk);
            }
            other => panic!("{file}: expected InvalidMesh, got {other}"),
        }
        let text = e.to_string();
        assert!(
            text.starts_with(&format!(
                "link `finger_left`: collision mesh `{name}` ({}) ",
                on_disk.display()
            )) && text.contains(says),
            "{text}"
        );
    }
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
    write_cube(&mesh);
    let robot = RobotModel::load_with(&path, &PackagePath::new(vec![share.clone()]))
        .expect("the package is on the path");
    assert_eq!(robot.mesh_path(ERD_MESH).unwrap(), mesh);
    assert_eq!(robot.meshes.len(), 1);
}

#[test]
fn the_robot_data_files_package_paths_are_searched_relative_to_it() {
    let path = robot_with("data-paths", &visual(ERD_MESH));
    let dir = path.parent().unwrap();
    let mesh = dir.join("vendor/example-robot-data/robots/r_description/meshes/r.stl");
    std::fs::create_dir_all(mesh.parent().unwrap()).unwrap();
    write_cube(&mesh);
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
    write_cube(&copy);
    let robot = RobotModel::load_with(&path, &PackagePath::new(vec![first])).unwrap();
    assert_eq!(robot.mesh_path(ERD_MESH).unwrap(), copy);
}
