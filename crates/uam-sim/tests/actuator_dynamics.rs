//! Actuator dynamics in front of either engine ([`ActuatedPlant`]): a rotor's step response
//! has its configured time constants (the analytic first-order step response), the speed
//! limits hold, zero time constants without delay reproduce the bare engine bit for bit, the
//! body feels the thrust, drag and gyroscopic torques of the actual (lagging) speeds, and a
//! command delay shifts the response by exactly its periods.

use std::sync::Arc;

use nalgebra::Vector4;
use uam_model::motor::MotorParams;
use uam_model::servo::ServoParams;
use uam_model::{RobotModel, Vector6, Vector8};
use uam_sim::config::{GripperConfig, PhysicsConfig};
use uam_sim::robot_world::FingerMode;
use uam_sim::{
    ActuatedPlant, ActuatorModel, AnalyticEngine, GripperCommand, Plant, PlantInput, PlantState,
    RapierPlant, RapierSetup, SimError,
};

const DT: f64 = 1e-3;

fn robot() -> Arc<RobotModel> {
    Arc::new(RobotModel::bundled().unwrap())
}

fn q0() -> Vector8 {
    Vector8::from_column_slice(&[0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 1.2708, 0.0])
}

fn analytic(robot: &Arc<RobotModel>) -> AnalyticEngine {
    AnalyticEngine::new(
        robot,
        q0(),
        &[],
        None,
        &GripperConfig::default(),
        GripperCommand::Open,
    )
}

fn rapier(robot: &Arc<RobotModel>) -> RapierPlant {
    RapierPlant::new(RapierSetup {
        robot,
        q0: q0(),
        physics: PhysicsConfig::default(),
        stands: &[],
        payload: None,
        gripper: GripperConfig::default(),
        gripper_command: GripperCommand::Open,
        fingers: FingerMode::Free,
        gravity: true,
    })
    .unwrap()
}

fn model(up: f64, down: f64, speed_max: f64, servo: f64, delay: usize) -> ActuatorModel {
    ActuatorModel {
        motors: MotorParams {
            time_constant_up: up,
            time_constant_down: down,
            speed_max,
        },
        servos: ServoParams {
            time_constant: servo,
        },
        command_delay: delay,
    }
}

/// Hover thrust on every rotor (N), the weight shared equally.
fn hover(robot: &RobotModel) -> f64 {
    robot.total_mass() * robot.gravity / 4.0
}

fn input(u: Vector6) -> PlantInput {
    PlantInput {
        u,
        wind: nalgebra::Vector3::zeros(),
    }
}

fn thrusts(f: [f64; 4], tau: [f64; 2]) -> Vector6 {
    Vector6::from_column_slice(&[f[0], f[1], f[2], f[3], tau[0], tau[1]])
}

fn speeds(s: &PlantState) -> ([f64; 4], [f64; 4]) {
    let r = s.rotor_speeds.expect("rotor speeds after a period");
    (r.commanded, r.actual)
}

/// A thrust step up, then down: the speed covers 1 - 1/e = 63.2 % of its step at t = tau_up
/// (rising) and at t = tau_down (falling), within 2 %, the analytic response of a first-order
/// lag.
#[test]
fn a_rotor_step_response_has_the_configured_time_constants() {
    let robot = robot();
    let (up, down) = (0.03, 0.05);
    let mut p = ActuatedPlant::new(&robot, analytic(&robot), model(up, down, 700.0, 0.0, 0));
    let h = hover(&robot);
    let low = thrusts([h; 4], [0.0; 2]);
    let high = thrusts([h + 1.0; 4], [0.0; 2]);
    let rotor = &robot.rotors.rotors[0];
    let (w_low, w_high) = (rotor.speed(h), rotor.speed(h + 1.0));
    for _ in 0..10 {
        let s = p.step(&input(low), DT).unwrap();
        assert_eq!(speeds(&s).1[0], w_low, "steady on the first command");
    }
    let expected = 1.0 - (-1.0f64).exp();
    let mut at = |u: Vector6, tau: f64, from: f64, to: f64| {
        let n = (tau / DT).round() as usize;
        let mut w = from;
        for _ in 0..n {
            w = speeds(&p.step(&input(u), DT).unwrap()).1[0];
        }
        let share = (w - from) / (to - from);
        assert!(
            (share - expected).abs() <= 0.02 * expected,
            "{share:.5} of the step at t = tau = {tau} s, expected {expected:.5}"
        );
        // settle
        for _ in 0..(10.0 * tau / DT) as usize {
            p.step(&input(u), DT).unwrap();
        }
        println!("step {from:.1} -> {to:.1} rad/s: {share:.6} at tau = {tau} s");
    };
    at(high, up, w_low, w_high);
    at(low, down, w_high, w_low);
}

