//! Scene variants: `--vary KEY=SPEC` (a numeric scene key and the values a sweep gives it) and
//! the other edits a batch makes to a scene (`--engine`), applied to the scene's TOML *text*
//! with `toml_edit`, which keeps the rest of the file as written. The edited text then goes
//! through [`uam_run::scene::Scene::parse`], so every check of a scene file applies to every variant and an
//! error names the key.

use std::path::Path;

use serde::{Deserialize, Serialize};
use toml_edit::{DocumentMut, Item, TableLike, Value};

use crate::sweep_error::SweepError;
use uam_run::scene::EngineKind;

/// One varied key: `payload.mass=0.05:0.30:6` (6 values from 0.05 to 0.30, both ends
/// included) or `wind.mean_speed=0,2,4,6` (a list).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// The dotted key, with `[i]` for array elements (`stands[1].top[2]`); also the column's
    /// name in `runs.csv`.
    pub key: String,
    /// The values, in the order given.
    pub values: Vec<f64>,
}

/// Keys a sweep sets by its own options.
const OWN_OPTIONS: [(&str, &str); 3] = [
    ("seed", "--seeds"),
    ("engine", "--engine"),
    ("controller.type", "--controller"),
];

fn syntax(arg: &str, why: impl Into<String>) -> SweepError {
    SweepError::VarySyntax {
        arg: arg.to_string(),
        why: why.into(),
    }
}

fn number(arg: &str, s: &str) -> Result<f64, SweepError> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(syntax(
            arg,
            format!("`{}` is not a finite number", s.trim()),
        )),
    }
}

impl Vary {
    /// Parses `KEY=A:B:N` or `KEY=a,b,c`.
    pub fn parse(arg: &str) -> Result<Self, SweepError> {
        let (key, spec) = arg
            .split_once('=')
            .ok_or_else(|| syntax(arg, "expected KEY=A:B:N or KEY=a,b,c"))?;
        let key = key.trim().to_string();
        KeyPath::parse_key(&key).map_err(|why| syntax(arg, why))?;
        if let Some((_, opt)) = OWN_OPTIONS.iter().find(|(k, _)| *k == key) {
            return Err(syntax(arg, format!("`{key}` is set with {opt}")));
        }
        let values = if spec.contains(':') {
            let parts: Vec<&str> = spec.split(':').collect();
            if parts.len() != 3 {
                return Err(syntax(
                    arg,
                    "a grid is A:B:N (N values, both ends included)",
                ));
            }
            let (a, b) = (number(arg, parts[0])?, number(arg, parts[1])?);
            let n: u128 = parts[2]
                .trim()
                .parse()
                .ok()
                .filter(|n| *n >= 1)
                .ok_or_else(|| {
                    syntax(
                        arg,
                        format!("N = `{}` must be a whole number >= 1", parts[2]),
                    )
                })?;
            let n = uam_run::limits::vary_values(&format!("--vary {arg}"), n)? as usize;
            if n > 1 && a == b {
                return Err(syntax(
                    arg,
                    "A and B are equal: the grid would repeat one value",
                ));
            }
            if n == 1 && a != b {
                // A:B:1 would run A alone and drop B: say which value is meant.
                return Err(syntax(
                    arg,
                    format!(
                        "a grid of one value needs A = B ({} != {}): give the value alone as KEY={}",
                        parts[0].trim(),
                        parts[1].trim(),
                        parts[0].trim()
                    ),
                ));
            }
            (0..n)
                .map(|i| {
                    if n == 1 {
                        a
                    } else if i == n - 1 {
                        b
                    } else {
                        a + (b - a) * i as f64 / (n - 1) as f64
                    }
                })
                .collect()
        } else {
            uam_run::limits::vary_values(
                &format!("--vary {arg}"),
                spec.split(',').count() as u128,
            )?;
            spec.split(',')
                .map(|s| number(arg, s))
                .collect::<Result<Vec<_>, _>>()?
        };
        for (i, v) in values.iter().enumerate() {
            if values[..i].contains(v) {
                return Err(syntax(arg, format!("{v} is listed twice")));
            }
        }
        Ok(Self { key, values })
    }
}

/// Checks that no key is varied twice (`--vary wind.mean_speed=1,2 --vary
/// wind.mean_speed=3` would run every condition at the last value under the first's labels):
/// every command that takes `--vary` calls it before anything else.
pub fn check_distinct(vary: &[Vary]) -> Result<(), SweepError> {
    for (i, v) in vary.iter().enumerate() {
        if vary[..i].iter().any(|w| w.key == v.key) {
            return Err(key_error(
                &v.key,
                "is varied twice: give all its values in one --vary",
            ));
        }
    }
    Ok(())
}

/// One step of a dotted key.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Name(String),
    Index(usize),
}

/// Parsing of dotted keys (`a.b[2].c`).
struct KeyPath;

