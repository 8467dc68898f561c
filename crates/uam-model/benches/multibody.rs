//! Criterion benchmarks of the generic multibody model against the closed form: M, C q_dot and
//! G (CRBA, then the RNEA for C q_dot + G and for G) and forward dynamics, on the paper robot,
//! and on another URDF named by `UAM_BENCH_URDF` if set (example-robot-data's
//! `hextilt_flying_arm_5.urdf`, say).
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use uam_model::multibody::{
    Data, Model, ModelOptions, crba, forward_dynamics, gravity_forces, nonlinear_effects,
};
use uam_model::rng::Rng;
use uam_model::{Dynamics, RobotModel, Vector8};

fn state(model: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = Rng::new(3);
    let n = model.nv();
    let q = (0..n).map(|_| rng.uniform_in(-0.8, 0.8)).collect();
    let qd = (0..n).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
    let tau = (0..n).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
    (q, qd, tau)
}

fn bench_model(c: &mut Criterion, label: &str, model: &Model) {
    let mut data = Data::new(model);
    let (q, qd, tau) = state(model);
    c.bench_function(&format!("multibody_m_cqd_g_{label}"), |b| {
        b.iter(|| {
            crba(model, &mut data, black_box(&q));
            nonlinear_effects(model, &mut data, black_box(&q), black_box(&qd));
            gravity_forces(model, &mut data, black_box(&q))[0]
        })
    });
    c.bench_function(&format!("multibody_forward_dynamics_{label}"), |b| {
        b.iter(|| {
            forward_dynamics(
                model,
                &mut data,
                black_box(&q),
                black_box(&qd),
                black_box(&tau),
            )
            .unwrap()[0]
        })
    });
}

fn benches(c: &mut Criterion) {
    let robot = RobotModel::bundled().unwrap();
    let dynamics = Dynamics::new(&robot);
    let q = Vector8::from_column_slice(&[0.3, -0.2, 1.1, 0.4, 0.05, -0.03, 1.4, 0.3]);
    let qd = Vector8::from_column_slice(&[0.1, 0.2, -0.1, 0.3, -0.2, 0.1, 0.5, -0.4]);
    c.bench_function("closed_form_m_cqd_g_paper", |b| {
        b.iter(|| dynamics.terms(black_box(&q), black_box(&qd)))
    });
    let paper = Model::from_robot(&robot, &Model::paper_options(&robot)).unwrap();
    bench_model(c, "paper", &paper);
    if let Ok(path) = std::env::var("UAM_BENCH_URDF") {
        let model = Model::from_urdf_file(&path, &ModelOptions::default()).unwrap();
        bench_model(c, model.name(), &model);
    }
}

criterion_group!(multibody, benches);
criterion_main!(multibody);
