//! egui_kittest tests of the app's panels (no window): sliders drive the readout, an
//! unreachable setting is shown, the GA runs on the worker and its result applies, cancel
//! stops it, a bad design value is named and not applied, the interference panel follows
//! its clearance; UI snapshots with thresholds.

use crate::common;

use egui::accesskit::Role;
use egui_kittest::{Harness, SnapshotOptions, kittest::Queryable};
use fullcircle::app::state::ConfigStatus;
use fullcircle::app::task::Status;
use fullcircle::app::{FullCircleApp, Tab};
use fullcircle::design::Design;

fn harness(tab: Tab) -> Harness<'static, FullCircleApp> {
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = tab;
    let mut h = Harness::builder()
        .with_size(egui::vec2(460.0, 760.0))
        .build_ui_state(|ui, app: &mut FullCircleApp| app.side(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    h
}

fn step_until(h: &mut Harness<'_, FullCircleApp>, what: impl Fn(&FullCircleApp) -> bool) {
    common::step_until(h, 120, what, |a| format!("{:?}", a.state.tasks.ga.status));
    h.run();
}

#[test]
fn moving_a_motor_slider_changes_the_pose_readout() {
    let mut h = harness(Tab::Configuration);
    let z0 = h.state().state.config.config.pose.z;
    let shown0 = format!("{:9.3} mm", z0);
    assert!(
        h.query_by_label(&shown0).is_some(),
        "readout shows z = {shown0}"
    );
    h.get_by_role_and_label(Role::Slider, "φ3 (°)")
        .set_value_accesskit(70.0);
    h.run();
    let s = &h.state().state;
    assert!(
        (s.config.motors_deg[2] - 70.0).abs() < 1e-9,
        "{:?}",
        s.config.motors_deg
    );
    let z1 = s.config.config.pose.z;
    assert!((z1 - z0).abs() > 1.0, "z {z0} -> {z1}");
    let shown1 = format!("{:9.3} mm", z1);
    assert!(
        h.query_by_label(&shown1).is_some(),
        "readout shows the new z {shown1}"
    );
    assert!(h.query_by_label(&shown0).is_none());
}

#[test]
fn an_unreachable_setting_shows_the_warning() {
    let mut h = harness(Tab::Configuration);
    let phi1 = h.state().state.config.motors_deg[0];
    let before = h.state().state.config.config;
    // φ2 = φ1 puts θ1 at 0: no configuration.
    h.get_by_role_and_label(Role::Slider, "φ2 (°)")
        .set_value_accesskit(phi1);
    h.run();
    assert!(matches!(
        h.state().state.config.status,
        ConfigStatus::Unreachable(_)
    ));
    assert_eq!(
        h.state().state.config.config,
        before,
        "the last valid pose stays drawn"
    );
    assert!(h.query_by_label_contains("UNREACHABLE").is_some());
}

#[test]
fn ga_runs_on_the_worker_and_apply_changes_the_sliders() {
    let mut h = harness(Tab::Allocation);
    h.state_mut().state.set_sigma([1.0; 9]);
    h.get_by_label("run GA").click();
    // One frame: the worker repaints on every generation, so `run` would wait for it.
    h.step();
    assert!(h.state().state.tasks.ga.running() || h.state().state.tasks.ga.status == Status::Done);
    step_until(&mut h, |a| a.state.tasks.ga.status == Status::Done);
    assert!(
        !h.query_all_by_label_contains("certified optimum")
            .collect::<Vec<_>>()
            .is_empty()
    );
    let before = h.state().state.sigma();
    h.get_by_label("apply to the tolerance sliders").click();
    h.run();
    let after = h.state().state.sigma();
    assert_ne!(before, after);
    assert_eq!(Some(after), h.state().state.ga_result());
    // The tolerance panel's slider shows the applied σ.
    h.state_mut().tab = Tab::Tolerances;
    h.run();
    let shown = format!("±{:.3} µm", 3.0 * after[0]);
    assert!(
        h.query_by_label(&shown).is_some(),
        "tolerance panel shows {shown}"
    );
}

#[test]
fn cancel_stops_the_ga() {
    let mut h = harness(Tab::Allocation);
    h.get_by_label("run GA").click();
    // One frame only: the worker repaints the UI on every generation, so `run` (which waits
    // for the UI to settle) would wait for the whole GA.
    h.step();
    assert!(h.state().state.tasks.ga.running());
    h.get_by_label("cancel").click();
    h.step();
    step_until(&mut h, |a| {
        matches!(a.state.tasks.ga.status, Status::Cancelled(_))
    });
    assert!(h.query_by_label_contains("cancelled after").is_some());
    assert!(h.state().state.ga_result().is_none());
}

#[test]
fn ui_snapshots() {
    let options = SnapshotOptions::new().threshold(2.0).max_failed_pixels(400);
    let mut results = egui_kittest::SnapshotResults::new();
    for (tab, name) in [
        (Tab::Configuration, "panel-configuration"),
        (Tab::Tolerances, "panel-tolerances"),
        (Tab::Sensitivity, "panel-sensitivity"),
    ] {
        let mut h = harness(tab);
        results.add(h.try_snapshot_options(name, &options));
        results.extend_harness(&mut h);
    }
    results.unwrap();
}

#[test]
fn a_bad_design_value_is_named_next_to_its_field_and_not_applied() {
    let mut h = harness(Tab::Design);
    let before = h.state().state.design().clone();
    h.get_by_label("chain12.active_length")
        .set_value_accesskit(-5.0);
    h.run();
    let s = &h.state().state;
    assert_eq!(*s.design(), before, "the design in use is unchanged");
    assert_eq!(
        s.controls.editor.draft.chain12.active_length, -5.0,
        "the draft keeps the edit"
    );
    assert!(
        h.query_by_label("design field 'chain12.active_length' = -5 must be > 0")
            .is_some(),
        "the message names the field"
    );
    // A valid value applies and the message goes.
    h.get_by_label("chain12.active_length")
        .set_value_accesskit(330.0);
    h.run();
    assert_eq!(h.state().state.design().chain12.active_length, 330.0);
    assert!(h.state().state.controls.editor.error.is_none());
    assert_ne!(
        h.state().state.design_rev,
        fullcircle::app::state::AppState::new(Design::default()).design_rev
    );
}

#[test]
fn the_interference_panel_lists_pairs_within_the_clearance() {
    let mut h = harness(Tab::Interference);
    assert!(
        h.query_by_label_contains("no interference between links and struts here")
            .is_some()
    );
    h.get_by_label("clearance").set_value_accesskit(40.0);
    h.run();
    assert_eq!(h.state().state.controls.clearance_mm, 40.0);
    assert!(
        h.query_by_label_contains("active link 1 <-> active link 3")
            .is_some()
    );
    h.get_by_label("sweep the task section").click();
    h.run();
    // The sweep runs on its task: frames go on until it is in.
    super::common::step_until(
        &mut h,
        120,
        |a| a.state.sweep().is_some(),
        |_| String::new(),
    );
    h.run();
    assert!(h.query_by_label_contains("colliding nodes").is_some());
}

#[test]
fn named_configurations_are_added_renamed_and_gone_to() {
    let mut h = harness(Tab::Configuration);
    // Bookmark the configuration shown as "home".
    h.get_by_label("name").focus();
    h.get_by_label("name").type_text("home");
    h.run();
    h.get_by_label("add current").click();
    h.run();
    let home = h.state().state.config.motors_deg;
    {
        let r = &h.state().state.doc;
        assert_eq!(r.configurations.len(), 1);
        assert_eq!(r.configurations[0].name, "home");
        assert_eq!(r.current.as_deref(), Some("home"));
    }
    // Move to another configuration and bookmark it under the default name.
    h.get_by_role_and_label(Role::Slider, "φ1 (°)")
        .set_value_accesskit(100.0);
    h.run();
    assert_ne!(h.state().state.config.motors_deg, home);
    h.get_by_label("add current").click();
    h.run();
    assert_eq!(
        h.state().state.doc.configurations[1].name,
        "configuration 2"
    );
    // Rename the second one: type in its field, then leave it.
    h.get_by_label("#2").focus();
    h.run();
    h.get_by_label("#2").set_text_value_accesskit("far corner");
    h.run();
    h.get_by_label("name").focus();
    h.run();
    assert_eq!(h.state().state.doc.configurations[1].name, "far corner");
    assert_eq!(h.state().state.doc.current.as_deref(), Some("far corner"));
    // Go back to "home": the configuration shown is the bookmarked one.
    h.get_all_by_label("go to").next().unwrap().click();
    h.run();
    let s = &h.state().state;
    assert_eq!(s.doc.current.as_deref(), Some("home"));
    for k in 0..3 {
        let d = (s.config.motors_deg[k] - home[k]).rem_euclid(360.0);
        assert!(
            d.min(360.0 - d) < 1e-9,
            "{:?} vs {home:?}",
            s.config.motors_deg
        );
    }
    // What Save writes holds both, in order, and reads back.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.toml");
    s.to_review().write(&path).unwrap();
    let back = fullcircle::review::Review::read(&path).unwrap();
    let names: Vec<&str> = back
        .configurations
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(names, ["home", "far corner"]);
    assert_eq!(back.current.as_deref(), Some("home"));
    assert_eq!(back.sigma, Some(s.sigma()));
}

#[test]
fn a_saved_tolerance_set_reads_back_with_the_cli_loader() {
    let mut h = harness(Tab::Tolerances);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("set.toml");
    let mut sigma = h.state().state.sigma();
    sigma[0] = 0.3125;
    sigma[8] = 2.0 / 3.0;
    h.state_mut().state.set_sigma(sigma);
    h.get_by_label("tolerance set file")
        .set_text_value_accesskit(path.to_str().unwrap());
    h.run();
    h.get_by_label("save tolerance set").click();
    h.run();
    common::files_done(&mut h);
    let read = fullcircle::analysis::allocation::read_tolerances(&path).unwrap();
    assert_eq!(read, h.state().state.sigma());
    // And the CLI takes it as --tolerances.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args([
            "allocate",
            "--grid",
            "11x7",
            "--json",
            "--tolerances",
            path.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["kinds"][0]["sigma"].as_f64().unwrap(), 0.3125);
    // Loading it back in the app restores it after a change.
    h.state_mut().state.set_sigma([1.0; 9]);
    h.get_by_label("load tolerance set").click();
    h.run();
    common::files_done(&mut h);
    assert_eq!(h.state().state.sigma(), read);
}
