//! The Rapier world of any aerial robot (`uam_sim::aerial_world`) agrees with the generic
//! multibody model (`uam_sim::validation_any`): on the bundled robot loaded as an
//! `AerialRobot` (whose engine mass matrix is also the paper world's), and on the model
//! crate's fixtures (a prismatic and off-axis 5-joint arm with a continuous joint, a branched
//! tree, mimic joints) with six rotors, two of them tilted.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::Vector8;
use uam_model::multibody::BASE_BODY;
use uam_model::rng::Rng;
use uam_model::{BUNDLED_DATA, BUNDLED_URDF, Dynamics, RobotModel};
use uam_sim::aerial_world::{AerialWorld, AerialWorldOptions};
use uam_sim::config::{GripperConfig, PhysicsConfig};
use uam_sim::plant::GripperCommand;
use uam_sim::robot_world::{FingerMode, set_state};
use uam_sim::validation_any::{
    ACCELERATION_TOLERANCE, MASS_MATRIX_TOLERANCE, compare_flight_robot, validate_robot,
};
use uam_sim::{RapierPlant, RapierSetup};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../uam-model/tests/fixtures")
        .join(name)
}

fn fixture_robot(urdf: &str) -> AerialRobot {
    AerialRobot::load(&fixture(urdf), Some(&fixture("six_rotors.toml"))).unwrap()
}

fn bundled() -> AerialRobot {
    AerialRobot::from_strs(
        BUNDLED_URDF,
        Path::new("aerial_manipulator.urdf"),
        BUNDLED_DATA,
        Path::new("aerial_manipulator.toml"),
    )
    .unwrap()
}

fn assert_passes(robot: &AerialRobot, samples: usize) {
    let r = validate_robot(robot, samples, 7, &PhysicsConfig::default()).unwrap();
    eprintln!(
        "{}: M {:.3e}, accelerations {:.3e} (abs {:.3e}), {} engine DoFs",
        r.robot,
        r.mass_matrix_max_rel_error,
        r.acceleration_max_rel_error,
        r.acceleration_max_abs_error,
        r.engine_dofs
    );
    assert_eq!(r.samples, samples);
    assert!(
        r.mass_matrix_max_rel_error <= MASS_MATRIX_TOLERANCE,
        "{}: {r:?}",
        r.robot
    );
    assert!(
        r.acceleration_max_rel_error <= ACCELERATION_TOLERANCE,
        "{}: {r:?}",
        r.robot
    );
    assert!(r.passed());
    // The 1 s open-loop flight against the generic analytic plant: no joint taken past a
    // limit, and the two within a centimetre and 5 mrad (the largest measured: the prismatic
    // fixture's 8.2e-3 m and 2.2e-3 rad; the engine integrates to first order).
    assert_eq!(r.flight_limit, None, "{}: {r:?}", r.robot);
    assert!(
        r.trajectory.max_position_error_m < 1e-2,
        "{}: {r:?}",
        r.robot
    );
    assert!(
        r.trajectory.max_angle_error_rad < 5e-3,
        "{}: {r:?}",
        r.robot
    );
}

#[test]
fn the_bundled_robot_validates_through_the_generic_world() {
    assert_passes(&bundled(), 15);
}

