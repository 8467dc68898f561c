//! The fixed environment (ground, stands) and the free payload cube.

use nalgebra::Vector3;
use rapier3d_f64::prelude::*;
use uam_model::Transform;
use uam_model::math::rot_z;
use uam_model::record::BoxItem;

use crate::config::{PayloadConfig, StandConfig};
use crate::convert::{pose, vec};
use crate::robot_world::{ENVIRONMENT_GROUP, OBJECT_GROUP, ROBOT_GROUP};

/// Handles of the environment's bodies.
#[derive(Debug, Clone)]
pub struct Environment {
    /// Ground collider (top face at z = 0).
    pub ground: ColliderHandle,
    /// Stand colliders, in scene order.
    pub stands: Vec<ColliderHandle>,
    /// The payload, if any.
    pub payload: Option<PayloadBody>,
}

/// The payload's body and collider.
#[derive(Debug, Clone, Copy)]
pub struct PayloadBody {
    /// Rigid body.
    pub body: RigidBodyHandle,
    /// Collider.
    pub collider: ColliderHandle,
    /// Side length (m).
    pub size: f64,
}

/// Half thickness of the ground slab (m).
const GROUND_HALF_THICKNESS: f64 = 0.05;

/// A stand as a box (centre pose and full size, world): a pillar from the ground up to `top`
/// (its normal +z), or a panel of thickness `depth` behind the face centred at `top`, turned
/// by [`StandConfig::rotation`] so that its box's local +z face is the contact face.
pub fn stand_box(s: &StandConfig) -> (Transform, [f64; 3]) {
    match s.depth.filter(|_| !s.is_level()) {
        None => {
            let h = s.top[2];
            (
                Transform::new(
                    nalgebra::Matrix3::identity(),
                    Vector3::new(s.top[0], s.top[1], h / 2.0),
                ),
                [s.width[0], s.width[1], h],
            )
        }
        Some(depth) => {
            let r = s.rotation();
            let centre = Vector3::from(s.top) - r.column(2) * (depth / 2.0);
            (Transform::new(r, centre), [s.width[0], s.width[1], depth])
        }
    }
}

/// How a stand's contacts get the stand's friction coefficient `mu` whatever the other
/// collider's: Rapier combines two colliders' coefficients by the rule of higher priority
/// (`GeometricMean > ClampedSum > Max > Multiply > Min > Average`). Every collider that can
/// touch a stand (the robot's, the payload) has `others` (`physics.friction`) and the default
/// `Average`; a stand above that takes `Max`, below it `Min`, so `max(others, mu)` and
/// `min(others, mu)` are `mu` exactly; equal to it, it keeps `Average` (`mu` as well, and
/// the world as it was before stands had their own friction).
pub fn stand_friction_rule(mu: f64, others: f64) -> CoefficientCombineRule {
    if mu > others {
        CoefficientCombineRule::Max
    } else if mu < others {
        CoefficientCombineRule::Min
    } else {
        CoefficientCombineRule::Average
    }
}

/// The payload's initial pose: resting centred on its stand.
pub fn payload_start(p: &PayloadConfig, stands: &[StandConfig]) -> Transform {
    let s = &stands[p.stand];
    Transform::new(
        rot_z(p.yaw),
        Vector3::new(s.top[0], s.top[1], s.top[2] + p.size / 2.0),
    )
}

/// Where the payload should end: resting on the top of its target stand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaceTarget {
    /// Index of the target stand in the scene's list.
    pub stand: usize,
    /// The payload's centre when resting centred on the stand (m, world).
    pub position: Vector3<f64>,
    /// Half the side lengths of the stand's top along world x and y (m).
    pub half_width: [f64; 2],
}

impl PlaceTarget {
    /// Whether a payload centred at `p` (m, world) is over the stand's top, its centre within
    /// `tolerance` (m) of the resting height.
    pub fn is_over_top(&self, p: &Vector3<f64>, tolerance: f64) -> bool {
        (p.x - self.position.x).abs() <= self.half_width[0]
            && (p.y - self.position.y).abs() <= self.half_width[1]
            && (p.z - self.position.z).abs() <= tolerance
    }
}

