//! The Allocation panel: the GA on the worker (run, cancel, progress, convergence), the
//! certified optimum beside it, and applying a result.

use super::super::commands::Command;
use super::super::state::AppState;
use super::super::task::Status;
use super::panel::{AMBER, GREEN, RED, percent};
use crate::analysis::allocation::ga::GaProgress;
use crate::analysis::sensitivity::N_KINDS;
use crate::error_model::sources::{KINDS, kind_unit};
use egui_plot::{Line, Plot, PlotPoints};

/// The GA on the worker: run / cancel, progress, convergence, result table, apply.
pub fn allocation(
    ui: &mut egui::Ui,
    s: &AppState,
    seed: &mut u64,
    cx: &mut super::panel::PanelContext,
) {
    super::panel::recomputing_note(ui, s);
    ui.horizontal(|ui| {
        let label = ui.label("seed");
        ui.add(egui::DragValue::new(seed)).labelled_by(label.id);
        if ui
            .add_enabled(!s.recomputing(), egui::Button::new("run GA"))
            .clicked()
        {
            cx.push(Command::StartGa(*seed));
        }
        if ui
            .add_enabled(s.tasks.ga.running(), egui::Button::new("cancel"))
            .clicked()
        {
            cx.push(Command::CancelGa);
        }
    });
    match &s.tasks.ga.status {
        Status::Idle => {
            ui.label("population 50, 400 generations, crossover 0.4, mutation 0.04 (the article's Table 3)");
        }
        Status::Running(GaProgress {
            generation,
            generations,
            ..
        }) => {
            ui.add(
                egui::ProgressBar::new(*generation as f32 / *generations as f32)
                    .text(format!("generation {generation} / {generations}")),
            );
        }
        Status::Cancelled(GaProgress { generation, .. }) => {
            ui.colored_label(AMBER, format!("cancelled after {generation} generations"));
        }
        Status::Done => {
            ui.colored_label(GREEN, "done");
        }
        Status::Stale => {
            ui.colored_label(
                AMBER,
                "the design changed during the run: its result is kept for that design (undo brings it back)",
            );
        }
        Status::Failed(e) => {
            ui.colored_label(RED, e.clone());
        }
    }
    let convergence = crate::app::ga::convergence(&s.tasks.ga);
    if !convergence.is_empty() {
        let plot = Plot::new("convergence")
            .height(150.0)
            .x_axis_label("generation")
            .allow_scroll(false);
        match s.analysis.optimum.as_ref().map(|o| o.evaluation.cost) {
            // The gap to the certified optimum on a log axis: the early generations'
            // costs are orders of magnitude above the end, where the interest lies.
            Some(opt) if opt > 0.0 => {
                let pts: PlotPoints = convergence
                    .iter()
                    .map(|&[g, c]| [g, (100.0 * (c - opt) / opt).max(1e-4).log10()])
                    .collect();
                plot.y_axis_label("gap to optimum")
                    // Decades; every second one labelled when they are close.
                    .y_grid_spacer(egui_plot::uniform_grid_spacer(|_| [1.0, 2.0, 4.0]))
                    .y_axis_formatter(|m, _| percent(10f64.powf(m.value)))
                    .label_formatter(|pos| {
                        let v = match pos {
                            egui_plot::HoverPosition::NearDataPoint { position, .. }
                            | egui_plot::HoverPosition::Elsewhere { position } => position,
                        };
                        Some(format!(
                            "generation {:.0}\ngap {}",
                            v.x,
                            percent(10f64.powf(v.y))
                        ))
                    })
                    .show(ui, |p| {
                        p.line(Line::new("GA best feasible cost, above the optimum", pts));
                    });
            }
            _ => {
                let pts: PlotPoints = convergence.iter().copied().collect();
                plot.y_axis_label("best cost")
                    .show(ui, |p| p.line(Line::new("GA best feasible cost", pts)));
            }
        }
    }
    let opt_cost = s.analysis.optimum.as_ref().map(|o| o.evaluation.cost);
    if let Some(sigma) = s.ga_result() {
        let e = s.analysis.problem.evaluate(sigma);
        egui::Grid::new("ga result")
            .striped(true)
            .num_columns(4)
            .show(ui, |ui| {
                ui.strong("kind");
                ui.strong("σ GA");
                ui.strong("±3σ");
                ui.strong("σ optimum");
                ui.end_row();
                for k in 0..N_KINDS {
                    ui.label(KINDS[k]);
                    ui.monospace(format!("{:.4}", sigma[k]));
                    ui.monospace(format!("±{:.3} {}", 3.0 * sigma[k], kind_unit(k)));
                    ui.monospace(
                        s.analysis
                            .optimum
                            .as_ref()
                            .map(|o| format!("{:.4}", o.evaluation.sigma[k]))
                            .unwrap_or_default(),
                    );
                    ui.end_row();
                }
            });
        ui.label(format!(
            "cost {:.4}, certified optimum {}, ratio {}",
            e.cost,
            opt_cost.map(|c| format!("{c:.4}")).unwrap_or("—".into()),
            opt_cost
                .map(|c| format!("{:.4}", e.cost / c))
                .unwrap_or("—".into())
        ));
        ui.label(format!(
            "max σ(δα) {:.3}, max σ(δφ) {:.3} µrad",
            e.max_sigma_alpha, e.max_sigma_phi
        ));
        if ui.button("apply to the tolerance sliders").clicked() {
            cx.push(Command::ApplyGaResult);
        }
    } else if let Some(c) = opt_cost {
        ui.label(format!("certified optimum cost {c:.4}"));
    }
}

/// The Allocation tab.
/// The Allocation tab, with the GA's seed box.
#[derive(Default)]
pub struct AllocationPanel {
    seed: u64,
}

impl super::panel::Panel for AllocationPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Allocation
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
        allocation(ui, s, &mut self.seed, cx);
    }
}
