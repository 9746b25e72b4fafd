//! The app's meshes (docs/cli.md "CAD meshes"): a mesh file dropped on the window asks
//! which part it is; the Design panel's Meshes section loads, places and clears meshes
//! on the mesh task, each an undoable edit; a file that cannot be read says so where the
//! user looks and leaves the design as it was; View ▸ Primitives.

use crate::common::{self, Dropped};
use egui_kittest::{Harness, kittest::Queryable};
use fullcircle::app::FullCircleApp;
use fullcircle::app::commands::Command;
use fullcircle::clearance::Solid;
use fullcircle::design::Design;
use fullcircle::mesh::spec::MeshEntry;
use fullcircle::mesh::synthetic::{cuboid, stl_binary};
use std::path::Path;
use std::sync::Arc;

fn harness() -> Harness<'static, FullCircleApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1100.0, 800.0))
        .allow_missing_glyphs()
        .with_accessibility_check(false)
        .build_ui_state(
            |ui, app: &mut FullCircleApp| app.frame_ui(ui),
            FullCircleApp::new(Design::default(), None),
        );
    fullcircle::app::style(&h.ctx);
    h.run();
    h
}

/// A box 40 × 20 × 8 mm as binary STL (12 triangles).
fn plate(dir: &Path, name: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(
        &p,
        stl_binary(&cuboid([-20.0, -10.0, -4.0], [20.0, 10.0, 4.0])),
    )
    .unwrap();
    p
}

fn entry(p: &Path) -> Box<MeshEntry> {
    Box::new(MeshEntry {
        file: p.display().to_string(),
        unit: None,
        rotate_deg: [0.0; 3],
        translate_mm: [0.0; 3],
    })
}

/// Steps until the mesh task has finished and its result was taken.
fn meshes_read(h: &mut Harness<'_, FullCircleApp>) {
    common::step_until(
        h,
        30,
        |a| !a.state.tasks.meshes.running(),
        |a| format!("{:?}", a.state.tasks.meshes.status),
    );
    h.state_mut().state.tick(0.0);
    h.run();
}

fn mesh_parts(h: &Harness<'_, FullCircleApp>) -> Vec<Solid> {
    let d = h.state().state.design();
    let loaded: Vec<Solid> = (d.meshes.loaded.iter())
        .flat_map(|l| l.parts.keys().copied())
        .collect();
    let named: Vec<Solid> = d.meshes.parts.keys().copied().collect();
    assert_eq!(loaded, named, "the table and what was read agree");
    named
}

#[test]
fn a_dropped_mesh_file_asks_which_part_it_is_and_its_edit_undoes() {
    let dir = tempfile::tempdir().unwrap();
    let p = plate(dir.path(), "plate.stl");
    let mut h = harness();
    let drop = |h: &mut Harness<'_, FullCircleApp>| {
        h.input_mut()
            .dropped_files
            .push(Arc::new(Dropped(p.to_path_buf())));
        h.run();
    };
    // Dropped, it asks; cancelled, nothing changes.
    drop(&mut h);
    assert!(h.query_by_label("Which part is 'plate.stl'?").is_some());
    h.get_by_label("cancel").click();
    h.run();
    assert!(h.query_by_label("Which part is 'plate.stl'?").is_none());
    assert!(mesh_parts(&h).is_empty());
    assert!(!h.state().unsaved());
    // Dropped again and given to strut 1.1 (chosen in the prompt's list).
    drop(&mut h);
    h.get_by_label("strut 1.1").click();
    h.run();
    h.get_by_label("use it for this part").click();
    h.run();
    meshes_read(&mut h);
    assert_eq!(mesh_parts(&h), vec![Solid::Strut(0, 0)]);
    assert!(h.state().unsaved());
    let l = h.state().state.design().meshes.loaded.clone().unwrap();
    assert_eq!(l.triangles, 12);
    // One undo step takes it away, redo brings it back (the same meshes: nothing read).
    h.state_mut().undo();
    h.run();
    assert!(mesh_parts(&h).is_empty());
    h.state_mut().redo();
    h.run();
    assert_eq!(mesh_parts(&h), vec![Solid::Strut(0, 0)]);
    assert!(Arc::ptr_eq(
        &l,
        h.state().state.design().meshes.loaded.as_ref().unwrap()
    ));
}

