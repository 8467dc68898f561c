//! Links merged into bodies: the 8-DoF reduction is the merge that keeps only the arm joints
//! movable, and the engine's merge (fixed joints only) gives one body per movable joint with
//! every link carried exactly once and the mass conserved.

mod common;

use uam_model::robot::{Body, JointKind};

#[test]
fn the_reduction_is_the_merge_with_only_the_arm_joints_movable() {
    let r = common::robot();
    let (j1, j2) = (r.arm[0].joint, r.arm[1].joint);
    let m = r.merged_bodies(|k| k == j1 || k == j2);
    assert_eq!(m.bodies.len(), 3);
    assert_eq!(
        m.bodies.iter().map(|b| b.joint).collect::<Vec<_>>(),
        [None, Some(j1), Some(j2)]
    );
    for (b, body) in m.bodies.iter().enumerate() {
        assert_eq!(body.inertial, r.bodies[b], "body {b}");
    }
    for (l, (b, t)) in m.carrier.iter().enumerate() {
        let expected = [Body::Base, Body::Link1, Body::Link2][*b];
        assert_eq!(r.link_body[l], expected, "link {}", r.links[l].name);
        assert_eq!(*t, r.link_in_body[l], "link {}", r.links[l].name);
    }
}

#[test]
fn merging_the_fixed_joints_keeps_every_link_once_and_the_mass() {
    let r = common::robot();
    let m = r.merged_bodies(|k| r.joints[k].kind != JointKind::Fixed);
    let movable = r
        .joints
        .iter()
        .filter(|j| j.kind != JointKind::Fixed)
        .count();
    assert_eq!(m.bodies.len(), 1 + movable);
    let mut carried = vec![0; r.links.len()];
    for (b, body) in m.bodies.iter().enumerate() {
        let frame = match body.joint {
            Some(k) => r.joints[k].child,
            None => r.base_link,
        };
        assert_eq!(body.frame_link, frame);
        for (l, t) in &body.links {
            carried[*l] += 1;
            assert_eq!(m.carrier[*l], (b, *t));
        }
    }
    assert!(carried.iter().all(|&n| n == 1), "{carried:?}");
    let links: f64 = r
        .links
        .iter()
        .filter_map(|l| l.inertial)
        .map(|i| i.mass)
        .sum();
    let bodies: f64 = m.bodies.iter().map(|b| b.inertial.mass).sum();
    assert!((links - bodies).abs() < 1e-12, "{links} vs {bodies}");
    // Each finger is its own body with its own collision box.
    for &k in &r.gripper.joints {
        let body = m.bodies.iter().find(|b| b.joint == Some(k)).unwrap();
        assert_eq!(body.collisions(&r.links).count(), 1);
        assert_eq!(body.visuals(&r.links).count(), 1);
    }
}
