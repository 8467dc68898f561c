//! DOb-PD and DOb-FLC for any aerial robot (`uam_control::any_robot`) fly closed loop on the
//! generic analytic plant (`uam_model::aerial_plant::AerialPlant`, RK4 at 1 kHz, the controller at the
//! same rate on the true state): the hexarm (six coplanar rotors, a 3-joint arm), the hexarm
//! with tilted rotors (fully actuated) and the paper robot hover from an offset; the tilted
//! hexarm translates without tilting where the plain one must tilt; the hexarm holds its
//! attitude with a rotor stopped, its thrusts within their limits; DOb-FLC is DOb-PD about
//! zero error and bounded by its largest accelerations far from it. The same flights on the
//! Rapier world are uam-sim's `tests/any_robot_flight.rs`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Vector3, Vector6};
use uam_control::any_robot::wrench_map::generalized_of_wrench;
use uam_control::any_robot::{
    AnyReference, AnyRobotConfig, AnyRobotController, Nominal, OuterLoop,
};
use uam_model::aerial_plant::{AerialInput, AerialPlant};
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::{EulerTrig, wrap_angle};

const DT: f64 = 1e-3;

fn robot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot")
}

fn hexarm() -> Arc<AerialRobot> {
    Arc::new(AerialRobot::load(&robot_dir().join("hexarm.urdf"), None).unwrap())
}

fn hexarm_tilted() -> Arc<AerialRobot> {
    let d = robot_dir();
    Arc::new(
        AerialRobot::load(&d.join("hexarm.urdf"), Some(&d.join("hexarm_tilted.toml"))).unwrap(),
    )
}

fn paper() -> Arc<AerialRobot> {
    Arc::new(AerialRobot::load(&robot_dir().join("aerial_manipulator.urdf"), None).unwrap())
}

/// The start: the hover reference at 2 m, shifted by a small offset on every coordinate
/// (5 cm, 0.05 rad, 0.05 rad or 1 cm on each joint).
fn offset_start(home: &AnyReference) -> Vec<f64> {
    let mut q: Vec<f64> = home.q.iter().copied().collect();
    let off = [0.05, -0.04, 0.05, 0.05, -0.05, 0.05];
    for i in 0..6 {
        q[i] += off[i];
    }
    for (j, x) in q[6..].iter_mut().enumerate() {
        *x += if j % 2 == 0 { 0.05 } else { -0.05 };
    }
    q
}

/// What a flight saw.
#[derive(Debug, Default)]
struct Flight {
    /// Largest position error (m) and attitude error (rad: roll, pitch and yaw against the
    /// reference's) from `settle` on.
    position_error: f64,
    attitude_error: f64,
    /// Largest joint error from `settle` on (rad or m).
    joint_error: f64,
    /// Largest |roll| or |pitch| over the whole flight (rad).
    max_tilt: f64,
    /// Largest |roll| or |pitch| from `settle` on (rad).
    tilt_after: f64,
    /// Every thrust within its rotor's limits (and the allocator's) at every step.
    thrusts_within_limits: bool,
    /// The final position (m).
    end: Vector3<f64>,
}

/// Flies `robot` from `q0` toward `reference(t)` for `seconds`, stopping rotor `stop.1` at
/// `stop.0` s, measuring errors from `settle` s on.
fn fly(
    robot: &Arc<AerialRobot>,
    q0: &[f64],
    reference: &dyn Fn(f64, &AnyRobotController) -> AnyReference,
    seconds: f64,
    settle: f64,
    stop: Option<(f64, usize)>,
) -> (Flight, AnyRobotController) {
    let config = AnyRobotConfig::default();
    fly_with(&config, robot, q0, reference, seconds, settle, stop)
}

