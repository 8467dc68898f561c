//! Both controllers on the analytic plant: hover holds, steps settle, a constant force is
//! rejected without steady-state error, the payload plus actuator loss stays stable within
//! every limit, and the paper's noise does not destabilise.

mod common;

use common::{KINDS, hold, hover, no_force, run};
use uam_model::Vector8;
use uam_model::sensors::NoiseConfig;

#[test]
fn hover_holds_exactly_without_noise() {
    let robot = common::robot();
    for kind in KINDS {
        let r = run(
            &robot,
            kind,
            hold(hover()),
            NoiseConfig::NONE,
            3000,
            |_, _| {},
            no_force,
        );
        let e = (r.plant.q() - hover()).norm();
        assert!(
            e < 1e-6,
            "{kind:?}: hover drifted by {e}: {}",
            r.plant.q() - hover()
        );
        assert_eq!(r.saturated_steps, 0);
    }
}

#[test]
fn a_step_in_each_coordinate_settles() {
    let robot = common::robot();
    let steps = [(0, 0.3), (1, -0.3), (2, 0.3), (3, 0.5), (6, -0.4), (7, 0.4)];
    for kind in KINDS {
        for (i, delta) in steps {
            let mut target = hover();
            target[i] += delta;
            let r = run(
                &robot,
                kind,
                hold(target),
                NoiseConfig::NONE,
                10_000,
                |_, _| {},
                no_force,
            );
            let e = r.plant.q() - target;
            assert!(e.norm() < 2e-3, "{kind:?}: step in q[{i}] left error {e}");
            assert!(r.plant.qd().norm() < 1e-2);
        }
    }
}

#[test]
fn a_constant_external_force_is_rejected_without_steady_state_error() {
    let robot = common::robot();
    for kind in KINDS {
        let force = |k: usize| {
            let mut f = Vector8::zeros();
            if k >= 1000 {
                f[0] = 0.5; // N, world x
                f[1] = -0.3;
                f[6] = 0.05; // N m on joint 1
            }
            f
        };
        let r = run(
            &robot,
            kind,
            hold(hover()),
            NoiseConfig::NONE,
            12_000,
            |_, _| {},
            force,
        );
        // roll and pitch must tilt to hold against the force; every tracked coordinate returns.
        let e = r.plant.q() - hover();
        for i in [0, 1, 2, 3, 6, 7] {
            assert!(
                e[i].abs() < 1e-4,
                "{kind:?}: error {e} under a constant force"
            );
        }
        assert!(e[4].abs() > 0.01 && e[5].abs() > 0.01);
    }
}

#[test]
fn payload_and_actuator_loss_at_once_stay_stable_within_limits() {
    let robot = common::robot();
    let payload = uam_model::Payload::cube(0.15, 0.04, nalgebra::Vector3::zeros());
    for kind in KINDS {
        let event = |k: usize, p: &mut uam_model::plant::AnalyticPlant| {
            if k == 0 {
                p.set_payload(&payload).unwrap();
            }
            if k == 2000 {
                p.set_holding(true);
                p.set_actuator_scale(0.9);
            }
        };
        let r = run(
            &robot,
            kind,
            hold(hover()),
            NoiseConfig::NONE,
            12_000,
            event,
            no_force,
        );
        assert!(r.max_thrust <= 6.0 && r.min_thrust >= 0.0);
        assert!(r.max_tau[0] <= 0.7 && r.max_tau[1] <= 0.4);
        let e = r.plant.q() - hover();
        assert!(e.norm() < 1e-3, "{kind:?}: error {e} after payload + loss");
    }
}

#[test]
fn paper_noise_does_not_destabilise() {
    let robot = common::robot();
    for kind in KINDS {
        let r = run(
            &robot,
            kind,
            hold(hover()),
            NoiseConfig::PAPER,
            20_000,
            |_, _| {},
            no_force,
        );
        let worst = r
            .last_errors
            .iter()
            .map(|e| e.fixed_rows::<3>(0).norm())
            .fold(0.0, f64::max);
        assert!(
            worst < 0.02,
            "{kind:?}: position error {worst} m under noise"
        );
        assert!(r.plant.q().iter().all(|x| x.is_finite()));
    }
}