/// Commands beyond the range: the actual speeds stay within [speed of thrust_min,
/// speed_max], the commanded speed is clamped, and the thrust never exceeds `K_F speed_max^2`.
#[test]
fn speed_limits_hold() {
    let robot = robot();
    let speed_max = 450.0;
    let mut p = ActuatedPlant::new(
        &robot,
        analytic(&robot),
        model(0.03, 0.03, speed_max, 0.0, 0),
    );
    let h = hover(&robot);
    for k in 0..800 {
        let f = if (k / 200) % 2 == 0 { 1e3 } else { -1e3 };
        let s = p.step(&input(thrusts([h + f; 4], [0.0; 2])), DT).unwrap();
        let (cmd, act) = speeds(&s);
        for j in 0..4 {
            let r = &robot.rotors.rotors[j];
            assert!(cmd[j] <= speed_max && cmd[j] >= 0.0, "{cmd:?}");
            assert!(act[j] <= speed_max && act[j] >= 0.0, "{act:?}");
            assert!(s.applied[j] <= r.k_f * speed_max * speed_max * (1.0 + 1e-12));
        }
        if k == 199 {
            assert!(act.iter().all(|w| (w - speed_max).abs() < 0.1), "{act:?}");
        }
        if k == 399 {
            assert!(
                act.iter().all(|w| *w < 1.0),
                "down to thrust_min = 0: {act:?}"
            );
        }
    }
}

/// Inputs that vary every period (thrusts, both joint torques).
fn varying(robot: &RobotModel, k: usize) -> Vector6 {
    let h = hover(robot);
    let t = k as f64 * DT;
    thrusts(
        [
            h + 0.3 * (7.0 * t).sin(),
            h - 0.2 * (5.0 * t).cos(),
            h + 0.1 * (11.0 * t).sin(),
            h + 0.25 * (3.0 * t).sin(),
        ],
        [0.004 * (4.0 * t).sin(), -0.001 * (6.0 * t).cos()],
    )
}

fn same_run(mut a: impl Plant, mut b: impl Plant, robot: &RobotModel, periods: usize) {
    for k in 0..periods {
        let u = varying(robot, k);
        let sa = a.step(&input(u), DT).unwrap();
        let sb = b.step(&input(u), DT).unwrap();
        assert_eq!(sa.truth, sb.truth, "period {k}");
        assert_eq!(sa.applied, sb.applied, "period {k}");
        assert!(sa.rotor_speeds.is_some() && sb.rotor_speeds.is_none());
        let [l1, l2] = robot.arm_limits();
        assert!(sa.truth.qd[6].abs() < l1.velocity && sa.truth.qd[7].abs() < l2.velocity);
    }
}

/// Time constants 0, no delay: the wrapper's run is the bare engine's, bit for bit, on both
/// engines (the joints stay below their speed limits here).
#[test]
fn zero_time_constants_without_delay_reproduce_the_ideal_plant_exactly() {
    let robot = robot();
    let m = model(0.0, 0.0, 1e4, 0.0, 0);
    same_run(
        ActuatedPlant::new(&robot, analytic(&robot), m.clone()),
        analytic(&robot),
        &robot,
        500,
    );
    same_run(
        ActuatedPlant::new(&robot, rapier(&robot), m),
        rapier(&robot),
        &robot,
        100,
    );
}

