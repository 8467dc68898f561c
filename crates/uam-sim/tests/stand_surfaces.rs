//! The stands as the engine builds them (`uam_sim::environment`): each stand's friction is the
//! coefficient of every contact with it, whatever the other collider's; a panel's contact face
//! has the configured normal; the drawn box (`environment::layout`) is the collider's box; the
//! contact keys set how far a resting body sinks into a surface.

use std::sync::Arc;

use nalgebra::Vector3;
use rapier3d_f64::prelude::*;
use uam_model::{RobotModel, Vector8, bundled_robot_path};
use uam_sim::config::{GripperConfig, PhysicsConfig, StandConfig};
use uam_sim::environment::layout;
use uam_sim::rapier_plant::{RapierPlant, RapierSetup};
use uam_sim::robot_world::{ENVIRONMENT_GROUP, OBJECT_GROUP, ROBOT_GROUP};
use uam_sim::{GripperCommand, robot_world::FingerMode};

/// Half the side of the test body (m; a ball's radius), half its height (a flat slab, which
/// slides without tipping over at a friction below `HALF / HALF_HEIGHT`) and its mass (kg).
const HALF: f64 = 0.02;
const HALF_HEIGHT: f64 = 0.005;
const MASS: f64 = 0.15;

fn stand(top: [f64; 3], width: [f64; 2]) -> StandConfig {
    StandConfig {
        name: "s".into(),
        top,
        width,
        friction: None,
        normal: None,
        depth: None,
    }
}

/// The scene's world (the plant's integration parameters, its ground and stands) with the
/// robot parked far away from them.
fn world(physics: PhysicsConfig, stands: &[StandConfig], gravity: bool) -> RapierPlant {
    let robot = Arc::new(RobotModel::load(bundled_robot_path()).unwrap());
    let mut q0 = Vector8::zeros();
    q0[0] = 20.0;
    q0[2] = 5.0;
    q0[6] = std::f64::consts::FRAC_PI_2;
    RapierPlant::new(RapierSetup {
        robot: &robot,
        q0,
        physics,
        stands,
        payload: None,
        gripper: GripperConfig::default(),
        gripper_command: GripperCommand::Close,
        fingers: FingerMode::Free,
        gravity,
    })
    .unwrap()
}

/// A free body in `world`, a slab (or a ball of radius `HALF`) with `friction` and the
/// default combine rule, as every robot collider and the payload have.
fn add_body(
    world: &mut PhysicsWorld,
    centre: Vector3<f64>,
    ball: bool,
    friction: f64,
) -> (RigidBodyHandle, ColliderHandle) {
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(centre.x, centre.y, centre.z))
            .can_sleep(false),
    );
    let shape = if ball {
        ColliderBuilder::ball(HALF)
    } else {
        ColliderBuilder::cuboid(HALF, HALF, HALF_HEIGHT)
    };
    let collider = world.insert_collider(
        shape
            .mass(MASS)
            .friction(friction)
            .collision_groups(InteractionGroups::new(
                OBJECT_GROUP,
                ROBOT_GROUP | ENVIRONMENT_GROUP,
                InteractionTestMode::And,
            )),
        Some(body),
    );
    (body, collider)
}

/// The stand collider (a cuboid on a fixed body, not the 100 m ground slab) whose box centre is
/// nearest `p`.
fn stand_collider(world: &PhysicsWorld, p: Vector3<f64>) -> ColliderHandle {
    world
        .colliders
        .iter()
        .filter(|(_, c)| {
            c.shape()
                .as_cuboid()
                .is_some_and(|b| b.half_extents.x < 10.0)
        })
        .filter(|(_, c)| c.parent().is_some_and(|b| world.bodies[b].is_fixed()))
        .min_by(|a, b| {
            let d = |c: &Collider| {
                let t = c.position().translation;
                (Vector3::new(t.x, t.y, t.z) - p).norm()
            };
            d(a.1).total_cmp(&d(b.1))
        })
        .map(|(h, _)| h)
        .expect("a stand collider")
}

