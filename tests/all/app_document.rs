//! Nothing the user made is lost (docs/cli.md "The document in the app"): the review's file
//! changes only through Open, Save As and a drop, never a text box; Save of a review never
//! saved asks where, Save As asks before replacing a file and adds `.toml`; New, Open and
//! Close wait for the writes in flight; what the prompt's "save" holds back is carried out
//! for that save only; a failed save stays in the status bar on every tab; opening a review
//! starts from nothing of the previous one; the report of a review never saved says so; a
//! design edit's undo says nothing false, and typing a value is one edit.

use crate::common;

use egui::accesskit::Role;
use egui_kittest::{
    Harness,
    kittest::{NodeT, Queryable},
};
use fullcircle::app::commands::Command;
use fullcircle::app::io::Wrote;
use fullcircle::app::{FullCircleApp, Pending, Tab};
use fullcircle::design::Design;
use fullcircle::review::{NamedConfiguration, Place, Review};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The whole window (menus, side panel, status bar, prompts), as the user has it.
fn window(app: FullCircleApp) -> Harness<'static, FullCircleApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1100.0, 800.0))
        // egui_file's icons are emoji, which the default fonts lack.
        .allow_missing_glyphs()
        // egui_file's own text fields carry no accessible name.
        .with_accessibility_check(false)
        .build_ui_state(|ui, app: &mut FullCircleApp| app.frame_ui(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    h
}

/// A review file named `name` in `dir`.
fn review(dir: &Path, file: &str, name: &str) -> PathBuf {
    let p = dir.join(file);
    std::fs::write(&p, format!("[review]\nname = \"{name}\"\n")).unwrap();
    p
}

/// The app with the review at `path` opened.
fn opened(path: &Path) -> FullCircleApp {
    let mut a = FullCircleApp::new(Design::default(), None);
    a.open_path(path);
    a.wait_files();
    assert!(!a.unsaved());
    a
}

/// Frames until the file job has nothing left (the writes carried out and applied).
fn settle(h: &mut Harness<'_, FullCircleApp>) {
    common::files_done(h);
    h.run();
}

/// Asks the window to close, as the window manager's close button does.
fn close_window(h: &mut Harness<'_, FullCircleApp>) {
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
    h.step();
    // The window reports the request once.
    for v in h.input_mut().viewports.values_mut() {
        v.events.clear();
    }
    h.run();
}

/// A write that takes `ms` milliseconds on the file job (a slow disk, a large export).
fn slow_write(app: &mut FullCircleApp, path: &Path, ms: u64) {
    app.state
        .tasks
        .files
        .write_with(path, Wrote::Export, move || {
            std::thread::sleep(Duration::from_millis(ms));
            Ok(b"slow".to_vec())
        });
}

#[test]
fn no_text_box_redirects_the_save_of_the_review_open() {
    let dir = tempfile::tempdir().unwrap();
    let a = review(dir.path(), "A.toml", "A");
    let b = review(dir.path(), "B.toml", "B-review-precious");
    let b_before = std::fs::read(&b).unwrap();
    let mut h = window(opened(&a));
    h.state_mut().apply(Command::SetName("A-edited".into()));
    h.state_mut().tab = Tab::Export;
    h.run();
    // Whatever text box the Export panel has, B's path typed into it goes nowhere.
    let boxes: Vec<String> = h
        .query_all_by_role(Role::TextInput)
        .filter_map(|n| n.accesskit_node().label())
        .collect();
    for label in boxes.iter().filter(|l| l.as_str() != "review name") {
        h.get_by_role_and_label(Role::TextInput, label).focus();
        h.run();
        h.get_by_role_and_label(Role::TextInput, label)
            .set_text_value_accesskit(&b.display().to_string());
        h.run();
        h.key_press(egui::Key::Enter);
        h.run();
    }
    h.get_by_label("save review").click();
    h.run();
    settle(&mut h);
    assert_eq!(std::fs::read(&b).unwrap(), b_before, "B.toml was written");
    assert_eq!(Review::read(&a).unwrap().name, "A-edited");
    assert!(!h.state().unsaved());
    // The panel shows the review's file; it is no text box.
    assert!(h.query_by_label(&a.display().to_string()).is_some());
    assert!(
        h.query_by_role_and_label(Role::TextInput, "review file")
            .is_none()
    );
}

#[test]
fn save_of_a_new_review_asks_where_and_save_as_asks_before_replacing() {
    let dir = tempfile::tempdir().unwrap();
    let precious = review(dir.path(), "precious.toml", "precious");
    let kept = std::fs::read(&precious).unwrap();
    let mut h = window(opened(&precious));
    // File ▸ New, an edit, Save: nothing is written; the Save As dialog asks where.
    h.state_mut().request(Pending::New);
    h.run();
    assert!(!h.state().chrome.has_file);
    h.state_mut().apply(Command::SetName("new".into()));
    h.state_mut().apply(Command::SaveReview);
    h.run();
    assert!(!h.state().state.tasks.files.busy(), "a write was queued");
    assert!(matches!(
        h.state().chrome.dialog.open,
        Some((fullcircle::app::chrome::DialogPurpose::SaveAs, _))
    ));
    // In the dialog, the existing file chosen and saved: the app asks first.
    h.get_by_label_contains("precious.toml").click();
    h.run();
    h.get_by_role_and_label(Role::Button, "Save").click();
    h.run();
    settle(&mut h);
    assert_eq!(std::fs::read(&precious).unwrap(), kept, "replaced unasked");
    assert!(h.query_by_label("Replace the existing file?").is_some());
    // "cancel" keeps it; the document stays unsaved and without a file.
    h.get_by_label("cancel").click();
    h.run();
    settle(&mut h);
    assert_eq!(std::fs::read(&precious).unwrap(), kept);
    assert!(h.state().unsaved() && !h.state().chrome.has_file);
    // Asked again, "replace" writes it, and the review's file is the one written.
    h.state_mut().save_as(precious.clone());
    settle(&mut h);
    h.get_by_label("replace").click();
    h.run();
    settle(&mut h);
    assert_eq!(Review::read(&precious).unwrap().name, "new");
    assert!(!h.state().unsaved() && h.state().chrome.has_file);
    assert_eq!(h.state().state.review.path, precious.display().to_string());
    // A name without an extension gets `.toml`.
    h.state_mut().save_as(dir.path().join("minutes"));
    settle(&mut h);
    assert_eq!(
        Review::read(&dir.path().join("minutes.toml")).unwrap().name,
        "new"
    );
    assert!(!dir.path().join("minutes").exists());
}

#[test]
fn closing_waits_for_the_writes_in_flight() {
    let dir = tempfile::tempdir().unwrap();
    let r = review(dir.path(), "r.toml", "r");
    let mut a = opened(&r);
    a.apply(Command::SetName("edited".into()));
    let slow = dir.path().join("slow.csv");
    slow_write(&mut a, &slow, 1500);
    let mut h = window(a);
    close_window(&mut h);
    // Unsaved: the prompt asks; "discard" waits for the write before the window closes.
    h.get_by_label("discard").click();
    h.step();
    h.step();
    assert!(!slow.exists(), "the write was quicker than the test");
    assert!(
        !h.state().chrome.allow_close,
        "closed with a write in flight"
    );
    assert!(h.query_all_by_label_contains("saving …").next().is_some());
    common::step_until(
        &mut h,
        30,
        |a| a.chrome.allow_close,
        |a| format!("{:?}", a.chrome.saves.waiting),
    );
    assert_eq!(std::fs::read(&slow).unwrap(), b"slow");
    // And with nothing unsaved, a close during a write waits too.
    let mut a = opened(&r);
    slow_write(&mut a, &slow, 1500);
    let mut h = window(a);
    close_window(&mut h);
    assert!(!h.state().chrome.allow_close);
    assert_eq!(
        h.state().chrome.saves.waiting.as_ref().map(|w| &w.0),
        Some(&Pending::Close)
    );
    common::step_until(&mut h, 30, |a| a.chrome.allow_close, |_| String::new());
}

#[test]
fn the_prompts_save_carries_out_its_action_for_its_own_save_only() {
    let dir = tempfile::tempdir().unwrap();
    let r = review(dir.path(), "r.toml", "r");
    // Edited while the prompt's save is being written: the prompt asks again, and a later
    // Ctrl+S does not start a New.
    let mut h = window(opened(&r));
    h.state_mut().apply(Command::SetName("first".into()));
    h.state_mut().request(Pending::New);
    h.run();
    h.get_by_label("save").click();
    h.step();
    h.state_mut().apply(Command::SetName("second".into()));
    settle(&mut h);
    assert_eq!(h.state().state.doc.name, "second", "the edit was lost");
    assert_eq!(Review::read(&r).unwrap().name, "first");
    assert!(
        h.query_by_label("Save the changes to the review?")
            .is_some()
    );
    h.get_by_label("cancel").click();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run();
    settle(&mut h);
    assert_eq!(
        h.state().state.doc.name,
        "second",
        "a New came from nowhere"
    );
    assert!(h.state().chrome.has_file);
    assert_eq!(Review::read(&r).unwrap().name, "second");
    // Another dialog cancelled while the save is written leaves what waits for it.
    h.state_mut().apply(Command::SetName("third".into()));
    h.state_mut().request(Pending::New);
    h.run();
    // A slow write ahead of it keeps the save in flight while the dialog comes and goes.
    slow_write(h.state_mut(), &dir.path().join("slow.csv"), 1500);
    h.get_by_label("save").click();
    h.step();
    h.state_mut().apply(Command::Dialog(
        fullcircle::app::chrome::DialogPurpose::Compare,
    ));
    h.run();
    h.get_by_role_and_label(Role::Button, "Cancel").click();
    h.run();
    assert!(
        h.state().state.tasks.files.busy(),
        "the save was quicker than the test"
    );
    assert!(h.state().chrome.saves.after.is_some(), "the New was let go");
    settle(&mut h);
    assert_eq!(Review::read(&r).unwrap().name, "third");
    assert!(
        !h.state().chrome.has_file,
        "the New did not follow its save"
    );
    assert_eq!(h.state().state.doc.name, Review::default().name);
}

#[test]
fn a_failed_save_stays_in_the_status_bar_on_every_tab() {
    let dir = tempfile::tempdir().unwrap();
    let r = review(dir.path(), "r.toml", "r");
    let mut a = opened(&r);
    a.apply(Command::SetName("edited".into()));
    // The review's folder is gone: its save fails.
    let gone = dir.path().join("gone/r.toml");
    a.state.review.path = gone.display().to_string();
    let mut h = window(a);
    h.state_mut().tab = Tab::Configuration;
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run();
    settle(&mut h);
    assert!(h.state().unsaved());
    for tab in [Tab::Configuration, Tab::Design, Tab::Calibration] {
        h.state_mut().tab = tab;
        h.run();
        assert!(
            h.query_by_label_contains("failed: could not save the review")
                .is_some(),
            "{tab:?}"
        );
    }
    h.get_by_label("dismiss").click();
    h.run();
    assert!(
        h.query_by_label_contains("failed: could not save")
            .is_none()
    );
}

#[test]
fn opening_a_review_starts_from_nothing_of_the_previous_one() {
    let dir = tempfile::tempdir().unwrap();
    let first = review(dir.path(), "first.toml", "first");
    let second = review(dir.path(), "second.toml", "second");
    let mut a = opened(&first);
    // A calibrated machine loaded and commanded through, a message of the calibration.
    let body = [1e-3; fullcircle::calibration::N_PARAMS];
    a.state.calib.loaded = Some(("machine.toml".into(), body));
    a.apply(Command::SetCommandThrough(true));
    a.state.calib.message = Some("loaded machine.toml".into());
    a.apply(Command::SetClearance(3.0));
    // The same design: only what belongs to the review should change.
    a.open_path(&second);
    a.wait_files();
    let s = &a.state;
    assert_eq!(s.doc.name, "second");
    assert!(s.calib.loaded.is_none(), "the machine stayed loaded");
    assert!(!s.calib.command_through, "still commanding through");
    assert!(s.calib.message.is_none());
    assert_eq!(s.controls.clearance_mm, 0.0);
    assert!(!a.unsaved());
    assert_eq!(a.chrome.history.undo_len(), 0);
}

#[test]
fn the_report_of_a_review_never_saved_says_unsaved() {
    let dir = tempfile::tempdir().unwrap();
    // Another review lies where a new one would be saved by default.
    let other = review(dir.path(), "review.toml", "someone else's");
    let bytes = std::fs::read(&other).unwrap();
    let mut h = common::app_in(dir.path());
    assert!(!h.state().chrome.has_file);
    common::export_from_menu(&mut h, "Review report…");
    let t0 = std::time::Instant::now();
    while h.state().state.tasks.report.running() {
        assert!(t0.elapsed() < Duration::from_secs(300), "no report");
        std::thread::sleep(Duration::from_millis(20));
        h.state_mut().state.tick(0.0);
        h.step();
    }
    let html = std::fs::read_to_string(dir.path().join("review.html")).unwrap();
    use sha2::Digest;
    let hash: String = sha2::Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert!(!html.contains(&hash), "the report hashed another file");
    assert!(
        html.contains("unsaved (never saved"),
        "no 'unsaved' in the inputs"
    );
    assert!(
        !html.contains("--review '"),
        "it names a review file to regenerate from"
    );
}

/// A pose that `a` reaches and `b` does not (on the task section's middle height).
fn reached_by_only(a: &Design, b: &Design) -> [f64; 3] {
    let t = a.task;
    let z = 0.5 * (t.z_min + t.z_max);
    (0..=200)
        .map(|i| t.rho_min + (t.rho_max + 200.0 - t.rho_min) * i as f64 / 200.0)
        .map(|rho| [rho, 0.0, z])
        .find(|p| {
            let c = NamedConfiguration {
                name: "x".into(),
                place: Place::Pose(*p),
            };
            c.solve(a).is_ok() && c.solve(b).is_err()
        })
        .expect("a pose only the first design reaches")
}

#[test]
fn a_design_edit_undoes_without_a_false_message_and_typing_a_value_is_one_edit() {
    let d1 = Design::default();
    let mut d2 = d1.clone();
    d2.chain12.strut_length *= 0.9;
    let far = reached_by_only(&d1, &d2);
    let mut a = FullCircleApp::new(d1.clone(), None);
    a.state.doc.configurations.push(NamedConfiguration {
        name: "far".into(),
        place: Place::Pose(far),
    });
    a.chrome.history = fullcircle::app::history::History::new(a.state.document());
    let mut h = window(a);
    // The edit removes the bookmark and says so.
    h.state_mut()
        .apply(Command::ApplyDraft(Box::new(d2.clone())));
    h.run();
    assert!(h.state().state.doc.configurations.is_empty());
    let said = |h: &Harness<'_, FullCircleApp>| {
        (h.state().state.review.message.clone()).is_some_and(|m| m.contains("removed"))
    };
    assert!(said(&h));
    // Its undo brings the bookmark back and no longer says it was removed.
    h.state_mut().undo();
    h.run();
    assert_eq!(h.state().state.doc.configurations.len(), 1);
    assert_eq!(*h.state().state.design(), d1);
    assert!(!said(&h), "{:?}", h.state().state.review.message);
    h.state_mut().redo();
    h.run();
    assert!(h.state().state.doc.configurations.is_empty());
    h.state_mut().undo();
    h.run();
    assert!(!said(&h), "{:?}", h.state().state.review.message);
    let steps = h.state().chrome.history.undo_len();
    // Typing 12.5 into a field: nothing is applied per keystroke; one edit on Enter.
    h.state_mut().tab = Tab::Design;
    h.run();
    let field = "allocation.length_cost";
    h.get_by_label(field).click();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run();
    for c in ["1", "2", ".", "5"] {
        h.get_by_label(field).type_text(c);
        h.run();
        assert_eq!(*h.state().state.design(), d1, "applied while typing {c}");
    }
    h.key_press(egui::Key::Enter);
    h.run();
    assert_eq!(h.state().state.design().allocation.length_cost, 12.5);
    assert_eq!(h.state().chrome.history.undo_len(), steps + 1);
    assert_eq!(h.state().chrome.history.undo_label(), Some("design edit"));
}

