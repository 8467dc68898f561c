//! One way to prepare a run: the same scene and overrides give the same [`Prepared`] every
//! time, and a prepared scene given another seed ([`Prepared::with_seed`], as sweeps, tuning
//! and the Python package do) is the scene prepared with that seed as an override.

use std::path::Path;

use uam_run::simulate::{Overrides, Prepared, prepare};

fn paper() -> &'static Path {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/paper.toml"
    ))
}

/// Every field, as text (the robot model has no `PartialEq`; its `Debug` shows all of it).
fn text(p: &Prepared) -> String {
    format!("{p:?}")
}

#[test]
fn a_scene_prepared_twice_is_the_same_and_a_new_seed_is_the_seed_override() {
    let o = Overrides {
        seed: Some(7),
        duration: Some(0.5),
        ..Overrides::default()
    };
    let (a, b) = (
        prepare(paper(), None, &o).unwrap(),
        prepare(paper(), None, &o).unwrap(),
    );
    assert_eq!(text(&a), text(&b));
    let plain = prepare(
        paper(),
        None,
        &Overrides {
            duration: Some(0.5),
            ..Overrides::default()
        },
    )
    .unwrap();
    assert_ne!(plain.scene.seed, 7, "the override changes something");
    assert_eq!(text(&plain.with_seed(7)), text(&a));
}
