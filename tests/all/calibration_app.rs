//! Calibration in the app, driven through egui_kittest: a simulated calibration runs on the
//! worker with progress and equals the library's; its before/after maps go on the ring; the
//! Configuration panel commands through the calibrated machine; a measurements CSV dropped
//! on the window loads, is saved in the review's `[calibration]` and reopens; a run cancels;
//! a result for a changed design is dropped; the panel's snapshot.

use crate::common;

use egui_kittest::{Harness, SnapshotOptions, kittest::Queryable};
use fullcircle::app::task::Status;
use fullcircle::app::{FullCircleApp, Tab};
use fullcircle::calibration::{self, io};
use fullcircle::design::Design;
use fullcircle::kinematics;
use fullcircle::review::Review;
use fullcircle::scene::FieldKind;
use std::sync::Arc;

fn side(tab: Tab, height: f32) -> Harness<'static, FullCircleApp> {
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = tab;
    let mut h = Harness::builder()
        .with_size(egui::vec2(520.0, height))
        .build_ui_state(|ui, app: &mut FullCircleApp| app.side(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    h
}

/// Measurements equal to the CSV's precision (the motor angles go through degrees).
fn same_rows(a: &[calibration::Measurement], b: &[calibration::Measurement]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.p_mm == y.p_mm && (0..3).all(|k| (x.motors[k] - y.motors[k]).abs() < 1e-13)
        })
}

fn step_until(h: &mut Harness<'_, FullCircleApp>, what: impl Fn(&FullCircleApp) -> bool) {
    common::step_until(h, 300, what, |a| {
        format!("{:?}", a.state.tasks.calibrate.status)
    });
}

