//! The Design panel: every dimension from the design's field table, validated as it is
//! edited, with the message next to the field it names; load, save, reset.

use super::super::commands::Command;
use super::super::state::AppState;
use super::super::task::Status;
use super::panel::RED;
use crate::analysis::design_opt::DIMENSIONS;
use crate::clearance::Solid;
use crate::design::FIELDS;
use crate::mesh::spec::{MeshEntry, Unit};

/// The suffix shown after a value of a field's unit.
fn unit_suffix(unit: &str) -> &'static str {
    match unit {
        "deg" => "°",
        "urad" => " µrad",
        "um|urad" => " µm|µrad",
        "" => " (weight)",
        _ => " mm",
    }
}

/// The design's dimensions with validation next to the field; load, save, reset.
pub fn design(
    ui: &mut egui::Ui,
    s: &AppState,
    file: &mut String,
    mesh: &mut MeshDraft,
    cx: &mut super::panel::PanelContext,
) {
    let mut draft = s.controls.editor.draft.clone();
    let err_field = s
        .controls
        .editor
        .error
        .as_ref()
        .map(|(f, _)| f.clone())
        .unwrap_or_default();
    // The field that changed (a drag is one gesture; typed text commits on Enter or when
    // the field loses focus, not per keystroke).
    let mut edited: Option<egui::Response> = None;
    let gradient = s.analysis.gradient;
    egui::Grid::new("design")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            for (i, spec) in FIELDS.iter().enumerate() {
                let name = spec.name;
                let label = ui.label(name);
                let slope = DIMENSIONS
                    .iter()
                    .position(|d| *d == name)
                    .and_then(|j| gradient.map(|g| g[j]));
                let Some(slot) = draft.field_mut(i) else {
                    continue;
                };
                let mut v = *slot;
                let r = ui
                    .add(
                        egui::DragValue::new(&mut v)
                            .speed(0.5)
                            .max_decimals(4)
                            .update_while_editing(false)
                            .suffix(unit_suffix(spec.unit)),
                    )
                    .labelled_by(label.id);
                if r.changed() {
                    *slot = v;
                    edited = Some(r);
                }
                // What one more millimetre here does to the certified optimal cost.
                match slope {
                    Some(g) => {
                        ui.small(format!("+1 mm: cost {g:+.4}"))
                            .on_hover_text("∂f*/∂dimension of the certified optimal tolerance cost (envelope theorem, 71×41)");
                    }
                    None => {
                        ui.label("");
                    }
                }
                ui.end_row();
                if err_field == name
                    && let Some((_, msg)) = &s.controls.editor.error
                {
                    ui.label("");
                    ui.colored_label(RED, msg);
                    ui.end_row();
                }
            }
        });
    if let Some(r) = edited {
        cx.push_from(Command::ApplyDraft(Box::new(draft)), &r);
    }
    if let Some((f, msg)) = &s.controls.editor.error
        && f.is_empty()
    {
        ui.colored_label(RED, msg);
    }
    ui.horizontal(|ui| {
        let label = ui.label("file");
        ui.text_edit_singleline(file).labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        if ui.button("load").clicked() {
            cx.push(Command::LoadDesignFile(file.as_str().into()));
        }
        if ui.button("save").clicked() {
            cx.push(Command::SaveDesignFile(file.as_str().into()));
        }
        if ui.button("reset to default").clicked() {
            cx.push(Command::ApplyDraft(Box::default()));
        }
    });
    if let Some(m) = &s.controls.editor.message {
        ui.small(m);
    }
    ui.separator();
    egui::CollapsingHeader::new("Meshes")
        .default_open(!s.design().meshes.parts.is_empty())
        .show(ui, |ui| meshes(ui, s, mesh, cx));
    egui::CollapsingHeader::new("Optimise dimensions…")
        .default_open(true)
        .show(ui, |ui| optimise(ui, s, file, cx));
}

/// What the Meshes section's "add" row holds: the part and the file typed.
pub struct MeshDraft {
    pub part: Solid,
    pub file: String,
}

impl Default for MeshDraft {
    fn default() -> Self {
        Self {
            part: Solid::Platform,
            file: String::new(),
        }
    }
}

