//! The app's state logic without any UI: configuration, tolerances, the GA worker and its
//! messages, design changes.

use fullcircle::analysis::sensitivity::PoseField;
use fullcircle::app::state::{AppState, ConfigStatus, DriveMode};
use fullcircle::app::task::Status;
use fullcircle::design::Design;
use fullcircle::kinematics;
use fullcircle::scene::FieldKind;
use std::time::{Duration, Instant};

fn wait_until(state: &mut AppState, what: impl Fn(&AppState) -> bool) {
    let t0 = Instant::now();
    while !what(state) {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "timed out; status {:?}",
            state.tasks.ga.status
        );
        std::thread::sleep(Duration::from_millis(5));
        state.tick(0.0);
    }
}

#[test]
fn motors_drive_fk_and_pose_drives_ik() {
    let d = Design::default();
    let mut s = AppState::new(d.clone());
    let before = s.config.config.pose;
    let mut m = s.config.motors_deg;
    m[2] += 5.0;
    assert!(s.config.set_motors(&d, m));
    assert_ne!(s.config.config.pose, before);
    // The new pose is the FK of the motor angles; IK of it gives them back.
    let back = kinematics::inverse(&d, s.config.config.pose)
        .unwrap()
        .motors()
        .0
        .map(f64::to_degrees);
    for i in 0..3 {
        assert!((back[i] - m[i]).abs() < 1e-7);
    }
    // The pose inputs follow.
    assert!((s.config.pose[1] - s.config.config.pose.rho).abs() < 1e-12);
    s.config.mode = DriveMode::Pose;
    assert!(s.config.set_pose(&d, [45.0, 500.0, 120.0]));
    assert!((s.config.config.pose.theta0.to_degrees() - 45.0).abs() < 1e-9);
    assert!((s.config.motors_deg[0] - s.config.config.motors().0[0].to_degrees()).abs() < 1e-12);
}

#[test]
fn unreachable_inputs_keep_the_last_valid_pose() {
    let d = Design::default();
    let mut s = AppState::new(d.clone());
    let valid = s.config.config;
    assert!(!s.config.set_pose(&d, [10.0, 2000.0, 0.0]));
    assert!(matches!(s.config.status, ConfigStatus::Unreachable(_)));
    assert_eq!(s.config.config, valid);
    assert!(!s.config.set_motors(&d, [90.0, 90.0, 60.0]));
    assert_eq!(s.config.config, valid);
    // Back to a valid input clears the status.
    assert!(s.config.set_pose(&d, [10.0, 475.0, 100.0]));
    assert_eq!(s.config.status, ConfigStatus::Ok);
    // Every point of the play path is reachable and finite.
    for k in 0..=100 {
        s.config.set_path(&d, k as f64 / 100.0);
        assert!(
            !matches!(s.config.status, ConfigStatus::Unreachable(_)),
            "t = {}",
            k as f64 / 100.0
        );
        assert!(s.config.config.pose.rho.is_finite());
    }
}

#[test]
fn beta_warning_is_reported() {
    let mut d = Design::default();
    d.limits.beta12_max_deg = 60.0;
    let s = AppState::new(d);
    assert!(
        matches!(
            s.config.status,
            ConfigStatus::BetaWarning([false, false, true])
        ),
        "{:?}",
        s.config.status
    );
}

#[test]
fn tolerances_update_the_map_and_the_readouts() {
    let mut s = AppState::new(Design::default());
    let (a0, p0) = s.max_sigmas();
    // At the certified optimum both bounds are met.
    assert!(a0 <= s.design().allocation.sigma_alpha_max_urad * (1.0 + 1e-6));
    assert!(p0 <= s.design().allocation.sigma_phi_max_urad * (1.0 + 1e-6));
    let ring0 = s.derived.ring.clone();
    let mut sigma = s.sigma();
    sigma[0] *= 2.0; // dld12
    s.set_sigma(sigma);
    s.settle();
    let (a1, _) = s.max_sigmas();
    assert!(a1 > a0);
    assert_ne!(s.derived.ring.values, ring0.values);
    assert!(s.derived.ring.max > ring0.max);
    s.set_field(FieldKind::Pose(PoseField::Phi));
    s.settle();
    assert_eq!(s.derived.ring.kind, FieldKind::Pose(PoseField::Phi));
    // NaN or out-of-range input is clamped, never stored.
    s.set_sigma([f64::NAN; 9]);
    assert!(
        s.sigma()
            .iter()
            .all(|v| v.is_finite() && *v <= s.design().allocation.sigma_upper)
    );
}

