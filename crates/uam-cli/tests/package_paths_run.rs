//! ROS package paths on the commands that run scenes (issue 29, item 6): a copy of the bundled
//! robot whose hull is drawn by a `package://uam_run_meshes/...` mesh, the package in a folder
//! apart from the URDF, is refused by `run`, `compare`, `render`, `sweep`, `study` and `tune`
//! with exit 2 naming the package, before any output is written, and runs through
//! `--package-path` (`run` also through `ROS_PACKAGE_PATH`; `render` is only seen to refuse,
//! its video needs an adapter). The mesh is a visual only, so `uam run`'s `timeseries.csv` is
//! the bundled robot's byte for byte.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{assert_ok, error_line, fresh, ok_json, read_json, root, tmp, uam_command};

/// The package's name.
const PACKAGE: &str = "uam_run_meshes";

/// The copied robot and the folder that holds its package.
struct Copy {
    urdf: PathBuf,
    share: PathBuf,
}

/// Writes `DIR/robot/am.urdf` (the bundled URDF with the hull's visual box replaced by
/// `package://uam_run_meshes/meshes/body.stl`), its robot data file `am.toml`, and the
/// package `DIR/share/uam_run_meshes/meshes/body.stl` (the fixture's STL).
fn copy(name: &str) -> Copy {
    let dir = tmp(name);
    let urdf = std::fs::read_to_string(root().join("robot/aerial_manipulator.urdf")).unwrap();
    // The hull's visual comes first; its collision box (the same size) stays.
    let hull = r#"<geometry><box size="0.14 0.14 0.05"/></geometry>"#;
    let at = urdf.find(hull).expect("the bundled hull's box");
    assert!(urdf[..at].contains(r#"<visual name="hull">"#));
    let mesh =
        format!(r#"<geometry><mesh filename="package://{PACKAGE}/meshes/body.stl"/></geometry>"#);
    let urdf = urdf.replacen(hull, &mesh, 1);
    std::fs::create_dir_all(dir.join("robot")).unwrap();
    std::fs::write(dir.join("robot/am.urdf"), urdf).unwrap();
    std::fs::copy(
        root().join("robot/aerial_manipulator.toml"),
        dir.join("robot/am.toml"),
    )
    .unwrap();
    let meshes = dir.join("share").join(PACKAGE).join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    std::fs::copy(
        root().join(
            "crates/uam-cli/tests/fixtures/package_meshes/share/uam_test_meshes/meshes/body.stl",
        ),
        meshes.join("body.stl"),
    )
    .unwrap();
    Copy {
        urdf: dir.join("robot/am.urdf"),
        share: dir.join("share"),
    }
}

/// `uam args`, with `ROS_PACKAGE_PATH` set to `env` (unset where `None`).
fn uam_env(args: &[&str], env: Option<&Path>) -> Output {
    let mut c = uam_command(args);
    c.env_remove("ROS_PACKAGE_PATH");
    if let Some(v) = env {
        c.env("ROS_PACKAGE_PATH", v);
    }
    c.output().unwrap()
}

/// Asserts exit 2 with one error line naming the package, its URI and the URDF's folder (the
/// only folder searched), and that `out` was not created.
fn assert_refused(o: &Output, c: &Copy, out: &Path) {
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let line = error_line(o);
    let want = format!(
        "package `{PACKAGE}` (in package://{PACKAGE}/meshes/body.stl) not found in: {} (set --package-path or ROS_PACKAGE_PATH)",
        c.urdf.parent().unwrap().display()
    );
    assert!(
        line.starts_with("error: ") && line.ends_with(&want),
        "{line}"
    );
    assert!(!out.exists(), "{} was created", out.display());
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn run_finds_the_robots_package_through_package_path_and_ros_package_path() {
    let c = copy("run-robot");
    let base = fresh("run-out");
    let out = |n: &str| base.join(n);
    let run = |o: &Path, extra: &[&str], env: Option<&Path>| {
        let mut args = vec![
            "run",
            "scenes/hover.toml",
            "--duration",
            "0.05",
            "--out",
            s(o),
        ];
        args.extend_from_slice(extra);
        uam_env(&args, env)
    };
    let robot = ["--robot", s(&c.urdf)];
    assert_refused(&run(&out("none"), &robot, None), &c, &out("none"));

    let flag = [&robot[..], &["--package-path", s(&c.share)]].concat();
    let o = run(&out("flag"), &flag, None);
    assert_eq!(ok_json(&o)["complete"], true);
    // The mesh is read at load and drawn: no warning names it.
    assert!(
        !String::from_utf8_lossy(&o.stderr)
            .contains(&format!("package://{PACKAGE}/meshes/body.stl")),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_ok(&run(&out("env"), &robot, Some(&c.share)));
    assert_ok(&run(&out("bundled"), &[], None));
    let series = |n: &str| std::fs::read(out(n).join("timeseries.csv")).unwrap();
    assert_eq!(series("flag"), series("bundled"));
    assert_eq!(series("env"), series("bundled"));
    // The summary names the copied robot.
    let summary = read_json(&out("flag").join("summary.json"));
    assert!(summary.to_string().contains("am.urdf"), "{summary}");
}

#[test]
fn sweep_passes_the_package_path_to_every_run_and_records_it() {
    let c = copy("sweep-robot");
    let out = fresh("sweep-out");
    let args = [
        "sweep",
        "scenes/hover.toml",
        "--robot",
        s(&c.urdf),
        "--seeds",
        "2",
        "--controller",
        "dob-flc",
        "--duration",
        "0.05",
        "--jobs",
        "1",
        "--out",
        s(&out),
    ];
    assert_refused(&uam_env(&args, None), &c, &out);
    let with = [&args[..], &["--package-path", s(&c.share)]].concat();
    let v = ok_json(&uam_env(&with, None));
    assert_eq!(
        (v["runs"].as_u64(), v["finished"].as_u64()),
        (Some(2), Some(2)),
        "{v}"
    );
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 3, "{runs}");
    // sweep.json's command line holds the option, as it holds the others.
    let m = read_json(&out.join("sweep.json"));
    let command: Vec<&str> = m["command"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    let i = command.iter().position(|a| *a == "--package-path").unwrap();
    assert_eq!(command[i + 1], s(&c.share));
    // The same command resumes the finished sweep: nothing runs again.
    let again = ok_json(&uam_env(&with, None));
    assert_eq!(again["ran"].as_u64(), Some(0), "{again}");
}

#[test]
fn compare_and_study_find_the_package_through_package_path() {
    let c = copy("cs-robot");
    let package = ["--package-path", s(&c.share)];
    let out = fresh("compare-out");
    let args = [
        "compare",
        "scenes/hover.toml",
        "--robot",
        s(&c.urdf),
        "--duration",
        "0.05",
        "--out",
        s(&out),
    ];
    assert_refused(&uam_env(&args, None), &c, &out);
    assert_ok(&uam_env(&[&args[..], &package[..]].concat(), None));

    let out = fresh("study-out");
    let args = [
        "study",
        "scenes/hover.toml",
        "--robot",
        s(&c.urdf),
        "--seeds",
        "2",
        "--duration",
        "0.05",
        "--resamples",
        "100",
        "--jobs",
        "1",
        "--out",
        s(&out),
    ];
    assert_refused(&uam_env(&args, None), &c, &out);
    assert_ok(&uam_env(&[&args[..], &package[..]].concat(), None));
    assert!(out.join("study.json").is_file());
}

#[test]
fn tune_finds_the_package_through_package_path_and_render_refuses_it_without() {
    let c = copy("tr-robot");
    let out = fresh("tune-out");
    let args = [
        "tune",
        "scenes/hover.toml",
        "--controller",
        "dob-flc",
        "--robot",
        s(&c.urdf),
        "--duration",
        "0.05",
        "--budget",
        "4",
        "--particles",
        "2",
        "--seeds",
        "1",
        "--holdout",
        "1",
        "--no-rapier",
        "--jobs",
        "1",
        "--out",
        s(&out),
    ];
    assert_refused(&uam_env(&args, None), &c, &out);
    let v = ok_json(&uam_env(
        &[&args[..], &["--package-path", s(&c.share)]].concat(),
        None,
    ));
    assert_eq!(v["evaluations"].as_u64(), Some(4), "{v}");
    assert!(out.join("gains.toml").is_file());

    let video = fresh("render-out").join("hover.mp4");
    let o = uam_env(
        &[
            "render",
            "scenes/hover.toml",
            "--robot",
            s(&c.urdf),
            "--duration",
            "0.05",
            "--out",
            s(&video),
        ],
        None,
    );
    assert_refused(&o, &c, &video);
}
