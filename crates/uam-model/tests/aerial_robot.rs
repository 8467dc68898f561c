//! The generic loader of any aerial robot (`uam_model::aerial_robot`): on the bundled robot it
//! gives the paper's coordinates, masses, wrench matrix and the exact inverse's hover thrusts;
//! rotors given by URDF link equal the same rotors given by position and axis, their
//! propeller joints frozen and their masses kept; a rotor under an arm joint is refused.

use std::path::Path;

use nalgebra::{Vector3, Vector4};
use uam_model::aerial_robot::{AerialRobot, AerialRobotError};
use uam_model::multibody::{self, Model};
use uam_model::rotor_set::RotorSetError;
use uam_model::{BUNDLED_DATA, BUNDLED_URDF, RobotModel};

fn load(urdf: &str, data: &str) -> Result<AerialRobot, AerialRobotError> {
    AerialRobot::from_strs(urdf, Path::new("r.urdf"), data, Path::new("r.toml"))
}

#[test]
fn the_bundled_robot_gives_the_paper_models_numbers() {
    let r = load(BUNDLED_URDF, BUNDLED_DATA).unwrap();
    let paper = RobotModel::bundled().unwrap();
    // The fingers (the gripper's joints) are frozen: the closed form's eight coordinates.
    assert_eq!(
        r.model.coordinates().names(),
        ["x", "y", "z", "psi", "theta", "phi", "joint_1", "joint_2"]
    );
    // docs/robot.md: 1 kg body, 30 + 55 + 92 g of arm, two 10 g fingers.
    assert!((r.total_mass() - 1.197).abs() < 1e-12);
    let sum: f64 = r.links.iter().map(|l| l.mass).sum();
    assert!((sum - r.total_mass()).abs() < 1e-12);
    assert_eq!(r.links.len(), paper.links.len());
    // Rows force z and torques: today's 4x4 wrench matrix; no lateral force.
    let e = r.rotors.effectiveness();
    let w = paper.rotors.wrench_matrix();
    for j in 0..4 {
        assert_eq!((e[(0, j)], e[(1, j)]), (0.0, 0.0));
        for k in 0..4 {
            assert!((e[(2 + k, j)] - w[(k, j)]).abs() < 1e-15);
        }
    }
    // Hover at rest: the exact inverse of [W, W y_c, -W x_c, 0] with the centre of mass at q = 0.
    let mb = Model::from_robot(&paper, &Model::paper_options(&paper)).unwrap();
    let com = multibody::center_of_mass(&mb, &mut mb.data(), &[0.0; 8]);
    let weight = 1.197 * 9.81;
    let f = paper.rotors.allocation_matrix()
        * Vector4::new(weight, weight * com.y, -weight * com.x, 0.0);
    for j in 0..4 {
        assert!(
            (r.hover.thrusts[j] - f[j]).abs() < 1e-9,
            "{:?} {f}",
            r.hover.thrusts
        );
    }
    assert!(r.hover.residual.norm() < 1e-9 * weight);
}

/// A quadrotor whose four propellers are links on continuous joints (as PX4's iris), with a
/// one-joint arm: the hubs of rotors 2 and 4 (on -y and +y) tilted 20 deg about x, outwards,
/// by their joints' `rpy`.
fn propeller_quad(rotor_2_parent: &str) -> String {
    let prop = |name: &str, parent: &str, xyz: &str, rpy: &str| {
        format!(
            r#"<link name="{name}"><inertial><mass value="0.025"/><origin xyz="0 0 0"/>
<inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="2e-5"/></inertial></link>
<joint name="{name}_joint" type="continuous"><parent link="{parent}"/><child link="{name}"/>
<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="0 0 1"/></joint>"#
        )
    };
    format!(
        r#"<robot name="quad"><link name="base_link"><inertial><mass value="1.5"/>
<origin xyz="0 0 0"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.05"/>
</inertial></link>
<link name="arm"><inertial><mass value="0.1"/><origin xyz="0 0 -0.05"/>
<inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-5"/></inertial></link>
<joint name="arm_joint" type="revolute"><parent link="base_link"/><child link="arm"/>
<origin xyz="0 0 -0.02"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
{}{}{}{}</robot>"#,
        prop("prop_1", "base_link", "0.2 0 0.03", "0 0 0"),
        prop(
            "prop_2",
            rotor_2_parent,
            "0 -0.2 0.03",
            "0.3490658503988659 0 0"
        ),
        prop("prop_3", "base_link", "-0.2 0 0.03", "0 0 0"),
        prop(
            "prop_4",
            "base_link",
            "0 0.2 0.03",
            "-0.3490658503988659 0 0"
        ),
    )
}

