//! An offscreen colour + depth target, and reading it back into an image.

use super::gpu::{Caps, RenderError};

/// A render target of one size.
#[derive(Debug)]
pub struct Frame {
    /// Colour texture (sRGB RGBA8).
    pub color: wgpu::Texture,
    /// Its view.
    pub color_view: wgpu::TextureView,
    /// The colour as stored bytes (a non-sRGB view), for UIs that blend in gamma space
    /// such as egui: sampling it gives the sRGB values unchanged. A view of `color`
    /// where the adapter has view formats, else of a copy made after each render.
    pub gamma_view: wgpu::TextureView,
    /// The copy behind `gamma_view` on adapters without view formats.
    gamma_copy: Option<wgpu::Texture>,
    /// Depth view.
    pub depth_view: wgpu::TextureView,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Frame {
    /// The colour format.
    pub const COLOR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
    /// The depth format.
    pub const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

    /// A target of `width` × `height` (each at least 1) on an adapter with `caps`.
    ///
    /// # Errors
    /// A side larger than the adapter's textures, or the device refused the textures.
    pub fn new(
        device: &wgpu::Device,
        caps: &Caps,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        caps.check_size(width, height)?;
        caps.checked(device, "create the frame's textures", || {
            Self::create(device, caps.view_formats, width, height)
        })
    }

    fn create(device: &wgpu::Device, view_formats: bool, width: u32, height: u32) -> Self {
        let size = wgpu::Extent3d {
            width: width.max(1),
            height: height.max(1),
            depth_or_array_layers: 1,
        };
        let texture = |label, format, usage, view_formats: &[wgpu::TextureFormat]| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats,
            })
        };
        let gamma = wgpu::TextureFormat::Rgba8Unorm;
        let gamma_formats = [gamma];
        let color = texture(
            "frame",
            Self::COLOR,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            if view_formats { &gamma_formats } else { &[] },
        );
        let gamma_copy = (!view_formats).then(|| {
            texture(
                "frame (gamma copy)",
                gamma,
                wgpu::TextureUsages::COPY_DST | wgpu::TextureUsages::TEXTURE_BINDING,
                &[],
            )
        });
        let depth = texture(
            "depth",
            Self::DEPTH,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
            &[],
        );
        Self {
            gamma_view: match &gamma_copy {
                Some(copy) => copy.create_view(&wgpu::TextureViewDescriptor::default()),
                None => color.create_view(&wgpu::TextureViewDescriptor {
                    format: Some(gamma),
                    ..Default::default()
                }),
            },
            gamma_copy,
            color_view: color.create_view(&wgpu::TextureViewDescriptor::default()),
            depth_view: depth.create_view(&wgpu::TextureViewDescriptor::default()),
            color,
            width: size.width,
            height: size.height,
        }
    }

    /// Brings the gamma copy up to date with the colour target (nothing to do where the
    /// gamma view is a view of the colour target itself).
    pub fn update_gamma(&self, encoder: &mut wgpu::CommandEncoder) {
        if let Some(copy) = &self.gamma_copy {
            encoder.copy_texture_to_texture(
                self.color.as_image_copy(),
                copy.as_image_copy(),
                wgpu::Extent3d {
                    width: self.width,
                    height: self.height,
                    depth_or_array_layers: 1,
                },
            );
        }
    }

    /// Copies the colour target back to the CPU.
    ///
    /// # Errors
    /// The copy could not be mapped.
    pub fn read(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<image::RgbaImage, RenderError> {
        let row = self.width * 4;
        let padded =
            row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded) * u64::from(self.height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let data = buffer
            .get_mapped_range(..)
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity((row * self.height) as usize);
        for y in 0..self.height {
            let start = (y * padded) as usize;
            pixels.extend_from_slice(&data[start..start + row as usize]);
        }
        drop(data);
        buffer.unmap();
        image::RgbaImage::from_raw(self.width, self.height, pixels)
            .ok_or_else(|| RenderError::Readback("short image".into()))
    }
}
