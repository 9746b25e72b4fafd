//! The app's apply (the `impl` of [`FullCircleApp`] moved from commands.rs, where its types stay).

use crate::app::commands::*;
use crate::app::dialog::DialogPurpose;
use crate::app::full_circle_app::FullCircleApp;

impl FullCircleApp {
    /// Carries out a command: the one function that changes the document, and where undo
    /// records it (a step when the document changed; a command of the gesture the last
    /// step was made by joins that step).
    pub fn apply(&mut self, command: Command) {
        self.apply_in(command, None);
    }

    /// [`Self::apply`] as part of `gesture` (a drag: one step however many commands).
    pub fn apply_in(&mut self, command: Command, gesture: Gesture) {
        self.take_adopted();
        // A change made outside the commands (a job's arrival) is a step of its own first;
        // during a gesture it joins the gesture's step.
        self.chrome
            .history
            .observe_state(&self.state, gesture.is_none());
        let label = command.label();
        let before = self.state.document();
        match command {
            Command::OpenReview => self.open_dialog(DialogPurpose::Open),
            Command::SaveReview => self.save(),
            Command::CompareWith(path) => self.compare_with(&path),
            Command::Dialog(purpose) => self.open_dialog(purpose),
            Command::ExportPng(path) => {
                self.state.controls.export_message = Some(if self.viewport.is_some() {
                    // Saved at the end of the frame, after the viewport rendered.
                    self.state.controls.pending_png = Some(path.clone());
                    format!("saving {path} …")
                } else {
                    "no viewport to save".into()
                });
            }
            other => self.state.apply(other),
        }
        let after = self.state.document();
        if after != before {
            let label = label.unwrap_or_else(|| before.describe(&after));
            self.chrome.history.record(label, before, after, gesture);
        }
        self.take_adopted();
    }
}
