//! Shared helpers of the CLI tests: scene files edited in place with `toml_edit`, keeping their
//! shape (comments, order, `[[array]]` items) so errors still point at real lines.
#![allow(dead_code, unreachable_pub)]

use std::path::{Path, PathBuf};

use toml_edit::{DocumentMut, Item, Value};

/// The workspace root (the binary's working directory in tests).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh, empty folder under the system's temporary folder.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("uam-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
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
