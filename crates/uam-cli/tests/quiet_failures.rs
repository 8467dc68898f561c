//! The smaller ways a command could fail loudly or mislead: a closed stdout ends a command
//! quietly (no panic, no backtrace); a robot data file's parse error never quotes the file's
//! content; control characters in names are escaped in the error line; a mesh that is a
//! folder, a FIFO or a device is named as such (not as missing) and a mesh over the size
//! limit is refused; a force task whose tool never touches warns; the test-only controller
//! is not offered in `--help`.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Stdio;

use common::{edited_scene, error_line, root, tmp, uam, uam_command};

#[test]
fn a_closed_stdout_ends_a_command_quietly() {
    let q = "0,0,1,0,0,0,0.3,0.2";
    let mut child = uam_command(&["model", "--q", q, "--qd", q])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read nothing and close the pipe at once, as `| head -c 0` would.
    drop(child.stdout.take());
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    assert!(
        !err.contains("panicked") && !err.contains("Broken pipe"),
        "{err}"
    );
    assert_eq!(status.code(), Some(0), "{err}");
}

/// A copy of the bundled robot in a fresh folder, its data file replaced by `data`.
fn robot_with_data(name: &str, data: &str) -> PathBuf {
    let d = tmp(name);
    std::fs::copy(
        root().join("robot/aerial_manipulator.urdf"),
        d.join("aerial_manipulator.urdf"),
    )
    .unwrap();
    std::fs::write(d.join("aerial_manipulator.toml"), data).unwrap();
    d.join("aerial_manipulator.urdf")
}

#[test]
fn a_robot_data_parse_error_does_not_quote_the_file() {
    let secret = "token = ghp_SECRETSECRETSECRET and more";
    let urdf = robot_with_data("secret-data", secret);
    let o = uam(&[
        "fk",
        "--robot",
        urdf.to_str().unwrap(),
        "--q",
        "0,0,1,0,0,0,0,0",
    ]);
    let line = error_line(&o);
    assert_eq!(o.status.code(), Some(2), "{line}");
    assert!(
        line.contains("aerial_manipulator.toml") && line.contains("line 1"),
        "{line}"
    );
    assert!(
        !line.contains("SECRET"),
        "the error quotes the file: {line}"
    );
}

#[test]
fn control_characters_in_a_name_are_escaped_in_the_error_line() {
    let d = tmp("ctrl-name");
    let scene = d.join("bad\u{1b}[31mname\nnext.toml");
    let o = uam(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !err.contains('\u{1b}'),
        "a raw escape reached stderr: {err:?}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
    assert!(err.contains("\\u{1b}[31mname"), "{err:?}");
}

/// The bundled robot with its base's visual replaced by the mesh `mesh` (a path).
fn robot_with_mesh(name: &str, mesh: &Path) -> PathBuf {
    let d = tmp(name);
    let urdf = std::fs::read_to_string(root().join("robot/aerial_manipulator.urdf")).unwrap();
    let at = urdf.find("<visual>").expect("the URDF has a visual");
    let end = at + urdf[at..].find("</visual>").unwrap() + "</visual>".len();
    let replaced = format!(
        "{}<visual><geometry><mesh filename=\"{}\"/></geometry></visual>{}",
        &urdf[..at],
        mesh.display(),
        &urdf[end..]
    );
    std::fs::write(d.join("aerial_manipulator.urdf"), replaced).unwrap();
    std::fs::copy(
        root().join("robot/aerial_manipulator.toml"),
        d.join("aerial_manipulator.toml"),
    )
    .unwrap();
    d.join("aerial_manipulator.urdf")
}

#[test]
fn a_mesh_that_is_not_a_regular_file_or_too_large_is_named_as_such() {
    let d = tmp("meshes");
    let folder = d.join("folder.stl");
    std::fs::create_dir_all(&folder).unwrap();
    let big = d.join("big.stl");
    let f = std::fs::File::create(&big).unwrap();
    // Sparse: no disk used.
    f.set_len(65 << 20).unwrap();
    let mut cases = vec![
        (folder, "is a folder"),
        (PathBuf::from("/dev/zero"), "not a regular file"),
        (big, "more than the limit"),
    ];
    let fifo = d.join("fifo.stl");
    if std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        cases.push((fifo, "not a regular file"));
    }
    for (i, (mesh, says)) in cases.iter().enumerate() {
        let urdf = robot_with_mesh(&format!("mesh-{i}"), mesh);
        let o = uam(&[
            "fk",
            "--robot",
            urdf.to_str().unwrap(),
            "--q",
            "0,0,1,0,0,0,0,0",
        ]);
        let line = error_line(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {line}", mesh.display());
        assert!(
            line.contains(says) && !line.contains("does not exist"),
            "{}: {line}",
            mesh.display()
        );
    }
}

#[test]
fn a_force_task_whose_tool_never_touches_warns() {
    let d = tmp("no-touch");
    let scene = d.join("push.toml");
    // The surface 20 cm lower: the admittance moves the tool down 2 N / 40 N s/m = 5 cm/s,
    // not enough to reach it before the run ends.
    std::fs::write(
        &scene,
        edited_scene(
            "scenes/push_frictionless.toml",
            &[
                ("duration", Some("4.0")),
                ("force.end", Some("3.9")),
                ("force.hold", Some("[3.5, 3.9]")),
                ("stands[0].top", Some("[0.0, 0.0, 0.3]")),
            ],
        ),
    )
    .unwrap();
    let o = uam(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning:") && err.contains("never touched the surface"),
        "{err}"
    );
}

#[test]
fn the_test_only_controller_is_not_offered_in_help() {
    for args in [&["run", "--help"][..], &["sweep", "--help"][..]] {
        let o = uam(args);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success());
        assert!(!text.contains("dob-pd-slow"), "{args:?}: {text}");
    }
    let o = uam(&[
        "run",
        "scenes/hover.toml",
        "--out",
        "/nonexistent/x",
        "--controller",
        "nope",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("dob-pd-slow"), "{err}");
}
