//! Prints the effectiveness matrix of a rotor set (`uam_model::rotor_set`), for
//! `scripts/check_rotor_set_crocoddyl.py`: the file holds a `[rotors]` table in the robot data
//! file's schema; the output is six lines (force x, y, z, torque x, y, z), one number per rotor.
//!
//!     cargo run --release -p uam-model --example effectiveness -- rotors.toml
#![allow(missing_docs)]

use std::process::ExitCode;

use uam_model::robot_data::RotorsData;
use uam_model::rotor_set::RotorSet;

#[derive(serde::Deserialize)]
struct File {
    rotors: RotorsData,
}

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: effectiveness ROTORS.toml");
        return ExitCode::from(2);
    };
    let set = std::fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|text| toml::from_str::<File>(&text).map_err(|e| e.to_string()))
        .and_then(|f| RotorSet::from_data(&f.rotors).map_err(|e| e.to_string()));
    match set {
        Ok(set) => {
            let e = set.effectiveness();
            for k in 0..6 {
                let row: Vec<String> = (0..set.len()).map(|j| format!("{:?}", e[(k, j)])).collect();
                println!("{}", row.join(" "));
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{path}: {e}");
            ExitCode::from(2)
        }
    }
}
