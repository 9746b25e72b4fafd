//! The 3D viewport inside the app: the renderer draws into its own texture on eframe's
//! wgpu device (the same path as `--headless`), which egui shows as an image; the overlay
//! (legend) is painted on top with the same [`overlay::paint`]. Orbit, pan, zoom,
//! double-click to frame, presets, and hover picking by ray cast (parry3d).

use crate::render::camera::{OrbitCamera, ViewPreset};
use crate::render::{self, RenderOptions, Renderer, overlay};
use crate::scene::{Scene, Shape};
use egui_wgpu::wgpu;
use glam::Vec3;
use parry3d::math::Pose as PPose;
use parry3d::query::{Ray, RayCast};
use parry3d::shape::{Ball, Capsule, Cuboid};

/// The viewport's GPU side and camera.
pub struct Viewport {
    renderer: Renderer,
    texture: Option<(egui::TextureId, [u32; 2])>,
    pub camera: OrbitCamera,
    pub preset: ViewPreset,
    framed: bool,
    /// Index of the hovered part.
    pub hovered: Option<usize>,
    /// Time of the last 3D render, ms.
    pub render_ms: f32,
}

impl Viewport {
    /// Creates the renderer on eframe's device.
    pub fn new(state: &egui_wgpu::RenderState) -> Self {
        let samples = render::sample_count(&state.adapter);
        Self {
            renderer: Renderer::new(&state.device, samples),
            texture: None,
            camera: OrbitCamera::preset(ViewPreset::Iso, Vec3::ZERO, 800.0, 1.6),
            preset: ViewPreset::Iso,
            framed: false,
            hovered: None,
            render_ms: 0.0,
        }
    }

    /// Sets a preset framing the scene.
    pub fn set_preset(&mut self, preset: ViewPreset, scene: &Scene, aspect: f32) {
        self.preset = preset;
        self.camera = OrbitCamera::preset(preset, scene.center, scene.radius, aspect);
    }

    /// Draws the viewport into `ui` (all the space it has). `highlight` lists parts drawn
    /// highlighted (collisions).
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        state: &egui_wgpu::RenderState,
        scene: &Scene,
        caption: Vec<String>,
        highlight: &[usize],
    ) {
        let rect = ui.available_rect_before_wrap();
        let ppp = ui.ctx().pixels_per_point();
        let size = [
            ((rect.width() * ppp) as u32).max(16),
            ((rect.height() * ppp) as u32).max(16),
        ];
        let aspect = size[0] as f32 / size[1] as f32;
        if !self.framed {
            self.set_preset(self.preset, scene, aspect);
            self.framed = true;
        }
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        // Camera interaction.
        if response.dragged_by(egui::PointerButton::Primary) {
            let d = response.drag_delta();
            self.camera.orbit(-d.x * 0.008, d.y * 0.008);
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            let d = response.drag_delta();
            self.camera.pan(d.x / rect.height(), d.y / rect.height());
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom((-scroll * 0.002).exp());
            }
        }
        if response.double_clicked() {
            self.camera.frame(scene.center, scene.radius, aspect);
        }
        // Hover picking.
        self.hovered = response.hover_pos().and_then(|p| {
            let local = (p - rect.min) * ppp;
            let (o, dir) = self.camera.ray(local.x, local.y, size[0], size[1]);
            pick(scene, o, dir)
        });

        let t0 = std::time::Instant::now();
        let warn_mask = highlight
            .iter()
            .filter(|i| **i < 64)
            .fold(0u64, |m, i| m | (1 << i));
        let options = RenderOptions {
            highlight: self.hovered,
            warn_mask,
            ..Default::default()
        };
        let target = self.renderer.render(
            &state.device,
            &state.queue,
            scene,
            &self.camera,
            (size[0], size[1]),
            &options,
            None,
        );
        self.render_ms = t0.elapsed().as_secs_f32() * 1e3;
        let view = &target.color_view;
        let id = match self.texture {
            Some((id, s)) if s == size => {
                // Same texture object unless the target was recreated at this size.
                id
            }
            Some((id, _)) => {
                state
                    .renderer
                    .write()
                    .update_egui_texture_from_wgpu_texture(
                        &state.device,
                        view,
                        wgpu::FilterMode::Linear,
                        id,
                    );
                self.texture = Some((id, size));
                id
            }
            None => {
                let id = state.renderer.write().register_native_texture(
                    &state.device,
                    view,
                    wgpu::FilterMode::Linear,
                );
                self.texture = Some((id, size));
                id
            }
        };
        let painter = ui.painter_at(rect);
        painter.image(
            id,
            rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            egui::Color32::WHITE,
        );
        let ov = Renderer::overlay_for(scene, &self.camera, size[0], size[1], caption);
        // The overlay is laid out in texture pixels; scale to points.
        let scaled = overlay::Overlay {
            labels: ov
                .labels
                .iter()
                .map(|(p, t, c)| (egui::pos2(p.x / ppp, p.y / ppp), t.clone(), *c))
                .collect(),
            ..ov
        };
        overlay::paint(&painter, rect, &scaled);
        if let Some(i) = self.hovered {
            let part = &scene.parts[i];
            response.on_hover_text(format!("{}\n{}", part.name, part.info));
        }
    }

    /// Reads the last rendered frame back as an image (for "save PNG").
    pub fn read_back(
        &mut self,
        state: &egui_wgpu::RenderState,
    ) -> Result<image::RgbaImage, render::RenderError> {
        self.renderer.read_back(&state.device, &state.queue)
    }
}

/// The part whose surface a ray meets first.
pub fn pick(scene: &Scene, origin: Vec3, dir: Vec3) -> Option<usize> {
    let ray = Ray::new(origin, dir);
    let mut best: Option<(usize, f32)> = None;
    for (i, part) in scene.parts.iter().enumerate() {
        let t = match part.shape {
            Shape::Cylinder { a, b, radius } => {
                Capsule::new(a, b, radius).cast_ray(&PPose::IDENTITY, &ray, f32::MAX, true)
            }
            Shape::Sphere { center, radius } => {
                Ball::new(radius).cast_ray(&PPose::from_translation(center), &ray, f32::MAX, true)
            }
            Shape::Cuboid {
                center,
                half,
                rotation,
            } => Cuboid::new(half).cast_ray(
                &PPose::from_parts(center, rotation),
                &ray,
                f32::MAX,
                true,
            ),
        };
        if let Some(t) = t {
            if best.is_none_or(|(_, b)| t < b) {
                best = Some((i, t));
            }
        }
    }
    best.map(|(i, _)| i)
}
