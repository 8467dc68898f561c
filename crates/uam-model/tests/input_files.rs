//! Input files are regular files of bounded size: a folder, a FIFO, a device or a file over
//! `MAX_INPUT_BYTES` is refused by name before it is read (a FIFO would block, `/dev/zero` read
//! until memory runs out), for the robot files as for every other input read through
//! `uam_model::input`.
#![cfg(unix)]

use std::path::{Path, PathBuf};

use uam_model::input::{InputProblem, MAX_INPUT_BYTES, read_bytes, read_text};
use uam_model::{ModelError, RobotModel, bundled_robot_path};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("uam-model-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn kind(p: &Path) -> &'static str {
    match read_text(p) {
        Err(InputProblem::NotRegular { kind }) => kind,
        other => panic!("{}: {other:?}", p.display()),
    }
}

#[test]
fn only_regular_files_are_read() {
    let dir = tmp("regular");
    assert_eq!(kind(&dir), "folder");
    assert_eq!(kind(Path::new("/dev/zero")), "character device");
    assert_eq!(kind(Path::new("/dev/null")), "character device");
    let fifo = dir.join("fifo");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        // Refused without opening it (opening a FIFO with no writer blocks).
        assert_eq!(kind(&fifo), "FIFO");
    }
    let file = dir.join("a.toml");
    std::fs::write(&file, "x = 1\n").unwrap();
    assert_eq!(read_text(&file).unwrap(), "x = 1\n");
    // A link to a regular file is that file.
    let link = dir.join("link.toml");
    std::os::unix::fs::symlink(&file, &link).unwrap();
    assert_eq!(read_text(&link).unwrap(), "x = 1\n");
    assert!(matches!(
        read_text(&dir.join("missing")),
        Err(InputProblem::Io(_))
    ));
}

#[test]
fn a_file_read_whole_holds_at_most_the_limit() {
    let dir = tmp("size");
    let path = dir.join("big.urdf");
    let f = std::fs::File::create(&path).unwrap();
    // Sparse: no disk space used.
    f.set_len(MAX_INPUT_BYTES).unwrap();
    assert_eq!(read_bytes(&path).unwrap().len() as u64, MAX_INPUT_BYTES);
    f.set_len(MAX_INPUT_BYTES + 1).unwrap();
    match read_bytes(&path) {
        Err(InputProblem::TooLarge { size, limit }) => {
            assert_eq!((size, limit), (MAX_INPUT_BYTES + 1, MAX_INPUT_BYTES));
        }
        other => panic!("{other:?}"),
    }
    std::fs::write(&path, [0xff, 0xfe]).unwrap();
    assert!(matches!(read_text(&path), Err(InputProblem::NotUtf8)));
}

#[test]
fn the_robot_files_are_input_files_named_in_the_error() {
    let dir = tmp("robot");
    // The URDF as a folder, /dev/zero, and a regular URDF whose data file is a folder.
    let folder = dir.join("robot.urdf");
    std::fs::create_dir(&folder).unwrap();
    for (path, named) in [
        (folder.clone(), folder.clone()),
        (PathBuf::from("/dev/zero"), PathBuf::from("/dev/zero")),
    ] {
        let e = RobotModel::load(&path).unwrap_err();
        assert!(
            matches!(&e, ModelError::InputFile { path: p, problem: InputProblem::NotRegular { .. } } if *p == named),
            "{e}"
        );
        assert!(e.to_string().contains(&named.display().to_string()), "{e}");
    }
    let urdf = dir.join("other.urdf");
    std::fs::copy(bundled_robot_path(), &urdf).unwrap();
    std::fs::create_dir(dir.join("other.toml")).unwrap();
    let e = RobotModel::load(&urdf).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{} is a folder, not a regular file",
            dir.join("other.toml").display()
        )
    );
}
