//! The app as a document editor, driven through egui_kittest: the File menu and its dialog,
//! drag-and-drop of each kind of file, undo and redo of a slider drag as one step, the
//! unsaved mark and the prompt on New, malformed files changing nothing, and persistence
//! through eframe's storage.

use crate::common;

use egui::accesskit::Role;
use egui_kittest::{Harness, kittest::Queryable};
use fullcircle::app::FullCircleApp;
use fullcircle::design::Design;
use fullcircle::review::Review;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn harness(app: FullCircleApp) -> Harness<'static, FullCircleApp> {
    // The app opens with nothing to undo and nothing unsaved.
    let mut h = Harness::builder()
        .with_size(egui::vec2(1100.0, 800.0))
        // egui_file's icons are emoji, which the default fonts lack (tofu boxes).
        .allow_missing_glyphs()
        // egui_file's own text fields carry no accessible name.
        .with_accessibility_check(false)
        .build_ui_state(|ui, app: &mut FullCircleApp| app.frame_ui(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    assert_eq!(
        h.state().chrome.history.undo_len(),
        0,
        "{:?}",
        h.state().chrome.history.undo_label()
    );
    h
}

fn app() -> FullCircleApp {
    FullCircleApp::new(Design::default(), None)
}

/// Files for the tests: a review, a design, a tolerance set, and a malformed review.
fn files(dir: &Path) -> (PathBuf, PathBuf, PathBuf, PathBuf) {
    let mut d = Design {
        name: "wider platform".into(),
        ..Design::default()
    };
    d.platform.half_length = 64.0;
    let design = dir.join("wide.toml");
    std::fs::write(&design, d.to_toml_string()).unwrap();
    let review = dir.join("r.toml");
    std::fs::write(
        &review,
        "[review]\nname = \"bracket review\"\ndesign = \"wide.toml\"\ncurrent = \"corner\"\n\n[[configuration]]\nname = \"corner\"\nangles_deg = [95.0, 325.0, 65.0]\n",
    )
    .unwrap();
    let set = dir.join("set.toml");
    std::fs::write(&set, fullcircle::analysis::allocation::ARTICLE_TABLE4_TOML).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[review]\nname = \"x\"\n[[configuration]]\nname = \"far\"\npose_mm = [2000.0, 0.0, 1.0]\n",
    )
    .unwrap();
    (review, design, set, bad)
}

#[test]
fn a_review_opens_through_the_file_dialog() {
    let dir = tempfile::tempdir().unwrap();
    let (review, ..) = files(dir.path());
    let mut a = app();
    a.state.review.path = dir.path().join("current.toml").display().to_string();
    let mut h = harness(a);
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Open…").click();
    h.run();
    // The dialog lists the folder; pick the review and open it.
    h.get_by_label_contains("r.toml").click();
    h.run();
    h.get_by_role_and_label(Role::Button, "Open").click();
    h.run();
    common::files_done(&mut h);
    let s = &h.state().state;
    assert_eq!(s.doc.name, "bracket review");
    assert_eq!(s.design().platform.half_length, 64.0);
    assert_eq!(s.doc.current.as_deref(), Some("corner"));
    assert_eq!(s.review.path, review.display().to_string());
    assert!(!h.state().unsaved());
    assert!(h.state().window_title().contains("bracket review"));
}

use common::Dropped;

fn drop_file(h: &mut Harness<'_, FullCircleApp>, p: &Path) {
    // Hovering first: the label says what the drop will do.
    h.input_mut().hovered_files.push(egui::HoveredFile {
        path: Some(p.to_path_buf()),
        ..Default::default()
    });
    h.step();
    h.input_mut().hovered_files.clear();
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(p.to_path_buf())));
    h.run();
    common::files_done(h);
}

#[test]
fn each_kind_of_file_can_be_dropped() {
    let dir = tempfile::tempdir().unwrap();
    let (review, design, set, _) = files(dir.path());
    let mut h = harness(app());
    // The hover label names what the drop does (the window keeps reporting the hovered
    // file every frame; a new area shows from its second frame).
    // (The label is told by the file job: it shows once that has read the file.)
    for _ in 0..3 {
        h.input_mut().hovered_files.push(egui::HoveredFile {
            path: Some(set.clone()),
            ..Default::default()
        });
        h.step();
        h.state_mut().wait_files();
    }
    assert!(
        h.query_by_label("drop to use the tolerance set 'set.toml'")
            .is_some()
    );
    h.input_mut().hovered_files.clear();
    h.run();
    // A tolerance set goes into the document.
    drop_file(&mut h, &set);
    let t4 = fullcircle::analysis::allocation::read_tolerances(&set).unwrap();
    assert_eq!(h.state().state.sigma(), t4);
    // A design too.
    drop_file(&mut h, &design);
    assert_eq!(h.state().state.design().platform.half_length, 64.0);
    assert!(h.state().unsaved());
    // A review replaces the document, after the prompt (there are unsaved edits).
    drop_file(&mut h, &review);
    assert!(
        h.query_by_label("Save the changes to the review?")
            .is_some()
    );
    h.get_by_label("discard").click();
    h.run();
    assert_eq!(h.state().state.doc.name, "bracket review");
    assert!(!h.state().unsaved());
    // The review has no tolerance set: σ is its design's certified optimum again, not
    // the set dropped before.
    // (The design's analysis, and with it the optimum, comes from its task.)
    super::common::step_until(&mut h, 120, |a| !a.state.recomputing(), |_| String::new());
    let d = &h.state().state.design();
    let optimum = fullcircle::analysis::allocation::optimum::default_sigma(d).unwrap();
    assert_eq!(h.state().state.sigma(), optimum);
}