#[test]
fn ga_worker_completes_and_applies() {
    let mut s = AppState::new(Design::default());
    s.set_sigma([1.0; 9]);
    s.start_ga(3, || {});
    assert!(s.tasks.ga.running());
    wait_until(&mut s, |s| s.tasks.ga.status == Status::Done);
    assert_eq!(fullcircle::app::ga::convergence(&s.tasks.ga).len(), 400);
    let before = s.sigma();
    assert!(s.apply_ga_result());
    assert_ne!(s.sigma(), before);
    let e = s.analysis.problem.evaluate(s.sigma());
    assert!(e.feasible);
    let opt = s.analysis.optimum.as_ref().unwrap().evaluation.cost;
    assert!(e.cost <= 1.05 * opt);
}

#[test]
fn ga_worker_cancel_stops_the_run() {
    let mut s = AppState::new(Design::default());
    s.start_ga(1, || {});
    s.tasks.ga.cancel();
    // The thread answers the cancel within a generation: no result ever arrives.
    wait_until(&mut s, |s| {
        matches!(s.tasks.ga.status, Status::Cancelled(_))
    });
    std::thread::sleep(Duration::from_millis(300));
    s.tick(0.0);
    assert!(matches!(s.tasks.ga.status, Status::Cancelled(_)));
    assert!(s.tasks.ga.latest().is_none());
    assert!(!s.apply_ga_result());
}

#[test]
fn a_design_change_cancels_the_run_and_nothing_applies() {
    let mut s = AppState::new(Design::default());
    s.start_ga(5, || {});
    let mut d = Design::default();
    d.chain12.active_length = 330.0;
    s.controls.editor.draft = d;
    assert!(s.apply_draft());
    // The results' key is the new design's content.
    let rev = s.design_rev;
    assert_eq!(
        rev,
        fullcircle::app::state::content_key(s.design(), Some(&s.doc.correlation))
    );
    std::thread::sleep(Duration::from_millis(300));
    s.tick(0.0);
    // Whatever the run for the design before gave is kept for it, never for this one.
    assert!(s.tasks.ga.result_for(&rev).is_none());
    assert!(!s.tasks.ga.running());
    assert!(!s.apply_ga_result());
    // A run started for the new design (once its analysis is in) applies to it.
    wait_until(&mut s, |s| !s.recomputing());
    s.start_ga(5, || {});
    wait_until(&mut s, |s| s.tasks.ga.status == Status::Done);
    assert!(s.tasks.ga.result_for(&rev).is_some());
    assert!(s.apply_ga_result());
}

#[test]
fn invalid_design_edit_names_the_field_and_keeps_the_design() {
    let mut s = AppState::new(Design::default());
    let mut d = Design::default();
    d.platform.joint_spacing = 900.0;
    s.controls.editor.draft = d;
    assert!(!s.apply_draft());
    let (field, msg) = s.controls.editor.error.clone().unwrap();
    assert_eq!(field, "platform.joint_spacing");
    assert!(msg.contains("900"));
    assert_eq!(*s.design(), Design::default());
    assert_eq!(s.design_rev, AppState::new(Design::default()).design_rev);
}

#[test]
fn exports_are_csv() {
    let s = AppState::new(Design::default());
    let csv = s.indices_csv();
    assert_eq!(csv.lines().count(), 49);
    assert!(csv.starts_with("name,unit,mu_alpha,mu_phi,mu_r,inert"));
    let t = s.tolerances_csv();
    assert_eq!(t.lines().count(), 10);
    assert!(t.contains("dld12,µm,"));
}

#[test]
fn interference_follows_the_clearance() {
    let mut s = AppState::new(Design::default());
    // The default design is free of interference at its mid pose and over the section.
    assert!(
        s.derived.collisions.is_empty(),
        "{:?}",
        s.derived.collisions
    );
    // The sweep runs on its task; the UI thread only starts it.
    s.sweep_collisions();
    assert!(s.tasks.sweep.running());
    wait_until(&mut s, |s| s.sweep().is_some());
    assert_eq!(s.sweep(), Some(&[][..]));
    // 40 mm of clearance catches links 1 and 2 passing under link 3's pivot (50 mm up).
    s.set_clearance(40.0);
    s.settle();
    assert!(
        s.sweep().is_none(),
        "a sweep at another clearance is not shown"
    );
    let names: Vec<_> = s.derived.collisions.iter().map(|c| c.names()).collect();
    assert!(
        names.contains(&("active link 1".into(), "active link 3".into())),
        "{names:?}"
    );
    assert!(s.derived.collisions.iter().all(|c| c.distance_mm <= 40.0));
    s.sweep_collisions();
    wait_until(&mut s, |s| s.sweep().is_some());
    let hits = s.sweep().unwrap();
    assert_eq!(
        hits.len(),
        fullcircle::app::state::RING_GRID.nodes(),
        "every node"
    );
    s.set_clearance(f32::NAN);
    s.settle();
    assert_eq!(s.controls.clearance_mm, 0.0);
    assert!(s.derived.collisions.is_empty());
}

