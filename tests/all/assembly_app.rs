//! The Assembly panel (docs/app.md): the struts loaded into the review's `[assembly]`
//! (a file job; what arrives is one undo step), its settings undoable and saved, the
//! machines and the plan on the assembly task — the same figures as `assemble` prints —, the
//! machines' Monte Carlo with progress, a bad file named in the status bar; a snapshot.

use crate::common;
use egui_kittest::{Harness, SnapshotOptions, kittest::Queryable};
use fullcircle::app::commands::Command;
use fullcircle::app::task::Status;
use fullcircle::app::{FullCircleApp, Tab};
use fullcircle::design::Design;
use std::path::{Path, PathBuf};

fn side(height: f32) -> Harness<'static, FullCircleApp> {
    let mut app = FullCircleApp::new(Design::default(), None);
    app.tab = Tab::Assembly;
    let mut h = Harness::builder()
        .with_size(egui::vec2(560.0, height))
        .build_ui_state(|ui, app: &mut FullCircleApp| app.side(ui), app);
    fullcircle::app::style(&h.ctx);
    h.run();
    h
}

/// 16 chain-12 and 8 chain-3 struts (4 machines) of a few µm, by deviation.
fn struts(dir: &Path) -> PathBuf {
    let mut text = "id,chain,deviation_um\n".to_string();
    for i in 0..16 {
        let d = ((i * 7919 % 97) as f64 / 97.0 - 0.5) * 6.0;
        text.push_str(&format!("L{:02},12,{d}\n", i + 1));
    }
    for i in 0..8 {
        let d = ((i * 4409 % 89) as f64 / 89.0 - 0.5) * 6.0;
        text.push_str(&format!("K{},3,{d}\n", i + 1));
    }
    let p = dir.join("struts.csv");
    std::fs::write(&p, text).unwrap();
    p
}

/// Steps until the assembly task is idle and the panel has its result.
fn assembled(h: &mut Harness<'_, FullCircleApp>) {
    common::step_until(
        h,
        120,
        |a| !a.state.tasks.assembly.running() && a.state.assembly_view().is_some(),
        |a| format!("{:?}", a.state.tasks.assembly.status),
    );
    h.run();
}

fn load(h: &mut Harness<'_, FullCircleApp>, p: &Path) {
    h.state_mut().apply(Command::LoadStruts(p.to_path_buf()));
    common::files_done(h);
    h.run();
}

#[test]
fn struts_load_as_one_undo_step_and_the_panel_shows_what_assemble_prints() {
    let dir = tempfile::tempdir().unwrap();
    let p = struts(dir.path());
    let mut h = side(1400.0);
    assembled(&mut h);
    // The plan shows before any struts.
    assert!(h.query_by_label_contains("loosening").is_some());
    load(&mut h, &p);
    assert!(h.state().unsaved());
    assert_eq!(h.state().chrome.history.undo_len(), 1);
    assembled(&mut h);
    assert!(h.query_by_label("4 machines").is_some());
    let view = h.state().state.assembly_view().unwrap().clone();
    let r = view.machines.unwrap().unwrap();
    // The command line's figures for the same file, tolerance set and grid.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args([
            "assemble",
            "--struts",
            p.to_str().unwrap(),
            "--samples",
            "0",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cli = j["objective_value"]["chain12"].as_f64().unwrap();
    assert_eq!(r.matched.objective_value[0], cli);
    for (m, cm) in r
        .matched
        .machines
        .iter()
        .zip(j["machines"].as_array().unwrap())
    {
        assert_eq!(
            m.rms_alpha_worst_urad,
            cm["rms_alpha_worst_urad"].as_f64().unwrap()
        );
    }
    // The objective: an undoable setting, saved with the review.
    h.get_by_label("max |Δld|").click();
    h.run();
    assembled(&mut h);
    let a = h.state().state.doc.assembly.clone().unwrap();
    assert_eq!(a.objective, Some(fullcircle::assembly::Objective::Max));
    assert!(a.struts.is_some(), "a setting keeps the struts");
    let r = h
        .state()
        .state
        .assembly_view()
        .unwrap()
        .machines
        .clone()
        .unwrap()
        .unwrap();
    assert_eq!(r.objective, fullcircle::assembly::Objective::Max);
    std::fs::create_dir_all(dir.path().join("saved")).unwrap();
    let back = common::reopens_equal(h.state(), &dir.path().join("saved/r.toml"));
    assert_eq!(back.assembly.as_ref().unwrap().objective, a.objective);
    assert_eq!(
        back.assembly
            .as_ref()
            .unwrap()
            .struts
            .as_ref()
            .unwrap()
            .struts,
        a.struts.as_ref().unwrap().struts
    );
    h.state_mut().undo();
    h.run();
    let a = h.state().state.doc.assembly.clone().unwrap();
    assert_eq!(a.objective, None);
    h.state_mut().undo();
    h.run();
    assert!(h.state().state.doc.assembly.is_none(), "the load undone");
    assert!(!h.state().unsaved());
}

