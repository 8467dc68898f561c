//! One robot model per run: what keeps the model shares an `Arc` it is given, and copies a
//! plain reference once.

mod common;

use std::sync::Arc;

use uam_model::plant::AnalyticPlant;
use uam_model::{Dynamics, Payload, Vector8};

#[test]
fn an_arc_is_shared_and_a_reference_copied() {
    let robot = Arc::new(common::robot());
    let shared = Dynamics::new(&robot);
    assert!(Arc::ptr_eq(shared.shared_robot(), &robot));
    let copied = Dynamics::new(&*robot);
    assert!(!Arc::ptr_eq(copied.shared_robot(), &robot));
    assert_eq!(copied.robot().bodies, robot.bodies);
}

#[test]
fn the_plant_and_its_payload_dynamics_share_the_robot() {
    let robot = Arc::new(common::robot());
    let mut plant = AnalyticPlant::new(&robot, Vector8::zeros());
    plant
        .set_payload(&Payload::point(0.1, nalgebra::Vector3::zeros()))
        .unwrap();
    plant.set_holding(true);
    assert!(Arc::ptr_eq(plant.dynamics().shared_robot(), &robot));
    // The test's handle, the empty and the loaded dynamics: no copy.
    assert_eq!(Arc::strong_count(&robot), 3);
}
