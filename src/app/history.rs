//! Undo and redo over the document: the review the app edits (everything it saves) and the
//! configuration shown.
//!
//! A step is recorded where the document is changed: [`crate::app::FullCircleApp::apply`]
//! carries out a command and, when the document differs afterwards, records the document
//! before it with the command's label ([`History::record`]). The commands of one drag carry
//! the dragged widget as their gesture and make one step however many frames it lasts; a
//! text field commits on Enter or when it loses focus, so typing is one step too. What
//! changes the document outside a command (a job's result arriving, the path playing) is
//! recorded as a step of its own when the user is not mid-gesture
//! ([`History::observe_state`]). The comparison against the document last saved gives the
//! unsaved-changes mark.

use super::document::Document;
use super::state::AppState;
use crate::analysis::sensitivity::N_KINDS;

/// Steps kept (the oldest are forgotten first).
pub const LIMIT: usize = 200;

/// The undo and redo stacks.
#[derive(Debug, Clone)]
pub struct History {
    undo: Vec<(&'static str, Document)>,
    redo: Vec<(&'static str, Document)>,
    committed: Document,
    saved: Document,
    /// The gesture (a dragged widget) the last step was made by, while it goes on.
    gesture: Option<egui::Id>,
    /// The last σ taken as the certified optimum, with the content key it is of.
    adopted: Option<(u64, [f64; N_KINDS])>,
}

impl History {
    /// A history starting at `doc`, which counts as saved.
    pub fn new(doc: Document) -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
            committed: doc.clone(),
            saved: doc,
            gesture: None,
            adopted: None,
        }
    }

    /// Records the change `before` → `after` a command made, labelled `label`: a new step,
    /// or, for a command of the gesture the last step was made by (a drag still going on,
    /// nothing else changed since), part of that step.
    pub fn record(
        &mut self,
        label: &'static str,
        before: Document,
        after: Document,
        gesture: Option<egui::Id>,
    ) {
        // A change made outside the commands during the gesture (the path playing, a job's
        // result) joins its step.
        let joins = gesture.is_some() && gesture == self.gesture;
        if !joins {
            if before != self.committed {
                // What changed outside the commands since the last step is a step of its own.
                self.observe(&before, true);
            }
            self.undo.push((label, before));
            if self.undo.len() > LIMIT {
                self.undo.remove(0);
            }
        }
        self.redo.clear();
        self.committed = after;
        self.gesture = gesture;
    }

    /// The gesture is over (the pointer was released): the next command is a new step.
    pub fn end_gesture(&mut self) {
        self.gesture = None;
    }

    /// Whether the state's document differs from the last step, without copying it.
    fn differs(&self, state: &AppState) -> bool {
        state.doc != self.committed.review || state.config.config != self.committed.shown
    }

    /// Records what changed outside the commands (a job's result, the path played) as a
    /// step, when the user is not mid-gesture (`settled`).
    pub fn observe_state(&mut self, state: &AppState, settled: bool) -> bool {
        settled && self.differs(state) && self.observe(&state.document(), true)
    }

    /// Whether the state's document differs from what was last saved or opened (without
    /// copying it).
    pub fn unsaved_state(&self, state: &AppState) -> bool {
        state.doc != self.saved.review || state.config.config != self.saved.shown
    }

    /// Records `now` as a step when the user is not mid-gesture (`settled`) and it differs
    /// from the last step; returns whether it did.
    pub fn observe(&mut self, now: &Document, settled: bool) -> bool {
        if !settled || *now == self.committed {
            return false;
        }
        let label = self.committed.describe(now);
        let prev = std::mem::replace(&mut self.committed, now.clone());
        self.gesture = None;
        self.undo.push((label, prev));
        if self.undo.len() > LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
        true
    }

    /// The document before the last step (and `now` kept for redo).
    pub fn undo(&mut self, now: &Document) -> Option<Document> {
        // An edit not yet recorded (mid-gesture, a field being typed) is a step of its own.
        self.observe(now, true);
        let (label, prev) = self.undo.pop()?;
        self.gesture = None;
        self.redo.push((label, now.clone()));
        self.committed = prev.clone();
        Some(prev)
    }

    /// The document the last undo left.
    pub fn redo(&mut self, now: &Document) -> Option<Document> {
        if *now != self.committed {
            // Something changed since the undo: that is a new step, and nothing to redo.
            self.observe(now, true);
            return None;
        }
        let (label, next) = self.redo.pop()?;
        self.gesture = None;
        self.undo.push((label, now.clone()));
        self.committed = next.clone();
        Some(next)
    }

    /// What undo would undo.
    pub fn undo_label(&self) -> Option<&'static str> {
        self.undo.last().map(|(l, _)| *l)
    }

    /// What redo would redo.
    pub fn redo_label(&self) -> Option<&'static str> {
        self.redo.last().map(|(l, _)| *l)
    }

    /// Steps that can be undone.
    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }

    /// Whether `now` differs from what was last saved or opened.
    pub fn unsaved(&self, now: &Document) -> bool {
        *now != self.saved
    }

    /// Marks `now` as saved.
    pub fn mark_saved(&mut self, now: &Document) {
        self.observe(now, true);
        self.saved = now.clone();
    }

    /// Marks `doc` as what the file holds (a write of it finished; edits made meanwhile
    /// stay unsaved).
    pub fn saved_as(&mut self, mut doc: Document) {
        // Written while σ was still left to the optimum that has since come.
        if let Some((key, sigma)) = self.adopted
            && doc.review.sigma.is_none()
            && key_of(&doc) == key
        {
            doc.review.sigma = Some(sigma);
        }
        self.saved = doc;
    }

    /// σ left to the certified optimum became `sigma` for the design and correlation of
    /// content key `key`: every snapshot of them that left it so takes it (it was no edit,
    /// so no step and no unsaved change); a snapshot of another design keeps it left, to be
    /// taken when it is back.
    pub fn adopt_sigma(&mut self, key: u64, sigma: [f64; N_KINDS]) {
        self.adopted = Some((key, sigma));
        let docs = (self.undo.iter_mut().chain(self.redo.iter_mut()))
            .map(|(_, d)| d)
            .chain([&mut self.committed, &mut self.saved]);
        for d in docs {
            if d.review.sigma.is_none() && key_of(d) == key {
                d.review.sigma = Some(sigma);
            }
        }
    }
}

/// The content key of a snapshot's design and correlation (what its σ's optimum is of).
pub fn key_of(doc: &Document) -> u64 {
    crate::app::state::content_key(doc.review.design.as_design(), Some(&doc.review.correlation))
}
