//! The off-screen render: the scene renderer in [`COLOR_FORMAT`] with targets of its own,
//! the overlay (legend, caption, axis labels) painted by egui into the resolved texture, and
//! the read-back to an image. What the headless snapshot and the app's "save PNG" use.

use super::camera::OrbitCamera;
use super::overlay::{self, Overlay};
use super::target::{Readback, Target, Targets};
use super::{BACKGROUND, COLOR_FORMAT, Gpu, RenderError, RenderOptions, Renderer};
use crate::scene::Scene;
use egui_wgpu::wgpu;

/// A scene renderer with off-screen targets and the overlay pass.
pub struct Offscreen {
    scene: Renderer,
    egui_renderer: egui_wgpu::Renderer,
    egui_ctx: egui::Context,
    targets: Targets,
    readback: Readback,
}

impl Offscreen {
    /// Builds the renderer for [`COLOR_FORMAT`] targets with `samples` MSAA samples.
    pub fn new(device: &wgpu::Device, samples: u32) -> Self {
        Self {
            scene: Renderer::new(device, COLOR_FORMAT, samples),
            egui_renderer: egui_wgpu::Renderer::new(
                device,
                COLOR_FORMAT,
                egui_wgpu::RendererOptions::default(),
            ),
            egui_ctx: egui::Context::default(),
            targets: Targets::default(),
            readback: Readback::default(),
        }
    }

    /// The MSAA sample count.
    pub fn samples(&self) -> u32 {
        self.scene.samples()
    }

    /// The current target (after a render).
    pub fn target(&self) -> Option<&Target> {
        self.targets.current()
    }

    /// Renders the scene into a target of `width × height` and returns it. Buffers are
    /// reused across frames; only meshes whose inputs changed are rebuilt.
    #[allow(clippy::too_many_arguments)] // device, queue, scene, camera, size, options, overlay
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &OrbitCamera,
        (width, height): (u32, u32),
        options: &RenderOptions,
        overlay: Option<&Overlay>,
    ) -> &Target {
        self.targets
            .ensure(device, width, height, self.scene.samples());
        self.scene
            .prepare(device, queue, scene, camera, (width, height), options);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("fullcircle frame"),
        });
        let target = self.targets.current().expect("target ensured above");
        {
            let clear = wgpu::Color {
                r: BACKGROUND[0] as f64,
                g: BACKGROUND[1] as f64,
                b: BACKGROUND[2] as f64,
                a: 1.0,
            };
            // Multisampled colour resolved into the single-sample texture.
            let (view, resolve) = match &target.msaa_view {
                Some(msaa) => (msaa, Some(&target.color_view)),
                None => (&target.color_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.scene.draw(&mut pass);
        }
        // 4. The overlay (legend), painted by egui into the resolved texture.
        let mut extra = Vec::new();
        let mut textures_to_free = Vec::new();
        let mut jobs = Vec::new();
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [width, height],
            pixels_per_point: 1.0,
        };
        if let Some(ov) = overlay.filter(|_| options.overlay && !options.flat_ids) {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(width as f32, height as f32),
                )),
                ..Default::default()
            };
            let mut out = self.egui_ctx.run_pass(input, |ctx| {
                let painter = ctx.layer_painter(egui::LayerId::background());
                overlay::paint(&painter, ctx.content_rect(), ov);
            });
            for (id, deltas) in out.textures_delta.set.drain() {
                for delta in &deltas {
                    self.egui_renderer.update_texture(device, queue, id, delta);
                }
            }
            textures_to_free = out.textures_delta.free.drain().collect();
            jobs = self.egui_ctx.tessellate(out.shapes, 1.0);
            extra = self
                .egui_renderer
                .update_buffers(device, queue, &mut encoder, &jobs, &screen);
        }
        if !jobs.is_empty() {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("overlay"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let mut pass = pass.forget_lifetime();
            self.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        extra.push(encoder.finish());
        queue.submit(extra);
        for id in textures_to_free {
            self.egui_renderer.free_texture(&id);
        }
        self.targets.current().expect("target ensured above")
    }

    /// Copies the current target to CPU memory as tightly packed RGBA8 rows.
    pub fn read_back(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<image::RgbaImage, RenderError> {
        let target = self
            .targets
            .current()
            .ok_or_else(|| RenderError::Readback("nothing rendered".into()))?;
        self.readback.read(device, queue, target)
    }
}

/// Renders one scene headless and returns the image.
pub fn snapshot(
    gpu: &Gpu,
    renderer: &mut Offscreen,
    scene: &Scene,
    camera: &OrbitCamera,
    size: (u32, u32),
    options: &RenderOptions,
    caption: Vec<String>,
) -> Result<image::RgbaImage, RenderError> {
    let overlay = Renderer::overlay_for(scene, camera, size.0, size.1, caption);
    let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    renderer.render(
        &gpu.device,
        &gpu.queue,
        scene,
        camera,
        size,
        options,
        Some(&overlay),
    );
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(RenderError::Gpu(e.to_string()));
    }
    renderer.read_back(&gpu.device, &gpu.queue)
}
