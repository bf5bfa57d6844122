//! Fish you can see: Shoal's glTF fish models ([`assets`], [`model`]) and a wgpu renderer
//! ([`render`]) that draws a [`shoal_runtime::World`] into a texture, headless or in the
//! editor, on whatever adapter exists (a software one on CI).

pub mod assets;
pub mod model;
pub mod render;
