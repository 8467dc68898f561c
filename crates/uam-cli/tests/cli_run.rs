//! `uam run`, `uam compare` and `uam validate-dynamics` end to end: their files, their exit
//! codes, and one clear line for every kind of bad input.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use common::{assert_ok, error_line, ok_json, read_json, root, tmp, uam};

fn write_scene(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

const HOVER_AT: &str = "scenes/hover.toml";

/// `uam command scenes/hover.toml --out out extra...`.
fn on_hover(command: &str, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![command, HOVER_AT, "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    uam(&args)
}

#[test]
fn run_writes_summary_timeseries_and_plots() {
    let out = tmp("run");
    let o = on_hover("run", &out, &["--duration", "1.0"]);
    assert_ok(&o);
    let s: Value = read_json(&out.join("summary.json"));
    for key in [
        "scene",
        "controller",
        "seed",
        "engine",
        "sim_time_s",
        "steps",
        "wall_time_s",
        "real_time_factor",
        "rms_error",
        "max_abs_error",
        "task_rms_error",
        "max_rotor_thrust_n",
        "min_rotor_thrust_n",
        "max_abs_tau1_nm",
        "max_abs_tau2_nm",
        "saturated_steps",
        "payload",
        "complete",
        "stop",
        "scene_hash",
        "files",
    ] {
        assert!(s.get(key).is_some(), "summary lacks {key}");
    }
    for c in ["x", "y", "z", "psi", "theta", "phi", "theta1", "theta2"] {
        assert!(s["rms_error"][c].is_number() && s["max_abs_error"][c].is_number());
    }
    for c in ["x_e", "y_e", "z_e", "psi_e", "theta_e", "phi_e"] {
        assert!(s["task_rms_error"][c].is_number());
    }
    assert_eq!(s["steps"], 1000);
    assert_eq!(s["complete"], true);
    assert_eq!(s["stop"]["kind"], "completed");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("time,x,y,z,psi,theta,phi,theta1,theta2,x_des"));
    assert_eq!(csv.lines().count(), 1 + 100); // 1 s at the 100 Hz log rate
    for f in [
        "quadrotor.png",
        "joints.png",
        "efforts.png",
        "task_space.png",
        "errors.png",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
}

/// A run with onboard sensing and actuator dynamics also draws the estimate's errors with
/// their bounds and the rotor speeds, lists them in the summary and logs the true velocity the
/// velocity error needs; a run with the paper's sensors and ideal actuators draws neither.
#[test]
fn onboard_runs_draw_the_estimate_and_the_rotor_speeds() {
    let out = tmp("run_onboard");
    let o = uam(&[
        "run",
        "scenes/onboard.toml",
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "0.5",
    ]);
    assert_ok(&o);
    let s: Value = read_json(&out.join("summary.json"));
    let files: Vec<&str> = s["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    for f in ["estimate.png", "rotor_speeds.png"] {
        assert!(files.contains(&f), "{f} not in {files:?}");
        let bytes = std::fs::read(out.join(f)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG"), "{f} is not a PNG");
    }
    assert!(
        s["estimation"]["valid_from_s"].is_number(),
        "{}",
        s["estimation"]
    );
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .ends_with(",true_vx,true_vy,true_vz")
    );

    let paper = tmp("run_paper_sensing");
    assert_ok(&on_hover("run", &paper, &["--duration", "0.2"]));
    for f in ["estimate.png", "rotor_speeds.png"] {
        assert!(!paper.join(f).exists(), "{f} drawn for a paper run");
    }
}

/// The outdoor scene's CSV carries each GNSS fix's quality fields and declared accuracies
/// (`[sensors.gnss]`: a 3-D fix of 16 satellites at PDOP 1 by default; 0.5 m, 1 m, 0.05 m/s),
/// and its summary the ground pre-roll.
#[test]
fn outdoor_runs_log_the_gnss_quality_fields_and_the_pre_roll() {
    let out = tmp("run_outdoor");
    let o = uam(&[
        "run",
        "scenes/outdoor.toml",
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "0.3",
    ]);
    assert_ok(&o);
    let s: Value = read_json(&out.join("summary.json"));
    assert_eq!(s["estimation"]["pre_roll_s"], 30.0, "{}", s["estimation"]);
    assert!(s["estimation"]["valid_from_s"].as_f64().unwrap() < 0.0);
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let last: Vec<&str> = lines.last().unwrap().split(',').collect();
    let at = |name: &str| -> f64 {
        let k = header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("{name}"));
        last[k].parse().unwrap()
    };
    assert_eq!(at("meas_gnss_fix"), 3.0);
    assert_eq!(at("meas_gnss_satellites"), 16.0);
    assert_eq!(at("meas_gnss_pdop"), 1.0);
    assert_eq!(at("meas_gnss_hacc"), 0.5);
    assert_eq!(at("meas_gnss_vacc"), 1.0);
    assert_eq!(at("meas_gnss_sacc"), 0.05);
}

#[test]
fn overrides_change_the_controller_and_seed() {
    let out = tmp("override");
    let o = on_hover(
        "run",
        &out,
        &["--duration=0.5", "--controller", "dob-pd", "--seed", "99"],
    );
    assert_ok(&o);
    let s: Value = read_json(&out.join("summary.json"));
    assert_eq!(s["controller"], "dob-pd");
    assert_eq!(s["seed"], 99);
    let o = on_hover("run", &out, &["--controller", "fuzzy-pid"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(error_line(&o).contains("fuzzy-pid"));
}

#[test]
fn bad_scenes_name_the_file_line_and_field() {
    let dir = tmp("bad");
    let out = dir.join("out");
    let base = std::fs::read_to_string(root().join(HOVER_AT)).unwrap();
    let check = |name: &str, text: &str, needles: &[&str]| {
        let p = write_scene(&dir, name, text);
        let o = uam(&["run", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let e = error_line(&o);
        for n in needles {
            assert!(e.contains(n), "{name}: `{e}` lacks `{n}`");
        }
    };
    check(
        "unknown_field.toml",
        &base.replace("seed = 7", "seed = 7\nsede = 8"),
        &["unknown_field.toml:", "sede"],
    );
    check(
        "bad_value.toml",
        &base.replace("duration = 5.0", "duration = \"long\""),
        &["bad_value.toml:6", "duration"],
    );
    check(
        "negative.toml",
        &base.replace("std = 5e-3", "std = -5e-3"),
        &["negative.toml", "noise"],
    );
    check(
        "rate.toml",
        &base.replace("[controller]", "[physics]\ndt = 0.0007\n\n[controller]"),
        &["rate.toml", "physics.dt"],
    );
    // theta2 = 2.5 rad is beyond joint_2's +-2 rad and the other IK branch needs theta1 < 0.
    let unreachable = base.replace(
        "euler_zyx = [-1.5707963267948966, 1.2708, 0.0]",
        "euler_zyx = [0.6261763646268836, -0.73979851437992, 0.7502508580585278]",
    );
    check(
        "unreachable.toml",
        &unreachable,
        &["waypoint 0", "unreachable"],
    );
    let o = uam(&[
        "run",
        "scenes/does_not_exist.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(error_line(&o).contains("does_not_exist.toml"));
}

#[test]
fn a_diverging_run_keeps_its_outputs_and_exits_3() {
    let dir = tmp("diverge");
    let out = dir.join("out");
    let base = std::fs::read_to_string(root().join(HOVER_AT)).unwrap();
    // A crash floor just below the hover altitude and a waypoint that descends through it.
    let text = base.replace("[outputs]", "[limits]\nmin_altitude = 0.98\n\n[[waypoints]]\ntime = 2.0\nposition = [0.0, 0.0, 0.6]\neuler_zyx = [-1.5707963267948966, 1.2708, 0.0]\n\n[outputs]");
    let p = write_scene(&dir, "crash.toml", &text);
    let o = uam(&["run", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(error_line(&o).contains("crashed"));
    let s: Value = read_json(&out.join("summary.json"));
    assert_eq!(s["complete"], false);
    assert_eq!(s["stop"]["kind"], "diverged");
    assert!(s["stop"]["reason"].as_str().unwrap().contains("crashed"));
    let t = s["sim_time_s"].as_f64().unwrap();
    assert!(t > 0.1 && t < 5.0, "stopped at {t}");
    let rows = std::fs::read_to_string(out.join("timeseries.csv"))
        .unwrap()
        .lines()
        .count();
    assert!(rows > 10, "partial time series kept ({rows} lines)");
}

#[test]
fn validate_dynamics_reports_json_and_passes() {
    let o = uam(&["validate-dynamics", "--samples", "5", "--json"]);
    let v = ok_json(&o);
    assert_eq!(v["passed"], true);
    assert!(v["mass_matrix_max_rel_error"].as_f64().unwrap() <= 1e-9);
    assert!(v["acceleration_max_rel_error"].as_f64().unwrap() <= 1e-6);
    assert!(v["trajectory"]["max_position_error_m"].is_number());
}

#[test]
fn compare_writes_a_table_and_overlaid_plots() {
    let out = tmp("compare");
    let o = on_hover("compare", &out, &["--duration", "1.0"]);
    assert_ok(&o);
    let md = std::fs::read_to_string(out.join("comparison.md")).unwrap();
    assert!(md.contains("| rms_x |") && md.contains("dob-flc") && md.contains("dob-pd"));
    let j: Value = read_json(&out.join("comparison.json"));
    assert_eq!(j["dob-flc"]["controller"], "dob-flc");
    assert_eq!(j["dob-pd"]["controller"], "dob-pd");
    assert!(
        out.join("dob-flc/timeseries.csv").exists() && out.join("dob-pd/summary.json").exists()
    );
    assert!(out.join("quadrotor.png").exists());
}

/// The paper scene by its path from another folder: `uam run /path/to/scenes/paper.toml` runs
/// with the robot compiled in (the scene names no robot, and no `robot/` is there).
#[test]
fn the_paper_scene_runs_from_another_folder() {
    let (elsewhere, out) = (tmp("paper-elsewhere"), tmp("paper-elsewhere-out"));
    let scene = root().join("scenes/paper.toml");
    let o = common::uam_command(&[
        "run",
        scene.to_str().unwrap(),
        "--duration",
        "0.2",
        "--out",
        out.to_str().unwrap(),
    ])
    .current_dir(&elsewhere)
    .output()
    .unwrap();
    assert_ok(&o);
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["robot"], uam_model::BUNDLED_LABEL);
    assert_eq!(s["scene"], "paper");
}

/// An installed `uam` started anywhere: outside the repository the robot compiled in stands
/// for `robot/aerial_manipulator.urdf`, and the run is the same number for number.
#[test]
fn a_run_started_outside_the_repository_uses_the_compiled_in_robot() {
    let elsewhere = tmp("outside-cwd");
    let (inside, outside) = (tmp("robot-inside"), tmp("robot-outside"));
    let scene = root().join(HOVER_AT);
    assert_ok(&uam(&[
        "run",
        HOVER_AT,
        "--duration",
        "0.5",
        "--out",
        inside.to_str().unwrap(),
    ]));
    let o = common::uam_command(&[
        "run",
        scene.to_str().unwrap(),
        "--duration",
        "0.5",
        "--out",
        outside.to_str().unwrap(),
    ])
    .current_dir(&elsewhere)
    .output()
    .unwrap();
    assert_ok(&o);
    let s = read_json(&outside.join("summary.json"));
    assert_eq!(s["robot"], uam_model::BUNDLED_LABEL);
    assert_eq!(
        read_json(&inside.join("summary.json"))["robot"],
        "robot/aerial_manipulator.urdf"
    );
    let csv = |d: &Path| std::fs::read(d.join("timeseries.csv")).unwrap();
    assert!(csv(&inside) == csv(&outside), "the same time series");
    // The model queries too.
    let q = ["fk", "--q", "0,0,1,0,0,0.3,0.5,-0.2"];
    let fk = common::uam_command(&q)
        .current_dir(&elsewhere)
        .output()
        .unwrap();
    assert_eq!(ok_json(&fk), ok_json(&uam(&q)));
}
