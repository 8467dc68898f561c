//! The generic rotor set: the paper's rotors give today's wrench matrix and hover thrusts;
//! hexarotors (coplanar and tilted) give the columns derived by hand, their rank and the axes
//! they reach; the refusals name their reason.

use nalgebra::{Vector3, Vector4};
use uam_model::robot_data::{RobotData, RobotDataError};
use uam_model::rotor_set::{RotorSet, RotorSetError, RotorSpec};
use uam_model::{BUNDLED_DATA, BUNDLED_URDF, ModelError, RobotModel};

fn paper_data() -> RobotData {
    toml::from_str(BUNDLED_DATA).unwrap()
}

/// IRI's Borinot hexarotor (published with crocoddyl's example): six coplanar rotors at 0.185 m
/// every 60 deg, alternating spin, 0-10 N each; rotors tilted by `tilt` (rad) about their arm,
/// alternately + and -.
fn hexarotor(tilt: f64) -> Vec<RotorSpec> {
    (0..6)
        .map(|j| {
            let th = j as f64 * std::f64::consts::FRAC_PI_3;
            let arm = Vector3::new(th.cos(), th.sin(), 0.0);
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            // ez turned by +-tilt about the arm: cos ez + sin (arm x ez).
            let axis = Vector3::z() * tilt.cos() + arm.cross(&Vector3::z()) * (sign * tilt).sin();
            RotorSpec {
                name: format!("rotor_{}", j + 1),
                position: arm * 0.185,
                axis,
                spin: if j % 2 == 0 { 1 } else { -1 },
                k_f: 4.138e-6,
                k_m: 6.99e-8,
                thrust_min: 0.0,
                thrust_max: 10.0,
            }
        })
        .collect()
}

#[test]
fn paper_rotors_give_todays_wrench_matrix() {
    let robot = RobotModel::bundled().unwrap();
    let set = RotorSet::from_data(&paper_data().rotors).unwrap();
    let e = set.effectiveness();
    let old = robot.rotors.wrench_matrix();
    assert_eq!((e.nrows(), e.ncols()), (6, 4));
    for j in 0..4 {
        assert_eq!((e[(0, j)], e[(1, j)]), (0.0, 0.0), "no lateral force");
        for k in 0..4 {
            assert!(
                (e[(2 + k, j)] - old[(k, j)]).abs() < 1e-15,
                "row {k} col {j}"
            );
        }
    }
    assert_eq!(set.rank(), 4);
    assert_eq!(set.controllable(), [false, false, true, true, true, true]);
    assert!(!set.fully_actuated());
}

/// Hover thrusts are today's exact inverse of the hover wrench, with the centre of mass at
/// the origin and off it (its torque `W (c_y, -c_x)` balanced).
#[test]
fn paper_hover_equals_the_exact_inverse() {
    let robot = RobotModel::bundled().unwrap();
    let set = RotorSet::from_data(&paper_data().rotors).unwrap();
    let w = robot.total_mass() * 9.81;
    for com in [Vector3::zeros(), Vector3::new(0.01, -0.02, -0.05)] {
        let h = set.hover(w, &com).unwrap();
        let exact = robot
            .rotors
            .allocate(&Vector4::new(w, w * com.y, -w * com.x, 0.0));
        for j in 0..4 {
            assert!(
                (h.thrusts[j] - exact[j]).abs() < 1e-12,
                "{:?} {exact:?}",
                h.thrusts
            );
        }
        assert!(h.residual.norm() < 1e-12);
    }
}

/// Each column is the one written by hand for a rotor on +z at angle th: [0, 0, 1, d sin th,
/// -d cos th, -s gamma]; six coplanar rotors reach force z and the three torques, and hover
/// on equal thrusts.
#[test]
fn coplanar_hexarotor_columns_rank_and_hover() {
    let set = RotorSet::new(hexarotor(0.0)).unwrap();
    let gamma = 6.99e-8 / 4.138e-6;
    for j in 0..6 {
        let th = j as f64 * std::f64::consts::FRAC_PI_3;
        let s = if j % 2 == 0 { 1.0 } else { -1.0 };
        let want = [
            0.0,
            0.0,
            1.0,
            0.185 * th.sin(),
            -0.185 * th.cos(),
            -s * gamma,
        ];
        for k in 0..6 {
            assert!((set.effectiveness()[(k, j)] - want[k]).abs() < 1e-15);
        }
    }
    assert_eq!(set.rank(), 4);
    assert_eq!(set.controllable(), [false, false, true, true, true, true]);
    let h = set.hover(20.0, &Vector3::zeros()).unwrap();
    for f in &h.thrusts {
        assert!((f - 20.0 / 6.0).abs() < 1e-12, "{:?}", h.thrusts);
    }
}

