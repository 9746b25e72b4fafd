//! Comparing two designs: the ratio map against the two σ maps node by node (and against
//! design B evaluated on its own at A's nodes), a design against itself, the `[compare]`
//! table of a review file, and the app — the Compare panel's numbers against the command
//! line's `allocate` and `sensitivity` for B, open by the dialog and by a drop on the panel,
//! swap, close, undo and redo, saved in the review and reopened, a stale result dropped,
//! and a kittest snapshot of the panel.

use crate::common;

use egui::accesskit::Role;
use egui_kittest::{Harness, SnapshotOptions, kittest::Queryable};
use fullcircle::analysis::compare::Comparison;
use fullcircle::analysis::sensitivity::{KindGrid, PoseField};
use fullcircle::analysis::workspace::TaskGrid;
use fullcircle::app::compare;
use fullcircle::app::{FullCircleApp, Tab};
use fullcircle::design::Design;
use fullcircle::review::{Compare, DesignSource, Review};
use fullcircle::scene::ring::{RING_GRID, Reach};
use fullcircle::scene::{FieldKind, RingField};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::time::{Duration, Instant};

const SIGMA: [f64; 9] = [2.0, 4.0, 5.0, 5.0, 1.5, 6.0, 4.0, 6.0, 4.0];

fn variant_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/variant-b.toml")
}

fn variant() -> Design {
    Design::from_file(&variant_path()).unwrap()
}

/// A design that reaches less of the default's task section (shorter chains 1 and 2) and
/// has a task section of its own that differs.
fn short_reach() -> Design {
    let mut d = Design {
        name: "short reach".into(),
        ..Design::default()
    };
    d.chain12.active_length = 300.0;
    d.chain12.strut_length = 390.0;
    d.task.rho_max = 560.0;
    d
}

#[test]
fn the_ratio_map_is_the_ratio_of_the_two_sigma_maps_node_by_node() {
    let a = Design::default();
    for b in [variant(), short_reach()] {
        let ka = KindGrid::compute(&a, RING_GRID);
        let kb = KindGrid::compute_on(&b, ka.grid);
        for field in [PoseField::Alpha, PoseField::Phi, PoseField::Position] {
            let ratio = RingField::ratio(&ka, &kb, field, &SIGMA);
            let fa = ka.field(field, &SIGMA);
            let fb = kb.field(field, &SIGMA);
            assert_eq!(ratio.kind, FieldKind::Ratio(field));
            for i in 0..fa.len() {
                match (fa[i], fb[i]) {
                    (Some(x), Some(y)) => {
                        let r = ratio.values[i].unwrap() as f64;
                        assert!(
                            (r - y / x).abs() <= 1e-6 * (y / x),
                            "node {i}: {r} vs {}",
                            y / x
                        );
                        assert_eq!(ratio.reach[i], Reach::Both);
                    }
                    (x, y) => {
                        assert!(ratio.values[i].is_none());
                        let want = match (x.is_some(), y.is_some()) {
                            (true, false) => Reach::OnlyA,
                            (false, true) => Reach::OnlyB,
                            _ => Reach::Neither,
                        };
                        assert_eq!(ratio.reach[i], want, "node {i}");
                    }
                }
            }
        }
        // B on A's nodes is B's own maps at those (ρ, z), computed point by point here.
        for k in (0..ka.rows.len()).step_by(37) {
            let (rho, z) = ka.grid.point(k);
            let direct = TaskGrid::orientation_maps(&b, rho, z);
            assert_eq!(direct.is_some(), kb.rows[k].is_some(), "node {k}");
        }
    }
    // The shorter design misses some of A's nodes: they are marked.
    let ka = KindGrid::compute(&a, RING_GRID);
    let kb = KindGrid::compute_on(&short_reach(), ka.grid);
    let r = RingField::ratio(&ka, &kb, PoseField::Alpha, &SIGMA);
    assert!(r.reach.contains(&Reach::OnlyA));
}

