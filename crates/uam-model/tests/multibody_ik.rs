//! The numerical inverse kinematics of the generic model (`multibody::inverse_kinematics`)
//! against independent facts: on the paper's robot with roll and pitch held it finds the
//! closed form's solutions (Eq. 7-29, `uam_model::inverse_kinematics`, the oracle); on the
//! 5-joint fixture arm (redundant: 9 free coordinates for a 6-D pose, a prismatic and a
//! continuous joint) every solution reproduces the pose through the forward kinematics and
//! respects the URDF limits; an unreachable pose is reported as not converged.

mod common;

use nalgebra::Vector3;
use uam_model::math::{Transform, rotation_zyx};
use uam_model::multibody::{
    IkOptions, Model, ModelOptions, forward_kinematics, frame_placement, inverse_kinematics,
};
use uam_model::rng::Rng;
use uam_model::{Vector8, forward_kinematics as closed_fk, inverse_kinematics as closed_ik};

fn pose_of(model: &Model, frame: usize, q: &[f64]) -> Transform {
    let mut data = model.data();
    forward_kinematics(model, &mut data, q);
    frame_placement(model, &data, frame)
}

fn pose_gap(a: &Transform, b: &Transform) -> f64 {
    (a.p - b.p).norm() + (a.r - b.r).norm()
}

#[test]
fn on_the_paper_robot_it_finds_the_closed_forms_solutions() {
    let (robot, model) = common::multibody::paper();
    let tool = model.frame_index("end_effector").unwrap();
    let options = IkOptions {
        held: vec![4, 5],
        ..IkOptions::default()
    };
    let limits = [robot.arm[0].limit, robot.arm[1].limit];
    let mut rng = Rng::new(29);
    let mut matched = 0;
    for _ in 0..40 {
        let mut q = vec![0.0; 8];
        q[0] = rng.uniform_in(-1.0, 1.0);
        q[1] = rng.uniform_in(-1.0, 1.0);
        q[2] = rng.uniform_in(0.5, 2.0);
        q[3] = rng.uniform_in(-3.0, 3.0);
        q[6] = rng.uniform_in(limits[0].lower + 0.05, limits[0].upper - 0.05);
        q[7] = rng.uniform_in(limits[1].lower + 0.05, limits[1].upper - 0.05);
        let target = pose_of(&model, tool, &q);
        // The closed form agrees that this is the pose (an independent FK).
        let cf = closed_fk(&robot, &Vector8::from_column_slice(&q));
        assert!((cf.position - target.p).norm() < 1e-12);
        let oracle = closed_ik(&robot, &target.p, &target.r).unwrap();
        // Start from the hover posture at the origin, not from the answer.
        let posture = vec![0.0; 8];
        let found =
            inverse_kinematics(&model, &mut model.data(), tool, &target, &posture, &options);
        assert!(
            !found.is_empty() && found[0].converged,
            "{q:?}: {:?}",
            found.first()
        );
        for s in &found {
            let got = pose_of(&model, tool, &s.q);
            assert!(
                pose_gap(&got, &target) < 1e-9,
                "error {} gap {} p {:?} vs {:?}",
                s.error,
                pose_gap(&got, &target),
                got.p,
                target.p
            );
            assert_eq!((s.q[4], s.q[5]), (0.0, 0.0), "roll and pitch held");
            // Each numerical solution is one of the closed form's (yaw modulo 2 pi).
            let is_one = oracle.as_slice().iter().any(|o| {
                (0..8).all(|i| {
                    let d = s.q[i] - o.q[i];
                    let d = if i == 3 {
                        (d + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                            - std::f64::consts::PI
                    } else {
                        d
                    };
                    d.abs() < 1e-7
                })
            });
            assert!(is_one, "{:?} is none of {:?}", s.q, oracle.as_slice());
        }
        // The closed form's solutions within the limits are all found.
        let within = oracle.as_slice().iter().filter(|o| o.within_limits).count();
        if found.len() == within {
            matched += 1;
        }
    }
    eprintln!("every closed-form solution within the limits found in {matched} of 40 poses");
    assert!(
        matched == 40,
        "every closed-form solution found in only {matched} of 40 poses"
    );
}

#[test]
fn on_a_redundant_arm_every_solution_reproduces_the_pose_within_the_limits() {
    let urdf = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/arm5_prismatic.urdf"),
    )
    .unwrap();
    let model = Model::from_urdf_str(&urdf, &ModelOptions::default()).unwrap();
    assert_eq!(model.nv(), 11);
    let tool = model.frame_index("tool").expect("the fixture's tool link");
    let mut rng = Rng::new(7);
    for _ in 0..30 {
        let mut q: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_in(-0.8, 0.8)).collect();
        for (v, l) in q.iter_mut().zip(model.limits()) {
            if let Some(l) = l {
                *v = v.clamp(l.lower, l.upper);
            }
        }
        let target = pose_of(&model, tool, &q);
        // The posture: the answer moved by 0.2 per coordinate.
        let posture: Vec<f64> = q.iter().map(|v| v + rng.uniform_in(-0.2, 0.2)).collect();
        let found = inverse_kinematics(
            &model,
            &mut model.data(),
            tool,
            &target,
            &posture,
            &IkOptions::default(),
        );
        let best = &found[0];
        assert!(best.converged, "error {}", best.error);
        for s in &found {
            assert!(pose_gap(&pose_of(&model, tool, &s.q), &target) < 1e-9);
            for (v, l) in s.q.iter().zip(model.limits()) {
                if let Some(l) = l {
                    assert!(*v >= l.lower && *v <= l.upper, "{v} outside {l:?}");
                }
            }
        }
        // Nearest first, and no farther from the posture than the known answer by much: the
        // damped steps stay near their start on a redundant robot.
        assert!(found.windows(2).all(|w| w[0].distance <= w[1].distance));
        let known = q
            .iter()
            .zip(&posture)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(best.distance <= 1.5 * known, "{} vs {known}", best.distance);
    }
}

#[test]
fn an_unreachable_pose_is_not_converged() {
    let (robot, model) = common::multibody::paper();
    let tool = model.frame_index("end_effector").unwrap();
    let options = IkOptions {
        held: vec![4, 5],
        ..IkOptions::default()
    };
    // Tool attitudes the level aircraft's two-joint arm gives only outside its joint limits:
    // every closed-form solution lies outside them (the oracle), so the numerical solver,
    // which keeps to the limits, must not converge.
    let mut rng = Rng::new(3);
    let mut tried = 0;
    for _ in 0..10_000 {
        if tried == 5 {
            break;
        }
        let r = rotation_zyx(
            rng.uniform_in(-3.0, 3.0),
            rng.uniform_in(-1.5, 1.5),
            rng.uniform_in(-3.0, 3.0),
        );
        let p = Vector3::new(0.0, 0.0, 1.0);
        let Ok(oracle) = closed_ik(&robot, &p, &r) else {
            continue;
        };
        if oracle.as_slice().is_empty() || oracle.as_slice().iter().any(|s| s.within_limits) {
            continue;
        }
        tried += 1;
        let target = Transform { r, p };
        let found = inverse_kinematics(
            &model,
            &mut model.data(),
            tool,
            &target,
            &[0.0; 8],
            &options,
        );
        assert_eq!(found.len(), 1);
        assert!(
            !found[0].converged && found[0].error > 1e-3,
            "{:?}",
            found[0]
        );
    }
}