#[test]
fn a_drag_while_a_bookmark_is_shown_is_one_step() {
    let mut a = FullCircleApp::new(Design::default(), None);
    a.apply(Command::AddConfiguration("home".into()));
    let mut h = window(a);
    let steps = h.state().chrome.history.undo_len();
    let slider = h.get_by_role_and_label(Role::Slider, "φ1 (°)").rect();
    let y = slider.center().y;
    h.drag_at(egui::pos2(slider.center().x, y));
    h.step();
    for dx in [10.0, 20.0, 35.0] {
        // The frame's bookkeeping runs between the drag's frames, as in the window.
        h.state_mut().state.tick(0.0);
        h.hover_at(egui::pos2(slider.center().x + dx, y));
        h.step();
    }
    h.drop_at(egui::pos2(slider.center().x + 35.0, y));
    h.run();
    h.state_mut().state.tick(0.0);
    h.run();
    assert_eq!(h.state().state.doc.current, None, "the bookmark was left");
    assert_eq!(
        h.state().chrome.history.undo_len(),
        steps + 1,
        "{:?}",
        h.state().chrome.history.undo_label()
    );
    h.state_mut().undo();
    assert_eq!(h.state().state.doc.current.as_deref(), Some("home"));
}

#[test]
fn an_edit_made_while_new_waits_for_a_write_is_asked_about() {
    let dir = tempfile::tempdir().unwrap();
    let r = review(dir.path(), "r.toml", "r");
    let mut a = opened(&r);
    a.apply(Command::SetName("edited".into()));
    slow_write(&mut a, &dir.path().join("slow.csv"), 1000);
    let mut h = window(a);
    h.state_mut().request(Pending::New);
    h.run();
    h.get_by_label("discard").click();
    h.step();
    h.step();
    assert!(h.state().chrome.saves.waiting.is_some());
    // An edit while it waits (the wait's note leaves the shortcuts alive).
    h.state_mut()
        .apply(Command::SetName("made while waiting".into()));
    settle(&mut h);
    assert_eq!(
        h.state().state.doc.name,
        "made while waiting",
        "lost unasked"
    );
    assert!(
        h.query_by_label("Save the changes to the review?")
            .is_some()
    );
}

