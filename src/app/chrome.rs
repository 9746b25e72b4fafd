//! The app as a document editor: the menu bar (File, Edit, View, Help), the file dialog
//! (egui_file: drawn by egui itself, so it needs no desktop portal and runs inside
//! egui_kittest), opening files by content, drag-and-drop, the window title with the
//! unsaved mark, the unsaved-changes prompt, undo and redo, keyboard shortcuts, and
//! persistence through eframe's storage.

pub use super::Pending;
pub use super::dialog::{Dialog, DialogPurpose};
use super::history::History;
use super::state::AppState;
use super::{FullCircleApp, Tab};
use crate::design::Design;
use crate::render::camera::ViewPreset;
use crate::review::{Review, View};
use egui::{Key, KeyboardShortcut, Modifiers};
use std::path::{Path, PathBuf};

/// Files kept in File ▸ Open Recent.
const RECENT: usize = 8;

/// The editor's own state beside the app state.
pub struct Chrome {
    pub history: History,
    /// The file dialog.
    pub dialog: Dialog,
    pub recent: Vec<String>,
    /// An action held back by the unsaved-changes prompt.
    pub pending: Option<Pending>,
    /// The window may close now (the prompt said save or discard).
    pub allow_close: bool,
    pub show_shortcuts: bool,
    /// The review file is known (opened or saved): Save writes there without asking.
    pub has_file: bool,
    title: String,
    /// The camera should frame the scene at the next frame (shortcut F).
    pub frame_request: bool,
    /// The document as eframe's storage last received it.
    pub stored: Option<super::history::Document>,
    /// An action that waits for a Save As the prompt started.
    pub after_save: Option<Pending>,
    /// Where the side panel is and what a hovering file will do.
    pub drops: super::opening::Drops,
}

/// How often eframe saves the session (it saves after a frame once this has passed; the
/// app asks for such a frame while the stored session is behind).
pub const AUTOSAVE: std::time::Duration = std::time::Duration::from_secs(10);

impl Chrome {
    /// The editor for a state that counts as saved.
    pub fn new(state: &AppState, has_file: bool) -> Self {
        Self {
            history: History::new(state.document()),
            dialog: Dialog::default(),
            recent: Vec::new(),
            pending: None,
            allow_close: false,
            show_shortcuts: false,
            has_file,
            title: String::new(),
            frame_request: false,
            stored: None,
            after_save: None,
            drops: Default::default(),
        }
    }
}

/// The shortcuts, as Help ▸ Shortcuts lists them.
pub const SHORTCUTS: [(&str, &str); 10] = [
    ("Ctrl+O", "open a review, design or tolerance set"),
    ("Ctrl+S", "save the review"),
    ("Ctrl+Shift+S", "save the review as…"),
    ("Ctrl+Z", "undo"),
    ("Ctrl+Shift+Z, Ctrl+Y", "redo"),
    ("F", "frame the mechanism"),
    ("1 2 3 4", "view presets iso, top, front, side"),
    ("Space", "play or pause the path"),
    (
        "drag a .toml file",
        "open it (its kind is told from its content)",
    ),
    (
        "close with unsaved edits",
        "asks to save, discard or cancel",
    ),
];

