//! The crate layering holds: `cargo tree` shows no forbidden dependency (the analytic model
//! knows nothing of Rapier, wgpu or Rerun; the engine never depends on control; render and
//! record never on the engine).

use std::collections::BTreeSet;

#[test]
fn dependency_layers_hold() {
    let violations = xtask::layers::check().expect("cargo tree runs");
    assert!(
        violations.is_empty(),
        "layering violated:\n{}",
        violations.join("\n")
    );
}

/// A made-up graph in which the model depends on Rapier (through a helper crate) and on serde_json
/// directly, and the engine depends on control.
struct Broken;

impl xtask::layers::Graph for Broken {
    fn dependencies(&self, krate: &str, direct: bool) -> Result<BTreeSet<String>, String> {
        let deps: &[&str] = match (krate, direct) {
            ("uam-model", true) => &["nalgebra", "serde_json", "helper"],
            ("uam-model", false) => &["nalgebra", "serde_json", "helper", "rapier3d-f64"],
            ("uam-sim", _) => &["uam-model", "uam-control", "rapier3d-f64"],
            _ => &[],
        };
        Ok(deps.iter().map(|d| d.to_string()).collect())
    }
}

#[test]
fn the_check_reports_every_violation_of_a_broken_graph() {
    let v = xtask::layers::check_graph(&xtask::layers::rules(), &Broken).unwrap();
    let has = |s: &str| v.iter().any(|x| x == s);
    assert!(has("uam-model depends on rapier3d-f64"), "{v:?}");
    assert!(has("uam-sim depends on uam-control"), "{v:?}");
    assert!(
        v.iter()
            .any(|x| x.starts_with("uam-model has direct dependency serde_json")),
        "{v:?}"
    );
    assert!(
        v.iter()
            .any(|x| x.starts_with("uam-model has direct dependency helper")),
        "{v:?}"
    );
    assert_eq!(v.len(), 4, "{v:?}");
}
