//! `uam`: the command-line entry point of the uam aerial-manipulation stack.
//!
//! Results go to stdout as JSON (or to files under `--out`; `uam robot` prints text unless
//! `--json`), errors to stderr as one line
//! (clap's usage errors keep their usage lines). Exit codes: 0 success, 1 a validation
//! tolerance failed (or `ik --require-within-limits` found none), 2 bad input (refused before
//! the work started), 3 a run diverged, 4 an output could not be written after the work
//! started (a full disk, a folder made read-only), 130 interrupted (SIGINT, SIGTERM) — the
//! last three after writing everything that could be written.

mod args;
mod batch_progress;
mod features;
mod fuzzy_cmds;
mod model_cmds;
mod progress;
mod recording;
#[cfg(not(feature = "render"))]
mod render_absent;
#[cfg(feature = "render")]
mod render_cmds;
mod robot_cmd;
mod run_cmds;
mod signals;
mod study_cmds;
mod tune_cmds;

use std::process::ExitCode;

use clap::{Parser, Subcommand};
// Without the `render` feature, `uam render` is listed and refuses to run.
#[cfg(not(feature = "render"))]
use render_absent as render_cmds;

/// uam: simulate and control an unmanned aerial manipulator.
#[derive(Debug, Parser)]
#[command(name = "uam", version = features::version(), about, long_about = None, arg_required_else_help = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
#[command(allow_negative_numbers = true)]
enum Command {
    /// Forward kinematics of the end effector (Eq. 1-3).
    #[command(allow_negative_numbers = true)]
    Fk(model_cmds::FkArgs),
    /// Inverse kinematics at phi = theta = 0 (Eq. 7-14).
    #[command(allow_negative_numbers = true)]
    Ik(model_cmds::IkArgs),
    /// Mass matrix, Coriolis forces and gravity (Eq. 30).
    #[command(allow_negative_numbers = true)]
    Model(model_cmds::ModelArgs),
    /// A robot of any tree and rotor layout: coordinates, masses, the rotors' effectiveness
    /// matrix, its rank and the hover thrusts.
    Robot(robot_cmd::RobotArgs),
    /// One evaluation of the normalized fuzzy controller (Table 1).
    #[command(allow_negative_numbers = true)]
    Fuzzy(fuzzy_cmds::FuzzyArgs),
    /// The fuzzy controller's control surface as CSV (and PNG).
    #[command(allow_negative_numbers = true)]
    FuzzySurface(fuzzy_cmds::SurfaceArgs),
    /// Run a scene headless: summary.json, timeseries.csv and plots in --out.
    #[command(allow_negative_numbers = true)]
    Run(run_cmds::RunArgs),
    /// Run a scene with several controllers (default DOb-FLC and DOb-PD) and compare them.
    #[command(allow_negative_numbers = true)]
    Compare(run_cmds::CompareArgs),
    /// Run a scene over seeds, controllers and varied scene keys: runs.csv, resumable, sharded.
    #[command(allow_negative_numbers = true)]
    Sweep(study_cmds::SweepArgs),
    /// Merge the shards of a sweep into one folder.
    SweepMerge(study_cmds::MergeArgs),
    /// Paired comparison of controllers (default DOb-FLC against DOb-PD) over seeds, with
    /// statistics.
    #[command(allow_negative_numbers = true)]
    Study(study_cmds::StudyArgs),
    /// Tune one controller's gains on training seeds (particle swarm, until it converges).
    #[command(allow_negative_numbers = true)]
    Tune(tune_cmds::TuneArgs),
    /// Check the analytic dynamics against the physics engine.
    #[command(allow_negative_numbers = true)]
    ValidateDynamics(run_cmds::ValidateArgs),
    /// Render a scene (or a saved run) off-screen to an MP4 video or PNG frames.
    #[command(allow_negative_numbers = true)]
    #[cfg_attr(
        not(feature = "render"),
        command(after_help = "Not in this build: it needs the `render` feature (a default one).")
    )]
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
    /// A run was interrupted by a signal (its outputs are written): exit 130.
    Interrupted(String),
    /// An output could not be written after the work started (what could be written is):
    /// exit 4. The message names the first write that failed.
    Output(String),
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        if uam_run::output::is_output_failure(&e) {
            Failure::Output(format!("{e:#}"))
        } else {
            Failure::Usage(e)
        }
    }
}

impl From<uam_study::driver::DriverError> for Failure {
    fn from(e: uam_study::driver::DriverError) -> Self {
        match e {
            uam_study::driver::DriverError::Usage(e) => Failure::Usage(e),
            uam_study::driver::DriverError::Output(e) => Failure::Output(format!("{e:#}")),
            uam_study::driver::DriverError::Interrupted(m) => Failure::Interrupted(m),
        }
    }
}

