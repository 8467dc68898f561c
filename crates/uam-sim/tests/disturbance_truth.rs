//! The true lumped disturbance the episode logs (`Frame::disturbance_true`, from
//! `uam_sim::disturbance`: `B u - M_n q_dd` per period) against an independent computation
//! from the engine's own states: `(M - M_n) q_dd + C q_dot + G - f_wind - tau_gyro`, the
//! analytic model's M, C, G (dynamics.rs) and the rotors' gyroscopic torque, with `q_dd` the
//! finite difference of the engine's velocities over each period and the wind force the one
//! logged. On the analytic engine the true dynamics are `M q_dd + C q_dot + G = B u + f_wind +
//! tau_gyro` exactly, so the two agree up to the trapezoid's `O(T^2)`; a wrong sign, a missing
//! term, the nominal inertia left out or a period off in the alignment fails by far more.
//! The DOb-FLC flies a step with gusty wind, so the body tilts and the arm swings.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3, Vector4};
use uam_control::config::{ControllerConfig, ControllerKind};
use uam_control::controller::DobController;
use uam_model::actuation::torque_forces;
use uam_model::interface::{
    Controller, Reference, ReferenceError, ReferencePoint, ReferenceSource,
};
use uam_model::kinematics::StateFrames;
use uam_model::record::Frame;
use uam_model::rotor::RotorSet;
use uam_model::sensors::{NoiseConfig, Sensors};
use uam_model::wind::{Wind, WindConfig};
use uam_model::{Dynamics, RobotModel, Vector8};
use uam_sim::config::GripperConfig;
use uam_sim::episode::{Episode, EpisodeParts};
use uam_sim::run_types::{CollectFrames, DivergenceLimits, RunConfig};
use uam_sim::{AnalyticEngine, GripperCommand};

const DT: f64 = 1e-3;

fn q0() -> Vector8 {
    Vector8::from_column_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.2708, 0.0])
}

/// Hold `q0`, then from 0.2 s a step of 0.1 m in x, 0.05 m in z and 0.3 rad in theta1.
struct Step;

impl ReferenceSource for Step {
    fn sample(&mut self, t: f64) -> Result<ReferencePoint, ReferenceError> {
        let mut q = q0();
        if t >= 0.2 {
            q[0] += 0.1;
            q[2] += 0.05;
            q[6] += 0.3;
        }
        Ok(ReferencePoint {
            reference: Reference {
                q,
                ..Reference::default()
            },
            ee_position: Vector3::zeros(),
            ee_euler: Vector3::zeros(),
            ee_rotation: Matrix3::identity(),
        })
    }
}

#[test]
fn the_logged_true_disturbance_matches_the_model_from_the_engines_own_accelerations() {
    let robot = Arc::new(RobotModel::bundled().expect("the bundled robot"));
    let mut controller = DobController::new(
        robot.clone(),
        &ControllerConfig::new(ControllerKind::DobFlc),
        DT,
    )
    .expect("controller");
    let nominal = *controller.nominal_inertia();
    let wind = Wind::new(
        WindConfig {
            reference_altitude: 1.0,
            mean_speed: 3.0,
            gust_std: 1.0,
            gust_time_constant: 0.5,
            direction: vec![[0.0, 0.4]],
        },
        robot.wind_areas,
        3,
    )
    .expect("wind");
    let config = RunConfig {
        duration: 1.5,
        control_dt: DT,
        log_every: 1,
        gripper_events: vec![],
        actuator_events: vec![],
        limits: DivergenceLimits::default(),
        payload_target: None,
        disturbance: Some(nominal),
        force: None,
    };
    let plant = AnalyticEngine::new(
        robot.clone(),
        q0(),
        &[],
        None,
        &GripperConfig::default(),
        GripperCommand::Close,
    );
    let mut episode = Episode::new(
        EpisodeParts {
            robot: robot.clone(),
            plant: Box::new(plant),
            reference: Box::new(Step),
            sensing: Sensors::new(
                NoiseConfig {
                    mean: 0.0,
                    std: 1e-3,
                },
                robot.gravity,
                7,
            )
            .expect("noise")
            .into(),
            wind: Some(wind),
        },
        &config,
    );
    let mut log = CollectFrames::default();
    let mut states = vec![episode.state().truth];
    while let Some(o) = episode.sense(&mut log) {
        let c = controller.step(&o.measurement, &o.reference.reference);
        episode.act(&c, &mut log);
        states.push(episode.state().truth);
    }
    let out = episode.finish(&mut log);
    assert!(out.stop.is_complete(), "{:?}", out.stop);
    let frames: Vec<Frame> = log.0;
    assert_eq!(frames.len(), 1500);
    assert!(
        frames[0].disturbance_true.is_none(),
        "no period before t = 0"
    );

    let dynamics = Dynamics::new(robot.clone());
    // (M - M_n) q_dd + C q_dot + G - tau_gyro at one end of a period under inputs u.
    let model = |k: usize, qdd: &Vector8, u: &uam_model::Vector6| -> Vector8 {
        let (q, qd) = (&states[k].q, &states[k].qd);
        let m_minus = dynamics.mass_matrix(q) - uam_model::Matrix8::from_diagonal(&nominal);
        let f = StateFrames::new(&robot, q, qd);
        let clamped = robot.clamp_inputs(u);
        let h = robot.rotors.angular_momentum(&Vector4::new(
            clamped[0], clamped[1], clamped[2], clamped[3],
        ));
        let gyro = torque_forces(
            &f.attitude.rates_to_body(),
            &RotorSet::gyroscopic_torque_of(&f.omega_b, h),
        );
        m_minus * qdd + dynamics.coriolis_forces(q, qd) + dynamics.gravity_forces(q) - gyro
    };
    let mut worst = Vector8::zeros();
    let mut scale = Vector8::zeros();
    let mut shifted = Vector8::zeros();
    for k in 1..frames.len() {
        let logged = frames[k]
            .disturbance_true
            .expect("a true disturbance after t = 0");
        // Period k-1 -> k, under the inputs and the wind of frame k-1.
        let (u, wind) = (&frames[k - 1].u, &frames[k - 1].wind_force);
        let qdd = (states[k].qd - states[k - 1].qd) / DT;
        let mut f_wind = Vector8::zeros();
        f_wind.fixed_rows_mut::<3>(0).copy_from(wind);
        let expected = (model(k - 1, &qdd, u) + model(k, &qdd, u)) / 2.0 - f_wind;
        worst = worst.zip_map(&(logged - expected), |w, e| w.max(e.abs()));
        scale = scale.zip_map(&logged, |s, l| s.max(l.abs()));
        if k >= 2 {
            let previous = frames[k - 1].disturbance_true.expect("logged");
            shifted = shifted.zip_map(&(previous - expected), |w, e| w.max(e.abs()));
        }
    }
    eprintln!("worst residual {worst}\nlargest |d| {scale}\none period off {shifted}");
    for i in 0..8 {
        // N for x, y, z; N m for the angles and joints.
        assert!(
            worst[i] < 5e-4 && worst[i] < 1e-2 * scale[i].max(0.1),
            "coordinate {i}: residual {} (largest |d| {})",
            worst[i],
            scale[i]
        );
    }
    // The check tells a misalignment by one period apart.
    for i in 0..8 {
        assert!(shifted[i] > 10.0 * worst[i], "coordinate {i}: {shifted}");
    }
}
