//! Design optimisation: the design gradient against central differences of the certified
//! optimal cost for every dimension on two designs; the search's designs pass
//! `check-design` and the interference sweep, the same seed gives the same result, cancel
//! stops within one iteration, and the default design's cost at least halves within ±15 %;
//! bad input is refused with one line and nothing written.

use fullcircle::analysis::allocation::{Problem, optimum};
use fullcircle::analysis::design_opt::{self, DIMENSIONS, OptimiseError, Settings};
use fullcircle::analysis::workspace::{DEFAULT_GRID, GridSize};
use fullcircle::design::Design;
use std::path::Path;
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};

fn variant() -> Design {
    Design::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/variant-b.toml"))
        .unwrap()
}

fn cost(d: &Design, grid: GridSize) -> f64 {
    optimum::solve(&Problem::compute(d, grid))
        .unwrap()
        .evaluation
        .cost
}

#[test]
fn the_design_gradient_matches_central_differences() {
    let grid = GridSize { nr: 36, nz: 21 };
    for design in [Design::default(), variant()] {
        let problem = Problem::compute(&design, grid);
        let opt = optimum::solve(&problem).unwrap();
        let g = design_opt::design_gradient(&design, &problem, &opt);
        let mut checked = 0;
        for (j, name) in DIMENSIONS.iter().enumerate() {
            let v = design_opt::get(&design, name).unwrap();
            let h = 0.02;
            let at = |dv: f64| {
                let mut d = design.clone();
                design_opt::set(&mut d, name, v + dv);
                cost(&d, grid)
            };
            let (lo, mid, hi) = (at(-h), at(0.0), at(h));
            let (left, right) = ((mid - lo) / h, (hi - mid) / h);
            let central = (hi - lo) / (2.0 * h);
            // Where the active set changes within ±h the one-sided slopes disagree: no
            // derivative to compare with.
            let stable = (left - right).abs() <= 0.02 * left.abs().max(right.abs()) + 1e-4;
            if !stable {
                continue;
            }
            checked += 1;
            let ok =
                (g[j] - central).abs() <= 0.02 * central.abs() || (g[j] - central).abs() <= 1e-3;
            assert!(
                ok,
                "{} {name}: gradient {} vs central difference {central}",
                design.name, g[j]
            );
        }
        assert!(
            checked >= 7,
            "{}: only {checked} dimensions compared",
            design.name
        );
    }
}

fn quick(seed: u64) -> Settings {
    Settings {
        seed,
        evaluations: 120,
        ..Settings::default()
    }
}