#[test]
fn a_slab_sliding_on_a_stand_decelerates_at_the_stands_friction_times_g() {
    // The slab has physics.friction (0.8); the stands are slipperier and stickier than it.
    let physics = PhysicsConfig {
        friction: 0.8,
        ..PhysicsConfig::default()
    };
    for mu in [0.3, 1.2, 0.8] {
        let mut s = stand([0.0, 0.0, 0.5], [2.0, 2.0]);
        s.friction = Some(mu);
        let mut plant = world(physics.clone(), &[s], true);
        let w = plant.world_mut();
        let g = -w.gravity.z;
        let (body, cube) = add_body(w, Vector3::new(-0.8, 0.0, 0.5 + HALF_HEIGHT), false, 0.8);
        let surface = stand_collider(w, Vector3::new(0.0, 0.0, 0.25));
        for _ in 0..50 {
            w.step();
        }
        w.bodies[body].set_linvel(Vector::new(1.5, 0.0, 0.0), true);
        for _ in 0..10 {
            w.step();
        }
        let v0 = w.bodies[body].linvel().x;
        let steps = 50;
        for _ in 0..steps {
            w.step();
        }
        let v1 = w.bodies[body].linvel().x;
        let deceleration = (v0 - v1) / (steps as f64 * physics.dt);
        // Rapier's own combined coefficient of the pair, and the sliding law it gives.
        let pair = w
            .narrow_phase
            .contact_pair(cube, surface)
            .expect("in contact");
        let combined = pair.manifolds()[0].data.friction;
        assert_eq!(
            combined, mu,
            "stand friction {mu}: the pair combined to {combined}"
        );
        assert_eq!(pair.manifolds()[0].data.restitution, 0.0);
        assert!(v1 > 0.1, "mu = {mu}: still sliding at the end ({v1} m/s)");
        let tilt = w.bodies[body].rotation().to_scaled_axis().length();
        assert!(tilt < 1e-3, "mu = {mu}: the slab tipped by {tilt} rad");
        let ratio = deceleration / g;
        println!("stand friction {mu}: deceleration / g = {ratio:.4}");
        assert!(
            (ratio - mu).abs() < 0.02 * mu,
            "stand friction {mu}: the slab decelerates at {ratio:.4} g"
        );
    }
}

#[test]
fn a_ball_touching_a_panel_sees_the_configured_normal() {
    // A wall facing -x, a tilted plate, a ceiling-like panel facing down and sideways.
    let normals = [[-1.0, 0.0, 0.0], [0.0, -0.5, 1.0], [0.3, 0.4, -0.9]];
    for normal in normals {
        let mut s = stand([0.4, 0.2, 1.0], [0.5, 0.3]);
        s.normal = Some(normal);
        s.depth = Some(0.05);
        let n = s.unit_normal();
        let mut plant = world(PhysicsConfig::default(), std::slice::from_ref(&s), false);
        let w = plant.world_mut();
        // 5 cm off the face's centre, thrown at it.
        let (body, ball) = add_body(w, Vector3::from(s.top) + n * 0.05, true, 0.8);
        w.bodies[body].set_linvel(Vector::new(-n.x, -n.y, -n.z) * 0.5, true);
        let surface = stand_collider(w, Vector3::from(s.top) - n * 0.025);
        let mut touched = None;
        for _ in 0..300 {
            w.step();
            if let Some(pair) = w.narrow_phase.contact_pair(ball, surface)
                && pair.total_impulse_magnitude() > 0.0
            {
                let m = &pair.manifolds()[0].data;
                // The manifold normal points from the pair's first collider to its second.
                let seen = Vector3::new(m.normal.x, m.normal.y, m.normal.z);
                touched = Some(if pair.collider1 == surface {
                    seen
                } else {
                    -seen
                });
                break;
            }
        }
        let seen = touched.unwrap_or_else(|| panic!("normal {normal:?}: the ball never touched"));
        assert!(
            (seen - n).norm() < 1e-9,
            "normal {normal:?}: the contact's outward normal is {seen:?}, not {n:?}"
        );
    }
}

