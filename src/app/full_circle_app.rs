//! The eframe app: the window around the state (the 3D viewport in the centre, the panels
//! on the left, a status bar below), its frame, and opening the window.

mod apply;
mod dialogs;
mod frame;
mod mesh_prompt;
mod opening;

use super::state::AppState;
use super::tab::Tab;
use super::viewport::Viewport;
use crate::design::Design;
use crate::render::camera::ViewPreset;

/// The eframe app.
pub struct FullCircleApp {
    /// The document editor around the state: undo, files, prompts.
    pub chrome: super::chrome::Chrome,
    pub state: AppState,
    pub tab: Tab,
    viewport: Option<Viewport>,
    adapter: String,
    /// Smoothed CPU time of a whole frame (UI, tessellation, paint, present), ms.
    frame_ms: f32,
    /// Smoothed time between consecutive frames, ms.
    interval_ms: f32,
    /// With `--verbose`: repaint continuously and log frame rates on stderr.
    pub verbose: bool,
    stats: (std::time::Instant, u32, f32),
    /// The side panels ([`super::panels::all`]).
    pub(crate) panels: Vec<Box<dyn super::panels::Panel>>,
    /// `--benchmark-ui`: the sweep and its timings.
    pub bench: Option<super::bench::Bench>,
    /// `--compare`'s file, opened once the last session is back (it would replace B).
    then_compare: Option<std::path::PathBuf>,
}

impl FullCircleApp {
    /// Whether the app moves by itself (the path playing, a job running): it repaints.
    fn animating(&self) -> bool {
        self.state.config.playing || self.state.tasks.all().iter().any(|t| t.busy())
    }

    /// Puts the last session on screen once the start-up task read it back (and then
    /// opens the design B `--compare` named); whether it arrived.
    pub fn take_loaded(&mut self) -> bool {
        match self.state.tasks.load.take(&()) {
            Some(session) => {
                if let Some(s) = *session {
                    self.put_session(s);
                }
                if let Some(p) = self.then_compare.take() {
                    self.compare_with(&p);
                }
                true
            }
            None => false,
        }
    }

    /// σ became the certified optimum it was left to: no edit, so the history takes it as
    /// it was all along.
    pub fn take_adopted(&mut self) {
        if std::mem::take(&mut self.state.review.adopted)
            && let Some(sigma) = self.state.doc.sigma
        {
            let key = self.state.design_rev;
            self.chrome.history.adopt_sigma(key, sigma);
            // A save's follow-up holds the document as it was asked.
            if let Some((_, d)) = &mut self.chrome.saves.waiting
                && d.review.sigma.is_none()
                && crate::app::history::key_of(d) == key
            {
                d.review.sigma = Some(sigma);
            }
        }
    }

    /// Whether frames follow each other (the frame rate means something).
    pub(crate) fn continuous(&self, ctx: &egui::Context) -> bool {
        self.animating() || self.verbose || ctx.input(|i| i.pointer.any_down())
    }

    /// The app for a design; `render_state` is eframe's wgpu state (None in UI tests).
    pub fn new(design: Design, render_state: Option<&egui_wgpu::RenderState>) -> Self {
        Self::with_state(AppState::new(design), render_state)
    }

    /// The app on a prepared state (e.g. [`AppState::from_review`]).
    pub fn with_state(state: AppState, render_state: Option<&egui_wgpu::RenderState>) -> Self {
        let adapter = render_state
            .map(|s| crate::render::describe_adapter(&s.adapter.get_info()))
            .unwrap_or_else(|| "no GPU".into());
        Self {
            chrome: super::chrome::Chrome::new(&state, false),
            state,
            tab: Tab::Configuration,
            viewport: render_state.map(Viewport::new),
            adapter,
            frame_ms: 0.0,
            interval_ms: 0.0,
            verbose: false,
            stats: (std::time::Instant::now(), 0, 0.0),
            panels: super::panels::all(),
            bench: None,
            then_compare: None,
        }
    }

    /// The side panel's contents (everything but the viewport).
    pub fn side(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            for p in &self.panels {
                let t = p.tab();
                ui.selectable_value(&mut self.tab, t, t.name());
            }
        });
        ui.separator();
        let mut cx = super::panels::PanelContext {
            has_viewport: self.viewport.is_some(),
            review_file: self.chrome.has_file.then(|| self.state.review.path.clone()),
            commands: Vec::new(),
        };
        let tab = self.tab;
        let state = &self.state;
        egui::ScrollArea::vertical().show(ui, |ui| {
            if let Some(p) = self.panels.iter_mut().find(|p| p.tab() == tab) {
                p.ui(ui, state, &mut cx);
            }
        });
        // What the panel asked for, applied once it is drawn (where undo records it); the
        // next frame shows it.
        if !cx.commands.is_empty() {
            ui.ctx().request_repaint();
        }
        for (c, gesture) in cx.commands {
            self.apply_in(c, gesture);
        }
    }
}

