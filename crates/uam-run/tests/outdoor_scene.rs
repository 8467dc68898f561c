//! `scenes/outdoor.toml` (GNSS, magnetometer, barometer) runs on the analytic engine: the
//! estimate becomes valid within the ground pre-roll's first GNSS samples and stays so, its position error is
//! well inside GNSS's 0.5 m noise (the IMU and the velocity smooth it), its NIS per degree of
//! freedom is near 1, and the body stays near its reference on that estimate.

use std::path::{Path, PathBuf};

use uam_run::scene::EngineKind;
use uam_run::simulate::{Overrides, prepare, simulate};
use uam_run::summary::RunSummary;
use uam_sim::run_types::CollectFrames;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn the_outdoor_scene_flies_on_gnss_magnetometer_and_barometer() {
    let o = Overrides {
        engine: Some(EngineKind::Analytic),
        duration: Some(8.0),
        ..Overrides::default()
    };
    let p = prepare(&root().join("scenes/outdoor.toml"), None, &o).unwrap();
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    let s = RunSummary::new(&p, &out);
    assert!(s.complete, "{:?}", s.stop);
    let e = s.estimation.as_ref().expect("the estimator's summary");
    let rms = |k: &str| e.rms_error.get(k).unwrap();
    eprintln!(
        "valid from {:?} s; rms x {:.3} y {:.3} z {:.3} m, att_z {:.4} rad; NEES {:?} / {:?}; NIS/dof {:?}; {} updates; body rms x {:.3} m",
        e.valid_from_s,
        rms("x"),
        rms("y"),
        rms("z"),
        rms("att_z"),
        e.mean_nees_pos_vel,
        e.mean_nees_attitude,
        e.mean_nis_per_dof,
        e.pose_updates,
        s.rms_error.get("x").unwrap(),
    );
    // The scene's 30 s ground pre-roll: valid after its first GNSS samples (taken from
    // -30 s on, arriving 0.1 s later), so valid over the whole run.
    assert_eq!(e.pre_roll_s, Some(30.0));
    let valid_from = e.valid_from_s.unwrap();
    assert!((-30.0..=-29.5).contains(&valid_from), "{valid_from}");
    assert_eq!(e.valid_periods, e.periods);
    // GNSS's noise is 0.5 m horizontal, 1 m vertical: the fused estimate is several times
    // better; yaw within a degree or so (the magnetometer).
    for k in ["x", "y", "z"] {
        assert!(rms(k) < 0.15, "{k}: {}", rms(k));
    }
    assert!(rms("att_z") < 0.03, "{}", rms("att_z"));
    let nis = e.mean_nis_per_dof.unwrap();
    assert!((0.8..1.2).contains(&nis), "{nis}");
    // 80 GNSS samples, 640 magnetometer and 400 barometer samples in 8 s, less the three
    // taken at the start and those still in flight at the end.
    assert!(
        (1100..=1120).contains(&e.pose_updates),
        "{}",
        e.pose_updates
    );
    for k in ["x", "y", "z"] {
        let r = s.rms_error.get(k).unwrap();
        assert!(r < 0.2, "body {k}: {r}");
    }
}