#[test]
fn save_as_elsewhere_keeps_the_design_file_reachable() {
    let dir = tempfile::tempdir().unwrap();
    let (review, ..) = files(dir.path());
    let mut a = app();
    a.open_path(&review);
    a.wait_files();
    let other = dir.path().join("minutes/2026");
    std::fs::create_dir_all(&other).unwrap();
    let target = other.join("copy.toml");
    a.state.review.path = target.display().to_string();
    a.save();
    a.wait_files();
    let back = Review::read(&target).unwrap();
    assert_eq!(back.design.design(), *a.state.design());
    assert_eq!(back.design.design().platform.half_length, 64.0);
    // And below the review's folder the path stays relative.
    let target = dir.path().join("again.toml");
    a.state.review.path = target.display().to_string();
    a.save();
    a.wait_files();
    let text = std::fs::read_to_string(&target).unwrap();
    assert!(text.contains("design = \"wide.toml\""), "{text}");
}

#[test]
fn a_slider_drag_is_one_undo_step() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("review.toml");
    let mut h = harness(app());
    h.state_mut().tab = fullcircle::app::Tab::Tolerances;
    h.run();
    let before = h.state().state.sigma();
    let slider = h.get_by_role_and_label(Role::Slider, "σ dld12 (µm)").rect();
    let y = slider.center().y;
    // Press, move over several frames, release: one gesture.
    h.drag_at(egui::pos2(slider.center().x, y));
    h.step();
    for dx in [10.0, 20.0, 35.0, 50.0] {
        h.hover_at(egui::pos2(slider.center().x + dx, y));
        h.step();
    }
    h.drop_at(egui::pos2(slider.center().x + 50.0, y));
    h.run();
    let after = h.state().state.sigma();
    assert_ne!(after, before, "the drag moved the slider");
    assert_eq!(
        h.state().chrome.history.undo_len(),
        1,
        "one step for the whole drag"
    );
    assert_eq!(
        h.state().chrome.history.undo_label(),
        Some("tolerance change")
    );
    // The Edit menu says what will be undone.
    h.get_by_label("Edit").click();
    h.run();
    assert!(h.query_by_label("Undo tolerance change").is_some());
    h.key_press(egui::Key::Escape);
    h.run();
    // Ctrl+Z undoes it, Ctrl+Shift+Z and Ctrl+Y redo it.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().state.sigma(), before);
    common::reopens_equal(h.state(), &saved);
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run();
    assert_eq!(h.state().state.sigma(), after);
    common::reopens_equal(h.state(), &saved);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Y);
    h.run();
    assert_eq!(h.state().state.sigma(), after);
    common::reopens_equal(h.state(), &saved);
    assert!(h.state().unsaved());
}

#[test]
fn new_with_unsaved_changes_asks_first() {
    let mut h = harness(app());
    assert!(h.query_by_label("* unsaved changes").is_none());
    let mut sigma = h.state().state.sigma();
    sigma[0] = 0.5;
    h.state_mut().state.set_sigma(sigma);
    h.run();
    assert!(h.query_by_label("* unsaved changes").is_some());
    assert!(h.state().window_title().starts_with("* "));
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("New").click();
    h.run();
    assert!(
        h.query_by_label("Save the changes to the review?")
            .is_some()
    );
    // Cancel keeps everything.
    h.get_by_label("cancel").click();
    h.run();
    assert_eq!(h.state().state.sigma(), sigma);
    assert!(h.state().unsaved());
    // Discard starts afresh.
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("New").click();
    h.run();
    h.get_by_label("discard").click();
    h.run();
    assert_ne!(h.state().state.sigma(), sigma);
    assert!(!h.state().unsaved());
    assert!(h.query_by_label("* unsaved changes").is_none());
}

