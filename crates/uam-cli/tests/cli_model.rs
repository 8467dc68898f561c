//! The model and fuzzy commands from the command line: JSON on stdout, one-line errors with
//! exit code 2.

mod common;

use serde_json::Value;

use common::{error_line, uam};

fn json(args: &[&str]) -> Value {
    let o = uam(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("stdout is JSON")
}

/// Exit 2 with the error on one first line naming `needle`; what follows, if anything, is
/// clap's usage and its pointer to `--help`, never more text about the error.
fn fails_with_one_line(args: &[&str], needle: &str) {
    let o = uam(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}");
    let first = error_line(&o);
    assert!(first.starts_with("error: "), "{first}");
    assert!(first.contains(needle), "{first} lacks {needle}");
    assert!(o.stdout.is_empty());
}

#[test]
fn fk_prints_position_rotation_and_euler() {
    let v = json(&["fk", "--q", "0,0,1,0,0,0,1.5707963267948966,0"]);
    let p: Vec<f64> = serde_json::from_value(v["position"].clone()).unwrap();
    assert!((p[2] - 0.815).abs() < 1e-12 && p[0].abs() < 1e-12);
    assert_eq!(v["rotation"].as_array().unwrap().len(), 3);
    assert_eq!(v["euler_zyx"].as_array().unwrap().len(), 3);
}

#[test]
fn negative_lists_parse_both_ways() {
    let a = json(&["fk", "--q", "-1,0,1,0.3,0.1,0,1,0.2"]);
    let b = json(&["fk", "--q=-1,0,1,0.3,0.1,0,1,0.2"]);
    assert_eq!(a, b);
}

#[test]
fn ik_lists_every_solution_with_its_limit_flag_and_round_trips() {
    let v = json(&["ik", "--pose", "0.1,-0.2,0.9,0.3,-0.4,1.2"]);
    assert_eq!(v["case"], 1);
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 2);
    for s in sols {
        let q: Vec<String> = s["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.to_string())
            .collect();
        let fk = json(&["fk", "--q", &q.join(",")]);
        let p: Vec<f64> = serde_json::from_value(fk["position"].clone()).unwrap();
        assert!(
            (p[0] - 0.1).abs() < 1e-9 && (p[1] + 0.2).abs() < 1e-9 && (p[2] - 0.9).abs() < 1e-9
        );
        assert!(s["within_limits"].is_boolean());
    }
    let v = json(&["ik", "--pose", "0,0,1,0.7,0,0"]);
    assert_eq!(v["case"], 2);
}

#[test]
fn model_prints_an_8x8_mass_matrix_and_payload_changes_it() {
    let args = [
        "model",
        "--q",
        "0,0,1,0,0,0,1.57,0",
        "--qd",
        "0,0,0,0.1,0,0,0.5,0",
    ];
    let v = json(&args);
    let m = v["mass_matrix"].as_array().unwrap();
    assert_eq!(m.len(), 8);
    assert!(m.iter().all(|r| r.as_array().unwrap().len() == 8));
    assert_eq!(v["coriolis"].as_array().unwrap().len(), 8);
    let g = v["gravity"][2].as_f64().unwrap();
    assert!((g - 1.197 * 9.81).abs() < 1e-9);
    let mut with = args.to_vec();
    with.extend(["--payload-mass", "0.15"]);
    let g2 = json(&with)["gravity"][2].as_f64().unwrap();
    assert!((g2 - 1.347 * 9.81).abs() < 1e-9);
}

/// `uam model` on the generic multibody path (`--data` given: M and `C q_dot + G` on one
/// kinematic pass, G on its own) gives the paper robot's closed-form M, C q_dot and G to 1e-12
/// at a state that turns every coordinate.
#[test]
fn model_on_the_generic_path_gives_the_closed_forms_numbers() {
    let state = [
        "--q",
        "0.4,-1.0,3.0,0.7,-0.4,0.5,1.1,-0.6",
        "--qd",
        "0.3,0.1,-0.2,0.8,-1.3,0.9,1.5,-2.0",
    ];
    let closed = json(&[&["model"][..], &state].concat());
    let generic = json(
        &[
            &[
                "model",
                "--robot",
                "robot/aerial_manipulator.urdf",
                "--data",
                "robot/aerial_manipulator.toml",
            ][..],
            &state,
        ]
        .concat(),
    );
    assert_eq!(closed["method"], "closed-form");
    assert_eq!(generic["method"], "multibody");
    fn numbers(v: &Value) -> Vec<f64> {
        match v {
            Value::Array(a) => a.iter().flat_map(numbers).collect(),
            x => vec![x.as_f64().unwrap()],
        }
    }
    for key in ["mass_matrix", "coriolis", "gravity"] {
        let (a, b) = (numbers(&closed[key]), numbers(&generic[key]));
        assert_eq!(a.len(), b.len(), "{key}");
        let diff = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(diff < 1e-12, "{key}: {diff:e}");
    }
}

#[test]
fn bad_arguments_are_one_line_naming_the_argument() {
    fails_with_one_line(&["fk", "--q", "1,2,3"], "--q");
    fails_with_one_line(&["fk", "--q", "1,2,3,4,5,6,7,x"], "--q");
    fails_with_one_line(&["ik", "--pose", "1,2"], "--pose");
    fails_with_one_line(
        &["fk", "--q", "0,0,0,0,0,0,0,0", "--robot", "missing.urdf"],
        "--robot missing.urdf",
    );
    fails_with_one_line(&["model", "--q", "0,0,0,0,0,0,0,0", "--qd", "0,0"], "--qd");
    fails_with_one_line(
        &[
            "model",
            "--q",
            "0,0,0,0,0,0,0,0",
            "--qd",
            "0,0,0,0,0,0,0,0",
            "--payload-mass",
            "-1",
        ],
        "--payload-mass",
    );
}

#[test]
fn fuzzy_evaluates_and_clamps_negative_inputs() {
    assert_eq!(json(&["fuzzy", "--e", "-0.5", "--de", "0"])["u"], -0.5);
    let a = json(&["fuzzy", "--e", "-3", "--de", "-3"])["u"]
        .as_f64()
        .unwrap();
    assert!((a + 5.0 / 6.0).abs() < 1e-12);
    fails_with_one_line(&["fuzzy", "--e", "abc", "--de", "0"], "--e");
}

#[test]
fn fuzzy_surface_writes_n_squared_rows_and_a_png() {
    let dir = std::env::temp_dir().join(format!("uam-surface-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, png) = (dir.join("s.csv"), dir.join("s.png"));
    json(&[
        "fuzzy-surface",
        "--n",
        "21",
        "--out",
        csv.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("e,de,u"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 21 * 21);
    let corner = rows.last().unwrap();
    assert_eq!((corner[0], corner[1]), (1.0, 1.0));
    assert!((corner[2] - 5.0 / 6.0).abs() < 1e-12);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bare_uam_prints_the_help_and_exits_2() {
    let o = uam(&[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("Usage: uam <COMMAND>"), "{err}");
    for c in ["run", "compare", "render", "validate-dynamics"] {
        assert!(err.contains(c), "help lists {c}: {err}");
    }
}
