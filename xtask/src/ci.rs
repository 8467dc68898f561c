//! `cargo xtask ci`: exactly what CI runs, in order: format check, lints, layering, tests,
//! the headless CLI (built without its default features and checked), the patched
//! dependencies' tests, the Python package's tests.

use crate::{cargo, run};

/// The subcommand.
pub fn main() -> Result<(), String> {
    let mut fmt = cargo();
    fmt.args(["fmt", "--all", "--", "--check"]);
    run(fmt)?;
    crate::layers::main()?;
    let mut clippy = cargo();
    clippy.args([
        "clippy",
        "--release",
        "--workspace",
        "--all-targets",
        "--",
        "-D",
        "warnings",
    ]);
    run(clippy)?;
    let mut test = cargo();
    test.args(["test", "--release", "--workspace"]);
    run(test)?;
    crate::headless::main()?;
    crate::vendor::main()?;
    crate::python::main()
}
