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

/// The scene argument, or the default scene.
pub fn scene_or_default(scene: Option<PathBuf>) -> PathBuf {
    scene.unwrap_or_else(|| PathBuf::from(DEFAULT_SCENE))
}