#[test]
fn the_drawn_box_of_each_stand_is_its_collider() {
    let mut wall = stand([0.5, 0.0, 0.8], [0.4, 0.6]);
    wall.normal = Some([-1.0, 0.0, 0.0]);
    wall.depth = Some(0.04);
    let mut tilted = stand([-0.3, 0.6, 0.4], [0.2, 0.3]);
    tilted.normal = Some([0.2, -0.7, 0.6]);
    tilted.depth = Some(0.02);
    let stands = [stand([0.0, 0.0, 0.5], [0.03, 0.05]), wall, tilted];
    let drawn = layout(&stands, None).stands;
    let plant = world(PhysicsConfig::default(), &stands, false);
    let w = plant.world();
    for (s, item) in stands.iter().zip(&drawn) {
        let c = &w.colliders[stand_collider(w, item.pose.p)];
        let h = c.shape().as_cuboid().unwrap().half_extents;
        let pose = c.position();
        for (k, corner) in item.corners().iter().enumerate() {
            let sign = |b: usize| if k & (1 << b) != 0 { 1.0 } else { -1.0 };
            let p = pose.transform_point(Vector::new(sign(0) * h.x, sign(1) * h.y, sign(2) * h.z));
            let p = Vector3::new(p.x, p.y, p.z);
            assert!(
                (p - corner).norm() < 1e-12,
                "{}: corner {k} drawn at {corner:?}, the collider's at {p:?}",
                s.name
            );
        }
        // The contact face: centred at `top`, facing the normal, `width` wide.
        let face = item.pose.apply(&Vector3::new(0.0, 0.0, item.size[2] / 2.0));
        assert!((face - Vector3::from(s.top)).norm() < 1e-12);
        assert!((item.pose.r.column(2) - s.unit_normal()).norm() < 1e-12);
        assert_eq!([item.size[0], item.size[1]], s.width);
    }
    // A pillar is the box from the ground to its top, unturned.
    assert_eq!(drawn[0].pose.r, nalgebra::Matrix3::identity());
    assert_eq!(drawn[0].size, [0.03, 0.05, 0.5]);
    // A wall's in-plane axes: width[0] horizontal (along -y for a wall facing -x), width[1]
    // up the face.
    assert!((drawn[1].pose.r.column(0) - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
    assert!((drawn[1].pose.r.column(1) - Vector3::z()).norm() < 1e-15);
}

/// A ball on a stand (one contact, so the contact's projected mass is the ball's), started
/// `sunk` (m) into it at rest: its penetration below the stand's top (m) after each of 2000
/// steps.
fn penetration(physics: PhysicsConfig, sunk: f64) -> Vec<f64> {
    let s = stand([0.0, 0.0, 0.5], [0.3, 0.3]);
    let mut plant = world(physics, &[s], true);
    let w = plant.world_mut();
    let rest = 0.5 + HALF;
    let (body, _) = add_body(w, Vector3::new(0.0, 0.0, rest - sunk), true, 0.8);
    (0..2000)
        .map(|_| {
            w.step();
            rest - w.bodies[body].translation().z
        })
        .collect()
}

#[test]
fn a_contact_is_a_spring_of_the_contact_frequency_damped_by_its_ratio() {
    let g = 9.81;
    let run = |f: f64, zeta: f64, sunk: f64| {
        penetration(
            PhysicsConfig {
                contact_frequency: f,
                contact_damping_ratio: zeta,
                ..PhysicsConfig::default()
            },
            sunk,
        )
    };
    // At rest the weight compresses the contact like a spring of natural frequency 2 f (a
    // stand is fixed: its contacts run at twice the frequency): x = g / (2 pi 2 f)^2, the
    // damping ratio aside.
    for (f, zeta) in [(240.0, 10.0), (30.0, 10.0), (240.0, 50.0)] {
        let x = *run(f, zeta, 0.0).last().unwrap();
        let omega = 2.0 * std::f64::consts::PI * 2.0 * f;
        let expected = g / (omega * omega);
        println!(
            "{f} Hz, zeta {zeta}: resting penetration {x:.4e} m (g / omega^2 = {expected:.4e} m)"
        );
        assert!(
            (x / expected - 1.0).abs() < 0.01,
            "{f} Hz, zeta {zeta}: {x} m"
        );
    }
    // Pushed 1 mm in, the overdamped spring creeps out with the time constant 2 zeta / omega:
    // five times the damping ratio, about five times as long to get back within 0.1 mm.
    let recovery = |zeta: f64| {
        let depth = run(240.0, zeta, 1e-3);
        depth.iter().position(|&x| x < 1e-4).expect("recovers") as f64 * 1e-3
    };
    let (fast, slow) = (recovery(10.0), recovery(50.0));
    println!("1 mm in, back within 0.1 mm after: zeta 10: {fast} s; zeta 50: {slow} s");
    assert!(slow > 3.0 * fast && slow < 7.0 * fast, "{fast} s, {slow} s");
}
