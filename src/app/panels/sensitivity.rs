//! The Sensitivity panel: bar charts of the global indices, inert sources marked.

use super::super::state::AppState;
use crate::error_model::sources::{self, N_POSITION, N_SOURCES};
use egui::{Color32, RichText};
use egui_plot::{Bar, BarChart, Plot};

/// Bar charts of the global indices (the article's figures 5–8), inert sources marked.
pub fn sensitivity(ui: &mut egui::Ui, s: &AppState) {
    super::recomputing_note(ui, s);
    let g = &s.analysis.indices;
    ui.label(format!(
        "global indices over the task section, grid {} ({} unreachable)",
        g.size, g.unreachable
    ));
    let chart = |ui: &mut egui::Ui,
                 id: &str,
                 title: &str,
                 range: std::ops::Range<usize>,
                 values: &[f64; N_SOURCES]| {
        ui.label(RichText::new(title).strong());
        let bars: Vec<Bar> = range
            .clone()
            .enumerate()
            .map(|(x, k)| {
                let inert = g.inert[k];
                Bar::new(x as f64, values[k])
                    .name(if inert {
                        format!("{} (inert)", sources::source_name(k))
                    } else {
                        sources::source_name(k).to_string()
                    })
                    .fill(if inert {
                        Color32::from_gray(170)
                    } else {
                        Color32::from_rgb(60, 110, 200)
                    })
                    .width(0.7)
            })
            .collect();
        let names: Vec<&'static str> = range.map(sources::source_name).collect();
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
            .show(ui, |p| p.bar_chart(BarChart::new(title, bars)));
    };
    chart(
        ui,
        "mu_alpha",
        "μ_α tilt (µrad per µm or µrad)",
        N_POSITION..N_SOURCES,
        &g.mu_alpha,
    );
    chart(
        ui,
        "mu_phi",
        "μ_φ spin (µrad per µm or µrad)",
        N_POSITION..N_SOURCES,
        &g.mu_phi,
    );
    chart(
        ui,
        "mu_r_orient",
        "μ_r of the orientation sources (µm per unit)",
        N_POSITION..N_SOURCES,
        &g.mu_r,
    );
    chart(
        ui,
        "mu_r_pos",
        "μ_r of the position sources (µm per unit)",
        0..N_POSITION,
        &g.mu_r,
    );
    let inert: Vec<&str> = (0..N_SOURCES)
        .filter(|k| g.inert[*k])
        .map(sources::source_name)
        .collect();
    ui.small(format!(
        "inert (no first-order effect anywhere): {}",
        inert.join(", ")
    ));
}
