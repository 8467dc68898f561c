//! Argument parsing helpers shared by the subcommands.

use std::path::PathBuf;

use uam_model::robot::PackagePath;

/// Parses `"a,b,c"` into exactly `n` finite numbers (negative numbers allowed).
pub(crate) fn parse_list(s: &str, n: usize) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != n {
        return Err(format!(
            "expected {n} comma-separated numbers, found {}",
            parts.len()
        ));
    }
    parts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let v: f64 = p
                .parse()
                .map_err(|_| format!("value {} (`{p}`) is not a number", i + 1))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("value {} (`{p}`) is not finite", i + 1))
            }
        })
        .collect()
}

/// A clap value parser for a list of `N` numbers.
pub(crate) fn list<const N: usize>(s: &str) -> Result<[f64; N], String> {
    let v = parse_list(s, N)?;
    Ok(std::array::from_fn(|i| v[i]))
}

/// A finite number (for `--e`, `--de`, ...).
pub(crate) fn finite(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("`{s}` is not a finite number")),
    }
}

/// A positive, finite number of seconds (for `--duration`).
pub(crate) fn positive_seconds(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) if v.is_finite() => Err(format!("{v} s: must be positive")),
        _ => Err(format!("`{s}` is not a finite number of seconds")),
    }
}

/// A clap value enum over a library enum whose `name()` is the one home of its names.
#[cfg_attr(not(feature = "render"), allow(unused_macros))]
macro_rules! named_value_enum {
    ($(#[$doc:meta])* $arg:ident, $inner:ty, [$($v:expr),+ $(,)?]) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub(crate) struct $arg(pub(crate) $inner);

        impl clap::ValueEnum for $arg {
            fn value_variants<'a>() -> &'a [Self] {
                &[$($arg($v)),+]
            }

            fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
                Some(clap::builder::PossibleValue::new(self.0.name()))
            }
        }
    };
}

/// `--controller`: a kind's name (`dob-flc`, `dob-pd`, `dob-task`; every one of
/// [`uam_control::ControllerKind::ALL`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct ControllerArg(pub(crate) uam_control::ControllerKind);

impl clap::ValueEnum for ControllerArg {
    fn value_variants<'a>() -> &'a [Self] {
        static ALL: std::sync::LazyLock<Vec<ControllerArg>> = std::sync::LazyLock::new(|| {
            uam_control::ControllerKind::ALL
                .iter()
                .map(|k| ControllerArg(*k))
                .collect()
        });
        &ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        // A test-only kind is accepted but not offered in `--help`.
        Some(clap::builder::PossibleValue::new(self.0.name()).hide(self.0.is_test_only()))
    }
}

#[cfg(feature = "render")]
named_value_enum!(
    /// `--camera`: `chase`, `fixed` or `side`.
    CameraArg,
    uam_render::CameraMode,
    [
        uam_render::CameraMode::Chase,
        uam_render::CameraMode::Fixed,
        uam_render::CameraMode::Side
    ]
);

/// Scene overrides shared by `run`, `compare` and `render`.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct OverrideArgs {
    /// Seed for noise and gusts (default: the scene's).
    #[arg(long)]
    pub(crate) seed: Option<u64>,
    /// Simulated duration in seconds (default: the scene's).
    #[arg(long, value_parser = positive_seconds)]
    pub(crate) duration: Option<f64>,
    /// Robot URDF (default: the scene's, else robot/aerial_manipulator.urdf where it exists, else
    /// the robot compiled in).
    #[arg(long, value_name = "PATH")]
    pub(crate) robot: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) packages: PackagePathArg,
}

impl OverrideArgs {
    /// The overrides, with `controller` if given.
    pub(crate) fn overrides(
        &self,
        controller: Option<uam_control::ControllerKind>,
    ) -> uam_run::simulate::Overrides {
        uam_run::simulate::Overrides {
            controller,
            seed: self.seed,
            duration: self.duration,
            engine: None,
            package_paths: self.packages.dirs.clone(),
        }
    }
}

/// The `--robot` option.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct RobotArg {
    /// URDF of the robot; its robot data file is the same path with `.toml` (default:
    /// robot/aerial_manipulator.urdf if the working directory has it, else the robot compiled
    /// in).
    #[arg(long, value_name = "PATH")]
    pub(crate) robot: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) packages: PackagePathArg,
}

/// The `--package-path` option of every command that loads a robot: the model queries, `robot`,
/// and the runs (`run`, `compare`, `render`, `sweep`, `study`, `tune`).
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct PackagePathArg {
    /// A folder where the URDF's `package://NAME/...` meshes are searched (`DIR/NAME`, or DIR
    /// itself where it is package NAME); repeatable, searched in order before
    /// `ROS_PACKAGE_PATH`, the robot data file's `package_paths` and the URDF's own folder.
    #[arg(long = "package-path", value_name = "DIR")]
    pub(crate) dirs: Vec<PathBuf>,
}

impl PackagePathArg {
    /// The search path: these folders, then `ROS_PACKAGE_PATH`'s.
    pub(crate) fn path(&self) -> PackagePath {
        PackagePath::from_env(&self.dirs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_parse_negative_numbers_and_reject_bad_counts() {
        assert_eq!(list::<3>("-1,0,2.5").unwrap(), [-1.0, 0.0, 2.5]);
        assert!(list::<3>("1,2").unwrap_err().contains("expected 3"));
        assert!(list::<2>("1,x").unwrap_err().contains("`x`"));
        assert!(list::<1>("nan").unwrap_err().contains("not finite"));
    }
}
