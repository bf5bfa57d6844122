//! Getting a device on whatever adapter exists: a real GPU, or a software one (Mesa's
//! lavapipe or llvmpipe) on CI and headless machines.

/// Why rendering could not start or finish.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter at all.
    #[error(
        "no graphics adapter found (on a headless Linux machine install Mesa's software drivers: `apt-get install mesa-vulkan-drivers libvulkan1`, or set WGPU_BACKEND=gl with libegl-mesa0)"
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
    /// Reading the frame back failed.
    #[error("could not read the rendered frame back: {0}")]
    Readback(String),
    /// A species' model could not be loaded.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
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
}

impl Gpu {
    /// Opens the best adapter the environment offers (`WGPU_BACKEND` and
    /// `WGPU_ADAPTER_NAME` are honoured), falling back to a software adapter.
    ///
    /// # Errors
    /// No adapter, or the adapter refuses a device.
    pub fn headless() -> Result<Self, RenderError> {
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
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|source| RenderError::NoDevice {
            adapter: info.name.clone(),
            source,
        })?;
        Ok(Self {
            device,
            queue,
            adapter: info,
        })
    }

    /// One line naming the adapter, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`.
    #[must_use]
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.adapter.name, self.adapter.backend, self.adapter.device_type
        )
    }
}
