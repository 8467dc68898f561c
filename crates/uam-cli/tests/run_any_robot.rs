//! `uam run SCENE --robot URDF` on a robot that is not the paper's closed-form robot: the
//! hexarm (six coplanar rotors, a 3-joint arm) and the hexarm with tilted rotors (`--data
//! robot/hexarm_tilted.toml`, fully actuated) fly a scene of any robot on both engines
//! (`uam_run::any_run`), DOb-PD for any robot on the loop of any robot; the CSV's columns are
//! named by the model, `summary.json` has its keys.
//!
//! Bounds (measured, then bounded with margin; docs/scenes.md): from a start 5 cm, 4 cm and
//! 5 cm off the hover point with 0.05 rad of yaw, after 2 s of a 3 s hover the base is within
//! 1.8 mm of its reference on every robot and engine (bound 5 mm), its attitude within 6.6e-4
//! rad (bound 5e-3), the joints within 4.1e-5 rad or m (bound 1e-3).

mod common;

use std::path::Path;

use common::{assert_ok, ok_json, read_json, root, tmp, uam};

/// A hover at 1 m from an offset start, `engine` written in.
fn hover_scene(dir: &Path, engine: &str) -> String {
    let text = format!(
        "name = \"hover_offset\"\nduration = 3.0\nseed = 3\nengine = \"{engine}\"\n\
         [controller]\ntype = \"dob-pd\"\n[noise]\nmean = 0.0\nstd = 1e-4\n\
         [initial]\nposition = [0.05, -0.04, 1.05]\nyaw = 0.05\n\
         [[body_waypoints]]\ntime = 0.0\nposition = [0.0, 0.0, 1.0]\n{}",
        // The figures drawn on one engine, not on the other.
        if engine == "rapier" {
            "[outputs]\nplots = false\n"
        } else {
            ""
        }
    );
    let path = dir.join(format!("hover_{engine}.toml"));
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

/// The width and height of the PNG at `path` (its IHDR chunk), checking its signature.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let be = |i: usize| u32::from_be_bytes(b[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// `summary.json`'s `files`.
fn files(s: &serde_json::Value) -> Vec<&str> {
    s["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect()
}

/// The CSV's header and rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn robots() -> [(&'static str, &'static str); 2] {
    [
        ("hexarm", "robot/hexarm.toml"),
        ("hexarm_tilted", "robot/hexarm_tilted.toml"),
    ]
}

#[test]
fn the_hexarms_hover_through_the_cli_on_both_engines() {
    let dir = tmp("run_any_robot_hover");
    for engine in ["analytic", "rapier"] {
        let scene = hover_scene(&dir, engine);
        for (label, data) in robots() {
            let out = dir.join(format!("{engine}_{label}"));
            let o = uam(&[
                "run",
                &scene,
                "--robot",
                "robot/hexarm.urdf",
                "--data",
                data,
                "--out",
                out.to_str().unwrap(),
            ]);
            let brief = ok_json(&o);
            assert_eq!(brief["complete"], true, "{engine} {label}: {brief}");
            let (header, rows) = read_csv(&out.join("timeseries.csv"));
            // The hexarm's URDF: a floating base (6), three arm joints; six rotors.
            let joints = ["shoulder", "elbow", "extension"];
            let (nv, n, m) = (9, 6, 3);
            assert_eq!(header.len(), 1 + 3 * nv + n + m, "{header:?}");
            assert_eq!(header[0], "t");
            let coordinates: Vec<&str> = ["x", "y", "z", "psi", "theta", "phi"]
                .into_iter()
                .chain(joints)
                .collect();
            for (i, c) in coordinates.iter().enumerate() {
                assert_eq!(header[1 + 3 * i], *c);
                assert_eq!(header[2 + 3 * i], format!("{c}_ref"));
                assert_eq!(header[3 + 3 * i], format!("{c}_dot"));
            }
            for i in 0..n {
                assert_eq!(header[1 + 3 * nv + i], format!("thrust_{i}"));
            }
            for (j, c) in joints.iter().enumerate() {
                assert_eq!(header[1 + 3 * nv + n + j], format!("effort_{c}"));
            }
            // 100 Hz rows over 3 s.
            assert_eq!(rows.len(), 300, "{engine} {label}");
            let col = |name: &str| header.iter().position(|h| h == name).unwrap();
            let (mut pos, mut ang, mut joint) = (0.0_f64, 0.0_f64, 0.0_f64);
            for r in rows.iter().filter(|r| r[0] >= 2.0) {
                let e = |c: &str| r[col(c)] - r[col(&format!("{c}_ref"))];
                pos = pos.max((e("x").powi(2) + e("y").powi(2) + e("z").powi(2)).sqrt());
                ang = ang.max(e("psi").abs().max(e("theta").abs()).max(e("phi").abs()));
                for j in joints {
                    joint = joint.max(e(j).abs());
                }
            }
            assert!(pos < 5e-3, "{engine} {label}: position error {pos} m");
            assert!(ang < 5e-3, "{engine} {label}: attitude error {ang} rad");
            assert!(joint < 1e-3, "{engine} {label}: joint error {joint}");
            // The hover thrusts carry the robot's weight: their sum at the end is its weight
            // (the masses of robot/hexarm.urdf summed, 3.06 kg, at its data's 9.81 m/s^2) within 1 %, over the
            // cosine of the tilted hexarm's 20 deg cant (robot/hexarm_tilted.toml, `tilt_deg`).
            let last = rows.last().unwrap();
            let total: f64 = (0..n).map(|i| last[1 + 3 * nv + i]).sum();
            let cant = if label == "hexarm_tilted" {
                20f64.to_radians().cos()
            } else {
                1.0
            };
            let weight = robot_mass() * 9.81;
            assert!(
                (total * cant - weight).abs() < 0.01 * weight,
                "{engine} {label}: thrusts {total} N for a weight of {weight} N"
            );

            let s = read_json(&out.join("summary.json"));
            assert_eq!(s["robot"], "hexarm");
            assert_eq!(s["engine"], engine);
            assert_eq!(s["controller"], "dob-pd");
            assert_eq!(s["stop"]["kind"], "completed");
            assert_eq!(s["periods"], 3000);
            assert_eq!(s["frames_logged"], 300);
            assert_eq!(s["rotors"], 6);
            let names: Vec<&str> = s["coordinates"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_str().unwrap())
                .collect();
            assert_eq!(names, coordinates);
            for c in &coordinates {
                let e = &s["errors"][c];
                assert!(
                    e["rms"].as_f64().unwrap() <= e["max"].as_f64().unwrap(),
                    "{c}: {e}"
                );
            }
            assert!(s["thrust_saturated_periods"].as_u64().is_some());
            assert!(s["real_time_factor"].as_f64().unwrap() > 0.0);
            // The figures, sized by the model (560 px a column, 110 + 300 a row): the base's
            // six coordinates in 3 x 2, the three joints in 3 x 1, the rotors' panel and the
            // joints' three efforts in 2 x 2; no tool frame, no tool figure.
            if engine == "rapier" {
                assert_eq!(files(&s), ["timeseries.csv", "summary.json"], "{label}");
                assert!(!out.join("base.png").exists());
            } else {
                let figures = [
                    ("base.png", (1680, 710)),
                    ("joints.png", (1680, 410)),
                    ("actuators.png", (1120, 710)),
                ];
                let mut want = vec!["timeseries.csv", "summary.json"];
                want.extend(figures.iter().map(|f| f.0));
                assert_eq!(files(&s), want, "{label}");
                for (name, size) in figures {
                    assert_eq!(png_size(&out.join(name)), size, "{label} {name}");
                }
            }
        }
    }
}

/// The hexarm's mass, summed from its URDF's `<mass value=...>` elements (kg).
fn robot_mass() -> f64 {
    let urdf = std::fs::read_to_string(root().join("robot/hexarm.urdf")).unwrap();
    urdf.split("<mass value=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap().parse::<f64>().unwrap())
        .sum()
}

#[test]
fn the_tilted_hexarm_moves_level_where_the_plain_one_tilts() {
    // scenes/hover_any.toml's move (1 to 4 s: 30 cm up, 36 cm across, a quarter turn): the
    // fully actuated hexarm pushes sideways without tilting, the plain one must tilt to move.
    let dir = tmp("run_any_robot_move");
    let mut tilt = Vec::new();
    for (label, data) in robots() {
        let out = dir.join(label);
        let o = uam(&[
            "run",
            "scenes/hover_any.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--data",
            data,
            "--duration",
            "4",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_ok(&o);
        let s = read_json(&out.join("summary.json"));
        let e = &s["errors"];
        let max_tilt = e["theta"]["max"]
            .as_f64()
            .unwrap()
            .max(e["phi"]["max"].as_f64().unwrap());
        tilt.push(max_tilt);
    }
    // Measured: 0.024 rad (plain), 1.0e-4 rad (tilted).
    assert!(
        tilt[0] > 0.01,
        "the plain hexarm tilted only {} rad",
        tilt[0]
    );
    assert!(tilt[1] < 1e-3, "the tilted hexarm tilted {} rad", tilt[1]);
}

#[test]
fn the_paper_robot_named_by_its_path_keeps_the_paper_run() {
    // `--robot robot/aerial_manipulator.urdf` on a paper scene is the paper's run (its summary
    // has the paper's keys), not the generic one.
    let out = tmp("run_any_robot_paper").join("out");
    let o = uam(&[
        "run",
        "scenes/hover.toml",
        "--robot",
        "robot/aerial_manipulator.urdf",
        "--duration",
        "0.05",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let s = read_json(&out.join("summary.json"));
    assert!(s.get("task_rms_error").is_some(), "{s}");
    assert!(s.get("errors").is_none(), "{s}");
}

/// `uam run scenes/hexarm_circle.toml` on `data` with the extra arguments `more`: the
/// summary, the CSV's header and rows.
fn circle_run(
    label: &str,
    data: &str,
    more: &[&str],
) -> (serde_json::Value, Vec<String>, Vec<Vec<f64>>) {
    let out = tmp(&format!("run_any_robot_circle_{label}")).join("out");
    let mut args = vec![
        "run",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        data,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(more);
    let o = uam(&args);
    assert_ok(&o);
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    // The tool's figure: its three coordinates and the error's length, 2 x 2.
    assert_eq!(png_size(&out.join("tool.png")), (1120, 710));
    (read_json(&out.join("summary.json")), header, rows)
}

#[test]
fn the_hexarms_fly_the_tool_circle_with_dob_task() {
    // scenes/hexarm_circle.toml on Rapier (18 s: a 2 s hold, two laps of a 0.2 m circle at
    // 0.21 m/s, the paper circle's wind), DOb-Task on the tool frame, the reference through
    // the numerical IK. Measured (seed 7): tool position RMS 9.32 mm (plain, orientation
    // 13.4 mrad), 0.65 mm (tilted, 1.25 mrad); bounds about 1.5 times.
    let mut rms = Vec::new();
    for (label, data) in robots() {
        let (s, header, rows) = circle_run(label, data, &[]);
        assert_eq!(s["complete"], true, "{label}: {s}");
        assert_eq!(s["controller"], "dob-task");
        // With a tool frame, its figure too (`circle_run` checks its size).
        assert_eq!(
            files(&s),
            [
                "timeseries.csv",
                "summary.json",
                "base.png",
                "joints.png",
                "actuators.png",
                "tool.png"
            ]
        );
        let tool = &s["tool"];
        assert_eq!(tool["frame"], "tool_frame");
        rms.push([
            tool["position_rms"].as_f64().unwrap(),
            tool["orientation_rms"].as_f64().unwrap(),
        ]);
        // The tool's columns follow the coordinates': 1 + 3 nv + n + m, then 6, then the
        // wind's 3.
        assert_eq!(header.len(), 1 + 3 * 9 + 6 + 3 + 6 + 3, "{header:?}");
        let col = |n: &str| header.iter().position(|h| h == n).unwrap();
        // The wind at the start (Eq. 35-37, the gust still 0, level, direction 0): along +x,
        // 0.61 (3 m/s z / 1 m)^2 A_e2 with hexarm.toml's A_e2 = 0.021 m^2; turning toward +y
        // (direction 0 to 0.8 rad over the run).
        let first = &rows[0];
        let (z, fx) = (first[col("z")], first[col("wind_x")]);
        let want = 0.61 * (3.0 * z).powi(2) * 0.021;
        assert!(
            (fx - want).abs() < 1e-12 * want,
            "{label}: wind_x {fx}, Eq. 37 {want}"
        );
        assert_eq!(first[col("wind_y")], 0.0);
        let last = rows.last().unwrap();
        assert!(
            last[col("wind_y")] > 0.0 && last[col("wind_z")] == 0.0,
            "{last:?}"
        );
        // The reference starts at the first waypoint and is on the circle from 3 s.
        for (a, want) in [("x", 0.0), ("y", 0.0), ("z", 0.75)] {
            let v = first[col(&format!("tool_{a}_ref"))];
            assert!((v - want).abs() < 1e-9, "{label}: tool_{a}_ref {v}");
        }
        for r in rows.iter().filter(|r| r[0] > 3.0) {
            let (x, y) = (r[col("tool_x_ref")], r[col("tool_y_ref")]);
            assert!(
                ((x + 0.2).hypot(y) - 0.2).abs() < 1e-9,
                "{label}: t = {}",
                r[0]
            );
            assert!((r[col("tool_z_ref")] - 0.75).abs() < 1e-9);
        }
    }
    assert!(
        rms[0][0] < 0.015 && rms[0][1] < 0.02,
        "plain hexarm: {:?}",
        rms[0]
    );
    assert!(
        rms[1][0] < 1e-3 && rms[1][1] < 2e-3,
        "tilted hexarm: {:?}",
        rms[1]
    );
    // The fully actuated twin holds its tool at least 30 % better (issue 30's goal).
    assert!(rms[1][0] < 0.7 * rms[0][0], "{rms:?}");
}

#[test]
fn the_tool_circle_flies_with_dob_pd_from_the_command_line() {
    // `--controller dob-pd` replaces the scene's kind: the joint-space law tracks the IK's
    // coordinates. Measured: tool position RMS 0.49 mm on the tilted hexarm over these 8 s
    // (0.35 mm over the scene's 18 s).
    // With a Rerun recording of the robot (its contents: uam-record's any_recording_contents
    // test), beside the folder.
    let rrd = tmp("run_any_robot_rerun").join("circle.rrd");
    let (s, _, _) = circle_run(
        "dob_pd",
        "robot/hexarm_tilted.toml",
        &[
            "--controller",
            "dob-pd",
            "--duration",
            "8",
            "--rerun",
            rrd.to_str().unwrap(),
        ],
    );
    assert_eq!(s["complete"], true, "{s}");
    assert_eq!(s["controller"], "dob-pd");
    let rms = s["tool"]["position_rms"].as_f64().unwrap();
    assert!(rms < 1e-3, "tool position RMS {rms} m");
    let bytes = std::fs::metadata(&rrd).unwrap().len();
    assert!(bytes > 100_000, "{bytes} bytes");
    // A recording onto one of the run's inputs is refused before the run, naming both.
    let out = tmp("run_any_robot_rerun_input");
    let o = uam(&[
        "run",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--out",
        out.to_str().unwrap(),
        "--rerun",
        "robot/hexarm.urdf",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--rerun") && err.contains("hexarm.urdf"),
        "{err}"
    );
    assert!(!out.join("timeseries.csv").exists());
}

#[test]
fn the_tool_circle_flies_with_dob_flc_and_its_largest_accelerations_are_recorded() {
    // `--controller dob-flc`: the paper's fuzzy loops per coordinate on the IK's coordinates,
    // scaled to DOb-PD's bandwidths near zero error, saturating at the largest accelerations
    // (a gains file's `max_acceleration` over the defaults: position 4, attitude 80, joints
    // 60). Measured: tool position RMS 0.62 mm on the tilted hexarm over these 8 s with these
    // gains (0.62 mm with the defaults; DOb-PD's: 0.49 mm).
    let dir = tmp("run_any_robot_flc_gains");
    std::fs::create_dir_all(&dir).unwrap();
    let gains = dir.join("flc.toml");
    std::fs::write(
        &gains,
        "[max_acceleration]
position = 3.0
elbow = 40.0
",
    )
    .unwrap();
    let (s, _, _) = circle_run(
        "dob_flc",
        "robot/hexarm_tilted.toml",
        &[
            "--controller",
            "dob-flc",
            "--duration",
            "8",
            "--gains",
            gains.to_str().unwrap(),
        ],
    );
    assert_eq!(s["complete"], true, "{s}");
    assert_eq!(s["controller"], "dob-flc");
    for (name, a) in [
        ("x", 3.0),
        ("z", 3.0),
        ("phi", 80.0),
        ("shoulder", 60.0),
        ("elbow", 40.0),
    ] {
        let got = s["gains"][name]["max_acceleration"].as_f64().unwrap();
        assert!((got - a).abs() < 1e-12, "{name}: {got}");
    }
    let rms = s["tool"]["position_rms"].as_f64().unwrap();
    assert!(rms < 1.5e-3, "tool position RMS {rms} m");
    // DOb-PD's summary has no largest accelerations.
    let (pd, _, _) = circle_run(
        "dob_pd_no_amax",
        "robot/hexarm_tilted.toml",
        &["--controller", "dob-pd", "--duration", "0.2"],
    );
    assert!(pd["gains"]["x"].get("max_acceleration").is_none(), "{pd}");
}

#[test]
fn wind_on_a_robot_without_wind_areas_is_refused_before_the_run() {
    // hexarm.toml without its [wind] table: the scene's wind has no areas to act on.
    let dir = tmp("run_any_robot_no_wind");
    let text = std::fs::read_to_string(root().join("robot/hexarm.toml")).unwrap();
    let cut = text.find("[wind]").expect("hexarm.toml has [wind]");
    let data = dir.join("hexarm_nowind.toml");
    std::fs::write(&data, &text[..cut]).unwrap();
    let out = dir.join("out");
    let o = uam(&[
        "run",
        "scenes/hexarm_circle.toml",
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        data.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(
            "hexarm_circle.toml:26: wind: robot `hexarm` has no wind areas: its robot data file"
        ) && err.contains("hexarm_nowind.toml gives no [wind]"),
        "{err}"
    );
    assert!(!out.join("timeseries.csv").exists());
}

#[test]
fn gains_keyed_by_coordinate_come_from_the_scene_and_the_gains_file() {
    // The scene's `[controller.gains]` sets z and the joints; the gains file (`--gains`)
    // replaces z and adds the elbow and the observer's attitude. summary.json records what
    // flew, per coordinate: the bandwidths, the nominal inertia and kp = M_n w^2,
    // kd = 2 zeta M_n w.
    let dir = tmp("run_any_robot_gains");
    let scene = dir.join("hover_gains.toml");
    std::fs::write(
        &scene,
        "name = \"hover_gains\"\nduration = 0.5\nseed = 3\nengine = \"analytic\"\n\
         [controller]\ntype = \"dob-pd\"\n\
         [controller.gains]\ndamping = 0.9\nloop_bandwidth = { z = 4.0, joints = 12.0 }\n\
         [[body_waypoints]]\ntime = 0.0\nposition = [0.0, 0.0, 1.0]\n",
    )
    .unwrap();
    let gains = dir.join("hexarm_gains.toml");
    std::fs::write(
        &gains,
        "robot = \"hexarm\"\n[loop_bandwidth]\nz = 5.0\nelbow = 8.0\n\
         [observer_bandwidth]\nattitude = 30.0\n",
    )
    .unwrap();
    let out = dir.join("run");
    let o = uam(&[
        "run",
        scene.to_str().unwrap(),
        "--robot",
        "robot/hexarm.urdf",
        "--gains",
        gains.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["complete"], true, "{s}");
    assert_eq!(s["damping"], 0.9);
    for (name, w, g) in [
        ("x", 3.0, 25.0),
        ("z", 5.0, 25.0),
        ("psi", 15.0, 30.0),
        ("phi", 15.0, 30.0),
        ("shoulder", 12.0, 40.0),
        ("elbow", 8.0, 40.0),
        ("extension", 12.0, 40.0),
    ] {
        let c = &s["gains"][name];
        assert_eq!(c["loop_bandwidth"], w, "{name}: {c}");
        assert_eq!(c["observer_bandwidth"], g, "{name}: {c}");
        let m = c["nominal_inertia"].as_f64().unwrap();
        let kp = c["kp"].as_f64().unwrap();
        let kd = c["kd"].as_f64().unwrap();
        assert!((kp - m * w * w).abs() <= 1e-12 * kp, "{name}: {c}");
        assert!((kd - 2.0 * 0.9 * m * w).abs() <= 1e-12 * kd, "{name}: {c}");
    }
    // The same file on the tilted twin (the same coordinates, another robot data file) flies:
    // gains are keyed by the coordinates, which the URDF sets.
    let out = dir.join("tilted");
    let o = uam(&[
        "run",
        scene.to_str().unwrap(),
        "--robot",
        "robot/hexarm.urdf",
        "--data",
        "robot/hexarm_tilted.toml",
        "--gains",
        gains.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["gains"]["elbow"]["loop_bandwidth"], 8.0, "{s}");
}

#[test]
fn dob_task_flies_an_exact_start_without_noise() {
    // Regression: with no noise and no wind the start is exact, the tool's rotation error a
    // product of rotations whose trace rounding put a hair above 3, and the task law's
    // orientation error (then nalgebra's `acos` of the trace) was NaN: the hexarm diverged at
    // 0.095 s. The log by atan2 (`uam_model::math::rotation_log`) flies it (9.0 mm RMS over
    // the 18 s on both engines; 2 s here).
    let dir = tmp("run_any_robot_exact");
    let text = std::fs::read_to_string(common::root().join("scenes/hexarm_circle.toml")).unwrap();
    let start = text.find("[wind]").unwrap();
    let end = text.find("[[waypoints]]").unwrap();
    let quiet = format!("{}{}", &text[..start], &text[end..])
        .replace("std = 1e-4", "std = 0.0")
        .replace("engine = \"rapier\"", "engine = \"analytic\"");
    assert!(quiet.contains("std = 0.0") && !quiet.contains("[wind]"));
    let scene = dir.join("exact.toml");
    std::fs::write(&scene, quiet).unwrap();
    let out = dir.join("run");
    let o = uam(&[
        "run",
        scene.to_str().unwrap(),
        "--robot",
        "robot/hexarm.urdf",
        "--duration",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["complete"], true, "{s}");
    assert!(
        s["tool"]["orientation_rms"].as_f64().unwrap().is_finite(),
        "{s}"
    );
}
