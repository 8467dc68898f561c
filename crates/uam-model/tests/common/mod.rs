//! Shared helpers of the model tests.
#![allow(dead_code, unreachable_pub)]

pub mod multibody;

use uam_model::rng::Rng;
use uam_model::{RobotModel, Vector8, bundled_robot_path};

pub fn robot() -> RobotModel {
    RobotModel::load(bundled_robot_path()).expect("bundled robot loads")
}

/// A random state: position within 2 m, angles anywhere the ZYX chart is regular.
pub fn random_q(rng: &mut Rng) -> Vector8 {
    Vector8::from_fn(|i, _| match i {
        0..=2 => rng.uniform_in(-2.0, 2.0),
        3 => rng.uniform_in(-3.1, 3.1),
        4 => rng.uniform_in(-1.2, 1.2),
        5 => rng.uniform_in(-1.5, 1.5),
        _ => rng.uniform_in(-3.1, 3.1),
    })
}

pub fn random_qd(rng: &mut Rng) -> Vector8 {
    Vector8::from_fn(|_, _| rng.uniform_in(-2.0, 2.0))
}
