//! Getting a device on whatever adapter exists: a real GPU, or a software one (Mesa's
//! lavapipe through Vulkan, llvmpipe through GL) on CI and headless machines. What the
//! adapter can do is read once into [`Caps`], and the renderer picks its paths from it;
//! device errors come back as [`RenderError`]s, never as wgpu's default panic.

use std::sync::{Arc, Mutex};

/// Why rendering could not start or finish.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter at all.
    #[error(
        "no graphics adapter found (on a headless Linux machine install Mesa's software drivers: `apt-get install mesa-vulkan-drivers libvulkan1` for Vulkan, or `libegl-mesa0 libgl1-mesa-dri` and set WGPU_BACKEND=gl)"
    )]
    NoAdapter(#[source] wgpu::RequestAdapterError),
    /// The adapter refused a device.
    #[error("the adapter `{adapter}` refused a device")]
    NoDevice {
        /// The adapter's name.
        adapter: String,
        /// Why.
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// The device rejected something the renderer asked of it.
    #[error("the graphics device `{adapter}` ({backend}) could not {doing}: {message}")]
    Device {
        /// The adapter's name.
        adapter: String,
        /// Its backend (Vulkan, Gl, …).
        backend: String,
        /// What the renderer was doing.
        doing: String,
        /// What the device said was wrong or missing.
        message: String,
    },
    /// A requested image does not fit the adapter.
    #[error(
        "a {width}×{height} image does not fit the adapter `{adapter}`, whose largest texture side is {max}"
    )]
    TooLarge {
        /// The adapter's name.
        adapter: String,
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// The largest side it takes.
        max: u32,
    },
    /// Reading the frame back failed.
    #[error("could not read the rendered frame back: {0}")]
    Readback(String),
    /// A species' model could not be loaded.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
}

/// What the renderer needs to know of an adapter to choose its paths.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Caps {
    /// The adapter's name.
    pub adapter: String,
    /// Its backend, as text.
    pub backend: String,
    /// Storage buffers in the vertex stage: joints are read from one; without them
    /// (WebGL2-class GL) from a float texture.
    pub vertex_storage: bool,
    /// Textures may be viewed in another format (sRGB and not): without it, the frame
    /// the editor shows is a copy.
    pub view_formats: bool,
    /// The largest side of a 2D texture.
    pub max_texture_side: u32,
}

impl Caps {
    /// The capabilities of `device`, opened on `adapter` (a device may have been opened
    /// with lower limits than its adapter has: eframe asks for WebGL2's on GL).
    #[must_use]
    pub fn of(adapter: &wgpu::Adapter, device: &wgpu::Device) -> Self {
        let info = adapter.get_info();
        let downlevel = adapter.get_downlevel_capabilities().flags;
        let limits = device.limits();
        Self {
            adapter: info.name,
            backend: format!("{:?}", info.backend),
            vertex_storage: downlevel.contains(wgpu::DownlevelFlags::VERTEX_STORAGE)
                && limits.max_storage_buffers_per_shader_stage > 0,
            view_formats: downlevel.contains(wgpu::DownlevelFlags::VIEW_FORMATS),
            max_texture_side: limits.max_texture_dimension_2d,
        }
    }

    /// These capabilities without vertex-stage storage buffers or view formats: the
    /// WebGL2-class path, for testing it on an adapter that has more.
    #[must_use]
    pub fn downlevel(mut self) -> Self {
        self.vertex_storage = false;
        self.view_formats = false;
        self
    }

    /// Runs `work` on `device` and turns any validation or memory error it caused into a
    /// [`RenderError::Device`] naming the adapter, the backend and `doing`.
    ///
    /// # Errors
    /// The device reported an error during `work`.
    pub fn checked<T>(
        &self,
        device: &wgpu::Device,
        doing: &str,
        work: impl FnOnce() -> T,
    ) -> Result<T, RenderError> {
        let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let out = work();
        let error = pollster::block_on(validation.pop()).or(pollster::block_on(memory.pop()));
        match error {
            None => Ok(out),
            Some(e) => Err(self.device_error(doing, &e)),
        }
    }