/// Where the payload should end: centred on the target stand.
pub fn payload_target(p: &PayloadConfig, stands: &[StandConfig]) -> PlaceTarget {
    let s = &stands[p.target_stand];
    PlaceTarget {
        stand: p.target_stand,
        position: Vector3::new(s.top[0], s.top[1], s.top[2] + p.size / 2.0),
        half_width: [s.width[0] / 2.0, s.width[1] / 2.0],
    }
}

fn fixed_groups() -> InteractionGroups {
    InteractionGroups::new(
        ENVIRONMENT_GROUP,
        ROBOT_GROUP | OBJECT_GROUP,
        InteractionTestMode::And,
    )
}

/// Adds the ground, the stands and the payload to `world`: `friction` (`physics.friction`) on
/// the ground and the payload, each stand's own where it sets one ([`stand_friction_rule`]);
/// restitution 0 everywhere (Rapier's default, `Average` of two zeros).
pub fn build_environment(
    world: &mut PhysicsWorld,
    stands: &[StandConfig],
    payload: Option<&PayloadConfig>,
    friction: f64,
) -> Environment {
    let ground_body = world.insert_body(RigidBodyBuilder::fixed());
    let ground = world.insert_collider(
        ColliderBuilder::cuboid(50.0, 50.0, GROUND_HALF_THICKNESS)
            .translation(Vector::new(0.0, 0.0, -GROUND_HALF_THICKNESS))
            .friction(friction)
            .collision_groups(fixed_groups()),
        Some(ground_body),
    );
    let stand_handles = stands
        .iter()
        .map(|s| {
            let (t, size) = stand_box(s);
            let body = world.insert_body(RigidBodyBuilder::fixed().pose(pose(&t)));
            let mu = s.friction.unwrap_or(friction);
            world.insert_collider(
                ColliderBuilder::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0)
                    .friction(mu)
                    .friction_combine_rule(stand_friction_rule(mu, friction))
                    .collision_groups(fixed_groups()),
                Some(body),
            )
        })
        .collect();
    let payload = payload.map(|p| {
        let t = payload_start(p, stands);
        let body = world.insert_body(RigidBodyBuilder::dynamic().pose(pose(&t)).can_sleep(false));
        let h = p.size / 2.0;
        let i = p.mass * p.size * p.size / 6.0;
        let collider = world.insert_collider(
            ColliderBuilder::cuboid(h, h, h)
                .mass_properties(MassProperties::new(
                    Vector::ZERO,
                    p.mass,
                    vec(&Vector3::repeat(i)),
                ))
                .friction(friction)
                .collision_groups(InteractionGroups::new(
                    OBJECT_GROUP,
                    ROBOT_GROUP | ENVIRONMENT_GROUP,
                    InteractionTestMode::And,
                )),
            Some(body),
        );
        PayloadBody {
            body,
            collider,
            size: p.size,
        }
    });
    Environment {
        ground,
        stands: stand_handles,
        payload,
    }
}

/// Colours of the layout.
const STAND_COLOR: [f32; 4] = [0.55, 0.45, 0.35, 1.0];
const TARGET_COLOR: [f32; 4] = [0.35, 0.50, 0.40, 1.0];
const PAYLOAD_COLOR: [f32; 4] = [0.85, 0.15, 0.55, 1.0];

/// The static layout for records: stands as boxes and the payload's shape.
pub fn layout(
    stands: &[StandConfig],
    payload: Option<&PayloadConfig>,
) -> uam_model::record::SceneLayout {
    uam_model::record::SceneLayout {
        ground_z: 0.0,
        stands: stands
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let (pose, size) = stand_box(s);
                BoxItem {
                    name: s.name.clone(),
                    pose,
                    size,
                    color: if payload.is_some_and(|p| p.target_stand == i) {
                        TARGET_COLOR
                    } else {
                        STAND_COLOR
                    },
                }
            })
            .collect(),
        payload: payload.map(|p| BoxItem {
            name: "payload".into(),
            pose: payload_start(p, stands),
            size: [p.size; 3],
            color: PAYLOAD_COLOR,
        }),
    }
}
