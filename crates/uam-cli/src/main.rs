//! `uam`: the command-line entry point of the uam aerial-manipulation stack.
//!
//! Results go to stdout as JSON (or to files under `--out`), errors to stderr as one line.
//! Exit codes: 0 success, 1 a validation tolerance failed, 2 bad input, 3 a run diverged.

mod args;
mod fuzzy_cmds;
mod model_cmds;
mod render_cmds;
mod run_cmds;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// uam: simulate and control an unmanned aerial manipulator.
#[derive(Debug, Parser)]
#[command(name = "uam", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Forward kinematics of the end effector (Eq. 1-3).
    Fk(model_cmds::FkArgs),
    /// Inverse kinematics at phi = theta = 0 (Eq. 7-14).
    Ik(model_cmds::IkArgs),
    /// Mass matrix, Coriolis forces and gravity (Eq. 30).
    Model(model_cmds::ModelArgs),
    /// One evaluation of the normalized fuzzy controller (Table 1).
    Fuzzy(fuzzy_cmds::FuzzyArgs),
    /// The fuzzy controller's control surface as CSV (and PNG).
    FuzzySurface(fuzzy_cmds::SurfaceArgs),
    /// Run a scene headless: summary.json, timeseries.csv and plots in --out.
    Run(run_cmds::RunArgs),
    /// Run a scene with both controllers and compare them.
    Compare(run_cmds::CompareArgs),
    /// Check the analytic dynamics against the physics engine.
    ValidateDynamics(run_cmds::ValidateArgs),
    /// Render a scene (or a saved run) off-screen to an MP4 video or PNG frames.
    Render(render_cmds::RenderArgs),
}

/// How a command failed, mapped to the exit code.
#[derive(Debug)]
pub(crate) enum Failure {
    /// Bad input: exit 2.
    Usage(anyhow::Error),
    /// A validation tolerance failed: exit 1.
    Tolerance(String),
    /// A run diverged (its outputs are written): exit 3.
    Diverged(String),
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure::Usage(e)
    }
}

fn print_json(v: &serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string(v).expect("JSON values serialize")
    );
}

fn run(cli: Cli) -> Result<(), Failure> {
    match &cli.command {
        Command::Fk(a) => print_json(&model_cmds::fk(a)?),
        Command::Ik(a) => print_json(&model_cmds::ik(a)?),
        Command::Model(a) => print_json(&model_cmds::model(a)?),
        Command::Fuzzy(a) => print_json(&fuzzy_cmds::fuzzy(a)),
        Command::FuzzySurface(a) => print_json(&fuzzy_cmds::surface(a)?),
        Command::Run(a) => print_json(&run_cmds::run(a)?),
        Command::Compare(a) => print_json(&run_cmds::compare(a)?),
        Command::Render(a) => print_json(&render_cmds::render(a)?),
        Command::ValidateDynamics(a) => {
            run_cmds::validate_dynamics(a)?;
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help, --version
            print!("{e}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let rendered = e.to_string();
            let line = rendered.lines().next().unwrap_or("invalid arguments");
            eprintln!("{line}");
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(e)) => {
            eprintln!("error: {}", format!("{e:#}").replace('\n', " "));
            ExitCode::from(2)
        }
        Err(Failure::Tolerance(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(1)
        }
        Err(Failure::Diverged(m)) => {
            eprintln!("error: run diverged: {m}");
            ExitCode::from(3)
        }
    }
}
