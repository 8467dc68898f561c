//! `cargo xtask layers`: the dependency rules between crates, checked with `cargo tree`.
//!
//! The analytic model depends on nalgebra, urdf-rs, mesh-loader, serde, thiserror and toml
//! only; control
//! depends on the model; the estimator (`uam-estimate`) on the model only (and PX4's `ekf2`
//! behind its feature `px4-ekf2`); the engine on the
//! model (never on control); render and record read plain records and know nothing of the
//! physics engine; scenes and runs (`uam-run`) tie model, control, estimator and engine
//! together without a visualizer or a command line, and never depend on the studies layer
//! (`uam-study`: sweeps, studies, tuning) that stands on them; only the CLI adds them, each behind a
//! default feature (without them, its tree has neither Rerun nor wgpu).

use std::collections::BTreeSet;

use crate::cargo;

/// One crate's rule.
pub struct Rule {
    /// The crate.
    pub krate: &'static str,
    /// Crates that must not appear anywhere in its normal dependency tree.
    pub forbidden: &'static [&'static str],
    /// If set, the only direct normal dependencies allowed.
    pub direct_only: Option<&'static [&'static str]>,
}

/// The rules of this workspace.
pub fn rules() -> Vec<Rule> {
    vec![
        Rule {
            krate: "uam-model",
            forbidden: &[
                "rapier3d-f64",
                "rapier3d",
                "parry3d-f64",
                "parry3d",
                "wgpu",
                "rerun",
                "uam-control",
                "uam-sim",
                "uam-render",
                "uam-record",
            ],
            direct_only: Some(&[
                "nalgebra",
                "urdf-rs",
                "mesh-loader",
                "serde",
                "thiserror",
                "toml",
            ]),
        },
        Rule {
            krate: "uam-control",
            forbidden: &[
                "rapier3d-f64",
                "rapier3d",
                "parry3d-f64",
                "parry3d",
                "wgpu",
                "rerun",
                "uam-sim",
                "uam-render",
                "uam-record",
            ],
            direct_only: None,
        },
        Rule {
            krate: "uam-estimate",
            forbidden: &[
                "rapier3d-f64",
                "rapier3d",
                "parry3d-f64",
                "parry3d",
                "wgpu",
                "rerun",
                "uam-control",
                "uam-sim",
                "uam-render",
                "uam-record",
            ],
            // `ekf2`: PX4's EKF2, behind the feature `px4-ekf2` (a second estimator).
            direct_only: Some(&["uam-model", "nalgebra", "serde", "thiserror", "ekf2"]),
        },
        Rule {
            krate: "uam-sim",
            forbidden: &["uam-control", "wgpu", "rerun", "uam-render", "uam-record"],
            direct_only: None,
        },
        Rule {
            krate: "uam-run",
            forbidden: &[
                "wgpu",
                "rerun",
                "uam-render",
                "uam-record",
                "clap",
                "indicatif",
                "signal-hook",
                // The core never reaches up into the studies layer (nor pulls in its search
                // and statistics crates).
                "uam-study",
                "argmin",
                "statrs",
            ],
            direct_only: None,
        },
        Rule {
            krate: "uam-study",
            forbidden: &[
                "wgpu",
                "rerun",
                "uam-render",
                "uam-record",
                "clap",
                "indicatif",
                "signal-hook",
                "uam-cli",
            ],
            direct_only: None,
        },
        Rule {
            krate: "uam-py",
            forbidden: &[
                "wgpu",
                "rerun",
                "uam-render",
                "uam-record",
                "clap",
                "uam-cli",
            ],
            direct_only: None,
        },
        Rule {
            krate: "uam-render",
            forbidden: &[
                "rapier3d-f64",
                "rapier3d",
                "parry3d-f64",
                "parry3d",
                "rerun",
                "uam-sim",
                "uam-control",
                "uam-record",
            ],
            direct_only: None,
        },
        Rule {
            krate: "uam-record",
            forbidden: &[
                "rapier3d-f64",
                "rapier3d",
                "parry3d-f64",
                "parry3d",
                "wgpu",
                "uam-sim",
                "uam-control",
                "uam-render",
            ],
            direct_only: None,
        },
    ]
}

fn tree(krate: &str, depth: Option<u32>) -> Result<BTreeSet<String>, String> {
    let mut c = cargo();
    c.args([
        "tree", "--quiet", "-p", krate, "-e", "normal", "--prefix", "none", "--format", "{p}",
    ]);
    if let Some(d) = depth {
        c.args(["--depth", &d.to_string()]);
    }
    let out = c
        .output()
        .map_err(|e| format!("cannot run cargo tree: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo tree -p {krate} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .filter(|n| *n != krate)
        .map(str::to_string)
        .collect())
}

/// A crate's dependencies as `cargo tree` lists them.
pub trait Graph {
    /// Every normal dependency of `krate`, transitively (`direct: false`) or direct only.
    fn dependencies(&self, krate: &str, direct: bool) -> Result<BTreeSet<String>, String>;
}

/// The workspace's real graph, from `cargo tree`.
pub struct CargoTree;

impl Graph for CargoTree {
    fn dependencies(&self, krate: &str, direct: bool) -> Result<BTreeSet<String>, String> {
        tree(krate, direct.then_some(1))
    }
}

/// Checks `rules` on `graph`; returns the violations (empty when the layering holds).
pub fn check_graph(rules: &[Rule], graph: &dyn Graph) -> Result<Vec<String>, String> {
    let mut violations = Vec::new();
    for rule in rules {
        let all = graph.dependencies(rule.krate, false)?;
        for f in rule.forbidden {
            if all.contains(*f) {
                violations.push(format!("{} depends on {f}", rule.krate));
            }
        }
        if let Some(allowed) = rule.direct_only {
            for d in graph.dependencies(rule.krate, true)? {
                if !allowed.contains(&d.as_str()) {
                    violations.push(format!(
                        "{} has direct dependency {d}; only {} are allowed",
                        rule.krate,
                        allowed.join(", ")
                    ));
                }
            }
        }
    }
    Ok(violations)
}

/// Where crate `krate`'s manifest lives in the workspace: `crates/<name>/`, except the
/// Python package's crate (`python/`).
fn manifest_dir(krate: &str) -> std::path::PathBuf {
    let root = crate::workspace_root();
    match krate {
        "uam-py" => root.join("python"),
        _ => root.join("crates").join(krate),
    }
}

/// The rules of the crates the workspace has (a layer not built yet has nothing to check).
fn present_rules() -> Vec<Rule> {
    rules()
        .into_iter()
        .filter(|r| manifest_dir(r.krate).join("Cargo.toml").exists())
        .collect()
}

/// Checks every rule on the workspace; returns the violations (empty when the layering holds).
pub fn check() -> Result<Vec<String>, String> {
    let mut violations = check_graph(&present_rules(), &CargoTree)?;
    // The CLI without its default features: neither Rerun nor wgpu.
    violations.extend(crate::headless::tree_violations()?);
    Ok(violations)
}

/// The subcommand.
pub fn main() -> Result<(), String> {
    let v = check()?;
    if v.is_empty() {
        eprintln!("layers: ok ({} crates checked)", present_rules().len());
        Ok(())
    } else {
        Err(format!("layering violated:\n  {}", v.join("\n  ")))
    }
}
