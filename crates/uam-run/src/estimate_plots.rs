//! The onboard estimator's figure (`estimate.png`, runs with `sensing = "onboard"`): the
//! estimation error of each state with a standard deviation (position, velocity, attitude,
//! gyro and accelerometer biases) against its ±3-sigma bound, drawn from the run's
//! `timeseries.csv` (its `est_*`, `est_*_3sigma` and `true_*` columns read back by name), in
//! the convention of [`uam_model::estimation_error`]: truth minus estimate, the attitude as the
//! body-axis rotation vector `Log(R_est^T R_true)`.

use std::path::{Path, PathBuf};

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use uam_model::estimation_error::{BOUNDED, ESTIMATED, ESTIMATED_UNITS, attitude_error};
use uam_model::math::rotation_zyx;
use uam_model::record::Event;

use crate::plot::{ACTUAL, DESIRED, Panel, Series, panels};

/// The figure's file name in a run folder.
pub const ESTIMATE_FILE: &str = "estimate.png";

/// Points per series: rows beyond are thinned evenly when read back.
const POINTS: usize = 20_000;

/// The CSV columns read, in this order: time, true pose, validity, the estimate, its bounds,
/// the true biases and velocity.
fn columns() -> Vec<String> {
    let xyz = |p: &str, s: &str| ["x", "y", "z"].map(|a| format!("{p}{a}{s}"));
    let mut c: Vec<String> = ["time", "x", "y", "z", "psi", "theta", "phi", "est_valid"]
        .map(String::from)
        .to_vec();
    c.extend(xyz("est_", ""));
    c.extend(xyz("est_v", ""));
    c.extend(["est_psi", "est_theta", "est_phi"].map(String::from));
    c.extend(xyz("est_gyro_bias_", ""));
    c.extend(xyz("est_accel_bias_", ""));
    for g in [
        "est_",
        "est_v",
        "est_att_",
        "est_gyro_bias_",
        "est_accel_bias_",
    ] {
        c.extend(xyz(g, "_3sigma"));
    }
    c.extend(xyz("true_v", ""));
    c.extend(xyz("true_gyro_bias_", ""));
    c.extend(xyz("true_accel_bias_", ""));
    c
}

/// One row's time, validity, errors (truth minus estimate) and 3-sigma bounds.
struct Row {
    time: f64,
    valid: bool,
    error: [f64; BOUNDED],
    bound: [f64; BOUNDED],
}

fn row(v: &[f64]) -> Row {
    let v3 = |i: usize| Vector3::new(v[i], v[i + 1], v[i + 2]);
    let truth_rotation = rotation_zyx(v[4], v[5], v[6]);
    let est_rotation = rotation_zyx(v[14], v[15], v[16]);
    let est_attitude =
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(est_rotation));
    let parts = [
        v3(1) - v3(8),
        v3(38) - v3(11),
        attitude_error(&est_attitude, &truth_rotation),
        v3(41) - v3(17),
        v3(44) - v3(20),
    ];
    let mut error = [0.0; BOUNDED];
    let mut bound = [0.0; BOUNDED];
    for (k, p) in parts.iter().enumerate() {
        for i in 0..3 {
            error[3 * k + i] = p[i];
        }
    }
    bound.copy_from_slice(&v[23..23 + BOUNDED]);
    Row {
        time: v[0],
        valid: v[7] == 1.0,
        error,
        bound,
    }
}

/// The legend of state `k` of [`ESTIMATED`].
fn state_label(k: usize) -> String {
    let axis = match ESTIMATED[k] {
        "att_x" => " (roll)",
        "att_y" => " (pitch)",
        "att_z" => " (yaw)",
        _ => "",
    };
    format!("{}{axis} error ({})", ESTIMATED[k], ESTIMATED_UNITS[k])
}

