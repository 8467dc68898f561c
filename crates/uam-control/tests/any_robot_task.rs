//! DOb-Task for any robot (`uam_control::any_robot::task_space`, `OuterLaw::Task`) on the
//! generic analytic plant (`AerialPlant`, RK4 at 1 kHz, the controller at the same rate on the
//! true state): the null-space posture does not move the tool; the tool tracks a 10 cm circle
//! on the hexarm (under-actuated), the tilted hexarm (fully actuated) and the paper robot
//! through the generic path, no joint ever leaving its URDF range; a joint at its limit is
//! held there while the other coordinates do the task.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{DVector, Rotation3, Vector3, Vector6};
use uam_control::any_robot::{
    AnyReference, AnyRobotConfig, AnyRobotController, Nominal, OuterLaw, OuterLoop, TaskOptions,
};
use uam_model::aerial_plant::{AerialInput, AerialPlant};
use uam_model::aerial_robot::AerialRobot;
use uam_model::multibody::{
    forward_kinematics, forward_velocities, frame_placement, frame_velocity,
};

const DT: f64 = 1e-3;

fn robot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot")
}

/// The robots and their tool frames.
fn robots() -> [(&'static str, Arc<AerialRobot>, &'static str); 3] {
    let d = robot_dir();
    let urdf = d.join("hexarm.urdf");
    [
        (
            "hexarm",
            Arc::new(AerialRobot::load(&urdf, None).unwrap()),
            "tool_frame",
        ),
        (
            "hexarm_tilted",
            Arc::new(AerialRobot::load(&urdf, Some(&d.join("hexarm_tilted.toml"))).unwrap()),
            "tool_frame",
        ),
        (
            "paper",
            Arc::new(AerialRobot::load(&d.join("aerial_manipulator.urdf"), None).unwrap()),
            "end_effector",
        ),
    ]
}

fn task_config(robot: &AerialRobot, frame: &str, posture: bool) -> AnyRobotConfig {
    let frame = robot.model.frame_index(frame).unwrap();
    AnyRobotConfig {
        outer: OuterLaw::Task(TaskOptions {
            posture,
            ..TaskOptions::new(frame)
        }),
        ..AnyRobotConfig::default()
    }
}

/// The hover reference at 2 m, the arm at its home.
fn home_of(robot: &AerialRobot) -> AnyReference {
    let nv = robot.model.nv();
    let probe =
        AnyRobotController::new(robot, &vec![0.0; nv], &AnyRobotConfig::default(), DT).unwrap();
    probe.hover_reference(Vector3::new(0.0, 0.0, 2.0), 0.0)
}

/// A horizontal circle of radius `radius` (m), `lap` s a lap, from `start` s, its phase rate
/// rising over a 4 s ramp (smoothstep); the body's reference goes round it with the arm at
/// its home, so the tool's reference (its FK) goes round the same circle, its orientation held.
fn circle(home: &AnyReference, t: f64, radius: f64, lap: f64, start: f64) -> AnyReference {
    let ramp = 4.0;
    let w = 2.0 * std::f64::consts::PI / lap;
    let tau = t - start;
    let (s, sd, sdd) = if tau <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if tau < ramp {
        let u = tau / ramp;
        (
            w * ramp * (u.powi(3) - 0.5 * u.powi(4)),
            w * (3.0 * u * u - 2.0 * u.powi(3)),
            w * (6.0 * u - 6.0 * u * u) / ramp,
        )
    } else {
        (w * (0.5 * ramp + tau - ramp), w, 0.0)
    };
    let mut r = home.clone();
    r.q[0] += radius * (s.cos() - 1.0);
    r.q[1] += radius * s.sin();
    r.qd[0] = -radius * s.sin() * sd;
    r.qd[1] = radius * s.cos() * sd;
    r.qdd[0] = -radius * (s.cos() * sd * sd + s.sin() * sdd);
    r.qdd[1] = radius * (-s.sin() * sd * sd + s.cos() * sdd);
    r
}

