//! The optional parts of the tool: the cargo features of `uam-cli` (both in `default`) and what
//! a command or flag of a build without its feature says.

use anyhow::anyhow;

/// An optional part of the tool, named after its cargo feature.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Feature {
    /// Rerun recordings (`uam run --rerun`, `--rerun-connect`): uam-record and Rerun's SDK.
    Rerun,
    /// Off-screen videos (`uam render`): uam-render, wgpu and the H.264 encoder.
    Render,
}

impl Feature {
    /// Every optional part, in the order `--version` lists them.
    pub(crate) const ALL: [Feature; 2] = [Feature::Rerun, Feature::Render];

    /// The cargo feature's name.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Feature::Rerun => "rerun",
            Feature::Render => "render",
        }
    }

    /// Whether this binary was built with it.
    pub(crate) fn enabled(self) -> bool {
        match self {
            Feature::Rerun => cfg!(feature = "rerun"),
            Feature::Render => cfg!(feature = "render"),
        }
    }

    /// The error of `what` (a command or a flag, as the user wrote it) in a build without this
    /// feature: bad input, exit 2. It says how to build a binary that has it.
    pub(crate) fn missing(self, what: &str) -> anyhow::Error {
        let f = self.name();
        anyhow!(
            "`{what}` needs the `{f}` feature, which this uam was built without: build with \
             `cargo build --release` (default features) or add `--features {f}`"
        )
    }

    /// `Ok` when this binary has the feature, else [`Feature::missing`] for `what`.
    pub(crate) fn require(self, what: &str) -> anyhow::Result<()> {
        if self.enabled() {
            Ok(())
        } else {
            Err(self.missing(what))
        }
    }
}

/// `uam --version`: the package version and the features this binary has, e.g.
/// `0.1.0 (rerun, render)`, or `0.1.0 (without rerun, render)` for a headless build.
pub(crate) fn version() -> &'static str {
    static VERSION: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    VERSION.get_or_init(|| {
        let names = |on: bool| {
            Feature::ALL
                .iter()
                .filter(|f| f.enabled() == on)
                .map(|f| f.name())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (with, without) = (names(true), names(false));
        let which = match (with.is_empty(), without.is_empty()) {
            (_, true) => with,
            (true, false) => format!("without {without}"),
            (false, false) => format!("{with}; without {without}"),
        };
        format!("{} ({which})", env!("CARGO_PKG_VERSION"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_feature_names_the_feature_the_flag_and_the_build_command() {
        for (feature, what) in [
            (Feature::Render, "uam render"),
            (Feature::Rerun, "--rerun"),
            (Feature::Rerun, "--rerun-connect"),
        ] {
            let m = format!("{:#}", feature.missing(what));
            assert!(m.starts_with(&format!("`{what}` needs the `{}` feature", feature.name())));
            assert!(
                m.contains("`cargo build --release` (default features)"),
                "{m}"
            );
            assert!(
                m.contains(&format!("`--features {}`", feature.name())),
                "{m}"
            );
            assert!(!m.contains('\n'), "one line: {m}");
        }
    }

    #[test]
    fn require_refuses_exactly_the_features_this_build_lacks() {
        assert_eq!(
            Feature::Rerun.require("--rerun").is_ok(),
            cfg!(feature = "rerun")
        );
        assert_eq!(
            Feature::Render.require("uam render").is_ok(),
            cfg!(feature = "render")
        );
    }

    #[test]
    fn the_version_lists_each_feature_once_as_built_or_missing() {
        let v = version();
        assert!(v.starts_with(env!("CARGO_PKG_VERSION")), "{v}");
        let without = v.find("without").unwrap_or(usize::MAX);
        for f in Feature::ALL {
            assert_eq!(v.matches(f.name()).count(), 1, "{v}");
            let at = v.find(f.name()).expect("listed");
            assert_eq!(at < without, f.enabled(), "{f:?}: {v}");
        }
    }
}