#[test]
fn design_edits_are_recomputed_off_the_ui_thread() {
    let mut s = AppState::new(Design::default());
    let cost = |s: &AppState| s.analysis.optimum.as_ref().unwrap().evaluation.cost;
    let before = cost(&s);
    // Three edits in a row, as a drag would make them: each returns at once.
    for l1 in [326.0, 327.0, 328.0] {
        let mut d = s.design().clone();
        d.chain12.active_length = l1;
        s.controls.editor.draft = d;
        assert!(s.apply_draft());
    }
    // The design is in use at once; its analysis is still the old one, marked so.
    assert_eq!(s.design().chain12.active_length, 328.0);
    let latest = fullcircle::app::state::content_key(s.design(), Some(&s.doc.correlation));
    assert_eq!(s.design_rev, latest);
    assert!(s.recomputing());
    assert_eq!(cost(&s), before);
    // No GA on the old analysis.
    s.start_ga(0, || {});
    assert!(!s.tasks.ga.running());
    wait_until(&mut s, |s| !s.recomputing());
    assert_eq!(s.derived.analysis_rev, latest);
    // What arrived is the latest design's analysis, computed here independently, and the
    // ring's field follows it.
    let truth = fullcircle::app::state::Analysis::new(s.design());
    assert_eq!(s.analysis.indices, truth.indices);
    assert_eq!(s.analysis.problem, truth.problem);
    assert_ne!(cost(&s), before);
    let ring =
        fullcircle::scene::RingField::compute(s.design(), &truth.ring_kinds, s.field(), &s.sigma());
    assert_eq!(s.derived.ring, ring);
}

#[test]
fn two_hundred_undo_steps_over_ten_thousand_measurements_stay_small() {
    use fullcircle::app::history::History;
    let d = Design::default();
    let poses = fullcircle::calibration::default_poses(&d, 100, 100);
    assert_eq!(poses.len(), 10_000);
    let m = fullcircle::calibration::measure(&d, &poses, &[0.5; 60], 0.0, 0).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("m.csv");
    std::fs::write(&csv, fullcircle::calibration::io::write_csv(&m)).unwrap();
    let mut s = AppState::new(d);
    s.load_measurements(&csv);
    s.wait_files();
    assert!(s.doc.calibration.is_some());
    let before = crate::common::heap::net_bytes();
    let mut history = History::new(s.document());
    for step in 0..200 {
        // An edit of the review (its name), one undo step each.
        s.doc.name = format!("review {step}");
        assert!(history.observe(&s.document(), true));
    }
    assert_eq!(history.undo_len(), 200);
    let held = crate::common::heap::net_bytes() - before;
    // Each step's document shares the 10,000 rows (480 kB) instead of copying them.
    assert!(held < 50 << 20, "{} MB", held >> 20);
    eprintln!("200 undo steps over 10,000 rows hold {} kB", held >> 10);
}

#[test]
fn file_new_computes_nothing_on_the_ui_thread_and_takes_the_optimum_when_it_arrives() {
    let mut other = Design::default();
    other.chain12.active_length = 335.0;
    let s = AppState::new(other);
    // New on another design: the old analysis stands in, marked out of date.
    let mut fresh = s.renew(Design::default());
    assert!(fresh.recomputing());
    assert_eq!(*fresh.design(), Design::default());
    wait_until(&mut fresh, |s| !s.recomputing());
    // Then everything is the default design's, as if computed directly.
    let direct = AppState::new(Design::default());
    assert_eq!(fresh.sigma(), direct.sigma());
    assert_eq!(fresh.analysis.problem, direct.analysis.problem);
    // New on the same design reuses its analysis: nothing to recompute.
    let again = fresh.renew(Design::default());
    assert!(!again.recomputing());
    assert_eq!(again.sigma(), direct.sigma());
}

