//! The device and adapter: a headless device of our own, the MSAA count an adapter
//! supports for our formats, and how to describe an adapter to people.

use super::{COLOR_FORMAT, DEPTH_FORMAT, RenderError};
use egui_wgpu::wgpu;

/// A device of our own, for headless rendering.
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    /// Largest MSAA sample count the adapter supports for our formats (≤ 4).
    pub samples: u32,
}

/// Picks the sample count for the colour format (4 where supported, else 1).
pub fn sample_count(adapter: &wgpu::Adapter) -> u32 {
    let f = adapter.get_texture_format_features(COLOR_FORMAT).flags;
    let d = adapter.get_texture_format_features(DEPTH_FORMAT).flags;
    if f.sample_count_supported(4) && d.sample_count_supported(4) {
        4
    } else {
        1
    }
}

/// Whether an adapter is a software rasteriser.
pub fn is_software(info: &wgpu::AdapterInfo) -> bool {
    info.device_type == wgpu::DeviceType::Cpu
        || ["llvmpipe", "lavapipe", "softpipe", "swiftshader"]
            .iter()
            .any(|n| info.name.to_lowercase().contains(n))
}

impl Gpu {
    /// Opens whichever adapter exists (`WGPU_BACKEND=gl|vulkan` picks one), software
    /// rasterisers included.
    pub fn headless() -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let samples = sample_count(&adapter);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("fullcircle headless"),
            required_limits:
                wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Self {
            device,
            queue,
            info,
            samples,
        })
    }

    /// "name (backend, type)".
    pub fn describe(&self) -> String {
        describe_adapter(&self.info)
    }
}

/// "name (backend, type)", noting a software rasteriser.
pub fn describe_adapter(info: &wgpu::AdapterInfo) -> String {
    format!(
        "{} ({:?}, {:?}{})",
        info.name,
        info.backend,
        info.device_type,
        if is_software(info) {
            ", software rasteriser"
        } else {
            ""
        }
    )
}
