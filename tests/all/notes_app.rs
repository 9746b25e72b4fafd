//! The app's notes (docs/app.md): a note added on a part where it was met (kept in the
//! part's frame), edited in the Notes panel, resolved, deleted and gone to — each an undo
//! step —, saved and reopened as it was; the panel's snapshot.

use crate::common;
use egui_kittest::{Harness, SnapshotOptions, kittest::Queryable};
use fullcircle::app::commands::Command;
use fullcircle::app::{FullCircleApp, Tab};
use fullcircle::clearance::Solid;
use fullcircle::design::Design;
use fullcircle::notes::{Anchor, NoteStatus};

fn side(height: f32) -> Harness<'static, FullCircleApp> {
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = Tab::Notes;
    let mut h = Harness::builder()
        .with_size(egui::vec2(560.0, height))
        .build_ui_state(|ui, app: &mut FullCircleApp| app.side(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    h
}

/// A point on strut 3.1 at the configuration shown: 100 mm from its joint along it.
fn on_strut(h: &Harness<'_, FullCircleApp>) -> [f64; 3] {
    let s = &h.state().state;
    let f = fullcircle::mesh::frames::frame(s.design(), &s.config.config, Solid::Strut(2, 0));
    let p = f.origin + 100.0 * f.z + 2.0 * f.x;
    [p.x, p.y, p.z]
}

#[test]
fn notes_are_added_edited_resolved_deleted_and_undone_each_as_one_step() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = side(900.0);
    let steps = |h: &Harness<'_, FullCircleApp>| h.state().chrome.history.undo_len();
    // A bookmark shown, so the note is about it.
    h.state_mut()
        .apply(Command::AddConfiguration("outer top".into()));
    h.run();
    let at = h
        .state()
        .state
        .point_in_part(Solid::Strut(2, 0), on_strut(&h));
    h.state_mut()
        .apply(Command::AddNote(Solid::Strut(2, 0), at));
    h.run();
    assert_eq!(steps(&h), 2);
    let n = h.state().state.doc.notes[0].clone();
    assert_eq!(n.id, "n1");
    assert_eq!(n.status, NoteStatus::Open);
    assert_eq!(n.configuration.as_deref(), Some("outer top"));
    match n.anchor {
        Anchor::Part { solid, at_mm } => {
            assert_eq!(solid, Solid::Strut(2, 0));
            assert!(
                (at_mm[2] - 100.0).abs() < 1e-9 && (at_mm[0] - 2.0).abs() < 1e-9,
                "{at_mm:?}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(fullcircle::notes::is_rfc3339(&n.created));
    // The pin moves with the strut: at another configuration the note's point is the
    // strut's point there.
    h.state_mut()
        .apply(Command::SetMotors([120.0, 300.0, 40.0]));
    h.run();
    let s = &h.state().state;
    let p = s.doc.notes[0].world_point(s.design(), &s.config.config);
    let q = on_strut(&h);
    assert!((p.x - q[0]).abs() < 1e-9 && (p.y - q[1]).abs() < 1e-9 && (p.z - q[2]).abs() < 1e-9);
    // Going to the note brings its bookmark back.
    h.get_by_label("go to 'outer top'").click();
    h.run();
    assert_eq!(h.state().state.doc.current.as_deref(), Some("outer top"));
    // Typed text commits when the field lets go: one step.
    let before = steps(&h);
    let field = h.get_by_role(egui::accesskit::Role::MultilineTextInput);
    field.click();
    h.run();
    h.get_by_role(egui::accesskit::Role::MultilineTextInput)
        .type_text("bracket 3 mm from strut 3.1 here");
    h.run();
    h.key_press(egui::Key::Tab);
    h.run();
    assert_eq!(
        h.state().state.doc.notes[0].text,
        "bracket 3 mm from strut 3.1 here"
    );
    assert_eq!(steps(&h), before + 1);
    // Resolved, then deleted: a step each, each undone.
    h.get_by_label("resolve").click();
    h.run();
    assert_eq!(h.state().state.doc.notes[0].status, NoteStatus::Resolved);
    // Filtered to the open ones: none shows.
    h.get_by_label("open").click();
    h.run();
    assert!(h.query_by_label("resolve").is_none() && h.query_by_label("reopen").is_none());
    h.get_by_label("all").click();
    h.run();
    // Saved and reopened: the same notes.
    let back = common::reopens_equal(h.state(), &dir.path().join("r.toml"));
    assert_eq!(back.notes, h.state().state.doc.notes);
    h.get_by_label("delete").click();
    h.run();
    assert!(h.state().state.doc.notes.is_empty());
    h.state_mut().undo();
    h.run();
    assert_eq!(h.state().state.doc.notes.len(), 1);
    h.state_mut().undo();
    h.run();
    assert_eq!(h.state().state.doc.notes[0].status, NoteStatus::Open);
    h.state_mut().undo();
    h.run();
    assert_eq!(h.state().state.doc.notes[0].text, "");
    // A renamed bookmark: the note follows; a deleted one: the note keeps its pin.
    h.state_mut()
        .apply(Command::RenameConfiguration(0, "far corner".into()));
    assert_eq!(
        h.state().state.doc.notes[0].configuration.as_deref(),
        Some("far corner")
    );
    h.state_mut().apply(Command::DeleteConfiguration(0));
    assert_eq!(h.state().state.doc.notes[0].configuration, None);
    assert!(h.state().state.to_review().validate().is_ok());
}

#[test]
fn notes_panel_snapshot() {
    let mut h = side(700.0);
    h.state_mut()
        .apply(Command::AddConfiguration("outer top".into()));
    let at = h
        .state()
        .state
        .point_in_part(Solid::Strut(2, 0), on_strut(&h));
    for (text, author) in [
        ("bracket 3 mm from strut 3.1 here", "M. Reviewer"),
        ("check the joint angle here", "J. Checker"),
    ] {
        h.state_mut()
            .apply(Command::AddNote(Solid::Strut(2, 0), at));
        let i = h.state().state.doc.notes.len() - 1;
        let id = h.state().state.doc.notes[i].id.clone();
        h.state_mut().apply(Command::EditNote {
            id,
            text: text.into(),
            author: author.into(),
        });
        // A fixed time, for the picture.
        h.state_mut().state.doc.notes[i].created = "2026-12-23T15:04:05Z".into();
    }
    h.state_mut()
        .apply(Command::SetNoteStatus("n2".into(), NoteStatus::Resolved));
    h.run();
    let options = SnapshotOptions::new().threshold(2.0).max_failed_pixels(400);
    h.snapshot_options("panel-notes", &options);
}

#[test]
fn what_is_typed_is_kept_when_resolving_filtering_or_deleting_another_note() {
    use egui::accesskit::Role;
    let mut h = side(1200.0);
    let at = h
        .state()
        .state
        .point_in_part(Solid::Strut(2, 0), on_strut(&h));
    for _ in 0..3 {
        h.state_mut()
            .apply(Command::AddNote(Solid::Strut(2, 0), at));
    }
    h.run();
    let text_of = |h: &Harness<'_, FullCircleApp>, id: &str| {
        let n = h
            .state()
            .state
            .doc
            .notes
            .iter()
            .find(|n| n.id == id)
            .cloned();
        n.map(|n| (n.text, n.status))
    };
    // Typed into n1, then its "resolve" clicked straight away: both kept.
    h.get_all_by_role(Role::MultilineTextInput)
        .next()
        .unwrap()
        .click();
    h.run();
    h.get_all_by_role(Role::MultilineTextInput)
        .next()
        .unwrap()
        .type_text("first");
    h.run();
    h.get_all_by_label("resolve").next().unwrap().click();
    h.run();
    assert_eq!(
        text_of(&h, "n1"),
        Some(("first".into(), NoteStatus::Resolved))
    );
    // Typed into n3, then n2 deleted (drawn before it): the text goes to n3.
    h.get_all_by_role(Role::MultilineTextInput)
        .nth(2)
        .unwrap()
        .click();
    h.run();
    h.get_all_by_role(Role::MultilineTextInput)
        .nth(2)
        .unwrap()
        .type_text("third");
    h.run();
    h.get_all_by_label("delete").nth(1).unwrap().click();
    h.run();
    assert!(text_of(&h, "n2").is_none());
    assert_eq!(text_of(&h, "n3"), Some(("third".into(), NoteStatus::Open)));
    // Typed into n3 again, then the filter hides it: what was typed is kept.
    h.get_all_by_role(Role::MultilineTextInput)
        .nth(1)
        .unwrap()
        .click();
    h.run();
    h.get_all_by_role(Role::MultilineTextInput)
        .nth(1)
        .unwrap()
        .type_text(" again");
    h.run();
    h.get_by_role_and_label(Role::RadioButton, "resolved")
        .click();
    h.run();
    assert_eq!(
        text_of(&h, "n3"),
        Some(("third again".into(), NoteStatus::Open))
    );
}
