//! `sensing = "onboard"` from a scene file: `scenes/onboard.toml` runs on the analytic engine
//! with the controller reading the estimator's output, and the body stays near its reference;
//! the summary carries the estimator's errors and consistency (paper runs carry none); the
//! estimator's IMU noise follows the scene's IMU unless `[estimator.imu]` sets it; bad sensing
//! settings are refused naming the key.

use std::path::{Path, PathBuf};

use uam_run::scene::{EngineKind, Scene};
use uam_run::simulate::{Overrides, prepare, simulate};
use uam_run::summary::RunSummary;
use uam_sim::run_types::CollectFrames;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scene_text(name: &str) -> String {
    std::fs::read_to_string(root().join("scenes").join(name)).unwrap()
}

fn run(scene: &str, duration: f64) -> (RunSummary, Vec<uam_model::record::Frame>) {
    let o = Overrides {
        engine: Some(EngineKind::Analytic),
        duration: Some(duration),
        ..Overrides::default()
    };
    let p = prepare(&root().join("scenes").join(scene), None, &o).unwrap();
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    (RunSummary::new(&p, &out), frames.0)
}

#[test]
fn the_onboard_scene_flies_on_the_estimate_near_its_reference() {
    let duration = 10.0;
    let (onboard, frames) = run("onboard.toml", duration);
    let (paper, _) = run("paper.toml", duration);
    assert!(onboard.complete, "{:?}", onboard.stop);
    let rms = |s: &RunSummary, k: &str| s.rms_error.get(k).unwrap();
    for k in ["x", "y", "z"] {
        eprintln!(
            "rms {k}: onboard {:.4} m, paper {:.4} m",
            rms(&onboard, k),
            rms(&paper, k)
        );
    }
    let e = onboard
        .estimation
        .as_ref()
        .expect("the estimator's summary");
    eprintln!(
        "estimation: valid from {:?} s, {} of {} periods; rms x {:.2e} m, vx {:.2e} m/s, att_x {:.2e} rad; NEES pos/vel {:?}, attitude {:?}; NIS/dof {:?}, {} pose updates",
        e.valid_from_s,
        e.valid_periods,
        e.periods,
        e.rms_error.get("x").unwrap(),
        e.rms_error.get("vx").unwrap(),
        e.rms_error.get("att_x").unwrap(),
        e.mean_nees_pos_vel,
        e.mean_nees_attitude,
        e.mean_nis_per_dof,
        e.pose_updates,
    );
    assert_eq!(e.estimator, "eskf");
    // Mocap at 120 Hz for 10 s, each sample 10 ms late: 1199 arrive (the schedule's count),
    // and the estimator fuses (nearly) all of them.
    assert!(
        (1190..=1199).contains(&e.pose_updates),
        "{}",
        e.pose_updates
    );
    // Valid within the first tenth of a second, and from then on.
    assert!(e.valid_from_s.unwrap() < 0.1);
    assert_eq!(
        e.valid_periods + (e.valid_from_s.unwrap() * 1000.0).round() as usize,
        e.periods
    );
    // The estimate is good to a few mm, and the body tracks as well as with the paper's
    // sensors to within 1 cm RMS per axis.
    for k in ["x", "y", "z"] {
        assert!(e.rms_error.get(k).unwrap() < 5e-3, "estimate {k}");
        assert!(rms(&onboard, k) < rms(&paper, k) + 0.01, "tracking {k}");
    }
    // The controller read the estimate, not the truth: its position is the estimator's.
    for f in &frames {
        let ob = f.onboard.expect("onboard records");
        assert_eq!(f.measured.position, ob.estimate.position);
    }
}

#[test]
fn paper_runs_carry_no_estimation() {
    let (paper, frames) = run("paper.toml", 0.05);
    assert!(paper.estimation.is_none());
    assert!(frames.iter().all(|f| f.onboard.is_none()));
    let json = serde_json::to_string(&paper).unwrap();
    assert!(!json.contains("estimation"));
}