#[test]
fn a_simulated_calibration_runs_on_the_worker_and_commands_the_pose() {
    let mut h = side(Tab::Calibration, 1800.0);
    h.get_by_label("simulate a calibration").click();
    h.step();
    assert!(h.state().state.tasks.calibrate.running());
    step_until(&mut h, |a| a.state.tasks.calibrate.status == Status::Done);
    h.run();
    let run = h.state().state.calibration_run().cloned().unwrap();
    // The same as the library's calibration of the same simulated machine.
    let d = Design::default();
    let truth = calibration::random_body(0, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let m = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    let cal = calibration::calibrate(&d, &m).unwrap();
    assert_eq!(run.cal().rank, cal.rank);
    assert_eq!(run.cal().identified, cal.identified);
    assert_eq!(run.truth, Some(truth));
    assert!(h.query_by_label_contains("rank").is_some());
    assert!(
        h.query_by_label_contains(&format!("{} of 60", cal.rank))
            .is_some()
    );
    // Before and after on the ring: the nodes are the run's.
    h.get_by_label("after").click();
    h.run();
    let s = &h.state().state;
    assert_eq!(s.field(), FieldKind::Calibration { after: true });
    let shown: Vec<Option<f64>> = s
        .derived
        .ring
        .values
        .iter()
        .map(|v| v.map(f64::from))
        .collect();
    for (a, b) in shown.iter().zip(&run.nodes_after) {
        match (a, b) {
            (Some(a), Some(b)) => assert!((a - b).abs() <= 1e-6 * b.abs().max(1e-3)),
            (None, None) => {}
            _ => panic!("reach differs"),
        }
    }
    assert!(run.before.rms_um > 10.0 && run.after.max_um < 0.1);
    // The Configuration panel commands through the calibrated machine: the true machine
    // at the compensated angles is at the target within 1 µm; at the nominal, far off.
    h.state_mut().state.calib.command_through = true;
    h.state_mut().tab = Tab::Configuration;
    h.run();
    assert!(
        h.query_by_label("command through the calibrated machine")
            .is_some()
    );
    let c = h.state().state.compensation().unwrap().unwrap();
    let phi = kinematics::MotorAngles(c.compensated_deg.map(f64::to_radians));
    let p = calibration::exact_p(&d, &kinematics::forward(&d, phi).unwrap(), &truth).unwrap();
    let target = nalgebra::Vector3::from(c.target);
    assert!((p - target).norm() * 1e3 < 1.0);
    let phi0 = kinematics::MotorAngles(c.nominal_deg.map(f64::to_radians));
    let p0 = calibration::exact_p(&d, &kinematics::forward(&d, phi0).unwrap(), &truth).unwrap();
    assert!((p0 - target).norm() * 1e3 > 10.0);
    assert!(h.query_by_label_contains("|P − target|").is_some());
    // A design edit: the result is the design before's, no longer current (kept for an
    // undo to bring back).
    let mut edited = h.state().state.design().clone();
    edited.platform.half_length += 1.0;
    h.state_mut().state.set_design(edited);
    h.run();
    assert!(h.state().state.current_run().is_none());
    assert!(h.state().state.compensation().is_none());
}

#[test]
fn cancel_stops_a_calibration_and_a_stale_result_is_dropped() {
    let mut h = side(Tab::Calibration, 1400.0);
    h.state_mut().state.calib.sim.poses = 400;
    h.get_by_label("simulate a calibration").click();
    // The click's command is applied once the panel is drawn; the next frame shows it.
    h.step();
    h.step();
    h.get_by_label("cancel").click();
    h.step();
    h.step();
    assert!(matches!(
        h.state().state.tasks.calibrate.status,
        Status::Cancelled(_)
    ));
    assert!(h.query_by_label("calibration cancelled").is_some());
    // A run whose design changes under it is dropped.
    h.state_mut().state.calib.sim.poses = 60;
    h.get_by_label("simulate a calibration").click();
    h.step();
    let mut d = h.state().state.design().clone();
    d.platform.half_length += 1.0;
    h.state_mut().state.set_design(d);
    step_until(&mut h, |a| !a.state.tasks.calibrate.running());
    assert!(h.state().state.calibration_run().is_none());
    assert_eq!(h.state().state.tasks.calibrate.dropped, 1);
}

use common::Dropped;

#[test]
fn dropped_measurements_calibrate_and_are_saved_in_the_review() {
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    let truth = calibration::random_body(3, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let m = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    let csv = dir.path().join("measured.csv");
    std::fs::write(&csv, io::write_csv(&m)).unwrap();
    let mut app = FullCircleApp::new(Design::default(), None);
    app.state.review.path = dir.path().join("r.toml").display().to_string();
    let mut h = Harness::builder()
        .with_size(egui::vec2(1100.0, 900.0))
        .allow_missing_glyphs()
        .with_accessibility_check(false)
        .build_ui_state(|ui, app: &mut FullCircleApp| app.frame_ui(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    // (The label is told by the file job: it shows once that has read the file.)
    for _ in 0..3 {
        h.input_mut().hovered_files.push(egui::HoveredFile {
            path: Some(csv.clone()),
            ..Default::default()
        });
        h.step();
        h.state_mut().wait_files();
    }
    assert!(
        h.query_by_label("drop to calibrate with the measurements 'measured.csv'")
            .is_some()
    );
    h.input_mut().hovered_files.clear();
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(csv.clone())));
    h.run();
    crate::common::files_done(&mut h);
    assert_eq!(h.state().tab, Tab::Calibration);
    assert!(same_rows(
        h.state().state.doc.calibration.as_ref().unwrap().rows(),
        &m
    ));
    assert!(h.state().unsaved(), "loading measurements is an edit");
    h.get_by_label("calibrate the measurements").click();
    h.step();
    step_until(&mut h, |a| a.state.tasks.calibrate.status == Status::Done);
    let run = h.state().state.calibration_run().cloned().unwrap();
    assert!(run.cal().residual_rms < 0.01);
    assert!(run.truth.is_none());
    // Without a truth, "after" is the calibrated prediction's σ: tiny for noise-free data.
    assert!(run.after.max_um < 0.01, "{:?}", run.after);
    // Saved in the review as [calibration], relative to the review file; read back.
    let review = h
        .state()
        .state
        .to_review_at(&dir.path().join("r.toml"), true);
    let text = review.to_toml_at(&dir.path().join("r.toml")).unwrap();
    assert!(
        text.contains("[calibration]\nmeasurements = \"measured.csv\""),
        "{text}"
    );
    std::fs::write(dir.path().join("r.toml"), &text).unwrap();
    let back = Review::read(&dir.path().join("r.toml")).unwrap();
    assert!(same_rows(back.calibration.unwrap().rows(), &m));
    // A malformed CSV changes nothing and names the line.
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, format!("{}\n1,2,3,4,5\n", io::HEADER)).unwrap();
    // Typed into the panel's CSV box (the panel's own text).
    h.get_by_label("CSV")
        .set_text_value_accesskit(bad.to_str().unwrap());
    h.run();
    h.get_by_label("load").click();
    h.run();
    crate::common::files_done(&mut h);
    assert!(
        h.query_by_label_contains("line 2 (row 1): 5 fields")
            .is_some()
    );
    assert!(same_rows(
        h.state().state.doc.calibration.as_ref().unwrap().rows(),
        &m
    ));
}

#[test]
fn calibration_panel_snapshot() {
    let mut h = side(Tab::Calibration, 1500.0);
    // With noise, so the residual histograms show a distribution, not round-off; three
    // gross errors the outlier rule sets aside (red in the histogram, listed), and held-out
    // poses to validate against.
    h.state_mut().state.calib.sim.noise_um = 0.5;
    h.state_mut().state.calib.sim.outliers = 3;
    h.state_mut().state.calib.sim.held_out = 20;
    h.get_by_label("simulate a calibration").click();
    h.step();
    step_until(&mut h, |a| a.state.tasks.calibrate.status == Status::Done);
    h.run();
    let run = h.state().state.calibration_run().cloned().unwrap();
    let rejected: Vec<usize> = run.study.fit.rejected.iter().map(|r| r.row).collect();
    assert_eq!(rejected.len(), 3);
    let mut sorted = rejected.clone();
    sorted.sort();
    assert_eq!(sorted, run.planted, "the planted gross errors, exactly");
    let v = run.study.validation.as_ref().expect("held-out poses");
    assert_eq!(v.poses, 20);
    assert!(v.improvement > 0.9, "{v:?}");
    assert!(h.query_by_label("set aside as outliers (3)").is_some());
    let options = SnapshotOptions::new().threshold(2.0).max_failed_pixels(400);
    h.snapshot_options("panel-calibration", &options);
}

/// The whole window (menus, side panel, history), as the user has it.
fn window() -> Harness<'static, FullCircleApp> {
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = Tab::Calibration;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1100.0, 1800.0))
        .allow_missing_glyphs()
        .with_accessibility_check(false)
        .build_ui_state(|ui, app: &mut FullCircleApp| app.frame_ui(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    h
}

#[test]
fn the_register_switch_is_one_value_that_undo_restores_and_the_run_uses() {
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    let poses = calibration::default_poses(&d, 4, 3);
    let m = calibration::measure(&d, &poses, &calibration::random_body(2, 10.0), 0.0, 0).unwrap();
    let csv = dir.path().join("machine.csv");
    std::fs::write(&csv, io::write_csv(&m)).unwrap();
    // The register value saved with the review's measurements.
    let review_register = |h: &Harness<'_, FullCircleApp>| {
        (h.state().state.doc.calibration.as_ref()).map(|c| c.settings.register)
    };
    let mut h = window();
    h.state_mut().state.load_measurements(&csv);
    h.state_mut().wait_files();
    assert!(h.state().state.doc.calibration.is_some());
    h.run();
    // Toggle the switch on (an undoable edit of the review), then undo it.
    h.get_by_label("register the measuring frame").click();
    h.run();
    assert_eq!(review_register(&h), Some(true));
    h.state_mut().undo();
    h.run();
    assert_eq!(review_register(&h), Some(false));
    // The switch shows the undone value, and the run uses it.
    use egui_kittest::kittest::NodeT;
    let shown = h.get_by_label("register the measuring frame");
    assert_eq!(
        shown.accesskit_node().toggled(),
        Some(egui::accesskit::Toggled::False)
    );
    h.state_mut().state.start_calibration(false);
    step_until(&mut h, |a| a.state.tasks.calibrate.status == Status::Done);
    let run = h.state().state.calibration_run().cloned().unwrap();
    match &run.input {
        fullcircle::app::calibration::CalInput::Measured(c) => assert!(!c.settings.register),
        other => panic!("{other:?}"),
    }
    assert!(run.cal().register.is_none(), "the frame was registered");
}