#[test]
fn undo_and_redo_of_every_kind_of_edit_restore_the_saved_review_exactly() {
    use fullcircle::analysis::distributions::Distribution;
    use fullcircle::app::compare;
    use fullcircle::app::history::History;
    use std::path::Path;
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    let poses = fullcircle::calibration::default_poses(&d, 4, 3);
    let m = fullcircle::calibration::measure(&d, &poses, &[0.5; 60], 0.0, 0).unwrap();
    let csv = dir.path().join("m.csv");
    std::fs::write(&csv, fullcircle::calibration::io::write_csv(&m)).unwrap();
    let target = dir.path().join("review.toml");
    let saved = |s: &AppState| {
        s.to_review_at(Path::new(&target), true)
            .to_toml_at(Path::new(&target))
            .unwrap()
    };
    let mut variant = Design::default();
    variant.chain12.active_length = 330.0;
    type Edit = Box<dyn Fn(&mut AppState)>;
    let edits: Vec<(&str, Edit)> = vec![
        (
            "sigma",
            Box::new(|s| {
                let mut x = s.sigma();
                x[0] *= 0.9;
                s.set_sigma(x);
            }),
        ),
        (
            "map",
            Box::new(|s| s.set_field(FieldKind::parse("phi").unwrap())),
        ),
        (
            "configuration shown",
            Box::new(|s| {
                let d = s.design().clone();
                let mut m = s.config.motors_deg;
                m[0] += 3.0;
                assert!(s.config.set_motors(&d, m));
            }),
        ),
        (
            "bookmark added",
            Box::new(|s| assert!(s.add_configuration("b1"))),
        ),
        (
            "bookmark renamed",
            Box::new(|s| assert!(s.rename_configuration(0, "b2"))),
        ),
        ("review name", Box::new(|s| s.doc.name = "other".into())),
        ("Cp", Box::new(|s| s.set_cp(Some(1.33)))),
        (
            "distribution",
            Box::new(|s| s.doc.distribution[0] = Some(Distribution::Uniform)),
        ),
        ("mean shift", Box::new(|s| s.doc.shift[1] = 0.25)),
        (
            "measurements",
            Box::new(move |s| {
                s.load_measurements(&csv);
                s.wait_files();
                assert!(s.doc.calibration.is_some());
            }),
        ),
        (
            "register switch",
            Box::new(|s| {
                s.doc.calibration.as_mut().unwrap().settings.register = true;
            }),
        ),
        (
            "comparison",
            Box::new(move |s| {
                s.set_compare(Some(compare::with(variant.clone(), None)));
            }),
        ),
        (
            "comparison view",
            Box::new(|s| s.set_compare_view(false, true)),
        ),
        (
            "design",
            Box::new(|s| {
                let mut d = s.design().clone();
                d.platform.half_length = 62.0;
                s.set_design(d);
            }),
        ),
        ("bookmark deleted", Box::new(|s| s.delete_configuration(0))),
    ];
    let mut s = AppState::new(Design::default());
    let mut history = History::new(s.document());
    for (what, edit) in &edits {
        let before = saved(&s);
        edit(&mut s);
        s.tick(0.0);
        let after = saved(&s);
        assert_ne!(before, after, "{what}: nothing saved changed");
        assert!(
            history.observe(&s.document(), true),
            "{what} is no undo step"
        );
        let doc = history.undo(&s.document()).unwrap();
        s.restore(&doc);
        assert_eq!(saved(&s), before, "undo of {what}");
        let doc = history.redo(&s.document()).unwrap();
        s.restore(&doc);
        assert_eq!(saved(&s), after, "redo of {what}");
    }
}