#[test]
fn a_malformed_file_changes_nothing_and_names_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let (_, _, _, bad) = files(dir.path());
    let broken = dir.path().join("broken.toml");
    std::fs::write(&broken, "[sigma]\ndld12 = \"x\"\n").unwrap();
    let moved = dir.path().join("moved.toml");
    std::fs::write(&moved, "[review]\ndesign = \"gone/v1.toml\"\n").unwrap();
    let mut h = harness(app());
    let before = h.state().state.document();
    for (file, needles) in [
        (&bad, vec!["bad.toml", "configuration[1] 'far'"]),
        (&broken, vec!["broken.toml", "line 2"]),
        (&moved, vec!["moved.toml", "review.design", "gone/v1.toml"]),
    ] {
        h.state_mut().open_path(file);
        common::files_done(&mut h);
        assert_eq!(
            h.state().state.document(),
            before,
            "{file:?} changed the document"
        );
        let msg = h.state().state.review.message.clone().unwrap();
        for n in needles {
            assert!(msg.contains(n), "'{n}' not in: {msg}");
        }
    }
}

/// A storage in memory with eframe's interface.
#[derive(Default)]
struct Memory(HashMap<String, String>);
impl eframe::Storage for Memory {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_string(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

/// Frames until the last session, read back on the start-up task, is on screen.
fn reopened(a: &mut FullCircleApp) {
    let t0 = std::time::Instant::now();
    loop {
        assert!(
            t0.elapsed() < std::time::Duration::from_secs(120),
            "timed out"
        );
        a.state.tick(0.0);
        if a.take_loaded() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

#[test]
fn the_last_review_comes_back_with_its_unsaved_edits() {
    let dir = tempfile::tempdir().unwrap();
    let (review, ..) = files(dir.path());
    let mut a = app();
    a.open_path(&review);
    a.wait_files();
    assert!(!a.unsaved());
    // Unsaved edits: a tolerance and a new bookmark.
    let mut sigma = a.state.sigma();
    sigma[2] = 0.75;
    a.state.set_sigma(sigma);
    a.state.add_configuration("second look");
    a.tab = fullcircle::app::Tab::Tolerances;
    assert!(a.unsaved());
    let mut storage = Memory::default();
    eframe::App::save(&mut a, &mut storage);
    // A new session restores them, still marked unsaved, with the file and the tab.
    let mut b = app();
    b.restore_from(&storage);
    // Stored again (an autosave, a close) before it is back: the session is left as it
    // was, not overwritten with what the window shows meanwhile.
    let mut meanwhile = Memory::default();
    eframe::App::save(&mut b, &mut meanwhile);
    assert!(meanwhile.0.is_empty(), "{:?}", meanwhile.0.keys());
    reopened(&mut b);
    assert_eq!(b.state.document(), a.state.document());
    // The configuration shown came back as it was, not as an extra bookmark.
    assert!(!b.state.doc.configurations.iter().any(|c| c.name == "shown"));
    assert_eq!(b.state.review.path, review.display().to_string());
    assert!(b.unsaved());
    // Once more: undoing the restored edits goes back to the file as it is on disk.
    let restored = b.state.document();
    b.undo();
    assert!(
        !b.unsaved(),
        "one undo goes back to the file as it is on disk"
    );
    b.redo();
    assert_eq!(b.state.document(), restored);
    assert!(b.unsaved());
    assert_eq!(b.tab, fullcircle::app::Tab::Tolerances);
    assert_eq!(b.chrome.recent.first(), Some(&review.display().to_string()));
    // Saved, it comes back as saved.
    b.save();
    b.wait_files();
    let mut storage = Memory::default();
    eframe::App::save(&mut b, &mut storage);
    let mut c = app();
    c.restore_from(&storage);
    reopened(&mut c);
    assert!(!c.unsaved());
    assert_eq!(Review::read(&review).unwrap().configurations.len(), 2);
}

#[test]
fn a_design_edit_that_leaves_a_bookmark_unreachable_removes_it_by_the_one_rule() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("review.toml");
    let mut h = harness(app());
    let d = Design::default();
    // Two bookmarks: one in the middle of the task section, one at its outer top edge.
    {
        let s = &mut h.state_mut().state;
        assert!(s.config.set_pose(&d, [20.0, 450.0, 100.0]));
        assert!(s.add_configuration("near"));
        assert!(s.config.set_pose(&d, [20.0, d.task.rho_max, d.task.z_max]));
        assert!(s.add_configuration("far"));
    }
    h.run();
    common::reopens_equal(h.state(), &saved);
    // The bookmarks are motor angles: a shorter link 3 cannot close chain 3 at "far"'s
    // angles (the design still reaches its task section).
    let mut shorter = d.clone();
    shorter.chain3.active_length = 200.0;
    let rule =
        fullcircle::review::unreachable_bookmarks(&shorter, &h.state().state.doc.configurations);
    assert_eq!(
        rule.iter().map(|r| r.0).collect::<Vec<_>>(),
        [1],
        "{rule:?}"
    );
    h.state_mut().state.set_design(shorter.clone());
    h.run();
    let s = &h.state().state;
    let names: Vec<&str> = (s.doc.configurations.iter())
        .map(|c| c.name.as_str())
        .collect();
    // The rule's outcome: "far" is removed (with the current mark it had), "near" stays.
    assert_eq!(names, ["near"]);
    assert_eq!(
        s.review.message.as_deref(),
        Some("removed the bookmarks this design cannot reach: far")
    );
    let back = common::reopens_equal(h.state(), &saved);
    assert_eq!(back.design.design(), shorter);
    // Undo brings the design and the bookmark back; that document reopens too.
    h.state_mut().undo();
    h.run();
    let names: Vec<String> = (h.state().state.doc.configurations.iter())
        .map(|c| c.name.clone())
        .collect();
    assert_eq!(names, ["near", "far"]);
    common::reopens_equal(h.state(), &saved);
}

#[test]
fn the_file_dialog_shows_its_icons_and_lists_the_files_it_is_opening() {
    // A fixed folder, so the snapshot does not depend on where the test runs.
    let dir = Path::new("/tmp/fullcircle-file-dialog");
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir.join("designs")).unwrap();
    for f in [
        "review.toml",
        "variant-b.toml",
        "machine-7.csv",
        "notes.txt",
    ] {
        std::fs::write(dir.join(f), "").unwrap();
    }
    let mut a = app();
    a.state.review.path = dir.join("review.toml").display().to_string();
    // No allow_missing_glyphs: a glyph the fonts lack (a tofu box) fails the test.
    let mut h = Harness::builder()
        .with_size(egui::vec2(900.0, 700.0))
        // egui_file's own text fields carry no accessible name.
        .with_accessibility_check(false)
        .build_ui_state(|ui, app: &mut FullCircleApp| app.frame_ui(ui), a);
    fullcircle::app::style(&h.ctx);
    h.run();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Open…").click();
    h.run();
    // Opening a review lists the folders and the .toml files only.
    let listed =
        |h: &Harness<'_, FullCircleApp>, name: &str| h.query_by_label_contains(name).is_some();
    assert!(listed(&h, "designs"));
    assert!(listed(&h, "variant-b.toml") && listed(&h, "review.toml"));
    assert!(!listed(&h, "machine-7.csv") && !listed(&h, "notes.txt"));
    let options = egui_kittest::SnapshotOptions::new()
        .threshold(2.0)
        .max_failed_pixels(400);
    h.snapshot_options("dialog-open", &options);
    // The switch shows every file.
    h.get_by_label("show every file (not only .toml)").click();
    h.run();
    assert!(listed(&h, "machine-7.csv") && listed(&h, "notes.txt"));
    assert!(h.state().chrome.dialog.show_all_files);
    h.get_by_label("show every file (not only .toml)").click();
    h.run();
    assert!(!listed(&h, "notes.txt"));
    // The measurements dialog lists .csv files.
    h.state_mut().chrome.dialog.open = None;
    h.state_mut()
        .open_dialog(fullcircle::app::chrome::DialogPurpose::Measurements);
    h.run();
    assert!(listed(&h, "machine-7.csv"));
    assert!(!listed(&h, "variant-b.toml"));
}

#[test]
fn save_is_written_on_the_file_job_and_the_saved_mark_follows_the_write() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app();
    let mut sigma = a.state.sigma();
    sigma[1] = 0.5;
    a.state.set_sigma(sigma);
    assert!(a.unsaved());
    // A folder that does not exist: the write fails, the edits stay unsaved, the message
    // names the file.
    let nowhere = dir.path().join("no/such/folder/r.toml");
    a.state.review.path = nowhere.display().to_string();
    a.chrome.has_file = true;
    a.save();
    // Asked, not yet written: nothing is marked saved before the write is done.
    assert!(a.unsaved());
    a.wait_files();
    assert!(a.unsaved());
    let msg = a.state.review.message.clone().unwrap();
    assert!(msg.contains("no/such/folder/r.toml"), "{msg}");
    assert!(!nowhere.exists());
    // Written: saved, and an edit made after the request stays unsaved.
    let target = dir.path().join("r.toml");
    a.state.review.path = target.display().to_string();
    a.save();
    sigma[1] = 0.25;
    a.state.set_sigma(sigma);
    a.wait_files();
    assert!(target.exists());
    assert!(a.unsaved(), "the edit after the save is not in the file");
    let back = Review::read(&target).unwrap();
    assert_eq!(back.sigma.unwrap()[1], 0.5);
    a.save();
    a.wait_files();
    assert!(!a.unsaved());
}
