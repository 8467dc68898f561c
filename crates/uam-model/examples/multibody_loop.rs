//! Evaluates the generic multibody model `n` times on one state: the workload to profile
//! (`valgrind --tool=callgrind`: instructions per evaluation from two `n`) and to check for
//! allocation (`valgrind` counts the heap blocks: the same for every `n` once the model and its
//! `Data` are built).
//!
//! ```text
//! cargo run --release -p uam-model --example multibody_loop -- <URDF | bundled> [n] [what]
//! ```
//!
//! `what`: `crba`, `nle` (C q_dot + G), `crba_nle` (both on one kinematic pass), `fd`
//! (forward dynamics) or `all` (the default: `crba_nle` then `fd`).
//!
//! `bundled`: the bundled robot with its fingers frozen at zero; any other argument is a URDF
//! file (meshes not read), with the default options.
#![allow(missing_docs)]

use std::hint::black_box;

use uam_model::RobotModel;
use uam_model::multibody::{
    Model, ModelOptions, crba, crba_and_nonlinear_effects, forward_dynamics, nonlinear_effects,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let source = args
        .first()
        .ok_or("usage: multibody_loop <URDF | bundled> [n]")?;
    let n: usize = args.get(1).map_or(Ok(1000), |s| s.parse())?;
    let what = args.get(2).map_or("all", String::as_str);
    if !["crba", "nle", "crba_nle", "fd", "all"].contains(&what) {
        return Err(format!("what: `{what}` is none of crba, nle, crba_nle, fd, all").into());
    }
    let model = if source == "bundled" {
        let robot = RobotModel::bundled()?;
        Model::from_robot(&robot, &Model::paper_options(&robot))?
    } else {
        Model::from_urdf_file(source, &ModelOptions::default())?
    };
    let mut data = model.data();
    let nv = model.nv();
    let q: Vec<f64> = (0..nv).map(|i| 0.1 * i as f64 - 0.3).collect();
    let qd: Vec<f64> = (0..nv).map(|i| 0.05 * i as f64 - 0.2).collect();
    let tau = vec![0.5; nv];
    let mut sum = 0.0;
    for _ in 0..n {
        let (q, qd) = (black_box(&q), black_box(&qd));
        if what == "crba" {
            sum += crba(&model, &mut data, q)[(0, 0)];
        }
        if what == "nle" {
            sum += nonlinear_effects(&model, &mut data, q, qd)[0];
        }
        if what == "crba_nle" || what == "all" {
            let (m, nle) = crba_and_nonlinear_effects(&model, &mut data, q, qd);
            sum += m[(0, 0)] + nle[0];
        }
        if what == "fd" || what == "all" {
            sum += forward_dynamics(&model, &mut data, q, qd, &tau)?[0];
        }
    }
    println!(
        "{n} evaluations of {} (nv {nv}): checksum {sum:e}",
        model.name()
    );
    Ok(())
}
