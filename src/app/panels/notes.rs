//! The Notes panel (docs/cli.md "Review mark-up"): the review's notes, filtered by status;
//! each one's number (its pin's), status, id, text and author edited in place, resolved or
//! reopened, deleted, or gone to (its configuration and view) — every change an undoable
//! command. A note is added by right-clicking a part in the 3D view.

use super::super::commands::Command;
use super::super::state::AppState;
use super::panel::PanelContext;
use crate::notes::{Anchor, Note, NoteStatus};
use crate::render::overlay::{PIN_OPEN, PIN_RESOLVED};
use egui::RichText;

/// Which notes the list shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Filter {
    #[default]
    All,
    Open,
    Resolved,
}

/// What is being typed into a note: its id, its text and author when typing began, and
/// as typed (committed when the field lets go of the focus: one undo step an edit).
#[derive(Debug, Clone, PartialEq)]
struct Typing {
    id: String,
    base: (String, String),
    text: String,
    author: String,
}

/// The panel and what only it holds: the filter, what is being typed.
#[derive(Default)]
pub struct NotesPanel {
    filter: Filter,
    typing: Option<Typing>,
}

impl super::panel::Panel for NotesPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Notes
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut PanelContext) {
        notes(ui, s, self, cx);
    }
}

/// What a note is pinned to, in words.
pub fn anchor_text(n: &Note) -> String {
    match n.anchor {
        Anchor::Part { solid, at_mm } => format!(
            "on {} at ({:.1}, {:.1}, {:.1}) mm in its frame",
            solid.name(),
            at_mm[0],
            at_mm[1],
            at_mm[2]
        ),
        Anchor::Point { point_mm } => format!(
            "at the point ({:.1}, {:.1}, {:.1}) mm",
            point_mm[0], point_mm[1], point_mm[2]
        ),
        Anchor::Node { rho_mm, z_mm } => format!("at the node ρ {rho_mm:.1}, z {z_mm:.1} mm"),
    }
}

fn notes(ui: &mut egui::Ui, s: &AppState, panel: &mut NotesPanel, cx: &mut PanelContext) {
    let all = &s.doc.notes;
    let open = all.iter().filter(|n| n.status == NoteStatus::Open).count();
    ui.label(
        RichText::new(format!(
            "{} notes: {open} open, {} resolved",
            all.len(),
            all.len() - open
        ))
        .strong(),
    );
    ui.small(
        "right-click a part in the 3D view: \"add a note here\" (the pin moves with the part)",
    );
    // What is being typed is let go when its note is gone or was changed meanwhile (an
    // undo, a delete, another document opened): it belongs to what it was typed into.
    if let Some(t) = &panel.typing
        && !all
            .iter()
            .any(|n| n.id == t.id && (n.text.clone(), n.author.clone()) == t.base)
    {
        panel.typing = None;
    }
    let filter = panel.filter;
    ui.horizontal(|ui| {
        ui.label("show");
        ui.radio_value(&mut panel.filter, Filter::All, "all");
        ui.radio_value(&mut panel.filter, Filter::Open, "open");
        ui.radio_value(&mut panel.filter, Filter::Resolved, "resolved");
    });
    // A filter changed while typing: what was typed is kept first.
    if panel.filter != filter {
        commit(panel, cx);
    }
    ui.separator();
    for (i, n) in all.iter().enumerate() {
        let shown = match panel.filter {
            Filter::All => true,
            Filter::Open => n.status == NoteStatus::Open,
            Filter::Resolved => n.status == NoteStatus::Resolved,
        };
        if !shown {
            continue;
        }
        ui.push_id(("note", i), |ui| note(ui, s, panel, cx, i, n));
        ui.separator();
    }
}

fn note(
    ui: &mut egui::Ui,
    s: &AppState,
    panel: &mut NotesPanel,
    cx: &mut PanelContext,
    i: usize,
    n: &Note,
) {
    let colour = if n.status == NoteStatus::Open {
        PIN_OPEN
    } else {
        PIN_RESOLVED
    };
    ui.horizontal(|ui| {
        ui.label(RichText::new(format!("{}", i + 1)).strong().color(colour));
        ui.label(RichText::new(n.status.name()).color(colour));
        ui.label(RichText::new(&n.id).monospace());
        if !n.created.is_empty() {
            ui.small(&n.created);
        }
    });
    let (mut text, mut author) = match &panel.typing {
        Some(t) if t.id == n.id => (t.text.clone(), t.author.clone()),
        _ => (n.text.clone(), n.author.clone()),
    };
    let r_text = ui.add(
        egui::TextEdit::multiline(&mut text)
            .hint_text("what this note says")
            .desired_rows(2)
            .desired_width(f32::INFINITY),
    );
    let r_author = ui
        .horizontal(|ui| {
            let label = ui.label("author");
            ui.text_edit_singleline(&mut author).labelled_by(label.id)
        })
        .inner;
    if r_text.changed() || r_author.changed() {
        panel.typing = Some(Typing {
            id: n.id.clone(),
            base: (n.text.clone(), n.author.clone()),
            text,
            author,
        });
    }
    // Committed once the field lets go of the focus (one undo step an edit).
    if r_text.lost_focus() || r_author.lost_focus() {
        commit(panel, cx);
    }
    ui.small(anchor_text(n));
    ui.horizontal(|ui| {
        let about = match &n.configuration {
            Some(c) => format!("go to '{c}'"),
            None => "go to its view".to_string(),
        };
        if ui
            .add_enabled(
                n.configuration.is_some() || n.view.is_some(),
                egui::Button::new(about),
            )
            .clicked()
        {
            cx.push(Command::GotoNote(n.id.clone()));
        }
        let (verb, status) = match n.status {
            NoteStatus::Open => ("resolve", NoteStatus::Resolved),
            NoteStatus::Resolved => ("reopen", NoteStatus::Open),
        };
        if ui.button(verb).clicked() {
            cx.push(Command::SetNoteStatus(n.id.clone(), status));
        }
        if ui.button("delete").clicked() {
            cx.push(Command::DeleteNote(n.id.clone()));
        }
    });
    let _ = (s, i);
}

/// What is being typed, committed as the note's edit (when it changed it) and let go.
fn commit(panel: &mut NotesPanel, cx: &mut PanelContext) {
    if let Some(t) = panel.typing.take()
        && (t.text.clone(), t.author.clone()) != t.base
    {
        cx.push(Command::EditNote {
            id: t.id,
            text: t.text,
            author: t.author,
        });
    }
}
