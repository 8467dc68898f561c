//! The figures of a run of any robot ([`crate::any_run`]), drawn from its `timeseries.csv`
//! by column name, so they are sized by the model: `base.png` (the base's position and
//! attitude against their references), `joints.png` (each joint coordinate against its
//! reference, with its URDF position limits; robots with joints only), `actuators.png`
//! (every rotor's thrust with the rotors' limits, each joint's effort with its URDF effort
//! limit) and, where the run has a tool frame, `tool.png` (its position against its
//! reference, and the length of the error). Units follow the coordinate: m for the base's
//! position and a prismatic joint, rad otherwise; N or N m for an effort.

use std::path::{Path, PathBuf};

use uam_model::aerial_robot::AerialRobot;

use crate::plot::{DESIRED, Panel, Series, nth_color, panels};
use crate::timeseries;

/// The columns of `csv` read for the figures, thinned to `max_rows`, by name.
struct Columns {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Columns {
    fn read(csv: &Path, names: Vec<String>, max_rows: usize) -> anyhow::Result<Self> {
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let rows = timeseries::read_columns(csv, &refs, Some(max_rows))?;
        Ok(Self { names, rows })
    }

    /// `(t, value)` of the column `name` (always one of those read).
    fn points(&self, name: &str) -> Vec<(f64, f64)> {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .expect("a column read for the figures");
        self.rows.iter().map(|r| (r[0], r[i])).collect()
    }

    fn line(&self, label: &str, name: &str, k: usize, dashed: bool) -> Series {
        Series {
            label: label.to_owned(),
            points: self.points(name),
            color: if dashed { DESIRED } else { nth_color(k) },
            dashed,
        }
    }

    /// `name` against `name_ref`, titled `title`, with `limits`.
    fn tracked(&self, title: String, name: &str, limits: Vec<f64>) -> Panel {
        Panel {
            title,
            series: vec![
                self.line("reference", &format!("{name}_ref"), 0, true),
                self.line("actual", name, 0, false),
            ],
            limits,
        }
    }
}

/// The unit of coordinate `i` of `robot`.
fn unit(robot: &AerialRobot, i: usize) -> &'static str {
    if robot.model.is_linear(i) { "m" } else { "rad" }
}

/// Draws the figures of the run whose CSV is `csv` into `dir` (see the module docs), each
/// series thinned to `max_rows` points, titled `title`; the files written, in order.
pub fn draw_any(
    dir: &Path,
    csv: &Path,
    robot: &AerialRobot,
    tool: bool,
    title: &str,
    max_rows: usize,
) -> anyhow::Result<Vec<PathBuf>> {
    let names = robot.model.coordinates().names();
    let joints = &names[6..];
    let rotors = robot.rotors.len();
    let mut wanted = vec!["t".to_string()];
    for n in names {
        wanted.push(n.clone());
        wanted.push(format!("{n}_ref"));
    }
    wanted.extend((0..rotors).map(|i| format!("thrust_{i}")));
    wanted.extend(joints.iter().map(|n| format!("effort_{n}")));
    if tool {
        for suffix in ["", "_ref"] {
            wanted.extend(["x", "y", "z"].map(|a| format!("tool_{a}{suffix}")));
        }
    }
    let c = Columns::read(csv, wanted, max_rows)?;
    let mut files = Vec::new();
    let mut save = |name: &str, what: &str, cols: usize, p: Vec<Panel>| -> anyhow::Result<()> {
        let path = dir.join(name);
        panels(&path, &format!("{title}: {what}"), cols, &p, &[])?;
        files.push(path);
        Ok(())
    };
    let label = |i: usize| format!("{} ({})", names[i], unit(robot, i));

    // The base: position, then roll, pitch and yaw (the paper's Fig. 7 order).
    let p = [0usize, 1, 2, 5, 4, 3]
        .iter()
        .map(|&i| c.tracked(label(i), &names[i], Vec::new()))
        .collect();
    save("base.png", "base coordinates", 3, p)?;

    let limits = robot.model.limits();
    if !joints.is_empty() {
        let p = (6..names.len())
            .map(|i| {
                let l = limits[i].map_or_else(Vec::new, |l| vec![l.lower, l.upper]);
                c.tracked(label(i), &names[i], l)
            })
            .collect();
        save("joints.png", "joint coordinates", 3.min(joints.len()), p)?;
    }

    // Every rotor in one panel, each joint's effort in its own.
    let lo = robot.rotors.thrust_min().fold(f64::INFINITY, f64::min);
    let hi = robot.rotors.thrust_max().fold(f64::NEG_INFINITY, f64::max);
    let mut p = vec![Panel {
        title: "rotor thrusts (N)".into(),
        series: (0..rotors)
            .map(|i| c.line(&format!("rotor {i}"), &format!("thrust_{i}"), i, false))
            .collect(),
        limits: vec![lo, hi],
    }];
    for (j, n) in joints.iter().enumerate() {
        let i = 6 + j;
        let u = if robot.model.is_linear(i) { "N" } else { "N m" };
        p.push(Panel {
            title: format!("{n} effort ({u})"),
            series: vec![c.line("effort", &format!("effort_{n}"), 0, false)],
            limits: limits[i].map_or_else(Vec::new, |l| vec![-l.effort, l.effort]),
        });
    }
    save("actuators.png", "actuator efforts and limits", 2, p)?;

    if tool {
        let mut p: Vec<Panel> = ["x", "y", "z"]
            .iter()
            .map(|a| c.tracked(format!("tool {a} (m)"), &format!("tool_{a}"), Vec::new()))
            .collect();
        let at = |n: &str| c.names.iter().position(|h| h == n).expect("a tool column");
        let pairs: Vec<(usize, usize)> = ["x", "y", "z"]
            .iter()
            .map(|a| (at(&format!("tool_{a}")), at(&format!("tool_{a}_ref"))))
            .collect();
        let error = c
            .rows
            .iter()
            .map(|r| {
                let e: f64 = pairs.iter().map(|&(i, j)| (r[j] - r[i]).powi(2)).sum();
                (r[0], e.sqrt())
            })
            .collect();
        p.push(Panel {
            title: "tool position error (m)".into(),
            series: vec![Series {
                label: "|reference - actual|".into(),
                points: error,
                color: nth_color(0),
                dashed: false,
            }],
            limits: Vec::new(),
        });
        save("tool.png", "tool frame", 2, p)?;
    }
    Ok(files)
}
