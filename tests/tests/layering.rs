//! The crate layering holds: `cargo tree` shows no forbidden dependency (the analytic model
//! knows nothing of Rapier, wgpu or Rerun; the engine never depends on control; render and
//! record never on the engine).

#[test]
fn dependency_layers_hold() {
    let violations = xtask::layers::check().expect("cargo tree runs");
    assert!(
        violations.is_empty(),
        "layering violated:\n{}",
        violations.join("\n")
    );
}

#[test]
fn the_rule_for_the_model_forbids_the_heavy_crates() {
    let rules = xtask::layers::rules();
    let model = rules.iter().find(|r| r.krate == "uam-model").unwrap();
    for heavy in ["rapier3d-f64", "wgpu", "rerun"] {
        assert!(model.forbidden.contains(&heavy));
    }
}
