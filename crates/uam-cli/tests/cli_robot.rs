//! `uam robot`: the keys of `--json` and their numbers for the bundled robot, checked against
//! its robot data file and the masses of docs/robot.md; the text report says the same.

mod common;

use serde_json::Value;

use common::uam;

const URDF: &str = "robot/aerial_manipulator.urdf";

#[test]
fn robot_json_has_exactly_its_keys_and_the_bundled_robots_numbers() {
    let o = uam(&["robot", URDF, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "controllable",
            "coordinates",
            "damping",
            "effectiveness",
            "fully_actuated",
            "gains",
            "hover_residual",
            "hover_thrusts",
            "mass",
            "rank"
        ]
    );
    assert_eq!(
        v["coordinates"],
        serde_json::json!(["x", "y", "z", "psi", "theta", "phi", "joint_1", "joint_2"])
    );
    // docs/robot.md: 1 kg body, 30 + 55 + 92 g of arm, two fingers of 10 g.
    let total = v["mass"]["total"].as_f64().unwrap();
    assert!((total - 1.197).abs() < 1e-12, "{total}");
    let links = v["mass"]["links"].as_array().unwrap();
    let sum: f64 = links.iter().map(|l| l["mass"].as_f64().unwrap()).sum();
    assert!((sum - total).abs() < 1e-12);
    assert_eq!(links[0]["name"], "base_link");
    // The default gains: x's nominal inertia is the total mass (M's translational block is
    // m I in any configuration), kp = M_n w^2 and kd = 2 M_n w at w = 3 rad/s, damping 1.
    assert_eq!(v["damping"], 1.0);
    let x = &v["gains"]["x"];
    assert!(
        (x["nominal_inertia"].as_f64().unwrap() - total).abs() < 1e-12,
        "{x}"
    );
    assert!(
        (x["kp"].as_f64().unwrap() - 9.0 * total).abs() < 1e-12,
        "{x}"
    );
    assert!(
        (x["kd"].as_f64().unwrap() - 6.0 * total).abs() < 1e-12,
        "{x}"
    );
    assert_eq!(x["observer_bandwidth"], 25.0);
    assert_eq!(v["gains"]["joint_2"]["loop_bandwidth"], 10.0);
    // Column j: [0, 0, 1, y_j, -x_j, -s_j k_m/k_f] of robot/aerial_manipulator.toml's rotor j.
    let data: toml_edit::DocumentMut =
        std::fs::read_to_string(common::root().join("robot/aerial_manipulator.toml"))
            .unwrap()
            .parse()
            .unwrap();
    let rotors = data["rotors"]["rotor"].as_array_of_tables().unwrap();
    let e: Vec<Vec<f64>> = serde_json::from_value(v["effectiveness"].clone()).unwrap();
    assert_eq!(e.len(), 6);
    assert_eq!(rotors.len(), 4);
    for (j, r) in rotors.iter().enumerate() {
        let p: Vec<f64> = r["position"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_float().unwrap())
            .collect();
        let gamma = r["k_m"].as_float().unwrap() / r["k_f"].as_float().unwrap();
        let spin = r["spin"].as_integer().unwrap() as f64;
        let want = [0.0, 0.0, 1.0, p[1], -p[0], -spin * gamma];
        for k in 0..6 {
            assert!(
                (e[k][j] - want[k]).abs() < 1e-15,
                "row {k} col {j}: {} {}",
                e[k][j],
                want[k]
            );
        }
    }
    assert_eq!(v["rank"], 4);
    assert_eq!(
        v["controllable"],
        serde_json::json!(["force z", "torque x", "torque y", "torque z"])
    );
    assert_eq!(v["fully_actuated"], false);
    // The thrusts, within 0..6 N, carry the weight and leave no yaw.
    let f: Vec<f64> = serde_json::from_value(v["hover_thrusts"].clone()).unwrap();
    assert!(f.iter().all(|x| (0.0..=6.0).contains(x)));
    let weight = total * 9.81;
    assert!((f.iter().sum::<f64>() - weight).abs() < 1e-9 * weight);
    let yaw: f64 = (0..4).map(|j| e[5][j] * f[j]).sum();
    assert!(yaw.abs() < 1e-9);
    let residual: Vec<f64> = serde_json::from_value(v["hover_residual"].clone()).unwrap();
    assert_eq!(residual.len(), 6);
    assert!(residual.iter().all(|x| x.abs() < 1e-9 * weight));

    // The text report, and `--data` naming the same file, say the same.
    let o = uam(&["robot", URDF, "--data", "robot/aerial_manipulator.toml"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("coordinates (8): x, y, z, psi, theta, phi, joint_1, joint_2"),
        "{text}"
    );
    assert!(text.contains("mass: 1.197000 kg"), "{text}");
    assert!(
        text.contains(
            "rank: 4\nproduces alone: force z, torque x, torque y, torque z\nfully actuated: no"
        ),
        "{text}"
    );
}

/// Issue 30: `robot/hexarm.urdf` (six coplanar rotors, a 3-joint arm) with `hexarm.toml` has
/// rank 4 and is not fully actuated; with `hexarm_tilted.toml` (`tilt_deg = 20`) rank 6, fully
/// actuated. Rotor 1's column (on +x at 0.03 m height, spin +1) is `[a; r x a - gamma a]` with
/// `a = (0, -sin 20, cos 20)` worked out here; the hover thrusts lie within 0..10 N and carry
/// the weight (3.060538 kg, the URDF's masses summed in its comments' order).
#[test]
fn the_tilted_hexarm_is_fully_actuated_and_the_plain_one_is_not() {
    let mass = 2.647 + 0.05 + 0.14853845 + 0.115 + 0.08 + 2.0 * 0.010;
    let weight = mass * 9.81;
    let gamma = 6.99e-8 / 4.138e-6;
    let t = 20f64.to_radians();
    let (s, c) = t.sin_cos();
    for (data, rank, full, column) in [
        (
            "robot/hexarm.toml",
            4,
            false,
            [0.0, 0.0, 1.0, 0.0, -0.185, -gamma],
        ),
        (
            "robot/hexarm_tilted.toml",
            6,
            true,
            [
                0.0,
                -s,
                c,
                0.03 * s,
                -0.185 * c + gamma * s,
                -0.185 * s - gamma * c,
            ],
        ),
    ] {
        let o = uam(&["robot", "robot/hexarm.urdf", "--data", data, "--json"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["rank"], rank, "{data}");
        assert_eq!(v["fully_actuated"], full, "{data}");
        let total = v["mass"]["total"].as_f64().unwrap();
        assert!((total - mass).abs() < 1e-12, "{data}: {total}");
        let e: Vec<Vec<f64>> = serde_json::from_value(v["effectiveness"].clone()).unwrap();
        for k in 0..6 {
            assert!(
                (e[k][0] - column[k]).abs() < 1e-15,
                "{data}: row {k}: {} {}",
                e[k][0],
                column[k]
            );
        }
        let f: Vec<f64> = serde_json::from_value(v["hover_thrusts"].clone()).unwrap();
        assert_eq!(f.len(), 6);
        assert!(f.iter().all(|x| (0.0..=10.0).contains(x)), "{data}: {f:?}");
        let lift: f64 = (0..6).map(|j| e[2][j] * f[j]).sum();
        assert!((lift - weight).abs() < 1e-9 * weight, "{data}: {lift}");
    }
    let o = uam(&[
        "robot",
        "robot/hexarm.urdf",
        "--data",
        "robot/hexarm_tilted.toml",
    ]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("rank: 6\nproduces alone: force x, force y, force z, torque x, torque y, torque z\nfully actuated: yes"),
        "{text}"
    );
}

#[test]
fn robot_shows_a_gains_file_resolved_on_the_robot() {
    // `--gains`: the file's entries over the defaults, a coordinate's own over its group's.
    let dir = common::tmp("cli_robot_gains");
    let file = dir.join("gains.toml");
    std::fs::write(
        &file,
        "robot = \"uam_aerial_manipulator\"\ndamping = 0.7\n\
         [loop_bandwidth]\njoints = 12.0\njoint_2 = 8.0\n[observer_bandwidth]\nposition = 20.0\n",
    )
    .unwrap();
    let o = uam(&["robot", URDF, "--json", "--gains", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["damping"], 0.7);
    let g = &v["gains"];
    assert_eq!(g["joint_1"]["loop_bandwidth"], 12.0);
    assert_eq!(g["joint_2"]["loop_bandwidth"], 8.0);
    assert_eq!(g["z"]["loop_bandwidth"], 3.0);
    assert_eq!(g["z"]["observer_bandwidth"], 20.0);
    assert_eq!(g["theta"]["observer_bandwidth"], 40.0);
    let m = g["joint_2"]["nominal_inertia"].as_f64().unwrap();
    let kd = g["joint_2"]["kd"].as_f64().unwrap();
    assert!(
        (kd - 2.0 * 0.7 * m * 8.0).abs() <= 1e-12 * kd,
        "{}",
        g["joint_2"]
    );
    // The text report has the same table.
    let o = uam(&["robot", URDF, "--gains", file.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("gains at the hover start (level, the arm at home; damping 0.7)"),
        "{text}"
    );
    assert!(
        text.lines()
            .any(|l| l.trim_start().starts_with("joint_2") && l.contains("8.000")),
        "{text}"
    );
}

#[test]
fn a_robot_no_controller_flies_is_still_described() {
    // Four rotors on the base's x axis, tilted 20 deg about it (-, +, +, -): rank 4 (force y
    // and z, torques y and z) and a hover, but no roll torque, so neither the cascade nor the
    // direct wrench flies it. `uam robot` describes it and says why it has no gains; asked
    // for a gains file's gains it refuses (exit 2).
    let dir = common::tmp("cli_robot_no_controller");
    let root = common::root();
    std::fs::copy(root.join("robot/hexarm.urdf"), dir.join("robot.urdf")).unwrap();
    let (s, c) = 20f64.to_radians().sin_cos();
    let mut data = String::from(
        "gravity = 9.81\n[rotors]\ninertia = 2.5e-5\nthrust_min = 0.0\nthrust_max = 10.0\n",
    );
    for (i, (x, tilt, spin)) in [
        (0.185, -1.0, 1),
        (0.0925, 1.0, -1),
        (-0.0925, 1.0, 1),
        (-0.185, -1.0, -1),
    ]
    .iter()
    .enumerate()
    {
        data += &format!(
            "[[rotors.rotor]]\nname = \"rotor_{}\"\nposition = [{x}, 0.0, 0.03]\n\
             axis = [0.0, {}, {c}]\nk_f = 4.138e-6\nk_m = 6.99e-8\nspin = {spin}\n",
            i + 1,
            tilt * s
        );
    }
    std::fs::write(dir.join("robot.toml"), data).unwrap();
    let urdf = dir.join("robot.urdf");
    let o = uam(&["robot", urdf.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["rank"], 4);
    assert!(v["gains"].is_null() && v["damping"].is_null(), "{v}");
    let why = v["gains_error"].as_str().unwrap();
    assert!(why.contains("cannot produce torque x"), "{why}");
    let o = uam(&["robot", urdf.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("gains: none: "), "{text}");
    let gains = dir.join("gains.toml");
    std::fs::write(&gains, "[loop_bandwidth]\nz = 4.0\n").unwrap();
    let o = uam(&[
        "robot",
        urdf.to_str().unwrap(),
        "--gains",
        gains.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot produce torque x"));
}
