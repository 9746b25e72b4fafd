//! The review's notes edited in the app (docs/cli.md "Review mark-up"): a note added where
//! a right-click met a part, edited, resolved, deleted and gone to — each an undoable edit
//! of the document ([`crate::app::commands::Command`]'s note commands).

use super::app_state::AppState;
use crate::clearance::Solid;
use crate::kinematics::Vec3;
use crate::notes::{Anchor, Note, NoteStatus};

impl AppState {
    /// Adds a note pinned to `solid` at the world point `world_mm` (where the click met it),
    /// kept in the part's frame so it moves with the part; about the bookmark shown (if one
    /// is) and the view the user has. Its id is the first `nK` free; its author the last
    /// note's, else the user's login name. Gives its index.
    pub fn add_note(&mut self, solid: Solid, world_mm: [f64; 3]) -> usize {
        let f = crate::mesh::frames::frame(self.design(), &self.config.config, solid);
        let d = Vec3::from(world_mm) - f.origin;
        let at_mm = [d.dot(&f.x), d.dot(&f.y), d.dot(&f.z)];
        self.add_note_at(Anchor::Part { solid, at_mm })
    }

    /// Adds an empty note pinned by `anchor` (as [`Self::add_note`] does); gives its index.
    pub fn add_note_at(&mut self, anchor: Anchor) -> usize {
        let id = (1..)
            .map(|k| format!("n{k}"))
            .find(|id| !self.doc.notes.iter().any(|n| &n.id == id))
            .expect("a free id");
        let author = (self.doc.notes.last().map(|n| n.author.clone()))
            .filter(|a| !a.is_empty())
            .or_else(|| std::env::var("USER").ok())
            .or_else(|| std::env::var("USERNAME").ok())
            .unwrap_or_default();
        let configuration = self.shown_bookmark();
        self.doc.notes.push(Note {
            id,
            text: String::new(),
            author,
            status: NoteStatus::Open,
            created: crate::notes::now_rfc3339(),
            anchor,
            configuration,
            view: Some(self.review.view),
        });
        self.doc.notes.len() - 1
    }

    /// Note `i` becomes `note` (its id kept unique: an id in use by another is refused).
    pub fn edit_note(&mut self, i: usize, note: Note) -> bool {
        let taken = (self.doc.notes.iter().enumerate()).any(|(j, n)| j != i && n.id == note.id);
        if i >= self.doc.notes.len() || taken || note.id.trim().is_empty() {
            self.review.message = Some(format!("note '{}': give an id not in use", note.id));
            return false;
        }
        self.doc.notes[i] = note;
        true
    }

    pub fn delete_note(&mut self, i: usize) {
        if i < self.doc.notes.len() {
            self.doc.notes.remove(i);
        }
    }

    /// Shows note `i`: its bookmark (if it names one) and its view (if it has one).
    pub fn goto_note(&mut self, i: usize) {
        let Some(n) = self.doc.notes.get(i).cloned() else {
            return;
        };
        if let Some(b) = (n.configuration.as_deref())
            .and_then(|c| self.doc.configurations.iter().position(|b| b.name == c))
        {
            self.goto_configuration(b);
        }
        if let Some(v) = n.view {
            self.review.view_request = Some(v);
        }
    }
}
