//! The Compare panel: design B beside the review's design A — where B comes from, swap and
//! close, the ghost and the ratio map, B at A's pose, both certified optima side by side
//! (σ per kind, cost, the ratio B/A, the active bounds) and the tolerance set under review
//! checked against B's bounds. Files are opened by the editor (a request), not here.

use super::super::commands::Command;
use super::super::dialog::DialogPurpose;
use super::super::state::AppState;
use super::panel::{AMBER, GREEN, RED};
use crate::analysis::compare::{self, ratio};
use crate::error_model::sources::{KINDS, kind_unit};
use crate::scene::ring::Reach;
use egui::RichText;

/// The colours of A and B wherever they are told apart (bars, swatches).
pub const COLOR_A: egui::Color32 = egui::Color32::from_rgb(60, 110, 200);
pub const COLOR_B: egui::Color32 = egui::Color32::from_rgb(199, 41, 179);

/// A filled square of `color` followed by `text` (the fonts have no ■).
pub fn swatch(ui: &mut egui::Ui, color: egui::Color32, text: &str) {
    ui.horizontal(|ui| {
        let (rect, _) = ui.allocate_exact_size(egui::vec2(12.0, 12.0), egui::Sense::hover());
        ui.painter().rect_filled(rect, 2.0, color);
        ui.label(text);
    });
}

/// A ratio for the tables (— where undefined).
pub fn ratio_text(r: Option<f64>) -> String {
    r.map(|r| format!("{r:.3}")).unwrap_or_else(|| "—".into())
}