/// A yaw and roll manoeuvre while the speeds lag: every period, the thrusts the engine applies
/// are `K_F Omega^2` of the actual speeds and its yaw torque `sum -s_j K_M Omega_j^2` (not the
/// commanded thrusts' torque); and the body moves exactly as the bare engine does when fed
/// the thrusts of the analytic lag response, so drag and gyroscopic torques follow the actual
/// speeds too.
#[test]
fn drag_and_gyroscopic_torques_follow_the_actual_speed() {
    let robot = robot();
    let tau = 0.03;
    let mut p = ActuatedPlant::new(&robot, analytic(&robot), model(tau, tau, 700.0, 0.0, 0));
    let mut bare = analytic(&robot);
    let h = hover(&robot);
    let r = &robot.rotors;
    let start = [h; 4];
    // yaw (rotors 2 and 4 up, 1 and 3 down) and roll (rotor 4 more than 2)
    let step = [h - 0.4, h + 0.3, h - 0.4, h + 0.6];
    let w0: [f64; 4] = std::array::from_fn(|j| r.rotors[j].speed(start[j]));
    let w1: [f64; 4] = std::array::from_fn(|j| r.rotors[j].speed(step[j]));
    let mut max_gap = 0.0f64;
    for k in 0..150 {
        let cmd = if k == 0 { start } else { step };
        let s = p.step(&input(thrusts(cmd, [0.0; 2])), DT).unwrap();
        let (_, act) = speeds(&s);
        // the analytic response of the lag: w1 + (w0 - w1) exp(-t / tau), t from the step
        let t = k as f64 * DT;
        let expected: [f64; 4] = std::array::from_fn(|j| {
            if k == 0 {
                w0[j]
            } else {
                w1[j] + (w0[j] - w1[j]) * (-t / tau).exp()
            }
        });
        let f_exp = Vector4::from_fn(|j, _| r.rotors[j].k_f * expected[j] * expected[j]);
        let yaw_exp: f64 = (0..4)
            .map(|j| -r.rotors[j].spin * r.rotors[j].k_m * expected[j] * expected[j])
            .sum();
        let applied = Vector4::new(s.applied[0], s.applied[1], s.applied[2], s.applied[3]);
        for j in 0..4 {
            assert!(
                (act[j] - expected[j]).abs() < 1e-9 * expected[j],
                "k {k} rotor {j}"
            );
            assert!((applied[j] - f_exp[j]).abs() < 1e-9, "k {k} rotor {j}");
        }
        let yaw = r.wrench(&applied)[3];
        assert!(
            (yaw - yaw_exp).abs() < 1e-10,
            "k {k}: yaw {yaw} vs {yaw_exp}"
        );
        let yaw_cmd = r.wrench(&Vector4::from(cmd))[3];
        max_gap = max_gap.max((yaw - yaw_cmd).abs());
        let sb = bare
            .step(&input(thrusts(f_exp.into(), [0.0; 2])), DT)
            .unwrap();
        for i in 0..8 {
            assert!(
                (s.truth.q[i] - sb.truth.q[i]).abs() < 1e-9
                    && (s.truth.qd[i] - sb.truth.qd[i]).abs() < 1e-8,
                "k {k} coordinate {i}: {} vs {}",
                s.truth.qd[i],
                sb.truth.qd[i]
            );
        }
    }
    // the transient is real: the actual yaw torque lagged the commanded one
    let yaw_step = (r.wrench(&Vector4::from(step))[3] - r.wrench(&Vector4::from(start))[3]).abs();
    assert!(max_gap > 0.9 * yaw_step, "{max_gap} vs {yaw_step}");
    let s = p.state();
    assert!(
        s.truth.qd[3].abs() > 1e-3 && s.truth.qd[5].abs() > 1e-3,
        "yawed and rolled"
    );
    println!(
        "yaw torque step {yaw_step:.3e} N m; largest lag of the actual torque {max_gap:.3e} N m"
    );
}

/// A delay of N periods: the rotor speeds, and the thrusts applied, of period k are exactly
/// those of the undelayed run at period k - N.
#[test]
fn a_command_delay_shifts_the_response_by_exactly_its_periods() {
    let robot = robot();
    let n = 7;
    let mut delayed =
        ActuatedPlant::new(&robot, analytic(&robot), model(0.03, 0.04, 700.0, 0.008, n));
    let mut direct =
        ActuatedPlant::new(&robot, analytic(&robot), model(0.03, 0.04, 700.0, 0.008, 0));
    let h = hover(&robot);
    let command = |k: usize| {
        if (20..60).contains(&k) {
            thrusts([h + 0.5, h, h - 0.3, h], [0.004, -0.001])
        } else {
            thrusts([h; 4], [0.0; 2])
        }
    };
    let mut log = Vec::new();
    for k in 0..120 {
        let a = direct.step(&input(command(k)), DT).unwrap();
        let b = delayed.step(&input(command(k)), DT).unwrap();
        log.push((a.rotor_speeds.unwrap(), a.applied));
        let (speeds, applied) = log[k.saturating_sub(n)];
        assert_eq!(b.rotor_speeds.unwrap(), speeds, "period {k}");
        // thrusts exactly; the joint torques too while the joints stay below their speed limits
        assert_eq!(b.applied, applied, "period {k}");
        let [l1, l2] = robot.arm_limits();
        assert!(a.truth.qd[6].abs() < l1.velocity && a.truth.qd[7].abs() < l2.velocity);
        assert!(b.truth.qd[6].abs() < l1.velocity && b.truth.qd[7].abs() < l2.velocity);
    }
    assert_ne!(
        log[25].0, log[18].0,
        "the step is seen in the undelayed run"
    );
}

/// A robot data file without the tables cannot use dynamic actuators: the error names the
/// scene key and the missing table.
#[test]
fn a_robot_without_actuator_dynamics_is_refused_naming_the_table() {
    let data = uam_model::BUNDLED_DATA;
    let cut = |text: &str, table: &str| {
        let start = text.find(table).unwrap();
        let end = start + text[start..].find("\n\n").unwrap();
        format!("{}{}", &text[..start], &text[end..])
    };
    for (table, name) in [
        ("[rotors.dynamics]", "rotors.dynamics"),
        ("[servos]", "servos"),
    ] {
        let robot = RobotModel::from_strs(uam_model::BUNDLED_URDF, &cut(data, table)).unwrap();
        match ActuatorModel::of_robot(&robot, 0) {
            Err(SimError::InvalidConfig { field, detail }) => {
                assert_eq!(field, "actuators");
                assert!(detail.contains(&format!("[{name}]")), "{detail}");
            }
            other => panic!("{table}: {other:?}"),
        }
    }
    assert!(ActuatorModel::of_robot(&robot(), 3).is_ok());
}