#[test]
fn the_estimator_noise_follows_the_scene_imu_unless_set() {
    let path = Path::new("onboard.toml");
    let base = scene_text("onboard.toml");
    let imu = "\n[sensors.imu]\ngyro_noise_density = 1e-3\naccel_random_walk = 2e-2\ngyro_turn_on_bias_std = 0.02\n";
    let s = Scene::parse(&format!("{base}{imu}"), path).unwrap();
    let c = s.estimator_config();
    assert_eq!(c.imu.gyro_noise_density, 1e-3);
    assert_eq!(c.imu.accel_bias_walk, 2e-2);
    assert_eq!(c.initial_std.gyro_bias, 0.02);
    let set = "\n[estimator.imu]\ngyro_noise_density = 5e-3\n";
    let s = Scene::parse(&format!("{base}{imu}{set}"), path).unwrap();
    let c = s.estimator_config();
    assert_eq!(c.imu.gyro_noise_density, 5e-3);
    assert_eq!(c.imu.accel_bias_walk, 2e-2);
    // Without [sensors.imu], the ADIS16448 defaults on both sides.
    let s = Scene::parse(&base, path).unwrap();
    let c = s.estimator_config();
    assert_eq!(
        c.imu.gyro_noise_density,
        s.sensors_config().imu.gyro_noise_density
    );
    assert_eq!(
        c.imu.gyro_bias_walk,
        s.sensors_config().imu.gyro_random_walk
    );
}

#[test]
fn bad_sensing_settings_are_refused_naming_the_key() {
    let path = Path::new("x.toml");
    let onboard = scene_text("onboard.toml");
    let paper = scene_text("paper.toml");
    let says = |text: String, key: &str| {
        let e = Scene::parse(&text, path).unwrap_err().to_string();
        assert!(e.contains(key), "expected `{key}` in: {e}");
    };
    says(
        onboard.replace("rate = 120.0", "rate = -1.0"),
        "sensors.mocap.rate",
    );
    says(
        onboard.replace("latency = 0.01", "latency = 100.0"),
        "sensors.mocap.latency",
    );
    says(
        format!("{onboard}\n[sensors.imu]\naccel_noise_density = nan\n"),
        "sensors.imu.accel_noise_density",
    );
    let a = onboard.find("[sensors.mocap]").unwrap();
    let b = onboard.find("[sensors.encoders]").unwrap();
    says(format!("{}{}", &onboard[..a], &onboard[b..]), "sensing");
    says(
        format!("{paper}\n[sensors.mocap]\nrate = 100.0\n"),
        "sensors",
    );
    says(
        format!("{onboard}\n[noise]\nmean = 0.0\nstd = 1e-3\n"),
        "noise",
    );
    says(
        format!("{onboard}\n[estimator.imu]\ngyro_bias_walk = -1.0\n"),
        "estimator.imu.gyro_bias_walk",
    );
    says(
        onboard.replace("horizon = 0.25", "horizon = 20.0"),
        "estimator.horizon",
    );
}

/// Any mix of pose sources (task sensorset): `scenes/onboard.toml` with a GNSS receiver
/// added runs, the estimate is valid at its end, and the frames hold the latest sample of
/// each source (mocap's with attitude, GNSS's without).
#[test]
fn mocap_and_gnss_together_run_on_the_scene() {
    let text = format!(
        "{}\n[sensors.gnss]\nrate = 10.0\nlatency = 0.1\nhorizontal_std = 0.5\nvertical_std = 0.5\n",
        scene_text("onboard.toml")
    );
    let dir = std::env::temp_dir().join(format!("uam_pose_mix_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("onboard_gnss.toml");
    std::fs::write(&path, &text).unwrap();
    let o = Overrides {
        engine: Some(EngineKind::Analytic),
        duration: Some(3.0),
        ..Overrides::default()
    };
    let prepared = prepare(&path, None, &o);
    let _ = std::fs::remove_file(&path);
    let _ = std::fs::remove_dir_all(&dir);
    let p = prepared.unwrap();
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    let summary = RunSummary::new(&p, &out);
    assert!(summary.complete, "{:?}", summary.stop);
    let last = frames.0.last().unwrap().onboard.unwrap();
    assert!(last.estimate.valid);
    let kinds: Vec<_> = last
        .latest
        .iter()
        .flatten()
        .filter_map(|s| match s {
            uam_model::readings::Sample::Pose(p) => Some((p.source, p.attitude.is_some())),
            _ => None,
        })
        .collect();
    use uam_model::readings::PoseSourceKind::{Gnss, Mocap};
    assert_eq!(kinds, [(Mocap, true), (Gnss, false)]);
}
