//! Closed-loop harness on the analytic plant.
#![allow(dead_code, unreachable_pub)]

pub mod rotor_sets;

use uam_control::{ControllerConfig, ControllerKind, DobController};
use uam_model::plant::AnalyticPlant;
use uam_model::sensors::{NoiseConfig, Sensors};
use uam_model::{Controller, Reference, RobotModel, Vector6, Vector8, bundled_robot_path};

pub const DT: f64 = 1e-3;

pub fn robot() -> RobotModel {
    RobotModel::load(bundled_robot_path()).unwrap()
}

pub fn hover() -> Vector8 {
    let mut q = uam_control::config::hover_q();
    q[2] = 1.0;
    q
}

pub fn controller(robot: &RobotModel, kind: ControllerKind) -> DobController {
    DobController::new(robot, &ControllerConfig::new(kind), DT).unwrap()
}

/// What a closed-loop run saw.
pub struct Run {
    pub plant: AnalyticPlant,
    pub max_thrust: f64,
    pub min_thrust: f64,
    pub max_tau: [f64; 2],
    pub saturated_steps: usize,
    pub last_errors: Vec<Vector8>,
}

/// Runs `steps` control periods. `event(k, plant)` may change the plant before step k;
/// `force(k)` is the external generalized force during step k.
pub fn run(
    robot: &RobotModel,
    kind: ControllerKind,
    reference: Reference,
    noise: NoiseConfig,
    steps: usize,
    mut event: impl FnMut(usize, &mut AnalyticPlant),
    force: impl Fn(usize) -> Vector8,
) -> Run {
    let mut plant = AnalyticPlant::new(robot, hover());
    let mut sensors = Sensors::new(noise, robot.gravity, 7).unwrap();
    let mut c = controller(robot, kind);
    let mut out = Run {
        plant: plant.clone(),
        max_thrust: f64::MIN,
        min_thrust: f64::MAX,
        max_tau: [0.0; 2],
        saturated_steps: 0,
        last_errors: Vec::new(),
    };
    for k in 0..steps {
        event(k, &mut plant);
        let m = sensors.measure(&plant.truth());
        let o = c.step(&m, &reference);
        let u: Vector6 = o.u;
        for j in 0..4 {
            out.max_thrust = out.max_thrust.max(u[j]);
            out.min_thrust = out.min_thrust.min(u[j]);
        }
        out.max_tau[0] = out.max_tau[0].max(u[4].abs());
        out.max_tau[1] = out.max_tau[1].max(u[5].abs());
        out.saturated_steps += usize::from(o.diagnostics.saturated);
        plant.step(&u, &force(k), DT).expect("plant stays finite");
        if steps - k <= 1000 {
            let mut e = reference.q - plant.q();
            e[4] = o.diagnostics.theta_des - plant.q()[4];
            e[5] = o.diagnostics.phi_des - plant.q()[5];
            out.last_errors.push(e);
        }
    }
    out.plant = plant;
    out
}

pub fn hold(q: Vector8) -> Reference {
    Reference {
        q,
        qd: Vector8::zeros(),
        qdd: Vector8::zeros(),
    }
}

pub fn no_force(_: usize) -> Vector8 {
    Vector8::zeros()
}

pub const KINDS: [ControllerKind; 2] = [ControllerKind::DobFlc, ControllerKind::DobPd];
