//! `uam render` in a build without the `render` feature: the command is listed and takes any
//! arguments, and refuses to run (exit 2), naming the feature to build with.

use serde_json::Value;

use crate::Failure;
use crate::features::Feature;

/// `uam render` (not in this build: it needs the `render` feature).
#[derive(Debug, clap::Args)]
pub(crate) struct RenderArgs {
    /// `uam render`'s arguments (this build has no renderer: build with the `render` feature,
    /// a default one, to see and use them).
    #[arg(num_args = 0.., trailing_var_arg = true, allow_hyphen_values = true)]
    args: Vec<String>,
}

/// Refuses: this build has no renderer.
pub(crate) fn render(_: &RenderArgs) -> Result<Value, Failure> {
    Err(Failure::Usage(Feature::Render.missing("uam render")))
}