#[test]
fn measurements_loaded_by_a_relative_path_are_saved_to_reopen() {
    // A path typed into the Calibration panel is relative to the working directory, not
    // to the review's folder: it is kept absolute, and written relative to the review.
    let here = tempfile::tempdir_in(".").unwrap();
    let name = here
        .path()
        .file_name()
        .unwrap()
        .to_string_lossy()
        .into_owned();
    let d = Design::default();
    let poses = fullcircle::calibration::default_poses(&d, 3, 2);
    let m = fullcircle::calibration::measure(&d, &poses, &[0.0; 60], 0.0, 0).unwrap();
    std::fs::write(
        here.path().join("m.csv"),
        fullcircle::calibration::io::write_csv(&m),
    )
    .unwrap();
    let mut a = FullCircleApp::new(d, None);
    a.apply(Command::LoadMeasurements(PathBuf::from(format!(
        "{name}/m.csv"
    ))));
    a.wait_files();
    let c = a.state.doc.calibration.as_ref().expect("measurements");
    assert!(c.measurements.is_absolute(), "{}", c.measurements.display());
    let elsewhere = tempfile::tempdir().unwrap();
    let target = elsewhere.path().join("r.toml");
    a.save_as(target.clone());
    a.wait_files();
    let back = Review::read(&target).unwrap();
    assert_eq!(back.calibration.unwrap().rows().len(), 6);
}

#[test]
fn two_drags_of_one_slider_are_two_steps() {
    let mut a = FullCircleApp::new(Design::default(), None);
    a.tab = Tab::Tolerances;
    let mut h = window(a);
    let slider = h.get_by_role_and_label(Role::Slider, "σ dld12 (µm)").rect();
    let y = slider.center().y;
    for (from, to) in [(0.0, 30.0), (30.0, 60.0)] {
        h.drag_at(egui::pos2(slider.center().x + from, y));
        h.step();
        h.hover_at(egui::pos2(slider.center().x + to, y));
        h.step();
        h.drop_at(egui::pos2(slider.center().x + to, y));
        h.run();
    }
    assert_eq!(h.state().chrome.history.undo_len(), 2);
}
