//! The reduction to the 8-DoF model: the arm joints found and checked, the joints sorted
//! parents-first, every link assigned to one of the three moving bodies (finger joints frozen at
//! zero), the bodies' mass properties summed, the tool frame and the Eq. 6 lengths derived.

use std::path::Path;

use super::merge::merge_links;
use super::tree::tree_order;
use super::{
    ArmJoint, BASE_LINK, Body, END_EFFECTOR, Eq6Lengths, Gripper, JOINT_1, JOINT_2, Joint,
    JointKind, Link, RigidBody, RobotModel,
};
use crate::error::ModelError;
use crate::math::Transform;
use crate::robot_data::{RobotData, RobotDataError};
use crate::rotor::RotorSet;
use crate::servo::ServoParams;

pub(super) fn reduce(
    name: String,
    links: Vec<Link>,
    joints: Vec<Joint>,
    data: &RobotData,
    data_path: &Path,
) -> Result<RobotModel, ModelError> {
    let invalid = |problem: RobotDataError| ModelError::InvalidRobotData {
        path: data_path.to_path_buf(),
        problem,
    };
    let find_link = |n: &str| {
        links
            .iter()
            .position(|l| l.name == n)
            .ok_or_else(|| ModelError::MissingLink {
                name: n.to_string(),
            })
    };
    let find_joint = |n: &str| {
        joints
            .iter()
            .position(|j| j.name == n)
            .ok_or_else(|| ModelError::MissingJoint {
                name: n.to_string(),
            })
    };
    let base = find_link(BASE_LINK)?;
    let ee = find_link(END_EFFECTOR)?;
    let j1 = find_joint(JOINT_1)?;
    let j2 = find_joint(JOINT_2)?;
    for &k in &[j1, j2] {
        if joints[k].kind != JointKind::Revolute {
            return Err(ModelError::UnsupportedJoint {
                joint: joints[k].name.clone(),
                kind: format!("{:?}", joints[k].kind).to_lowercase(),
                expected: "revolute".into(),
            });
        }
    }
    let order = tree_order(&links, &joints, base)?;
    // Reorder joints parents-first, remapping mimic indices.
    let mut remap = vec![0; joints.len()];
    for (new, &old) in order.iter().enumerate() {
        remap[old] = new;
    }
    let mut joints: Vec<Joint> = order.iter().map(|&k| joints[k].clone()).collect();
    for j in &mut joints {
        if let Some(m) = &mut j.mimic {
            m.joint = remap[m.joint];
        }
    }
    let (j1, j2) = (remap[j1], remap[j2]);

    let mut gripper_joints = Vec::new();
    for n in &data.gripper.joints {
        let k = joints
            .iter()
            .position(|j| &j.name == n)
            .ok_or_else(|| invalid(RobotDataError::UnknownGripperJoint { joint: n.clone() }))?;
        if joints[k].kind == JointKind::Fixed {
            return Err(ModelError::UnsupportedJoint {
                joint: n.clone(),
                kind: "fixed".into(),
                expected: "prismatic or revolute (gripper)".into(),
            });
        }
        gripper_joints.push(k);
    }

    // Everything but the two arm joints merged: three bodies, the fingers frozen at zero.
    let merged = merge_links(&links, &joints, base, |k| k == j1 || k == j2);
    let body_of = |b: usize| match merged.bodies[b].joint {
        None => Body::Base,
        Some(k) if k == j1 => Body::Link1,
        Some(_) => Body::Link2,
    };
    let link_body: Vec<Body> = merged.carrier.iter().map(|(b, _)| body_of(*b)).collect();
    let link_in_body: Vec<Transform> = merged.carrier.iter().map(|(_, t)| *t).collect();
    for (k, j) in joints.iter().enumerate() {
        let parent_body = link_body[j.parent];
        if k == j1 {
            if parent_body != Body::Base {
                return Err(ModelError::Topology {
                    detail: format!("`{JOINT_1}` must hang from the quadrotor body"),
                });
            }
        } else if k == j2 {
            if parent_body != Body::Link1 {
                return Err(ModelError::Topology {
                    detail: format!(
                        "`{JOINT_2}` must follow `{JOINT_1}` (its parent is not link 1)"
                    ),
                });
            }
        } else if j.kind != JointKind::Fixed {
            if parent_body != Body::Link2 {
                return Err(ModelError::Topology {
                    detail: format!(
                        "movable joint `{}` is not below `{JOINT_2}`: only the gripper may add joints",
                        j.name
                    ),
                });
            }
            if !gripper_joints.contains(&k) {
                return Err(ModelError::Topology {
                    detail: format!(
                        "movable joint `{}` is not listed in the robot data's gripper joints",
                        j.name
                    ),
                });
            }
        }
    }
    if link_body[ee] != Body::Link2 {
        return Err(ModelError::Topology {
            detail: format!("`{END_EFFECTOR}` must be rigidly attached below `{JOINT_2}`"),
        });
    }
    // end_effector must hang on fixed joints from joint_2's child (not on a finger).
    let mut l = ee;
    while l != joints[j2].child {
        let k = joints
            .iter()
            .position(|j| j.child == l)
            .expect("tree checked: every non-root link has a parent joint");
        if joints[k].kind != JointKind::Fixed {
            return Err(ModelError::Topology {
                detail: format!(
                    "`{END_EFFECTOR}` must not move with joint `{}`",
                    joints[k].name
                ),
            });
        }
        l = joints[k].parent;
    }

    let mut bodies = [RigidBody::zero(); 3];
    for (b, body) in merged.bodies.iter().enumerate() {
        let slot = match body_of(b) {
            Body::Base => 0,
            Body::Link1 => 1,
            Body::Link2 => 2,
        };
        bodies[slot] = body.inertial;
    }
    for (b, what) in bodies.iter().zip(["quadrotor body", "link 1", "link 2"]) {
        if b.mass <= 0.0 {
            return Err(ModelError::NonPositiveMass {
                link: what.to_string(),
                mass: b.mass,
            });
        }
    }

    let arm_joint = |k: usize| ArmJoint {
        joint: k,
        origin: link_in_body[joints[k].parent].compose(&joints[k].origin),
        axis: joints[k].axis,
        limit: joints[k].limit.expect("revolute joints carry limits"),
    };
    let arm = [arm_joint(j1), arm_joint(j2)];
    let tool = link_in_body[ee];

    let rotors = RotorSet::from_data(&data.rotors).map_err(invalid)?;
    data.check_gravity_gripper_and_wind().map_err(invalid)?;
    let (g, w) = (&data.gripper, &data.wind);

    let lengths = Eq6Lengths {
        l0: -arm[0].origin.p.z,
        l1: arm[1].origin.p.norm(),
        l2: tool.p.norm(),
    };
    let model = RobotModel {
        name,
        links,
        joints,
        link_body,
        link_in_body,
        base_link: base,
        end_effector_link: ee,
        arm,
        bodies,
        tool,
        rotors,
        gripper: Gripper {
            joints: gripper_joints,
            servo_torque_max: g.servo_torque_max,
            pinion_radius: g.pinion_radius,
        },
        wind_areas: *w,
        servos: data.servos.map(|s| ServoParams {
            time_constant: s.torque_time_constant,
        }),
        gravity: data.gravity,
        lengths,
        source_dir: None,
        package_path: super::PackagePath::default(),
        meshes: super::MeshSet::default(),
        warnings: Vec::new(),
    };
    crate::kinematics::check_eq6(&model)?;
    Ok(model)
}