/// The generic world of the bundled robot is the paper's world (fingers locked): the same
/// engine mass matrix at the same states, in the same engine coordinates, and, mapped, the
/// closed form's.
#[test]
fn the_bundled_robots_engine_mass_matrix_is_the_paper_worlds() {
    let robot = bundled();
    let paper = Arc::new(RobotModel::bundled().unwrap());
    let dynamics = Dynamics::new(&paper);
    let q0 = [0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 1.5, 0.0];
    let mut generic = AerialWorld::new(&robot, &q0, &AerialWorldOptions::default()).unwrap();
    let mut plant = RapierPlant::new(RapierSetup {
        robot: &paper,
        q0: Vector8::from_column_slice(&q0),
        physics: PhysicsConfig::default(),
        stands: &[],
        payload: None,
        gripper: GripperConfig::default(),
        gripper_command: GripperCommand::Close,
        fingers: FingerMode::Locked,
        gravity: true,
    })
    .unwrap();
    let mut rng = Rng::new(3);
    for _ in 0..10 {
        let q: Vec<f64> = [
            (-1.0, 1.0),
            (-1.0, 1.0),
            (8.0, 12.0),
            (-3.0, 3.0),
            (-0.8, 0.8),
            (-0.8, 0.8),
            (0.2, 2.9),
            (-1.3, 1.3),
        ]
        .iter()
        .map(|&(a, b)| rng.uniform_in(a, b))
        .collect();
        let qd: Vec<f64> = (0..8).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
        generic.set_state(&q, &qd);
        {
            let (world, model, bodies) = plant.parts_mut();
            let (q8, qd8) = (
                Vector8::from_column_slice(&q),
                Vector8::from_column_slice(&qd),
            );
            set_state(world, model, bodies, &q8, &qd8, 0.0);
        }
        plant.refresh();
        let (m_generic, m_paper) = (generic.mass_matrix(), plant.engine_mass_matrix());
        assert_eq!(m_generic.shape(), (8, 8));
        let rel = (&m_generic - &m_paper).amax() / m_paper.amax();
        assert!(rel < 1e-9, "engine M differs by {rel:e} at {q:?}");
        let t = generic.velocity_map(&q);
        let m_model = t.transpose() * &m_generic * &t;
        let closed = dynamics.mass_matrix(&Vector8::from_column_slice(&q));
        let rel = (0..8)
            .flat_map(|i| (0..8).map(move |j| (i, j)))
            .map(|(i, j)| (m_model[(i, j)] - closed[(i, j)]).abs())
            .fold(0.0, f64::max)
            / closed.amax();
        assert!(
            rel < 1e-9,
            "mapped M differs from the closed form by {rel:e}"
        );
    }
}

#[test]
fn a_prismatic_off_axis_arm_with_a_continuous_joint_validates() {
    assert_passes(&fixture_robot("arm5_prismatic.urdf"), 15);
}

#[test]
fn a_branched_tree_validates() {
    assert_passes(&fixture_robot("branched.urdf"), 15);
}

/// Mimic joints are engine DoFs of their own, coupled to their coordinate's joint: the engine
/// has more velocities than the model, and still agrees with it on the coupling's manifold.
#[test]
fn mimic_joints_validate_through_their_coupling() {
    let robot = fixture_robot("mimic.urdf");
    let world =
        AerialWorld::new(&robot, &vec![0.0; robot.model.nv()], &Default::default()).unwrap();
    assert_eq!(robot.model.nv(), 8, "shoulder and finger_a are coordinates");
    assert_eq!(
        world.engine_dofs(),
        10,
        "elbow and finger_b move in the engine too"
    );
    assert_passes(&robot, 15);
}

/// A state set in the model's coordinates reads back as itself (the root's CoM velocity and
/// the Euler rates mapped both ways, every joint in the model's order, a mimic joint at its
/// relation), and the engine's bodies carry the model's masses and centres of mass.
#[test]
fn states_round_trip_and_bodies_carry_the_models_mass_properties() {
    for urdf in ["arm5_prismatic.urdf", "branched.urdf", "mimic.urdf"] {
        let robot = fixture_robot(urdf);
        let nv = robot.model.nv();
        let mut world = AerialWorld::new(&robot, &vec![0.0; nv], &Default::default()).unwrap();
        let mut rng = Rng::new(11);
        for _ in 0..5 {
            let mut q: Vec<f64> = (0..nv).map(|_| rng.uniform_in(-0.7, 0.7)).collect();
            q[2] += 5.0;
            let qd: Vec<f64> = (0..nv).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
            world.set_state(&q, &qd);
            let (q2, qd2) = world.state();
            for i in 0..nv {
                assert!(
                    (q[i] - q2[i]).abs() < 1e-12,
                    "{urdf}: q[{i}] {} vs {}",
                    q[i],
                    q2[i]
                );
                assert!(
                    (qd[i] - qd2[i]).abs() < 1e-12,
                    "{urdf}: qd[{i}] {} vs {}",
                    qd[i],
                    qd2[i]
                );
            }
        }
        let bodies = robot.model.bodies();
        for l in world.links() {
            let rb = &world.world().bodies[l.body];
            let b = &bodies[l.model_body];
            assert!((rb.mass() - b.inertia.mass).abs() < 1e-12, "{urdf}");
            let com = rb.position().inverse() * rb.center_of_mass();
            let com = Vector3::new(com.x, com.y, com.z);
            assert!(
                (com - b.inertia.com).norm() < 1e-12,
                "{urdf}: {com} {}",
                b.inertia.com
            );
        }
        assert_eq!(world.links()[0].model_body, BASE_BODY);
    }
}

