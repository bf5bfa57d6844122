//! Fish you can see: Shoal's glTF fish models ([`assets`], [`model`]) and a wgpu renderer
//! ([`render`]) that draws a [`shoal_runtime::World`] into a texture, headless or in the
//! editor, on whatever adapter exists (a software one on CI), and with the `gui` feature
//! the egui editor ([`app`]) that edits a species' state machine as a graph and previews
//! it live.

#[cfg(feature = "gui")]
pub mod app;
pub mod assets;
pub mod model;
pub mod render;
