//! The Tolerances panel: nine log-scale σ sliders, the map's field, max σ against the
//! bounds.

use super::super::commands::Command;
use super::super::state::AppState;
use super::panel::{GREEN, RED, field_choices};
use crate::analysis::correlation::Correlation;
use crate::analysis::sensitivity::{N_KINDS, PoseField};
use crate::error_model::sources::{KINDS, kind_unit};
use crate::scene::FieldKind;
use egui::{Color32, RichText};

/// Nine log-scale tolerance sliders, the field selector, max σ against the bounds.
pub fn tolerances(
    ui: &mut egui::Ui,
    s: &AppState,
    set_file: &mut String,
    draft: &mut CorrelationDraft,
    cx: &mut super::panel::PanelContext,
) {
    super::panel::recomputing_note(ui, s);
    ui.spacing_mut().slider_width = 170.0;
    let upper = s.design().allocation.sigma_upper;
    let mut sigma = s.sigma();
    // The slider that moved (a drag is one gesture: one undo step).
    let mut moved: Option<egui::Response> = None;
    egui::Grid::new("tolerances").num_columns(3).show(ui, |ui| {
        for k in 0..N_KINDS {
            let inert = s.analysis.problem.inert[k];
            let name = crate::error_model::sources::listed(KINDS[k], inert);
            ui.label(RichText::new(name).color(if inert {
                Color32::GRAY
            } else {
                ui.visuals().text_color()
            }));
            let r = ui.add(
                egui::Slider::new(&mut sigma[k], 0.01..=upper)
                    .logarithmic(true)
                    .text(format!("σ {} ({})", KINDS[k], kind_unit(k)))
                    // Shown to 4 decimals; the value itself is never rounded (a
                    // rounding slider would move the certified optimum's σ).
                    .custom_formatter(|v, _| egui::emath::format_with_decimals_in_range(v, 1..=4)),
            );
            if r.changed() {
                moved = Some(r);
            }
            ui.monospace(format!("±{:.3} {}", 3.0 * sigma[k], kind_unit(k)));
            ui.end_row();
        }
    });
    if let Some(r) = moved {
        cx.push_from(Command::SetSigma(sigma), &r);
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
        cx.push(Command::SetField(field));
    }
    ui.horizontal(|ui| {
        if let Some(o) = &s.analysis.optimum
            && ui.button("set to the certified optimum").clicked()
        {
            cx.push(Command::SetSigma(o.evaluation.sigma));
        }
        if ui.button("set to the article's Table 4").clicked()
            && let Ok(t) = crate::analysis::allocation::parse_tolerances(
                crate::analysis::allocation::ARTICLE_TABLE4_TOML,
                "table 4",
            )
        {
            cx.push(Command::SetSigma(t));
        }
    });
    // The tolerance set as a file of the `--tolerances` schema (the CSV is an export).
    ui.horizontal(|ui| {
        let label = ui.label("tolerance set file");
        ui.text_edit_singleline(set_file).labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        if ui.button("save tolerance set").clicked() {
            cx.push(Command::SaveTolerances(set_file.as_str().into()));
        }
        if ui.button("load tolerance set").clicked() {
            cx.push(Command::LoadTolerances(set_file.as_str().into()));
        }
    });
    if let Some(m) = &s.review.message {
        ui.small(m);
    }
    let title = if s.doc.correlation.is_independent() {
        "correlation of the orientation sources: independent".to_string()
    } else {
        format!(
            "correlation of the orientation sources: {}",
            s.doc.correlation.describe()
        )
    };
    egui::CollapsingHeader::new(title)
        .id_salt("correlation")
        .show(ui, |ui| correlation(ui, s, draft, cx));
    ui.separator();
    egui::CollapsingHeader::new("contributions at the worst node")
        .default_open(true)
        .show(ui, |ui| super::tolerance_analysis::contributions(ui, s, cx));
    egui::CollapsingHeader::new("error ellipsoid and tilt cone")
        .default_open(true)
        .show(ui, |ui| super::tolerance_analysis::glyphs(ui, s, cx));
    egui::CollapsingHeader::new("Monte Carlo")
        .default_open(true)
        .show(ui, |ui| super::tolerance_analysis::montecarlo(ui, s, cx));
}