fn print_json(v: &serde_json::Value) {
    print_stdout(&serde_json::to_string(v).expect("JSON values serialize"));
}

/// Prints `text` and a newline on stdout; a closed stdout (`uam model ... | head -c 100`) ends
/// the command quietly, as a closed pipe ends a shell tool, instead of a panic.
pub(crate) fn print_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = writeln!(out, "{text}").and_then(|_| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to stdout: {e}");
        std::process::exit(4);
    }
}

/// `text` with its control characters (a newline, an escape sequence planted in a file
/// name) written as escapes, so that an error line is one line and cannot drive the terminal.
pub(crate) fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

fn run(cli: Cli) -> Result<(), Failure> {
    match &cli.command {
        Command::Fk(a) => print_json(&model_cmds::fk(a)?),
        Command::Ik(a) => print_json(&model_cmds::ik(a)?),
        Command::Model(a) => print_json(&model_cmds::model(a)?),
        Command::Robot(a) => robot_cmd::robot(a)?,
        Command::Fuzzy(a) => print_json(&fuzzy_cmds::fuzzy(a)),
        Command::FuzzySurface(a) => print_json(&fuzzy_cmds::surface(a)?),
        Command::Run(a) => print_json(&run_cmds::run(a)?),
        Command::Compare(a) => print_json(&run_cmds::compare(a)?),
        Command::Render(a) => print_json(&render_cmds::render(a)?),
        Command::Sweep(a) => print_json(&study_cmds::sweep(a)?),
        Command::SweepMerge(a) => print_json(&study_cmds::sweep_merge(a)?),
        Command::Study(a) => print_json(&study_cmds::study_cmd(a)?),
        Command::Tune(a) => print_json(&tune_cmds::tune(a)?),
        Command::ValidateDynamics(a) => {
            run_cmds::validate_dynamics(a)?;
        }
    }
    Ok(())
}

#[cfg(feature = "render")]
/// Gives the process a private runtime folder when `XDG_RUNTIME_DIR` is unset or unusable, so
/// that graphics loaders (Vulkan, EGL) do not print "error: XDG_RUNTIME_DIR is invalid" on a
/// run that succeeds.
fn runtime_dir() {
    let usable = std::env::var_os("XDG_RUNTIME_DIR")
        .map(std::path::PathBuf::from)
        .is_some_and(|d| d.is_absolute() && d.is_dir());
    if usable {
        return;
    }
    #[cfg(unix)]
    let owner = {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata("/proc/self").map_or(0, |m| m.uid())
    };
    #[cfg(not(unix))]
    let owner = 0;
    let dir = std::env::temp_dir().join(format!("uam-runtime-{owner}"));
    if std::fs::create_dir_all(&dir).is_ok() {
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
        }
        // SAFETY: called first thing in `main`, before any other thread exists, so nothing
        // reads the environment concurrently.
        #[allow(unsafe_code)]
        unsafe {
            std::env::set_var("XDG_RUNTIME_DIR", &dir);
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version go to stdout with 0; usage errors print clap's whole
            // message (what is wrong, the usage line, where to look) and exit 2.
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    #[cfg(feature = "render")]
    if matches!(cli.command, Command::Render(_)) {
        runtime_dir();
    }
    // A long check before a run (the tool path's) stops at the first signal and shows its
    // progress after a second.
    uam_run::pre_run::set_hooks(uam_run::pre_run::Hooks {
        stop: signals::received,
        progress: |what, done| eprintln!("{what}: {:.0} % done", 100.0 * done),
    });
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // Work stopped by a signal before it started (a long check): 130, as for a run.
        Err(Failure::Usage(e)) if signals::received().is_some() => {
            eprintln!(
                "interrupted: {}",
                printable(&format!("{e:#}").replace('\n', " "))
            );
            ExitCode::from(130)
        }
        Err(Failure::Usage(e)) => {
            eprintln!("error: {}", printable(&format!("{e:#}").replace('\n', " ")));
            ExitCode::from(2)
        }
        Err(Failure::Tolerance(m)) => {
            eprintln!("error: {}", printable(&m));
            ExitCode::from(1)
        }
        Err(Failure::Diverged(m)) => {
            eprintln!("error: run diverged: {}", printable(&m));
            ExitCode::from(3)
        }
        Err(Failure::Interrupted(m)) => {
            eprintln!("interrupted: {}", printable(&m));
            ExitCode::from(130)
        }
        Err(Failure::Output(m)) => {
            eprintln!("error: output failed: {}", printable(&m));
            ExitCode::from(4)
        }
    }
}