/// Draws `estimate.png` into `dir` from the run's `csv` (a run with the onboard columns):
/// one panel per bounded state, over the rows with a valid estimate (every row if it never
/// became valid, which the title says). Returns the file written.
pub fn draw_estimate(
    dir: &Path,
    csv: &Path,
    events: &[Event],
    title: &str,
) -> anyhow::Result<PathBuf> {
    let names = columns();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let rows: Vec<Row> = crate::timeseries::read_columns(csv, &names, Some(POINTS))?
        .iter()
        .map(|v| row(v))
        .collect();
    let valid_from = rows.iter().find(|r| r.valid).map(|r| r.time);
    let shown: Vec<&Row> = match valid_from {
        Some(_) => rows.iter().filter(|r| r.valid).collect(),
        None => rows.iter().collect(),
    };
    let line = |label: &str, f: &dyn Fn(&Row) -> f64, color, dashed| Series {
        label: label.to_string(),
        points: shown.iter().map(|r| (r.time, f(r))).collect(),
        color,
        dashed,
    };
    let p: Vec<Panel> = (0..BOUNDED)
        .map(|k| Panel {
            title: state_label(k),
            series: vec![
                line("error", &|r| r.error[k], ACTUAL, false),
                line("+3 sigma", &|r| r.bound[k], DESIRED, true),
                line("-3 sigma", &|r| -r.bound[k], DESIRED, true),
            ],
            limits: vec![],
        })
        .collect();
    let mut ev: Vec<(f64, String)> = events
        .iter()
        .filter(|e| !matches!(e.kind, uam_model::record::EventKind::SaturationStart))
        .map(|e| (e.time, e.kind.name().to_string()))
        .collect();
    let validity = match valid_from {
        Some(t) => {
            ev.push((t, "estimate valid".into()));
            format!("valid from {t:.3} s")
        }
        None => "the estimate never became valid".to_string(),
    };
    let path = dir.join(ESTIMATE_FILE);
    panels(
        &path,
        &format!("{title}: estimation error and ±3σ ({validity})"),
        3,
        &p,
        &ev,
    )?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The column indices `row` uses match the names of [`columns`].
    #[test]
    fn row_reads_the_columns_it_names() {
        let c = columns();
        let at = |n: &str| c.iter().position(|x| x == n).unwrap();
        assert_eq!(c.len(), 23 + BOUNDED + 9);
        assert_eq!(at("est_x"), 8);
        assert_eq!(at("est_vx"), 11);
        assert_eq!(at("est_psi"), 14);
        assert_eq!(at("est_gyro_bias_x"), 17);
        assert_eq!(at("est_accel_bias_x"), 20);
        assert_eq!(at("est_x_3sigma"), 23);
        assert_eq!(at("est_accel_bias_z_3sigma"), 23 + BOUNDED - 1);
        assert_eq!(at("true_vx"), 38);
        assert_eq!(at("true_gyro_bias_x"), 41);
        assert_eq!(at("true_accel_bias_x"), 44);
        // Every name is a column of an onboard run's file.
        let all = crate::timeseries::columns_for(crate::timeseries::ColumnSet {
            rotor_speeds: false,
            onboard: Some(uam_model::onboard::SensorsConfig::default().configured()),
            disturbance: false,
            force: false,
            wrench: false,
        });
        for n in &c {
            assert!(all.contains(n), "{n}");
        }
    }

    /// An estimate off the truth by known amounts gives those errors, the attitude's about
    /// the body axis it was rotated about.
    #[test]
    fn errors_are_truth_minus_estimate() {
        let mut v = vec![0.0; columns().len()];
        v[0] = 1.5;
        v[1..4].copy_from_slice(&[1.0, 2.0, 3.0]);
        v[4] = 0.3; // true yaw
        v[7] = 1.0;
        v[8..11].copy_from_slice(&[0.9, 2.0, 3.1]);
        v[11..14].copy_from_slice(&[0.5, 0.0, 0.0]);
        v[14] = 0.29; // estimated yaw
        v[38..41].copy_from_slice(&[0.25, 0.0, 0.0]);
        v[41] = 0.01;
        v[23] = 0.03;
        let r = row(&v);
        assert!(r.valid);
        assert!((r.error[0] - 0.1).abs() < 1e-12);
        assert!((r.error[2] + 0.1).abs() < 1e-12);
        assert!((r.error[3] + 0.25).abs() < 1e-12);
        // Level attitudes differing in yaw: an error about body z only.
        assert!((r.error[8] - 0.01).abs() < 1e-12, "{:?}", &r.error[6..9]);
        assert!(r.error[6].abs() < 1e-12 && r.error[7].abs() < 1e-12);
        assert_eq!(r.error[9], 0.01);
        assert_eq!(r.bound[0], 0.03);
    }
}
