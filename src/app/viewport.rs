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
    /// egui textures registered for render targets, by target id.
    textures: Vec<(u64, egui::TextureId)>,
    /// What the last render was of (skip re-rendering an unchanged view).
    last_key: Option<u64>,
    /// A software rasteriser: render at reduced resolution while the user interacts.
    software: bool,
    pub camera: OrbitCamera,
    pub preset: ViewPreset,
    framed: bool,
    /// Index of the hovered part.
    pub hovered: Option<usize>,
    /// Time of the last 3D render, ms.
    pub render_ms: f32,
    /// 3D renders so far (views are re-rendered only when something changed).
    pub renders: u64,
}

impl Viewport {
    /// Creates the renderer on eframe's device.
    pub fn new(state: &egui_wgpu::RenderState) -> Self {
        // Software rasterisers (lavapipe, llvmpipe) cannot afford 4× MSAA at interactive
        // rates; the headless snapshot keeps it.
        let samples = if render::is_software(&state.adapter.get_info()) {
            1
        } else {
            render::sample_count(&state.adapter)
        };
        let software = render::is_software(&state.adapter.get_info());
        Self {
            renderer: Renderer::new(&state.device, samples),
            textures: Vec::new(),
            last_key: None,
            software,
            camera: OrbitCamera::preset(ViewPreset::Iso, Vec3::ZERO, 800.0, 1.6),
            preset: ViewPreset::Iso,
            framed: false,
            hovered: None,
            render_ms: 0.0,
            renders: 0,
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

        // While the user drags or scrolls on a software rasteriser, draw the 3D view at
        // half resolution (a quarter of the pixels) and restore full resolution at rest.
        let interacting = ui.input(|i| i.pointer.any_down() || i.smooth_scroll_delta != egui::Vec2::ZERO);
        let scale = if self.software && interacting { 0.5 } else { 1.0 };
        let rsize = [((size[0] as f32 * scale) as u32).max(16), ((size[1] as f32 * scale) as u32).max(16)];
        let warn_mask = highlight.iter().filter(|i| **i < 64).fold(0u64, |m, i| m | (1 << i));
        let options = RenderOptions {
            highlight: self.hovered,
            warn_mask,
            ..Default::default()
        };
        let key = view_key(scene, &self.camera, rsize, &options);
        let need = self.last_key != Some(key) || self.renderer.target().is_none();
        if need {
            let t0 = std::time::Instant::now();
            self.renderer.render(
                &state.device,
                &state.queue,
                scene,
                &self.camera,
                (rsize[0], rsize[1]),
                &options,
                None,
            );
            self.render_ms = t0.elapsed().as_secs_f32() * 1e3;
            self.last_key = Some(key);
            self.renders += 1;
        }
        let Some(target) = self.renderer.target() else {
            return;
        };
        let id = match self.textures.iter().find(|(t, _)| *t == target.id) {
            Some((_, id)) => *id,
            None => {
                let mut r = state.renderer.write();
                let id = r.register_native_texture(&state.device, &target.color_view, wgpu::FilterMode::Nearest);
                self.textures.insert(0, (target.id, id));
                // The renderer keeps two targets; free textures of evicted ones.
                for (_, old) in self.textures.drain(2.min(self.textures.len())..).collect::<Vec<_>>() {
                    r.free_texture(&old);
                }
                id
            }
        };
        let painter = ui.painter_at(rect);
        if std::env::var_os("FULLCIRCLE_NOIMG").is_none() { painter.image(
            id,
            rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            egui::Color32::WHITE,
        ); }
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
        if std::env::var_os("FULLCIRCLE_NOOV").is_none() { overlay::paint(&painter, rect, &scaled); }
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

/// A hash of everything a rendered frame depends on.
fn view_key(scene: &Scene, camera: &OrbitCamera, size: [u32; 2], options: &RenderOptions) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    size.hash(&mut h);
    for v in [camera.target.x, camera.target.y, camera.target.z, camera.distance, camera.yaw, camera.pitch, camera.fov_y] {
        v.to_bits().hash(&mut h);
    }
    options.highlight.hash(&mut h);
    options.warn_mask.hash(&mut h);
    for p in &scene.parts {
        format!("{:?}{:?}", p.shape, p.color).hash(&mut h);
    }
    if let Some(r) = &scene.ring {
        r.kind.hash(&mut h);
        for v in &r.values {
            v.map(f32::to_bits).hash(&mut h);
        }
    }
    scene.theta0.to_bits().hash(&mut h);
    h.finish()
}
