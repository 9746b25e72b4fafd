//! The 3D viewport inside the app. The scene is drawn by the same [`Renderer`] as
//! `--headless` (same meshes, shaders and draw order) through a paint callback: straight
//! into egui's render pass while the view changes, and once it holds still into a texture
//! of its own that later frames copy ([`CachedView`]), so hovering, scrolling and typing
//! draw no 3D. The overlay (legend) is painted on top with the same [`overlay::paint`]. "Save PNG" renders the view through the off-screen path, exactly as
//! the headless snapshot. Orbit, pan, zoom, double-click to frame, presets, and hover
//! picking by ray cast (parry3d).

pub use super::pick::{pick, pick_at};
use crate::render::cached::CachedView;
use crate::render::camera::{OrbitCamera, ViewPreset};
use crate::render::{self, Offscreen, RenderOptions, Renderer, overlay};
use crate::review::View;
use crate::scene::Scene;
use egui_wgpu::wgpu;
use glam::Vec3;

/// The viewport's GPU side and camera.
pub struct Viewport {
    /// MSAA count of egui's pass (the app draws into it).
    samples: u32,
    /// The off-screen renderer for "save PNG", made on first use.
    export: Option<Offscreen>,
    pub camera: OrbitCamera,
    pub preset: ViewPreset,
    framed: bool,
    /// The camera was moved away from its preset by the user.
    custom: bool,
    /// Frame the scene at the next frame.
    frame_pending: bool,
    /// Index of the hovered part.
    pub hovered: Option<usize>,
    /// Time to prepare the last frame's 3D data on the CPU, ms.
    pub render_ms: f32,
    /// 3D frames prepared so far.
    pub renders: u64,
    /// The last frame's view (for export).
    last: Option<(Scene, [u32; 2], RenderOptions)>,
    /// What the View menu's tools set: primitives, the section cut, the measuring mode.
    pub tools: super::view_tools::ViewTools,
}

/// Where the section's handle stands: just outside the ring's outer top edge, on the
/// cutting plane.
pub fn section_handle(s: crate::review::Section, scene: &Scene) -> Vec3 {
    let (n, d) = s.plane();
    let (sin, cos) = (s.psi_deg.to_radians() as f32).sin_cos();
    let n = Vec3::new(n[0] as f32, n[1] as f32, n[2] as f32);
    Vec3::new(cos, sin, 0.0) * (1.06 * scene.task[1]) + n * d as f32 + Vec3::Z * scene.task[3]
}

/// The paint callback: uploads in `prepare`, records the draws in `paint`.
struct SceneCallback {
    scene: Scene,
    camera: OrbitCamera,
    size: [u32; 2],
    options: RenderOptions,
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(c) = resources.get_mut::<CachedView>() {
            c.prepare(
                device,
                queue,
                encoder,
                &self.scene,
                &self.camera,
                self.size,
                &self.options,
            );
        }
        Vec::new()
    }

    fn paint(
        &self,
        info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(c) = resources.get::<CachedView>() {
            let v = info.viewport_in_pixels();
            c.paint(pass, v.left_px as f32, v.top_px as f32);
        }
    }
}

impl Viewport {
    /// Creates the scene renderer for eframe's swapchain format and puts it where egui's
    /// paint callbacks find it.
    pub fn new(state: &egui_wgpu::RenderState) -> Self {
        let samples = 1; // egui's pass is not multisampled (NativeOptions::multisampling = 0)
        let cached = render::cached::CachedView::new(&state.device, state.target_format);
        state.renderer.write().callback_resources.insert(cached);
        Self {
            samples,
            export: None,
            camera: OrbitCamera::preset(ViewPreset::Iso, Vec3::ZERO, 800.0, 1.6),
            preset: ViewPreset::Iso,
            framed: false,
            custom: false,
            frame_pending: false,
            hovered: None,
            render_ms: 0.0,
            renders: 0,
            last: None,
            tools: Default::default(),
        }
    }

    /// Sets a preset framing the scene.
    pub fn set_preset(&mut self, preset: ViewPreset, scene: &Scene, aspect: f32) {
        self.preset = preset;
        self.custom = false;
        self.camera = OrbitCamera::preset(preset, scene.center, scene.radius, aspect);
    }

    /// Frames the mechanism at the next frame (shortcut F).
    pub fn request_frame(&mut self) {
        self.frame_pending = true;
    }