/// [`fly`] with `config`.
fn fly_with(
    config: &AnyRobotConfig,
    robot: &Arc<AerialRobot>,
    q0: &[f64],
    reference: &dyn Fn(f64, &AnyRobotController) -> AnyReference,
    seconds: f64,
    settle: f64,
    stop: Option<(f64, usize)>,
) -> (Flight, AnyRobotController) {
    let mut c = AnyRobotController::new(robot, q0, config, DT).unwrap();
    let mut plant = AerialPlant::new(Arc::clone(robot), q0).unwrap();
    let mut out = Flight {
        thrusts_within_limits: true,
        ..Flight::default()
    };
    let steps = (seconds / DT).round() as usize;
    let mut thrusts = vec![0.0; robot.rotors.len()];
    for k in 0..steps {
        let t = k as f64 * DT;
        if let Some((ts, j)) = stop
            && (t - ts).abs() < DT / 2.0
        {
            c.stop_rotor(j).unwrap();
        }
        let r = reference(t, &c);
        let (q, qd) = (plant.q().clone(), plant.qd().clone());
        c.step(q.as_slice(), qd.as_slice(), &r);
        thrusts.copy_from_slice(c.thrusts());
        for (j, (f, spec)) in thrusts.iter().zip(robot.rotors.rotors()).enumerate() {
            let (lo, hi) = c.allocator().limits(j);
            out.thrusts_within_limits &=
                *f >= spec.thrust_min.max(lo) - 1e-12 && *f <= spec.thrust_max.min(hi) + 1e-12;
        }
        let tilt = q[4].abs().max(q[5].abs());
        out.max_tilt = out.max_tilt.max(tilt);
        if t >= settle {
            let e = (r.q.fixed_rows::<3>(0) - q.fixed_rows::<3>(0)).norm();
            out.position_error = out.position_error.max(e);
            let mut att: f64 = wrap_angle(r.q[3] - q[3]).abs();
            if c.outer_loop() == OuterLoop::Wrench {
                att = att.max((r.q[4] - q[4]).abs()).max((r.q[5] - q[5]).abs());
            } else {
                att = att.max(q[4].abs()).max(q[5].abs());
            }
            out.attitude_error = out.attitude_error.max(att);
            out.tilt_after = out.tilt_after.max(tilt);
            for i in 6..q.len() {
                out.joint_error = out.joint_error.max((r.q[i] - q[i]).abs());
            }
        }
        plant
            .step(
                &AerialInput {
                    thrusts: &thrusts,
                    joints: c.joint_efforts(),
                    external: None,
                    base_wrench: None,
                },
                DT,
            )
            .unwrap();
    }
    out.end = plant.q().fixed_rows::<3>(0).into_owned();
    (out, c)
}

fn hover_at(c: &AnyRobotController) -> AnyReference {
    c.hover_reference(Vector3::new(0.0, 0.0, 2.0), 0.0)
}

/// The hover reference of `robot` (the arm at its home) at 2 m.
fn home_of(robot: &Arc<AerialRobot>) -> AnyReference {
    let nv = robot.model.nv();
    let probe =
        AnyRobotController::new(robot, &vec![0.0; nv], &AnyRobotConfig::default(), DT).unwrap();
    hover_at(&probe)
}

#[test]
fn the_base_wrench_map_is_the_inverse_of_the_plants() {
    // The plant's generalized forces of a base wrench (J_b^T through the model) equal the
    // controller's map of it, at a tilted state of every robot.
    for robot in [hexarm(), hexarm_tilted(), paper()] {
        let nv = robot.model.nv();
        let mut q = vec![0.1; nv];
        q[3] = 0.7;
        q[4] = -0.4;
        q[5] = 0.3;
        let mut plant = AerialPlant::new(Arc::clone(&robot), &q).unwrap();
        plant.set_state(&q, &vec![0.2; nv]).unwrap();
        let w = Vector6::new(0.3, -0.7, 15.0, 0.2, -0.1, 0.05);
        let thrusts = vec![0.0; robot.rotors.len()];
        let joints = vec![0.0; nv - 6];
        let tau = plant
            .generalized_forces(&AerialInput {
                thrusts: &thrusts,
                joints: &joints,
                external: None,
                base_wrench: Some(&w),
            })
            .unwrap()
            .clone();
        let trig = EulerTrig::new(q[3], q[4], q[5]);
        let ours = generalized_of_wrench(&trig, &trig.rotation(), &w);
        for i in 0..6 {
            assert!(
                (ours[i] - tau[i]).abs() < 1e-12,
                "{}: {i}",
                robot.model.name()
            );
        }
    }
}