#[test]
fn the_machines_monte_carlo_runs_with_progress_and_a_bad_file_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let p = struts(dir.path());
    let mut h = side(1400.0);
    load(&mut h, &p);
    assembled(&mut h);
    assert!(
        h.state()
            .state
            .assembly_view()
            .unwrap()
            .machines
            .as_ref()
            .unwrap()
            .as_ref()
            .unwrap()
            .matched
            .machines
            .iter()
            .all(|m| m.monte_carlo.is_none())
    );
    h.state_mut().apply(Command::StartAssemblyMonteCarlo(200));
    assert!(matches!(
        h.state().state.tasks.assembly.status,
        Status::Running(_)
    ));
    assembled(&mut h);
    let r = h
        .state()
        .state
        .assembly_view()
        .unwrap()
        .machines
        .clone()
        .unwrap()
        .unwrap();
    for m in r.matched.machines.iter().chain(&r.file_order.machines) {
        let mc = m.monte_carlo.as_ref().expect("each machine's Monte Carlo");
        assert!((0.0..=1.0).contains(&mc.yield_worst));
    }
    let y = format!(
        "{:.1} %",
        100.0
            * r.matched.machines[0]
                .monte_carlo
                .as_ref()
                .unwrap()
                .yield_worst
    );
    assert!(h.query_all_by_label(&y).count() >= 1, "the yield {y} shown");
    // A setting changed: the figures without Monte Carlo for it, the run not repeated.
    h.state_mut().apply(Command::SetAssembly(Some(Box::new(
        fullcircle::assembly::ReviewAssembly {
            machines: Some(2),
            ..Default::default()
        },
    ))));
    h.run();
    assembled(&mut h);
    let r = h
        .state()
        .state
        .assembly_view()
        .unwrap()
        .machines
        .clone()
        .unwrap()
        .unwrap();
    assert_eq!(r.matched.machines.len(), 2);
    assert!(r.matched.machines[0].monte_carlo.is_none());
    // A file the reader refuses: named in the status bar, the review's struts kept.
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "id,chain,deviation_um\na,12,1\na,3,2\n").unwrap();
    load(&mut h, &bad);
    let errors = &h.state().state.review.errors;
    assert!(
        errors
            .iter()
            .any(|e| e.contains("bad.csv") && e.contains("id 'a' twice")),
        "{errors:?}"
    );
    let kept = h
        .state()
        .state
        .doc
        .assembly
        .as_ref()
        .unwrap()
        .struts
        .as_ref()
        .unwrap();
    assert_eq!(kept.path.file_name().unwrap(), "struts.csv");
    // "clear": the review keeps no struts file (an undo step), the settings stay.
    h.get_by_label("clear").click();
    h.run();
    let a = h.state().state.doc.assembly.clone().unwrap();
    assert!(a.struts.is_none());
    assert_eq!(a.machines, Some(2));
    h.state_mut().undo();
    h.run();
    assert!(
        h.state()
            .state
            .doc
            .assembly
            .as_ref()
            .unwrap()
            .struts
            .is_some()
    );
}

#[test]
fn assembly_panel_snapshot() {
    let dir = tempfile::tempdir().unwrap();
    let p = struts(dir.path());
    let mut h = side(1250.0);
    load(&mut h, &p);
    assembled(&mut h);
    h.state_mut().apply(Command::StartAssemblyMonteCarlo(400));
    assembled(&mut h);
    let options = SnapshotOptions::new().threshold(2.0).max_failed_pixels(400);
    h.snapshot_options("panel-assembly", &options);
}
