//! Every scene value is range-checked before anything runs: each bad value is a `SceneError`
//! that names the file, the line and the key as a dotted path, never a run that later diverges
//! or "succeeds". Robot-free checks go through `Scene::parse`; those that need the robot
//! (joint limits, the gripper, the thrust) through `simulate::prepare`, as the CLI does.

mod common;

use std::path::Path;

use uam_model::{RobotModel, bundled_robot_path};
use uam_run::scene::{Scene, SceneError, THRUST_MARGIN};
use uam_run::simulate::{Overrides, prepare};

use common::{edited_scene, tmp};

const HOVER: &str = "scenes/hover.toml";
const PICK: &str = "scenes/pick_and_place_calm.toml";
const PAPER: &str = "scenes/paper.toml";

/// `Scene::parse` of `scene` with `edits`.
fn parse(scene: &str, edits: &[(&str, Option<&str>)]) -> Result<Scene, SceneError> {
    Scene::parse(&edited_scene(scene, edits), Path::new(scene))
}

/// The robot-dependent checks too: the edited scene written to a file and prepared.
fn prepared(name: &str, scene: &str, edits: &[(&str, Option<&str>)]) -> Result<(), SceneError> {
    let dir = tmp(&format!("scene-checks-{name}"));
    let path = dir.join(Path::new(scene).file_name().unwrap());
    std::fs::write(&path, edited_scene(scene, edits)).unwrap();
    match prepare(&path, Some(&bundled_robot_path()), &Overrides::default()) {
        Ok(_) => Ok(()),
        Err(e) => Err(e
            .downcast::<SceneError>()
            .unwrap_or_else(|e| panic!("{name}: not a scene error: {e:#}"))),
    }
}

/// Asserts that `r` failed on `key` (the message starts with it); returns the error.
fn refused<T: std::fmt::Debug>(what: &str, r: Result<T, SceneError>, key: &str) -> SceneError {
    let e = r.expect_err(what);
    assert!(
        e.message.starts_with(&format!("{key}:")),
        "{what}: `{e}` does not start with `{key}:`"
    );
    e
}