#[test]
fn the_outer_loop_is_chosen_from_the_effectiveness_matrix() {
    let nv = |r: &Arc<AerialRobot>| vec![0.0; r.model.nv()];
    for (robot, expected) in [
        (hexarm(), OuterLoop::Cascade),
        (hexarm_tilted(), OuterLoop::Wrench),
        (paper(), OuterLoop::Cascade),
    ] {
        let c =
            AnyRobotController::new(&robot, &nv(&robot), &AnyRobotConfig::default(), DT).unwrap();
        assert_eq!(c.outer_loop(), expected, "{}", robot.model.name());
        // The nominal mass on x, y, z is the robot's total.
        for i in 0..3 {
            assert!((c.nominal_inertia()[i] - robot.total_mass()).abs() < 1e-9);
        }
    }
    // The paper robot's home is its hover configuration: the arm hanging down.
    let p = paper();
    let c = AnyRobotController::new(&p, &nv(&p), &AnyRobotConfig::default(), DT).unwrap();
    assert!(
        (c.home()[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-3,
        "{:?}",
        c.home()
    );
}

#[test]
fn every_robot_holds_a_hover_from_an_offset() {
    for (label, robot) in [
        ("hexarm", hexarm()),
        ("hexarm_tilted", hexarm_tilted()),
        ("paper", paper()),
    ] {
        let q0 = offset_start(&home_of(&robot));
        let (f, _) = fly(&robot, &q0, &|_, c| hover_at(c), 4.0, 3.0, None);
        eprintln!("analytic hover {label}: {f:?}");
        assert!(f.position_error < 0.01, "{label}: {f:?}");
        assert!(f.attitude_error < 0.01, "{label}: {f:?}");
        assert!(f.joint_error < 0.01, "{label}: {f:?}");
        assert!(f.thrusts_within_limits);
    }
}

/// The same hover from the same offset with the full model in the inner loop
/// (`Nominal::Full`): every robot holds it, its thrusts within their limits. Bounds about five
/// times the measured (docs/control.md: 0.19 mm, 7.6e-5 rad and 1.5e-5 at most; the tilted
/// hexarm's attitude 2.5e-10 rad and joints 4.6e-9, where the diagonal nominal leaves 3.5e-7
/// rad and 2.6e-6).
#[test]
fn every_robot_holds_a_hover_from_an_offset_with_the_full_model() {
    let config = AnyRobotConfig {
        inertia: Nominal::Full,
        ..AnyRobotConfig::default()
    };
    for (label, robot) in [
        ("hexarm", hexarm()),
        ("hexarm_tilted", hexarm_tilted()),
        ("paper", paper()),
    ] {
        let q0 = offset_start(&home_of(&robot));
        let (f, _) = fly_with(&config, &robot, &q0, &|_, c| hover_at(c), 4.0, 3.0, None);
        eprintln!("analytic hover, full M, {label}: {f:?}");
        assert!(f.position_error < 1e-3, "{label}: {f:?}");
        assert!(f.attitude_error < 4e-4, "{label}: {f:?}");
        assert!(f.joint_error < 1e-4, "{label}: {f:?}");
        if label == "hexarm_tilted" {
            // Fully actuated, nothing coupled left to the observer: the attitude and the
            // joints settle far closer than with the diagonal nominal.
            assert!(f.attitude_error < 1e-8 && f.joint_error < 1e-7, "{f:?}");
        }
        assert!(f.thrusts_within_limits);
    }
}

/// A minimum-jerk move of `distance` along y from t = 0.5 s over `duration` s.
fn sideways(t: f64, distance: f64, duration: f64, c: &AnyRobotController) -> AnyReference {
    let mut r = hover_at(c);
    let s = ((t - 0.5) / duration).clamp(0.0, 1.0);
    let p = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
    let v = (30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4)) / duration;
    let a = (60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3)) / duration.powi(2);
    r.q[1] = distance * p;
    if s > 0.0 && s < 1.0 {
        r.qd[1] = distance * v;
        r.qdd[1] = distance * a;
    }
    r
}

