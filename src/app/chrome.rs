//! The app as a document editor: the menu bar (File, Edit, View, Help), the file dialog
//! (egui_file: drawn by egui itself, so it needs no desktop portal and runs inside
//! egui_kittest), opening files by content, drag-and-drop, the window title with the
//! unsaved mark, the unsaved-changes prompt, undo and redo, keyboard shortcuts, and
//! persistence through eframe's storage.

pub use super::Pending;
pub use super::dialog::{Dialog, DialogPurpose, with_toml_extension};
use super::history::History;
use super::state::AppState;

/// Files kept in File ▸ Open Recent.
pub(crate) const RECENT: usize = 8;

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
    pub(crate) title: String,
    /// The camera should frame the scene at the next frame (shortcut F).
    pub frame_request: bool,
    /// The document as eframe's storage last received it.
    pub stored: Option<super::document::Document>,
    /// The review's saves: what waits for one, and what waits for the writes to finish.
    pub saves: Saves,
    /// Where the side panel is and what a hovering file will do.
    pub drops: super::opening::Drops,
}

/// What waits for the review's saves and the other writes.
#[derive(Debug, Default)]
pub struct Saves {
    /// The action the prompt's "save" holds back: for the Save As dialog it opened
    /// (`None`), then for the write of that number.
    pub after: Option<(Option<u64>, Pending)>,
    /// Review writes asked for so far (each write's number).
    pub writes: u64,
    /// New, Open or Close, waiting for the writes and exports in flight ("saving …"),
    /// with the document as it was when the wait began (edited meanwhile, it asks again).
    pub waiting: Option<(Pending, super::document::Document)>,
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
            saves: Saves::default(),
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

pub(crate) const KEY_REVIEW: &str = "fullcircle.review";
pub(crate) const KEY_PATH: &str = "fullcircle.review_path";
pub(crate) const KEY_HAS_FILE: &str = "fullcircle.review_has_file";
pub(crate) const KEY_UNSAVED: &str = "fullcircle.unsaved";
pub(crate) const KEY_RECENT: &str = "fullcircle.recent";
pub(crate) const KEY_TAB: &str = "fullcircle.tab";
pub(crate) const KEY_MOTORS: &str = "fullcircle.motors";