/// The app's look: egui's light theme, on the 3D view's background colour. The whole
/// window is cleared to that colour and neither the panels nor the viewport paint a
/// background of their own (on a software rasteriser every full-window fill costs a large
/// share of a frame).
pub fn style(ctx: &egui::Context) {
    ctx.set_theme(egui::Theme::Light);
    let [r, g, b] = crate::render::BACKGROUND.map(|c| (c * 255.0).round() as u8);
    ctx.all_styles_mut(|style| {
        style.visuals.panel_fill = egui::Color32::from_rgb(r, g, b);
    });
}

impl eframe::App for FullCircleApp {
    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        // A benchmark leaves the last session as it was, and so does a window still
        // reading it back (what it holds is not the session yet).
        if self.bench.is_some() || self.state.tasks.load.running() {
            return;
        }
        self.save_to(storage);
        self.chrome.stored = Some(self.state.document());
    }

    fn auto_save_interval(&self) -> std::time::Duration {
        super::chrome::AUTOSAVE
    }

    fn clear_color(&self, _visuals: &egui::Visuals) -> [f32; 4] {
        let [r, g, b] = crate::render::BACKGROUND;
        [r, g, b, 1.0]
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let t0 = std::time::Instant::now();
        let dt = ui.input(|i| i.stable_dt) as f64;
        let interval = ui.input(|i| i.unstable_dt) * 1e3;
        // Only back-to-back frames count towards the frame rate (not idle gaps).
        if interval.is_finite() && interval > 0.0 && interval < 100.0 {
            self.interval_ms = 0.9 * self.interval_ms + 0.1 * interval;
        }
        if let Some(cpu) = frame.info().cpu_usage.filter(|c| c.is_finite()) {
            self.frame_ms = 0.9 * self.frame_ms + 0.1 * cpu * 1e3;
        }
        if let Some(b) = &mut self.bench {
            if let Some(f) = b.frame(&mut self.state) {
                println!("{}", f.json(&self.adapter));
                self.chrome.allow_close = true;
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
            }
            ui.ctx().request_repaint();
        }
        self.state.tick(dt);
        self.take_loaded();
        self.take_adopted();
        if self.animating() {
            ui.ctx().request_repaint();
        }
        // Panels paint no background rectangle: the frame is cleared to the panel colour
        // instead (see `style` and `clear_color`). The status bar is drawn by `frame_ui`.
        self.frame_ui(ui);
        // What the menus, prompts and drops changed, derived before the 3D view draws it.
        self.state.derive();
        self.take_adopted();
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let Some(render_state) = frame.wgpu_render_state().cloned() else {
                    ui.label("no wgpu renderer");
                    return;
                };
                let scene = self.state.scene();
                let mut caption = crate::render::overlay::caption_lines(
                    self.state.design(),
                    &self.state.config.config,
                );
                if let (Some(spec), Some(at_pose)) =
                    (self.state.compare(), self.state.compare_config())
                {
                    caption.push(crate::render::overlay::compare_caption(
                        spec.design.as_design(),
                        &at_pose,
                    ));
                }
                let highlight =
                    crate::scene::interference::highlighted(&scene, &self.state.derived.collisions);
                let mut section_request = None;
                let mut note_request = None;
                if let Some(vp) = &mut self.viewport {
                    if let Some(view) = self.state.review.view_request.take() {
                        vp.take_view(view);
                    }
                    if std::mem::take(&mut self.chrome.frame_request) {
                        vp.request_frame();
                    }
                    ui.horizontal(|ui| {
                        for p in ViewPreset::ALL {
                            if ui.selectable_label(vp.preset == p, p.name()).clicked() {
                                let r = ui.ctx().content_rect();
                                vp.set_preset(p, &scene, r.width() / r.height().max(1.0));
                            }
                        }
                        ui.label(
                            "drag: orbit · right-drag: pan · wheel: zoom · double-click: frame",
                        );
                    });
                    vp.tools.primitives = self.state.controls.primitives;
                    vp.tools.section = self.state.doc.section;
                    let state = &self.state;
                    vp.show(ui, &scene, caption.clone(), &highlight, &|solid, world| {
                        state.point_in_part(solid, world)
                    });
                    // A click of the measuring mode: measured with the design shown.
                    if let Some((o, d, shift)) = vp.tools.measure_click.take() {
                        let cut = vp.tools.section.map(crate::render::section_plane);
                        let config = self.state.config.config;
                        vp.tools.measure.click(
                            &scene,
                            o,
                            d,
                            shift,
                            vp.tools.primitives,
                            cut,
                            self.state.design(),
                            &config,
                        );
                    }
                    // The section's handle dragged (applied below: one undo step a drag).
                    section_request = vp.tools.section_request.take();
                    // "add a note here": the part met and the point, in the scene shown.
                    note_request = vp.tools.note_request.take();
                    // The view the user has is the review's (what Save writes).
                    self.state.review.view = vp.view();
                    if let Some(path) = self.state.controls.pending_png.take() {
                        match vp.read_back(&render_state, caption) {
                            // Encoded and written on the file job.
                            Ok(img) => self.state.tasks.files.write_with(
                                std::path::Path::new(&path),
                                super::io::Wrote::Export,
                                move || crate::files::encode_png(&img).map_err(|e| e.to_string()),
                            ),
                            Err(e) => {
                                let m = format!("could not read the viewport back: {e}");
                                self.state.controls.export_message = Some(self.state.failed(m));
                            }
                        }
                    }
                }
                if let Some((solid, at)) = note_request {
                    self.apply_in(crate::app::commands::Command::AddNote(solid, at), None);
                    self.tab = crate::app::Tab::Notes;
                }
                if let Some((s, id)) = section_request
                    && Some(s) != self.state.doc.section
                {
                    self.apply_in(crate::app::commands::Command::SetSection(Some(s)), Some(id));
                }
            });
        let ms = t0.elapsed().as_secs_f32() * 1e3;
        if self.verbose {
            ui.ctx().request_repaint();
            self.stats.1 += 1;
            self.stats.2 = self.stats.2.max(ms);
            let dt = self.stats.0.elapsed().as_secs_f32();
            if dt >= 2.0 {
                eprintln!(
                    "frames: {} in {dt:.2} s = {:.1} fps; slowest ui() {:.1} ms; 3D images drawn so far {} (of {} frames with the view); σ dld12 = {:.4}",
                    self.stats.1,
                    self.stats.1 as f32 / dt,
                    self.stats.2,
                    frame.wgpu_render_state().map_or(0, |r| {
                        (r.renderer.read().callback_resources)
                            .get::<crate::render::cached::CachedView>()
                            .map_or(0, |c| c.renders)
                    }),
                    self.viewport.as_ref().map(|v| v.renders).unwrap_or(0),
                    self.state.sigma()[0]
                );
                self.stats = (std::time::Instant::now(), 0, 0.0);
            }
        }
    }
}

