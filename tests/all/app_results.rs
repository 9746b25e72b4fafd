//! Results that belong to their inputs (docs/cli.md "The document in the app"): what a job
//! computed applies only to the document state it was started from, comes back with it on
//! undo, and a job that panics ends as a failure with the queue going on.

use fullcircle::app::commands::Command;
use fullcircle::app::io::Wrote;
use fullcircle::app::{FullCircleApp, Pending};
use fullcircle::design::Design;
use std::time::{Duration, Instant};

/// Ticks the app until `what` holds (at most `limit_s` seconds), as frames would.
fn until(a: &mut FullCircleApp, limit_s: u64, what: impl Fn(&FullCircleApp) -> bool) {
    let t0 = Instant::now();
    while !what(a) {
        assert!(t0.elapsed() < Duration::from_secs(limit_s), "timed out");
        std::thread::sleep(Duration::from_millis(5));
        a.state.tick(0.0);
        a.poll_files();
    }
}

/// Ticks a state until the design's analysis is in (at most 120 s), as frames would.
fn analysed(s: &mut fullcircle::app::state::AppState) {
    let t0 = Instant::now();
    while s.recomputing() {
        assert!(t0.elapsed() < Duration::from_secs(120), "timed out");
        std::thread::sleep(Duration::from_millis(5));
        s.tick(0.0);
    }
}

fn variant() -> Design {
    let mut d = Design::default();
    d.chain12.active_length = 330.0;
    d
}

#[test]
fn after_new_a_tolerance_chosen_before_the_analysis_arrives_stays() {
    // On another design, File ▸ New recomputes the default design's analysis off the UI
    // thread, and σ was to become its optimum when it arrives. A slider moved meanwhile
    // wins (on 7656c81 the optimum replaced it).
    let mut a = FullCircleApp::new(variant(), None);
    a.request(Pending::New);
    assert!(a.state.recomputing());
    let chosen = [1.25; 9];
    a.apply(Command::SetSigma(chosen));
    until(&mut a, 120, |a| !a.state.recomputing());
    assert_eq!(a.state.sigma(), chosen);
    // Without an edit, New's σ is the new design's optimum.
    let mut b = FullCircleApp::new(variant(), None);
    b.request(Pending::New);
    until(&mut b, 120, |a| !a.state.recomputing());
    let optimum = b.state.analysis.optimum.as_ref().unwrap().evaluation.sigma;
    assert_eq!(b.state.sigma(), optimum);
}

#[test]
fn a_design_search_is_recorded_as_it_ran_and_never_replaces_a_b_opened_meanwhile() {
    let mut a = FullCircleApp::new(Design::default(), None);
    let mut settings = a.state.controls.opt_settings.clone();
    settings.evaluations = 40;
    settings.seed = 7;
    a.apply(Command::SetOptSettings(Box::new(settings.clone())));
    a.apply(Command::StartOptimise);
    // The seed field edited while it runs: the record says the seed it ran with.
    settings.seed = 99;
    a.apply(Command::SetOptSettings(Box::new(settings.clone())));
    until(&mut a, 300, |a| !a.state.tasks.opt.running());
    let record = a
        .state
        .doc
        .optimisation
        .clone()
        .expect("the search's record");
    assert_eq!(record.seed, 7);
    assert!(a.state.compare().is_some());
    // A design B opened while a search runs stays B.
    a.apply(Command::SetCompare(None));
    a.apply(Command::StartOptimise);
    let b = fullcircle::app::compare::with(variant(), None);
    a.apply(Command::SetCompare(Some(Box::new(b.clone()))));
    until(&mut a, 300, |a| !a.state.tasks.opt.running());
    assert_eq!(a.state.compare(), Some(&b), "the result replaced B");
    assert!(a.state.doc.optimisation.is_none());
    // The result waits in the Design panel.
    assert!(a.state.tasks.opt.latest().is_some());
}

#[test]
fn a_file_job_that_panics_fails_in_the_status_bar_and_the_queue_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = FullCircleApp::new(Design::default(), None);
    let bad = dir.path().join("bad.png");
    a.state
        .tasks
        .files
        .write_with(&bad, Wrote::Export, || panic!("an encoder bug"));
    // The review's save is queued behind it.
    a.state.review.path = dir.path().join("r.toml").display().to_string();
    a.chrome.has_file = true;
    a.apply(Command::SetName("after the panic".into()));
    a.save();
    until(&mut a, 30, |a| !a.state.tasks.files.busy());
    assert!(!bad.exists());
    assert!(
        a.state
            .review
            .errors
            .iter()
            .any(|e| e.contains("panicked: an encoder bug")),
        "{:?}",
        a.state.review.errors
    );
    let back = fullcircle::review::Review::read(&dir.path().join("r.toml")).unwrap();
    assert_eq!(back.name, "after the panic");
    assert!(!a.unsaved());
}