#[test]
fn the_meshes_sections_loads_placements_and_clears_each_undo() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (plate(dir.path(), "a.stl"), plate(dir.path(), "b.stl"));
    let mut h = harness();
    let steps = |h: &Harness<'_, FullCircleApp>| h.state().chrome.history.undo_len();
    h.state_mut()
        .apply(Command::SetMesh(Solid::Platform, Some(entry(&a))));
    meshes_read(&mut h);
    h.state_mut()
        .apply(Command::SetMesh(Solid::Strut(0, 0), Some(entry(&b))));
    meshes_read(&mut h);
    assert_eq!(mesh_parts(&h), vec![Solid::Strut(0, 0), Solid::Platform]);
    assert_eq!(steps(&h), 2);
    // The Design tab's Meshes section lists them with their triangles.
    h.get_by_label("Design").click();
    h.run();
    assert!(
        h.query_by_label("2 parts as meshes, 24 triangles in all")
            .is_some()
    );
    // A placement: the platform's mesh turned 90° about z (read again, placed anew).
    let mut turned = entry(&a);
    turned.rotate_deg = [0.0, 0.0, 90.0];
    h.state_mut()
        .apply(Command::SetMesh(Solid::Platform, Some(turned)));
    meshes_read(&mut h);
    let hi = |h: &Harness<'_, FullCircleApp>| {
        let d = h.state().state.design();
        d.meshes.loaded.as_ref().unwrap().parts[&Solid::Platform].hi
    };
    assert!((hi(&h).y - 20.0).abs() < 1e-9 && (hi(&h).x - 10.0).abs() < 1e-9);
    assert_eq!(steps(&h), 3);
    // Cleared, one and then all: each an undo step.
    h.state_mut()
        .apply(Command::SetMesh(Solid::Strut(0, 0), None));
    assert_eq!(mesh_parts(&h), vec![Solid::Platform]);
    h.state_mut().apply(Command::ClearMeshes);
    assert!(mesh_parts(&h).is_empty());
    assert_eq!(steps(&h), 5);
    h.state_mut().undo();
    h.state_mut().undo();
    assert_eq!(mesh_parts(&h), vec![Solid::Strut(0, 0), Solid::Platform]);
    h.state_mut().undo();
    assert!((hi(&h).x - 20.0).abs() < 1e-9, "the placement undone");
    // Reload reads the files again: a file changed on disk shows.
    std::fs::write(&a, stl_binary(&cuboid([0.0; 3], [1.0, 2.0, 3.0]))).unwrap();
    h.state_mut().apply(Command::ReloadMeshes);
    meshes_read(&mut h);
    assert!((hi(&h).z - 3.0).abs() < 1e-9);
}

#[test]
fn a_mesh_that_cannot_be_read_says_so_and_leaves_the_design() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("broken.stl");
    std::fs::write(
        &bad,
        b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n",
    )
    .unwrap();
    let mut h = harness();
    h.state_mut()
        .apply(Command::SetMesh(Solid::Platform, Some(entry(&bad))));
    meshes_read(&mut h);
    assert!(mesh_parts(&h).is_empty());
    assert!(!h.state().unsaved());
    h.get_by_label("Design").click();
    h.run();
    let e = h
        .state()
        .state
        .review
        .errors
        .iter()
        .find(|e| e.contains("broken.stl"))
        .cloned()
        .unwrap_or_else(|| panic!("{:?}", h.state().state.review.errors));
    assert!(e.contains("meshes.\"platform\""), "{e}");
    // And in the panel, next to the section.
    assert!(
        h.query_all_by_label_contains("broken.stl").count() >= 1,
        "the panel names the file"
    );
}

#[test]
fn view_primitives_switches_to_the_primitives() {
    let dir = tempfile::tempdir().unwrap();
    let a = plate(dir.path(), "a.stl");
    let mut h = harness();
    h.state_mut()
        .apply(Command::SetMesh(Solid::Platform, Some(entry(&a))));
    meshes_read(&mut h);
    h.get_by_label("View").click();
    h.run();
    h.get_by_label("Primitives").click();
    h.run();
    assert!(h.state().state.controls.primitives);
    // Not a document edit: nothing to undo or save for it.
    assert_eq!(h.state().chrome.history.undo_len(), 1);
}

#[test]
fn two_edits_in_a_row_both_arrive_and_two_dropped_files_are_each_asked_about() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (plate(dir.path(), "a.stl"), plate(dir.path(), "b.stl"));
    let mut h = harness();
    // The second edit starts before the first has arrived: it applies to what is read.
    h.state_mut()
        .apply(Command::SetMesh(Solid::Platform, Some(entry(&a))));
    h.state_mut()
        .apply(Command::SetMesh(Solid::Bracket, Some(entry(&b))));
    meshes_read(&mut h);
    assert_eq!(mesh_parts(&h), vec![Solid::Platform, Solid::Bracket]);
    // Two files dropped at once: asked about one after the other.
    for p in [&a, &b] {
        h.input_mut()
            .dropped_files
            .push(Arc::new(Dropped(p.to_path_buf())));
    }
    h.run();
    assert!(h.query_by_label("Which part is 'a.stl'?").is_some());
    h.get_by_label("cancel").click();
    h.run();
    assert!(h.query_by_label("Which part is 'b.stl'?").is_some());
    h.get_by_label("cancel").click();
    h.run();
    assert!(h.state().state.controls.mesh_drop.is_empty());
}
