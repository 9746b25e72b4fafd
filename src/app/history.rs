//! Undo and redo over what a review is made of: the design, the tolerance set, the map, the
//! configuration shown, the named configurations and the review's name.
//!
//! The app shows its state as a [`Document`] once per frame; when the user is not in the
//! middle of a gesture (no pointer button held, no text field being typed in) and the
//! document differs from the last one committed, the last one goes on the undo stack. A
//! slider drag is therefore one step however many frames it lasts. The same comparison
//! against the document last saved gives the unsaved-changes mark.

use super::state::AppState;
use crate::analysis::sensitivity::N_KINDS;
use crate::design::Design;
use crate::kinematics::Configuration;
use crate::review::NamedConfiguration;
use crate::scene::FieldKind;

/// Steps kept (the oldest are forgotten first).
pub const LIMIT: usize = 200;

/// The undoable content of the app.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    pub design: Design,
    pub sigma: [f64; N_KINDS],
    pub field: FieldKind,
    /// The configuration shown (restored exactly: no round trip through degrees).
    pub shown: Configuration,
    pub configurations: Vec<NamedConfiguration>,
    pub current: Option<String>,
    pub name: String,
    /// The compared design B and what is shown of it.
    pub compare: Option<super::compare::CompareSpec>,
    /// The design file A came from (a swap exchanges it with B's).
    pub design_file: Option<(String, Design)>,
    /// The tolerance set's Cp, per-kind distributions and mean shifts.
    pub cp: Option<f64>,
    pub distribution: [Option<crate::analysis::distributions::Distribution>; N_KINDS],
    pub shift: [f64; N_KINDS],
    /// The design search behind design B (`[optimisation]`) and the design it found.
    pub optimisation: Option<(crate::review::Optimisation, Design)>,
    /// The built machine's measurements (`[calibration]`).
    pub calibration: Option<crate::review::ReviewCalibration>,
}

impl Document {
    /// What kind of edit turns `self` into `next`, for the Edit menu.
    fn describe(&self, next: &Document) -> &'static str {
        if self.design != next.design && self.compare != next.compare {
            "swap of A and B"
        } else if self.design != next.design {
            "design edit"
        } else if self.compare.is_some() != next.compare.is_some() {
            if next.compare.is_some() {
                "comparison opened"
            } else {
                "comparison closed"
            }
        } else if self.compare != next.compare {
            "comparison change"
        } else if self.sigma != next.sigma {
            "tolerance change"
        } else if self.configurations != next.configurations {
            "named configurations"
        } else if self.shown != next.shown {
            "configuration move"
        } else if self.cp != next.cp {
            "Cp change"
        } else if self.distribution != next.distribution {
            "distribution change"
        } else if self.shift != next.shift {
            "mean shift change"
        } else if self.optimisation != next.optimisation {
            "design search"
        } else if self.field != next.field {
            "map change"
        } else if self.calibration != next.calibration {
            "measurements"
        } else if self.name != next.name {
            "review name"
        } else {
            "bookmark shown"
        }
    }
}

impl AppState {
    /// The document on screen.
    pub fn document(&self) -> Document {
        Document {
            design: self.design.clone(),
            sigma: self.sigma,
            field: self.field,
            shown: self.config.config,
            configurations: self.review.configurations.clone(),
            current: self.review.current.clone(),
            name: self.review.name.clone(),
            compare: self.compare.clone(),
            design_file: self.review.design_file.clone(),
            cp: self.review.cp,
            distribution: self.review.distribution,
            shift: self.review.shift,
            optimisation: self.review.optimisation.clone(),
            calibration: self.review.calibration.clone(),
        }
    }

    /// Puts a document on screen (undo, redo).
    pub fn restore(&mut self, doc: &Document) {
        if doc.design != self.design {
            self.set_design(doc.design.clone());
        }
        self.set_sigma(doc.sigma);
        if doc.field != self.field {
            self.set_field(doc.field);
        }
        if doc.shown != self.config.config {
            self.config.show(&self.design, doc.shown);
            self.refresh_collisions();
        }
        self.review.configurations = doc.configurations.clone();
        self.review.current = doc.current.clone();
        self.review.name = doc.name.clone();
        self.review.renaming = None;
        if doc.compare != self.compare {
            self.set_compare(doc.compare.clone());
        }
        self.review.design_file = doc.design_file.clone();
        self.review.distribution = doc.distribution;
        self.review.shift = doc.shift;
        self.review.optimisation = doc.optimisation.clone();
        self.review.calibration = doc.calibration.clone();
        if doc.cp != self.review.cp {
            self.set_cp(doc.cp);
        }
    }
}

/// The undo and redo stacks.
#[derive(Debug, Clone)]
pub struct History {
    undo: Vec<(&'static str, Document)>,
    redo: Vec<(&'static str, Document)>,
    committed: Document,
    saved: Document,
}

impl History {
    /// A history starting at `doc`, which counts as saved.
    pub fn new(doc: Document) -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
            committed: doc.clone(),
            saved: doc,
        }
    }

    /// Records `now` as a step when the user is not mid-gesture (`settled`) and it differs
    /// from the last step; returns whether it did.
    pub fn observe(&mut self, now: &Document, settled: bool) -> bool {
        if !settled || *now == self.committed {
            return false;
        }
        let label = self.committed.describe(now);
        let prev = std::mem::replace(&mut self.committed, now.clone());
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
}
