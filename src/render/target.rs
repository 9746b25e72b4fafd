//! Render targets and read-back: the textures one off-screen frame is drawn into (a
//! multisampled colour and depth pair resolved into a single-sample colour texture), and the
//! copy of that texture to CPU memory.

use super::{COLOR_FORMAT, DEPTH_FORMAT, RenderError};
use egui_wgpu::wgpu;

/// The textures one frame is drawn into.
pub struct Target {
    /// Unique per created target (to know when a registered texture is stale).
    pub id: u64,
    pub width: u32,
    pub height: u32,
    /// The resolved colour texture (what is shown / read back).
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    pub(super) msaa_view: Option<wgpu::TextureView>,
    pub(super) depth_view: wgpu::TextureView,
}

impl Target {
    pub(super) fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Self {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("fullcircle colour"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let msaa_view = (samples > 1).then(|| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("fullcircle msaa"),
                    size,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format: COLOR_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        });
        let depth_view = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("fullcircle depth"),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
            .create_view(&Default::default());
        let color_view = color.create_view(&Default::default());
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        Self {
            id: NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            width,
            height,
            color,
            color_view,
            msaa_view,
            depth_view,
        }
    }
}

/// The last two targets, most recent first: the app switches between a full and a reduced
/// resolution without reallocating.
#[derive(Default)]
pub(super) struct Targets(Vec<Target>);

impl Targets {
    /// Makes the target of `width × height` the current one, creating it if needed.
    pub(super) fn ensure(&mut self, device: &wgpu::Device, width: u32, height: u32, samples: u32) {
        let targets = &mut self.0;
        match targets
            .iter()
            .position(|t| t.width == width && t.height == height)
        {
            Some(0) => {}
            Some(i) => {
                let t = targets.remove(i);
                targets.insert(0, t);
            }
            None => {
                targets.insert(0, Target::new(device, width, height, samples));
                targets.truncate(2);
            }
        }
    }

    /// The current target.
    pub(super) fn current(&self) -> Option<&Target> {
        self.0.first()
    }
}

/// A read-back buffer, kept while the image size stays the same.
#[derive(Default)]
pub(super) struct Readback(Option<(wgpu::Buffer, u64)>);

impl Readback {
    /// Copies `target` to CPU memory as tightly packed RGBA8 rows (the copy's rows are
    /// padded to `COPY_BYTES_PER_ROW_ALIGNMENT`, 256 bytes, and unpadded here).
    pub(super) fn read(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &Target,
    ) -> Result<image::RgbaImage, RenderError> {
        let (w, h) = (target.width, target.height);
        let unpadded = 4 * w;
        let padded = unpadded.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let size = padded as u64 * h as u64;
        if self.0.as_ref().is_none_or(|(_, s)| *s != size) {
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            self.0 = Some((buffer, size));
        }
        let (buffer, _) = self.0.as_ref().expect("created above");
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &target.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        let slice = buffer.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity((unpadded * h) as usize);
        for row in data.chunks(padded as usize) {
            pixels.extend_from_slice(&row[..unpadded as usize]);
        }
        drop(data);
        buffer.unmap();
        image::RgbaImage::from_raw(w, h, pixels)
            .ok_or_else(|| RenderError::Readback("short buffer".into()))
    }
}
