//! `timeseries.csv`: one row per logged frame, a header row, plain numbers (shortest
//! round-trip formatting, so a run reads back bit-identical and a digest is reproducible).
//! Columns are documented in `docs/outputs.md`; `read` parses them back into frames for
//! rendering or recording a saved run.

use std::io::{BufRead, Write};
use std::path::Path;

use anyhow::{Context, anyhow};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use uam_control::config::COORDINATES;
use uam_model::Transform;
use uam_model::math::{Vector6, Vector8};
use uam_model::record::Frame;

use crate::summary::TASK;

/// The input names.
pub const INPUTS: [&str; 6] = ["F1", "F2", "F3", "F4", "tau1", "tau2"];

/// The header row's names.
pub fn columns() -> Vec<String> {
    let mut c = vec!["time".to_string()];
    c.extend(COORDINATES.iter().map(|n| n.to_string()));
    c.extend(COORDINATES.iter().map(|n| format!("{n}_des")));
    c.extend(TASK.iter().map(|n| n.to_string()));
    c.extend(TASK.iter().map(|n| format!("{n}_des")));
    c.extend(INPUTS.iter().map(|n| n.to_string()));
    c.extend(COORDINATES.iter().map(|n| format!("dist_{n}")));
    c.extend(["wind_x", "wind_y", "wind_z"].map(String::from));
    c.extend(
        [
            "payload_x",
            "payload_y",
            "payload_z",
            "payload_qw",
            "payload_qx",
            "payload_qy",
            "payload_qz",
        ]
        .map(String::from),
    );
    c.extend(["contact_force", "gripper", "saturated"].map(String::from));
    c
}

/// Writes `frames` as CSV.
pub fn write(path: &Path, frames: &[Frame]) -> anyhow::Result<()> {
    let f =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut w = std::io::BufWriter::new(f);
    writeln!(w, "{}", columns().join(","))?;
    let mut line = String::with_capacity(1024);
    for fr in frames {
        line.clear();
        let mut push = |v: f64| {
            use std::fmt::Write as _;
            if !line.is_empty() {
                line.push(',');
            }
            // NaN marks an absent value (no payload): an empty cell.
            if !v.is_nan() {
                let _ = write!(line, "{v}");
            }
        };
        push(fr.time);
        debug_assert!(fr.time.is_finite());
        fr.q.iter().for_each(|v| push(*v));
        fr.q_des.iter().for_each(|v| push(*v));
        fr.ee_position
            .iter()
            .chain(fr.ee_euler.iter())
            .for_each(|v| push(*v));
        fr.ee_position_des
            .iter()
            .chain(fr.ee_euler_des.iter())
            .for_each(|v| push(*v));
        fr.u.iter().for_each(|v| push(*v));
        fr.disturbance.iter().for_each(|v| push(*v));
        fr.wind_force.iter().for_each(|v| push(*v));
        match &fr.payload {
            Some(t) => {
                let q = UnitQuaternion::from_matrix(&t.r);
                t.p.iter().for_each(|v| push(*v));
                [q.w, q.i, q.j, q.k].iter().for_each(|v| push(*v));
            }
            None => (0..7).for_each(|_| push(f64::NAN)),
        }
        push(fr.contact_force);
        push(fr.gripper);
        push(if fr.saturated { 1.0 } else { 0.0 });
        writeln!(w, "{line}")?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// Reads a `timeseries.csv` back into frames.
pub fn read(path: &Path) -> anyhow::Result<Vec<Frame>> {
    let f = std::fs::File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut lines = std::io::BufReader::new(f).lines();
    let header = lines
        .next()
        .ok_or_else(|| anyhow!("{}: empty file", path.display()))??;
    let expected = columns();
    let names: Vec<&str> = header.split(',').collect();
    if names != expected.iter().map(String::as_str).collect::<Vec<_>>() {
        return Err(anyhow!(
            "{}: header does not match the timeseries format of this uam version",
            path.display()
        ));
    }
    let mut frames = Vec::new();
    for (n, line) in lines.enumerate() {
        let line = line?;
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != expected.len() {
            return Err(anyhow!(
                "{}:{}: {} columns, expected {}",
                path.display(),
                n + 2,
                cells.len(),
                expected.len()
            ));
        }
        let num = |i: usize| -> anyhow::Result<f64> {
            cells[i].parse::<f64>().map_err(|_| {
                anyhow!(
                    "{}:{}: column `{}` is not a number",
                    path.display(),
                    n + 2,
                    expected[i]
                )
            })
        };
        let v8 = |at: usize| -> anyhow::Result<Vector8> {
            let mut v = Vector8::zeros();
            for k in 0..8 {
                v[k] = num(at + k)?;
            }
            Ok(v)
        };
        let v3 = |at: usize| -> anyhow::Result<Vector3<f64>> {
            Ok(Vector3::new(num(at)?, num(at + 1)?, num(at + 2)?))
        };
        let mut u = Vector6::zeros();
        for k in 0..6 {
            u[k] = num(29 + k)?;
        }
        let payload = if cells[46].is_empty() {
            None
        } else {
            let q = UnitQuaternion::from_quaternion(Quaternion::new(
                num(49)?,
                num(50)?,
                num(51)?,
                num(52)?,
            ));
            Some(Transform::new(q.to_rotation_matrix().into_inner(), v3(46)?))
        };
        frames.push(Frame {
            time: num(0)?,
            q: v8(1)?,
            q_des: v8(9)?,
            ee_position: v3(17)?,
            ee_euler: v3(20)?,
            ee_position_des: v3(23)?,
            ee_euler_des: v3(26)?,
            u,
            disturbance: v8(35)?,
            wind_force: v3(43)?,
            payload,
            contact_force: num(53)?,
            gripper: num(54)?,
            saturated: num(55)? != 0.0,
        });
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_indices_match_the_reader() {
        let c = columns();
        assert_eq!(c[29], "F1");
        assert_eq!(c[35], "dist_x");
        assert_eq!(c[43], "wind_x");
        assert_eq!(c[46], "payload_x");
        assert_eq!(c[53], "contact_force");
        assert_eq!(c.len(), 56);
    }
}