#[test]
fn tilted_hexarotor_is_fully_actuated() {
    let set = RotorSet::new(hexarotor(30f64.to_radians())).unwrap();
    assert_eq!(set.rank(), 6);
    assert_eq!(set.controllable(), [true; 6]);
    assert!(set.fully_actuated());
    // Each axis is a unit vector tilted 30 deg from +z.
    for r in set.rotors() {
        assert!((r.axis.norm() - 1.0).abs() < 1e-15);
        assert!((r.axis.z - 30f64.to_radians().cos()).abs() < 1e-15);
    }
    let h = set.hover(20.0, &Vector3::zeros()).unwrap();
    assert!(h.residual.norm() < 1e-9);
}

#[test]
fn a_set_that_cannot_hover_is_refused() {
    let mut weak = hexarotor(0.0);
    for r in &mut weak {
        r.thrust_max = 3.0;
    }
    let set = RotorSet::new(weak).unwrap();
    // 6 x 3 N < 20 N: refused before the solve, by the force along z the limits give.
    assert_eq!(
        set.hover(20.0, &Vector3::zeros()),
        Err(RotorSetError::WeightOutOfReach {
            weight: 20.0,
            min: 0.0,
            max: 18.0
        })
    );
    // The best effort leaves the 2 N missing.
    let best = set.best_hover(20.0, &Vector3::zeros()).unwrap();
    assert!((best.residual.norm() - 2.0).abs() < 1e-9, "{best:?}");
    // Tilted 30 deg, the same limits give only 18 cos 30 deg along z.
    let mut tilted = hexarotor(30f64.to_radians());
    for r in &mut tilted {
        r.thrust_min = 1.0;
    }
    let (lo, hi) = RotorSet::new(tilted).unwrap().force_z_range();
    let c = 30f64.to_radians().cos();
    assert!((lo - 6.0 * c).abs() < 1e-12 && (hi - 60.0 * c).abs() < 1e-12);
    // Enough thrust, but the centre of mass 0.5 m out (beyond the rotors) cannot be balanced.
    let set = RotorSet::new(hexarotor(0.0)).unwrap();
    let e = set.hover(20.0, &Vector3::new(0.5, 0.0, 0.0)).unwrap_err();
    assert!(
        matches!(e, RotorSetError::CannotHover { weight, residual } if weight == 20.0 && residual > 1e-9 * 20.0),
        "{e:?}"
    );
    assert!(e.to_string().contains("cannot hover 20 N"), "{e}");
    // The best effort is still within limits.
    let best = set.best_hover(20.0, &Vector3::new(0.5, 0.0, 0.0)).unwrap();
    assert!(best.thrusts.iter().all(|f| (0.0..=10.0).contains(f)));
}

#[test]
fn rank_below_four_is_refused() {
    // Three rotors: at most rank 3.
    let three: Vec<RotorSpec> = hexarotor(0.0).into_iter().step_by(2).collect();
    assert_eq!(
        RotorSet::new(three).unwrap_err(),
        RotorSetError::RankBelowFour { rank: 3 }
    );
    // Four rotors on one line (the x axis): no roll torque.
    let mut line = hexarotor(0.0);
    line.truncate(4);
    for (j, r) in line.iter_mut().enumerate() {
        r.position = Vector3::new([-0.3, -0.1, 0.1, 0.3][j], 0.0, 0.0);
    }
    let e = RotorSet::new(line).unwrap_err();
    assert_eq!(e, RotorSetError::RankBelowFour { rank: 3 });
    assert!(e.to_string().contains("rank 3 < 4"));
}

/// The paper's quadrotor with rotors 3 and 4 swapping spins (adjacent rotors alike): the yaw
/// then comes only from the small differences of the drag coefficients, against rotor 1's spin.
#[test]
fn wrong_yaw_sign_is_refused() {
    let mut d = paper_data();
    d.rotors.rotor[2].spin = -1;
    d.rotors.rotor[3].spin = 1;
    let e = RotorSet::from_data(&d.rotors).unwrap_err();
    assert_eq!(
        e,
        RotorSetError::YawAgainstSpin {
            rotor: "rotor_1".into()
        }
    );
    assert!(
        e.to_string()
            .contains("rotor `rotor_1`: its spin contradicts")
    );
    // The paper's own spins pass.
    assert!(RotorSet::from_data(&paper_data().rotors).is_ok());
}