#[test]
fn the_fully_actuated_hexarm_translates_level_where_the_plain_one_tilts() {
    let reference = |t: f64, c: &AnyRobotController| sideways(t, 0.5, 2.0, c);
    let tilted = hexarm_tilted();
    let q0: Vec<f64> = home_of(&tilted).q.iter().copied().collect();
    let (f, _) = fly(&tilted, &q0, &reference, 4.0, 3.5, None);
    eprintln!("analytic tilted translation: {f:?}");
    assert!(f.max_tilt < 0.02, "{f:?}");
    assert!((f.end.y - 0.5).abs() < 0.01, "{f:?}");

    let plain = hexarm();
    let q0: Vec<f64> = home_of(&plain).q.iter().copied().collect();
    let (f, _) = fly(&plain, &q0, &reference, 4.0, 3.5, None);
    eprintln!("analytic plain translation: {f:?}");
    assert!(f.max_tilt > 0.05, "{f:?}");
    assert!((f.end.y - 0.5).abs() < 0.01, "{f:?}");
}

/// Rotor 1 stops 0.3 s into the recovery from an offset (the attitude loops busy): the
/// five others keep roll, pitch and thrust (the plain hexarm's lost axes stay force x and y;
/// yaw survives at hover), the stopped rotor's thrust is 0 from then on and no thrust leaves
/// its limits.
#[test]
fn the_hexarm_holds_its_attitude_with_a_rotor_stopped() {
    let robot = hexarm();
    let q0 = offset_start(&home_of(&robot));
    let (f, c) = fly(&robot, &q0, &|_, c| hover_at(c), 4.0, 3.0, Some((0.3, 0)));
    eprintln!(
        "analytic rotor stopped: {f:?}, lost {:?}, thrusts {:?}",
        c.allocator().lost(),
        c.thrusts()
    );
    assert!(f.thrusts_within_limits, "{f:?}");
    assert_eq!(c.thrusts()[0], 0.0);
    assert_eq!(
        c.allocator().lost(),
        [true, true, false, false, false, false]
    );
    // Roll and pitch: within 0.1 rad throughout, 0.01 rad after 3 s. Yaw, served last, is
    // left short while the four running rotors (rotor 4, opposite the stopped one, idles too)
    // are busy: within 0.1 rad after 3 s (measured 0.040).
    assert!(f.max_tilt < 0.1, "{f:?}");
    assert!(f.tilt_after < 0.01, "{f:?}");
    assert!(f.attitude_error < 0.1, "{f:?}");
    assert!(f.position_error < 0.01, "{f:?}");
}