/// The Compare panel.
pub fn compare(
    ui: &mut egui::Ui,
    s: &AppState,
    file: &mut String,
    cx: &mut super::panel::PanelContext,
) {
    ui.horizontal(|ui| {
        let label = ui.label("design B file");
        ui.text_edit_singleline(file).labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        if ui.button("compare with this file").clicked() {
            let path = std::path::PathBuf::from(file.as_str());
            cx.push(Command::CompareWith(path));
        }
        if ui.button("browse…").clicked() {
            cx.push(Command::Dialog(DialogPurpose::Compare));
        }
    });
    if let Some(m) = &s.review.compare_message {
        ui.small(m);
    }
    let Some(spec) = s.compare().cloned() else {
        ui.label(
            "No comparison. Open design B with Compare with… in the File menu, the buttons above, or drop \
             a design file on this panel.",
        );
        return;
    };
    ui.separator();
    egui::Grid::new("compare designs")
        .num_columns(2)
        .show(ui, |ui| {
            ui.colored_label(COLOR_A, RichText::new("A").strong());
            ui.label(format!("'{}' (the review's design)", s.design().name));
            ui.end_row();
            ui.colored_label(COLOR_B, RichText::new("B").strong());
            ui.label(match spec.design.file() {
                Some(f) => format!("'{}' ({f})", spec.design.as_design().name),
                None => format!("'{}' (inline)", spec.design.as_design().name),
            });
            ui.end_row();
        });
    ui.horizontal(|ui| {
        if ui.button("swap A and B").clicked() {
            cx.push(Command::SwapCompare);
        }
        if ui.button("close the comparison").clicked() {
            cx.push(Command::SetCompare(None));
        }
        if ui.button("apply B as the design").clicked() {
            cx.push(Command::ApplyCompare);
        }
    });
    let (mut ghost, mut show_ratio) = (spec.ghost, spec.ratio);
    let a = ui.checkbox(&mut ghost, "B as a ghost at A's pose");
    let b = ui.checkbox(&mut show_ratio, "ring: ratio σ_B/σ_A of the map");
    if a.changed() || b.changed() {
        cx.push(Command::SetCompareView {
            ghost,
            ratio: show_ratio,
        });
    }
    match s.compare_config() {
        Some(Ok(c)) => {
            let phi = c.motors().0.map(f64::to_degrees);
            ui.label(format!(
                "B at A's pose: φ = ({:.2}°, {:.2}°, {:.2}°)",
                phi[0], phi[1], phi[2]
            ));
            let ok = c.beta_ok(spec.design.as_design());
            if ok.contains(&false) {
                ui.colored_label(AMBER, "B exceeds a β limit at this pose");
            }
        }
        Some(Err(e)) => {
            ui.colored_label(RED, format!("B cannot reach this pose: {e}"));
        }
        None => {}
    }
    if s.recomputing() {
        ui.colored_label(AMBER, "recomputing for the edited design A…");
    }
    let Some(cmp) = s.comparison() else {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label("computing design B's analyses…");
        });
        return;
    };
    if s.derived.ring.reach.is_empty() && spec.ratio && s.field().ratio().is_none() {
        ui.small("the ring shows A's source map (a ratio is drawn for σ maps only)");
    }
    if !s.derived.ring.reach.is_empty() {
        let count = |r: Reach| s.derived.ring.reach.iter().filter(|x| **x == r).count();
        ui.label(format!(
            "ratio map B/A: {:.3} … {:.3}; nodes only A reaches {}, only B {}",
            s.derived.ring.min,
            s.derived.ring.max,
            count(Reach::OnlyA),
            count(Reach::OnlyB)
        ));
    }
    ui.separator();
    ui.label(RichText::new("certified optimum of each design").strong());
    let opt_a = s.analysis.optimum.as_ref();
    let opt_b = cmp.optimum.as_ref().ok();
    if let Err(e) = &cmp.optimum {
        ui.colored_label(RED, format!("B: {e}"));
    }
    egui::Grid::new("compare optimum")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            ui.strong("kind");
            ui.colored_label(COLOR_A, RichText::new("σ A").strong());
            ui.colored_label(COLOR_B, RichText::new("σ B").strong());
            ui.strong("B/A");
            ui.strong("unit");
            ui.end_row();
            for (k, kind) in KINDS.iter().enumerate() {
                let (sa, sb) = (
                    opt_a.map(|o| o.evaluation.sigma[k]),
                    opt_b.map(|o| o.evaluation.sigma[k]),
                );
                let inert = s.analysis.problem.inert[k] || cmp.problem.inert[k];
                ui.label(crate::error_model::sources::listed(kind, inert));
                for v in [sa, sb] {
                    ui.monospace(v.map(|v| format!("{v:.4}")).unwrap_or_else(|| "—".into()));
                }
                ui.monospace(ratio_text(sa.zip(sb).and_then(|(a, b)| ratio(a, b))));
                ui.label(kind_unit(k));
                ui.end_row();
            }
            let (ca, cb) = (
                opt_a.map(|o| o.evaluation.cost),
                opt_b.map(|o| o.evaluation.cost),
            );
            ui.strong("cost");
            for v in [ca, cb] {
                ui.monospace(v.map(|v| format!("{v:.4}")).unwrap_or_else(|| "—".into()));
            }
            let r = ca.zip(cb).and_then(|(a, b)| ratio(a, b));
            let color = match r {
                Some(r) if r < 1.0 => GREEN,
                Some(r) if r > 1.0 => RED,
                _ => ui.visuals().text_color(),
            };
            ui.colored_label(color, RichText::new(ratio_text(r)).monospace());
            ui.label("");
            ui.end_row();
        });
    for (name, color, problem, o) in [
        ("A", COLOR_A, &s.analysis.problem, opt_a),
        ("B", COLOR_B, &cmp.problem, opt_b),
    ] {
        if let Some(o) = o {
            ui.horizontal_wrapped(|ui| {
                ui.colored_label(color, format!("{name} active:"));
                ui.small(compare::active_bounds(problem, o).join("; "));
            });
        }
    }
    ui.separator();
    ui.label(RichText::new("the tolerance set under review on B").strong());
    let (ma, mp) = cmp.problem.max_sigmas(&s.sigma());
    let (ba, bp) = (cmp.problem.sigma_alpha_max, cmp.problem.sigma_phi_max);
    for (what, v, bound) in [("σ(δα)", ma, ba), ("σ(δφ)", mp, bp)] {
        let ok = v <= bound * (1.0 + 1e-9);
        ui.colored_label(
            if ok { GREEN } else { RED },
            format!(
                "max {what} on B {v:.3} µrad of its bound {bound:.3} ({})",
                if ok { "met" } else { "exceeded" }
            ),
        );
    }
}

/// The Compare tab, with its design B file box.
pub struct ComparePanel {
    file: String,
}

impl Default for ComparePanel {
    fn default() -> Self {
        Self {
            file: "design-b.toml".into(),
        }
    }
}

impl super::panel::Panel for ComparePanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Compare
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
        compare(ui, s, &mut self.file, cx);
    }
}
