//! Shared helpers of the CLI tests: the `uam` binary run in the workspace root, fresh temporary
//! folders, the checks of its output (success with JSON, one error line), and scene files
//! edited in place with `toml_edit`, keeping their shape (comments, order, `[[array]]` items)
//! so errors still point at real lines.
#![allow(dead_code, unreachable_pub)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use toml_edit::{DocumentMut, Item, Value};

/// The workspace root (the binary's working directory in tests).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh path under the system's temporary folder, named after the test process and
/// `name`; whatever was there is removed and nothing is created (for commands that create
/// their output folder themselves).
pub fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("uam-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A fresh, empty folder under the system's temporary folder.
pub fn tmp(name: &str) -> PathBuf {
    let d = fresh(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The `uam` binary with `args`, to run in the workspace root with stdin closed.
pub fn uam_command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_uam"));
    c.args(args).current_dir(root()).stdin(Stdio::null());
    c
}

/// Runs `uam args` in the workspace root to its end; its exit status and output.
pub fn uam(args: &[&str]) -> Output {
    uam_command(args).output().expect("uam runs")
}

/// Asserts that the command succeeded (else its exit code and stderr).
pub fn assert_ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Asserts that the command succeeded; the JSON it printed on stdout.
pub fn ok_json(o: &Output) -> serde_json::Value {
    assert_ok(o);
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// The JSON file at `path`, parsed.
pub fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{} is not JSON: {e}", path.display()))
}

/// The error line of a failed command: one line, or clap's usage error whose further lines
/// are only its usage and its pointer to `--help`.
pub fn error_line(o: &Output) -> String {
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    for l in e.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        assert!(
            l.starts_with("Usage:") || l.starts_with("For more information") || l.starts_with(' '),
            "not one line: {e}"
        );
    }
    e.lines().next().unwrap_or_default().to_string()
}

enum Segment {
    Key(String),
    Index(usize),
}

/// `waypoints[0].time` -> `[Key(waypoints), Index(0), Key(time)]`.
fn segments(path: &str) -> Vec<Segment> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let mut pieces = part.split('[');
        out.push(Segment::Key(pieces.next().unwrap().to_string()));
        for p in pieces {
            let i = p.trim_end_matches(']');
            out.push(Segment::Index(
                i.parse()
                    .unwrap_or_else(|_| panic!("bad index `{i}` in `{path}`")),
            ));
        }
    }
    out
}

/// Applies `edits` to the TOML `text`: each `(dotted key, raw TOML value)` sets the key (tables
/// created as needed), or deletes it when the value is `None`. `[[array]]` items and array
/// elements are addressed as `waypoints[0].time` and `initial.q[6]`.
pub fn edit(text: &str, edits: &[(&str, Option<&str>)]) -> String {
    let mut doc: DocumentMut = text.parse().expect("base scene is TOML");
    for &(path, raw) in edits {
        let segs = segments(path);
        let (last, parents) = segs.split_last().expect("non-empty key");
        let mut item: &mut Item = doc.as_item_mut();
        for s in parents {
            item = match s {
                Segment::Key(k) => {
                    let t = item
                        .as_table_like_mut()
                        .unwrap_or_else(|| panic!("`{path}`: `{k}`'s parent is not a table"));
                    if t.get(k).is_none() {
                        t.insert(k, toml_edit::table());
                    }
                    t.get_mut(k).unwrap()
                }
                Segment::Index(i) => item
                    .get_mut(*i)
                    .unwrap_or_else(|| panic!("`{path}`: no item {i}")),
            };
        }
        let value = raw.map(|r| {
            r.parse::<Value>()
                .unwrap_or_else(|e| panic!("`{path}` = `{r}` is not a TOML value: {e}"))
        });
        match (last, value) {
            (Segment::Key(k), Some(v)) => {
                item.as_table_like_mut()
                    .unwrap_or_else(|| panic!("`{path}`: parent is not a table"))
                    .insert(k, toml_edit::value(v));
            }
            (Segment::Key(k), None) => {
                item.as_table_like_mut()
                    .unwrap_or_else(|| panic!("`{path}`: parent is not a table"))
                    .remove(k)
                    .unwrap_or_else(|| panic!("`{path}`: nothing to delete"));
            }
            (Segment::Index(i), Some(v)) => {
                item.as_array_mut()
                    .unwrap_or_else(|| panic!("`{path}`: not an array"))
                    .replace(*i, v);
            }
            (Segment::Index(i), None) => match item {
                Item::ArrayOfTables(a) => {
                    a.remove(*i);
                }
                other => {
                    other
                        .as_array_mut()
                        .unwrap_or_else(|| panic!("`{path}`: not an array"))
                        .remove(*i);
                }
            },
        }
    }
    doc.to_string()
}

/// A shipped scene (`scenes/hover.toml`) with `edits` applied.
pub fn edited_scene(scene: &str, edits: &[(&str, Option<&str>)]) -> String {
    let text = std::fs::read_to_string(root().join(scene))
        .unwrap_or_else(|e| panic!("cannot read {scene}: {e}"));
    edit(&text, edits)
}