/// The correlation editor's draft: what the user is editing (a matrix that is not
/// positive semidefinite is kept here, shown, and not applied), and the document's value it
/// was taken from (an undo or an opened review replaces the draft).
#[derive(Debug, Default)]
pub struct CorrelationDraft {
    draft: Correlation,
    from: Correlation,
}

/// The correlation editor (docs/model.md §14): ρ within the shared kinds, and pairs of any
/// two orientation sources; applied (an undoable edit of the review's `[correlation]`) while
/// the matrix stays positive semidefinite.
fn correlation(
    ui: &mut egui::Ui,
    s: &AppState,
    d: &mut CorrelationDraft,
    cx: &mut super::panel::PanelContext,
) {
    use crate::error_model::sources::ORIENTATION_SOURCES;
    if s.doc.correlation != d.from {
        d.draft = s.doc.correlation.clone();
        d.from = s.doc.correlation.clone();
    }
    let c = &mut d.draft;
    // The control that changed last (a drag is one gesture: one undo step).
    let mut moved: Option<egui::Response> = None;
    ui.horizontal(|ui| {
        let l = ui.label("ρ within kinds");
        // Shown to 3 decimals; the value is never rounded by showing it.
        let r = ui
            .add(
                egui::Slider::new(&mut c.within_kind, -1.0..=1.0)
                    .custom_formatter(|v, _| egui::emath::format_with_decimals_in_range(v, 1..=3)),
            )
            .labelled_by(l.id)
            .on_hover_text("between dld1–dld2, dg1–dg2, c1_r–c2_r, c1_t–c2_t (matched parts)");
        if r.changed() {
            moved = Some(r);
        }
    });
    let mut remove = None;
    egui::Grid::new("correlation pairs")
        .num_columns(4)
        .show(ui, |ui| {
            for (n, p) in c.pairs.iter_mut().enumerate() {
                for (which, v) in [("a", &mut p.a), ("b", &mut p.b)] {
                    egui::ComboBox::from_id_salt(("pair", n, which))
                        .selected_text(ORIENTATION_SOURCES[*v])
                        .width(70.0)
                        .show_ui(ui, |ui| {
                            // c1_z and c2_z belong to no kind (they change no number).
                            for (i, name) in ORIENTATION_SOURCES.iter().enumerate() {
                                if crate::analysis::correlation::kind_of(i).is_some() {
                                    ui.selectable_value(v, i, *name);
                                }
                            }
                        })
                        .response
                        .on_hover_text(format!("source {which} of pair {}", n + 1));
                }
                let r = ui.add(
                    egui::DragValue::new(&mut p.rho)
                        .range(-1.0..=1.0)
                        .speed(0.01)
                        .update_while_editing(false)
                        .prefix("ρ "),
                );
                if r.changed() {
                    moved = Some(r);
                }
                if ui.small_button("remove").clicked() {
                    remove = Some(n);
                }
                ui.end_row();
            }
        });
    if let Some(n) = remove {
        c.pairs.remove(n);
    }
    ui.horizontal(|ui| {
        if ui.button("add a pair").clicked() {
            c.pairs.push(crate::analysis::correlation::Pair {
                a: 0,
                b: 10,
                rho: 0.0,
            });
        }
        if ui.button("independent").clicked() {
            *c = Correlation::default();
        }
    });
    // Applied while valid: a source paired with itself or twice, or a matrix that is not
    // positive semidefinite, stays a draft with the reason.
    match Correlation::from_table(&c.to_table()) {
        Ok(valid) => {
            let valid = valid.normalized();
            ui.small(format!(
                "smallest eigenvalue of R: {:.4}",
                valid.min_eigenvalue()
            ));
            if valid != s.doc.correlation {
                d.from = valid.clone();
                let command = Command::SetCorrelation(valid);
                match &moved {
                    Some(r) => cx.push_from(command, r),
                    None => cx.push(command),
                }
            }
        }
        Err(e) => {
            ui.colored_label(RED, format!("not applied: {e}"));
        }
    }
}

/// The Tolerances tab, with its tolerance-set file box and the correlation's draft.
pub struct TolerancesPanel {
    set_file: String,
    draft: CorrelationDraft,
}

impl Default for TolerancesPanel {
    fn default() -> Self {
        Self {
            set_file: "tolerances.toml".into(),
            draft: CorrelationDraft::default(),
        }
    }
}

impl super::panel::Panel for TolerancesPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Tolerances
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
        tolerances(ui, s, &mut self.set_file, &mut self.draft, cx);
    }
}