#[test]
fn a_design_compared_with_itself_gives_one_everywhere() {
    let d = Design::default();
    let ka = KindGrid::compute(&d, RING_GRID);
    let kb = KindGrid::compute_on(&d, ka.grid);
    for field in [PoseField::Alpha, PoseField::Phi] {
        let r = RingField::ratio(&ka, &kb, field, &SIGMA);
        assert!(r.values.iter().flatten().all(|v| *v == 1.0));
        assert!(
            r.reach
                .iter()
                .all(|x| *x == Reach::Both || *x == Reach::Neither)
        );
        assert_eq!((r.min, r.max), (1.0, 1.0));
        // On the diverging scale, 1 is the middle.
        assert_eq!(r.scale(1.0), 0.5);
    }
}

#[test]
fn the_compare_table_of_a_review_round_trips_and_bad_ones_are_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("b.toml"), variant().to_toml_string()).unwrap();
    for compare in [
        // A read review holds its paths absolute (and writes them relative to its file).
        Compare::of(DesignSource::File {
            path: dir.path().join("b.toml").display().to_string(),
            design: variant(),
        }),
        Compare {
            design: DesignSource::Inline(short_reach()),
            ghost: false,
            ratio: true,
        },
    ] {
        let review = Review {
            compare: Some(compare),
            ..Review::default()
        };
        let path = dir.path().join("r.toml");
        review.write(&path).unwrap();
        assert_eq!(Review::read(&path).unwrap(), review);
        let resolved = review.resolve(&Default::default()).unwrap();
        assert_eq!(resolved.compare, review.compare);
    }
    let bad = |text: &str, says: &str| {
        let e = Review::parse(text, "r.toml", dir.path())
            .unwrap_err()
            .to_string();
        assert!(e.contains(says), "{text}: {e}");
        assert_eq!(e.lines().count(), 1);
    };
    bad("[compare]\nghost = true\n", "compare.design");
    bad("[compare]\ndesign = \"nope.toml\"\n", "compare.design");
    bad("[compare]\ndesign = 3\n", "compare.design");
    bad("[compare]\ndesign = \"b.toml\"\nshade = 1\n", "shade");
    bad(
        "[compare.design]\nname = \"x\"\n[compare.design.chain12]\nactive_length = -1.0\n",
        "compare.design",
    );
    bad(
        "[compare.design]\n[compare.design.task]\nrho_min = 2000.0\nrho_max = 2100.0\n",
        "compare.design",
    );
    // A review with only a [compare] table is a review.
    assert_eq!(
        fullcircle::review::classify("[compare]\ndesign = \"b.toml\"\n").unwrap(),
        fullcircle::review::FileKind::Review
    );
}

