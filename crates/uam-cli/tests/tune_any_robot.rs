//! `uam tune` of a scene of any robot (`uam_study::any_tune`): the paper tuning's search over
//! multipliers of the gains by coordinate group; every evaluation a whole line of `tune.csv`;
//! the chosen gains written as a gains file of the robot that `uam run --gains` flies to the
//! same figures as the tuning scored.

mod common;

use common::{assert_ok, read_json, tmp, uam};

#[test]
fn a_tuning_writes_gains_that_uam_run_flies_to_the_cost_it_scored() {
    let dir = tmp("tune_any_robot");
    let out = dir.join("tune");
    let o = uam(&[
        "tune",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        "robot/hexarm_tilted.toml",
        "--controller",
        "dob-flc",
        "--engine",
        "rapier",
        "--seeds",
        "1000..1002",
        "--holdout",
        "2000..2001",
        "--budget",
        "8",
        "--particles",
        "4",
        "--duration",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let t = read_json(&out.join("tune.json"));
    assert_eq!(t["controller"], "dob-flc");
    assert_eq!(t["robot"], "hexarm");
    // DOb-FLC's knobs: the three groups' bandwidths, the damping, the three groups' largest
    // accelerations.
    assert_eq!(t["knobs"].as_array().unwrap().len(), 7, "{t}");
    // One restart, ended by its budget of two generations: not converged.
    assert_eq!(t["restarts"][0]["stop"], "budget");
    assert_eq!(t["converged"], false);
    // Every evaluation is one line of tune.csv (header + 8), the untuned gains first (every
    // multiplier 1, its log 0).
    let csv = std::fs::read_to_string(out.join("tune.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 9, "{csv}");
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<f64>> = lines[1..]
        .iter()
        .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
        .collect();
    for k in 3..10 {
        assert_eq!(rows[0][k], 0.0, "{}", header[k]);
    }
    let cost = col("cost");
    let best = rows
        .iter()
        .min_by(|a, b| a[cost].total_cmp(&b[cost]))
        .unwrap();
    let train = t["train"][1].as_f64().unwrap();
    assert!(
        (best[cost] - train).abs() <= 1e-12 * train,
        "{train} {best:?}"
    );
    assert!(train <= t["train"][0].as_f64().unwrap());
    // The chosen gains, flown by `uam run --gains` on training seed 1000: the run's cost
    // (100 x tool position RMS + 100 x orientation RMS, no saturation) is the one tune.csv
    // holds for that seed, to rounding.
    let gains = out.join("gains.toml");
    let run = dir.join("run");
    let o = uam(&[
        "run",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        "robot/hexarm_tilted.toml",
        "--controller",
        "dob-flc",
        "--seed",
        "1000",
        "--duration",
        "3",
        "--gains",
        gains.to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let s = read_json(&run.join("summary.json"));
    assert_eq!(s["thrust_saturated_periods"], 0, "{s}");
    let flown = 100.0
        * (s["tool"]["position_rms"].as_f64().unwrap()
            + s["tool"]["orientation_rms"].as_f64().unwrap());
    let scored = best[col("cost_seed_1000")];
    assert!(
        (flown - scored).abs() <= 1e-9 * scored,
        "uam run {flown}, tune.csv {scored}"
    );
    // A second tuning into the same folder is refused, naming it; nothing is overwritten.
    let before = std::fs::read_to_string(out.join("tune.csv")).unwrap();
    let o = uam(&[
        "tune",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--controller",
        "dob-pd",
        "--seeds",
        "1000..1001",
        "--holdout",
        "2000..2001",
        "--budget",
        "4",
        "--particles",
        "2",
        "--duration",
        "1",
        "--no-rapier",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("holds a tuning already"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("tune.csv")).unwrap(),
        before
    );
}
