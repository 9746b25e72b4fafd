//! What the state does with a file request carried out on the file job ([`crate::app::io`]):
//! a read goes where it was asked for, a write's outcome into the message of the panel
//! that asked.

use super::app_state::AppState;
use crate::app::io::{Done, Loaded, Read, Wrote};

impl AppState {
    /// Applies a finished file request of the state's own; gives back the ones that are the
    /// app's (opening, comparing, saving the review).
    pub fn apply_file(&mut self, done: Done) -> Option<Done> {
        match done {
            Done::Read { path, what, result } => {
                let shown = path.display().to_string();
                match (what.clone(), result) {
                    (
                        Read::Open
                        | Read::Review
                        | Read::Compare
                        | Read::Dropped { .. }
                        | Read::Describe { .. },
                        result,
                    ) => {
                        return Some(Done::Read { path, what, result });
                    }
                    (Read::Measurements { layout, .. }, r) => {
                        self.put_measurements(&path, layout.is_some(), r);
                    }
                    (Read::Preview(_), r) => {
                        self.put_measurements(&path, false, r);
                    }
                    (Read::Machine, r) => {
                        let r = r.and_then(|l| match l {
                            Loaded::Machine(b) => Ok(*b),
                            _ => Err(format!("'{shown}' holds no calibrated machine")),
                        });
                        self.put_machine(&path, r);
                    }
                    (Read::EditorDesign, Ok(Loaded::Design(d))) => {
                        self.controls.editor.draft = *d;
                        if self.apply_draft() {
                            self.controls.editor.message = Some(format!("loaded {shown}"));
                        }
                    }
                    (Read::EditorDesign, r) => {
                        self.controls.editor.message = r.err();
                    }
                    (Read::Struts, Ok(Loaded::Struts(file))) => {
                        self.review.message =
                            Some(format!("read {} struts from {shown}", file.struts.len()));
                        self.doc.assembly.get_or_insert_default().struts = Some(file);
                    }
                    (Read::Struts, r) => {
                        if let Err(e) = r {
                            self.failed(format!("struts: {e}"));
                        }
                    }
                    (Read::Tolerances, Ok(Loaded::Tolerances(sigma))) => {
                        self.set_sigma(sigma);
                        self.review.message = Some(format!("loaded {shown}"));
                    }
                    (Read::Tolerances, r) => self.review.message = r.err(),
                }
            }
            Done::Wrote { path, what, result } => {
                let shown = path.display().to_string();
                match what {
                    Wrote::Review { .. } => return Some(Done::Wrote { path, what, result }),
                    Wrote::EditorDesign => {
                        self.controls.editor.message = Some(match result {
                            Ok(()) => format!("saved {shown}"),
                            Err(e) => self.failed(format!("could not save '{shown}': {e}")),
                        });
                    }
                    Wrote::Tolerances => {
                        self.review.message = Some(match result {
                            Ok(()) => format!("saved {shown}"),
                            Err(e) => self.failed(format!("could not save {shown}: {e}")),
                        });
                    }
                    Wrote::Export => {
                        self.controls.export_message = Some(match result {
                            Ok(()) => format!("saved {shown}"),
                            Err(e) => self.failed(format!("could not save {shown}: {e}")),
                        });
                    }
                    Wrote::Machine => {
                        self.calib.message = Some(match result {
                            Ok(()) => format!("saved the calibrated machine to {shown}"),
                            Err(e) => self.failed(format!("could not save {shown}: {e}")),
                        });
                    }
                }
            }
        }
        None
    }

    /// Puts a failure in the status bar (until dismissed) and gives its message back (for
    /// the panel that asked).
    pub fn failed(&mut self, message: String) -> String {
        self.review.errors.push(message.clone());
        message
    }

    /// Applies what the file job finished since the last frame; gives back the app's.
    pub fn poll_files(&mut self) -> Vec<Done> {
        let done = self.tasks.files.poll();
        done.into_iter()
            .filter_map(|d| self.apply_file(d))
            .collect()
    }

    /// Waits for every file request (at most 30 s) and applies it; gives back the app's.
    /// For tests and scripts; the app polls instead.
    pub fn wait_files(&mut self) -> Vec<Done> {
        let done = self.tasks.files.wait(std::time::Duration::from_secs(30));
        done.into_iter()
            .filter_map(|d| self.apply_file(d))
            .collect()
    }
}
