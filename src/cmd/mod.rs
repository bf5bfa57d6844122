//! One module per subcommand.

#[cfg(feature = "render")]
pub mod assets;
pub mod bench;
#[cfg(feature = "editor")]
pub mod edit;
#[cfg(feature = "render")]
pub mod render;
pub mod schema;
pub mod simulate;
pub mod validate;

use std::path::PathBuf;

/// The scene commands use when none is given.
pub const DEFAULT_SCENE: &str = "species/scenes/default.toml";

/// A progress bar on standard error for `len` steps of work, drawn by `template` (an
/// `indicatif` template; the plain bar if it does not parse).
pub fn progress_bar(len: u64, template: &str) -> indicatif::ProgressBar {
    indicatif::ProgressBar::new(len).with_style(
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    )
}

/// The scene argument, or the default scene.
pub fn scene_or_default(scene: Option<PathBuf>) -> PathBuf {
    scene.unwrap_or_else(|| PathBuf::from(DEFAULT_SCENE))
}
