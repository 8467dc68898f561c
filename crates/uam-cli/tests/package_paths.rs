//! ROS package paths (issue 29, item 6): a URDF whose meshes are `package://` URIs of a package
//! that lies elsewhere (`tests/fixtures/package_meshes`: the URDF in `robot/`, the package
//! `uam_test_meshes` in `share/`) loads through `--package-path` (the folder holding the
//! package, or the package itself) and `ROS_PACKAGE_PATH`, in that order, and is refused with
//! exit 2 naming the package and the folders searched where neither finds it. The pose `uam fk`
//! prints is the fixture's joint frame moved by the base pose, computed here by hand.

mod common;

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn fixture() -> PathBuf {
    common::root().join("crates/uam-cli/tests/fixtures/package_meshes")
}

const Q: &str = "1,2,3,1.5707963267948966,0,0,0.3";

/// `uam fk --robot hinge.urdf --frame arm --q Q` with `extra` arguments and
/// `ROS_PACKAGE_PATH` set to `env` (unset where `None`, whatever the test's environment).
fn fk(extra: &[&str], env: Option<&str>) -> Output {
    let urdf = fixture().join("robot/hinge.urdf");
    let mut c = Command::new(env!("CARGO_BIN_EXE_uam"));
    c.args([
        "fk",
        "--robot",
        urdf.to_str().unwrap(),
        "--frame",
        "arm",
        "--q",
        Q,
    ])
    .args(extra)
    .current_dir(common::root())
    .stdin(Stdio::null())
    .env_remove("ROS_PACKAGE_PATH");
    if let Some(v) = env {
        c.env("ROS_PACKAGE_PATH", v);
    }
    c.output().unwrap()
}

/// The arm's pose at Q: the base at (1, 2, 3) turned 90 deg about z, the hinge 0.1 m ahead
/// and 0.05 m above the base origin, turned 0.3 rad about z.
fn assert_arm_pose(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let p: Vec<f64> = serde_json::from_value(v["position"].clone()).unwrap();
    for (got, want) in p.iter().zip([1.0, 2.1, 3.05]) {
        assert!((got - want).abs() < 1e-12, "{p:?}");
    }
    let e: Vec<f64> = serde_json::from_value(v["euler_zyx"].clone()).unwrap();
    assert!(
        (e[0] - (std::f64::consts::FRAC_PI_2 + 0.3)).abs() < 1e-12,
        "{e:?}"
    );
    assert!(e[1].abs() < 1e-12 && e[2].abs() < 1e-12, "{e:?}");
}

#[test]
fn a_package_path_to_the_folder_holding_the_package_finds_its_meshes() {
    let share = fixture().join("share");
    assert_arm_pose(&fk(&["--package-path", share.to_str().unwrap()], None));
}

#[test]
fn a_package_path_to_the_package_itself_finds_its_meshes() {
    let package = fixture().join("share/uam_test_meshes");
    assert_arm_pose(&fk(&["--package-path", package.to_str().unwrap()], None));
}

#[test]
fn ros_package_path_is_searched_after_the_command_lines_folders() {
    let share = fixture().join("share");
    // The variable alone, its empty and missing entries passed over.
    let env = format!("/nonexistent-uam-packages::{}", share.display());
    assert_arm_pose(&fk(&[], Some(&env)));
    // A command-line folder without the package is passed over for the variable's.
    let elsewhere = fixture().join("robot");
    assert_arm_pose(&fk(
        &["--package-path", elsewhere.to_str().unwrap()],
        Some(&env),
    ));
}

#[test]
fn a_package_found_nowhere_is_refused_naming_it_and_every_folder_searched() {
    let (a, b) = (
        fixture().join("robot"),
        PathBuf::from("/nonexistent-uam-packages"),
    );
    let o = fk(
        &[
            "--package-path",
            a.to_str().unwrap(),
            "--package-path",
            b.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    let want = format!(
        "package `uam_test_meshes` (in package://uam_test_meshes/meshes/body.stl) not found in: {}, {}, {} (set --package-path or ROS_PACKAGE_PATH)",
        a.display(),
        b.display(),
        fixture().join("robot").display()
    );
    assert!(
        lines[0].starts_with("error: ") && lines[0].ends_with(&want),
        "{stderr}"
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn the_robot_data_files_package_paths_are_searched_relative_to_it() {
    // robot/hinge_rotors.toml says `package_paths = ["../share"]`.
    let urdf = fixture().join("robot/hinge.urdf");
    let data = fixture().join("robot/hinge_rotors.toml");
    let run = |cmd: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_uam"))
            .args(cmd)
            .args(["--data", data.to_str().unwrap()])
            .current_dir(common::root())
            .stdin(Stdio::null())
            .env_remove("ROS_PACKAGE_PATH")
            .output()
            .unwrap()
    };
    let o = run(&["robot", urdf.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        (v["mass"]["total"].as_f64().unwrap() - 1.1).abs() < 1e-12,
        "{v}"
    );
    assert_arm_pose(&run(&[
        "fk",
        "--robot",
        urdf.to_str().unwrap(),
        "--frame",
        "arm",
        "--q",
        Q,
    ]));
}