#[test]
fn gains_keyed_by_coordinate_set_those_coordinates_and_a_foreign_name_is_refused() {
    use uam_control::any_robot::NamedBandwidths;
    let named =
        |e: &[(&str, f64)]| NamedBandwidths(e.iter().map(|(n, v)| (n.to_string(), *v)).collect());
    let robot = hexarm();
    let home = home_of(&robot);
    let q0: Vec<f64> = home.q.iter().copied().collect();
    let config = AnyRobotConfig {
        loop_by_name: named(&[("z", 6.0), ("joints", 12.0), ("elbow", 8.0)]),
        observer_by_name: named(&[("attitude", 30.0), ("phi", 35.0)]),
        damping: 0.8,
        ..AnyRobotConfig::default()
    };
    let c = AnyRobotController::new(&robot, &q0, &config, DT).unwrap();
    let names = robot.model.coordinates().names();
    let (w, g) = c.bandwidths();
    let (kp, kd) = c.gains();
    let m = c.nominal_inertia();
    for (i, n) in names.iter().enumerate() {
        let want_w = match n.as_str() {
            "x" | "y" => 3.0,
            "z" => 6.0,
            "psi" | "theta" | "phi" => 15.0,
            "elbow" => 8.0,
            _ => 12.0,
        };
        let want_g = match n.as_str() {
            "x" | "y" | "z" => 25.0,
            "phi" => 35.0,
            "psi" | "theta" => 30.0,
            _ => 40.0,
        };
        assert_eq!((w[i], g[i]), (want_w, want_g), "{n}");
        assert!(
            (kp[i] - m[i] * want_w * want_w).abs() <= 1e-12 * kp[i],
            "{n}"
        );
        assert!(
            (kd[i] - 2.0 * 0.8 * m[i] * want_w).abs() <= 1e-12 * kd[i],
            "{n}"
        );
    }
    // The paper robot's joint names on the hexarm: refused, naming the coordinate.
    let foreign = AnyRobotConfig {
        loop_by_name: named(&[("joint_1", 6.0)]),
        ..AnyRobotConfig::default()
    };
    let e = AnyRobotController::new(&robot, &q0, &foreign, DT)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("loop_bandwidth.joint_1")
            && e.contains("robot `hexarm` has no coordinate `joint_1`"),
        "{e}"
    );
    // A faster z loop closes a 5 cm altitude offset faster: after 0.4 s the error left is
    // exp(-w t)(1 + w t) of it (critical damping), 66 % at w = 3 and 31 % at w = 6.
    let mut start = q0.clone();
    start[2] += 0.05;
    let z_left = |config: &AnyRobotConfig| {
        let r = home.clone();
        let (f, _) = fly_with(config, &robot, &start, &|_, _| r.clone(), 0.4005, 0.4, None);
        f.position_error
    };
    let slow = z_left(&AnyRobotConfig::default());
    let fast = z_left(&AnyRobotConfig {
        loop_by_name: named(&[("z", 6.0)]),
        ..AnyRobotConfig::default()
    });
    // The second-order response of the critically damped loop, the observer holding the
    // rest: measured 0.662 and 0.307 of the offset.
    for (left, w) in [(slow, 3.0), (fast, 6.0)] {
        let theory = (-w * 0.4_f64).exp() * (1.0 + w * 0.4);
        assert!(
            (left / 0.05 - theory).abs() < 0.02,
            "w_z = {w}: {:.4} of the offset left after 0.4 s, the loop's own {theory:.4}",
            left / 0.05
        );
    }
}

fn fuzzy() -> AnyRobotConfig {
    AnyRobotConfig {
        outer: uam_control::any_robot::OuterLaw::Fuzzy,
        ..AnyRobotConfig::default()
    }
}

/// DOb-FLC for any robot (`OuterLaw::Fuzzy`) holds the same hover from the same offset as
/// DOb-PD, within the same bounds, its thrusts within their limits.
#[test]
fn dob_flc_holds_every_robot_in_a_hover_from_an_offset() {
    for (label, robot) in [
        ("hexarm", hexarm()),
        ("hexarm_tilted", hexarm_tilted()),
        ("paper", paper()),
    ] {
        let q0 = offset_start(&home_of(&robot));
        let (f, c) = fly_with(&fuzzy(), &robot, &q0, &|_, c| hover_at(c), 4.0, 3.0, None);
        eprintln!("analytic hover, dob-flc, {label}: {f:?}");
        assert_eq!(c.kind(), "dob-flc");
        assert!(f.position_error < 0.01, "{label}: {f:?}");
        assert!(f.attitude_error < 0.01, "{label}: {f:?}");
        assert!(f.joint_error < 0.01, "{label}: {f:?}");
        assert!(f.thrusts_within_limits);
    }
}

