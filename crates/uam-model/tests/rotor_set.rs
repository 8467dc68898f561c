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

// ---- Issue 30 (hexarm): `[rotors] tilt_deg`, the tilt of every rotor about its radial arm ----

/// Borinot's six rotors as a robot data file's `[rotors]`, each given by `position` alone, with
/// `extra` lines after the thrust range (`tilt_deg = ...`).
fn hexarotor_data(extra: &str) -> RobotData {
    let mut text = String::from(
        "gravity = 9.81\n[rotors]\ninertia = 0.0\nthrust_min = 0.0\nthrust_max = 10.0\n",
    );
    text.push_str(extra);
    text.push('\n');
    for (j, r) in hexarotor(0.0).iter().enumerate() {
        text.push_str(&format!(
            "[[rotors.rotor]]\nname = \"rotor_{}\"\nposition = [{:?}, {:?}, {:?}]\nk_f = 4.138e-6\nk_m = 6.99e-8\nspin = {}\n",
            j + 1,
            r.position.x,
            r.position.y,
            r.position.z,
            r.spin
        ));
    }
    text.push_str("[gripper]\njoints = [\"finger_left_joint\"]\nservo_torque_max = 0.4\npinion_radius = 0.02\n");
    text.push_str("[wind]\narea_1 = 0.0\narea_2 = 0.0\n");
    toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// `tilt_deg = t` gives each rotor the axis `cos(s t) z + sin(s t) (u x z)` (`u` its radial
/// unit vector, `s` its spin): the same effectiveness matrix as the axes written out by hand
/// ([`hexarotor`], the convention of scripts/check_rotor_set_crocoddyl.py), rank 6 and fully
/// actuated; no key or 0 is the untilted set, rank 4.
#[test]
fn tilt_deg_turns_each_rotor_about_its_arm_by_its_spin() {
    for t in [20.0f64, 30.0, -3.0] {
        let set =
            RotorSet::from_data(&hexarotor_data(&format!("tilt_deg = {t:?}")).rotors).unwrap();
        let want = RotorSet::new(hexarotor(t.to_radians())).unwrap();
        let diff = (set.effectiveness() - want.effectiveness()).amax();
        assert!(diff < 1e-15, "tilt {t}: {diff:e}");
        assert_eq!(set.rank(), 6, "tilt {t}");
        assert!(set.fully_actuated(), "tilt {t}");
    }
    // Rotor 1 (on +x, spin +1) tilted 20 deg thrusts along (0, -sin 20, cos 20).
    let set = RotorSet::from_data(&hexarotor_data("tilt_deg = 20.0").rotors).unwrap();
    let a = set.rotors()[0].axis;
    let t = 20f64.to_radians();
    assert!(
        (a - Vector3::new(0.0, -t.sin(), t.cos())).norm() < 1e-15,
        "{a}"
    );
    // A negative tilt turns the lever arms against the drag: past `tan t = gamma / 0.185`
    // (5.2 deg) the yaw contradicts the spins, as Borinot tilted the other way.
    let e = RotorSet::from_data(&hexarotor_data("tilt_deg = -10.0").rotors).unwrap_err();
    assert!(matches!(e, RotorSetError::YawAgainstSpins { .. }), "{e:?}");
    for extra in ["", "tilt_deg = 0.0"] {
        let set = RotorSet::from_data(&hexarotor_data(extra).rotors).unwrap();
        assert_eq!(
            set.effectiveness(),
            RotorSet::new(hexarotor(0.0)).unwrap().effectiveness()
        );
        assert_eq!(set.rank(), 4);
        assert!(!set.fully_actuated());
    }
}

/// A tilt of 90 deg or more (the thrust in or below the rotor plane), or one that is not a
/// number, is refused naming the key; so is a tilt where a rotor's axis is given otherwise or
/// its hub has no radial arm, and any tilt on the paper's four-rotor model.
#[test]
fn a_tilt_out_of_range_or_undefined_is_refused_naming_the_key() {
    for t in ["90.0", "-90.0", "120.0", "nan", "inf"] {
        let d = hexarotor_data(&format!("tilt_deg = {t}"));
        let e = RotorSet::from_data(&d.rotors).unwrap_err();
        assert!(
            matches!(e, RotorSetError::Rotor(RobotDataError::RotorTilt { .. })),
            "{t}: {e:?}"
        );
        assert!(
            e.to_string().starts_with("rotors.tilt_deg = ")
                && e.to_string()
                    .ends_with("must be a finite angle in (-90, 90) deg"),
            "{e}"
        );
    }
    let mut d = hexarotor_data("tilt_deg = 20.0");
    d.rotors.rotor[2].axis = Some([0.0, 0.0, 1.0]);
    let e = RotorSet::from_data(&d.rotors).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("rotor `rotor_3`: rotors.tilt_deg tilts rotors given by `position` alone"),
        "{e}"
    );
    let mut d = hexarotor_data("tilt_deg = 20.0");
    d.rotors.rotor[4].position = Some([0.0, 0.0, 0.3]);
    let e = RotorSet::from_data(&d.rotors).unwrap_err();
    assert!(
        e.to_string().contains("rotor `rotor_5`") && e.to_string().contains("on the base z axis"),
        "{e}"
    );
    // The paper's model: its rotors are on +z; a tilt is refused, 0 accepted.
    let tilted = BUNDLED_DATA.replacen("thrust_max = 6.0", "thrust_max = 6.0\ntilt_deg = 10.0", 1);
    assert_ne!(tilted, BUNDLED_DATA);
    let e = RobotModel::from_strs(BUNDLED_URDF, &tilted).unwrap_err();
    assert!(
        matches!(&e, ModelError::InvalidRobotData { problem: RobotDataError::RotorTiltNotZero { tilt_deg }, .. } if *tilt_deg == 10.0),
        "{e:?}"
    );
    let zero = BUNDLED_DATA.replacen("thrust_max = 6.0", "thrust_max = 6.0\ntilt_deg = 0.0", 1);
    assert_eq!(
        RobotModel::from_strs(BUNDLED_URDF, &zero).unwrap().rotors,
        RobotModel::bundled().unwrap().rotors
    );
}