fn json(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn harness(app: FullCircleApp) -> Harness<'static, FullCircleApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1100.0, 900.0))
        .allow_missing_glyphs()
        .with_accessibility_check(false)
        .build_ui_state(|ui, app: &mut FullCircleApp| app.frame_ui(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    h
}

/// Runs the frame that takes the queued input, then steps until B's analysis has arrived.
fn wait_for_b(h: &mut Harness<'_, FullCircleApp>) {
    // B's file, read on the file job, first.
    h.state_mut().wait_files();
    h.step();
    let t0 = Instant::now();
    while h.state().state.comparing() {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "B's analysis never came"
        );
        std::thread::sleep(Duration::from_millis(5));
        h.state_mut().state.tick(0.0);
        h.step();
    }
    h.run();
}

#[test]
fn the_compare_panel_shows_what_the_command_line_prints_for_b() {
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = Tab::Compare;
    let mut h = harness(app);
    h.state_mut().compare_with(&variant_path());
    wait_for_b(&mut h);
    let b = variant_path();
    let b = b.to_str().unwrap();
    let alloc = json(&["allocate", "--design", b, "--method", "optimum", "--json"]);
    let sens = json(&["sensitivity", "--design", b, "--json"]);
    let s = &h.state().state;
    let cmp = s.comparison().unwrap();
    let opt = cmp.optimum.as_ref().unwrap();
    // The same numbers, to the last digit.
    assert_eq!(alloc["kinds"].as_array().unwrap().len(), 9);
    assert_eq!(sens["sources"].as_array().unwrap().len(), 48);
    assert_eq!(opt.evaluation.cost, alloc["cost"].as_f64().unwrap());
    for (k, kind) in alloc["kinds"].as_array().unwrap().iter().enumerate() {
        assert_eq!(opt.evaluation.sigma[k], kind["sigma"].as_f64().unwrap());
    }
    for (k, src) in sens["sources"].as_array().unwrap().iter().enumerate() {
        assert_eq!(cmp.indices.mu_alpha[k], src["mu_alpha"].as_f64().unwrap());
        assert_eq!(cmp.indices.mu_phi[k], src["mu_phi"].as_f64().unwrap());
        assert_eq!(cmp.indices.mu_r[k], src["mu_r"].as_f64().unwrap());
        assert_eq!(cmp.indices.inert[k], src["inert"].as_bool().unwrap());
    }
    // And the panel shows them: B's cost and σ of dld12 as printed, and the ratio B/A.
    let a_cost = s.analysis.optimum.as_ref().unwrap().evaluation.cost;
    let cost = format!("{:.4}", alloc["cost"].as_f64().unwrap());
    let dld12 = format!("{:.4}", alloc["kinds"][0]["sigma"].as_f64().unwrap());
    let ratio = format!("{:.3}", alloc["cost"].as_f64().unwrap() / a_cost);
    for text in [cost, dld12, ratio] {
        assert!(h.query_by_label(&text).is_some(), "the panel lacks {text}");
    }
    // The ring shows the ratio B/A of the map (σ(δα)), equal to the two maps' ratio.
    let s = &h.state().state;
    let fa = s.analysis.ring_kinds.field(PoseField::Alpha, &s.sigma());
    let fb = cmp.ring.field(PoseField::Alpha, &s.sigma());
    assert_eq!(s.derived.ring.kind, FieldKind::Ratio(PoseField::Alpha));
    for i in 0..fa.len() {
        if let (Some(x), Some(y)) = (fa[i], fb[i]) {
            assert_eq!(s.derived.ring.values[i], Some((y / x) as f32));
        }
    }
    // The Sensitivity panel pairs the bars and lists the largest differences.
    h.state_mut().tab = Tab::Sensitivity;
    h.run();
    assert!(h.query_by_label("largest differences B − A").is_some());
    assert!(h.query_by_label("B 'variant B'").is_some());
}

use common::Dropped;

#[test]
fn compare_opens_by_dialog_and_drop_swaps_closes_undoes_and_is_saved() {
    let dir = tempfile::tempdir().unwrap();
    let b_file = dir.path().join("b.toml");
    std::fs::write(&b_file, variant().to_toml_string()).unwrap();
    let mut app = FullCircleApp::new(Design::default(), None);
    app.state.review.path = dir.path().join("review.toml").display().to_string();
    let mut h = harness(app);
    // File ▸ Compare with… and the dialog.
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Compare with…").click();
    h.run();
    h.get_by_label_contains("b.toml").click();
    h.run();
    h.get_by_role_and_label(Role::Button, "Open").click();
    h.step();
    h.state_mut().wait_files();
    h.step();
    assert_eq!(h.state().tab, Tab::Compare);
    assert_eq!(
        h.state().state.compare().map(|c| c.design.design()),
        Some(variant())
    );
    assert_eq!(
        h.state().chrome.history.undo_label(),
        Some("comparison opened")
    );
    wait_for_b(&mut h);
    // Swap: B becomes the review's design, A the compared one.
    h.get_by_label("swap A and B").click();
    wait_for_b(&mut h);
    assert_eq!(*h.state().state.design(), variant());
    assert_eq!(
        h.state().state.compare().unwrap().design.design(),
        Design::default()
    );
    assert_eq!(
        h.state().chrome.history.undo_label(),
        Some("swap of A and B")
    );
    h.state_mut().undo();
    wait_for_b(&mut h);
    assert_eq!(*h.state().state.design(), Design::default());
    assert_eq!(
        h.state().state.compare().unwrap().design.design(),
        variant()
    );
    common::reopens_equal(h.state(), &dir.path().join("undone.toml"));
    // Close, undo, redo.
    h.get_by_label("close the comparison").click();
    h.run();
    assert!(h.state().state.compare().is_none());
    h.state_mut().undo();
    wait_for_b(&mut h);
    assert!(h.state().state.compare().is_some());
    h.state_mut().redo();
    h.run();
    assert!(h.state().state.compare().is_none());
    common::reopens_equal(h.state(), &dir.path().join("redone.toml"));
    // A design dropped on the Compare panel becomes B.
    let drop = |h: &mut Harness<'_, FullCircleApp>, p: &Path| {
        h.input_mut().hovered_files.push(egui::HoveredFile {
            path: Some(p.to_path_buf()),
            ..Default::default()
        });
        h.step();
        // The label is told by the file job, then shown.
        h.state_mut().wait_files();
        h.step();
        h.step();
        assert!(h.query_by_label_contains("drop to compare with").is_some());
        h.input_mut().hovered_files.clear();
        h.input_mut()
            .dropped_files
            .push(Arc::new(Dropped(p.to_path_buf())));
        h.step();
        wait_for_b(h);
    };
    drop(&mut h, &b_file);
    assert_eq!(
        h.state().state.compare().unwrap().design.design(),
        variant()
    );
    // A view toggle is undoable too.
    h.get_by_label("B as a ghost at A's pose").click();
    h.run();
    assert!(!h.state().state.compare().unwrap().ghost);
    assert_eq!(
        h.state().chrome.history.undo_label(),
        Some("comparison change")
    );
    // Saved in the review with B's file relative to it, and reopened.
    h.state_mut().chrome.has_file = true;
    h.state_mut().save();
    h.state_mut().wait_files();
    let path = dir.path().join("review.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("[compare]\ndesign = \"b.toml\"\nghost = false"),
        "{text}"
    );
    let review = Review::read(&path).unwrap();
    let mut again = harness(FullCircleApp::new(Design::default(), None));
    again.state_mut().state.apply_review(&review, &path);
    let spec = again.state().state.compare().cloned().unwrap();
    assert_eq!(spec.design.design(), variant());
    assert!(!spec.ghost && spec.ratio);
    assert_eq!(spec.design.file(), Some(b_file.to_str().unwrap()));
}