/// What a circle flight saw.
#[derive(Debug, Default)]
struct Tracking {
    /// Tool position and orientation (`|Log(R_r R^T)|`) RMS from `start` on (m, rad).
    position_rms: f64,
    orientation_rms: f64,
    /// Largest tool position error from `start` on (m).
    position_max: f64,
    /// Largest |roll| or |pitch| (rad).
    max_tilt: f64,
    /// Every joint within its URDF range at every step.
    joints_within_limits: bool,
    /// The least distance of any joint to its nearest limit over the flight (rad or m).
    closest_to_limit: f64,
    /// Steps at which the task law clamped a joint.
    clamped_steps: usize,
    /// How far the reference went along x (m; a full lap returns to 0, half a lap -0.2).
    reference_x_min: f64,
}

/// Flies `robot` with `config` round the circle (`radius`, `lap`) from 3 s of hover on, for
/// `seconds`, and measures the tool against its reference from the circle's start on.
fn fly_circle(
    robot: &Arc<AerialRobot>,
    frame: &str,
    config: &AnyRobotConfig,
    radius: f64,
    lap: f64,
    seconds: f64,
) -> Tracking {
    let model = &robot.model;
    let frame = model.frame_index(frame).unwrap();
    let home = home_of(robot);
    let q0: Vec<f64> = home.q.iter().copied().collect();
    let mut c = AnyRobotController::new(robot, &q0, config, DT).unwrap();
    let mut plant = AerialPlant::new(Arc::clone(robot), &q0).unwrap();
    let mut data = model.data();
    let start = 3.0;
    let mut out = Tracking {
        joints_within_limits: true,
        closest_to_limit: f64::INFINITY,
        ..Tracking::default()
    };
    let (mut sum_p, mut sum_o, mut n) = (0.0, 0.0, 0usize);
    let steps = (seconds / DT).round() as usize;
    let mut thrusts = vec![0.0; robot.rotors.len()];
    for k in 0..steps {
        let t = k as f64 * DT;
        let r = circle(&home, t, radius, lap, start);
        let (q, qd) = (plant.q().clone(), plant.qd().clone());
        for (i, l) in model.limits().iter().enumerate().skip(6) {
            if let Some(l) = l {
                out.joints_within_limits &= l.contains(q[i], 0.0);
                out.closest_to_limit = out.closest_to_limit.min(q[i] - l.lower).min(l.upper - q[i]);
            }
        }
        out.max_tilt = out.max_tilt.max(q[4].abs()).max(q[5].abs());
        out.reference_x_min = out.reference_x_min.min(r.q[0]);
        if t >= start {
            forward_kinematics(model, &mut data, r.q.as_slice());
            let goal = frame_placement(model, &data, frame);
            forward_kinematics(model, &mut data, q.as_slice());
            let now = frame_placement(model, &data, frame);
            let ep = (goal.p - now.p).norm();
            let eo = Rotation3::from_matrix_unchecked(goal.r * now.r.transpose()).angle();
            sum_p += ep * ep;
            sum_o += eo * eo;
            n += 1;
            out.position_max = out.position_max.max(ep);
        }
        c.step(q.as_slice(), qd.as_slice(), &r);
        if c.task_report().is_some_and(|t| t.clamped > 0) {
            out.clamped_steps += 1;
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
    out.position_rms = (sum_p / n as f64).sqrt();
    out.orientation_rms = (sum_o / n as f64).sqrt();
    out
}

/// The tool's twist (m/s, rad/s; world frame) at `q` and coordinate rates `v`, by the
/// recursive velocity pass (not the Jacobian's code): `J(q) v`.
fn tool_twist(robot: &AerialRobot, frame: usize, q: &[f64], v: &[f64]) -> Vector6<f64> {
    let mut data = robot.model.data();
    forward_velocities(&robot.model, &mut data, q, v);
    let (lin, ang) = frame_velocity(&robot.model, &data, frame);
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

/// One step from the same state, with and without the posture: on the tilted hexarm (9 free
/// coordinates, rank 6: a null space of three) the accelerations differ (the posture acts:
/// the arm starts 0.15 away from its home, the extension 0.015), and the difference gives the
/// tool no acceleration, `J (a_with - a_without) = 0` to 1e-9, computed by the recursive
/// velocity pass (not the Jacobian's code). The state is one the plant reached flying the
/// circle, the arm then pushed off its home. On the plain hexarm (under-actuated) the posture
/// has no room (see below) and changes nothing.
#[test]
fn the_null_space_posture_does_not_move_the_tool() {
    for (label, robot, frame_name) in robots().into_iter().take(2) {
        let frame = robot.model.frame_index(frame_name).unwrap();
        let home = home_of(&robot);
        let q0: Vec<f64> = home.q.iter().copied().collect();
        // Fly 4 s of the circle for a moving, tilted state.
        let with = task_config(&robot, frame_name, true);
        let mut c = AnyRobotController::new(&robot, &q0, &with, DT).unwrap();
        let mut plant = AerialPlant::new(Arc::clone(&robot), &q0).unwrap();
        let mut thrusts = vec![0.0; robot.rotors.len()];
        for k in 0..4000 {
            let r = circle(&home, k as f64 * DT, 0.1, 5.0, 1.0);
            c.step(plant.q().as_slice(), plant.qd().as_slice(), &r);
            thrusts.copy_from_slice(c.thrusts());
            let input = AerialInput {
                thrusts: &thrusts,
                joints: c.joint_efforts(),
                external: None,
                base_wrench: None,
            };
            plant.step(&input, DT).unwrap();
        }
        let mut q: Vec<f64> = plant.q().iter().copied().collect();
        let qd: Vec<f64> = plant.qd().iter().copied().collect();
        for (j, x) in q[6..].iter_mut().enumerate() {
            *x += if j % 2 == 0 { 0.15 } else { -0.15 } * if j == 2 { 0.1 } else { 1.0 };
        }
        let r = circle(&home, 4.0, 0.1, 5.0, 1.0);
        // Each controller's commanded accelerations, and the plant's generalized force under
        // its outputs at this state.
        let mut probe = AerialPlant::new(Arc::clone(&robot), &q).unwrap();
        probe.set_state(&q, &qd).unwrap();
        let mut accelerations = |posture: bool| -> (DVector<f64>, DVector<f64>) {
            let mut c =
                AnyRobotController::new(&robot, &q0, &task_config(&robot, frame_name, posture), DT)
                    .unwrap();
            c.step(&q, &qd, &r);
            let thrusts = c.thrusts().to_vec();
            let input = AerialInput {
                thrusts: &thrusts,
                joints: c.joint_efforts(),
                external: None,
                base_wrench: None,
            };
            let tau = probe.generalized_forces(&input).unwrap().clone();
            (c.reference_acceleration().clone(), tau)
        };
        let ((a_on, tau_on), (a_off, tau_off)) = (accelerations(true), accelerations(false));
        // What the plant does with them: the true accelerations differ by M^-1 (tau_on -
        // tau_off) (the same state's bias forces cancel), through the inner loop's diagonal
        // nominal inertia and observer, and, under-actuated, the cascade's tilt: not zero at
        // the tool, reported.
        let mut data = robot.model.data();
        let m = uam_model::multibody::crba(&robot.model, &mut data, &q).clone();
        let realized = m.cholesky().unwrap().solve(&(tau_on - tau_off));
        let realized_effect = tool_twist(&robot, frame, &q, realized.as_slice());
        let law = c.task_law().unwrap();
        let mut d = a_on - a_off;
        for i in 0..d.len() {
            if !law.is_free(i) {
                d[i] = 0.0;
            }
        }
        let effect = tool_twist(&robot, frame, &q, d.as_slice());
        eprintln!(
            "{label}: rank {}, posture's accelerations {:.3e}, their tool acceleration {:.3e}; \
             on the plant: accelerations {:.3e}, tool acceleration {:.3e}",
            c.task_report().unwrap().rank,
            d.norm(),
            effect.norm(),
            realized.norm(),
            realized_effect.norm()
        );
        if label == "hexarm" {
            // The cascade's base x and y are left out of the null space (they move only as
            // fast as the body tilts): the five others (z, yaw, the three joints) have rank 5
            // at a tilted state, so the posture has no room and changes nothing.
            assert!(d.norm() < 1e-9, "{label}: {d}");
        } else {
            assert!(d.norm() > 0.1, "{label}: the posture did nothing: {d}");
        }
        assert!(effect.norm() < 1e-9, "{label}: {effect}");
        assert_eq!(
            c.outer_loop() == OuterLoop::Wrench,
            label == "hexarm_tilted"
        );
    }
}

/// With the full model in the inner loop (`Nominal::Full`, `tau = M(q) a + C q_dot + G +
/// d_hat`) the plant realizes the posture's null-space structure within the step: from the
/// state of the test above on the tilted hexarm (the fast circle's 4 s flown with the full
/// model, the arm pushed 0.1 rad off its home), the base's angular rates set to 0, one step of each controller (with and without
/// the posture, fresh, so the observer's residual is its start, 0), the plant's true
/// accelerations (`M^-1` times the difference of the generalized forces `AerialPlant` applies
/// under each controller's thrusts and efforts, the rotors' effectiveness and gyroscopic torque
/// included) give the tool no acceleration (1e-9, by the recursive velocity pass), where the
/// diagonal nominal's give it tens of m/s^2, and each is the controller's commanded
/// acceleration (1e-9). The allocation is interior, every axis met, in both. The base rates
/// are zeroed because the controller does not model the rotors' gyroscopic torque
/// `-omega_b x h` (the observer takes it up over its bandwidth): where the thrusts differ, so
/// does `h`, and at the flight's own rates that gives the tool 4.5e-9 m/s^2 (printed).
#[test]
fn with_the_full_mass_matrix_the_plant_keeps_the_posture_off_the_tool() {
    let (_, robot, frame_name) = robots().into_iter().nth(1).unwrap();
    let frame = robot.model.frame_index(frame_name).unwrap();
    let home = home_of(&robot);
    let q0: Vec<f64> = home.q.iter().copied().collect();
    let full = |posture: bool| AnyRobotConfig {
        inertia: Nominal::Full,
        ..task_config(&robot, frame_name, posture)
    };
    let mut c = AnyRobotController::new(&robot, &q0, &full(true), DT).unwrap();
    let mut plant = AerialPlant::new(Arc::clone(&robot), &q0).unwrap();
    let mut thrusts = vec![0.0; robot.rotors.len()];
    for k in 0..4000 {
        let r = circle(&home, k as f64 * DT, 0.1, 5.0, 1.0);
        c.step(plant.q().as_slice(), plant.qd().as_slice(), &r);
        thrusts.copy_from_slice(c.thrusts());
        let input = AerialInput {
            thrusts: &thrusts,
            joints: c.joint_efforts(),
            external: None,
            base_wrench: None,
        };
        plant.step(&input, DT).unwrap();
    }
    let mut q: Vec<f64> = plant.q().iter().copied().collect();
    let flying_qd: Vec<f64> = plant.qd().iter().copied().collect();
    // 0.1 rad (0.01 m on the extension) off: at the test above's 0.15 the posture's force
    // saturates two rotors.
    for (j, x) in q[6..].iter_mut().enumerate() {
        *x += if j % 2 == 0 { 0.1 } else { -0.1 } * if j == 2 { 0.1 } else { 1.0 };
    }
    let r = circle(&home, 4.0, 0.1, 5.0, 1.0);
    let mut data = robot.model.data();
    let m = uam_model::multibody::crba(&robot.model, &mut data, &q).clone();
    let cholesky = m.cholesky().unwrap();
    // One step of a fresh controller at (q, qd): its commanded accelerations, the plant's
    // generalized force under its outputs, and what the allocation did.
    let one_step = |config: &AnyRobotConfig, qd: &[f64]| {
        let mut c = AnyRobotController::new(&robot, &q0, config, DT).unwrap();
        let report = c.step(&q, qd, &r);
        let thrusts = c.thrusts().to_vec();
        let input = AerialInput {
            thrusts: &thrusts,
            joints: c.joint_efforts(),
            external: None,
            base_wrench: None,
        };
        let mut probe = AerialPlant::new(Arc::clone(&robot), &q).unwrap();
        probe.set_state(&q, qd).unwrap();
        let tau = probe.generalized_forces(&input).unwrap().clone();
        (c.reference_acceleration().clone(), tau, report)
    };
    let tool_of = |tau_on: &DVector<f64>, tau_off: &DVector<f64>| {
        let realized = cholesky.solve(&(tau_on - tau_off));
        tool_twist(&robot, frame, &q, realized.as_slice()).norm()
    };
    let mut qd = flying_qd.clone();
    qd[3..6].fill(0.0);
    let (a_on, tau_on, report_on) = one_step(&full(true), &qd);
    let (a_off, tau_off, report_off) = one_step(&full(false), &qd);
    for report in [&report_on, &report_off] {
        assert!(report.interior && !report.saturated(), "{report:?}");
    }
    let effect = tool_of(&tau_on, &tau_off);
    // The plant's own accelerations at this state under each controller's outputs.
    let mut with_rates = robot.model.data();
    let nle =
        uam_model::multibody::nonlinear_effects(&robot.model, &mut with_rates, &q, &qd).clone();
    let realized_on = cholesky.solve(&(&tau_on - &nle));
    let realized_off = cholesky.solve(&(&tau_off - &nle));
    let commanded = (&realized_on - &a_on)
        .norm()
        .max((&realized_off - &a_off).norm());
    // The same step with the diagonal nominal, and with the flight's base rates.
    let (_, d_on, _) = one_step(&task_config(&robot, frame_name, true), &qd);
    let (_, d_off, _) = one_step(&task_config(&robot, frame_name, false), &qd);
    let diagonal = tool_of(&d_on, &d_off);
    let (_, g_on, _) = one_step(&full(true), &flying_qd);
    let (_, g_off, _) = one_step(&full(false), &flying_qd);
    let gyroscopic = tool_of(&g_on, &g_off);
    eprintln!(
        "full M: posture's accelerations {:.3e}, the plant's tool acceleration {:.3e} \
         (diagonal nominal {:.3e}; full M at the flight's base rates {:.3e}), plant against \
         commanded {:.3e}",
        (&a_on - &a_off).norm(),
        effect,
        diagonal,
        gyroscopic,
        commanded
    );
    assert!((&a_on - &a_off).norm() > 0.1, "the posture did nothing");
    assert!(effect < 1e-9, "{effect}");
    assert!(commanded < 1e-9, "{commanded}");
    assert!(diagonal > 1.0, "{diagonal}");
}

/// Where the task is feasible (the tilted hexarm: rank 6 on 9 coordinates), the commanded
/// accelerations give the tool the acceleration the law asks for, `J a + J_dot q_dot = a*`,
/// the tool's acceleration computed independently by central differences of its FK along
/// `q(t) = q + q_dot t + a t^2 / 2`, the asked one from the reference's own FK by differences.
#[test]
fn the_commanded_accelerations_give_the_tool_the_asked_acceleration() {
    let (_, robot, frame_name) = robots().into_iter().nth(1).unwrap();
    let model = &robot.model;
    let frame = model.frame_index(frame_name).unwrap();
    let home = home_of(&robot);
    let q0: Vec<f64> = home.q.iter().copied().collect();
    let config = task_config(&robot, frame_name, true);
    let mut c = AnyRobotController::new(&robot, &q0, &config, DT).unwrap();
    let mut q = DVector::from_column_slice(&q0);
    let offsets = [0.01, -0.02, 0.015, 0.05, 0.03, -0.04, 0.1, -0.2, 0.02];
    for (x, o) in q.iter_mut().zip(offsets) {
        *x += o;
    }
    let qd = DVector::from_column_slice(&[0.1, 0.05, -0.02, 0.1, 0.05, -0.08, 0.3, -0.2, 0.01]);
    let mut r = circle(&home, 6.0, 0.1, 5.0, 1.0);
    r.qdd[6] = 0.4;
    c.step(q.as_slice(), qd.as_slice(), &r);
    let a = c.reference_acceleration().clone();
    assert_eq!(c.task_report().unwrap().clamped, 0);
    let p = |x: DVector<f64>| {
        let mut data = model.data();
        forward_kinematics(model, &mut data, x.as_slice());
        frame_placement(model, &data, frame).p
    };
    let h = 1e-4;
    let path = |qa: &DVector<f64>, v: &DVector<f64>, acc: &DVector<f64>, t: f64| {
        qa + v * t + acc * (0.5 * t * t)
    };
    let acc = (p(path(&q, &qd, &a, h)) - 2.0 * p(q.clone()) + p(path(&q, &qd, &a, -h))) / (h * h);
    let vel = (p(path(&q, &qd, &a, h)) - p(path(&q, &qd, &a, -h))) / (2.0 * h);
    let ref_acc = (p(path(&r.q, &r.qd, &r.qdd, h)) - 2.0 * p(r.q.clone())
        + p(path(&r.q, &r.qd, &r.qdd, -h)))
        / (h * h);
    let ref_vel = (p(path(&r.q, &r.qd, &r.qdd, h)) - p(path(&r.q, &r.qd, &r.qdd, -h))) / (2.0 * h);
    let e = p(r.q.clone()) - p(q.clone());
    let (kp, kd) = c.task_law().unwrap().gains();
    for i in 0..3 {
        let want = ref_acc[i] + kd[i] * (ref_vel[i] - vel[i]) + kp[i] * e[i];
        assert!(
            (acc[i] - want).abs() < 1e-3 * (1.0 + want.abs()),
            "row {i}: {} vs {want}",
            acc[i]
        );
    }
    // The orientation rows: the tool's angular acceleration J_w a + J_dot_w q_dot against
    // the law's ask, the angular velocities by the recursive velocity pass at the two ends.
    let w =
        |x: &DVector<f64>, v: &DVector<f64>| tool_twist(&robot, frame, x.as_slice(), v.as_slice());
    let vt = |t: f64| qd.clone() + &a * t;
    let alpha = (w(&path(&q, &qd, &a, h), &vt(h)) - w(&path(&q, &qd, &a, -h), &vt(-h))) / (2.0 * h);
    let rvt = |t: f64| r.qd.clone() + &r.qdd * t;
    let ref_alpha = (w(&path(&r.q, &r.qd, &r.qdd, h), &rvt(h))
        - w(&path(&r.q, &r.qd, &r.qdd, -h), &rvt(-h)))
        / (2.0 * h);
    let e_o = c.task_report().unwrap().error;
    let omega = w(&q, &qd);
    let ref_omega = w(&r.q, &r.qd);
    for i in 3..6 {
        let want = ref_alpha[i] + kd[i] * (ref_omega[i] - omega[i]) + kp[i] * e_o[i];
        assert!(
            (alpha[i] - want).abs() < 1e-4 * (1.0 + want.abs()),
            "row {i}: {} vs {want}",
            alpha[i]
        );
    }
}

/// The extension (a prismatic joint, 0 to 0.10 m) at 0.099 m moving out at 0.05 m/s, past
/// its shrunk range (margin 5 mm): the law holds it at the bound that pushes it back, and the
/// task is still met by the other coordinates (the tilted hexarm has three to spare): the
/// tool's commanded acceleration equals the one without the limit to 1e-6.
#[test]
fn a_joint_at_its_limit_is_pushed_back_and_the_task_still_met() {
    let (_, robot, frame_name) = robots().into_iter().nth(1).unwrap();
    let frame = robot.model.frame_index(frame_name).unwrap();
    let home = home_of(&robot);
    let q0: Vec<f64> = home.q.iter().copied().collect();
    let mut q = q0.clone();
    q[8] = 0.099;
    let mut qd = vec![0.0; q.len()];
    qd[8] = 0.05;
    let r = home.clone();
    let step = |margin: f64| {
        let mut config = task_config(&robot, frame_name, false);
        if let OuterLaw::Task(t) = &mut config.outer {
            t.limit_margin = margin;
            // A horizon so short that the bounds are far off (no limit in effect).
            if margin == 0.0 {
                t.limit_horizon = 1e-3;
            }
        }
        let mut c = AnyRobotController::new(&robot, &q0, &config, DT).unwrap();
        c.step(&q, &qd, &r);
        (
            c.reference_acceleration().clone(),
            *c.task_report().unwrap(),
        )
    };
    let (limited, report) = step(0.05);
    let (free, free_report) = step(0.0);
    assert_eq!(free_report.clamped, 0);
    assert_eq!(report.clamped, 1);
    // Held at the bound 2 (0.095 - 0.099 - 0.05 T) / T^2 (T = 0.2 s): braking and pulling back.
    let t = 0.2;
    let bound = 2.0 * (0.095 - 0.099 - 0.05 * t) / (t * t);
    assert!((limited[8] - bound).abs() < 1e-12, "{}", limited[8]);
    assert!(free[8] > bound + 0.1, "{} {bound}", free[8]);
    // The same tool acceleration: J a (the bias is the same state's).
    let ja = tool_twist(&robot, frame, &q, limited.as_slice());
    let jf = tool_twist(&robot, frame, &q, free.as_slice());
    assert!((ja - jf).norm() < 1e-6, "{ja} vs {jf}");
}

/// The 10 cm circle of the paper's DOb-Task test (`tests/tests/task_space_control.rs`: radius
/// 0.1 m, 20 s a lap, a 4 s ramp, after 3 s of hover; the paper law's RMS there is 0.082 mm on
/// the closed-form analytic engine) by the task law on each robot, and the same circle 4 times
/// faster (5 s a lap, 12.6 cm/s); the tool's RMS over the circle is within about twice the
/// measured (printed with the joint-space DOb-PD's on the same circle), every joint stays
/// within its URDF range throughout. The fully actuated hexarm translates without tilting, so
/// its tool does not feel the body's tilt: its RMS on the fast circle is below a fifth of the
/// plain hexarm's.
#[test]
fn the_tool_tracks_a_circle_on_every_robot_within_the_joint_limits() {
    let mut fast = Vec::new();
    for (label, robot, frame) in robots() {
        // RMS bounds (m), about twice the measured (docs/control.md).
        let bounds = match label {
            "hexarm" => [1e-3, 15e-3],
            "hexarm_tilted" => [0.1e-3, 2e-3],
            _ => [0.5e-3, 8e-3],
        };
        for (lap, seconds, bound) in [(20.0, 24.0, bounds[0]), (5.0, 12.0, bounds[1])] {
            let config = task_config(&robot, frame, true);
            let f = fly_circle(&robot, frame, &config, 0.1, lap, seconds);
            let joint = fly_circle(&robot, frame, &AnyRobotConfig::default(), 0.1, lap, seconds);
            eprintln!(
                "circle {label}, {lap} s a lap: task {f:?}; joint-space DOb-PD position RMS {:.4} mm, orientation {:.3} mrad",
                joint.position_rms * 1e3,
                joint.orientation_rms * 1e3
            );
            assert!(f.joints_within_limits, "{label}: {f:?}");
            assert!(f.reference_x_min < -0.15, "the circle was flown: {f:?}");
            assert!(f.position_rms < bound, "{label} {lap}: {f:?}");
            if lap == 5.0 {
                fast.push(f.position_rms);
            }
        }
    }
    assert!(fast[1] < 0.2 * fast[0], "{fast:?}");
    // The paper robot with the tilt's swing of the tool in the position error (the default
    // leaves it out): better on this robot, whose arm counters both tilts.
    let (_, paper, frame) = robots().into_iter().nth(2).unwrap();
    let mut config = task_config(&paper, frame, true);
    if let OuterLaw::Task(t) = &mut config.outer {
        t.level_position = false;
    }
    for (lap, seconds, bound) in [(20.0, 24.0, 0.2e-3), (5.0, 12.0, 8e-3)] {
        let f = fly_circle(&paper, frame, &config, 0.1, lap, seconds);
        eprintln!("circle paper, {lap} s a lap, level_position = false: {f:?}");
        assert!(f.joints_within_limits && f.position_rms < bound, "{f:?}");
    }
}

/// The fast circle (5 s a lap) by the task law with the full model in the inner loop
/// (`Nominal::Full`) on every robot: the tool's RMS within about twice the measured
/// (docs/control.md: 6.9, 0.015 and 2.4 mm), every joint within its URDF range. The tilted
/// hexarm's is far below the diagonal nominal's 0.95 mm on the same circle (the test above):
/// fully actuated, the exact model realizes the law's accelerations and little is left to the
/// observer.
#[test]
fn the_tool_tracks_the_fast_circle_on_every_robot_with_the_full_model() {
    for (label, robot, frame) in robots() {
        let bound = match label {
            "hexarm" => 14e-3,
            "hexarm_tilted" => 0.04e-3,
            _ => 5e-3,
        };
        let config = AnyRobotConfig {
            inertia: Nominal::Full,
            ..task_config(&robot, frame, true)
        };
        let f = fly_circle(&robot, frame, &config, 0.1, 5.0, 12.0);
        eprintln!("circle {label}, 5 s a lap, full M: {f:?}");
        assert!(f.joints_within_limits, "{label}: {f:?}");
        assert!(f.reference_x_min < -0.15, "the circle was flown: {f:?}");
        assert!(f.position_rms < bound, "{label}: {f:?}");
    }
}

/// A frame the model does not have is refused by its field, naming the robot.
#[test]
fn a_frame_the_robot_lacks_is_refused() {
    let (_, robot, _) = robots().into_iter().next().unwrap();
    let q0: Vec<f64> = home_of(&robot).q.iter().copied().collect();
    let config = AnyRobotConfig {
        outer: OuterLaw::Task(TaskOptions::new(robot.model.frames().len())),
        ..AnyRobotConfig::default()
    };
    let e = AnyRobotController::new(&robot, &q0, &config, DT)
        .unwrap_err()
        .to_string();
    assert!(e.contains("outer.frame") && e.contains("hexarm"), "{e}");
}
