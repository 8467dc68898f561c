//! Gains files (`--gains FILE`, written by `uam tune` as `gains.toml`): a `[controller]` table
//! with the FLC's scaling factors (`[controller.fuzzy]`: `k_e`, `k_de`, `k_u`) and/or the PD's
//! gains (`[controller.pd]`: `kp`, `kd`), eight numbers each in the order of `q`. Applied on top
//! of a scene's controller, then checked as the scene's own would be.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use serde::{Deserialize, Serialize};
use uam_control::ControllerConfig;
use uam_control::config::{FuzzyGains, PdGains};

/// The `[controller]` table of a gains file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// The FLC's scaling factors, if set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuzzy: Option<FuzzyGains>,
    /// The PD's gains, if set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pd: Option<PdGains>,
}

/// A gains file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainsFile {
    /// The gains.
    pub controller: Gains,
}

/// A gains file read from disk, with what identifies it.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedGains {
    /// The file as given.
    pub path: PathBuf,
    /// `sha256:` and the hex SHA-256 of its bytes.
    pub hash: String,
    /// Its content.
    pub gains: Gains,
}

impl Gains {
    /// Applies these gains to `c` and checks the result (the error names the field).
    pub fn apply(&self, c: &mut ControllerConfig) -> anyhow::Result<()> {
        if let Some(f) = &self.fuzzy {
            c.fuzzy = f.clone();
        }
        if let Some(pd) = &self.pd {
            c.pd = Some(pd.clone());
        }
        c.validate().map_err(|e| anyhow!("controller: {e}"))
    }

    /// The file's text, with a comment header (each line prefixed with `# `).
    pub fn to_toml(&self, header: &str) -> String {
        let mut s = String::new();
        for l in header.lines() {
            s.push_str("# ");
            s.push_str(l);
            s.push('\n');
        }
        let body = toml::to_string(&GainsFile {
            controller: self.clone(),
        })
        .expect("gains serialize");
        s.push_str(&body);
        s
    }
}

/// Reads the gains file at `path` and applies it to a run's controller settings (the error
/// names the file): how `uam run`, `uam compare` and the Python package apply `--gains`.
pub fn apply_file(controller: &mut ControllerConfig, path: &Path) -> anyhow::Result<LoadedGains> {
    let g = LoadedGains::read(path)?;
    g.apply_to(controller)?;
    Ok(g)
}

impl LoadedGains {
    /// Applies these gains to a run's controller settings and checks the result (the error
    /// names the file and the field): the one place a read gains file is applied.
    pub fn apply_to(&self, controller: &mut ControllerConfig) -> anyhow::Result<()> {
        self.gains
            .apply(controller)
            .map_err(|e| anyhow!("--gains {}: {e:#}", self.path.display()))
    }

    /// Reads and checks a gains file; errors name the file (and the line where known).
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let bytes = uam_model::input::read_bytes(path)
            .map_err(|e| anyhow!("--gains {}: {e}", path.display()))?;
        let text = String::from_utf8_lossy(&bytes);
        let file: GainsFile = toml::from_str(&text).map_err(|e| {
            let (line, message) = crate::scene::toml_error(&text, &e);
            let line = line.map(|l| format!(":{l}")).unwrap_or_default();
            anyhow!("--gains {}{line}: {message}", path.display())
        })?;
        // The check does not depend on the kind.
        let mut check = ControllerConfig::new(uam_control::ControllerKind::ALL[0]);
        file.controller
            .apply(&mut check)
            .map_err(|e| anyhow!("--gains {}: {e:#}", path.display()))?;
        Ok(Self {
            path: path.to_path_buf(),
            hash: crate::simulate::scene_hash(&bytes),
            gains: file.controller,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_gains_file_reads_back_the_same_gains() {
        let g = Gains {
            fuzzy: Some(FuzzyGains::default()),
            pd: Some(FuzzyGains::default().matched_pd()),
        };
        let text = g.to_toml("tuned\nby a test");
        assert!(
            text.starts_with("# tuned\n# by a test\n[controller"),
            "{text}"
        );
        let back: GainsFile = toml::from_str(&text).unwrap();
        assert_eq!(back.controller, g);
    }
}