impl FullCircleApp {
    /// Everything but the 3D view and the status bar: menu bar, side panel, dialogs,
    /// prompts, drops, shortcuts, title, undo bookkeeping (what the UI tests drive).
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        self.poll_files();
        self.shortcuts(ui.ctx());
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
        self.drops(&ctx);
        self.close_request(&ctx);
        self.prompt(&ctx);
        self.shortcut_window(&ctx);
        self.observe(&ctx);
        self.title(&ctx);
        // An idle app draws no frames, and eframe saves the session only after one: while
        // the stored session is behind, ask for a frame after the autosave interval.
        if self.chrome.stored.as_ref() != Some(&self.state.document()) {
            ctx.request_repaint_after(AUTOSAVE + std::time::Duration::from_millis(500));
        }
    }

    /// Whether the document differs from what was last opened or saved.
    pub fn unsaved(&self) -> bool {
        self.chrome.history.unsaved(&self.state.document())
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

    /// Records a step when the user is not mid-gesture.
    fn observe(&mut self, ctx: &egui::Context) {
        // Mid-gesture: a button held, a field being typed, or the path playing (one step
        // when it stops).
        let settled = !ctx.input(|i| i.pointer.any_down())
            && !ctx.egui_wants_keyboard_input()
            && !self.state.config.playing
            // The benchmark's sweep is one long drag.
            && self.bench.is_none();
        self.chrome.history.observe(&self.state.document(), settled);
    }

    /// Undoes the last step.
    pub fn undo(&mut self) {
        if let Some(doc) = self.chrome.history.undo(&self.state.document()) {
            self.state.restore(&doc);
        }
    }

    /// Redoes the last undone step.
    pub fn redo(&mut self) {
        if let Some(doc) = self.chrome.history.redo(&self.state.document()) {
            self.state.restore(&doc);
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
            self.state.config.playing = !self.state.config.playing;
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
                        self.state.swap_compare();
                    }
                    if ui.button("Close comparison").clicked() {
                        self.state.set_compare(None);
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

    /// Saves the review at its file (asks for one first when there is none).
    pub fn save(&mut self) {
        if !self.chrome.has_file {
            self.open_dialog(DialogPurpose::SaveAs);
            return;
        }
        let path = PathBuf::from(&self.state.review.path);
        self.write_review(&path);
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

    pub(super) fn perform(&mut self, action: Pending) {
        match action {
            Pending::New => {
                // Nothing is computed here: the analysis is kept, or recomputed on its job.
                // The file requests in flight stay (with their repaint notice).
                let files = std::mem::take(&mut self.state.tasks.files);
                self.state = self.state.renew(Design::embedded());
                self.state.tasks.files = files;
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
                let what = super::io::Read::Describe { to_compare };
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
            // A measurements CSV, wherever it is dropped, goes to the Calibration panel;
            // dropped on the Compare panel a file is design B; else it is opened.
            let what = super::io::Read::Dropped { to_compare };
            self.state.tasks.files.read(&p, what);
        }
    }

    fn close_request(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested())
            && self.unsaved()
            && !self.chrome.allow_close
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.chrome.pending = Some(Pending::Close);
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
                self.chrome.after_save = Some(action);
                self.save();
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
        if let Ok(text) = review.to_toml_string() {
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
        let path = PathBuf::from(path);
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let Ok(review) = Review::parse(&text, "the last session's review", &base) else {
            return;
        };
        let has_file = storage.get_string(KEY_HAS_FILE).as_deref() == Some("true");
        let unsaved = storage.get_string(KEY_UNSAVED).as_deref() == Some("true");
        self.state.apply_review(&review, &path);
        if let Some(m) = storage.get_string(KEY_MOTORS) {
            let v: Vec<f64> = m.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            if let [a, b, c] = v[..] {
                self.state
                    .config
                    .set_motors(self.state.doc.design.as_design(), [a, b, c]);
                self.state.refresh_collisions();
            }
        }
        self.state.review.message = Some("reopened the last session's review".into());
        self.chrome.has_file = has_file;
        // Unsaved edits stay unsaved: what counts as saved is the file as it is on disk (or
        // nothing, for a review never saved).
        let saved = if unsaved && !has_file {
            AppState::new(Design::embedded()).document()
        } else if unsaved {
            match Review::read(&path) {
                Ok(on_disk) => {
                    let mut s = AppState::new(on_disk.design.design());
                    s.apply_review(&on_disk, &path);
                    s.document()
                }
                Err(_) => AppState::new(Design::embedded()).document(),
            }
        } else {
            self.state.document()
        };
        self.chrome.history = History::new(saved);
        // The restored state is one step ahead of what is saved.
        self.chrome.history.observe(&self.state.document(), true);
    }
}

const KEY_REVIEW: &str = "fullcircle.review";
const KEY_PATH: &str = "fullcircle.review_path";
const KEY_HAS_FILE: &str = "fullcircle.review_has_file";
const KEY_UNSAVED: &str = "fullcircle.unsaved";
const KEY_RECENT: &str = "fullcircle.recent";
const KEY_TAB: &str = "fullcircle.tab";
const KEY_MOTORS: &str = "fullcircle.motors";

/// An Edit menu item: `verb` and what it would act on, disabled when there is nothing.
fn history_item(ui: &mut egui::Ui, verb: &str, what: Option<&str>) -> bool {
    let text = match what {
        Some(l) => format!("{verb} {l}"),
        None => verb.to_string(),
    };
    ui.add_enabled(what.is_some(), egui::Button::new(text))
        .clicked()
}
