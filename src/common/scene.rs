//! Loading a scene as every command that runs one does (`simulate`, `render`, `sweep`,
//! `bench`, `fit`): its diagnostics printed, an invalid scene an error.

use anyhow::{Context, Result};
use shoal_schema::Loader;

/// Loads a scene, printing every diagnostic if it is invalid.
///
/// # Errors
/// The scene or one of its species is invalid or unreadable.
pub fn load(scene: &std::path::Path) -> Result<shoal_schema::Scene> {
    let mut loader = Loader::new();
    let result = loader.scene(scene);
    for report in loader.reports() {
        if !report.diagnostics.is_empty() {
            eprint!("{}", report.render(false));
        }
    }
    result.with_context(|| format!("could not load scene `{}`", scene.display()))
}