/// The window's icon: the package's 48 px icon (pkg/icons).
fn window_icon() -> egui::IconData {
    let png = include_bytes!("../../pkg/icons/48x48/fullcircle.png");
    match image::load_from_memory_with_format(png, image::ImageFormat::Png) {
        Ok(img) => {
            let img = img.to_rgba8();
            egui::IconData {
                width: img.width(),
                height: img.height(),
                rgba: img.into_raw(),
            }
        }
        Err(_) => egui::IconData::default(),
    }
}

/// Opens the window on a design.
pub fn run(
    design: Design,
    review: Option<(crate::review::Review, std::path::PathBuf)>,
    restore: bool,
    verbose: bool,
    compare: Option<std::path::PathBuf>,
    benchmark: Option<f64>,
) -> anyhow::Result<()> {
    if let Some(why) = no_display() {
        anyhow::bail!("{why}; {HEADLESS_HINT}");
    }
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        // The 3D view draws inside egui's pass while it moves and needs a depth buffer there.
        depth_buffer: 32,
        // Dithering costs a pow() per pixel, which a software rasteriser feels.
        dithering: false,
        wgpu_options: egui_wgpu::WgpuConfiguration {
            surface: egui_wgpu::SurfaceConfig {
                present_mode: std::env::var("FULLCIRCLE_PRESENT")
                    .ok()
                    .map(|v| match v.as_str() {
                        "fifo" => egui_wgpu::wgpu::PresentMode::Fifo,
                        "mailbox" => egui_wgpu::wgpu::PresentMode::Mailbox,
                        "immediate" => egui_wgpu::wgpu::PresentMode::Immediate,
                        _ => egui_wgpu::wgpu::PresentMode::AutoNoVsync,
                    })
                    .unwrap_or(if benchmark.is_some() {
                        // Immediate or mailbox: the benchmark measures the app, not vsync.
                        egui_wgpu::wgpu::PresentMode::AutoNoVsync
                    } else {
                        egui_wgpu::wgpu::PresentMode::AutoVsync
                    }),
                desired_maximum_frame_latency: std::env::var("FULLCIRCLE_LATENCY")
                    .ok()
                    .and_then(|v| v.parse().ok())
                    .or(Some(1)),
            },
            ..Default::default()
        },
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("fullcircle — accuracy design of a full-circle parallel manipulator")
            // The desktop entry's name (pkg/fullcircle.desktop) and the package's icon.
            .with_app_id("fullcircle")
            .with_icon(window_icon()),
        // A benchmark's window is always 1280×800, wherever the last one was.
        persist_window: benchmark.is_none(),
        ..Default::default()
    };
    eframe::run_native(
        "fullcircle",
        options,
        Box::new(move |cc| {
            style(&cc.egui_ctx);
            let state = match &review {
                // Nothing computed here: the analyses come from their tasks.
                Some((r, path)) => AppState::opening(r, path),
                None => AppState::standing_in(design),
            };
            let mut app = FullCircleApp::with_state(state, cc.wgpu_render_state.as_ref());
            // The workers' repaint callback, before anything restored asks them for work.
            let ctx = cc.egui_ctx.clone();
            let notify: std::sync::Arc<dyn Fn() + Send + Sync> =
                std::sync::Arc::new(move || ctx.request_repaint());
            app.state.set_notify(Some(notify));
            match (&review, cc.storage) {
                // --review overrides what the last session left.
                (Some((_, path)), storage) => {
                    if let Some(s) = storage {
                        app.restore_recent(s);
                    }
                    app.chrome.has_file = true;
                    app.chrome
                        .recent
                        .retain(|p| p != &path.display().to_string());
                    app.chrome.recent.insert(0, path.display().to_string());
                }
                (None, Some(s)) if restore => app.restore_from(s),
                (None, Some(s)) => app.restore_recent(s),
                (None, None) => {}
            }
            // --compare opens design B beside the review's design (an unsaved edit).
            if let Some(p) = &compare {
                if app.state.tasks.load.running() {
                    app.then_compare = Some(p.clone());
                } else {
                    app.compare_with(p);
                }
            }
            if let Some(seconds) = benchmark {
                // The Tolerances panel with the contributor chart and the ellipsoid (the
                // Compare view with --compare).
                app.tab = if compare.is_some() {
                    Tab::Compare
                } else {
                    Tab::Tolerances
                };
                app.state.controls.glyphs.show = true;
                app.bench = Some(super::bench::Bench::new(seconds));
            }
            app.verbose = verbose;
            if verbose {
                eprintln!("adapter: {}", app.adapter);
                if let Some(rs) = cc.wgpu_render_state.as_ref() {
                    eprintln!("surface format: {:?}", rs.target_format);
                }
            }
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| window_error(&e))
}

/// What to say when the app cannot run here.
const HEADLESS_HINT: &str =
    "to render without a window use `fullcircle --headless --snapshot out.png`";

/// Why no window can open (on Linux and the BSDs, no X11 or Wayland display is named in the
/// environment), or `None` where a display may be there.
fn no_display() -> Option<&'static str> {
    if cfg!(all(unix, not(target_os = "macos"))) {
        let set = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
        if !set("DISPLAY") && !set("WAYLAND_DISPLAY") {
            return Some(
                "no display to open the window on (neither DISPLAY nor WAYLAND_DISPLAY is set)",
            );
        }
    }
    None
}

/// One line for a failure to start the window: eframe's and winit's messages can carry
/// source paths of the machine that built the binary and several lines; keep the gist.
fn window_error(e: &eframe::Error) -> anyhow::Error {
    let text = e.to_string();
    // winit's OS errors read "os error at <path>:<line>: <message>"; keep the message.
    let gist = match text.find("os error at ") {
        Some(i) => {
            let rest = &text[i + "os error at ".len()..];
            let msg = rest.split_once(": ").map_or(rest, |(_, m)| m);
            format!("{}{}", &text[..i], msg)
        }
        None => text,
    };
    let gist = gist.lines().next().unwrap_or("").trim().to_string();
    anyhow::anyhow!("could not open the window ({gist}); {HEADLESS_HINT}")
}