/// The Meshes section: each part's mesh with its file, unit, placement and triangles
/// (clear it, change how it is placed), a part given a file, reload and clear all; the
/// reading's progress and failure.
fn meshes(
    ui: &mut egui::Ui,
    s: &AppState,
    draft: &mut MeshDraft,
    cx: &mut super::panel::PanelContext,
) {
    let design = s.design();
    let table = &design.meshes;
    let loaded = table.loaded.as_deref();
    ui.label(
        "Each part drawn and checked for interference as its CAD mesh (STL, OBJ, glTF) in \
         its part's frame (docs/model.md §15); the others as primitives.",
    );
    if !table.parts.is_empty() {
        egui::Grid::new("meshes")
            .num_columns(5)
            .striped(true)
            .show(ui, |ui| {
                ui.strong("part");
                ui.strong("file");
                ui.strong("unit");
                ui.strong("rotate ° / translate mm");
                ui.strong("triangles");
                ui.end_row();
                for (solid, entry) in &table.parts {
                    ui.label(solid.name()).on_hover_text(solid.id());
                    let name = std::path::Path::new(&entry.file)
                        .file_name()
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_else(|| entry.file.clone());
                    ui.label(name).on_hover_text(&entry.file);
                    let mut e = entry.clone();
                    let mut changed = false;
                    let unit = e.unit.map_or("(table)", |u| u.name());
                    egui::ComboBox::from_id_salt(("mesh unit", solid.id()))
                        .selected_text(unit)
                        .width(64.0)
                        .show_ui(ui, |ui| {
                            for u in [None, Some(Unit::Mm), Some(Unit::M), Some(Unit::In)] {
                                let text = u.map_or("(table)", |u| u.name());
                                changed |= ui.selectable_value(&mut e.unit, u, text).changed();
                            }
                        });
                    ui.vertical(|ui| {
                        // A placement applies when the drag ends or the typing is done (each
                        // one reads the meshes again).
                        for (values, suffix) in
                            [(&mut e.rotate_deg, "°"), (&mut e.translate_mm, " mm")]
                        {
                            ui.horizontal(|ui| {
                                for v in values.iter_mut() {
                                    let r = ui.add(
                                        egui::DragValue::new(v)
                                            .speed(0.5)
                                            .max_decimals(3)
                                            .update_while_editing(false)
                                            .suffix(suffix),
                                    );
                                    changed |= r.drag_stopped() || (r.changed() && !r.dragged());
                                }
                            });
                        }
                    });
                    ui.horizontal(|ui| {
                        let n = loaded
                            .and_then(|l| l.parts.get(solid))
                            .map(|m| m.triangles.len());
                        ui.label(n.map_or("—".into(), |n| n.to_string()));
                        if ui
                            .small_button("clear")
                            .on_hover_text("draw and check this part as its primitive")
                            .clicked()
                        {
                            cx.push(Command::SetMesh(*solid, None));
                        }
                    });
                    ui.end_row();
                    if changed && e != *entry {
                        cx.push(Command::SetMesh(*solid, Some(Box::new(e))));
                    }
                }
            });
        if let Some(l) = loaded {
            ui.label(format!(
                "{} parts as meshes, {} triangles in all",
                l.parts.len(),
                l.triangles
            ));
        }
    }
    ui.horizontal(|ui| {
        egui::ComboBox::from_id_salt("mesh part")
            .selected_text(draft.part.name())
            .show_ui(ui, |ui| {
                for solid in Solid::ALL {
                    ui.selectable_value(&mut draft.part, solid, solid.name());
                }
            });
        let label = ui.label("file");
        ui.add(
            egui::TextEdit::singleline(&mut draft.file)
                .hint_text("part.stl")
                .desired_width(140.0),
        )
        .labelled_by(label.id);
        if ui
            .add_enabled(!draft.file.trim().is_empty(), egui::Button::new("load"))
            .on_hover_text("read the file as this part's mesh (or drop a mesh file on the window)")
            .clicked()
        {
            let entry = MeshEntry {
                file: draft.file.trim().to_string(),
                unit: None,
                rotate_deg: [0.0; 3],
                translate_mm: [0.0; 3],
            };
            cx.push(Command::SetMesh(draft.part, Some(Box::new(entry))));
        }
    });
    ui.horizontal(|ui| {
        let some = !table.parts.is_empty();
        if ui
            .add_enabled(some, egui::Button::new("reload all"))
            .on_hover_text("read every mesh file again (changed on disk)")
            .clicked()
        {
            cx.push(Command::ReloadMeshes);
        }
        if ui
            .add_enabled(some, egui::Button::new("clear all"))
            .clicked()
        {
            cx.push(Command::ClearMeshes);
        }
    });
    match &s.tasks.meshes.status {
        Status::Running((i, n)) => {
            ui.horizontal(|ui| {
                ui.add(
                    egui::ProgressBar::new(*i as f32 / (*n).max(1) as f32)
                        .text(format!("reading mesh files: {i} of {n}")),
                );
                if ui.button("cancel").clicked() {
                    cx.push(Command::CancelMeshes);
                }
            });
        }
        Status::Failed(e) => {
            ui.colored_label(RED, e);
        }
        Status::Cancelled(_) => {
            ui.colored_label(
                super::panel::AMBER,
                "reading the meshes cancelled: the design keeps its meshes",
            );
        }
        Status::Stale => {
            ui.colored_label(
                super::panel::AMBER,
                "the design changed while its meshes were read: they were not applied",
            );
        }
        Status::Idle | Status::Done => {}
    }
}

