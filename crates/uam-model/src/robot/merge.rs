//! Links merged into rigid bodies: every joint the caller does not call movable welds its child
//! link to its parent's body (at the joint's zero); every movable joint starts a new body whose
//! frame is its child link's frame. Each body carries its links' frames, its summed mass
//! properties and, through them, its visual and collision geometry.
//!
//! The 8-DoF reduction merges everything but the two arm joints (three bodies, fingers frozen);
//! the engine merges the fixed joints only (plus the fingers when they are locked).

use super::{Geometry, Joint, Link, RigidBody, RobotModel};
use crate::math::Transform;

/// One rigid body made of links.
#[derive(Debug, Clone, PartialEq)]
pub struct MergedBody {
    /// The movable joint that starts the body (`None` for the root's).
    pub joint: Option<usize>,
    /// The link whose frame is the body's frame (the joint's child, or the root link).
    pub frame_link: usize,
    /// The body's links in link order, each with its frame in the body frame.
    pub links: Vec<(usize, Transform)>,
    /// The links' mass properties summed in the body frame (link order).
    pub inertial: RigidBody,
}

impl MergedBody {
    /// The collision elements of the body's links: `(link, link frame in the body frame,
    /// element)`; the element's pose in the body frame is `frame.compose(&element.origin)`.
    pub fn collisions<'a>(
        &'a self,
        links: &'a [Link],
    ) -> impl Iterator<Item = (usize, &'a Transform, &'a Geometry)> + 'a {
        self.elements(links, |l| &l.collisions)
    }

    /// The visual elements of the body's links, like [`Self::collisions`].
    pub fn visuals<'a>(
        &'a self,
        links: &'a [Link],
    ) -> impl Iterator<Item = (usize, &'a Transform, &'a Geometry)> + 'a {
        self.elements(links, |l| &l.visuals)
    }

    fn elements<'a>(
        &'a self,
        links: &'a [Link],
        of: fn(&Link) -> &Vec<Geometry>,
    ) -> impl Iterator<Item = (usize, &'a Transform, &'a Geometry)> + 'a {
        self.links
            .iter()
            .flat_map(move |(l, t)| of(&links[*l]).iter().map(move |g| (*l, t, g)))
    }
}

/// The links partitioned into rigid bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct MergedBodies {
    /// The bodies: the root's first, then one per movable joint in joint order.
    pub bodies: Vec<MergedBody>,
    /// For every link: the body carrying it and its frame in that body's frame.
    pub carrier: Vec<(usize, Transform)>,
}

/// Merges `links` into bodies along `joints` (sorted parents first, the tree rooted at `root`):
/// a joint `k` with `movable(k)` starts a body, any other welds its child to its parent's body
/// at the joint's zero value.
pub fn merge_links(
    links: &[Link],
    joints: &[Joint],
    root: usize,
    movable: impl Fn(usize) -> bool,
) -> MergedBodies {
    let mut carrier: Vec<Option<(usize, Transform)>> = vec![None; links.len()];
    let mut starts: Vec<(Option<usize>, usize)> = vec![(None, root)];
    carrier[root] = Some((0, Transform::identity()));
    for (k, j) in joints.iter().enumerate() {
        let (parent_body, parent_in_body) = carrier[j.parent].expect("parents come first");
        carrier[j.child] = Some(if movable(k) {
            starts.push((Some(k), j.child));
            (starts.len() - 1, Transform::identity())
        } else {
            (parent_body, parent_in_body.compose(&j.transform(0.0)))
        });
    }
    let carrier: Vec<(usize, Transform)> = carrier
        .into_iter()
        .map(|c| c.expect("every link is reached"))
        .collect();
    let bodies = starts
        .into_iter()
        .enumerate()
        .map(|(b, (joint, frame_link))| {
            let members: Vec<(usize, Transform)> = carrier
                .iter()
                .enumerate()
                .filter(|(_, (body, _))| *body == b)
                .map(|(l, (_, t))| (l, *t))
                .collect();
            let inertial =
                members
                    .iter()
                    .fold(RigidBody::zero(), |sum, (l, t)| match &links[*l].inertial {
                        Some(rb) => sum.combined(&rb.transformed(t)),
                        None => sum,
                    });
            MergedBody {
                joint,
                frame_link,
                links: members,
                inertial,
            }
        })
        .collect();
    MergedBodies { bodies, carrier }
}

impl RobotModel {
    /// The robot's links merged into bodies, a joint `k` with `movable(k)` starting one
    /// ([`merge_links`]).
    pub fn merged_bodies(&self, movable: impl Fn(usize) -> bool) -> MergedBodies {
        merge_links(&self.links, &self.joints, self.base_link, movable)
    }
}