impl KeyPath {
    fn parse_key(key: &str) -> Result<Vec<Step>, String> {
        let bad =
            || format!("`{key}` is not a dotted key such as payload.mass or stands[1].top[2]");
        if key.is_empty() {
            return Err(bad());
        }
        let mut steps = Vec::new();
        for part in key.split('.') {
            let (name, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            if name.is_empty()
                || !name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err(bad());
            }
            steps.push(Step::Name(name.to_string()));
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(bad)?;
                let index: usize = rest[1..close].parse().map_err(|_| bad())?;
                steps.push(Step::Index(index));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(bad());
                }
            }
        }
        Ok(steps)
    }
}

/// The scene text being edited.
#[derive(Debug, Clone)]
pub struct SceneText {
    doc: DocumentMut,
}

fn key_error(key: &str, why: impl Into<String>) -> SweepError {
    SweepError::VaryKey {
        key: key.to_string(),
        why: why.into(),
    }
}

/// The value to write: an integer where the key holds one (or is absent) and `v` is whole,
/// else a float.
fn new_value(key: &str, old: Option<&Value>, v: f64) -> Result<Value, SweepError> {
    let whole = v.fract() == 0.0 && v.abs() <= 9.007_199_254_740_992e15;
    match old {
        Some(Value::Integer(_)) if !whole => Err(key_error(
            key,
            format!("takes whole numbers (the scene has an integer there), not {v}"),
        )),
        Some(Value::Integer(_)) | None if whole => Ok(Value::from(v as i64)),
        Some(Value::Integer(_)) | Some(Value::Float(_)) | None => Ok(Value::from(v)),
        Some(other) => Err(key_error(
            key,
            format!("is a {} in the scene, not a number", other.type_name()),
        )),
    }
}

fn set_value(key: &str, slot: &mut Value, v: f64) -> Result<(), SweepError> {
    let mut new = new_value(key, Some(slot), v)?;
    *new.decor_mut() = slot.decor().clone();
    *slot = new;
    Ok(())
}

fn in_table(key: &str, t: &mut dyn TableLike, path: &[Step], v: f64) -> Result<(), SweepError> {
    let Some((Step::Name(name), rest)) = path.split_first() else {
        return Err(key_error(key, "an index must follow an array"));
    };
    match t.get_mut(name) {
        Some(child) => in_item(key, child, rest, v),
        None if rest.is_empty() => {
            // An absent key: written, so that `Scene::parse` accepts it (a field with a
            // default) or names it (an unknown field).
            t.insert(name, Item::Value(new_value(key, None, v)?));
            Ok(())
        }
        None if rest.iter().all(|s| matches!(s, Step::Name(_))) => {
            // An absent table (`physics.friction` in a scene without `[physics]`).
            let mut table = toml_edit::Table::new();
            table.set_implicit(true);
            t.insert(name, Item::Table(table));
            let child = t.get_mut(name).expect("just inserted");
            in_item(key, child, rest, v)
        }
        None => Err(key_error(key, format!("the scene has no `{name}`"))),
    }
}

fn in_item(key: &str, item: &mut Item, path: &[Step], v: f64) -> Result<(), SweepError> {
    match path.first() {
        None => match item.as_value_mut() {
            Some(slot) => set_value(key, slot, v),
            None => Err(key_error(key, "is a table in the scene, not a number")),
        },
        Some(Step::Name(_)) => match item.as_table_like_mut() {
            Some(t) => in_table(key, t, path, v),
            None => Err(key_error(key, "goes through a value that is not a table")),
        },
        Some(Step::Index(i)) => {
            let i = *i;
            if let Some(tables) = item.as_array_of_tables_mut() {
                let n = tables.len();
                let t = tables
                    .get_mut(i)
                    .ok_or_else(|| key_error(key, format!("index {i}: the scene has {n}")))?;
                if path.len() == 1 {
                    return Err(key_error(key, "is a table in the scene, not a number"));
                }
                in_table(key, t, &path[1..], v)
            } else if let Some(a) = item.as_array_mut() {
                let n = a.len();
                let slot = a
                    .get_mut(i)
                    .ok_or_else(|| key_error(key, format!("index {i}: the array has {n}")))?;
                in_value(key, slot, &path[1..], v)
            } else {
                Err(key_error(key, "indexes a value that is not an array"))
            }
        }
    }
}

fn in_value(key: &str, slot: &mut Value, path: &[Step], v: f64) -> Result<(), SweepError> {
    match path.first() {
        None => set_value(key, slot, v),
        Some(Step::Name(_)) => match slot.as_inline_table_mut() {
            Some(t) => in_table(key, t, path, v),
            None => Err(key_error(key, "goes through a value that is not a table")),
        },
        Some(Step::Index(i)) => {
            let i = *i;
            let a = slot
                .as_array_mut()
                .ok_or_else(|| key_error(key, "indexes a value that is not an array"))?;
            let n = a.len();
            let inner = a
                .get_mut(i)
                .ok_or_else(|| key_error(key, format!("index {i}: the array has {n}")))?;
            in_value(key, inner, &path[1..], v)
        }
    }
}

impl SceneText {
    /// Parses a scene's text as TOML (the scene's own checks come with [`SceneText::check`]).
    pub fn parse(text: &str, path: &Path) -> Result<Self, SweepError> {
        let doc = text
            .parse::<DocumentMut>()
            .map_err(|e| SweepError::BadFile {
                path: path.to_path_buf(),
                why: e.to_string().replace('\n', " "),
            })?;
        Ok(Self { doc })
    }