#[test]
fn shipped_scenes_pass_every_check() {
    for scene in [HOVER, PICK, PAPER] {
        prepared("shipped", scene, &[]).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn divergence_limits_must_lie_in_their_ranges() {
    for (key, bad) in [
        ("limits.max_tilt", "0.0"),
        ("limits.max_tilt", "-0.5"),
        ("limits.max_tilt", "1.5708"),
        ("limits.max_tilt", "nan"),
        ("limits.max_tilt", "inf"),
        ("limits.min_altitude", "-0.01"),
        ("limits.min_altitude", "nan"),
        ("limits.min_altitude", "inf"),
        ("limits.max_position_error", "0.0"),
        ("limits.max_position_error", "nan"),
        ("limits.max_position_error", "inf"),
    ] {
        refused(
            &format!("{key} = {bad}"),
            parse(HOVER, &[(key, Some(bad))]),
            key,
        );
    }
    parse(HOVER, &[("limits.max_tilt", Some("1.5"))]).expect("1.5 rad < pi/2");
}

#[test]
fn the_floor_lies_below_the_start_given_or_from_the_ik() {
    // hover starts at initial.q[2] = 1.0 m.
    let e = refused(
        "floor above initial.q",
        prepared("floor-q", HOVER, &[("limits.min_altitude", Some("1.0"))]),
        "limits.min_altitude",
    );
    assert!(e.message.contains("initial.q[2]"), "{e}");
    prepared("floor-q-ok", HOVER, &[("limits.min_altitude", Some("0.9"))]).unwrap();
    // pick_and_place_calm starts at the IK of its first waypoint.
    let e = refused(
        "floor above the IK start",
        prepared("floor-ik", PICK, &[("limits.min_altitude", Some("3.0"))]),
        "limits.min_altitude",
    );
    assert!(e.message.contains("waypoints[0]"), "{e}");
}

#[test]
fn the_start_lies_within_the_joint_limits_and_above_the_ground() {
    for (key, bad) in [
        ("initial.q[6]", "3.5"),
        ("initial.q[6]", "-0.3"),
        ("initial.q[7]", "2.1"),
        ("initial.q[2]", "-0.2"),
    ] {
        refused(
            &format!("{key} = {bad}"),
            prepared("start", HOVER, &[(key, Some(bad))]),
            key,
        );
    }
    for (key, bad) in [
        ("initial.q[0]", "nan"),
        ("initial.q[3]", "inf"),
        ("initial.q[4]", "1.3"),
    ] {
        refused(
            &format!("{key} = {bad}"),
            parse(HOVER, &[(key, Some(bad))]),
            key,
        );
    }
}

#[test]
fn an_unreachable_first_waypoint_is_named() {
    // theta2 = 2.5 rad is beyond joint_2's +-2 rad and the other IK branch needs theta1 < 0.
    let euler = "[0.6261763646268836, -0.73979851437992, 0.7502508580585278]";
    let e = refused(
        "unreachable",
        prepared(
            "unreachable",
            PICK,
            &[("waypoints[0].euler_zyx", Some(euler))],
        ),
        "waypoints[0]",
    );
    assert!(e.message.contains("unreachable") && e.line.is_some(), "{e}");
}

#[test]
fn waypoint_times_are_finite_non_negative_and_increasing() {
    for (key, bad) in [
        ("waypoints[0].time", "-1.0"),
        ("waypoints[0].time", "nan"),
        ("waypoints[0].time", "inf"),
        ("waypoints[1].time", "0.0"),
    ] {
        refused(
            &format!("{key} = {bad}"),
            parse(PICK, &[(key, Some(bad))]),
            key,
        );
    }
    refused(
        "tool below the ground",
        parse(PICK, &[("waypoints[2].position", Some("[0.0, 0.0, -0.1]"))]),
        "waypoints[2].position",
    );
}

#[test]
fn events_lie_within_the_files_own_duration() {
    for (key, bad) in [
        ("gripper_events[1].time", "24.5"),
        ("gripper_events[0].time", "-0.1"),
        ("gripper_events[0].time", "inf"),
        ("gripper_events[0].time", "nan"),
    ] {
        refused(
            &format!("{key} = {bad}"),
            parse(PICK, &[(key, Some(bad))]),
            key,
        );
    }
    for (key, bad) in [
        ("actuator_loss[0].time", "70.5"),
        ("actuator_loss[0].time", "-1.0"),
        ("actuator_loss[0].time", "nan"),
        ("actuator_loss[0].scale", "0.0"),
        ("actuator_loss[0].scale", "inf"),
    ] {
        refused(
            &format!("{key} = {bad}"),
            parse(PAPER, &[(key, Some(bad))]),
            key,
        );
    }
    // An event at the very end is in range; a shorter --duration may cut events off.
    parse(PICK, &[("gripper_events[1].time", Some("24.0"))]).unwrap();
    let dir = tmp("scene-checks-short");
    let path = dir.join("pick.toml");
    std::fs::write(&path, edited_scene(PICK, &[])).unwrap();
    let short = Overrides {
        duration: Some(1.0),
        engine: None,
        ..Overrides::default()
    };
    prepare(&path, Some(&bundled_robot_path()), &short).expect("events after --duration are fine");
}

#[test]
fn wind_noise_payload_and_rates_refuse_inf_wherever_they_refuse_nan() {
    let cases: &[(&str, &str, &[&str])] = &[
        (HOVER, "wind.mean_speed", &["-1.0", "nan", "inf"]),
        (HOVER, "wind.gust_std", &["-0.1", "nan", "inf"]),
        (HOVER, "wind.gust_time_constant", &["0.0", "nan", "inf"]),
        (HOVER, "wind.reference_altitude", &["0.0", "nan", "inf"]),
        (HOVER, "noise.std", &["-1e-3", "nan", "inf"]),
        (HOVER, "noise.mean", &["nan", "inf"]),
        (HOVER, "control_rate", &["0.0", "nan", "inf"]),
        (HOVER, "duration", &["0.0", "nan", "inf"]),
        (HOVER, "outputs.log_rate", &["0.0", "nan", "inf"]),
        (HOVER, "outputs.transform_rate", &["0.0", "nan", "inf"]),
        (HOVER, "physics.dt", &["0.0", "nan", "inf"]),
        (HOVER, "physics.friction", &["-0.1", "nan", "inf"]),
        (HOVER, "physics.contact_frequency", &["0.0", "nan", "inf"]),
        (PICK, "payload.mass", &["0.0", "nan", "inf"]),
        (PICK, "payload.size", &["0.0", "nan", "inf"]),
        (PICK, "payload.yaw", &["nan", "inf"]),
    ];
    for (scene, key, bads) in cases {
        for bad in *bads {
            refused(
                &format!("{scene} {key} = {bad}"),
                parse(scene, &[(key, Some(bad))]),
                key,
            );
        }
    }
    refused(
        "bandwidth inf",
        parse(
            HOVER,
            &[(
                "controller.observer.bandwidth",
                Some("[inf, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"),
            )],
        ),
        "controller.observer.bandwidth[0] (x)",
    );
}

#[test]
fn the_40_mm_cube_fits_the_gripper_and_a_20_cm_one_does_not() {
    prepared("cube-40", PICK, &[("payload.size", Some("0.04"))]).unwrap();
    let e = refused(
        "20 cm",
        prepared("cube-200", PICK, &[("payload.size", Some("0.2"))]),
        "payload.size",
    );
    assert!(e.message.contains("does not fit"), "{e}");
    // Smaller than the fully closed fingers: nothing to hold.
    refused(
        "1 cm",
        prepared("cube-10", PICK, &[("payload.size", Some("0.01"))]),
        "payload.size",
    );
}

#[test]
fn the_robot_with_its_payload_is_liftable_with_the_thrust_margin() {
    let robot = RobotModel::load(bundled_robot_path()).unwrap();
    let thrust: f64 = robot.input_limits()[..4].iter().map(|l| l.1).sum();
    let limit = THRUST_MARGIN * thrust / robot.gravity - robot.total_mass();
    prepared(
        "mass-ok",
        PICK,
        &[("payload.mass", Some(&format!("{}", limit * 0.99)))],
    )
    .unwrap();
    let e = refused(
        "too heavy",
        prepared(
            "mass-heavy",
            PICK,
            &[("payload.mass", Some(&format!("{}", limit * 1.01)))],
        ),
        "payload.mass",
    );
    assert!(e.message.contains("80 %"), "{e}");
}

#[test]
fn the_gripper_opens_within_the_finger_joint_limits_and_the_servo() {
    for (key, bad) in [
        ("gripper.open", "-0.001"),
        ("gripper.open", "0.021"),
        ("gripper.open", "nan"),
        ("gripper.open", "inf"),
        ("gripper.grip_force", "10.5"),
    ] {
        refused(
            &format!("{key} = {bad}"),
            prepared("gripper", PICK, &[(key, Some(bad))]),
            key,
        );
    }
    prepared("gripper-ok", PICK, &[("gripper.open", Some("0.02"))]).unwrap();
}

#[test]
fn errors_point_at_the_line_of_the_key() {
    let text = edited_scene(PICK, &[("waypoints[1].time", Some("-3.0"))]);
    let e = Scene::parse(&text, Path::new("pick.toml")).unwrap_err();
    let line = text
        .lines()
        .position(|l| l.trim_start().starts_with("time = -3"))
        .unwrap()
        + 1;
    assert_eq!(e.line, Some(line), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("pick.toml:{line}: waypoints[1].time:")),
        "{e}"
    );
    // An [[array]] item itself: the line of its header, comments after it or not.
    let text = std::fs::read_to_string(common::root().join(PAPER)).unwrap();
    let header = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with("[[waypoints]]"))
        .nth(2)
        .unwrap()
        .0
        + 1;
    assert_eq!(uam_run::scene::locate(&text, "waypoints[2]"), Some(header));
    assert_eq!(
        uam_run::scene::locate(&text, "waypoints[2].time"),
        Some(header + 1)
    );
}

