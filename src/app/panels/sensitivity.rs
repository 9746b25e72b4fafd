//! The Sensitivity panel: bar charts of the global indices, inert sources marked; with a
//! comparison, design A's and B's bars in pairs and the largest differences listed.

use super::super::state::AppState;
use super::compare::{COLOR_A, COLOR_B, ratio_text, swatch};
use crate::analysis::compare::ratio;
use crate::error_model::sources::{self, N_POSITION, N_SOURCES};
use egui::{Color32, RichText};
use egui_plot::{Bar, BarChart, Plot};

/// Bar charts of the global indices (the article's figures 5–8), inert sources marked.
pub fn sensitivity(ui: &mut egui::Ui, s: &AppState) {
    super::panel::recomputing_note(ui, s);
    let g = &s.analysis.indices;
    ui.label(format!(
        "global indices over the task section, grid {} ({} unreachable)",
        g.size, g.unreachable
    ));
    let other = s.comparison().map(|c| &c.indices);
    if let (Some(b), Some(spec)) = (other, s.compare()) {
        ui.horizontal(|ui| {
            swatch(ui, COLOR_A, &format!("A '{}'", s.design().name));
            swatch(
                ui,
                COLOR_B,
                &format!("B '{}'", spec.design.as_design().name),
            );
        });
        if b.size != g.size || b.unreachable != g.unreachable {
            ui.small(format!(
                "B over its own task section: grid {} ({} unreachable)",
                b.size, b.unreachable
            ));
        }
    }
    let chart =
        |ui: &mut egui::Ui,
         id: &str,
         title: &str,
         range: std::ops::Range<usize>,
         pick: fn(&crate::analysis::sensitivity::GlobalIndices) -> &[f64; N_SOURCES]| {
            ui.label(RichText::new(title).strong());
            let values = pick(g);
            // With B: A's bar left of the tick and B's right of it, each half as wide.
            let (offset, width) = if other.is_some() {
                (0.19, 0.36)
            } else {
                (0.0, 0.7)
            };
            let bars = |values: &[f64; N_SOURCES],
                        inert: &[bool; N_SOURCES],
                        side: f64,
                        fill,
                        tag: &str| {
                range
                    .clone()
                    .enumerate()
                    .map(|(x, k)| {
                        let name = sources::source_name(k);
                        Bar::new(x as f64 + side * offset, values[k])
                            .name(if inert[k] {
                                format!("{name}{tag} (inert)")
                            } else {
                                format!("{name}{tag}")
                            })
                            .fill(if inert[k] {
                                Color32::from_gray(170)
                            } else {
                                fill
                            })
                            .width(width)
                    })
                    .collect::<Vec<Bar>>()
            };
            let names: Vec<&'static str> = range.clone().map(sources::source_name).collect();
            let a_bars = bars(
                values,
                &g.inert,
                -1.0,
                COLOR_A,
                if other.is_some() { " A" } else { "" },
            );
            let b_bars = other.map(|b| bars(pick(b), &b.inert, 1.0, COLOR_B, " B"));
            Plot::new(id)
                .height(120.0)
                .allow_scroll(false)
                .allow_drag(false)
                .x_axis_formatter(move |m, _| {
                    let i = m.value.round();
                    if (m.value - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < names.len() {
                        names[i as usize].to_string()
                    } else {
                        String::new()
                    }
                })
                .show(ui, |p| {
                    p.bar_chart(BarChart::new(format!("{title} A"), a_bars));
                    if let Some(b) = b_bars {
                        p.bar_chart(BarChart::new(format!("{title} B"), b));
                    }
                });
        };
    chart(
        ui,
        "mu_alpha",
        "μ_α tilt (µrad per µm or µrad)",
        N_POSITION..N_SOURCES,
        |g| &g.mu_alpha,
    );
    chart(
        ui,
        "mu_phi",
        "μ_φ spin (µrad per µm or µrad)",
        N_POSITION..N_SOURCES,
        |g| &g.mu_phi,
    );
    chart(
        ui,
        "mu_r_orient",
        "μ_r of the orientation sources (µm per unit)",
        N_POSITION..N_SOURCES,
        |g| &g.mu_r,
    );
    chart(
        ui,
        "mu_r_pos",
        "μ_r of the position sources (µm per unit)",
        0..N_POSITION,
        |g| &g.mu_r,
    );
    let inert: Vec<&str> = (0..N_SOURCES)
        .filter(|k| g.inert[*k])
        .map(sources::source_name)
        .collect();
    ui.small(format!(
        "inert (no first-order effect anywhere): {}",
        inert.join(", ")
    ));
    if let Some(b) = other {
        differences(ui, g, b);
    }
}

/// The largest differences between A's and B's indices, as a table.
fn differences(
    ui: &mut egui::Ui,
    a: &crate::analysis::sensitivity::GlobalIndices,
    b: &crate::analysis::sensitivity::GlobalIndices,
) {
    let mut rows: Vec<(&str, usize, f64, f64)> = Vec::new();
    for (index, va, vb, range) in [
        ("μ_α", &a.mu_alpha, &b.mu_alpha, N_POSITION..N_SOURCES),
        ("μ_φ", &a.mu_phi, &b.mu_phi, N_POSITION..N_SOURCES),
        ("μ_r", &a.mu_r, &b.mu_r, 0..N_SOURCES),
    ] {
        for k in range {
            rows.push((index, k, va[k], vb[k]));
        }
    }
    // By the size of the change relative to the larger of the two.
    let change = |r: &(&str, usize, f64, f64)| {
        let m = r.2.abs().max(r.3.abs());
        if m > 0.0 { (r.3 - r.2).abs() / m } else { 0.0 }
    };
    rows.sort_by(|x, y| change(y).total_cmp(&change(x)));
    ui.label(RichText::new("largest differences B − A").strong());
    egui::Grid::new("index differences")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            ui.strong("index");
            ui.colored_label(COLOR_A, RichText::new("A").strong());
            ui.colored_label(COLOR_B, RichText::new("B").strong());
            ui.strong("B − A");
            ui.strong("B/A");
            ui.end_row();
            for (index, k, va, vb) in rows.iter().take(8) {
                ui.label(format!("{index} {}", sources::source_name(*k)));
                ui.monospace(format!("{va:.4}"));
                ui.monospace(format!("{vb:.4}"));
                ui.monospace(format!("{:+.4}", vb - va));
                ui.monospace(ratio_text(ratio(*va, *vb)));
                ui.end_row();
            }
        });
}

/// The Sensitivity tab.
pub struct SensitivityPanel;

impl super::panel::Panel for SensitivityPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Sensitivity
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, _cx: &mut super::panel::PanelContext) {
        sensitivity(ui, s);
    }
}