    /// Sets the number at `key` (written if absent).
    pub fn set_number(&mut self, key: &str, v: f64) -> Result<(), SweepError> {
        let path = KeyPath::parse_key(key).map_err(|why| key_error(key, why))?;
        in_table(key, self.doc.as_table_mut(), &path, v)
    }

    /// Sets `engine`.
    pub fn set_engine(&mut self, engine: EngineKind) {
        self.doc["engine"] = toml_edit::value(engine.name());
    }

    /// Makes a relative `robot = "..."` absolute, resolved from `scene_dir` (a variant is
    /// written into another folder than its scene).
    pub fn absolute_robot(&mut self, scene_dir: &Path) {
        let Some(robot) = self.doc.get("robot").and_then(Item::as_str) else {
            return;
        };
        let p = Path::new(robot);
        if p.is_relative() {
            let abs = std::path::absolute(scene_dir.join(p)).unwrap_or_else(|_| scene_dir.join(p));
            self.doc["robot"] = toml_edit::value(abs.to_string_lossy().to_string());
        }
    }

    /// The text.
    pub fn text(&self) -> String {
        self.doc.to_string()
    }
}

/// Every combination of the varied values (the first key varies slowest), as indices into
/// each [`Vary::values`]; one empty combination without `--vary`.
pub fn combinations(vary: &[Vary]) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new()];
    for v in vary {
        out = out
            .into_iter()
            .flat_map(|c| {
                (0..v.values.len()).map(move |i| {
                    let mut c = c.clone();
                    c.push(i);
                    c
                })
            })
            .collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_include_both_ends_and_lists_keep_their_order() {
        let v = Vary::parse("payload.mass=0.05:0.30:6").unwrap();
        assert_eq!(v.values.len(), 6);
        assert_eq!(v.values[0], 0.05);
        assert_eq!(v.values[5], 0.30);
        assert!((v.values[1] - 0.10).abs() < 1e-15);
        assert_eq!(
            Vary::parse("wind.mean_speed=0,2,4,6").unwrap().values,
            [0.0, 2.0, 4.0, 6.0]
        );
        for bad in [
            "x", "a=1:2", "a=1:2:0", "a=1,x", "seed=1,2", "a..b=1", "a=1,1",
        ] {
            assert!(Vary::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_grid_of_one_value_means_that_value_only() {
        assert_eq!(Vary::parse("a=3:3:1").unwrap().values, [3.0]);
        let e = Vary::parse("a=3:5:1").unwrap_err().to_string();
        assert!(
            e.contains("a grid of one value needs A = B (3 != 5)"),
            "{e}"
        );
    }

    #[test]
    fn a_key_varied_twice_is_refused() {
        let one = [Vary::parse("a=1,2").unwrap(), Vary::parse("b=3").unwrap()];
        assert!(check_distinct(&one).is_ok());
        let twice = [
            Vary::parse("a=1,2").unwrap(),
            Vary::parse("b=3").unwrap(),
            Vary::parse("a=3").unwrap(),
        ];
        let e = check_distinct(&twice).unwrap_err().to_string();
        assert_eq!(
            e,
            "--vary a: is varied twice: give all its values in one --vary"
        );
    }

    #[test]
    fn edits_keep_the_rest_of_the_text_and_reach_arrays_of_tables() {
        let t = "# c\nname = \"a\"\n[payload]\nmass = 0.15 # kg\nstand = 0\n[[stands]]\ntop = [0.0, 0.0, 0.5]\n[[stands]]\ntop = [1.0, 0.6, 0.4]\n";
        let mut s = SceneText::parse(t, Path::new("t.toml")).unwrap();
        s.set_number("payload.mass", 0.3).unwrap();
        s.set_number("stands[1].top[2]", 0.45).unwrap();
        s.set_number("payload.stand", 1.0).unwrap();
        s.set_number("physics.friction", 0.5).unwrap();
        let out = s.text();
        assert!(out.contains("# c\n"), "{out}");
        assert!(out.contains("mass = 0.3 # kg"), "{out}");
        assert!(out.contains("top = [1.0, 0.6, 0.45]"), "{out}");
        assert!(out.contains("stand = 1\n"), "{out}");
        assert!(out.contains("[physics]\nfriction = 0.5"), "{out}");
        assert!(s.set_number("payload.stand", 0.5).is_err());
        assert!(s.set_number("name", 1.0).is_err());
        assert!(s.set_number("stands[2].top[0]", 1.0).is_err());
    }

    #[test]
    fn combinations_vary_the_first_key_slowest() {
        let v = [
            Vary::parse("a=1,2").unwrap(),
            Vary::parse("b=1,2,3").unwrap(),
        ];
        let c = combinations(&v);
        assert_eq!(c.len(), 6);
        assert_eq!(c[0], [0, 0]);
        assert_eq!(c[1], [0, 1]);
        assert_eq!(c[3], [1, 0]);
        assert_eq!(combinations(&[]), vec![Vec::<usize>::new()]);
    }
}
