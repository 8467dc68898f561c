//! The urdf-rs robot converted to the model's [`Link`]s and [`Joint`]s, every number checked
//! (finite, positive where it must be, inertia tensors realisable).

use std::collections::HashMap;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::{Geometry, Joint, JointKind, JointLimit, Link, Mimic, RigidBody, Shape};
use crate::error::ModelError;
use crate::math::Transform;

fn finite3(v: [f64; 3], what: &str) -> Result<[f64; 3], ModelError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(ModelError::NonFinite {
            what: what.to_string(),
        })
    }
}

fn pose(p: &urdf_rs::Pose, what: &str) -> Result<Transform, ModelError> {
    Ok(Transform::from_xyz_rpy(
        finite3(p.xyz.0, what)?,
        finite3(p.rpy.0, what)?,
    ))
}

fn shape(g: &urdf_rs::Geometry, what: &str) -> Result<Shape, ModelError> {
    let positive = |x: f64, field: &str| {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(ModelError::InvalidParameter {
                name: format!("{what} {field}"),
                detail: format!("must be positive, got {x}"),
            })
        }
    };
    Ok(match g {
        urdf_rs::Geometry::Box { size } => Shape::Box {
            size: [
                positive(size.0[0], "box size x")?,
                positive(size.0[1], "box size y")?,
                positive(size.0[2], "box size z")?,
            ],
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: positive(*radius, "radius")?,
            length: positive(*length, "length")?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: positive(*radius, "radius")?,
            length: positive(*length, "length")?,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere {
            radius: positive(*radius, "radius")?,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => Shape::Mesh {
            filename: filename.clone(),
            scale: scale.map(|s| s.0).unwrap_or([1.0; 3]),
        },
    })
}

fn inertial(link: &urdf_rs::Link) -> Result<Option<RigidBody>, ModelError> {
    let i = &link.inertial;
    let m = i.mass.value;
    let t = [
        i.inertia.ixx,
        i.inertia.ixy,
        i.inertia.ixz,
        i.inertia.iyy,
        i.inertia.iyz,
        i.inertia.izz,
    ];
    if !m.is_finite() || t.iter().any(|x| !x.is_finite()) {
        return Err(ModelError::NonFinite {
            what: format!("inertial of link `{}`", link.name),
        });
    }
    if m == 0.0 && t.iter().all(|x| *x == 0.0) {
        // A massless frame (no <inertial>): allowed on fixed-joint links only
        // (`check_moving_bodies_have_mass`).
        return Ok(None);
    }
    if m <= 0.0 {
        return Err(ModelError::NonPositiveMass {
            link: link.name.clone(),
            mass: m,
        });
    }
    let tensor = Matrix3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5]);
    check_inertia(&link.name, &tensor)?;
    let origin = pose(&i.origin, &format!("inertial origin of `{}`", link.name))?;
    Ok(Some(
        RigidBody {
            mass: m,
            com: Vector3::zeros(),
            inertia: tensor,
        }
        .transformed(&origin),
    ))
}

/// Checks that an inertia tensor is positive definite and physically realisable.
pub fn check_inertia(link: &str, tensor: &Matrix3<f64>) -> Result<(), ModelError> {
    let eig = SymmetricEigen::new(*tensor).eigenvalues;
    let mut e = [eig[0], eig[1], eig[2]];
    e.sort_by(f64::total_cmp);
    if e[0] <= 0.0 {
        return Err(ModelError::InertiaNotPositiveDefinite {
            link: link.to_string(),
            detail: format!("eigenvalues {:.3e}, {:.3e}, {:.3e}", e[0], e[1], e[2]),
        });
    }
    if e[0] + e[1] < e[2] * (1.0 - 1e-9) {
        return Err(ModelError::InertiaNotPositiveDefinite {
            link: link.to_string(),
            detail: format!(
                "principal moments {:.3e} + {:.3e} < {:.3e} violate the triangle inequality",
                e[0], e[1], e[2]
            ),
        });
    }
    Ok(())
}