#[test]
fn a_search_is_deterministic_and_its_design_passes_the_checks() {
    let d = Design::default();
    let none = AtomicBool::new(false);
    let a = design_opt::optimise(&d, &quick(3), &|_, _| {}, &none).unwrap();
    let b = design_opt::optimise(&d, &quick(3), &|_, _| {}, &none).unwrap();
    assert_eq!(a, b, "the same seed, the same result");
    assert!(a.best_cost <= a.start_cost);
    // The returned design passes check-design and the interference sweep on 71×41.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("best.toml");
    std::fs::write(&file, a.best.to_toml_string()).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args(["check-design", "--json"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["reachable_share"], 1.0);
    assert_eq!(v["beta_limit_violations"], 0);
    assert!(fullcircle::scene::interference::sweep(&a.best, DEFAULT_GRID, 0.0).is_empty());
    // Its cost is the certified optimum of that design on 71×41.
    assert_eq!(a.best_cost, cost(&a.best, DEFAULT_GRID));
}

#[test]
fn cancel_stops_within_one_iteration() {
    let cancel = AtomicBool::new(false);
    let seen = std::sync::atomic::AtomicUsize::new(0);
    let r = design_opt::optimise(
        &Design::default(),
        &Settings {
            evaluations: 100_000,
            ..Settings::default()
        },
        &|it, _| {
            seen.store(it, Ordering::SeqCst);
            if it == 2 {
                cancel.store(true, Ordering::SeqCst);
            }
        },
        &cancel,
    );
    assert_eq!(r, Err(OptimiseError::Cancelled));
    assert_eq!(seen.load(Ordering::SeqCst), 2);
}

#[test]
fn the_default_design_costs_at_most_half_within_fifteen_percent() {
    let out = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args(["optimize-design", "--evaluations", "600", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ratio = v["ratio"].as_f64().unwrap();
    assert!(ratio <= 0.5, "best / start = {ratio}");
    // Every dimension within ±15 % of the start.
    let best = &v["best"]["design"];
    let start = Design::default();
    for name in DIMENSIONS {
        let (section, key) = name.split_once('.').unwrap();
        let b = best[section][key].as_f64().unwrap();
        let s = design_opt::get(&start, name).unwrap();
        assert!((b / s - 1.0).abs() <= 0.15 + 1e-12, "{name}: {s} → {b}");
    }
    assert!(!v["convergence"].as_array().unwrap().is_empty());
}

#[test]
fn bad_input_is_refused_with_one_line_and_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("best.toml");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[chain12]\nactive_length = -3.0\n").unwrap();
    let far = dir.path().join("far.toml");
    std::fs::write(&far, "[task]\nrho_min = 2000.0\nrho_max = 2100.0\n").unwrap();
    let o = out.display().to_string();
    for (args, says) in [
        (
            vec!["optimize-design", "--vary", "chain12.colour", "--out", &o],
            "--vary",
        ),
        (
            vec!["optimize-design", "--range", "0", "--out", &o],
            "--range",
        ),
        (
            vec!["optimize-design", "--range", "100", "--out", &o],
            "--range",
        ),
        (
            vec!["optimize-design", "--range", "-5", "--out", &o],
            "--range",
        ),
        (
            vec![
                "--design",
                bad.to_str().unwrap(),
                "optimize-design",
                "--out",
                &o,
            ],
            "active_length",
        ),
        (
            vec![
                "--design",
                far.to_str().unwrap(),
                "optimize-design",
                "--out",
                &o,
            ],
            "start design",
        ),
        (
            vec![
                "optimize-design",
                "--clearance",
                "500",
                "--evaluations",
                "20",
                "--out",
                &o,
            ],
            "start design",
        ),
    ] {
        let r = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success(), "{args:?}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(!out.exists());
    }
}

mod app {
    use egui_kittest::{Harness, kittest::Queryable};
    use fullcircle::app::task::Status;
    use fullcircle::app::{FullCircleApp, Tab};
    use fullcircle::design::Design;
    use fullcircle::review::Review;

    fn harness(dir: &std::path::Path) -> Harness<'static, FullCircleApp> {
        let mut app = FullCircleApp::new(Design::default(), None);
        app.tab = Tab::Design;
        app.state.review.path = dir.join("review.toml").display().to_string();
        let mut h = Harness::builder()
            .with_size(egui::vec2(1100.0, 1400.0))
            .allow_missing_glyphs()
            .with_accessibility_check(false)
            .build_ui_state(|ui, app: &mut FullCircleApp| app.frame_ui(ui), app);
        h.run();
        h
    }

    fn step_until(h: &mut Harness<'_, FullCircleApp>, what: impl Fn(&FullCircleApp) -> bool) {
        crate::common::step_until(h, 300, what, |a| format!("{:?}", a.state.tasks.opt.status));
    }

    #[test]
    fn the_search_runs_on_the_worker_opens_as_b_applies_undoably_and_is_saved() {
        let dir = tempfile::tempdir().unwrap();
        let mut h = harness(dir.path());
        // The gradient beside each dimension.
        assert!(h.query_all_by_label_contains("+1 mm: cost").count() >= 9);
        // Cancel a long search.
        h.state_mut().state.controls.opt_settings.evaluations = 100_000;
        h.get_by_label("optimise dimensions").click();
        step_until(
            &mut h,
            |a| matches!(a.state.tasks.opt.status, Status::Running((iteration, _)) if iteration > 0),
        );
        h.get_by_label("cancel the search").click();
        h.step();
        assert!(matches!(
            h.state().state.tasks.opt.status,
            Status::Cancelled(_)
        ));
        // A short one: its result opens as design B in Compare.
        h.state_mut().state.controls.opt_settings.evaluations = 60;
        h.step();
        h.get_by_label("optimise dimensions").click();
        step_until(&mut h, |a| a.state.tasks.opt.status == Status::Done);
        step_until(&mut h, |a| a.state.comparison().is_some());
        h.step();
        let outcome = h
            .state()
            .state
            .tasks
            .opt
            .latest()
            .unwrap()
            .1
            .outcome
            .clone();
        assert!(!h.state().state.tasks.opt.trace.is_empty());
        assert_eq!(
            h.state().state.compare().map(|c| c.design.design()),
            Some(outcome.best.clone())
        );
        // Saved in the review with its [optimisation] record, and read back.
        h.state_mut().chrome.has_file = true;
        h.state_mut().save();
        h.state_mut().wait_files();
        let path = dir.path().join("review.toml");
        let r = Review::read(&path).unwrap();
        let rec = r.optimisation.clone().unwrap();
        assert_eq!(rec.best_cost, outcome.best_cost);
        assert_eq!(r.compare.unwrap().design.design(), outcome.best);
        // Apply: the optimised design becomes the review's, undoably.
        h.get_by_label("apply the optimised design").click();
        h.step();
        assert_eq!(*h.state().state.design(), outcome.best);
        crate::common::reopens_equal(h.state(), &dir.path().join("applied.toml"));
        h.state_mut().undo();
        h.step();
        assert_eq!(*h.state().state.design(), Design::default());
        crate::common::reopens_equal(h.state(), &dir.path().join("undone.toml"));
    }
}