/// A robot with no moving joint (a bare multirotor, as PX4's iris once its propeller joints are
/// frozen) is a multibody root of its own in the engine, six DoFs, and validates.
#[test]
fn a_robot_without_joints_validates() {
    let urdf = r#"<robot name="bare"><link name="base"><inertial>
        <origin xyz="0.01 -0.02 0.03" rpy="0.1 0.2 0.3"/><mass value="1.2"/>
        <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.025" iyz="0" izz="0.04"/>
        </inertial></link></robot>"#;
    let data = std::fs::read_to_string(fixture("six_rotors.toml")).unwrap();
    let robot = AerialRobot::from_strs(urdf, Path::new("bare.urdf"), &data, Path::new("bare.toml"))
        .unwrap();
    let world = AerialWorld::new(&robot, &[0.0; 6], &Default::default()).unwrap();
    assert_eq!((robot.model.nv(), world.engine_dofs()), (6, 6));
    assert_passes(&robot, 10);
}

/// With colliders, each body carries its primitives on one compound collider holding the
/// body's mass properties (the mass matrix is the collider-free world's); a mesh collision
/// whose triangles were not read (a robot built from texts) is refused naming its link, and
/// builds without colliders (the validation world); read from its file, it is a hull collider
/// of the mesh's size.
#[test]
fn colliders_carry_the_mass_and_a_mesh_builds_only_without_them() {
    let robot = bundled();
    let q = [0.3, -0.2, 9.0, 0.4, 0.2, -0.1, 1.1, 0.4];
    let qd = [0.1, 0.2, -0.3, 0.4, -0.5, 0.6, -0.7, 0.8];
    let with = AerialWorldOptions {
        colliders: true,
        ..Default::default()
    };
    let mut solid = AerialWorld::new(&robot, &q, &with).unwrap();
    let mut bare = AerialWorld::new(&robot, &q, &AerialWorldOptions::default()).unwrap();
    assert!(solid.links().iter().all(|l| l.collider.is_some()));
    assert!(bare.links().iter().all(|l| l.collider.is_none()));
    solid.set_state(&q, &qd);
    bare.set_state(&q, &qd);
    let (a, b) = (solid.mass_matrix(), bare.mass_matrix());
    assert!((&a - &b).amax() <= 1e-12 * b.amax(), "{a} {b}");

    let urdf = r#"<robot name="meshy"><link name="base"><inertial>
        <origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.2"/>
        <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.04"/></inertial>
        <collision><geometry><mesh filename="body.stl"/></geometry></collision></link></robot>"#;
    let data = std::fs::read_to_string(fixture("six_rotors.toml")).unwrap();
    let robot = AerialRobot::from_strs(
        urdf,
        Path::new("meshy.urdf"),
        &data,
        Path::new("meshy.toml"),
    )
    .unwrap();
    let e = AerialWorld::new(&robot, &[0.0; 6], &with)
        .unwrap_err()
        .to_string();
    assert!(e.contains("link `base`") && e.contains("body.stl"), "{e}");
    assert!(AerialWorld::new(&robot, &[0.0; 6], &AerialWorldOptions::default()).is_ok());

    // The same robot from its files: the unit cube mesh, scaled to 0.2 x 0.3 x 0.1 m, is a
    // hull collider with the box's bounds.
    let dir = std::env::temp_dir().join(format!("uam_aerial_mesh_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(fixture("meshes/cube.stl"), dir.join("body.stl")).unwrap();
    let scaled = urdf.replace(
        r#"<mesh filename="body.stl"/>"#,
        r#"<mesh filename="body.stl" scale="0.2 0.3 0.1"/>"#,
    );
    std::fs::write(dir.join("meshy.urdf"), scaled).unwrap();
    std::fs::write(dir.join("meshy.toml"), &data).unwrap();
    let robot = AerialRobot::load(&dir.join("meshy.urdf"), None).unwrap();
    let world = AerialWorld::new(&robot, &[0.0; 6], &with).unwrap();
    let collider = world.links()[0].collider.expect("a hull collider");
    let aabb = world.world().colliders[collider].compute_aabb();
    let extent = [
        aabb.maxs.x - aabb.mins.x,
        aabb.maxs.y - aabb.mins.y,
        aabb.maxs.z - aabb.mins.z,
    ];
    std::fs::remove_dir_all(&dir).unwrap();
    for (e, want) in extent.iter().zip([0.2, 0.3, 0.1]) {
        assert!((e - want).abs() < 1e-9, "{extent:?}");
    }
}

fn hexarm(data: &str) -> AerialRobot {
    let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot");
    AerialRobot::load(&robot.join("hexarm.urdf"), Some(&robot.join(data))).unwrap()
}

/// The project's hexacopter, plain and tilted (rotor inertia 2.5e-5 kg m^2, so the rotors'
/// gyroscopic torque is in both the engine's inputs and the model's forces): the engine's
/// accelerations are the model's, and the 1 s open-loop flight of the engine's world stays
/// close to the generic analytic plant's (measured at the 1 ms step: 2.4e-5 m and 7.7e-5 rad
/// after 35 mm of flight), its angle error shrinking with the engine's step as a first-order
/// integrator's does, so the difference is the engine's integration, not a force left out.
#[test]
fn the_hexarm_validates_and_flies_as_the_generic_plant() {
    for data in ["hexarm.toml", "hexarm_tilted.toml"] {
        let robot = hexarm(data);
        assert!(robot.rotor_inertia > 0.0);
        assert_passes(&robot, 15);
        let (coarse, limit) = compare_flight_robot(&robot, &PhysicsConfig::default(), 1.0).unwrap();
        assert_eq!(limit, None, "every joint stays within its limits");
        let (fine, _) = compare_flight_robot(
            &robot,
            &PhysicsConfig {
                dt: 2.5e-4,
                ..PhysicsConfig::default()
            },
            1.0,
        )
        .unwrap();
        eprintln!("{data}: 1 ms {coarse:?}; 0.25 ms {fine:?}");
        assert!(coarse.distance_travelled_m > 0.02, "{coarse:?}");
        assert!(coarse.max_position_error_m < 1e-4, "{coarse:?}");
        assert!(coarse.max_angle_error_rad < 2e-4, "{coarse:?}");
        assert!(
            fine.max_angle_error_rad < 0.5 * coarse.max_angle_error_rad,
            "{coarse:?} {fine:?}"
        );
    }
}

/// The rotors' gyroscopic torque, applied by the engine from its own root velocity and by the
/// model through the Euler rates, agrees when it dominates: with the rotor inertia 100 times
/// the hexarm's (torques of the order of 1 N m at the random states' 1 rad/s) the check still
/// holds to its tolerance. (With the engine's torque taken from a stale body velocity, this
/// check failed at a relative error of 1.8e-2 on the hexarm's own inertia.)
#[test]
fn the_gyroscopic_torque_agrees_where_it_dominates() {
    let mut robot = hexarm("hexarm.toml");
    robot.rotor_inertia *= 100.0;
    assert_passes(&robot, 15);
}
