//! The Tolerances panel: nine log-scale σ sliders, the map's field, max σ against the
//! bounds.

use super::super::commands::Command;
use super::super::state::AppState;
use super::{GREEN, RED, field_choices};
use crate::analysis::sensitivity::{N_KINDS, PoseField};
use crate::error_model::sources::{KINDS, kind_unit};
use crate::scene::FieldKind;
use egui::{Color32, RichText};

/// Nine log-scale tolerance sliders, the field selector, max σ against the bounds.
pub fn tolerances(
    ui: &mut egui::Ui,
    s: &mut AppState,
    set_file: &mut String,
    cx: &mut super::PanelContext,
) {
    super::recomputing_note(ui, s);
    ui.spacing_mut().slider_width = 170.0;
    let upper = s.design().allocation.sigma_upper;
    let mut sigma = s.sigma();
    let mut changed = false;
    egui::Grid::new("tolerances").num_columns(3).show(ui, |ui| {
        for k in 0..N_KINDS {
            let inert = s.analysis.problem.inert[k];
            let name = crate::error_model::sources::listed(KINDS[k], inert);
            ui.label(RichText::new(name).color(if inert {
                Color32::GRAY
            } else {
                ui.visuals().text_color()
            }));
            changed |= ui
                .add(
                    egui::Slider::new(&mut sigma[k], 0.01..=upper)
                        .logarithmic(true)
                        .text(format!("σ {} ({})", KINDS[k], kind_unit(k)))
                        // Shown to 4 decimals; the value itself is never rounded (a
                        // rounding slider would move the certified optimum's σ).
                        .custom_formatter(|v, _| {
                            egui::emath::format_with_decimals_in_range(v, 1..=4)
                        }),
                )
                .changed();
            ui.monospace(format!("±{:.3} {}", 3.0 * sigma[k], kind_unit(k)));
            ui.end_row();
        }
    });
    if changed {
        s.set_sigma(sigma);
    }
    let (a, p) = s.max_sigmas();
    let (ba, bp) = (
        s.design().allocation.sigma_alpha_max_urad,
        s.design().allocation.sigma_phi_max_urad,
    );
    let line = |ui: &mut egui::Ui, name: &str, v: f64, bound: f64| {
        let color = if v <= bound * (1.0 + 1e-9) {
            GREEN
        } else {
            RED
        };
        ui.colored_label(
            color,
            format!(
                "max {name} = {v:.3} µrad (bound {bound:.3}) {}",
                if v <= bound * (1.0 + 1e-9) {
                    "ok"
                } else {
                    "EXCEEDS"
                }
            ),
        );
    };
    line(ui, "σ(δα)", a, ba);
    line(ui, "σ(δφ)", p, bp);
    ui.label(format!(
        "cost f = {:.4}",
        s.analysis.problem.cost(&s.sigma())
    ));
    let mut field = s.field();
    ui.horizontal(|ui| {
        let choices = field_choices();
        let shown = choices
            .iter()
            .find(|(k, _)| *k == s.field())
            .map(|(_, l)| l.clone())
            .unwrap_or_else(|| s.field().label());
        egui::ComboBox::from_label("map on the ring")
            .selected_text(shown)
            .width(150.0)
            .truncate()
            .height(300.0)
            .show_ui(ui, |ui| {
                for (k, label) in choices {
                    ui.selectable_value(&mut field, k, label);
                }
            });
        // Beside it: the share of one kind in the variance of the tilt or the spin.
        let share_of = match s.field() {
            FieldKind::Share(_, k) => Some(k),
            _ => None,
        };
        egui::ComboBox::from_label("share of kind")
            .selected_text(share_of.map_or("—", |k| KINDS[k]))
            .show_ui(ui, |ui| {
                let pose = match s.field() {
                    FieldKind::Pose(PoseField::Phi) | FieldKind::Share(PoseField::Phi, _) => {
                        PoseField::Phi
                    }
                    _ => PoseField::Alpha,
                };
                for (k, kind) in KINDS.iter().enumerate() {
                    let name =
                        crate::error_model::sources::listed(kind, s.analysis.problem.inert[k]);
                    ui.selectable_value(&mut field, FieldKind::Share(pose, k), name);
                }
            });
    });
    if field != s.field() {
        s.set_field(field);
    }
    ui.horizontal(|ui| {
        if let Some(o) = &s.analysis.optimum
            && ui.button("set to the certified optimum").clicked()
        {
            s.set_sigma(o.evaluation.sigma);
        }
        if ui.button("set to the article's Table 4").clicked()
            && let Ok(t) = crate::analysis::allocation::parse_tolerances(
                crate::analysis::allocation::ARTICLE_TABLE4_TOML,
                "table 4",
            )
        {
            s.set_sigma(t);
        }
    });
    // The tolerance set as a file of the `--tolerances` schema (the CSV is an export).
    ui.horizontal(|ui| {
        let label = ui.label("tolerance set file");
        ui.text_edit_singleline(set_file).labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        if ui.button("save tolerance set").clicked() {
            cx.commands
                .push(Command::SaveTolerances(set_file.as_str().into()));
        }
        if ui.button("load tolerance set").clicked() {
            cx.commands
                .push(Command::LoadTolerances(set_file.as_str().into()));
        }
    });
    if let Some(m) = &s.review.message {
        ui.small(m);
    }
    ui.separator();
    egui::CollapsingHeader::new("contributions at the worst node")
        .default_open(true)
        .show(ui, |ui| super::tolerance_analysis::contributions(ui, s));
    egui::CollapsingHeader::new("error ellipsoid and tilt cone")
        .default_open(true)
        .show(ui, |ui| super::tolerance_analysis::glyphs(ui, s));
    egui::CollapsingHeader::new("Monte Carlo")
        .default_open(true)
        .show(ui, |ui| super::tolerance_analysis::montecarlo(ui, s));
}

/// The Tolerances tab.
/// The Tolerances tab, with its tolerance-set file box.
pub struct TolerancesPanel {
    set_file: String,
}

impl Default for TolerancesPanel {
    fn default() -> Self {
        Self {
            set_file: "tolerances.toml".into(),
        }
    }
}

impl super::Panel for TolerancesPanel {
    fn tab(&self) -> crate::app::Tab {
        crate::app::Tab::Tolerances
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &mut AppState, cx: &mut super::PanelContext) {
        tolerances(ui, s, &mut self.set_file, cx);
    }
}