#[test]
fn undo_of_a_design_edit_brings_its_results_back() {
    let mut a = FullCircleApp::new(Design::default(), None);
    // Monte Carlo and a simulated calibration for the design.
    a.apply(Command::SetMonteCarlo {
        samples: 200,
        seed: 3,
    });
    a.apply(Command::StartMonteCarlo);
    let mut sim = a.state.calib.sim.clone();
    sim.poses = 12;
    sim.held_out = 0;
    a.apply(Command::SetSimulation(sim));
    until(&mut a, 120, |a| !a.state.tasks.mc.running());
    a.apply(Command::StartCalibration(true));
    until(&mut a, 120, |a| !a.state.tasks.calibrate.running());
    let mc = a.state.montecarlo().cloned().expect("a Monte Carlo result");
    assert!(a.state.current_run().is_some());
    assert!(a.state.compensation().is_some());
    // A design edit: they are the design before's, not shown as current.
    a.apply(Command::ApplyDraft(Box::new(variant())));
    assert!(a.state.montecarlo().is_none());
    assert!(a.state.current_run().is_none());
    assert!(a.state.compensation().is_none());
    // Undo: the design is back, and so are its results (on 7656c81 a counter went on and
    // both were gone).
    a.undo();
    assert_eq!(*a.state.design(), Design::default());
    assert_eq!(a.state.montecarlo(), Some(&mc));
    assert!(a.state.current_run().is_some());
    assert!(a.state.compensation().is_some());
    assert!(
        !a.state.recomputing(),
        "the analysis shown is the design's own"
    );
}

#[test]
fn a_calibration_run_of_changed_measurements_is_not_saved_or_commanded_through() {
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    let poses = fullcircle::calibration::default_poses(&d, 4, 3);
    let body = fullcircle::calibration::random_body(5, 10.0);
    let m = fullcircle::calibration::measure(&d, &poses, &body, 0.0, 0).unwrap();
    let csv = dir.path().join("m.csv");
    std::fs::write(&csv, fullcircle::calibration::io::write_csv(&m)).unwrap();
    let mut a = FullCircleApp::new(d, None);
    a.apply(Command::LoadMeasurements(csv.clone()));
    a.wait_files();
    assert!(a.state.doc.calibration.is_some());
    a.apply(Command::StartCalibration(false));
    until(&mut a, 120, |a| !a.state.tasks.calibrate.running());
    assert!(a.state.current_run().is_some());
    a.apply(Command::SetCommandThrough(true));
    assert!(a.state.compensation().is_some());
    // The measurements' settings change: the run is out of date.
    let mut set = a.state.cal_settings();
    set.register = !set.register;
    a.apply(Command::SetCalSettings(set));
    assert!(a.state.current_run().is_none());
    assert!(
        a.state.compensation().is_none(),
        "commanded through a stale run"
    );
    let out = dir.path().join("machine.toml");
    a.apply(Command::SaveCalibration(out.clone()));
    a.wait_files();
    assert!(!out.exists(), "a stale run was saved");
    // Undone, it is current again, and saves.
    a.undo();
    assert!(a.state.current_run().is_some());
    a.apply(Command::SaveCalibration(out.clone()));
    a.wait_files();
    assert!(out.exists());
}

#[test]
fn new_twice_before_the_analysis_arrives_still_recomputes() {
    // The second New carries the first design's analysis, still standing in: it stays
    // marked out of date (a GA would otherwise run on the old design's problem).
    let mut a = FullCircleApp::new(variant(), None);
    a.request(Pending::New);
    a.request(Pending::New);
    assert!(a.state.recomputing());
    until(&mut a, 120, |a| !a.state.recomputing());
    let truth = fullcircle::app::state::Analysis::new(&Design::embedded());
    assert_eq!(a.state.analysis.problem, truth.problem);
}

#[test]
fn an_undo_brings_back_the_analysis_of_the_design_before_without_computing_it() {
    // Derived state by content: the analysis is kept by the key of the design it is of, so
    // an undo back to a design shows its analysis at once (no task runs, no frame waits).
    let mut a = FullCircleApp::new(Design::default(), None);
    let before = a.state.analysis.clone();
    let ring = a.state.derived.ring.clone();
    a.apply(Command::ApplyDraft(Box::new(variant())));
    assert!(a.state.recomputing());
    until(&mut a, 120, |a| !a.state.recomputing());
    let after = a.state.analysis.clone();
    assert_ne!(after.problem, before.problem);
    assert_ne!(a.state.derived.ring.values, ring.values);
    a.undo();
    assert!(
        !a.state.recomputing(),
        "the design before's analysis is back at once"
    );
    assert!(std::sync::Arc::ptr_eq(&a.state.analysis, &before));
    assert!(!a.state.tasks.analysis.running());
    // What is derived from it follows by content, at once.
    assert_eq!(a.state.derived.ring.values, ring.values);
    a.redo();
    assert!(!a.state.recomputing());
    assert!(std::sync::Arc::ptr_eq(&a.state.analysis, &after));
}

