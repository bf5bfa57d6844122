//! Fish you can see: the shipped glTF fish models ([`assets`]: generated from each
//! species' `look`), any glTF model loaded and posed on its backbone ([`model`]), and the
//! wgpu renderer that draws a [`shoal_runtime::World`] into a [`Frame`], headless for
//! `shoal render` or inside the editor's preview, on whatever adapter exists (a software
//! one on CI).

pub mod assets;
mod camera;
mod frame;
mod gpu;
mod meshes;
pub mod model;
mod renderer;

pub use camera::Camera;
pub use frame::Frame;
pub use gpu::{Caps, Gpu, RenderError, UncaughtErrors};
pub use renderer::{Overlays, Renderer, WATER};

use shoal_runtime::World;

/// Renders one picture of `world` headless.
///
/// # Errors
/// Rendering or reading back failed.
pub fn snapshot(
    gpu: &Gpu,
    renderer: &mut Renderer,
    world: &World,
    camera: &Camera,
    overlays: &Overlays,
    width: u32,
    height: u32,
) -> Result<image::RgbaImage, RenderError> {
    let frame = Frame::new(&gpu.device, &gpu.caps, width, height)?;
    renderer.render(&gpu.device, &gpu.queue, &frame, world, camera, overlays)?;
    frame.read(&gpu.device, &gpu.queue)
}
