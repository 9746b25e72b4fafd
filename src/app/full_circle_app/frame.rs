//! The app's frame (the `impl` of [`FullCircleApp`] moved from chrome.rs, where its types stay).

use crate::app::chrome::*;
pub use crate::app::dialog::{DialogPurpose, with_toml_extension};
use crate::app::full_circle_app::FullCircleApp;
use crate::app::history::History;
use crate::app::pending::Pending;
use crate::app::state::AppState;
use crate::app::tab::Tab;
use crate::design::Design;
use crate::render::camera::ViewPreset;
use crate::review::View;
use egui::{Key, KeyboardShortcut, Modifiers};
use std::path::{Path, PathBuf};

impl FullCircleApp {
    /// Everything but the 3D view and the status bar: menu bar, side panel, dialogs,
    /// prompts, drops, shortcuts, title, undo bookkeeping (what the UI tests drive).
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        self.poll_files();
        self.resume_waiting();
        self.status_bar(ui);
        // The last session being read back (the start-up task): no edits meanwhile.
        let loading = self.state.tasks.load.running();
        if loading {
            egui::Modal::new(egui::Id::unique("reopening")).show(ui.ctx(), |ui| {
                ui.heading("reopening the last session …");
            });
        } else {
            self.shortcuts(ui.ctx());
        }
        egui::Panel::top("menu")
            .frame(egui::Frame::NONE.inner_margin(egui::Margin::symmetric(8, 4)))
            .show(ui, |ui| self.menu_bar(ui));
        let side = egui::Panel::left("side")
            .frame(egui::Frame::NONE.inner_margin(egui::Margin::same(8)))
            .default_size(440.0)
            .min_size(380.0)
            .resizable(true)
            .show(ui, |ui| self.side(ui));
        self.chrome.drops.side_rect = Some(side.response.rect);
        let ctx = ui.ctx().clone();
        self.dialogs(&ctx);
        if !loading {
            self.drops(&ctx);
        }
        self.close_request(&ctx);
        self.prompt(&ctx);
        self.mesh_prompt(&ctx);
        self.replace_prompt(&ctx);
        self.waiting_note(&ctx);
        self.shortcut_window(&ctx);
        self.observe(&ctx);
        self.title(&ctx);
        // An idle app draws no frames, and eframe saves the session only after one: while
        // the stored session is behind, ask for a frame after the autosave interval.
        let behind = (self.chrome.stored.as_ref())
            .is_none_or(|d| d.review != self.state.doc || d.shown != self.state.config.config);
        if behind {
            ctx.request_repaint_after(AUTOSAVE + std::time::Duration::from_millis(500));
        }
    }

    /// Whether the document differs from what was last opened or saved.
    pub fn unsaved(&self) -> bool {
        self.chrome.history.unsaved_state(&self.state)
    }

    /// What is being written (the file job's queue, the report or workbook, a viewport PNG
    /// still to read back): New, Open and Close wait for it.
    pub fn writing(&self) -> Vec<&'static str> {
        let s = &self.state;
        let mut what = Vec::new();
        if s.tasks.files.busy() {
            what.push("the files being written");
        }
        if s.tasks.report.running() {
            what.push("the report");
        }
        if s.controls.pending_png.is_some() {
            what.push("the viewport PNG");
        }
        what
    }

    /// Carries out New, Open or Close once nothing is being written any more.
    pub(super) fn resume_waiting(&mut self) {
        if self.chrome.saves.waiting.is_some() && self.writing().is_empty() {
            let (action, then) = self.chrome.saves.waiting.take().expect("checked");
            // Edited while it waited (undo, the path played): the prompt asks again.
            if self.state.doc != then.review || self.state.config.config != then.shown {
                self.request(action);
            } else {
                self.perform(action);
            }
        }
    }

    /// The status bar: the adapter and frame time, the design, and what failed (until
    /// dismissed).
    fn status_bar(&mut self, ui: &mut egui::Ui) {
        let bare = egui::Frame::NONE.inner_margin(egui::Margin::same(8));
        let mut dismiss = None;
        egui::Panel::bottom("status").frame(bare).show(ui, |ui| {
            for (i, e) in self.state.review.errors.iter().enumerate() {
                ui.horizontal(|ui| {
                    ui.colored_label(crate::app::panels::RED, format!("failed: {e}"));
                    if ui.small_button("dismiss").clicked() {
                        dismiss = Some(i);
                    }
                });
            }
            ui.horizontal(|ui| {
                ui.label(format!("adapter: {}", self.adapter));
                ui.separator();
                let mut text = format!("frame CPU {:.1} ms", self.frame_ms);
                if self.continuous(ui.ctx()) && self.interval_ms > 0.0 {
                    text += &format!(" · {:.0} fps", 1000.0 / self.interval_ms);
                }
                ui.label(text);
                ui.separator();
                ui.label(format!("design '{}'", self.state.design().name));
                if let Some((w, _)) = &self.chrome.saves.waiting {
                    ui.separator();
                    ui.label(format!("saving … ({} waits)", w.name()));
                }
            });
        });
        if let Some(i) = dismiss {
            self.apply(crate::app::commands::Command::DismissError(i));
        }
    }

    /// The window title: the review's name and file, and a leading * while unsaved.
    pub fn window_title(&self) -> String {
        let file = if self.chrome.has_file {
            self.state.review.path.clone()
        } else {
            "not saved yet".into()
        };
        format!(
            "{}{} ({file}) — fullcircle",
            if self.unsaved() { "* " } else { "" },
            self.state.doc.name
        )
    }

    fn title(&mut self, ctx: &egui::Context) {
        let t = self.window_title();
        if t != self.chrome.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(t.clone()));
            self.chrome.title = t;
        }
    }

    /// Ends a drag's gesture when the pointer is released, and records what changed
    /// outside the commands (a job's result, the path played) as a step when the user is
    /// not mid-gesture.
    fn observe(&mut self, ctx: &egui::Context) {
        let down = ctx.input(|i| i.pointer.any_down());
        // A drag ends when the pointer is released; typing into a field, when it loses focus.
        if !down && !ctx.text_edit_focused() {
            self.chrome.history.end_gesture();
        }
        // Mid-gesture: a button held, or the path playing (one step when it stops).
        let settled = !down
            && !self.state.config.playing
            // The benchmark's sweep is one long drag.
            && self.bench.is_none();
        self.chrome.history.observe_state(&self.state, settled);
    }

    /// Undoes the last step.
    pub fn undo(&mut self) {
        self.take_adopted();
        if let Some(doc) = self.chrome.history.undo(&self.state.document()) {
            self.state.restore(&doc);
            self.take_adopted();
        }
    }

    /// Redoes the last undone step.
    pub fn redo(&mut self) {
        self.take_adopted();
        if let Some(doc) = self.chrome.history.redo(&self.state.document()) {
            self.state.restore(&doc);
            self.take_adopted();
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        let cmd = |k| KeyboardShortcut::new(Modifiers::COMMAND, k);
        let cmd_shift = |k| KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, k);
        let take = |s: KeyboardShortcut| ctx.input_mut(|i| i.consume_shortcut(&s));
        // Longest combinations first: Ctrl+Shift+Z must not read as Ctrl+Z.
        if take(cmd_shift(Key::S)) {
            self.open_dialog(DialogPurpose::SaveAs);
        }
        if take(cmd_shift(Key::Z)) || take(cmd(Key::Y)) {
            self.redo();
        }
        if take(cmd(Key::Z)) {
            self.undo();
        }
        if take(cmd(Key::O)) {
            self.open_dialog(DialogPurpose::Open);
        }
        if take(cmd(Key::S)) {
            self.save();
        }
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let plain = |k| KeyboardShortcut::new(Modifiers::NONE, k);
        if take(plain(Key::F)) {
            self.chrome.frame_request = true;
        }
        for (k, p) in [Key::Num1, Key::Num2, Key::Num3, Key::Num4]
            .into_iter()
            .zip(ViewPreset::ALL)
        {
            if take(plain(k)) {
                self.state.review.view_request = Some(View::Preset(p));
            }
        }
        if take(plain(Key::Space)) {
            self.apply(crate::app::commands::Command::TogglePlay);
        }
    }

    fn menu_bar(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New").clicked() {
                    self.request(Pending::New);
                }
                if ui.button("Open…").clicked() {
                    self.open_dialog(DialogPurpose::Open);
                }
                if ui.button("Save").clicked() {
                    self.save();
                }
                if ui.button("Save As…").clicked() {
                    self.open_dialog(DialogPurpose::SaveAs);
                }
                if ui.button("Compare with…").clicked() {
                    self.open_dialog(DialogPurpose::Compare);
                }
                if self.state.compare().is_some() {
                    if ui.button("Swap A and B").clicked() {
                        self.apply(crate::app::commands::Command::SwapCompare);
                    }
                    if ui.button("Close comparison").clicked() {
                        self.apply(crate::app::commands::Command::SetCompare(None));
                    }
                }
                ui.menu_button("Open Recent", |ui| {
                    if self.chrome.recent.is_empty() {
                        ui.label("(none yet)");
                    }
                    for p in self.chrome.recent.clone() {
                        if ui.button(&p).clicked() {
                            self.open_path(Path::new(&p));
                        }
                    }
                });
                ui.menu_button("Export", |ui| {
                    for (label, purpose) in [
                        ("viewport PNG…", DialogPurpose::ExportPng),
                        ("indices CSV…", DialogPurpose::ExportIndices),
                        ("tolerances CSV…", DialogPurpose::ExportTolerancesCsv),
                        ("tolerance set (TOML)…", DialogPurpose::ExportToleranceSet),
                        ("Review report…", DialogPurpose::ExportReport),
                        ("Workbook…", DialogPurpose::ExportWorkbook),
                        ("Scene as glTF…", DialogPurpose::ExportGltf),
                    ] {
                        if ui.button(label).clicked() {
                            self.open_dialog(purpose);
                        }
                    }
                });
            });
            ui.menu_button("Edit", |ui| {
                if history_item(ui, "Undo", self.chrome.history.undo_label()) {
                    self.undo();
                }
                if history_item(ui, "Redo", self.chrome.history.redo_label()) {
                    self.redo();
                }
            });
            ui.menu_button("View", |ui| {
                for p in ViewPreset::ALL {
                    if ui.button(p.name()).clicked() {
                        self.state.review.view_request = Some(View::Preset(p));
                    }
                }
                if ui.button("frame the mechanism").clicked() {
                    self.chrome.frame_request = true;
                }
                ui.separator();
                // Meshes or primitives (the interference check is not changed by it).
                let mut primitives = self.state.controls.primitives;
                let has = self.state.design().meshes.loaded.is_some();
                let toggle = ui
                    .add_enabled(has, egui::Checkbox::new(&mut primitives, "Primitives"))
                    .on_hover_text(
                        "draw the primitives the design's dimensions make instead of the parts' CAD meshes",
                    )
                    .on_disabled_hover_text("the design gives no part a mesh (Design ▸ Meshes)");
                if toggle.changed() {
                    self.state.controls.primitives = primitives;
                }
                if let Some(vp) = &mut self.viewport {
                    let toggle = ui.checkbox(&mut vp.tools.measure.on, "Measure")
                        .on_hover_text("click two points for their distance, Shift-click two parts for their clearance; Esc leaves");
                    if toggle.changed() && !vp.tools.measure.on {
                        vp.tools.measure.leave();
                    }
                    // The last measurement kept as a note at its middle (an undo step).
                    let kept = vp.tools.measure.last.as_ref().and_then(|m| m.note());
                    if ui
                        .add_enabled(kept.is_some(), egui::Button::new("Keep the measurement as a note"))
                        .on_disabled_hover_text("measure two points or two parts first (View ▸ Measure)")
                        .clicked()
                        && let Some((at, text)) = kept
                    {
                        self.apply(crate::app::commands::Command::AddPointNote(at, text));
                        self.tab = crate::app::Tab::Notes;
                        ui.close();
                    }
                }
                ui.separator();
                // The section cut: on at the platform's azimuth, its angle and offset.
                let now = self.state.doc.section;
                let mut on = now.is_some();
                let theta0 = self.state.config.config.pose.theta0.to_degrees();
                let mut s = now.unwrap_or(crate::review::Section {
                    psi_deg: (theta0 * 100.0).round() / 100.0,
                    offset_mm: 0.0,
                });
                // A drag of ψ or the offset is one undo step (its widget the gesture).
                let mut gesture = None;
                let mut changed = ui
                    .checkbox(&mut on, "Section")
                    .on_hover_text("cut the view by the plane through Z at azimuth ψ (drag its handle in the view to turn it)")
                    .changed();
                let rho = self.state.design().task.rho_max;
                ui.add_enabled_ui(on, |ui| {
                    ui.horizontal(|ui| {
                        let label = ui.label("ψ");
                        let r = ui
                            .add(egui::DragValue::new(&mut s.psi_deg).speed(0.5).suffix("°").max_decimals(2))
                            .labelled_by(label.id);
                        if r.changed() {
                            changed = true;
                            gesture = Some(r.id);
                        }
                        let label = ui.label("offset");
                        let r = ui
                            .add(
                                egui::DragValue::new(&mut s.offset_mm)
                                    .speed(1.0)
                                    .range(-rho..=rho)
                                    .suffix(" mm"),
                            )
                            .labelled_by(label.id);
                        if r.changed() {
                            changed = true;
                            gesture = Some(r.id);
                        }
                    });
                });
                if changed {
                    let next = on.then_some(s);
                    if next != now {
                        self.apply_in(crate::app::commands::Command::SetSection(next), gesture);
                    }
                }
            });
            ui.menu_button("Help", |ui| {
                if ui.button("Shortcuts").clicked() {
                    self.chrome.show_shortcuts = true;
                }
            });
            if self.unsaved() {
                ui.label("* unsaved changes");
            }
        });
    }

    /// Saves the review at its file; a review never saved is saved as (the dialog).
    pub fn save(&mut self) {
        self.save_then(None);
    }

    /// [`Self::save`], and `then` once the review is written (the prompt's "save").
    fn save_then(&mut self, then: Option<Pending>) {
        if !self.chrome.has_file {
            self.open_dialog(DialogPurpose::SaveAs);
            // After open_dialog, which lets go of what waited for another dialog.
            self.chrome.saves.after = then.map(|t| (None, t));
            return;
        }
        let path = PathBuf::from(&self.state.review.path);
        let id = self.write_review(&path, true);
        if let (Some(id), Some(t)) = (id, then) {
            self.chrome.saves.after = Some((Some(id), t));
        }
    }

    /// Save As onto `path` (`.toml` added to a name without an extension): an existing
    /// file is replaced only once the user says so.
    pub fn save_as(&mut self, path: PathBuf) {
        let path = with_toml_extension(path);
        let id = self.write_review(&path, false);
        // What waited for the dialog waits for this write.
        if let Some((waiting @ None, _)) = &mut self.chrome.saves.after {
            match id {
                Some(id) => *waiting = Some(id),
                None => self.chrome.saves.after = None,
            }
        }
    }

    /// "Replace the existing file?" after a Save As onto one.
    fn replace_prompt(&mut self, ctx: &egui::Context) {
        let Some((path, refused)) = self.chrome.dialog.replace.clone() else {
            return;
        };
        let mut answer = None;
        egui::Modal::new(egui::Id::unique("replace prompt")).show(ctx, |ui| {
            ui.heading("Replace the existing file?");
            ui.label(format!(
                "'{}' already exists. Replacing it loses what it holds.",
                path.display()
            ));
            ui.horizontal(|ui| {
                if ui.button("replace").clicked() {
                    answer = Some(true);
                }
                if ui.button("cancel").clicked() {
                    answer = Some(false);
                }
            });
        });
        match answer {
            Some(true) => {
                self.chrome.dialog.replace = None;
                let id = self.write_review(&path, true);
                // What waited for the refused write waits for this one.
                if let Some((waiting @ Some(_), _)) = &mut self.chrome.saves.after
                    && *waiting == Some(refused)
                {
                    *waiting = id;
                    if id.is_none() {
                        self.chrome.saves.after = None;
                    }
                }
            }
            Some(false) => {
                self.chrome.dialog.replace = None;
                // What waited for this save is not done (another write's stays).
                if matches!(&self.chrome.saves.after, Some((Some(w), _)) if *w == refused) {
                    self.chrome.saves.after = None;
                }
            }
            None => {}
        }
    }

    /// While New, Open or Close waits for writes: what it waits for, and a way out.
    fn waiting_note(&mut self, ctx: &egui::Context) {
        let Some((action, _)) = &self.chrome.saves.waiting else {
            return;
        };
        let name = action.name();
        let what = self.writing().join(", ");
        let mut stop = false;
        egui::Modal::new(egui::Id::unique("saving note")).show(ctx, |ui| {
            ui.heading("saving …");
            ui.label(format!("{name} waits for {what} to be written."));
            if ui.button(format!("cancel the {name}")).clicked() {
                stop = true;
            }
        });
        if stop {
            self.chrome.saves.waiting = None;
        }
        ctx.request_repaint_after(std::time::Duration::from_millis(50));
    }

    pub(super) fn remember(&mut self, path: &str) {
        self.chrome.recent.retain(|p| p != path);
        self.chrome.recent.insert(0, path.to_string());
        self.chrome.recent.truncate(RECENT);
    }

    /// New, opening a review and Close go through here: with unsaved changes they wait for
    /// the prompt.
    pub fn request(&mut self, action: Pending) {
        if self.unsaved() {
            self.chrome.pending = Some(action);
        } else {
            self.perform(action);
        }
    }

    /// Carries out New, Open or Close; while something is being written it waits for it
    /// ("saving …").
    pub(super) fn perform(&mut self, action: Pending) {
        if !self.writing().is_empty() {
            self.chrome.saves.waiting = Some((action, self.state.document()));
            return;
        }
        match action {
            Pending::New => {
                // A "replace?" or a save's follow-up of the review before is not the new
                // one's.
                self.chrome.dialog.replace = None;
                self.chrome.saves.after = None;
                // Nothing is computed here: the analysis is kept, or recomputed on its job.
                // The file requests in flight stay (with their repaint notice).
                let files = std::mem::take(&mut self.state.tasks.files);
                let errors = std::mem::take(&mut self.state.review.errors);
                // The dialogs open where the last review was.
                let folder = Path::new(&self.state.review.path)
                    .parent()
                    .map(Path::to_path_buf);
                self.state = self.state.renew(Design::embedded());
                self.state.tasks.files = files;
                self.state.review.errors = errors;
                if let Some(f) = folder {
                    self.state.review.path = f.join("review.toml").display().to_string();
                }
                self.state.review.view_request = Some(View::Preset(ViewPreset::Iso));
                self.chrome.history = History::new(self.state.document());
                self.chrome.has_file = false;
            }
            Pending::Open(review, path) => self.show_review(&review, &path),
            Pending::Close => {
                self.chrome.allow_close = true;
            }
        }
    }

    fn drops(&mut self, ctx: &egui::Context) {
        let hovered: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .hovered_files
                .iter()
                .filter_map(|f| f.path.clone())
                .collect()
        });
        // Onto the Compare panel: the Compare tab shown and the pointer over the side panel
        // (where the window reports it during the drag).
        let pointer = ctx.input(|i| i.pointer.hover_pos());
        let to_compare = self.tab == Tab::Compare
            && pointer.is_none_or(|p| (self.chrome.drops.side_rect).is_none_or(|r| r.contains(p)));
        // What a hovering file will do is told by the file job (once per file and place).
        let asked = (self.chrome.drops.hovered.as_ref()).map(|h| (h.0.clone(), h.1));
        match hovered.first() {
            Some(p) if asked.as_ref() != Some(&(p.clone(), to_compare)) => {
                self.chrome.drops.hovered = Some((p.clone(), to_compare, None));
                let what = crate::app::io::Read::Describe { to_compare };
                self.state.tasks.files.read(p, what);
            }
            Some(_) => {}
            None => self.chrome.drops.hovered = None,
        }
        if let Some((_, _, Some(what))) = &self.chrome.drops.hovered {
            egui::Area::new(egui::Id::unique("drop label"))
                .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
                .order(egui::Order::Foreground)
                .show(ctx, |ui| {
                    egui::Frame::popup(ui.style()).show(ui, |ui| {
                        ui.heading(what);
                    });
                });
        }
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        for p in dropped {
            // A mesh file asks which part it is.
            if crate::mesh::load::is_mesh_path(&p) {
                (self.state.controls.mesh_drop).push((p, crate::clearance::Solid::Platform));
                continue;
            }
            // A measurements CSV, wherever it is dropped, goes to the Calibration panel;
            // dropped on the Compare panel a file is design B; else it is opened.
            let what = crate::app::io::Read::Dropped { to_compare };
            self.state.tasks.files.read(&p, what);
        }
    }

    fn close_request(&mut self, ctx: &egui::Context) {
        // With unsaved edits the prompt asks; with writes in flight the close waits for
        // them.
        if ctx.input(|i| i.viewport().close_requested())
            && !self.chrome.allow_close
            && (self.unsaved() || !self.writing().is_empty())
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            if self.chrome.pending.is_none() && self.chrome.saves.waiting.is_none() {
                self.request(Pending::Close);
            }
        }
        if self.chrome.allow_close && self.chrome.pending.is_none() {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    fn prompt(&mut self, ctx: &egui::Context) {
        let Some(action) = self.chrome.pending.clone() else {
            return;
        };
        let mut answer = None;
        egui::Modal::new(egui::Id::unique("unsaved prompt")).show(ctx, |ui| {
            ui.heading("Save the changes to the review?");
            ui.label(format!(
                "'{}' has unsaved changes ({}).",
                self.state.doc.name,
                self.chrome.history.undo_label().unwrap_or("edits")
            ));
            ui.horizontal(|ui| {
                if ui.button("save").clicked() {
                    answer = Some("save");
                }
                if ui.button("discard").clicked() {
                    answer = Some("discard");
                }
                if ui.button("cancel").clicked() {
                    answer = Some("cancel");
                }
            });
        });
        match answer {
            Some("save") => {
                self.chrome.pending = None;
                // The action once the review is written (no file yet: Save As first).
                self.save_then(Some(action));
            }
            Some("discard") => {
                self.chrome.pending = None;
                self.perform(action);
            }
            Some(_) => self.chrome.pending = None,
            None => {}
        }
    }

    fn shortcut_window(&mut self, ctx: &egui::Context) {
        let mut open = self.chrome.show_shortcuts;
        egui::Window::new("Shortcuts")
            .open(&mut open)
            .resizable(false)
            .show(ctx, |ui| {
                egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                    for (k, what) in SHORTCUTS {
                        ui.strong(k);
                        ui.label(what);
                        ui.end_row();
                    }
                });
            });
        self.chrome.show_shortcuts = open;
    }

    /// Saves the review being edited (as review TOML, with its file and whether it was
    /// saved), the recent files and the tab through eframe's storage.
    pub fn save_to(&self, storage: &mut dyn eframe::Storage) {
        // The configuration shown is stored apart, not as a bookmark.
        let review = self
            .state
            .to_review_at(Path::new(&self.state.review.path), false);
        if let Ok(text) = review.to_toml_at(Path::new(&self.state.review.path)) {
            storage.set_string(KEY_REVIEW, text);
        }
        let m = self.state.config.motors_deg;
        storage.set_string(KEY_MOTORS, format!("{:?},{:?},{:?}", m[0], m[1], m[2]));
        storage.set_string(KEY_PATH, self.state.review.path.clone());
        storage.set_string(KEY_HAS_FILE, self.chrome.has_file.to_string());
        storage.set_string(KEY_UNSAVED, self.unsaved().to_string());
        storage.set_string(KEY_RECENT, self.chrome.recent.join("\n"));
        storage.set_string(KEY_TAB, format!("{:?}", self.tab));
    }

    /// Takes only the recent files from the storage (when `--review` says what to open).
    pub fn restore_recent(&mut self, storage: &dyn eframe::Storage) {
        if let Some(recent) = storage.get_string(KEY_RECENT) {
            self.chrome.recent = recent.lines().map(str::to_string).collect();
        }
    }

    /// Reopens what [`Self::save_to`] kept: the review with its unsaved edits (still
    /// marked unsaved), the recent files and the tab. Nothing is changed when the storage
    /// holds nothing or something that no longer reads.
    pub fn restore_from(&mut self, storage: &dyn eframe::Storage) {
        if let Some(recent) = storage.get_string(KEY_RECENT) {
            self.chrome.recent = recent.lines().map(str::to_string).collect();
        }
        if let Some(tab) = storage.get_string(KEY_TAB)
            && let Some(t) = (self.panels.iter().map(|p| p.tab())).find(|t| format!("{t:?}") == tab)
        {
            self.tab = t;
        }
        let (Some(text), Some(path)) =
            (storage.get_string(KEY_REVIEW), storage.get_string(KEY_PATH))
        else {
            return;
        };
        let motors = storage.get_string(KEY_MOTORS).and_then(|m| {
            let v: Vec<f64> = m.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            <[f64; 3]>::try_from(v).ok()
        });
        let stored = crate::app::load::Stored {
            text,
            path: PathBuf::from(path),
            has_file: storage.get_string(KEY_HAS_FILE).as_deref() == Some("true"),
            unsaved: storage.get_string(KEY_UNSAVED).as_deref() == Some("true"),
            motors,
        };
        // Read and parsed (with the files it names, and what the file holds as saved) on
        // the start-up task; the window says so meanwhile and takes no edits.
        let work = crate::app::load::session(stored, AppState::saved_document);
        self.state.tasks.load.start((), (), work);
    }

    /// Puts the last session's review on screen once the start-up task read it
    /// ([`Self::restore_from`]): its edits still unsaved (an undo goes back to the file as
    /// it is on disk), the configuration shown, the file.
    pub(crate) fn put_session(&mut self, s: crate::app::load::Session) {
        self.state.apply_review(&s.review, &s.stored.path);
        if let Some(m) = s.stored.motors {
            self.state
                .config
                .set_motors(self.state.doc.design.as_design(), m);
        }
        self.state.review.message = Some("reopened the last session's review".into());
        self.chrome.has_file = s.stored.has_file;
        let now = self.state.document();
        // Unsaved edits stay unsaved: what counts as saved is the file as it is on disk (or
        // nothing, for a review never saved), and the restored state is one step ahead.
        self.chrome.history = History::new(s.saved.unwrap_or_else(|| now.clone()));
        self.chrome.history.observe(&now, true);
        self.state.derive();
    }
}

/// An Edit menu item: `verb` and what it would act on, disabled when there is nothing.
fn history_item(ui: &mut egui::Ui, verb: &str, what: Option<&str>) -> bool {
    let text = match what {
        Some(l) => format!("{verb} {l}"),
        None => verb.to_string(),
    };
    ui.add_enabled(what.is_some(), egui::Button::new(text))
        .clicked()
}
