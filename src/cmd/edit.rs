//! `shoal edit [SCENE]`: the graph editor with the live preview.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};

/// Arguments of `shoal edit`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene to preview (default: species/scenes/default.toml); its species folder is
    /// the one edited.
    scene: Option<PathBuf>,
}

/// Runs the editor until its window closes.
///
/// # Errors
/// An invalid scene, or no window could be opened.
pub fn run(args: &Args) -> Result<ExitCode> {
    let path = super::scene_or_default(args.scene.clone());
    let app = shoal_editor::EditorApp::open(&path)
        .with_context(|| format!("could not open the editor on `{}`", path.display()))?;
    let options = shoal_editor::native_options([1500.0, 900.0]);
    eframe::run_native("Shoal", options, Box::new(|_| Ok(Box::new(app))))
        .map_err(|e| {
            anyhow::anyhow!(
                "the editor window could not start: {e}\n  The editor draws with wgpu and needs a graphics adapter: on Linux install Mesa's drivers (`apt-get install mesa-vulkan-drivers libegl-mesa0 libgl1-mesa-dri`), or try WGPU_BACKEND=gl. `shoal validate`, `shoal simulate` and `shoal bench` need none."
            )
        })?;
    Ok(ExitCode::SUCCESS)
}
