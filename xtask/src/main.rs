//! `cargo xtask <task>`: developer tasks for uam.

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <task>

tasks:
  ci       what CI runs: fmt check, layering check, clippy, tests (release), `headless`,
           `vendor`, `python`
  headless the CLI without its default features (no Rerun, no wgpu): its tree, its build
           (target/headless/uam), its refusals, and the paper scene's first second against the
           full binary
  layers   check the dependency rules between crates
  vendor   the tests of the patched dependencies in vendor/ (see vendor/README.md)
  python   the Python package's tests: .venv, pip install ./python, pytest python/tests";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("ci") => xtask::ci::main(),
        Some("headless") => xtask::headless::main(),
        Some("layers") => xtask::layers::main(),
        Some("python") => xtask::python::main(),
        Some("vendor") => xtask::vendor::main(),
        Some("-h" | "--help" | "help") | None => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Some(other) => Err(format!("unknown task `{other}`\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