    /// Takes a review's view: a preset is framed at the next frame, a camera is used as is.
    pub fn take_view(&mut self, view: View) {
        match view {
            View::Preset(p) => {
                self.preset = p;
                self.custom = false;
                self.framed = false;
            }
            View::Camera(c) => {
                self.camera = OrbitCamera::from_spec(&c);
                self.custom = true;
                self.framed = true;
            }
        }
    }

    /// The view as a review stores it: the preset until the user moves the camera, then
    /// the camera itself.
    pub fn view(&self) -> View {
        if self.custom {
            View::Camera(self.camera.spec())
        } else {
            View::Preset(self.preset)
        }
    }

    /// Draws the viewport into `ui` (all the space it has). `highlight` lists parts drawn
    /// highlighted (collisions).
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        scene: &Scene,
        caption: Vec<String>,
        highlight: &[usize],
        in_part: &dyn Fn(crate::clearance::Solid, [f64; 3]) -> [f64; 3],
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
        // The section's handle: a drag that starts on it turns the plane about Z (the
        // handle follows the pointer round the axis, at its height).
        let handle = self.tools.section.map(|s| (s, section_handle(s, scene)));
        let screen = move |camera: OrbitCamera, p: Vec3| {
            (camera.project(p, size[0], size[1])).map(|(x, y)| rect.min + egui::vec2(x, y) / ppp)
        };
        let before = self.camera;
        let on_screen = move |p: Vec3| screen(before, p);
        if response.drag_started_by(egui::PointerButton::Primary) {
            // Where the button went down (the drag is told some pixels later).
            let pointer = ui.input(|i| i.pointer.press_origin());
            self.tools.handle_drag = handle
                .and_then(|(_, h)| on_screen(h))
                .zip(pointer)
                .is_some_and(|(h, p)| h.distance(p) < 14.0);
        }
        if !response.dragged() {
            self.tools.handle_drag = false;
        }
        self.tools.section_request = None;
        if self.tools.handle_drag {
            if let (Some((s, h)), Some(p)) = (handle, response.interact_pointer_pos()) {
                let local = (p - rect.min) * ppp;
                let (o, dir) = self.camera.ray(local.x, local.y, size[0], size[1]);
                if dir.z.abs() > 1e-6 {
                    let t = (h.z - o.z) / dir.z;
                    let q = o + dir * t;
                    if t > 0.0 && q.truncate().length() > 1.0 {
                        // The handle stands off the plane's radial line by its offset.
                        let lead = (s.offset_mm as f32).atan2(1.06 * scene.task[1]);
                        let psi = ((q.y.atan2(q.x) - lead) as f64).to_degrees();
                        let psi = (psi * 100.0).round() / 100.0;
                        self.tools.section_request =
                            Some((crate::review::Section { psi_deg: psi, ..s }, response.id));
                    }
                }
            }
        } else if response.dragged_by(egui::PointerButton::Primary) {
            let d = response.drag_delta();
            self.camera.orbit(-d.x * 0.008, d.y * 0.008);
            self.custom = true;
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            let d = response.drag_delta();
            self.camera.pan(d.x / rect.height(), d.y / rect.height());
            self.custom = true;
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom((-scroll * 0.002).exp());
                self.custom = true;
            }
        }
        // (A double-click in the measuring mode is two clicks, not a reframe.)
        if (response.double_clicked() && !self.tools.measure.on)
            || std::mem::take(&mut self.frame_pending)
        {
            self.camera.frame(scene.center, scene.radius, aspect);
            self.custom = true;
        }
        // The measuring mode: a click picks (Shift: a part), Esc leaves.
        self.tools.measure_click = None;
        if self.tools.measure.on {
            if response.hovered() && ui.input(|i| i.key_pressed(egui::Key::Escape)) {
                self.tools.measure.leave();
            } else if response.clicked()
                && let Some(p) = response.interact_pointer_pos()
            {
                let local = (p - rect.min) * ppp;
                let (o, dir) = self.camera.ray(local.x, local.y, size[0], size[1]);
                self.tools.measure_click = Some((o, dir, ui.input(|i| i.modifiers.shift)));
            }
        }
        // A right-click on a part: the context menu offers a note there.
        if response.secondary_clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            let local = (p - rect.min) * ppp;
            let (o, dir) = self.camera.ray(local.x, local.y, size[0], size[1]);
            let cut = self.tools.section.map(render::section_plane);
            self.tools.note_pick = pick_at(scene, o, dir, self.tools.primitives, cut)
                .and_then(|(i, t)| scene.parts.get(i).map(|p| (p, o + dir * t)))
                .map(|(p, w)| {
                    let at = in_part(p.solid, [w.x, w.y, w.z].map(f64::from));
                    (p.solid, at, p.name.clone())
                });
        }
        self.tools.note_request = None;
        response.context_menu(|ui| match &self.tools.note_pick {
            Some((solid, at, name)) => {
                if ui.button(format!("add a note here ({name})")).clicked() {
                    self.tools.note_request = Some((*solid, *at));
                    ui.close();
                }
            }
            None => {
                ui.label("no part here: right-click a part to pin a note to it");
            }
        });
        // Hover picking.
        self.hovered = response.hover_pos().and_then(|p| {
            let local = (p - rect.min) * ppp;
            let (o, dir) = self.camera.ray(local.x, local.y, size[0], size[1]);
            let cut = self.tools.section.map(render::section_plane);
            pick(scene, o, dir, self.tools.primitives, cut)
        });

        let warn_mask = highlight
            .iter()
            .filter(|i| **i < 64)
            .fold(0u64, |m, i| m | (1 << i));
        let options = RenderOptions {
            highlight: self.hovered,
            warn_mask,
            primitives: self.tools.primitives,
            section: self.tools.section.map(render::section_plane),
            // The window is cleared to the scene's background colour (`app::style`).
            background: false,
            ..Default::default()
        };
        let t0 = std::time::Instant::now();
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(
            rect,
            SceneCallback {
                scene: scene.clone(),
                camera: self.camera,
                size,
                options,
            },
        ));
        self.render_ms = t0.elapsed().as_secs_f32() * 1e3;
        self.renders += 1;
        self.last = Some((scene.clone(), size, options));
        let painter = ui.painter_at(rect);
        let ov = Renderer::overlay_for(scene, &self.camera, size[0], size[1], caption);
        // The overlay is laid out in texture pixels; scale to points. The pin under the
        // pointer (the nearest, where pins overlap) is highlighted, with its text.
        let pointer = response.hover_pos().map(|p| p - rect.min.to_vec2());
        let disc = |at: egui::Pos2| at - egui::vec2(0.0, overlay::pin_radius(false) + 8.0);
        let mut pins: Vec<overlay::OverlayPin> = (ov.pins.iter())
            .map(|p| overlay::OverlayPin {
                at: egui::pos2(p.at.x / ppp, p.at.y / ppp),
                ..p.clone()
            })
            .collect();
        let under = pointer.and_then(|q| {
            (0..pins.len())
                .map(|i| (i, q.distance(disc(pins[i].at))))
                .filter(|(_, d)| *d <= overlay::pin_radius(false) + 2.0)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i)
        });
        if let Some(i) = under {
            pins[i].highlighted = true;
        }
        let scaled = overlay::Overlay {
            labels: ov
                .labels
                .iter()
                .map(|(p, t, c)| (egui::pos2(p.x / ppp, p.y / ppp), t.clone(), *c))
                .collect(),
            pins,
            ..ov
        };
        overlay::paint(&painter, rect, &scaled);
        let now = self.camera;
        let on_screen = move |p: Vec3| screen(now, p);
        // What is being measured: the points picked, the dimension line and its figure.
        if self.tools.measure.on {
            self.paint_measure(&painter, &on_screen);
        }
        // The section's handle, and its line down to the ring.
        if let Some((s, h)) = handle
            && let Some(at) = on_screen(h)
        {
            let color = egui::Color32::from_rgb(230, 120, 20);
            let foot = h - Vec3::Z * (scene.task[3] - scene.task[2]);
            if let Some(f) = on_screen(foot) {
                painter.line_segment([at, f], egui::Stroke::new(1.5, color));
            }
            let r = if self.tools.handle_drag { 9.0 } else { 7.0 };
            painter.circle(at, r, color, egui::Stroke::new(1.5, egui::Color32::WHITE));
            painter.text(
                at + egui::vec2(10.0, -10.0),
                egui::Align2::LEFT_BOTTOM,
                format!("ψ {:.1}°", s.psi_deg),
                egui::FontId::proportional(13.0),
                egui::Color32::from_rgb(60, 60, 60),
            );
        }
        if let Some(i) = self.hovered {
            let part = &scene.parts[i];
            response.on_hover_ui_at_pointer(|ui| {
                ui.strong(&part.name);
                ui.label(&part.info);
            });
        }
    }

    /// The measuring mode's marks: the first point picked, the last measurement's line
    /// between its two points with the figure at its middle.
    fn paint_measure(
        &self,
        painter: &egui::Painter,
        on_screen: &dyn Fn(Vec3) -> Option<egui::Pos2>,
    ) {
        use super::measure::Measurement;
        let ink = egui::Color32::from_rgb(20, 20, 30);
        let mark = |p: egui::Pos2| {
            painter.circle(
                p,
                4.0,
                egui::Color32::from_rgb(250, 200, 40),
                egui::Stroke::new(1.5, ink),
            );
        };
        if let Some(p) = self.tools.measure.first_point.and_then(on_screen) {
            mark(p);
        }
        let line = match &self.tools.measure.last {
            Some(Measurement::Points { a, b, .. }) => Some((*a, *b)),
            Some(Measurement::Clearance {
                points_mm: [p, q], ..
            }) => Some((
                Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32),
                Vec3::new(q[0] as f32, q[1] as f32, q[2] as f32),
            )),
            _ => None,
        };
        let text = self.tools.measure.last.as_ref().map(|m| m.text());
        if let Some((a, b)) = line
            && let (Some(pa), Some(pb)) = (on_screen(a), on_screen(b))
        {
            painter.line_segment([pa, pb], egui::Stroke::new(2.0, ink));
            // End ticks across the line.
            let d = (pb - pa).normalized().rot90() * 6.0;
            for p in [pa, pb] {
                painter.line_segment([p - d, p + d], egui::Stroke::new(2.0, ink));
                mark(p);
            }
            if let Some(t) = &text {
                // On a light box, kept inside the view.
                let font = egui::FontId::proportional(14.0);
                let galley = painter.layout_no_wrap(t.clone(), font, ink);
                let size = galley.size();
                let mid = pa + (pb - pa) * 0.5 + egui::vec2(10.0, -10.0 - size.y);
                let view = painter.clip_rect().shrink(6.0);
                let at = egui::pos2(
                    mid.x.min(view.max.x - size.x).max(view.min.x),
                    mid.y.min(view.max.y - size.y).max(view.min.y),
                );
                let back = egui::Color32::from_rgba_unmultiplied(255, 255, 255, 220);
                let r = egui::Rect::from_min_size(at, size).expand(3.0);
                painter.rect_filled(r, 3.0, back);
                painter.galley(at, galley, ink);
            }
        } else if let Some(t) = &text {
            // A refusal (joined parts): at the top of the view.
            painter.text(
                painter.clip_rect().center_top() + egui::vec2(0.0, 40.0),
                egui::Align2::CENTER_TOP,
                t,
                egui::FontId::proportional(14.0),
                egui::Color32::from_rgb(180, 30, 30),
            );
        }
        let hint = match (
            self.tools.measure.first_point,
            self.tools.measure.first_part,
        ) {
            (Some(_), _) => "click the second point",
            (_, Some(_)) => "Shift-click the second part",
            _ => "measure: click two points, or Shift-click two parts; Esc leaves",
        };
        painter.text(
            painter.clip_rect().left_bottom() + egui::vec2(10.0, -10.0),
            egui::Align2::LEFT_BOTTOM,
            hint,
            egui::FontId::proportional(13.0),
            ink,
        );
    }

    /// Renders the last frame's view off-screen (the headless path, with the overlay) and
    /// returns the image, for "save PNG".
    pub fn read_back(
        &mut self,
        state: &egui_wgpu::RenderState,
        caption: Vec<String>,
    ) -> Result<image::RgbaImage, render::RenderError> {
        let Some((scene, size, options)) = &self.last else {
            return Err(render::RenderError::Readback("nothing drawn yet".into()));
        };
        let samples = if render::is_software(&state.adapter.get_info()) {
            self.samples
        } else {
            render::sample_count(&state.adapter)
        };
        let r = self
            .export
            .get_or_insert_with(|| Offscreen::new(&state.device, samples));
        let overlay = Renderer::overlay_for(scene, &self.camera, size[0], size[1], caption);
        r.render(
            &state.device,
            &state.queue,
            scene,
            &self.camera,
            (size[0], size[1]),
            options,
            Some(&overlay),
        );
        r.read_back(&state.device, &state.queue)
    }
}
