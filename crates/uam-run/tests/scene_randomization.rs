//! A scene's `[randomize]` table: a run draws each key from its seed, records the draws in its
//! summary, and flies exactly as the same scene with the drawn numbers written into it (an
//! independent construction of the same run); another seed draws other values.

use std::path::{Path, PathBuf};

use uam_run::randomization::Drawn;
use uam_run::scene::EngineKind;
use uam_run::simulate::{Overrides, prepare, simulate};
use uam_run::summary::RunSummary;
use uam_sim::run_types::CollectFrames;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs scene text `text` for 1 s on the analytic engine with `seed`.
fn run(text: &str, seed: u64, name: &str) -> (RunSummary, Vec<uam_model::record::Frame>) {
    let dir = std::env::temp_dir().join(format!("uam_scene_randomization_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let o = Overrides {
        engine: Some(EngineKind::Analytic),
        duration: Some(1.0),
        seed: Some(seed),
        ..Overrides::default()
    };
    let p = prepare(
        &path,
        Some(&root().join("robot/aerial_manipulator.urdf")),
        &o,
    )
    .unwrap();
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    (RunSummary::new(&p, &out), frames.0)
}

fn hover() -> String {
    std::fs::read_to_string(root().join("scenes/hover.toml")).unwrap()
}

fn one(d: &Drawn) -> f64 {
    match d {
        Drawn::One(x) => *x,
        Drawn::Many(v) => panic!("one draw expected, got {v:?}"),
    }
}

#[test]
fn a_randomized_run_is_the_scene_with_its_draws_written_in() {
    let randomized = format!(
        "{}\n[randomize]\nwind.mean_speed = [0.5, 4.0]\nnoise.std = [1e-3, 9e-3]\n",
        hover()
    );
    let (a, frames_a) = run(&randomized, 11, "randomized.toml");
    let drawn = a.randomized.clone().expect("the summary records the draws");
    let wind = one(&drawn["wind.mean_speed"]);
    let std = one(&drawn["noise.std"]);
    assert!(
        (0.5..=4.0).contains(&wind) && (1e-3..=9e-3).contains(&std),
        "{drawn:?}"
    );

    // The same scene with the drawn numbers written into its tables, no [randomize].
    let explicit = hover()
        .replace("mean_speed = 2.0", &format!("mean_speed = {wind:?}"))
        .replace("std = 5e-3", &format!("std = {std:?}"));
    assert_ne!(explicit, hover(), "the edits must apply");
    let (b, frames_b) = run(&explicit, 11, "explicit.toml");
    assert!(b.randomized.is_none());
    assert_eq!(frames_a.len(), frames_b.len());
    assert!(
        frames_a == frames_b,
        "the randomized run differs from its explicit scene"
    );

    // Reproducible from the seed; another seed draws another wind.
    let (again, frames_again) = run(&randomized, 11, "randomized.toml");
    assert_eq!(again.randomized, a.randomized);
    assert!(frames_again == frames_a);
    let (other, _) = run(&randomized, 12, "randomized.toml");
    assert_ne!(one(&other.randomized.unwrap()["wind.mean_speed"]), wind);
}

#[test]
fn a_heavier_plant_is_a_model_error_the_controller_rejects() {
    // The robot's bodies 10 % heavier: the controller keeps the nominal model, so the body sags
    // at first (the observer then takes up the extra weight) where the nominal run does not.
    let heavy = format!("{}\n[randomize]\nrobot.mass_scale = [1.1, 1.1]\n", hover());
    let (h, frames_h) = run(&heavy, 3, "heavy.toml");
    let (n, frames_n) = run(&hover(), 3, "nominal.toml");
    assert_eq!(
        h.randomized.unwrap()["robot.mass_scale"],
        Drawn::Many(vec![1.1, 1.1, 1.1])
    );
    let min_z =
        |f: &[uam_model::record::Frame]| f.iter().map(|f| f.q[2]).fold(f64::INFINITY, f64::min);
    assert!(
        min_z(&frames_h) < min_z(&frames_n) - 1e-3,
        "heavier {} vs nominal {}",
        min_z(&frames_h),
        min_z(&frames_n)
    );
    assert!(h.complete && n.complete);
}