fn quad_data(rotors: &[&str]) -> String {
    let mut s = String::from(
        "gravity = 9.81\n[rotors]\ninertia = 0.0\nthrust_min = 0.0\nthrust_max = 8.0\n",
    );
    for (j, pose) in rotors.iter().enumerate() {
        let spin = if j % 2 == 0 { 1 } else { -1 };
        s += &format!(
            "[[rotors.rotor]]\nname = \"rotor_{}\"\n{pose}\nk_f = 1e-5\nk_m = 2e-7\nspin = {spin}\n",
            j + 1
        );
    }
    s
}

#[test]
fn rotors_by_link_equal_rotors_by_position_and_axis() {
    let urdf = propeller_quad("base_link");
    let by_link = load(
        &urdf,
        &quad_data(&[
            "link = \"prop_1\"",
            "link = \"prop_2\"",
            "link = \"prop_3\"",
            "link = \"prop_4\"",
        ]),
    )
    .unwrap();
    let (s, c) = 20f64.to_radians().sin_cos();
    // Rx(20 deg) e_z = (0, -sin, cos); Rx(-20 deg) e_z = (0, sin, cos).
    let axis_2 = format!("position = [0.0, -0.2, 0.03]\naxis = [0.0, {}, {c}]", -s);
    let axis_4 = format!("position = [0.0, 0.2, 0.03]\naxis = [0.0, {s}, {c}]");
    let by_pose = load(
        &urdf,
        &quad_data(&[
            "position = [0.2, 0.0, 0.03]",
            &axis_2,
            "position = [-0.2, 0.0, 0.03]",
            &axis_4,
        ]),
    )
    .unwrap();
    let (a, b) = (
        by_link.rotors.effectiveness(),
        by_pose.rotors.effectiveness(),
    );
    assert!((a - b).amax() < 1e-15, "{a}{b}");
    let r2 = &by_link.rotors.rotors()[1];
    assert!((r2.axis - Vector3::new(0.0, -s, c)).norm() < 1e-15);
    // The propeller joints are no coordinates; the arm's is. Every link's mass is counted.
    assert_eq!(
        by_link.model.coordinates().names(),
        ["x", "y", "z", "psi", "theta", "phi", "arm_joint"]
    );
    assert!((by_link.total_mass() - (1.5 + 0.1 + 4.0 * 0.025)).abs() < 1e-12);
    // Given by position, the propeller joints stay coordinates (nothing names their links).
    assert_eq!(by_pose.model.nv(), 11);
    // The hover holds the weight.
    let f: f64 = by_link.hover.thrusts.iter().sum();
    assert!(f > 1.7 * 9.81 - 1e-9);
    assert!(by_link.hover.residual.norm() < 1e-9 * 1.7 * 9.81);
}

#[test]
fn a_rotor_under_an_arm_joint_is_refused() {
    let urdf = propeller_quad("arm");
    let e = load(
        &urdf,
        &quad_data(&[
            "link = \"prop_1\"",
            "link = \"prop_2\"",
            "link = \"prop_3\"",
            "link = \"prop_4\"",
        ]),
    )
    .unwrap_err();
    assert!(
        matches!(&e, AerialRobotError::RotorOnMovingLink { rotor, joint, .. } if rotor == "rotor_2" && joint == "arm_joint"),
        "{e:?}"
    );
    // A missing link, named with its rotor.
    let e = load(
        &urdf,
        &quad_data(&[
            "link = \"prop_1\"",
            "link = \"nope\"",
            "link = \"prop_3\"",
            "link = \"prop_4\"",
        ]),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("rotor `rotor_2`: link `nope` is not in the URDF"),
        "{e}"
    );
}

#[test]
fn a_robot_too_heavy_for_its_rotors_is_refused() {
    let urdf =
        propeller_quad("base_link").replace("<mass value=\"1.5\"/>", "<mass value=\"3.5\"/>");
    let e = load(
        &urdf,
        &quad_data(&[
            "link = \"prop_1\"",
            "link = \"prop_2\"",
            "link = \"prop_3\"",
            "link = \"prop_4\"",
        ]),
    )
    .unwrap_err();
    // 3.7 kg: 36.3 N > 2 x 8 N + 2 x 8 cos 20 deg N.
    let AerialRobotError::Rotors {
        problem: RotorSetError::WeightOutOfReach { weight, max, .. },
        ..
    } = e
    else {
        panic!("{e:?}");
    };
    assert!((weight - 3.7 * 9.81).abs() < 1e-9);
    assert!((max - 16.0 * (1.0 + 20f64.to_radians().cos())).abs() < 1e-12);
}