#[test]
fn a_scene_name_is_one_short_line() {
    use uam_run::scene::MAX_NAME_CHARS;
    // Any length above the limit (a megabyte included) is refused at once, on its line.
    for n in [MAX_NAME_CHARS + 1, 4 * MAX_NAME_CHARS, 1 << 20] {
        let name = format!("\"{}\"", "x".repeat(n));
        let start = std::time::Instant::now();
        let e = refused("long name", parse(HOVER, &[("name", Some(&name))]), "name");
        assert!(e.message.contains(&format!("not {n} characters")), "{e}");
        assert!(e.line.is_some(), "{e}");
        assert!(start.elapsed() < std::time::Duration::from_secs(1));
    }
    let e = refused(
        "two lines",
        parse(HOVER, &[("name", Some("\"a\\nb\""))]),
        "name",
    );
    assert!(e.message.contains("control characters"), "{e}");
    let ok = format!("\"{}\"", "é".repeat(MAX_NAME_CHARS));
    parse(HOVER, &[("name", Some(&ok))]).expect("the limit itself, in characters");
}

/// The paper scene with every optional array set too: each fixed-size array of the schema
/// appears at least once.
const EVERY_ARRAY: &[(&str, Option<&str>)] = &[
    (
        "initial.q",
        Some("[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.2708, 0.0]"),
    ),
    (
        "controller.observer.bandwidth",
        Some("[25.0, 25.0, 25.0, 40.0, 60.0, 60.0, 60.0, 60.0]"),
    ),
    (
        "controller.observer.nominal_inertia",
        Some("[1.2, 1.2, 1.2, 0.03, 0.02, 0.02, 1e-4, 5e-5]"),
    ),
    (
        "controller.fuzzy.k_e",
        Some("[1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"),
    ),
    (
        "controller.fuzzy.k_de",
        Some("[1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"),
    ),
    (
        "controller.fuzzy.k_u",
        Some("[1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"),
    ),
    (
        "controller.pd.kp",
        Some("[4.0, 4.0, 9.0, 16.0, 256.0, 256.0, 144.0, 144.0]"),
    ),
    (
        "controller.pd.kd",
        Some("[3.6, 3.6, 5.4, 7.2, 25.6, 25.6, 21.6, 21.6]"),
    ),
];

