//! The review's notes edited in the app (docs/cli.md "Review mark-up"): a note added where
//! a right-click met a part, edited, resolved, deleted and gone to — each an undoable edit
//! of the document ([`crate::app::commands::Command`]'s note commands).

use super::app_state::AppState;
use crate::clearance::Solid;
use crate::kinematics::Vec3;
use crate::notes::{Anchor, Note, NoteStatus};

impl AppState {
    /// The point `world_mm` (where a right-click met `solid` at the configuration shown) in
    /// the part's frame there, mm: what a note keeps so that its pin moves with the part.
    pub fn point_in_part(&self, solid: Solid, world_mm: [f64; 3]) -> [f64; 3] {
        let f = crate::mesh::frames::frame(self.design(), &self.config.config, solid);
        f.to_local(&Vec3::from(world_mm)).into()
    }

    /// Adds an empty note pinned by `anchor`, about the bookmark shown (if one is; not the
    /// `shown` bookmark Save makes, which moves with every save) and the view the user has.
    /// Its id is the first `nK` free; its author the last note's, else the user's login
    /// name. Gives its index.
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
        let configuration = self
            .shown_bookmark()
            .filter(|b| b != crate::app::document::SHOWN);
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

    /// Shows the note of `id`: its bookmark (if it names one) and its view (if it has one).
    pub fn goto_note(&mut self, id: &str) {
        let Some(n) = self.doc.notes.iter().find(|n| n.id == id).cloned() else {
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
