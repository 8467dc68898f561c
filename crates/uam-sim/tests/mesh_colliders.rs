//! Mesh collision geometry in the engine: a `<collision>` mesh becomes the convex hull of its
//! vertices, in its origin with its scale. A copy of the bundled robot whose hull box
//! (0.14 x 0.14 x 0.05 m) is replaced by a unit-cube mesh scaled to that size (STL, OBJ and
//! Collada alike) collides exactly as the box does: the same collider box, the same ray hits on
//! its faces, and the same velocities after a ball thrown at its top hits it. A flat mesh, which has no hull
//! with volume, is refused naming the link.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rapier3d_f64::parry::query::Ray;
use rapier3d_f64::prelude::*;
use uam_model::{RobotModel, Vector8, bundled_robot_path};
use uam_sim::config::{GripperConfig, PhysicsConfig};
use uam_sim::rapier_plant::{RapierPlant, RapierSetup};
use uam_sim::robot_world::{ENVIRONMENT_GROUP, OBJECT_GROUP, ROBOT_GROUP};
use uam_sim::{GripperCommand, robot_world::FingerMode};

/// The bundled hull's collision box.
const HULL_BOX: &str = r#"<collision name="hull">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.14 0.14 0.05"/></geometry>"#;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../uam-model/tests/fixtures/meshes")
        .join(name)
}

/// The bundled robot with its hull's collision box replaced by the mesh fixture `file` scaled
/// to the box's size (the bundled robot itself where `None`).
fn robot(file: Option<&str>) -> Arc<RobotModel> {
    let Some(file) = file else {
        return Arc::new(RobotModel::load(bundled_robot_path()).unwrap());
    };
    let dir = std::env::temp_dir().join(format!(
        "uam-sim-mesh-colliders-{}-{file}",
        std::process::id()
    ));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let urdf = std::fs::read_to_string(bundled_robot_path()).unwrap();
    assert!(urdf.contains(HULL_BOX), "the bundled hull's collision box");
    let mesh = HULL_BOX.replace(
        r#"<box size="0.14 0.14 0.05"/>"#,
        &format!(r#"<mesh filename="meshes/{file}" scale="0.14 0.14 0.05"/>"#),
    );
    std::fs::write(dir.join("robot.urdf"), urdf.replacen(HULL_BOX, &mesh, 1)).unwrap();
    std::fs::copy(
        bundled_robot_path().with_extension("toml"),
        dir.join("robot.toml"),
    )
    .unwrap();
    std::fs::copy(fixture(file), dir.join("meshes").join(file)).unwrap();
    Arc::new(RobotModel::load(dir.join("robot.urdf")).unwrap())
}

/// The robot at 1 m, level, arm down, without gravity.
fn plant(robot: &Arc<RobotModel>) -> Result<RapierPlant, uam_sim::SimError> {
    let mut q0 = Vector8::zeros();
    q0[2] = 1.0;
    RapierPlant::new(RapierSetup {
        robot,
        q0,
        physics: PhysicsConfig::default(),
        stands: &[],
        payload: None,
        gripper: GripperConfig::default(),
        gripper_command: GripperCommand::Close,
        fingers: FingerMode::Free,
        gravity: false,
    })
}

/// The root body's collider (the hull's compound).
fn root_collider(p: &RapierPlant) -> &Collider {
    let h = p.bodies().links[0]
        .collider
        .expect("the root has colliders");
    &p.world().colliders[h]
}

#[test]
fn a_box_mesh_collides_as_the_box_it_replaces() {
    let reference = plant(&robot(None)).unwrap();
    let want = root_collider(&reference);
    for file in ["cube.stl", "cube.obj", "cube.dae"] {
        let p = plant(&robot(Some(file))).unwrap();
        let got = root_collider(&p);
        // The hull is the compound's first part; its box and the whole collider's agree.
        let part_box = |c: &Collider| {
            let (pose, shape) = &c.shape().as_compound().unwrap().shapes()[0];
            shape.compute_aabb(&(*c.position() * *pose))
        };
        for (a, b) in [
            (part_box(got), part_box(want)),
            (got.compute_aabb(), want.compute_aabb()),
        ] {
            assert!(
                (a.mins - b.mins).length() < 1e-9 && (a.maxs - b.maxs).length() < 1e-9,
                "{file}: {a:?} vs {b:?}"
            );
        }
        // Rays down onto the top face and sideways onto a side face hit at the same distance.
        for k in 0..5 {
            let s = -0.06 + 0.03 * k as f64;
            for ray in [
                Ray::new(Vector::new(s, 0.5 * s, 1.5), Vector::new(0.0, 0.0, -1.0)),
                Ray::new(
                    Vector::new(-0.5, s, 1.0 + 0.3 * s),
                    Vector::new(1.0, 0.0, 0.0),
                ),
            ] {
                let hit = |c: &Collider| c.shape().cast_ray(c.position(), &ray, 10.0, true);
                let (a, b) = (hit(got), hit(want));
                assert!(
                    a.zip(b).is_some_and(|(a, b)| (a - b).abs() < 1e-9),
                    "{file}: ray {ray:?}: {a:?} vs {b:?}"
                );
            }
        }
    }
}

/// A 1 cm ball thrown down at 0.5 m/s onto the hull's top face, without gravity: the contact
/// (inelastic, Rapier's default restitution 0) stops it and pushes the robot down, and the box
/// hull and the mesh hull leave the ball and the robot with the same velocities.
#[test]
fn a_ball_thrown_at_a_mesh_hull_moves_as_off_the_box() {
    let bounce = |robot: &Arc<RobotModel>| {
        let mut p = plant(robot).unwrap();
        let w = p.world_mut();
        let ball = w.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.01, -0.005, 1.0 + 0.025 + 0.01 + 0.03))
                .linvel(Vector::new(0.0, 0.0, -0.5))
                .can_sleep(false),
        );
        w.insert_collider(
            ColliderBuilder::ball(0.01)
                .mass(0.05)
                .collision_groups(InteractionGroups::new(
                    OBJECT_GROUP,
                    ROBOT_GROUP | ENVIRONMENT_GROUP,
                    InteractionTestMode::And,
                )),
            Some(ball),
        );
        for _ in 0..150 {
            w.step();
        }
        let root = p.bodies().links[0].body;
        let w = p.world();
        (w.bodies[ball].linvel(), w.bodies[root].linvel())
    };
    let (ball_box, robot_box) = bounce(&robot(None));
    assert!(
        ball_box.z > -0.1 && robot_box.z < -1e-3,
        "the ball hit the box: ball {ball_box:?}, robot {robot_box:?}"
    );
    for file in ["cube.stl", "cube.obj", "cube.dae"] {
        let (ball, body) = bounce(&robot(Some(file)));
        assert!(
            (ball - ball_box).length() < 1e-6 && (body - robot_box).length() < 1e-6,
            "{file}: ball {ball:?} vs {ball_box:?}, robot {body:?} vs {robot_box:?}"
        );
    }
}

#[test]
fn a_flat_collision_mesh_is_refused_naming_the_link() {
    let e = plant(&robot(Some("flat.stl"))).err().expect("refused");
    let text = e.to_string();
    assert!(
        text.contains("link `base_link`")
            && text.contains("meshes/flat.stl")
            && text.contains("no convex hull with volume"),
        "{text}"
    );
}