/// Every array of numbers in a TOML document as `(dotted path, its numbers)`: keys, `[[array]]`
/// items and arrays of arrays addressed as `waypoints[2].position`, `wind.direction[1]`.
fn number_arrays(doc: &toml_edit::DocumentMut) -> Vec<(String, Vec<f64>)> {
    fn numbers(a: &toml_edit::Array) -> Option<Vec<f64>> {
        a.iter()
            .map(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
            .collect()
    }
    fn value(path: String, v: &toml_edit::Value, out: &mut Vec<(String, Vec<f64>)>) {
        match v {
            toml_edit::Value::Array(a) => match numbers(a) {
                Some(n) if !a.is_empty() => out.push((path, n)),
                _ => a
                    .iter()
                    .enumerate()
                    .for_each(|(i, v)| value(format!("{path}[{i}]"), v, out)),
            },
            toml_edit::Value::InlineTable(t) => t
                .iter()
                .for_each(|(k, v)| value(format!("{path}.{k}"), v, out)),
            _ => {}
        }
    }
    fn table(prefix: &str, t: &dyn toml_edit::TableLike, out: &mut Vec<(String, Vec<f64>)>) {
        for (k, item) in t.iter() {
            let path = if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            };
            match item {
                toml_edit::Item::Value(v) => value(path, v, out),
                toml_edit::Item::Table(t) => table(&path, t, out),
                toml_edit::Item::ArrayOfTables(a) => a
                    .iter()
                    .enumerate()
                    .for_each(|(i, t)| table(&format!("{path}[{i}]"), t, out)),
                toml_edit::Item::None => {}
            }
        }
    }
    let mut out = Vec::new();
    table("", doc.as_table(), &mut out);
    out
}

/// `values` cut or padded (with its first value) to `n` numbers, as a TOML array.
fn of_length(values: &[f64], n: usize) -> String {
    let v: Vec<String> = (0..n)
        .map(|i| format!("{:?}", values.get(i).unwrap_or(&values[0])))
        .collect();
    format!("[{}]", v.join(", "))
}

