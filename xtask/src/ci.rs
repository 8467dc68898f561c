//! `cargo xtask ci`: exactly what CI runs, in order: format check, layering, lints (with and
//! without the CLI's default features), tests,
//! the headless CLI (built without its default features and checked), the patched
//! dependencies' tests, the Python package's tests.

use crate::{cargo, run};

/// The subcommand.
pub fn main() -> Result<(), String> {
    let mut fmt = cargo();
    fmt.args(["fmt", "--all", "--", "--check"]);
    run(fmt)?;
    crate::layers::main()?;
    // Both builds of the CLI: with its default features and without (`cargo xtask headless`);
    // the second checks uam-cli again and nothing else.
    for features in [&[][..], &["--no-default-features"][..]] {
        let mut clippy = cargo();
        clippy
            .args(["clippy", "--release", "--workspace", "--all-targets"])
            .args(features)
            .args(["--", "-D", "warnings"]);
        run(clippy)?;
    }
    let mut test = cargo();
    test.args(["test", "--release", "--workspace"]);
    run(test)?;
    crate::headless::main()?;
    crate::vendor::main()?;
    crate::python::main()
}
