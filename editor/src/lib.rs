//! The editor: species list and forms, the state graph, and the live preview.
//!
//! Files are the source of truth: every edit goes through `toml_edit` into the species
//! file's text, is validated with the same loader as `shoal validate`, and is pushed into
//! the running preview at once.
//!
//! The layers, bottom up: the text of a file (`edit`, `machine`, `merge`, `journal`,
//! `document`); what is drawn from it (`layout`, `route`, `graph`) and the run
//! (`timeline`, `breakpoints`, `why`, `preview`); the panels (`panels`, `debugger`),
//! which hand back `command`s; and the `app` that carries them out. Nothing imports
//! upwards.

mod app;
pub mod breakpoints;
mod clip;
mod command;
mod debugger;
mod document;
mod edit;
mod find;
mod graph;
mod journal;
mod keys;
pub mod layout;
mod machine;
mod merge;
mod nesting;
mod notes;
mod panels;
mod preview;
pub mod route;
mod scene_file;
#[cfg(test)]
mod shipped;
mod split;
pub mod strip;
mod text;
pub mod timeline;

pub use app::{EditorApp, OpenError};
pub use command::{Command, Side};
pub use document::{SpeciesDoc, write_atomic};
pub use edit::{Edit, EditError};
pub use graph::{GraphInfo, GraphView, ZOOM_STEP};
pub use journal::path_for as journal_path;
pub use layout::Layout;
pub use merge::{Conflict, Part};
pub use preview::{Preview, UNLISTED_FISH};
pub use split::Split;

/// eframe's window options for the editor: a window of `size`, and a wgpu device with
/// every limit its adapter has (eframe's default asks for WebGL2's limits on GL, which
/// leaves the preview without what the adapter could give it).
#[must_use]
pub fn native_options(size: [f32; 2]) -> eframe::NativeOptions {
    let setup = egui_wgpu::WgpuSetupCreateNew {
        device_descriptor: std::sync::Arc::new(|adapter: &wgpu::Adapter| wgpu::DeviceDescriptor {
            label: Some("shoal editor"),
            required_limits: adapter.limits(),
            ..Default::default()
        }),
        ..egui_wgpu::WgpuSetupCreateNew::without_display_handle()
    };
    eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(size)
            .with_title("Shoal"),
        wgpu_options: egui_wgpu::WgpuConfiguration {
            wgpu_setup: egui_wgpu::WgpuSetup::CreateNew(setup),
            ..Default::default()
        },
        ..Default::default()
    }
}