#[test]
fn a_task_reports_progress_cancels_a_stale_run_keeps_results_by_key_and_says_it_panicked() {
    use fullcircle::app::jobs::Outcome;
    use fullcircle::app::task::{AnyTask, Status, Task};
    // A task as the app's own are: keyed by the design's content, stale runs cancelled.
    let mut t: Task<u64, usize, u64> = Task::new("probe", "the probe")
        .keeping(2)
        .cancelling_stale();
    let s = AppState::new(Design::default());
    let rev = s.design_rev;
    t.start(rev, 0, |ctx| {
        let mut n = 0;
        while !ctx.cancelled() {
            n += 1;
            ctx.progress(n);
            std::thread::sleep(Duration::from_millis(1));
        }
        Outcome::Cancelled
    });
    let t0 = Instant::now();
    while !matches!(t.status, Status::Running(n) if n >= 3) {
        assert!(t0.elapsed() < Duration::from_secs(60));
        t.follow(&rev);
        std::thread::sleep(Duration::from_millis(1));
    }
    assert!(t.trace.len() >= 3);
    // The key changes (a design edit): the run is cancelled when the task is followed.
    let other = rev ^ 1;
    t.follow(&other);
    assert!(
        matches!(t.status, Status::Cancelled(n) if n >= 3),
        "{:?}",
        t.status
    );
    assert!(!t.running());
    // A result for the key before is kept under it (counted as dropped), not shown now;
    // back to that key (an undo) it shows again.
    t.inject(rev, 7);
    t.follow(&other);
    assert_eq!(t.dropped, 1);
    assert_eq!(t.status, Status::Stale);
    assert_eq!(t.result_for(&other), None);
    assert_eq!(t.result_for(&rev), Some(&7));
    t.inject(other, 8);
    assert!(t.follow(&other));
    assert_eq!(t.result_for(&other), Some(&8));
    assert_eq!(t.result_for(&rev), Some(&7));
    // A run that panics ends as a failure worded for the status bar, and the task takes
    // the next run.
    t.start(other, 0, |_| panic!("boom"));
    let t0 = Instant::now();
    while t.running() {
        assert!(t0.elapsed() < Duration::from_secs(60));
        t.follow(&other);
        std::thread::sleep(Duration::from_millis(1));
    }
    assert_eq!(t.failure().as_deref(), Some("the probe: panicked: boom"));
    t.start(other, 0, |_| Outcome::Done(9));
    let t0 = Instant::now();
    while t.running() {
        assert!(t0.elapsed() < Duration::from_secs(60));
        t.follow(&other);
        std::thread::sleep(Duration::from_millis(1));
    }
    assert_eq!(t.result_for(&other), Some(&9));
    assert_eq!(t.failure(), None);
    // Two kept: a third key's result pushes the oldest out.
    t.inject(rev ^ 2, 10);
    t.follow(&(rev ^ 2));
    assert_eq!(t.result_for(&(rev ^ 2)), Some(&10));
    assert_eq!(t.result_for(&other), Some(&9));
    assert_eq!(t.result_for(&rev), None);
}

#[test]
fn measured_parts_and_the_correlation_survive_a_save_as_elsewhere() {
    let root = tempfile::tempdir().unwrap();
    let (a, b) = (root.path().join("a"), root.path().join("b"));
    std::fs::create_dir_all(a.join("parts")).unwrap();
    std::fs::create_dir_all(&b).unwrap();
    std::fs::write(a.join("parts/dld3.csv"), "deviation\n0.2\n-0.1\n0.05\n").unwrap();
    std::fs::write(
        a.join("r.toml"),
        "[review]\nname = \"batch\"\n\n[sigma]\ndld12 = 0.3\ndg12 = 0.6\nc12_r = 1.0\n\
         c12_t = 1.0\ndld3 = 0.25\ndg3 = 6.0\nc3_r = 0.9\nc3_t = 6.0\nc3_z = 1.4\n\n\
         [distribution]\ndld3 = { file = \"parts/dld3.csv\" }\n\n[correlation]\nwithin_kind = 0.5\n",
    )
    .unwrap();
    let review = fullcircle::review::Review::read(&a.join("r.toml")).unwrap();
    let mut s = AppState::new(Design::default());
    s.apply_review(&review, &a.join("r.toml"));
    assert_eq!(s.doc.correlation.within_kind, 0.5);
    // Saved in another folder: the parts file is named so that it reads from there (as the
    // measurements are: relative below the review's folder, else absolute).
    let target = b.join("r.toml");
    let text = s.to_review_at(&target, true).to_toml_at(&target).unwrap();
    assert!(!text.contains("file = \"parts/dld3.csv\""), "{text}");
    let inside = s
        .to_review_at(&a.join("r2.toml"), true)
        .to_toml_at(&a.join("r2.toml"))
        .unwrap();
    assert!(inside.contains("file = \"parts/dld3.csv\""), "{inside}");
    std::fs::write(&target, &text).unwrap();
    let back = fullcircle::review::Review::read(&target).unwrap();
    let p = back.parts[4].as_ref().expect("the parts read back");
    assert_eq!(*p.values, vec![0.2, -0.1, 0.05]);
    assert_eq!(back.correlation, review.correlation);
    // And Monte Carlo on screen draws them.
    assert_eq!(
        s.mc_key().settings.parts[4].as_ref().unwrap().values,
        p.values
    );
}
