//! Prints the generic multibody model's M, C q_dot + G, G and forward dynamics at seeded random
//! states as JSON, for `scripts/cross_check_multibody.py` to compare with Pinocchio.
//!
//! ```text
//! cargo run --release -p uam-model --example multibody_dump -- <URDF | bundled> [states] [seed]
//! ```
//!
//! `bundled`: the bundled robot with its fingers frozen at zero (the paper's eight
//! coordinates). Any other argument is a URDF file (meshes are not read), with the default
//! options (its one root, nothing frozen, g = 9.81 m/s^2).
#![allow(missing_docs)]

use std::fmt::Write;

use uam_model::RobotModel;
use uam_model::multibody::{
    Model, ModelOptions, crba, forward_dynamics, gravity_forces, nonlinear_effects,
};
use uam_model::rng::Rng;

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let source = args
        .first()
        .ok_or("usage: multibody_dump <URDF | bundled> [states] [seed]")?;
    let count: usize = args.get(1).map_or(Ok(10), |s| s.parse())?;
    let seed: u64 = args.get(2).map_or(Ok(1), |s| s.parse())?;
    let (model, frozen) = if source == "bundled" {
        let robot = RobotModel::bundled()?;
        let options = Model::paper_options(&robot);
        (Model::from_robot(&robot, &options)?, options.frozen)
    } else {
        (
            Model::from_urdf_file(source, &ModelOptions::default())?,
            Vec::new(),
        )
    };
    let mut data = model.data();
    let mut rng = Rng::new(seed);
    let n = model.nv();
    let mut out = String::new();
    let names: Vec<String> = model
        .coordinates()
        .names()
        .iter()
        .map(|s| format!("{s:?}"))
        .collect();
    let frozen: Vec<String> = frozen
        .iter()
        .map(|(j, v)| format!("[{j:?}, {v:?}]"))
        .collect();
    write!(
        out,
        "{{\"robot\": {:?}, \"gravity\": {:?}, \"coordinates\": [{}], \"frozen\": [{}], \"states\": [",
        model.name(),
        model.gravity(),
        names.join(", "),
        frozen.join(", ")
    )?;
    for s in 0..count {
        let q: Vec<f64> = (0..n)
            .map(|i| match i {
                0..=2 => rng.uniform_in(-2.0, 2.0),
                3 => rng.uniform_in(-3.1, 3.1),
                4 => rng.uniform_in(-1.2, 1.2),
                5 => rng.uniform_in(-1.5, 1.5),
                _ => rng.uniform_in(-1.5, 1.5),
            })
            .collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.uniform_in(-2.0, 2.0)).collect();
        let tau: Vec<f64> = (0..n).map(|_| rng.uniform_in(-5.0, 5.0)).collect();
        let m = crba(&model, &mut data, &q).clone();
        let rows: Vec<String> = (0..n)
            .map(|r| list(&m.row(r).iter().copied().collect::<Vec<_>>()))
            .collect();
        let nle = nonlinear_effects(&model, &mut data, &q, &qd).clone();
        let g = gravity_forces(&model, &mut data, &q).clone();
        let ddq = forward_dynamics(&model, &mut data, &q, &qd, &tau)?.clone();
        write!(
            out,
            "{}{{\"q\": {}, \"qd\": {}, \"tau\": {}, \"M\": [{}], \"nle\": {}, \"g\": {}, \"ddq\": {}}}",
            if s == 0 { "" } else { ", " },
            list(&q),
            list(&qd),
            list(&tau),
            rows.join(", "),
            list(nle.as_slice()),
            list(g.as_slice()),
            list(ddq.as_slice())
        )?;
    }
    out.push_str("]}");
    println!("{out}");
    Ok(())
}