#[test]
fn a_foreign_file_is_mapped_before_it_loads_and_the_choices_are_kept_in_the_review() {
    use fullcircle::calibration::io::{Layout, LengthUnit, Role};
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    let truth = calibration::random_body(6, 20.0);
    // An instrument's export: its own names and metres, semicolons and decimal commas.
    let export = |poses: &[kinematics::Configuration], seed: u64| {
        let m = calibration::measure(&d, poses, &truth, 0.2, seed).unwrap();
        let mut text = String::from("# laser tracker\nPoint;J1;J2;J3;X [m];Y [m];Z [m];Temp\n");
        for (i, r) in m.iter().enumerate() {
            let a = r.motors.map(f64::to_degrees);
            let c = |v: f64| format!("{v:e}").replace('.', ",");
            text.push_str(&format!(
                "P{i};{};{};{};{};{};{};20,1\n",
                c(a[0]),
                c(a[1]),
                c(a[2]),
                c(r.p_mm[0] / 1e3),
                c(r.p_mm[1] / 1e3),
                c(r.p_mm[2] / 1e3)
            ));
        }
        (m, text)
    };
    let (m, text) = export(&calibration::default_poses(&d, 6, 4), 1);
    let csv = dir.path().join("tracker.csv");
    std::fs::write(&csv, text).unwrap();
    let (_, held) = export(&calibration::default_poses(&d, 4, 3), 2);
    let held_csv = dir.path().join("held.csv");
    std::fs::write(&held_csv, held).unwrap();
    let mut h = window();
    h.state_mut().state.load_measurements(&csv);
    h.state_mut().wait_files();
    h.run();
    // Not loaded yet: the mapping is shown first, guessed from the names.
    assert!(h.state().state.doc.calibration.is_none());
    let mapping = h.state().state.calib.mapping.clone().expect("the mapping");
    let expected = Layout {
        columns: [
            (Role::Phi1, "J1"),
            (Role::Phi2, "J2"),
            (Role::Phi3, "J3"),
            (Role::X, "X [m]"),
            (Role::Y, "Y [m]"),
            (Role::Z, "Z [m]"),
            (Role::Id, "Point"),
        ]
        .into_iter()
        .map(|(r, n)| (r, n.to_string()))
        .collect(),
        length_unit: LengthUnit::M,
        ..Default::default()
    };
    assert_eq!(mapping.layout, expected);
    assert_eq!(mapping.preview.rows.len(), 5);
    assert!(h.query_by_label_contains("Columns of").is_some());
    assert!(h.query_by_label("Temp").is_some(), "the header is shown");
    h.get_by_label("load with these columns").click();
    h.run();
    crate::common::files_done(&mut h);
    h.run();
    let c = h.state().state.doc.calibration.clone().expect("loaded");
    assert_eq!(c.layout, expected);
    assert_eq!(c.data.ignored_columns, ["Temp"]);
    assert_eq!(c.id(3), "P2");
    for (a, b) in c.rows().iter().zip(&m) {
        for k in 0..3 {
            assert!((a.p_mm[k] - b.p_mm[k]).abs() < 1e-9);
            assert!((a.motors[k] - b.motors[k]).abs() < 1e-12);
        }
    }
    assert!(h.state().state.calib.mapping.is_none());
    assert!(h.query_by_label("ignored columns: Temp").is_some());
    // The prior (an undoable edit of the review), and held-out poses read the same way.
    h.get_by_label("auto").click();
    h.run();
    assert_eq!(
        h.state().state.cal_settings().prior,
        calibration::Prior::Auto
    );
    h.state_mut().undo();
    h.run();
    assert_eq!(
        h.state().state.cal_settings().prior,
        calibration::Prior::None
    );
    h.state_mut().state.set_cal_settings(calibration::Settings {
        prior: calibration::Prior::Given([7.0, 7.0]),
        ..Default::default()
    });
    h.state_mut().state.load_held_out(&held_csv);
    h.state_mut().wait_files();
    h.run();
    let c = h.state().state.doc.calibration.clone().unwrap();
    assert_eq!(c.held_rows().map(<[_]>::len), Some(12));
    assert_eq!(c.settings.prior, calibration::Prior::Given([7.0, 7.0]));
    // Saved in the review with its choices; read back the same.
    let review = h
        .state()
        .state
        .to_review_at(&dir.path().join("r.toml"), true);
    let text = review.to_toml_at(&dir.path().join("r.toml")).unwrap();
    for key in [
        "measurements = \"tracker.csv\"",
        "validate = \"held.csv\"",
        "length_unit = \"m\"",
        "prior = [7.0, 7.0]",
        "phi1 = \"J1\"",
    ] {
        assert!(text.contains(key), "{key} not in {text}");
    }
    std::fs::write(dir.path().join("r.toml"), &text).unwrap();
    let back = Review::read(&dir.path().join("r.toml")).unwrap();
    let b = back.calibration.unwrap();
    assert_eq!(b.layout, expected);
    assert_eq!(b.settings, c.settings);
    assert_eq!(b.data, c.data);
    assert_eq!(b.held, c.held);
    // The run uses all of it: the held-out poses validate the fit.
    h.state_mut().state.start_calibration(false);
    step_until(&mut h, |a| a.state.tasks.calibrate.status == Status::Done);
    let run = h.state().state.calibration_run().cloned().unwrap();
    assert_eq!(run.study.prior, Some([7.0, 7.0]));
    let v = run.study.validation.as_ref().expect("validated");
    assert_eq!(v.poses, 12);
    assert!(v.improvement > 0.9, "{v:?}");
}

#[test]
fn calibration_mapping_snapshot() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("export.txt");
    std::fs::write(
        &csv,
        "# CMM export\nname\tA1 (rad)\tA2 (rad)\tA3 (rad)\tX\tY\tZ\tsigma\ttime\n\
         p1\t1.5\t5.6\t1.1\t560.1\t120.2\t150.3\t0.8\t10:01\n\
         p2\t1.6\t5.5\t1.2\t540.1\t110.2\t140.3\t0.8\t10:02\n",
    )
    .unwrap();
    let mut h = side(Tab::Calibration, 900.0);
    h.state_mut().state.load_measurements(&csv);
    h.state_mut().state.wait_files();
    h.run();
    let m = h.state().state.calib.mapping.clone().expect("the mapping");
    // Radians told from the names; the id and the uncertainty found.
    assert_eq!(m.layout.angle_unit, io::AngleUnit::Rad);
    assert_eq!(m.layout.name(io::Role::U), "sigma");
    assert_eq!(m.layout.name(io::Role::Id), "name");
    let options = SnapshotOptions::new().threshold(2.0).max_failed_pixels(400);
    h.snapshot_options("panel-calibration-mapping", &options);
}