/// The design search: settings, run and cancel on the worker, the live convergence, the
/// result (opened as design B in Compare), apply or save it.
fn optimise(ui: &mut egui::Ui, s: &AppState, file: &str, cx: &mut super::panel::PanelContext) {
    ui.label(
        "Searches the nine dimensions within ±range for the smallest certified optimal \
         tolerance cost, keeping every node reachable, β within its limits and no \
         interference; the best design opens as B in Compare.",
    );
    let mut st = s.controls.opt_settings.clone();
    ui.horizontal(|ui| {
        let mut pct = 100.0 * st.range;
        let label = ui.label("range ±");
        if ui
            .add(
                egui::DragValue::new(&mut pct)
                    .range(1.0..=50.0)
                    .suffix(" %"),
            )
            .labelled_by(label.id)
            .changed()
        {
            st.range = pct / 100.0;
        }
        let label = ui.label("evaluations");
        ui.add(egui::DragValue::new(&mut st.evaluations).range(20..=100_000))
            .labelled_by(label.id);
        let label = ui.label("seed");
        ui.add(egui::DragValue::new(&mut st.seed))
            .labelled_by(label.id);
    });
    if st != s.controls.opt_settings {
        cx.push(Command::SetOptSettings(Box::new(st)));
    }
    ui.horizontal(|ui| {
        if ui
            .add_enabled(
                !s.tasks.opt.running() && !s.recomputing(),
                egui::Button::new("optimise dimensions"),
            )
            .clicked()
        {
            cx.push(Command::StartOptimise);
        }
        if ui
            .add_enabled(
                s.tasks.opt.running(),
                egui::Button::new("cancel the search"),
            )
            .clicked()
        {
            cx.push(Command::CancelOptimise);
        }
    });
    match &s.tasks.opt.status {
        Status::Running((iteration, best)) => {
            let done = (s.tasks.opt.trace.len() * 10) as f32
                / s.controls.opt_settings.evaluations.max(1) as f32;
            ui.add(
                egui::ProgressBar::new(done.min(1.0))
                    .text(format!("iteration {iteration}, best cost {best:.4}")),
            );
        }
        Status::Cancelled(_) => {
            ui.colored_label(super::panel::AMBER, "search cancelled");
        }
        Status::Failed(e) => {
            ui.colored_label(RED, e.clone());
        }
        Status::Stale => {
            ui.colored_label(
                super::panel::AMBER,
                "the design changed during the search: its result is kept for that design",
            );
        }
        Status::Idle | Status::Done => {}
    }
    if !s.tasks.opt.trace.is_empty() {
        let pts: egui_plot::PlotPoints = s
            .tasks
            .opt
            .trace
            .iter()
            .enumerate()
            .map(|(i, (_, c))| [(i + 1) as f64, *c])
            .collect();
        egui_plot::Plot::new("design search")
            .height(120.0)
            .allow_scroll(false)
            .x_axis_label("iteration")
            .y_axis_label("best cost")
            .show(ui, |p| p.line(egui_plot::Line::new("best valid cost", pts)));
    }
    if let Some(o) = s
        .tasks
        .opt
        .result_for(&s.design_rev)
        .map(|r| r.outcome.clone())
    {
        ui.label(format!(
            "certified optimal cost {:.4} down to {:.4} (× {:.3}) in {} evaluations, checked on 71×41",
            o.start_cost,
            o.best_cost,
            o.best_cost / o.start_cost,
            o.evaluations
        ));
        let shown = s.compare().is_some_and(|c| *c.design.as_design() == o.best);
        ui.horizontal(|ui| {
            if !shown && ui.button("compare with it").clicked() {
                let b = super::super::compare::with(o.best.clone(), None);
                cx.push(Command::SetCompare(Some(Box::new(b))));
            }
            if ui.button("apply the optimised design").clicked() {
                cx.push(Command::ApplySearchResult(Box::new(o.best.clone())));
            }
            if ui.button("save it as the design file").clicked() {
                let d = Box::new(o.best.clone());
                cx.push(Command::SaveDesignAs(d, file.into()));
            }
        });
    }
}

/// The Design tab, with its design file box.
pub struct DesignPanel {
    file: String,
    mesh: MeshDraft,
}

impl Default for DesignPanel {
    fn default() -> Self {
        Self {
            file: "design.toml".into(),
            mesh: MeshDraft::default(),
        }
    }
}

impl super::panel::Panel for DesignPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Design
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
        design(ui, s, &mut self.file, &mut self.mesh, cx);
    }
}