#[test]
fn the_window_starts_on_a_stand_in_and_the_analysis_comes_from_its_task() {
    use fullcircle::app::state::AppState;
    // What the window opens on: nothing computed on its thread. The stand-in is marked out
    // of date, the design's own analysis is asked of its task, and σ becomes its certified
    // optimum when it arrives (as a state computed here has it).
    let truth = AppState::new(Design::default());
    let mut s = AppState::standing_in(Design::default());
    assert!(s.recomputing());
    assert!(s.tasks.analysis.running());
    assert!(s.analysis.optimum.is_none());
    analysed(&mut s);
    assert_eq!(s.analysis.problem, truth.analysis.problem);
    assert_eq!(s.sigma(), truth.sigma());
    assert_eq!(s.derived.ring.values, truth.derived.ring.values);
    // A review opened at start-up: one without a tolerance set takes the optimum when the
    // analysis arrives; one with a set keeps its own.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.toml");
    std::fs::write(&path, "[review]\nname = \"start\"\n").unwrap();
    let review = fullcircle::review::Review::read(&path).unwrap();
    let mut s = AppState::opening(&review, &path);
    assert!(s.recomputing());
    analysed(&mut s);
    assert_eq!(s.sigma(), truth.sigma());
    assert_eq!(s.doc.name, "start");
    std::fs::write(
        &path,
        "[review]\nname = \"set\"\n\n[sigma]\ndld12 = 0.3\ndg12 = 0.6\nc12_r = 1.0\n\
         c12_t = 1.0\ndld3 = 0.25\ndg3 = 6.0\nc3_r = 0.9\nc3_t = 6.0\nc3_z = 1.4\n",
    )
    .unwrap();
    let review = fullcircle::review::Review::read(&path).unwrap();
    let mut s = AppState::opening(&review, &path);
    analysed(&mut s);
    assert_eq!(s.sigma(), review.sigma.unwrap());
}

#[test]
fn sigma_left_to_the_optimum_is_no_edit_when_it_arrives() {
    use fullcircle::app::state::AppState;
    // A fresh window on a stand-in: σ is left to the certified optimum. When the analysis
    // arrives σ becomes it, and that is no edit: no undo step, nothing unsaved.
    let mut a = FullCircleApp::with_state(AppState::standing_in(Design::default()), None);
    assert_eq!(a.state.doc.sigma, None);
    assert!(!a.unsaved());
    // Written before it arrives, the review leaves σ to the optimum (no placeholder).
    assert_eq!(a.state.to_review().sigma, None);
    until(&mut a, 120, |a| !a.state.recomputing());
    a.poll_files();
    let optimum = a.state.analysis.optimum.as_ref().unwrap().evaluation.sigma;
    assert_eq!(a.state.doc.sigma, Some(optimum));
    assert!(!a.unsaved());
    assert_eq!(a.chrome.history.undo_len(), 0);
    // An edit after it is one step, and its undo goes back to the optimum.
    let mut sigma = optimum;
    sigma[0] *= 1.5;
    a.apply(Command::SetSigma(sigma));
    assert!(a.unsaved());
    assert_eq!(a.chrome.history.undo_len(), 1);
    a.undo();
    assert_eq!(a.state.sigma(), optimum);
    assert!(!a.unsaved());
}

#[test]
fn sigma_left_to_the_optimum_is_taken_per_design() {
    use fullcircle::app::state::AppState;
    // Start-up with σ left to the optimum, and a design edit before the first analysis is
    // in: the edit's design takes its own optimum, and an undo back to the first design
    // takes that design's (not the other's), with the redo kept.
    let truth = AppState::new(Design::default());
    let other = AppState::new(variant());
    let mut a = FullCircleApp::with_state(AppState::standing_in(Design::default()), None);
    a.apply(Command::ApplyDraft(Box::new(variant())));
    until(&mut a, 120, |a| {
        !a.state.recomputing() && a.state.doc.sigma.is_some()
    });
    a.poll_files();
    assert_eq!(a.state.sigma(), other.sigma());
    a.undo();
    until(&mut a, 120, |a| {
        !a.state.recomputing() && a.state.doc.sigma.is_some()
    });
    a.poll_files();
    assert_eq!(a.state.sigma(), truth.sigma());
    assert!(a.chrome.history.redo_label().is_some(), "the redo is kept");
    a.redo();
    assert_eq!(a.state.sigma(), other.sigma());
}
