//! `uam validate-dynamics --robot URDF` on a robot that is not the paper's: the generic
//! multibody model against the engine's world of any robot, its JSON keys as
//! `docs/robot.md` lists them; the paper robot named by its path keeps today's path and
//! output.

mod common;

use common::{assert_ok, ok_json, root, uam};

fn fixture(name: &str) -> String {
    root()
        .join("crates/uam-model/tests/fixtures")
        .join(name)
        .to_str()
        .unwrap()
        .to_owned()
}

#[test]
fn a_fixture_with_mimic_joints_validates_through_the_generic_world() {
    let (urdf, data) = (fixture("mimic.urdf"), fixture("six_rotors.toml"));
    let args = [
        "validate-dynamics",
        "--robot",
        &urdf,
        "--data",
        &data,
        "--samples",
        "5",
        "--json",
    ];
    let v = ok_json(&uam(&args));
    assert_eq!(v["passed"], true, "{v}");
    assert_eq!(v["method"], "multibody");
    assert_eq!(v["robot"], "mimic");
    assert_eq!(v["samples"], 5);
    let coordinates: Vec<&str> = v["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert_eq!(
        coordinates,
        [
            "x",
            "y",
            "z",
            "psi",
            "theta",
            "phi",
            "shoulder",
            "finger_a_joint"
        ]
    );
    // The mimic joints (elbow, finger_b) are engine DoFs of their own.
    assert_eq!(v["engine_dofs"], 10);
    let m = v["mass_matrix_max_rel_error"].as_f64().unwrap();
    let a = v["acceleration_max_rel_error"].as_f64().unwrap();
    assert!(
        m <= v["mass_matrix_tolerance"].as_f64().unwrap() && m >= 0.0,
        "{v}"
    );
    assert!(
        a <= v["acceleration_tolerance"].as_f64().unwrap() && a >= 0.0,
        "{v}"
    );
    assert!(v["acceleration_max_abs_error"].is_number());
    // The 1 s open-loop flight against the generic analytic plant, as the paper robot's keys.
    let t = &v["trajectory"];
    assert_eq!(t["duration_s"], 1.0, "{v}");
    for key in [
        "engine_dt_s",
        "max_position_error_m",
        "max_angle_error_rad",
        "distance_travelled_m",
    ] {
        assert!(t[key].as_f64().is_some_and(|x| x >= 0.0), "{key}: {v}");
    }
    assert!(v.get("trajectory_note").is_none(), "{v}");
    assert!(v["closed_form_refused"].is_string());

    // Without --json: the same check as text, with the flight's line.
    let o = uam(&args[..args.len() - 1]);
    assert_ok(&o);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("1 s open loop against the generic analytic plant: ")
            && text.contains("PASS"),
        "{text}"
    );
}

/// The bundled robot named by its path is the paper's: today's check (the 1 s open-loop
/// flight included), the same output as without `--robot`.
#[test]
fn the_paper_robot_by_its_path_keeps_todays_check() {
    let urdf = root().join("robot/aerial_manipulator.urdf");
    let urdf = urdf.to_str().unwrap();
    let by_path = uam(&[
        "validate-dynamics",
        "--samples",
        "3",
        "--json",
        "--robot",
        urdf,
    ]);
    let default = uam(&["validate-dynamics", "--samples", "3", "--json"]);
    assert_ok(&by_path);
    assert_eq!(by_path.stdout, default.stdout);
    let v = ok_json(&by_path);
    assert!(v["trajectory"]["max_position_error_m"].is_number());
    assert!(v.get("method").is_none());
}