#[test]
fn a_review_as_design_b_is_saved_inline_and_reopens_after_a_swap() {
    let dir = tempfile::tempdir().unwrap();
    let other = dir.path().join("other-review.toml");
    Review {
        name: "other".into(),
        design: DesignSource::Inline(variant()),
        ..Review::default()
    }
    .write(&other)
    .unwrap();
    let mut app = FullCircleApp::new(Design::default(), None);
    app.state.review.path = dir.path().join("review.toml").display().to_string();
    let mut h = harness(app);
    h.state_mut().compare_with(&other);
    wait_for_b(&mut h);
    let spec = h.state().state.compare().cloned().unwrap();
    assert_eq!(spec.design.design(), variant());
    // The review file is no design file: B goes in inline.
    assert!(spec.design.file().is_none());
    for swap in [false, true] {
        if swap {
            h.state_mut().state.swap_compare();
            wait_for_b(&mut h);
        }
        h.state_mut().chrome.has_file = true;
        h.state_mut().save();
        h.state_mut().wait_files();
        let path = dir.path().join("review.toml");
        let reopened = Review::read(&path).unwrap();
        let (a, b) = if swap {
            (variant(), Design::default())
        } else {
            (Design::default(), variant())
        };
        assert_eq!(reopened.design.design(), a);
        assert_eq!(reopened.compare.unwrap().design.design(), b);
    }
}

