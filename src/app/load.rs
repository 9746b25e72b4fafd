//! Start-up loading as a task: what the review of the last session holds on disk, as the
//! document that counts as saved, built off the UI thread (its design's analysis and the
//! certified optimum of a review without a tolerance set take a while). The window opens on
//! the session at once; until this arrives the review counts as unsaved.

use super::document::Document;
use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::review::Review;
use std::path::{Path, PathBuf};

/// The start-up task: the saved document of the session restored.
pub type LoadTask = Task<(), (), Box<Document>>;

/// The task.
pub fn task() -> LoadTask {
    Task::new("load", "loading the last session")
}

/// The document the file at `path` holds, as `build` makes it from the review read there
/// (`None`: the review was never saved, or is no longer readable).
pub fn saved(
    path: Option<PathBuf>,
    build: fn(Option<(&Review, &Path)>) -> Document,
) -> impl Run<(), (), Box<Document>> {
    move |_| {
        let read = path
            .as_deref()
            .and_then(|p| Some((Review::read(p).ok()?, p)));
        Outcome::Done(Box::new(build(read.as_ref().map(|(r, p)| (r, *p)))))
    }
}
