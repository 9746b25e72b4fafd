//! The app's opening (the `impl` of [`FullCircleApp`] moved from opening.rs, where its types stay).

use crate::app::document::Document;
use crate::app::full_circle_app::FullCircleApp;
use crate::app::history::History;
use crate::app::io::{Done, Loaded, Read, Wrote};
use crate::app::pending::Pending;
use crate::app::tab::Tab;
use crate::review::DesignSource;
use std::path::Path;

impl FullCircleApp {
    /// Opens a file by what it holds: a review replaces the document; a design or a
    /// tolerance set goes into it (an undoable edit). A file that is refused changes
    /// nothing and the message names the file, line and field.
    pub fn open_path(&mut self, path: &Path) {
        self.state.tasks.files.read(path, Read::Open);
    }

    /// Opens `path` as design B of a comparison (an undoable edit): a design file, or a
    /// review's design. A file that is refused changes nothing; the Compare panel says why.
    pub fn compare_with(&mut self, path: &Path) {
        self.state.tasks.files.read(path, Read::Compare);
    }

    /// Saves the review at `path` (on the file job; an existing file is replaced only with
    /// `replace`); the saved mark, and the review's file, follow once written. Gives the
    /// write's number (what waits for it is keyed by it), or `None` when the review cannot
    /// be saved (the status bar says why).
    pub(super) fn write_review(&mut self, path: &Path, replace: bool) -> Option<u64> {
        let review = self.state.to_review_at(path, true);
        // What is saved must reopen: the document's own check, the same one reading runs.
        let text = review
            .validate()
            .map_err(|e| format!("not saved: {e}"))
            .and_then(|()| review.to_toml_at(path).map_err(|e| e.to_string()));
        let text = match text {
            Ok(t) => t,
            Err(e) => {
                self.state.review.message = Some(self.state.failed(e));
                return None;
            }
        };
        let now = self.state.document();
        // The edits so far are one step; the saved mark waits for the write.
        self.chrome.history.observe(&now, true);
        self.chrome.saves.writes += 1;
        let id = self.chrome.saves.writes;
        let what = Wrote::Review {
            saved: Box::new((now.review, now.shown)),
            id,
            replace,
        };
        self.state.tasks.files.write(path, what, text.into_bytes());
        Some(id)
    }

    /// Applies what the file job finished since the last frame.
    pub fn poll_files(&mut self) {
        self.take_adopted();
        for done in self.state.tasks.files.poll() {
            self.take_file(done);
        }
    }

    /// Waits for every file request (at most 30 s) and applies it (tests, scripts).
    pub fn wait_files(&mut self) {
        for done in self
            .state
            .tasks
            .files
            .wait(std::time::Duration::from_secs(30))
        {
            self.take_file(done);
        }
        // What a request's outcome asked for (a save before an action) is carried out too,
        // and what waited for the writes.
        if self.state.tasks.files.busy() {
            self.wait_files();
        }
        self.resume_waiting();
    }

    fn take_file(&mut self, done: Done) {
        if let Done::Read {
            what: Read::Measurements { .. },
            ..
        } = &done
        {
            // Measurements, from a drop, the dialog or the panel, are the Calibration tab's.
            self.tab = Tab::Calibration;
        }
        if let Some(done) = self.state.apply_file(done) {
            self.take_app_file(done);
        }
    }

    /// The requests that are the app's: opening, comparing, drop labels, the review saved.
    fn take_app_file(&mut self, done: Done) {
        match done {
            Done::Read { path, what, result } => {
                let shown = path.display().to_string();
                match (what, result) {
                    (Read::Describe { .. }, Ok(Loaded::Label(l))) => {
                        if let Some(h) = &mut self.chrome.drops.hovered
                            && h.0 == path
                        {
                            h.2 = Some(l);
                        }
                    }
                    (Read::Describe { .. }, _) => {}
                    (Read::Compare, Ok(Loaded::CompareDesign(d, is_file))) => {
                        self.state.review.compare_message = Some(format!("comparing with {shown}"));
                        let file = is_file.then(|| crate::app::document::absolute(&path));
                        (self.state).set_compare(Some(crate::app::compare::with(*d, file)));
                        self.tab = Tab::Compare;
                    }
                    (Read::Compare, Ok(_)) => {}
                    (Read::Compare, Err(e)) => self.state.review.compare_message = Some(e),
                    (_, Ok(Loaded::Review(r))) => self.request(Pending::Open(r, path)),
                    (_, Ok(Loaded::Design(d))) => {
                        self.state.set_design_source(DesignSource::File {
                            path: crate::app::document::absolute(&path),
                            design: *d,
                        });
                        self.state.review.message = Some(format!("opened design {shown}"));
                    }
                    (_, Ok(Loaded::Tolerances(sigma))) => {
                        self.state.set_sigma(sigma);
                        self.state.review.message = Some(format!("opened tolerance set {shown}"));
                    }
                    (_, Ok(_)) => {}
                    (_, Err(e)) => self.state.review.message = Some(e),
                }
            }
            Done::Wrote {
                path,
                what: Wrote::Review { saved, id, .. },
                result,
            } => {
                let shown = path.display().to_string();
                // What waited for this write (the prompt's save before New, Open or Close).
                let then = match self.chrome.saves.after.take() {
                    Some((Some(w), action)) if w == id => Some(action),
                    other => {
                        self.chrome.saves.after = other;
                        None
                    }
                };
                match result {
                    Ok(()) => {
                        self.state.review.message = Some(format!("saved {shown}"));
                        // The review's file is where it was written.
                        self.state.review.path = shown.clone();
                        self.chrome.has_file = true;
                        let (review, shown_config) = *saved;
                        self.chrome.history.saved_as(Document {
                            review,
                            shown: shown_config,
                        });
                        self.remember(&shown);
                        match then {
                            // Edited while the save was written: the prompt asks again.
                            Some(action) if self.unsaved() => self.chrome.pending = Some(action),
                            Some(action) => self.perform(action),
                            None => {}
                        }
                    }
                    Err(e) if e == crate::app::io::EXISTS => {
                        // A Save As onto an existing file: asked first.
                        self.chrome.dialog.replace = Some((path, id));
                        if let Some(action) = then {
                            self.chrome.saves.after = Some((Some(id), action));
                        }
                    }
                    Err(e) => {
                        let message = format!("could not save the review '{shown}': {e}");
                        self.state.review.message = Some(self.state.failed(message));
                    }
                }
            }
            Done::Wrote { .. } => {}
        }
    }

    /// Puts a review read from `path` on screen: a new document, saved as it is, on a
    /// fresh state (nothing of the previous review stays: results, calibration runs, a
    /// loaded machine, "command through"). Nothing is computed here: the analysis is kept
    /// when the design is the same, else recomputed on its job.
    pub(super) fn show_review(&mut self, review: &crate::review::Review, path: &Path) {
        // A "replace?" or a save's follow-up of the review before is not this one's.
        self.chrome.dialog.replace = None;
        self.chrome.saves.after = None;
        let files = std::mem::take(&mut self.state.tasks.files);
        let errors = std::mem::take(&mut self.state.review.errors);
        self.state = self.state.renew(review.design.design());
        self.state.tasks.files = files;
        self.state.review.errors = errors;
        self.state.apply_review(review, path);
        self.chrome.history = History::new(self.state.document());
        self.chrome.has_file = true;
        self.remember(&path.display().to_string());
    }
}
