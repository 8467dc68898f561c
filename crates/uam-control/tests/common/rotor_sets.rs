//! Rotor sets the allocation tests share: the paper robot's four rotors and a hexarotor of
//! Borinot's layout, its rotors tilted alternately about their arms.

use nalgebra::Vector3;
use uam_model::BUNDLED_DATA;
use uam_model::robot_data::RobotData;
use uam_model::rotor_set::{RotorSet, RotorSpec};

/// The paper robot's rotors (the bundled robot data).
pub fn paper_set() -> RotorSet {
    let d: RobotData = toml::from_str(BUNDLED_DATA).unwrap();
    RotorSet::from_data(&d.rotors).unwrap()
}

/// Six rotors at 0.185 m every 60 deg, alternating spin, 0-10 N, tilted alternately by
/// +-`tilt` (rad) about their arm.
pub fn hexarotor(tilt: f64) -> RotorSet {
    RotorSet::new(
        (0..6)
            .map(|j| {
                let th = j as f64 * std::f64::consts::FRAC_PI_3;
                let arm = Vector3::new(th.cos(), th.sin(), 0.0);
                let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                RotorSpec {
                    name: format!("rotor_{}", j + 1),
                    position: arm * 0.185,
                    axis: Vector3::z() * tilt.cos()
                        + arm.cross(&Vector3::z()) * (sign * tilt).sin(),
                    spin: if j % 2 == 0 { 1 } else { -1 },
                    k_f: 4.138e-6,
                    k_m: 6.99e-8,
                    thrust_min: 0.0,
                    thrust_max: 10.0,
                }
            })
            .collect(),
    )
    .unwrap()
}
