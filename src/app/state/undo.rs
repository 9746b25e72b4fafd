//! The state as the document undo snapshots and restores ([`Document`]).

use super::app_state::AppState;
use crate::app::document::Document;

impl AppState {
    /// The document on screen.
    pub fn document(&self) -> Document {
        Document {
            review: self.doc.clone(),
            shown: self.config.config,
        }
    }

    /// Puts a document on screen (undo, redo): what is derived from a part that changed
    /// follows it, and then the whole review is the document's (a field the steps below do
    /// not name is restored all the same).
    pub fn restore(&mut self, doc: &Document) {
        let r = &doc.review;
        if r.design.as_design() != self.design() {
            self.restore_design_source(r.design.clone());
        }
        if r.sigma != self.doc.sigma {
            match r.sigma {
                Some(sigma) => self.set_sigma(sigma),
                // The certified optimum still to come.
                None => self.doc.sigma = None,
            }
        }
        if r.map != self.doc.map
            && let Some(f) = r.map
        {
            self.set_field(f);
        }
        if doc.shown != self.config.config {
            self.config.show(self.doc.design.as_design(), doc.shown);
        }
        if r.compare != self.doc.compare {
            self.set_compare(r.compare.clone());
        }
        if r.cp != self.doc.cp {
            self.set_cp(r.cp);
        }
        if r.correlation != self.doc.correlation {
            self.set_correlation(r.correlation.clone());
        }
        self.doc = r.clone();
        self.derive();
    }
}