/// About zero error DOb-FLC is DOb-PD of the same bandwidths: a 1 cm altitude offset closes
/// as the critically damped loop's `exp(-w t)(1 + w t)` (as DOb-PD's does, to 2 % of the
/// offset; from 5 cm the rule base's nonlinearity already leaves 0.689 of it after 0.4 s
/// where the linear loop leaves 0.663); a 1 m step sideways, far from zero, asks no more than the fuzzy loop's largest
/// acceleration (4 m/s^2 by default) where DOb-PD asks `w^2 e = 9 m/s^2`, and both arrive.
#[test]
fn dob_flc_is_dob_pd_near_zero_error_and_bounded_far_from_it() {
    let robot = hexarm();
    let home = home_of(&robot);
    let q0: Vec<f64> = home.q.iter().copied().collect();
    let mut start = q0.clone();
    start[2] += 0.01;
    let r = home.clone();
    let (pd, _) = fly_with(
        &AnyRobotConfig::default(),
        &robot,
        &start,
        &|_, _| r.clone(),
        0.4005,
        0.4,
        None,
    );
    let (flc, _) = fly_with(
        &fuzzy(),
        &robot,
        &start,
        &|_, _| r.clone(),
        0.4005,
        0.4,
        None,
    );
    let theory = (-3.0 * 0.4_f64).exp() * (1.0 + 3.0 * 0.4);
    eprintln!(
        "z offset left after 0.4 s: pd {:.4}, flc {:.4}, theory {theory:.4}",
        pd.position_error / 0.01,
        flc.position_error / 0.01
    );
    assert!((flc.position_error / 0.01 - theory).abs() < 0.02);
    assert!((flc.position_error - pd.position_error).abs() < 0.02 * 0.01);

    // The step: the largest |a_y| each law asks over the first second, and where it ends.
    let mut target = home.clone();
    target.q[1] = 1.0;
    let largest_ay = |config: &AnyRobotConfig| {
        let mut c = AnyRobotController::new(&robot, &q0, config, DT).unwrap();
        let mut plant = AerialPlant::new(Arc::clone(&robot), &q0).unwrap();
        let mut thrusts = vec![0.0; robot.rotors.len()];
        let mut largest: f64 = 0.0;
        for k in 0..6000 {
            let (q, qd) = (plant.q().clone(), plant.qd().clone());
            c.step(q.as_slice(), qd.as_slice(), &target);
            if k < 1000 {
                largest = largest.max(c.reference_acceleration()[1].abs());
            }
            thrusts.copy_from_slice(c.thrusts());
            plant
                .step(
                    &AerialInput {
                        thrusts: &thrusts,
                        joints: c.joint_efforts(),
                        external: None,
                        base_wrench: None,
                    },
                    DT,
                )
                .unwrap();
        }
        (largest, plant.q()[1])
    };
    let (pd_a, pd_y) = largest_ay(&AnyRobotConfig::default());
    let (flc_a, flc_y) = largest_ay(&fuzzy());
    eprintln!("1 m step: pd asks {pd_a:.3} m/s^2, ends at {pd_y:.4} m; flc {flc_a:.3}, {flc_y:.4}");
    assert!((pd_a - 9.0).abs() < 1e-6, "{pd_a}");
    assert!(flc_a <= 4.0 + 1e-9 && flc_a > 3.0, "{flc_a}");
    assert!((pd_y - 1.0).abs() < 0.02 && (flc_y - 1.0).abs() < 0.02);
}

/// DOb-FLC's largest accelerations by name: set per coordinate, a name the robot lacks
/// refused, naming it.
#[test]
fn dob_flc_takes_its_largest_accelerations_by_name() {
    use uam_control::any_robot::NamedBandwidths;
    let robot = hexarm();
    let q0: Vec<f64> = home_of(&robot).q.iter().copied().collect();
    let config = AnyRobotConfig {
        max_acceleration_by_name: NamedBandwidths(vec![
            ("position".into(), 2.0),
            ("elbow".into(), 30.0),
        ]),
        ..fuzzy()
    };
    let c = AnyRobotController::new(&robot, &q0, &config, DT).unwrap();
    let f = c.fuzzy_loops().unwrap();
    for (i, n) in robot.model.coordinates().names().iter().enumerate() {
        let want = match n.as_str() {
            "x" | "y" | "z" => 2.0,
            "psi" | "theta" | "phi" => 80.0,
            "elbow" => 30.0,
            _ => 60.0,
        };
        assert!((f.max_acceleration(i) - want).abs() < 1e-12, "{n}");
    }
    let bad = AnyRobotConfig {
        max_acceleration_by_name: NamedBandwidths(vec![("joint_2".into(), 30.0)]),
        ..fuzzy()
    };
    let e = AnyRobotController::new(&robot, &q0, &bad, DT)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("max_acceleration.joint_2") && e.contains("has no coordinate `joint_2`"),
        "{e}"
    );
    // DOb-PD does not read them.
    let pd = AnyRobotController::new(&robot, &q0, &AnyRobotConfig::default(), DT).unwrap();
    assert!(pd.fuzzy_loops().is_none());
    assert_eq!(pd.kind(), "dob-pd");
}
