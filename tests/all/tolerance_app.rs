//! Tolerance analysis in the app, driven through egui_kittest: the contributor chart follows
//! a slider (and equals the `contributions` subcommand), Monte Carlo runs on its worker with
//! progress, cancels, shows its histograms and its yield on the ring, and drops a result for
//! a changed tolerance set; the error ellipsoid follows the sliders.

use crate::common;

use egui::accesskit::Role;
use egui_kittest::{Harness, kittest::Queryable};
use fullcircle::analysis::contributions::Contributions;
use fullcircle::analysis::montecarlo::{self, MonteCarloSettings};
use fullcircle::analysis::workspace::DEFAULT_GRID;
use fullcircle::app::task::Status;
use fullcircle::app::{FullCircleApp, Tab};
use fullcircle::design::Design;
use fullcircle::scene::FieldKind;
use std::process::Command;

fn harness() -> Harness<'static, FullCircleApp> {
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = Tab::Tolerances;
    let mut h = Harness::builder()
        .with_size(egui::vec2(520.0, 2600.0))
        .build_ui_state(|ui, app: &mut FullCircleApp| app.side(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    h
}

fn step_until(h: &mut Harness<'_, FullCircleApp>, what: impl Fn(&FullCircleApp) -> bool) {
    common::step_until(h, 300, what, |a| format!("{:?}", a.state.tasks.mc.status));
}

#[test]
fn the_contributor_chart_follows_a_slider_and_equals_the_command_line() {
    let mut h = harness();
    let before = h.state().state.derived.contributions.clone().unwrap();
    let line = |h: &Harness<'_, FullCircleApp>, c: &Contributions| {
        fullcircle::app::panels::shares_line(&h.state().state, &c.alpha)
    };
    let shown = line(&h, &before);
    assert!(
        h.query_by_label(&shown).is_some(),
        "the panel shows {shown}"
    );
    // The chart at the optimum equals `contributions --json` (same grid, σ, Cp).
    let out = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args(["contributions", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let shares = v["alpha"]["shares"].as_array().unwrap();
    assert_eq!(shares.len(), 9);
    for s in shares {
        let k = fullcircle::error_model::sources::KINDS
            .iter()
            .position(|n| *n == s["name"].as_str().unwrap())
            .unwrap();
        assert_eq!(before.alpha.at_worst[k], s["share"].as_f64().unwrap());
    }
    assert_eq!(
        before.worst_case_alpha,
        v["worst_case"]["alpha"].as_f64().unwrap()
    );
    // Drag dld12's slider up: its share at the worst node grows, and the panel says so.
    h.get_by_role_and_label(Role::Slider, "σ dld12 (µm)")
        .set_value_accesskit(1.5);
    h.run();
    let after = h.state().state.derived.contributions.clone().unwrap();
    assert!(after.alpha.at_worst[0] > before.alpha.at_worst[0] + 0.05);
    let shown_after = line(&h, &after);
    assert_ne!(shown, shown_after);
    assert!(h.query_by_label(&shown_after).is_some());
    assert!(h.query_by_label(&shown).is_none());
    // The live update is the subcommand's computation for the new σ.
    let s = &h.state().state;
    let direct = Contributions::compute(s.design(), DEFAULT_GRID, &s.sigma(), 1.0).unwrap();
    assert_eq!(after, direct);
    // The chart reads out every kind's share, largest first, inert kinds named as such.
    use egui_kittest::kittest::NodeT;
    let chart = h.get_by_label_contains("σ(δα) tilt shares: ");
    let text = chart.accesskit_node().label().unwrap_or_default();
    let mut order: Vec<usize> = (0..9).collect();
    order.sort_by(|a, b| after.alpha.at_worst[*b].total_cmp(&after.alpha.at_worst[*a]));
    let first = fullcircle::error_model::sources::KINDS[order[0]];
    assert!(
        text.contains(&format!(
            "shares: {first} {:.1} %",
            100.0 * after.alpha.at_worst[order[0]]
        )),
        "{text}"
    );
    assert!(text.contains("dg3 (inert) 0.0 %"), "{text}");
}

#[test]
fn monte_carlo_runs_on_the_worker_cancels_and_shows_its_histograms() {
    let mut h = harness();
    h.state_mut().state.controls.mc_samples = 200_000;
    h.run();
    h.get_by_label("run Monte Carlo").click();
    h.step();
    assert!(h.state().state.tasks.mc.running());
    // Progress arrives while the UI keeps drawing frames.
    step_until(
        &mut h,
        |a| matches!(a.state.tasks.mc.status, Status::Running((done, _)) if done > 0),
    );
    h.get_by_label("cancel Monte Carlo").click();
    h.step();
    assert!(matches!(
        h.state().state.tasks.mc.status,
        Status::Cancelled(_)
    ));
    assert!(h.state().state.montecarlo().is_none());
    // A short run completes; its histograms and yield appear.
    h.state_mut().state.controls.mc_samples = 400;
    h.step();
    h.get_by_label("run Monte Carlo").click();
    step_until(&mut h, |a| a.state.montecarlo().is_some());
    h.step();
    h.step();
    assert!(h.query_by_label_contains("|δα| at ρ =").is_some());
    assert!(h.query_by_label_contains("θ_z at ρ =").is_some());
    assert!(h.query_by_label_contains("PPM out").is_some());
    // The result is the library's run for the same inputs.
    let s = &h.state().state;
    let settings = MonteCarloSettings {
        samples: 400,
        ..Default::default()
    };
    let direct = montecarlo::run(
        s.design(),
        &s.sigma(),
        &settings,
        &|_| {},
        &std::sync::atomic::AtomicBool::new(false),
    )
    .unwrap();
    assert_eq!(s.montecarlo().unwrap(), &direct);
    let h_alpha = &direct.histogram_alpha;
    assert_eq!(
        h_alpha.counts.iter().sum::<u64>() + h_alpha.below + h_alpha.above,
        400
    );
    // The yield on the ring.
    h.get_by_label("show the yield on the ring").click();
    h.step();
    h.step();
    let s = &h.state().state;
    assert_eq!(s.field(), FieldKind::Yield);
    assert_eq!(s.derived.ring.kind, FieldKind::Yield);
    let worst = s
        .derived
        .ring
        .values
        .iter()
        .flatten()
        .fold(f32::INFINITY, |a, b| a.min(*b));
    assert!((worst as f64 - 100.0 * direct.yield_worst).abs() < 1e-4);
}

#[test]
fn a_monte_carlo_result_for_another_tolerance_set_is_dropped() {
    let mut s = fullcircle::app::state::AppState::new(Design::default());
    s.controls.mc_samples = 50;
    let old_key = s.mc_key();
    // σ moves on before the run's result arrives.
    let mut sigma = s.sigma();
    sigma[0] *= 1.5;
    s.set_sigma(sigma);
    let stale = montecarlo::run(
        s.design(),
        &old_key.sigma,
        &old_key.settings,
        &|_| {},
        &std::sync::atomic::AtomicBool::new(false),
    )
    .unwrap();
    s.tasks
        .mc
        .inject(old_key.clone(), std::sync::Arc::new(stale.clone()));
    s.tick(0.0);
    assert_eq!(s.tasks.mc.dropped, 1);
    assert!(s.montecarlo().is_none());
    // Kept under its own key: σ back (an undo) shows it again, with nothing run.
    s.set_sigma(old_key.sigma);
    s.tick(0.0);
    assert_eq!(s.montecarlo(), Some(&stale));
    s.set_sigma(sigma);
    s.tick(0.0);
    assert!(s.montecarlo().is_none());
    // A result for the current key is taken.
    let key = s.mc_key();
    let fresh = montecarlo::run(
        s.design(),
        &key.sigma,
        &key.settings,
        &|_| {},
        &std::sync::atomic::AtomicBool::new(false),
    )
    .unwrap();
    s.tasks.mc.inject(key, std::sync::Arc::new(fresh.clone()));
    s.tick(0.0);
    assert_eq!(s.montecarlo(), Some(&fresh));
}

#[test]
fn the_ellipsoid_follows_the_sliders_and_the_configuration() {
    let mut h = harness();
    h.state_mut().state.controls.glyphs.show = true;
    h.run();
    let e0 = h.state().state.error_at().unwrap();
    assert_eq!(
        h.state().state.scene().glyphs.len(),
        3,
        "ellipsoid, cone, worst node"
    );
    let shown = format!(
        "3σ position ellipsoid: {:.2} × {:.2} × {:.2} µm",
        e0.ellipsoid.axes_um[0], e0.ellipsoid.axes_um[1], e0.ellipsoid.axes_um[2]
    );
    assert!(h.query_by_label(&shown).is_some(), "{shown}");
    h.get_by_role_and_label(Role::Slider, "σ c12_r (µrad)")
        .set_value_accesskit(4.0);
    h.run();
    let e1 = h.state().state.error_at().unwrap();
    assert!(e1.tilt_sigma_urad > e0.tilt_sigma_urad);
    assert!(h.query_by_label(&shown).is_none());
    // Another configuration, another ellipsoid.
    let d = Design::default();
    h.state_mut()
        .state
        .config
        .set_pose(&d, [10.0, 620.0, 180.0]);
    let e2 = h.state().state.error_at().unwrap();
    assert_ne!(e1.ellipsoid.axes_um, e2.ellipsoid.axes_um);
}

#[test]
fn a_stale_monte_carlo_result_is_dropped_in_the_panel() {
    let mut h = harness();
    h.state_mut().state.controls.mc_samples = 40;
    let old = h.state().state.mc_key();
    let stale = montecarlo::run(
        h.state().state.design(),
        &old.sigma,
        &old.settings,
        &|_| {},
        &std::sync::atomic::AtomicBool::new(false),
    )
    .unwrap();
    // The tolerance set moves (a slider, through the UI) before the old run's result lands.
    h.get_by_role_and_label(Role::Slider, "σ dg12 (µm)")
        .set_value_accesskit(0.9);
    h.run();
    h.state()
        .state
        .tasks
        .mc
        .inject(old, std::sync::Arc::new(stale));
    h.state_mut().state.tick(0.0);
    h.run();
    assert_eq!(h.state().state.tasks.mc.dropped, 1);
    assert!(h.state().state.montecarlo().is_none());
    assert!(h.query_by_label_contains("PPM out").is_none());
}

#[test]
fn the_correlation_editor_is_an_undoable_review_edit_that_the_analyses_follow() {
    use fullcircle::analysis::correlation::Correlation;
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = Tab::Tolerances;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1100.0, 1800.0))
        .allow_missing_glyphs()
        .with_accessibility_check(false)
        .build_ui_state(|ui, app: &mut FullCircleApp| app.frame_ui(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    let before = h.state().state.analysis.optimum.clone().unwrap().evaluation;
    h.get_by_label("correlation of the orientation sources: independent")
        .click();
    h.run();
    // A pair of ρ 0 is a draft row, not a change of the matrix.
    h.get_by_label("add a pair").click();
    h.run();
    assert!(h.state().state.doc.correlation.pairs.is_empty());
    assert!(
        h.query_by_label("smallest eigenvalue of R: 1.0000")
            .is_some()
    );
    // Matched pairs (ρ 0.6 within kinds): recomputed off the UI thread, then the
    // optimum, the maps and the contributions are under it.
    let c = Correlation {
        within_kind: 0.6,
        pairs: Vec::new(),
    };
    h.state_mut().state.set_correlation(c.clone());
    assert!(h.state().state.recomputing());
    for _ in 0..600 {
        h.state_mut().state.tick(0.0);
        h.step();
        if !h.state().state.recomputing() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    h.run();
    assert!(!h.state().state.recomputing());
    let s = &h.state().state;
    assert_eq!(s.analysis.problem.correlation, c);
    let truth = fullcircle::analysis::allocation::optimum::solve(
        &fullcircle::analysis::allocation::Problem::compute_with(
            s.design(),
            fullcircle::analysis::workspace::DEFAULT_GRID,
            &c,
        ),
    )
    .unwrap();
    let after = s.analysis.optimum.clone().unwrap().evaluation;
    assert_eq!(after.sigma, truth.evaluation.sigma);
    assert!(
        after.cost < before.cost * 0.9,
        "{} vs {}",
        after.cost,
        before.cost
    );
    assert!(
        h.query_by_label_contains("correlation of the orientation sources: within kinds ρ = 0.6")
            .is_some()
    );
    // Saved in the review, and undone as one step.
    let text = h.state().state.to_review().to_toml_string().unwrap();
    assert!(text.contains("[correlation]\nwithin_kind = 0.6"), "{text}");
    h.state_mut().undo();
    h.run();
    assert!(h.state().state.doc.correlation.is_independent());
    for _ in 0..600 {
        h.state_mut().state.tick(0.0);
        h.step();
        if !h.state().state.recomputing() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert!(
        h.state()
            .state
            .analysis
            .problem
            .correlation
            .is_independent()
    );
    assert_eq!(
        h.state()
            .state
            .analysis
            .optimum
            .clone()
            .unwrap()
            .evaluation
            .sigma,
        before.sigma
    );
}
