//! Loading the robot: the bundled URDF is valid, and every kind of bad input is a clear,
//! typed error that names what is wrong.

mod common;

use uam_model::{ModelError, RobotModel, bundled_robot_path};

fn bundled() -> (String, String) {
    let urdf = std::fs::read_to_string(bundled_robot_path()).unwrap();
    let data = std::fs::read_to_string(bundled_robot_path().with_extension("toml")).unwrap();
    (urdf, data)
}

fn load_modified(urdf_edit: impl Fn(String) -> String) -> Result<RobotModel, ModelError> {
    let (urdf, data) = bundled();
    RobotModel::from_strs(&urdf_edit(urdf), &data)
}

#[test]
fn bundled_robot_has_table_2_masses_and_inertias() {
    let r = common::robot();
    let base = r.link_index("base_link").unwrap();
    let b = r.links[base].inertial.unwrap();
    assert_eq!(b.mass, 1.0);
    assert_eq!(
        [b.inertia[(0, 0)], b.inertia[(1, 1)], b.inertia[(2, 2)]],
        [13.215e-3, 12.522e-3, 23.527e-3]
    );
    let arm: f64 = ["link_0", "link_1", "link_2", "finger_left", "finger_right"]
        .iter()
        .map(|n| r.links[r.link_index(n).unwrap()].inertial.unwrap().mass)
        .sum();
    assert!((arm - 0.197).abs() < 1e-12);
    assert_eq!(r.arm_limits()[0].effort, 0.7);
    assert_eq!(r.arm_limits()[1].effort, 0.4);
    assert_eq!(r.gripper.joints.len(), 2);
    assert!((r.gripper.max_finger_force() - 10.0).abs() < 1e-12);
}

#[test]
fn missing_file_names_the_path() {
    let e = RobotModel::load("/nonexistent/robot.urdf").unwrap_err();
    assert!(e.to_string().contains("/nonexistent/robot.urdf"), "{e}");
}

#[test]
fn missing_link_and_joint_are_named() {
    let e = load_modified(|u| u.replace("\"end_effector\"", "\"tool\"")).unwrap_err();
    assert!(
        matches!(e, ModelError::MissingLink { ref name } if name == "end_effector"),
        "{e}"
    );
    let e = load_modified(|u| u.replace("\"joint_2\"", "\"elbow\"")).unwrap_err();
    assert!(
        matches!(e, ModelError::MissingJoint { ref name } if name == "joint_2"),
        "{e}"
    );
}

#[test]
fn non_positive_mass_is_rejected() {
    let e = load_modified(|u| u.replace("<mass value=\"0.055\"/>", "<mass value=\"-0.055\"/>"))
        .unwrap_err();
    assert!(
        matches!(e, ModelError::NonPositiveMass { ref link, .. } if link == "link_1"),
        "{e}"
    );
}

#[test]
fn non_positive_definite_inertia_is_rejected() {
    let e = load_modified(|u| u.replace("ixx=\"2.53e-5\"", "ixx=\"-2.53e-5\"")).unwrap_err();
    assert!(
        matches!(e, ModelError::InertiaNotPositiveDefinite { ref link, .. } if link == "link_1"),
        "{e}"
    );
    // positive but not physical (triangle inequality)
    let e = load_modified(|u| u.replace("izz=\"2.66e-5\"", "izz=\"9.0e-5\"")).unwrap_err();
    assert!(
        matches!(e, ModelError::InertiaNotPositiveDefinite { .. }),
        "{e}"
    );
}

#[test]
fn a_chain_that_is_not_eq6_is_rejected() {
    let e =
        load_modified(|u| u.replace("<axis xyz=\"1 0 0\"/>", "<axis xyz=\"0 1 0\"/>")).unwrap_err();
    assert!(matches!(e, ModelError::NotEq6Chain { .. }), "{e}");
}

