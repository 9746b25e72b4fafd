//! Start-up loading as a task: the last session's review read back from the window's
//! storage — parsed with the files it names, and what its file holds on disk built as the
//! document that counts as saved (its design's analysis, and the certified optimum of a
//! review without a tolerance set, take a while) — off the UI thread. The window opens at
//! once and says "reopening the last session…" (taking no edits) until it arrives.

use super::document::Document;
use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::review::Review;
use std::path::{Path, PathBuf};

/// What the window's storage kept of the last session.
#[derive(Debug, Clone)]
pub struct Stored {
    /// The review as TOML (with its unsaved edits).
    pub text: String,
    /// Its file.
    pub path: PathBuf,
    /// The review had been saved to `path` (else `path` is only where it would go).
    pub has_file: bool,
    /// It had unsaved edits.
    pub unsaved: bool,
    /// The motor angles shown.
    pub motors: Option<[f64; 3]>,
}

/// The last session, read back.
#[derive(Debug)]
pub struct Session {
    pub review: Review,
    pub stored: Stored,
    /// With unsaved edits: the document the file holds (what counts as saved).
    pub saved: Option<Document>,
}

/// The start-up task: the session, or `None` when what was stored no longer reads.
pub type LoadTask = Task<(), (), Box<Option<Session>>>;

/// The task.
pub fn task() -> LoadTask {
    Task::new("load", "reopening the last session")
}

/// Reads the session back; `build` makes the document of a review read from its file
/// (`None`: a review never saved, or no longer readable).
pub fn session(
    stored: Stored,
    build: fn(Option<(&Review, &Path)>) -> Document,
) -> impl Run<(), (), Box<Option<Session>>> {
    move |_| {
        let base = stored.path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let Ok(review) = Review::parse(&stored.text, "the last session's review", &base) else {
            return Outcome::Done(Box::new(None));
        };
        let saved = stored.unsaved.then(|| {
            let on_disk = (stored.has_file)
                .then(|| Review::read(&stored.path).ok())
                .flatten();
            build(on_disk.as_ref().map(|r| (r, stored.path.as_path())))
        });
        Outcome::Done(Box::new(Some(Session {
            review,
            stored,
            saved,
        })))
    }
}
