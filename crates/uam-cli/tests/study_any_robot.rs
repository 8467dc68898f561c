//! `uam study` of a scene of any robot (`uam_study::any_study`): the arms are controllers on
//! one robot data file or robot data files under one controller; every run is the run
//! `uam run --seed` gives (the same figures), written to `runs.csv` whole, compared in
//! `study.json` and `study.md`.

mod common;

use std::path::Path;

use common::{assert_ok, read_json, tmp, uam};

/// `runs.csv` as (header, rows of cells).
fn runs(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

#[test]
fn a_study_of_two_controllers_pairs_the_runs_uam_run_gives() {
    let dir = tmp("study_any_robot");
    let out = dir.join("study");
    let o = uam(&[
        "study",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        "robot/hexarm_tilted.toml",
        "--controllers",
        "dob-task,dob-pd",
        "--seeds",
        "3",
        "--duration",
        "2.5",
        "--resamples",
        "200",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let (header, rows) = runs(&out);
    assert_eq!(
        header,
        [
            "seed",
            "arm",
            "complete",
            "stop",
            "tool_position_rms",
            "tool_position_max",
            "tool_orientation_rms",
            "tool_orientation_max",
            "base_position_rms",
            "saturated_periods",
            "wall_time_s"
        ]
    );
    assert_eq!(rows.len(), 6, "3 seeds x 2 arms");
    let s = read_json(&out.join("study.json"));
    assert_eq!(s["robot"], "hexarm");
    assert_eq!(s["all_complete"], 3);
    assert_eq!(
        s["arms"][1]["label"], "dob-pd",
        "the last arm is the baseline"
    );
    assert_eq!(s["metrics"].as_array().unwrap().len(), 6);
    assert_eq!(s["metrics"][0]["pairs"], 3);
    let md = std::fs::read_to_string(out.join("study.md")).unwrap();
    assert!(md.contains("## `dob-task` against `dob-pd`"), "{md}");
    // Seed 1 of dob-pd is `uam run --seed 1 --controller dob-pd`'s run, figure for figure.
    let single = dir.join("single");
    let o = uam(&[
        "run",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        "robot/hexarm_tilted.toml",
        "--controller",
        "dob-pd",
        "--seed",
        "1",
        "--duration",
        "2.5",
        "--out",
        single.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let one = read_json(&single.join("summary.json"));
    let row = rows
        .iter()
        .find(|r| r[0] == "1" && r[1] == "dob-pd")
        .expect("seed 1 of dob-pd");
    for (col, key) in [
        (4, "position_rms"),
        (5, "position_max"),
        (6, "orientation_rms"),
    ] {
        let study: f64 = row[col].parse().unwrap();
        let run = 1e3 * one["tool"][key].as_f64().unwrap();
        assert!(
            (study - run).abs() <= 1e-12 * run,
            "{key}: study {study} mm, uam run {run} mm"
        );
    }
    assert_eq!(
        row[9].parse::<f64>().unwrap(),
        one["thrust_saturated_periods"].as_f64().unwrap()
    );
}

#[test]
fn a_study_of_two_robot_data_files_labels_its_arms_by_file() {
    let out = tmp("study_any_robot_data").join("study");
    let o = uam(&[
        "study",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        "robot/hexarm_tilted.toml",
        "--data",
        "robot/hexarm.toml",
        "--controllers",
        "dob-pd",
        "--seeds",
        "2",
        "--duration",
        "2.5",
        "--resamples",
        "200",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let s = read_json(&out.join("study.json"));
    assert_eq!(s["arms"][0]["label"], "hexarm_tilted");
    assert_eq!(s["arms"][0]["controller"], "dob-pd");
    assert_eq!(s["arms"][1]["label"], "hexarm");
    assert_eq!(s["metrics"][0]["arm"], "hexarm_tilted");
    assert_eq!(s["metrics"][0]["baseline"], "hexarm");
}

#[test]
fn an_arms_gains_file_reaches_its_runs() {
    // `--gains dob-task=FILE`: DOb-Task's runs fly the file's task bandwidths, DOb-PD's the
    // defaults; the report names the file.
    let dir = tmp("study_any_robot_gains");
    let out = dir.join("study");
    let o = uam(&[
        "study",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        "robot/hexarm_tilted.toml",
        "--controllers",
        "dob-task,dob-pd",
        "--gains",
        "dob-task=docs/studies/gains-hexarm-tilted-dob-task.toml",
        "--seeds",
        "2",
        "--duration",
        "2.5",
        "--resamples",
        "200",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let s = read_json(&out.join("study.json"));
    assert_eq!(
        s["arms"][0]["gains"],
        "docs/studies/gains-hexarm-tilted-dob-task.toml"
    );
    assert!(s["arms"][1].get("gains").is_none(), "{s}");
    let md = std::fs::read_to_string(out.join("study.md")).unwrap();
    assert!(
        md.contains(", gains `docs/studies/gains-hexarm-tilted-dob-task.toml`"),
        "{md}"
    );
    // The same seed by `uam run --gains`: the figures agree.
    let single = dir.join("single");
    let o = uam(&[
        "run",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        "robot/hexarm_tilted.toml",
        "--gains",
        "docs/studies/gains-hexarm-tilted-dob-task.toml",
        "--seed",
        "0",
        "--duration",
        "2.5",
        "--out",
        single.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let one = read_json(&single.join("summary.json"));
    assert_eq!(one["task_bandwidth"]["position"], 6.0);
    assert_eq!(one["task_bandwidth"]["orientation"], 12.0);
    let (_, rows) = runs(&out);
    let row = rows
        .iter()
        .find(|r| r[0] == "0" && r[1] == "dob-task")
        .unwrap();
    let study: f64 = row[4].parse().unwrap();
    let run = 1e3 * one["tool"]["position_rms"].as_f64().unwrap();
    assert!(
        (study - run).abs() <= 1e-12 * run,
        "study {study} mm, uam run {run} mm"
    );
}