    /// A device error as a [`RenderError`] about this adapter.
    #[must_use]
    pub fn device_error(&self, doing: &str, error: &wgpu::Error) -> RenderError {
        RenderError::Device {
            adapter: self.adapter.clone(),
            backend: self.backend.clone(),
            doing: doing.to_owned(),
            message: first_line(error),
        }
    }

    /// Refuses an image larger than the adapter's textures.
    ///
    /// # Errors
    /// A side above [`Caps::max_texture_side`].
    pub fn check_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        if width.max(height) > self.max_texture_side {
            return Err(RenderError::TooLarge {
                adapter: self.adapter.clone(),
                width,
                height,
                max: self.max_texture_side,
            });
        }
        Ok(())
    }
}

/// The message of a wgpu error without its source chain's repetitions: its first line
/// and what wgpu says is missing.
fn first_line(error: &wgpu::Error) -> String {
    let text = error.to_string();
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let head = lines.next().unwrap_or("unknown error").to_owned();
    lines.fold(head, |acc, l| format!("{acc} {l}"))
}

/// The last device error nobody caught, kept instead of wgpu's default panic.
#[derive(Debug, Clone, Default)]
pub struct UncaughtErrors(Arc<Mutex<Option<String>>>);

impl UncaughtErrors {
    /// Installs itself as `device`'s handler for errors outside any error scope.
    #[must_use]
    pub fn install(device: &wgpu::Device) -> Self {
        let errors = Self::default();
        let slot = errors.0.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut last) = slot.lock() {
                *last = Some(first_line(&e));
            }
        }));
        errors
    }

    /// The last error since the previous call, if any.
    #[must_use]
    pub fn take(&self) -> Option<String> {
        self.0.lock().ok().and_then(|mut last| last.take())
    }
}

/// A device and queue, with what adapter they run on.
#[derive(Debug)]
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter's description.
    pub adapter: wgpu::AdapterInfo,
    /// What the adapter can do.
    pub caps: Caps,
    /// Device errors outside the renderer's error scopes.
    pub uncaught: UncaughtErrors,
}

impl Gpu {
    /// Opens the best adapter the environment offers (`WGPU_BACKEND` and
    /// `WGPU_ADAPTER_NAME` are honoured), falling back to a software adapter, with every
    /// limit the adapter has.
    ///
    /// # Errors
    /// No adapter, or the adapter refuses a device.
    pub fn headless() -> Result<Self, RenderError> {
        Self::with_limits(wgpu::Adapter::limits)
    }

    /// As [`Gpu::headless`], with the device limits `limits` picks for the adapter (for
    /// example WebGL2's, to run the renderer as it runs on the most limited machines).
    ///
    /// # Errors
    /// No adapter, or the adapter refuses a device with those limits.
    pub fn with_limits(
        limits: impl Fn(&wgpu::Adapter) -> wgpu::Limits,
    ) -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        }))
        .or_else(|_| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                force_fallback_adapter: true,
                ..Default::default()
            }))
        })
        .map_err(RenderError::NoAdapter)?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shoal"),
            required_limits: limits(&adapter),
            ..Default::default()
        }))
        .map_err(|source| RenderError::NoDevice {
            adapter: info.name.clone(),
            source,
        })?;
        let uncaught = UncaughtErrors::install(&device);
        Ok(Self {
            caps: Caps::of(&adapter, &device),
            device,
            queue,
            adapter: info,
            uncaught,
        })
    }

    /// One line naming the adapter and the paths the renderer takes on it, e.g.
    /// `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`.
    #[must_use]
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?}){}",
            self.adapter.name,
            self.adapter.backend,
            self.adapter.device_type,
            if self.caps.vertex_storage {
                ""
            } else {
                "; joints from a texture (no vertex storage buffers)"
            }
        )
    }
}