#[test]
fn where_b_cannot_reach_the_pose_the_panel_and_caption_say_so_and_no_ghost_is_drawn() {
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = Tab::Compare;
    let mut h = harness(app);
    // A far pose of A that the short design cannot reach.
    h.state_mut()
        .state
        .config
        .set_pose(&Design::default(), [30.0, 645.0, 195.0]);
    h.state_mut()
        .state
        .set_compare(Some(compare::with(short_reach(), None)));
    wait_for_b(&mut h);
    let s = &h.state().state;
    assert!(matches!(s.compare_config(), Some(Err(_))));
    assert!(s.scene().ghost.is_empty());
    assert!(
        h.query_by_label_contains("B cannot reach this pose")
            .is_some()
    );
    let at = s.compare_config().unwrap();
    let line = fullcircle::render::overlay::compare_caption(&short_reach(), &at);
    assert!(line.contains("cannot reach this pose"), "{line}");
}

#[test]
fn a_refused_file_changes_nothing_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let set = dir.path().join("set.toml");
    std::fs::write(&set, fullcircle::analysis::allocation::ARTICLE_TABLE4_TOML).unwrap();
    let far = dir.path().join("far.toml");
    std::fs::write(&far, "[task]\nrho_min = 2000.0\nrho_max = 2100.0\n").unwrap();
    let mut h = harness(FullCircleApp::new(Design::default(), None));
    for (p, says) in [(set, "tolerance set"), (far, "no node of its task section")] {
        h.state_mut().compare_with(&p);
        common::files_done(&mut h);
        let s = &h.state().state;
        assert!(s.compare().is_none());
        let m = s.review.compare_message.clone().unwrap();
        assert!(m.contains(says), "{m}");
    }
    assert_eq!(h.state().chrome.history.undo_len(), 0);
}

#[test]
fn a_result_for_an_earlier_design_b_is_dropped() {
    let mut s = fullcircle::app::state::AppState::new(Design::default());
    s.set_compare(Some(compare::with(variant(), None)));
    let stale_rev = s.compare_key();
    s.set_compare(Some(compare::with(short_reach(), None)));
    // The earlier B's result arrives late: it is not shown.
    let grid = TaskGrid::new(s.design(), RING_GRID);
    s.tasks.compare.inject(
        stale_rev,
        std::sync::Arc::new(Comparison::new(&variant(), grid)),
    );
    let t0 = Instant::now();
    while s.comparing() {
        assert!(t0.elapsed() < Duration::from_secs(120));
        std::thread::sleep(Duration::from_millis(5));
        s.tick(0.0);
    }
    assert!(s.tasks.compare.dropped >= 1);
    let got = s.comparison().unwrap();
    let truth = Comparison::new(&short_reach(), grid);
    assert_eq!(got.indices, truth.indices);
    assert_eq!(got.problem, truth.problem);
}

#[test]
fn compare_panel_snapshot() {
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = Tab::Compare;
    let mut h = Harness::builder()
        .with_size(egui::vec2(460.0, 1000.0))
        .build_ui_state(|ui, app: &mut FullCircleApp| app.side(ui), app);
    fullcircle::app::style(&h.ctx);
    // A fixed path, so the snapshot does not depend on where the repository lies.
    h.state_mut().state.set_compare(Some(compare::with(
        variant(),
        Some("designs/variant-b.toml".into()),
    )));
    let t0 = Instant::now();
    while h.state().state.comparing() {
        assert!(t0.elapsed() < Duration::from_secs(120));
        std::thread::sleep(Duration::from_millis(5));
        h.state_mut().state.tick(0.0);
    }
    h.run();
    let options = SnapshotOptions::new().threshold(2.0).max_failed_pixels(400);
    let mut results = egui_kittest::SnapshotResults::new();
    results.add(h.try_snapshot_options("panel-compare", &options));
    // The Sensitivity panel with A's and B's bars in pairs.
    h.state_mut().tab = Tab::Sensitivity;
    h.run();
    results.add(h.try_snapshot_options("panel-sensitivity-compare", &options));
    results.extend_harness(&mut h);
    results.unwrap();
}