fn geometries(
    link: &str,
    items: impl Iterator<
        Item = (
            Option<String>,
            urdf_rs::Pose,
            urdf_rs::Geometry,
            Option<[f32; 4]>,
        ),
    >,
) -> Result<Vec<Geometry>, ModelError> {
    items
        .map(|(name, origin, geometry, color)| {
            let what = format!("geometry of link `{link}`");
            Ok(Geometry {
                name,
                origin: pose(&origin, &what)?,
                shape: shape(&geometry, &what)?,
                color,
            })
        })
        .collect()
}

/// What [`convert`] does with a `continuous` joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Continuous {
    /// Refused ([`ModelError::UnsupportedJoint`]): the 8-DoF robot has none.
    Refuse,
    /// A revolute joint without [`Joint::limit`] (the generic multibody model).
    Unlimited,
}

/// `rotor_links`: links that carry rotors (the generic loader's, [`crate::aerial_robot`]): the
/// `<limit>` of a revolute joint whose child is one of them is not read (a Gazebo-style
/// propeller joint, such as PX4's iris's `effort = 0`, `velocity = 0`, which the loader freezes
/// or refuses as a rotor on a moving link).
pub(super) fn convert(
    robot: &urdf_rs::Robot,
    continuous: Continuous,
    rotor_links: &[&str],
) -> Result<(Vec<Link>, Vec<Joint>), ModelError> {
    let materials: HashMap<&str, [f32; 4]> = robot
        .materials
        .iter()
        .filter_map(|m| {
            m.color
                .as_ref()
                .map(|c| (m.name.as_str(), c.rgba.0.map(|x| x as f32)))
        })
        .collect();
    let color_of = |m: &Option<urdf_rs::Material>| -> Option<[f32; 4]> {
        let m = m.as_ref()?;
        m.color
            .as_ref()
            .map(|c| c.rgba.0.map(|x| x as f32))
            .or_else(|| materials.get(m.name.as_str()).copied())
    };

    let mut links = Vec::with_capacity(robot.links.len());
    let mut index = HashMap::new();
    for l in &robot.links {
        if index.insert(l.name.clone(), links.len()).is_some() {
            return Err(ModelError::Topology {
                detail: format!("link `{}` is defined twice", l.name),
            });
        }
        links.push(Link {
            name: l.name.clone(),
            inertial: inertial(l)?,
            visuals: geometries(
                &l.name,
                l.visual.iter().map(|v| {
                    (
                        v.name.clone(),
                        v.origin.clone(),
                        v.geometry.clone(),
                        color_of(&v.material),
                    )
                }),
            )?,
            collisions: geometries(
                &l.name,
                l.collision
                    .iter()
                    .map(|c| (c.name.clone(), c.origin.clone(), c.geometry.clone(), None)),
            )?,
        });
    }

    let link_of = |name: &str| {
        index
            .get(name)
            .copied()
            .ok_or_else(|| ModelError::MissingLink {
                name: name.to_string(),
            })
    };
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut joint_names = HashMap::new();
    for j in &robot.joints {
        if joint_names.insert(j.name.clone(), joints.len()).is_some() {
            return Err(ModelError::Topology {
                detail: format!("joint `{}` is defined twice", j.name),
            });
        }
        let unlimited =
            continuous == Continuous::Unlimited && j.joint_type == urdf_rs::JointType::Continuous;
        let kind = match j.joint_type {
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous if unlimited => JointKind::Revolute,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref other => {
                return Err(ModelError::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: format!("{other:?}").to_lowercase(),
                    expected: match continuous {
                        Continuous::Refuse => "fixed, revolute or prismatic",
                        Continuous::Unlimited => "fixed, revolute, continuous or prismatic",
                    }
                    .into(),
                });
            }
        };
        let what = format!("joint `{}`", j.name);
        let axis = Vector3::from(finite3(j.axis.xyz.0, &what)?);
        let limit = if kind == JointKind::Fixed {
            None
        } else {
            if crate::math::unit_direction(&axis).is_none() {
                return Err(ModelError::InvalidParameter {
                    name: format!("{what} axis"),
                    detail: "axis has zero length".into(),
                });
            }
            let propeller =
                kind == JointKind::Revolute && rotor_links.contains(&j.child.link.as_str());
            if unlimited || propeller {
                None
            } else {
                Some(checked_limit(j)?)
            }
        };
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            parent: link_of(&j.parent.link)?,
            child: link_of(&j.child.link)?,
            origin: pose(&j.origin, &what)?,
            // The scaled norm: an axis such as `1e308 0 1e308` keeps its direction.
            axis: if kind == JointKind::Fixed {
                axis
            } else {
                crate::math::unit_direction(&axis).unwrap_or(axis)
            },
            limit,
            mimic: None,
        });
    }
    for (k, j) in robot.joints.iter().enumerate() {
        if let Some(m) = &j.mimic {
            let target = *joint_names
                .get(&m.joint)
                .ok_or_else(|| ModelError::MissingJoint {
                    name: m.joint.clone(),
                })?;
            let mimic = Mimic {
                joint: target,
                multiplier: m.multiplier.unwrap_or(1.0),
                offset: m.offset.unwrap_or(0.0),
            };
            for (name, v) in [("multiplier", mimic.multiplier), ("offset", mimic.offset)] {
                if !v.is_finite() {
                    return Err(ModelError::NonFinite {
                        what: format!("<mimic> {name} {v} of joint `{}`", j.name),
                    });
                }
            }
            joints[k].mimic = Some(mimic);
        }
    }
    check_moving_bodies_have_mass(&links, &joints)?;
    Ok((links, joints))
}