#[test]
fn wrong_topology_is_rejected() {
    // joint_2 hung from the body instead of link_1
    let e = load_modified(|u| {
        u.replace(
            "<parent link=\"link_1\"/>\n    <child link=\"link_2\"/>",
            "<parent link=\"base_link\"/>\n    <child link=\"link_2\"/>",
        )
    })
    .unwrap_err();
    assert!(matches!(e, ModelError::Topology { .. }), "{e}");
}

#[test]
fn a_revolute_joint_without_limits_is_rejected() {
    let e = load_modified(|u| {
        u.replace(
            "<limit lower=\"-2.0\" upper=\"2.0\" effort=\"0.4\" velocity=\"5.5\"/>",
            "<limit effort=\"0.4\" velocity=\"5.5\"/>",
        )
    })
    .unwrap_err();
    assert!(
        matches!(e, ModelError::InvalidLimit { ref joint, .. } if joint == "joint_2"),
        "{e}"
    );
}

#[test]
fn malformed_xml_is_a_urdf_error() {
    let e = load_modified(|u| u.replace("</robot>", "")).unwrap_err();
    assert!(matches!(e, ModelError::Urdf { .. }), "{e}");
}

#[test]
fn robot_data_errors_name_line_and_field() {
    let (urdf, data) = bundled();
    let e = RobotModel::from_strs(&urdf, &data.replace("k_f = 1.285e-5", "k_f = \"fast\""))
        .unwrap_err()
        .to_string();
    assert!(e.contains("k_f") && e.contains("line"), "{e}");
    let e = RobotModel::from_strs(&urdf, &data.replace("spin = -1", "spin = 2"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("spin"), "{e}");
    let e = RobotModel::from_strs(&urdf, &data.replace("pinion_radius", "pinion_radiuss"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("pinion_radiuss"), "{e}");
}

#[test]
fn robot_data_checks_are_typed_and_name_the_rotor_or_key() {
    use uam_model::RobotDataError;
    let (urdf, data) = bundled();
    let problem = |edit: (&str, &str)| match RobotModel::from_strs(
        &urdf,
        &data.replacen(edit.0, edit.1, 1),
    ) {
        Err(ModelError::InvalidRobotData { problem, .. }) => problem,
        other => panic!("{edit:?}: expected a robot data check to fail, got {other:?}"),
    };
    assert_eq!(
        problem(("spin = -1", "spin = 2")),
        RobotDataError::RotorSpin {
            rotor: "rotor_2".into(),
            spin: 2
        }
    );
    let e = problem(("spin = -1", "spin = 2"));
    assert_eq!(
        e.to_string(),
        "rotor `rotor_2`: spin must be 1 or -1, got 2"
    );
    assert_eq!(
        problem(("gravity = 9.81", "gravity = -1.0")),
        RobotDataError::Gravity { gravity: -1.0 }
    );
    assert_eq!(
        problem(("thrust_max = 6.0", "thrust_max = -6.0")),
        RobotDataError::ThrustRange {
            thrust_min: 0.0,
            thrust_max: -6.0
        }
    );
    assert!(matches!(
        problem(("area_1 = 0.045", "area_1 = -0.045")),
        RobotDataError::WindAreas { area_1, .. } if area_1 == -0.045
    ));
    let e = RobotModel::from_strs(&urdf, &data.replacen("gravity = 9.81", "gravity = 0.0", 1))
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "invalid robot data file <robot data>: gravity must be positive, got 0"
    );
}

/// The bundled URDF with link `link`'s `<inertial>` block removed.
fn without_inertial(urdf: &str, link: &str) -> String {
    let at = urdf
        .find(&format!("<link name=\"{link}\">"))
        .unwrap_or_else(|| panic!("no link `{link}` with a body"));
    let start = at + urdf[at..].find("<inertial>").unwrap();
    let end = start + urdf[start..].find("</inertial>").unwrap() + "</inertial>".len();
    assert!(
        !urdf[at..start].contains("</link>"),
        "`{link}` has no <inertial>"
    );
    format!("{}{}", &urdf[..start], &urdf[end..])
}

#[test]
fn every_link_a_moving_joint_carries_needs_an_inertial() {
    use uam_model::robot::JointKind;
    let r = common::robot();
    let (urdf, data) = bundled();
    let mut moving = 0;
    for (l, link) in r.links.iter().enumerate() {
        if link.inertial.is_none() {
            continue; // the tool frame
        }
        let joint = r.joints.iter().find(|j| j.child == l);
        let result = RobotModel::from_strs(&without_inertial(&urdf, &link.name), &data);
        match joint {
            Some(j) if j.kind == JointKind::Fixed => {
                // A massless frame welded into its parent's body: the documented exception.
                let m = result.unwrap_or_else(|e| panic!("{}: {e}", link.name));
                assert!(m.links[l].inertial.is_none());
            }
            _ => {
                moving += 1;
                let e = result.expect_err(&link.name);
                let expected = joint.map(|j| j.name.clone());
                assert!(
                    matches!(&e, ModelError::MasslessLink { link: n, joint } if *n == link.name && *joint == expected),
                    "{}: {e}",
                    link.name
                );
                assert!(e.to_string().contains(&format!("`{}`", link.name)), "{e}");
            }
        }
    }
    // base_link, link_1, link_2 and the two fingers.
    assert_eq!(moving, 5);
}

#[test]
fn mimic_parameters_must_be_finite() {
    for (attr, good) in [("multiplier", "1"), ("offset", "0")] {
        for bad in ["nan", "NaN", "inf", "-inf", "1e400"] {
            let e = load_modified(|u| {
                u.replace(&format!("{attr}=\"{good}\""), &format!("{attr}=\"{bad}\""))
            });
            match e {
                Err(ModelError::NonFinite { what }) => assert!(
                    what.contains(attr) && what.contains("`finger_right_joint`"),
                    "{what}"
                ),
                other => panic!("{attr} = {bad}: {other:?}"),
            }
        }
    }
}

/// The bundled URDF with `depth` nested elements before `</robot>` (1 + `depth` levels).
fn nested(depth: usize) -> String {
    let (urdf, _) = bundled();
    let nest = format!("{}{}", "<x>".repeat(depth), "</x>".repeat(depth));
    urdf.replace("</robot>", &format!("{nest}\n</robot>"))
}

#[test]
fn any_nesting_deeper_than_the_limit_is_refused_before_parsing() {
    use uam_model::robot::MAX_URDF_DEPTH;
    let (_, data) = bundled();
    let line = bundled().0.lines().count();
    // `<robot>` is level 1: up to MAX_URDF_DEPTH - 1 levels inside it load.
    for depth in (MAX_URDF_DEPTH - 4)..MAX_URDF_DEPTH {
        RobotModel::from_strs(&nested(depth), &data).unwrap_or_else(|e| panic!("{depth}: {e}"));
    }
    for depth in (MAX_URDF_DEPTH..MAX_URDF_DEPTH + 4).chain([1_000, 200_000, 2_000_000]) {
        let e = RobotModel::from_strs(&nested(depth), &data).expect_err("too deep");
        assert!(
            matches!(e, ModelError::UrdfTooDeep { limit, line: l, .. } if limit == MAX_URDF_DEPTH && l == line),
            "{depth}: {e}"
        );
        assert!(
            e.to_string()
                .contains(&format!("deeper than {MAX_URDF_DEPTH} levels")),
            "{e}"
        );
    }
    // Alone, without a robot around it, and inside a comment (which does not nest).
    let deep = "<a>".repeat(500_000);
    let e = RobotModel::from_strs(&deep, &data).unwrap_err();
    assert!(matches!(e, ModelError::UrdfTooDeep { line: 1, .. }), "{e}");
    let commented = nested(0).replace("</robot>", &format!("<!-- {deep} -->\n</robot>"));
    RobotModel::from_strs(&commented, &data).expect("a comment nests nothing");
}

#[test]
fn a_malformed_axis_names_its_joint() {
    for bad in ["1 0", "1 0 0 0", "one 0 0", ""] {
        let e = load_modified(|u| {
            u.replacen(
                "<axis xyz=\"1 0 0\"/>",
                &format!("<axis xyz=\"{bad}\"/>"),
                1,
            )
        })
        .unwrap_err();
        assert!(matches!(e, ModelError::Urdf { .. }), "{bad}: {e}");
        assert!(
            e.to_string()
                .contains(&format!("joint `joint_1` (line 145): <axis xyz=\"{bad}\">")),
            "{bad}: {e}"
        );
    }
    // A vector of a link names the link.
    let e =
        load_modified(|u| u.replacen("<origin xyz=\"0 -0.042 0\"", "<origin xyz=\"0 -0.042\"", 1))
            .unwrap_err();
    assert!(e.to_string().contains("link `link_1`"), "{e}");
}

#[test]
fn a_rotor_position_of_any_other_length_is_refused() {
    let (urdf, data) = bundled();
    let from = "position = [0.2235, 0.0, 0.045]";
    assert!(data.contains(from));
    for n in 0..=6 {
        let values: Vec<&str> = ["0.2235", "0.0", "0.045", "0.0", "0.0", "0.0"][..n].to_vec();
        let edited = data.replacen(from, &format!("position = [{}]", values.join(", ")), 1);
        let r = RobotModel::from_strs(&urdf, &edited);
        if n == 3 {
            r.unwrap();
            continue;
        }
        let e = r.expect_err("another length").to_string();
        assert!(
            e.contains(&format!(
                "invalid length {n}, expected an array of length 3"
            )) && e.contains("line"),
            "{n}: {e}"
        );
    }
}

/// `[rotors.dynamics]` and `[servos]`: optional (the robot loads without them, with `None`),
/// read into the model where given, and each out-of-range value refused naming its key.
#[test]
fn actuator_dynamics_tables_are_optional_and_their_checks_name_the_key() {
    use uam_model::RobotDataError;
    let (urdf, data) = bundled();
    let robot = RobotModel::from_strs(&urdf, &data).unwrap();
    let m = robot
        .rotors
        .dynamics
        .expect("the bundled robot has [rotors.dynamics]");
    assert_eq!(
        (m.time_constant_up, m.time_constant_down, m.speed_max),
        (0.03, 0.03, 700.0)
    );
    assert_eq!(robot.servos.unwrap().time_constant, 0.008);
    let without = |table: &str| {
        let start = data.find(table).unwrap();
        let end = start + data[start..].find("\n\n").unwrap();
        format!("{}{}", &data[..start], &data[end..])
    };
    let bare = RobotModel::from_strs(&urdf, &without("[servos]")).unwrap();
    assert!(bare.servos.is_none() && bare.rotors.dynamics.is_some());
    let bare = RobotModel::from_strs(&urdf, &without("[rotors.dynamics]")).unwrap();
    assert!(bare.rotors.dynamics.is_none() && bare.servos.is_some());
    for (from, to, field) in [
        (
            "time_constant_up = 0.03",
            "time_constant_up = -0.01",
            "rotors.dynamics.time_constant_up",
        ),
        (
            "time_constant_down = 0.03",
            "time_constant_down = nan",
            "rotors.dynamics.time_constant_down",
        ),
        (
            "speed_max = 700.0",
            "speed_max = 0.0",
            "rotors.dynamics.speed_max",
        ),
        (
            "torque_time_constant = 0.008",
            "torque_time_constant = inf",
            "servos.torque_time_constant",
        ),
    ] {
        match RobotModel::from_strs(&urdf, &data.replacen(from, to, 1)) {
            Err(ModelError::InvalidRobotData {
                problem: e @ RobotDataError::ActuatorDynamics { field: f, .. },
                ..
            }) => {
                assert_eq!(f, field);
                assert!(e.to_string().starts_with(field), "{e}");
            }
            other => panic!("{to}: {other:?}"),
        }
    }
    let e = RobotModel::from_strs(
        &urdf,
        &data.replacen("speed_max = 700.0", "speed_maxx = 700.0", 1),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("speed_maxx"), "an unknown key is refused: {e}");
}
