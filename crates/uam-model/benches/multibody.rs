//! Criterion benchmarks of the generic multibody model (issue 29, "Speed"), to be read beside
//! Pinocchio's on the same URDFs (`scripts/bench_pinocchio.py`; `docs/performance.md`): the
//! mass matrix M (CRBA), the nonlinear effects C q_dot + G (RNEA at q_ddot = 0), the two
//! together (one kinematic pass, [`crba_and_nonlinear_effects`]), the three terms M, C q_dot and
//! G apart (what `uam model` prints: CRBA, nonlinear effects, gravity) and forward dynamics, on
//!
//! - the bundled paper robot (its fingers frozen: the closed form's eight coordinates), beside
//!   the closed form's `Dynamics::terms` (M, C q_dot and G in one pass);
//! - example-robot-data's `hextilt_flying_arm_5` (11 velocities) and Borinot
//!   (`borinot_flying_arm_2`, 8 velocities), URDFs alone, found in the folder `UAM_BENCH_ERD`
//!   names (example-robot-data's `robots` folder) or else in the workspace's `.venv`
//!   (`pip install example-robot-data`); where they are not found, their groups are skipped
//!   with a note. `UAM_BENCH_URDF` adds any other URDF.
//!
//! Run: `cargo bench -p uam-model --bench multibody -- --warm-up-time 1 --measurement-time 3`.
#![allow(missing_docs)]

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use uam_model::multibody::{
    Data, Model, ModelOptions, crba, crba_and_nonlinear_effects, forward_dynamics, gravity_forces,
    nonlinear_effects,
};
use uam_model::rng::Rng;
use uam_model::{Dynamics, RobotModel, Vector8};

/// A seeded state: `q` (angles within +-0.8 rad), `q_dot` and `tau` within +-1.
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
    let mut group = c.benchmark_group(format!("multibody_{label}_nv{}", model.nv()));
    group.bench_function("crba", |b| {
        b.iter(|| crba(model, &mut data, black_box(&q))[(0, 0)])
    });
    group.bench_function("nle", |b| {
        b.iter(|| nonlinear_effects(model, &mut data, black_box(&q), black_box(&qd))[0])
    });
    group.bench_function("crba_nle", |b| {
        b.iter(|| {
            let (m, nle) =
                crba_and_nonlinear_effects(model, &mut data, black_box(&q), black_box(&qd));
            m[(0, 0)] + nle[0]
        })
    });
    group.bench_function("crba_then_nle", |b| {
        b.iter(|| {
            crba(model, &mut data, black_box(&q));
            nonlinear_effects(model, &mut data, black_box(&q), black_box(&qd))[0]
        })
    });
    group.bench_function("m_cqd_g_apart", |b| {
        b.iter(|| {
            crba(model, &mut data, black_box(&q));
            nonlinear_effects(model, &mut data, black_box(&q), black_box(&qd));
            gravity_forces(model, &mut data, black_box(&q))[0]
        })
    });
    group.bench_function("forward_dynamics", |b| {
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
    group.finish();
}

/// example-robot-data's `robots` folder: `UAM_BENCH_ERD`, or the workspace's `.venv`.
fn erd_robots() -> Option<PathBuf> {
    if let Some(dir) = std::env::var_os("UAM_BENCH_ERD") {
        return Some(PathBuf::from(dir));
    }
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../.venv/lib");
    std::fs::read_dir(lib).ok()?.flatten().find_map(|python| {
        let robots = python
            .path()
            .join("site-packages/cmeel.prefix/share/example-robot-data/robots");
        robots.is_dir().then_some(robots)
    })
}

fn load(path: &Path) -> Option<Model> {
    match Model::from_urdf_file(path, &ModelOptions::default()) {
        Ok(model) => Some(model),
        Err(e) => {
            eprintln!("note: skipping {}: {e}", path.display());
            None
        }
    }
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
    match erd_robots() {
        Some(robots) => {
            for (label, urdf) in [
                (
                    "hextilt_flying_arm_5",
                    "hextilt_description/urdf/hextilt_flying_arm_5.urdf",
                ),
                (
                    "borinot_flying_arm_2",
                    "borinot_description/urdf/borinot_flying_arm_2.urdf",
                ),
            ] {
                let path = robots.join(urdf);
                if !path.is_file() {
                    eprintln!("note: skipping {label}: {} not found", path.display());
                } else if let Some(model) = load(&path) {
                    bench_model(c, label, &model);
                }
            }
        }
        None => eprintln!(
            "note: skipping hextilt_flying_arm_5 and borinot_flying_arm_2: example-robot-data \
             not found (set UAM_BENCH_ERD to its robots folder, or pip install \
             example-robot-data into the workspace's .venv)"
        ),
    }
    if let Some(path) = std::env::var_os("UAM_BENCH_URDF")
        && let Some(model) = load(Path::new(&path))
    {
        let label = model.name().to_string();
        bench_model(c, &label, &model);
    }
}

criterion_group!(multibody, benches);
criterion_main!(multibody);