/// The `<limit>` of a movable joint, checked: finite, `lower < upper`, positive effort and
/// velocity.
fn checked_limit(j: &urdf_rs::Joint) -> Result<JointLimit, ModelError> {
    let l = &j.limit;
    let lim = JointLimit {
        lower: l.lower,
        upper: l.upper,
        effort: l.effort,
        velocity: l.velocity,
    };
    if !(lim.lower.is_finite() && lim.upper.is_finite()) || lim.lower >= lim.upper {
        return Err(ModelError::InvalidLimit {
            joint: j.name.clone(),
            detail: format!(
                "lower = {} and upper = {} (a missing <limit> locks the joint at 0)",
                lim.lower, lim.upper
            ),
        });
    }
    if !(lim.effort > 0.0 && lim.velocity > 0.0) {
        return Err(ModelError::InvalidLimit {
            joint: j.name.clone(),
            detail: format!(
                "effort = {} and velocity = {} must be positive",
                lim.effort, lim.velocity
            ),
        });
    }
    Ok(lim)
}

/// The inertial rule (docs/robot.md): the root link and the child of every moving (revolute
/// or prismatic) joint has an `<inertial>`; a link welded to its parent by a fixed joint may
/// omit it (a massless frame such as the tool frame, merged into its parent's body).
fn check_moving_bodies_have_mass(links: &[Link], joints: &[Joint]) -> Result<(), ModelError> {
    let mut child_of = vec![None; links.len()];
    for j in joints {
        child_of[j.child] = Some(j);
    }
    for (l, link) in links.iter().enumerate() {
        let moving = match child_of[l] {
            None => Some(None),
            Some(j) if j.kind != JointKind::Fixed => Some(Some(j.name.clone())),
            Some(_) => None,
        };
        if let Some(joint) = moving
            && link.inertial.is_none()
        {
            return Err(ModelError::MasslessLink {
                link: link.name.clone(),
                joint,
            });
        }
    }
    Ok(())
}