#[test]
fn every_fixed_size_array_refuses_every_other_length() {
    let base = edited_scene(PAPER, EVERY_ARRAY);
    Scene::parse(&base, Path::new(PAPER)).expect("the base scene passes");
    let doc: toml_edit::DocumentMut = base.parse().unwrap();
    let arrays = number_arrays(&doc);
    // The schema's fixed-size arrays, each found in the scene (the test covers them all).
    let mut keys: Vec<String> = arrays
        .iter()
        .map(|(p, _)| {
            let mut k = p.clone();
            while let Some(open) = k.find('[') {
                let close = open + k[open..].find(']').unwrap();
                k.replace_range(open..=close, "");
            }
            k
        })
        .collect();
    keys.sort();
    keys.dedup();
    assert_eq!(
        keys,
        [
            "controller.fuzzy.k_de",
            "controller.fuzzy.k_e",
            "controller.fuzzy.k_u",
            "controller.observer.bandwidth",
            "controller.observer.nominal_inertia",
            "controller.pd.kd",
            "controller.pd.kp",
            "initial.q",
            "stands.top",
            "stands.width",
            "waypoints.euler_zyx",
            "waypoints.position",
            "wind.direction",
        ]
    );
    for (path, values) in &arrays {
        let n = values.len();
        let leaf = path.rsplit('.').next().unwrap().split('[').next().unwrap();
        for len in (0..=n + 3).filter(|l| *l != n) {
            let text = common::edit(&base, &[(path.as_str(), Some(&of_length(values, len)))]);
            let e = Scene::parse(&text, Path::new("s.toml"))
                .expect_err(&format!("{path} with {len} values"));
            assert!(
                e.message.contains(&format!(
                    "field `{leaf}`: invalid length {len}, expected an array of length {n}"
                )),
                "{path} with {len}: {e}"
            );
            assert_eq!(
                e.line,
                uam_run::scene::locate(&text, path),
                "{path} with {len}: {e}"
            );
        }
    }
}

#[test]
fn every_gains_array_refuses_every_other_length() {
    use uam_run::gains::LoadedGains;
    let dir = tmp("gains-lengths");
    let path = dir.join("gains.toml");
    let eight = of_length(&[1.0], 8);
    for (table, key) in [
        ("fuzzy", "k_e"),
        ("fuzzy", "k_de"),
        ("fuzzy", "k_u"),
        ("pd", "kp"),
        ("pd", "kd"),
    ] {
        for len in 0..=11 {
            let keys: Vec<&str> = if table == "fuzzy" {
                vec!["k_e", "k_de", "k_u"]
            } else {
                vec!["kp", "kd"]
            };
            let mut text = format!("[controller.{table}]\n");
            for k in keys {
                let v = if k == key {
                    of_length(&[1.0], len)
                } else {
                    eight.clone()
                };
                text.push_str(&format!("{k} = {v}\n"));
            }
            std::fs::write(&path, &text).unwrap();
            let r = LoadedGains::read(&path);
            if len == 8 {
                r.unwrap_or_else(|e| panic!("{key}: {e:#}"));
                continue;
            }
            let line = text.lines().position(|l| l.starts_with(key)).unwrap() + 1;
            let e = format!("{:#}", r.expect_err(key));
            assert!(
                e.starts_with(&format!(
                    "--gains {}:{line}: field `{key}`: invalid length {len}, expected an array of length 8",
                    path.display()
                )),
                "{key} with {len}: {e}"
            );
        }
    }
}

#[test]
fn a_key_or_table_given_twice_is_named_on_its_line() {
    let text = std::fs::read_to_string(common::root().join(HOVER)).unwrap();
    let mut tried = 0;
    for (i, l) in text.lines().enumerate() {
        let key = if let Some(h) = l.strip_prefix('[').filter(|h| !h.starts_with('[')) {
            h.split(']').next().unwrap().rsplit('.').next().unwrap()
        } else if let Some((k, _)) = l.split_once(" = ").filter(|_| !l.starts_with('#')) {
            k.trim()
        } else {
            continue;
        };
        let lines: Vec<&str> = text.lines().collect();
        let twice = [&lines[..=i], &[l], &lines[i + 1..]].concat().join("\n");
        let e = Scene::parse(&twice, Path::new("s.toml")).expect_err(l);
        assert!(
            e.message.contains(&format!("duplicate key `{key}`")),
            "`{l}` twice: {e}"
        );
        assert_eq!(e.line, Some(i + 2), "`{l}` twice: {e}");
        tried += 1;
    }
    assert!(tried > 15, "{tried} keys and tables");
}