/// Borinot's rotors tilted 30 deg the other way (each thrust's lever arm turning the base
/// against its drag): `Y = sum_j -s_j E[5, j] = 6 (gamma cos t - 0.185 sin t) < 0`, refused,
/// though the set has full rank; tilted as built (lever arm and drag together) it passes.
#[test]
fn a_yaw_against_the_spins_is_refused() {
    let t = 30f64.to_radians();
    let gamma = 6.99e-8 / 4.138e-6;
    let e = RotorSet::new(hexarotor(-t)).unwrap_err();
    let RotorSetError::YawAgainstSpins { yaw } = e else {
        panic!("{e:?}");
    };
    assert!(
        (yaw - 6.0 * (gamma * t.cos() - 0.185 * t.sin())).abs() < 1e-12,
        "{yaw}"
    );
    assert!(e.to_string().contains("yaw contradicts their spins"), "{e}");
    assert!(RotorSet::new(hexarotor(t)).is_ok());
    // Every spin mirrored with the tilts kept: the same refusal.
    let mut mirrored = hexarotor(t);
    for r in &mut mirrored {
        r.spin = -r.spin;
    }
    assert!(matches!(
        RotorSet::new(mirrored),
        Err(RotorSetError::YawAgainstSpins { .. })
    ));
}

#[test]
fn an_axis_must_be_unit() {
    let mut d = paper_data();
    d.rotors.rotor[1].axis = Some([0.0, 0.0, 2.0]);
    let e = RotorSet::from_data(&d.rotors).unwrap_err();
    assert!(
        matches!(&e, RotorSetError::Rotor(RobotDataError::RotorAxis { rotor, norm, .. }) if rotor == "rotor_2" && *norm == 2.0),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "rotor `rotor_2`: axis must be a unit vector (norm within 1e-3 of 1), got norm 2"
    );
    // Rounding within 1e-3 is normalised.
    d.rotors.rotor[1].axis = Some([0.0, 0.5, 0.866]);
    let set = RotorSet::from_data(&d.rotors).unwrap();
    assert!((set.rotors()[1].axis.norm() - 1.0).abs() < 1e-15);
    let mut specs = hexarotor(0.0);
    specs[0].axis = Vector3::new(f64::NAN, 0.0, 1.0);
    assert!(matches!(
        RotorSet::new(specs),
        Err(RotorSetError::Rotor(RobotDataError::RotorAxis { .. }))
    ));
}

/// The four-rotor model that runs today takes `axis` only as +z: an explicit [0, 0, 1] loads
/// the same robot, anything else is refused naming the rotor, and five rotors stay refused.
#[test]
fn the_paper_model_takes_only_z_axes() {
    let with_axis = BUNDLED_DATA.replacen("spin = -1\n", "spin = -1\naxis = [0.0, 0.0, 1.0]\n", 1);
    assert_ne!(with_axis, BUNDLED_DATA);
    let a = RobotModel::from_strs(BUNDLED_URDF, &with_axis).unwrap();
    let b = RobotModel::bundled().unwrap();
    assert_eq!(a.rotors, b.rotors);
    let tilted = BUNDLED_DATA.replacen("spin = -1\n", "spin = -1\naxis = [0.0, 0.5, 0.866]\n", 1);
    let e = RobotModel::from_strs(BUNDLED_URDF, &tilted).unwrap_err();
    assert!(
        matches!(&e, ModelError::InvalidRobotData { problem: RobotDataError::RotorAxisNotZ { rotor, .. }, .. } if rotor == "rotor_2"),
        "{e:?}"
    );
    let short = BUNDLED_DATA.replacen("spin = -1\n", "spin = -1\naxis = [0.0, 1.0]\n", 1);
    let e = RobotModel::from_strs(BUNDLED_URDF, &short).unwrap_err();
    assert!(e.to_string().contains("invalid length 2"), "{e}");
}

/// The robot data file's `[rotors]` may list any number of rotors for the generic set.
#[test]
fn from_data_takes_any_count() {
    let mut d = paper_data();
    let mut extra = d.rotors.rotor[0].clone();
    extra.name = "rotor_5".into();
    extra.position = Some([0.0, 0.0, 0.3]);
    d.rotors.rotor.push(extra);
    let set = RotorSet::from_data(&d.rotors).unwrap();
    assert_eq!(set.len(), 5);
    assert_eq!(
        d.rotors.check().unwrap_err(),
        RobotDataError::RotorCount { found: 5 }
    );
    d.rotors.rotor.clear();
    assert_eq!(
        RotorSet::from_data(&d.rotors).unwrap_err(),
        RotorSetError::Rotor(RobotDataError::NoRotors)
    );
}
