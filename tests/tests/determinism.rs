//! Determinism. The same scene and seed give a bit-identical `timeseries.csv`; and a short
//! scene's trajectory digest is pinned (golden): it protects against unintended changes of the
//! dynamics, the engine set-up, the controller, the noise and gust streams or the log format.
//! Values are rounded to 1e-6 (their units: m, rad, N) before hashing so that last-bit
//! differences (libm variants between machines, a reordered but equal formula) do not matter:
//! they stay near 1e-12 here, while a real change of the model or the controller moves the
//! trajectory by far more than 1e-6.
//! Update the constants only for an intended change (run with `UAM_PRINT_DIGEST=1`). The measured
//! signals (`meas_*` columns, added after the first digest was pinned) have their own digest, so
//! adding them left the trajectory's digest as it was.

mod common;

use uam_run::simulate::Overrides;
use uam_run::timeseries;

/// FNV-1a 64-bit.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3)
    })
}

fn csv_of(name: &str, seconds: f64) -> Vec<u8> {
    let o = Overrides {
        duration: Some(seconds),
        engine: None,
        ..Overrides::default()
    };
    let (_, _, frames) = common::run_scene(name, o);
    let f = std::env::temp_dir().join(format!(
        "uam-det-{}-{}.csv",
        std::process::id(),
        fnv(name.as_bytes())
    ));
    timeseries::write(&f, &frames).unwrap();
    let b = std::fs::read(&f).unwrap();
    std::fs::remove_file(f).ok();
    b
}

/// The rounded digest of the columns whose name `keep` accepts.
fn rounded_digest(csv: &[u8], keep: impl Fn(&str) -> bool) -> u64 {
    let text = String::from_utf8_lossy(csv);
    let header: Vec<bool> = text.lines().next().unwrap().split(',').map(&keep).collect();
    let mut s = String::new();
    for line in text.lines().skip(1) {
        for (cell, _) in line.split(',').zip(&header).filter(|(_, k)| **k) {
            match cell.parse::<f64>() {
                Ok(v) => s.push_str(&format!("{},", (v * 1e6).round() as i64)),
                Err(_) => s.push(','),
            }
        }
        s.push('\n');
    }
    fnv(s.as_bytes())
}

/// The pinned digest of 2 s of `scenes/hover.toml` (noise and gusts on): the true state,
/// references, inputs, estimates and payload columns.
const HOVER_DIGEST: u64 = 0x2225_c513_07d5_7e80;

/// The pinned digest of the same run's measured signals (`meas_*`: what the controller saw).
const HOVER_MEASURED_DIGEST: u64 = 0xa5d1_1610_4b0b_0eca;

#[test]
fn the_same_scene_and_seed_give_a_bit_identical_time_series() {
    let a = csv_of("pick_and_place_calm.toml", 8.0);
    let b = csv_of("pick_and_place_calm.toml", 8.0);
    assert_eq!(fnv(&a), fnv(&b));
    assert_eq!(a, b);
}

#[test]
fn hover_trajectory_digest_is_unchanged() {
    let csv = csv_of("hover.toml", 2.0);
    let d = rounded_digest(&csv, |c| !c.starts_with("meas_"));
    let m = rounded_digest(&csv, |c| c.starts_with("meas_"));
    if std::env::var_os("UAM_PRINT_DIGEST").is_some() {
        eprintln!("hover digest: {d:#x}, measured: {m:#x}");
    }
    assert_eq!(d, HOVER_DIGEST, "hover digest changed to {d:#x}");
    assert_eq!(
        m, HOVER_MEASURED_DIGEST,
        "measured digest changed to {m:#x}"
    );
}
