//! The review the app edits (docs/cli.md "Review files"). The document is the core's
//! [`Review`](crate::review::Review) itself, held as [`AppState::doc`] in the app's normal
//! form:
//!
//! - the design is a design file (its path absolute) or inline, never "the default";
//! - σ and the map are always given (what a review leaves out is resolved on opening);
//! - B's design file and the measurements file are absolute paths;
//! - the view is not in it: the viewport owns the view (it moves with every drag, which is
//!   no edit), and Save writes the view the user has;
//! - `[optimisation]` is there only while B is the design the search found.
//!
//! Save writes the document with paths made relative to the review's folder, the default
//! design as no design, and the configuration shown as a bookmark when it is none; opening
//! a review normalises it back. Undo snapshots the document whole ([`super::history`]), so a
//! field added to the review is undoable and saved by construction.
//!
//! [`AppState::doc`]: super::state::AppState::doc

use crate::kinematics::Configuration;
use crate::render::camera::ViewPreset;
use crate::review::Review;
use crate::review::View;
use std::path::Path;

/// The name Save gives the configuration shown when it is not one of the bookmarks (so a
/// reopened review shows it again).
pub const SHOWN: &str = "shown";

/// `path` made absolute against the working directory (as text), as the core makes every
/// path of a review it reads ([`crate::review::absolute`]).
pub fn absolute(path: &Path) -> String {
    crate::review::absolute(path).display().to_string()
}

/// The review's file and the controls around the document (the saved content itself is
/// [`super::state::AppState::doc`]).
#[derive(Debug, Clone)]
pub struct ReviewState {
    /// The review file's path: changed only by File ▸ Open, Save As and a dropped review
    /// (never by a text box). Meaningful once the review has a file
    /// ([`crate::app::chrome::Chrome::has_file`]).
    pub path: String,
    /// The view the user has (the viewport keeps it up to date; saved with the review, not
    /// an undo step).
    pub view: View,
    /// A view for the viewport to take at its next frame (after a review is opened).
    pub view_request: Option<View>,
    /// What the last review or tolerance-set action did.
    pub message: Option<String>,
    /// What the Compare panel's last action did.
    pub compare_message: Option<String>,
    /// What failed (a save, an export, a job), shown in the status bar until dismissed.
    pub errors: Vec<String>,
    /// σ became the certified optimum it was left to (no edit: the window's history takes
    /// it as it was all along).
    pub adopted: bool,
}

impl Default for ReviewState {
    fn default() -> Self {
        Self {
            path: "review.toml".into(),
            view: View::Preset(ViewPreset::Iso),
            view_request: None,
            message: None,
            compare_message: None,
            errors: Vec::new(),
            adopted: false,
        }
    }
}

/// The undoable content of the app: the review (the app's document, [`AppState::doc`])
/// and the configuration shown (restored exactly: no round trip through degrees). The
/// measurements are shared between copies, not copied per step.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    pub review: Review,
    pub shown: Configuration,
}

impl Document {
    /// What kind of edit turns `self` into `next`, for the Edit menu.
    pub fn describe(&self, next: &Document) -> &'static str {
        let (a, b) = (&self.review, &next.review);
        if a.design != b.design && a.compare != b.compare {
            "swap of A and B"
        } else if a.design != b.design {
            "design edit"
        } else if a.compare.is_some() != b.compare.is_some() {
            if b.compare.is_some() {
                "comparison opened"
            } else {
                "comparison closed"
            }
        } else if a.compare != b.compare {
            "comparison change"
        } else if a.sigma != b.sigma {
            "tolerance change"
        } else if a.configurations != b.configurations {
            "named configurations"
        } else if self.shown != next.shown {
            "configuration move"
        } else if a.cp != b.cp {
            "Cp change"
        } else if a.distribution != b.distribution {
            "distribution change"
        } else if a.shift != b.shift {
            "mean shift change"
        } else if a.optimisation != b.optimisation {
            "design search"
        } else if a.map != b.map {
            "map change"
        } else if a.calibration != b.calibration {
            "measurements"
        } else if a.notes != b.notes {
            "notes"
        } else if a.assembly != b.assembly {
            "assembly settings"
        } else if a.correlation != b.correlation {
            "correlation"
        } else if a.name != b.name {
            "review name"
        } else if a.current != b.current {
            "bookmark shown"
        } else {
            "review edit"
        }
    }
}
