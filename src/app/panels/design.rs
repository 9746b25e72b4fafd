//! The Design panel: every dimension from the design's field table, validated as it is
//! edited, with the message next to the field it names; load, save, reset.

use super::super::commands::Command;
use super::super::state::AppState;
use super::super::task::Status;
use super::panel::RED;
use crate::analysis::design_opt::DIMENSIONS;
use crate::design::FIELDS;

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
    egui::CollapsingHeader::new("Optimise dimensions…")
        .default_open(true)
        .show(ui, |ui| optimise(ui, s, file, cx));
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
}

impl Default for DesignPanel {
    fn default() -> Self {
        Self {
            file: "design.toml".into(),
        }
    }
}

impl super::panel::Panel for DesignPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Design
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
        design(ui, s, &mut self.file, cx);
    }
}