/// PX4's iris gives its propellers revolute joints with `effort = 0` and `velocity = 0`: the
/// generic loader does not read the limits of a joint under a rotor link (it freezes it), but
/// the multibody loader alone refuses them, as any moving joint's.
#[test]
fn a_propeller_joints_limits_are_not_read() {
    let urdf = propeller_quad("base_link").replacen(
        r#"type="continuous"><parent link="base_link"/><child link="prop_1"/>"#,
        r#"type="revolute"><parent link="base_link"/><child link="prop_1"/>"#,
        1,
    );
    let urdf = urdf.replacen(
        r#"<axis xyz="0 0 1"/></joint>"#,
        r#"<axis xyz="0 0 1"/><limit effort="0" lower="-1e16" upper="1e16" velocity="0"/></joint>"#,
        1,
    );
    assert!(urdf.contains(r#"type="revolute"><parent link="base_link"/><child link="prop_1"/>"#));
    let e = Model::from_urdf_str(&urdf, &Default::default()).unwrap_err();
    assert!(
        e.to_string()
            .contains("joint `prop_1_joint` has invalid limits"),
        "{e}"
    );
    let r = load(
        &urdf,
        &quad_data(&[
            "link = \"prop_1\"",
            "link = \"prop_2\"",
            "link = \"prop_3\"",
            "link = \"prop_4\"",
        ]),
    )
    .unwrap();
    assert_eq!(r.model.nv(), 7);
}

// ---- Issue 30 (hexarm): the project's hexacopter with a 3-joint arm, plain and tilted ----

fn hexarm(data: &str) -> AerialRobot {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot");
    AerialRobot::load(&dir.join("hexarm.urdf"), Some(&dir.join(data))).unwrap()
}

/// robot/hexarm.urdf's masses (its comments' sources): Borinot's 2.647 kg base, a 50 g mount,
/// Borinot's arm links (148.54 g, 115 g), an 80 g slider and two 10 g fingers; on +z rotors
/// (`hexarm.toml`) the matrix has rank 4 and every rotor hovers at W / 6 (the six-fold
/// symmetric layout, the centre of mass on the z axis at rest); tilted alternately by 20 deg
/// (`hexarm_tilted.toml`) it has rank 6, fully actuated, each rotor at W / (6 cos 20).
#[test]
fn the_hexarm_hovers_on_six_rotors_and_its_tilted_variant_is_fully_actuated() {
    let mass = 2.647 + 0.05 + 0.14853845 + 0.115 + 0.08 + 2.0 * 0.010;
    let weight = mass * 9.81;
    for (data, rank, full, per_rotor) in [
        ("hexarm.toml", 4, false, weight / 6.0),
        (
            "hexarm_tilted.toml",
            6,
            true,
            weight / (6.0 * 20f64.to_radians().cos()),
        ),
    ] {
        let r = hexarm(data);
        assert_eq!(
            r.model.coordinates().names(),
            [
                "x",
                "y",
                "z",
                "psi",
                "theta",
                "phi",
                "shoulder",
                "elbow",
                "extension"
            ],
            "{data}"
        );
        // Lengths: the base's position and the prismatic `extension`; the rest are angles.
        let linear: Vec<bool> = (0..9).map(|i| r.model.is_linear(i)).collect();
        assert_eq!(
            linear,
            [true, true, true, false, false, false, false, false, true],
            "{data}"
        );
        assert!((r.total_mass() - mass).abs() < 1e-12, "{data}");
        assert_eq!(r.rotors.len(), 6);
        assert_eq!(r.rotors.rank(), rank, "{data}");
        assert_eq!(r.rotors.fully_actuated(), full, "{data}");
        // The hubs are written to 7 digits (0.1602147 for 0.185 sin 60): equal within 1e-6.
        for f in &r.hover.thrusts {
            assert!(
                (f - per_rotor).abs() < 1e-6 * per_rotor && (0.0..=10.0).contains(f),
                "{data}: {:?}, want {per_rotor}",
                r.hover.thrusts
            );
        }
        assert!(r.hover.residual.norm() < 1e-9 * weight, "{data}");
    }
}
