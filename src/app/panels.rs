//! The side panels, each a function drawing [`AppState`] with egui (immediate mode), so
//! they can be tested with egui_kittest without a window.

use super::state::{AppState, ConfigStatus, DriveMode};
use super::worker::WorkerStatus;
use crate::analysis::sensitivity::{N_KINDS, PoseField};
use crate::error_model::sources::{self, KINDS, N_POSITION, kind_unit};
use crate::scene::FieldKind;
use egui::{Color32, RichText};
use egui_plot::{Bar, BarChart, Line, Plot, PlotPoints};

/// Warning colours.
pub const RED: Color32 = Color32::from_rgb(210, 40, 40);
pub const AMBER: Color32 = Color32::from_rgb(200, 120, 0);
pub const GREEN: Color32 = Color32::from_rgb(30, 140, 60);

/// Motor angles / pose sliders, the readout, the play path.
pub fn configuration(ui: &mut egui::Ui, s: &mut AppState) {
    ui.spacing_mut().slider_width = 230.0;
    ui.horizontal(|ui| {
        ui.label("drive by");
        ui.selectable_value(&mut s.config.mode, DriveMode::Motors, "motor angles (FK)");
        ui.selectable_value(&mut s.config.mode, DriveMode::Pose, "pose (IK)");
    });
    let mut changed = false;
    match s.config.mode {
        DriveMode::Motors => {
            let mut deg = s.config.motors_deg;
            for (i, d) in deg.iter_mut().enumerate() {
                changed |= ui
                    .add(
                        egui::Slider::new(d, 0.0..=360.0)
                            .text(format!("φ{} (°)", i + 1))
                            .fixed_decimals(2),
                    )
                    .changed();
            }
            if changed {
                s.config.set_motors(&s.design, deg);
            }
        }
        DriveMode::Pose => {
            let t = s.design.task;
            let mut p = s.config.pose;
            changed |= ui
                .add(
                    egui::Slider::new(&mut p[0], 0.0..=360.0)
                        .text("θ0 (°)")
                        .fixed_decimals(2),
                )
                .changed();
            let pad_r = 0.15 * (t.rho_max - t.rho_min);
            let pad_z = 0.25 * (t.z_max - t.z_min);
            changed |= ui
                .add(
                    egui::Slider::new(&mut p[1], (t.rho_min - pad_r).max(1.0)..=t.rho_max + pad_r)
                        .text("ρ (mm)")
                        .fixed_decimals(2),
                )
                .changed();
            changed |= ui
                .add(
                    egui::Slider::new(&mut p[2], t.z_min - pad_z..=t.z_max + pad_z)
                        .text("z (mm)")
                        .fixed_decimals(2),
                )
                .changed();
            if changed {
                s.config.set_pose(&s.design, p);
            }
        }
    }
    ui.horizontal(|ui| {
        let label = if s.config.playing {
            "pause"
        } else {
            "play path"
        };
        if ui.button(label).clicked() {
            s.config.playing = !s.config.playing;
        }
        let mut t = s.config.path_t;
        if ui
            .add(
                egui::Slider::new(&mut t, 0.0..=1.0)
                    .text("path")
                    .fixed_decimals(3),
            )
            .changed()
        {
            s.config.set_path(&s.design, t);
            changed = true;
        }
    });
    if changed {
        s.refresh_collisions();
    }
    match &s.config.status {
        ConfigStatus::Ok => {}
        ConfigStatus::BetaWarning(ok) => {
            let bad: Vec<String> = (0..3)
                .filter(|i| !ok[*i])
                .map(|i| format!("β{}", i + 1))
                .collect();
            ui.colored_label(
                AMBER,
                format!("WARNING: joint angle beyond its limit: {}", bad.join(", ")),
            );
        }
        ConfigStatus::Unreachable(why) => {
            ui.colored_label(
                RED,
                format!("UNREACHABLE — showing the last valid pose ({why})"),
            );
        }
    }
    readout(ui, s);
}

fn readout(ui: &mut egui::Ui, s: &AppState) {
    let c = &s.config.config;
    let p = c.pose.xyz();
    let beta = c.betas().map(f64::to_degrees);
    let ok = c.beta_ok(&s.design);
    egui::Grid::new("readout")
        .num_columns(4)
        .striped(true)
        .show(ui, |ui| {
            ui.label("x");
            ui.monospace(format!("{:9.3} mm", p.x));
            ui.label("θ0");
            ui.monospace(format!("{:8.3}°", c.pose.theta0.to_degrees()));
            ui.end_row();
            ui.label("y");
            ui.monospace(format!("{:9.3} mm", p.y));
            ui.label("ρ");
            ui.monospace(format!("{:8.3} mm", c.pose.rho));
            ui.end_row();
            ui.label("z");
            ui.monospace(format!("{:9.3} mm", p.z));
            ui.label("");
            ui.label("");
            ui.end_row();
            for i in 0..3 {
                ui.label(format!("θ{}", i + 1));
                ui.monospace(format!("{:8.3}°", c.theta[i].to_degrees()));
                ui.label(format!("β{}", i + 1));
                let text = RichText::new(format!("{:7.2}°", beta[i])).monospace();
                ui.label(if ok[i] {
                    text.color(GREEN)
                } else {
                    text.color(RED).strong()
                });
                ui.end_row();
            }
        });
    ui.small(format!(
        "limits: β1, β2 ≤ {}°, β3 ≥ {}°",
        s.design.limits.beta12_max_deg, s.design.limits.beta3_min_deg
    ));
}

/// The field selector's entries.
pub fn field_choices() -> Vec<(FieldKind, String)> {
    let mut v = vec![
        (FieldKind::Pose(PoseField::Alpha), "σ(δα) tilt".to_string()),
        (FieldKind::Pose(PoseField::Phi), "σ(δφ) spin".to_string()),
        (
            FieldKind::Pose(PoseField::Position),
            "σ(Δr) position".to_string(),
        ),
    ];
    for k in 0..48 {
        v.push((
            FieldKind::Source(k),
            format!("μ of {}", sources::source_name(k)),
        ));
    }
    v
}

/// Nine log-scale tolerance sliders, the field selector, max σ against the bounds.
pub fn tolerances(ui: &mut egui::Ui, s: &mut AppState) {
    ui.spacing_mut().slider_width = 170.0;
    let upper = s.design.allocation.sigma_upper;
    let mut sigma = s.sigma;
    let mut changed = false;
    egui::Grid::new("tolerances").num_columns(3).show(ui, |ui| {
        for k in 0..N_KINDS {
            let inert = s.analysis.problem.inert[k];
            let name = if inert {
                format!("{} (inert)", KINDS[k])
            } else {
                KINDS[k].to_string()
            };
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
                        .max_decimals(4),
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
        s.design.allocation.sigma_alpha_max_urad,
        s.design.allocation.sigma_phi_max_urad,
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
    ui.label(format!("cost f = {:.4}", s.analysis.problem.cost(&s.sigma)));
    let mut field = s.field;
    egui::ComboBox::from_label("map on the ring")
        .selected_text(s.field.label())
        .height(300.0)
        .show_ui(ui, |ui| {
            for (k, label) in field_choices() {
                ui.selectable_value(&mut field, k, label);
            }
        });
    if field != s.field {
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
}

/// The GA on the worker: run / cancel, progress, convergence, result table, apply.
pub fn allocation(ui: &mut egui::Ui, s: &mut AppState) {
    ui.horizontal(|ui| {
        let label = ui.label("seed");
        ui.add(egui::DragValue::new(&mut s.ga_seed))
            .labelled_by(label.id);
        if ui.button("run GA").clicked() {
            let ctx = ui.ctx().clone();
            s.start_ga(s.ga_seed, move || ctx.request_repaint());
        }
        if ui
            .add_enabled(s.worker.running(), egui::Button::new("cancel"))
            .clicked()
        {
            s.worker.cancel();
        }
    });
    match &s.worker.status {
        WorkerStatus::Idle => {
            ui.label("population 50, 400 generations, crossover 0.4, mutation 0.04 (the article's Table 3)");
        }
        WorkerStatus::Running {
            generation,
            generations,
        } => {
            ui.add(
                egui::ProgressBar::new(*generation as f32 / *generations as f32)
                    .text(format!("generation {generation} / {generations}")),
            );
        }
        WorkerStatus::Cancelled { generation } => {
            ui.colored_label(AMBER, format!("cancelled after {generation} generations"));
        }
        WorkerStatus::Done => {
            ui.colored_label(GREEN, "done");
        }
        WorkerStatus::Failed(e) => {
            ui.colored_label(RED, e.clone());
        }
    }
    if !s.worker.convergence.is_empty() {
        let plot = Plot::new("convergence")
            .height(150.0)
            .x_axis_label("generation")
            .allow_scroll(false);
        match s.analysis.optimum.as_ref().map(|o| o.evaluation.cost) {
            // The gap to the certified optimum on a log axis: the early generations'
            // costs are orders of magnitude above the end, where the interest lies.
            Some(opt) if opt > 0.0 => {
                let pts: PlotPoints = s
                    .worker
                    .convergence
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
                let pts: PlotPoints = s.worker.convergence.iter().copied().collect();
                plot.y_axis_label("best cost")
                    .show(ui, |p| p.line(Line::new("GA best feasible cost", pts)));
            }
        }
    }
    let opt_cost = s.analysis.optimum.as_ref().map(|o| o.evaluation.cost);
    if let Some(sigma) = s.worker.result_for(s.design_rev) {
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
            s.apply_ga_result();
        }
    } else if let Some(c) = opt_cost {
        ui.label(format!("certified optimum cost {c:.4}"));
    }
}

/// Bar charts of the global indices (the article's figures 5–8), inert sources marked.
pub fn sensitivity(ui: &mut egui::Ui, s: &AppState) {
    let g = &s.analysis.indices;
    ui.label(format!(
        "global indices over the task section, grid {} ({} unreachable)",
        g.size, g.unreachable
    ));
    let chart = |ui: &mut egui::Ui,
                 id: &str,
                 title: &str,
                 range: std::ops::Range<usize>,
                 values: &[f64; 48]| {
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
        N_POSITION..48,
        &g.mu_alpha,
    );
    chart(
        ui,
        "mu_phi",
        "μ_φ spin (µrad per µm or µrad)",
        N_POSITION..48,
        &g.mu_phi,
    );
    chart(
        ui,
        "mu_r_orient",
        "μ_r of the orientation sources (µm per unit)",
        N_POSITION..48,
        &g.mu_r,
    );
    chart(
        ui,
        "mu_r_pos",
        "μ_r of the position sources (µm per unit)",
        0..N_POSITION,
        &g.mu_r,
    );
    let inert: Vec<&str> = (0..48)
        .filter(|k| g.inert[*k])
        .map(sources::source_name)
        .collect();
    ui.small(format!(
        "inert (no first-order effect anywhere): {}",
        inert.join(", ")
    ));
}

/// Colliding pairs now, and over a sweep of the task section.
pub fn interference(ui: &mut egui::Ui, s: &mut AppState) {
    ui.horizontal(|ui| {
        let label = ui.label("clearance");
        let mut c = s.clearance_mm;
        if ui
            .add(
                egui::DragValue::new(&mut c)
                    .range(0.0..=200.0)
                    .speed(0.5)
                    .suffix(" mm"),
            )
            .labelled_by(label.id)
            .changed()
        {
            s.set_clearance(c);
        }
        ui.small("links and struts (capsules) closer than this interfere");
    });
    if s.collisions.is_empty() {
        ui.colored_label(GREEN, "no interference between links and struts here");
    } else {
        for c in &s.collisions {
            ui.colored_label(
                RED,
                format!("{} <-> {}: {:.1} mm", c.names.0, c.names.1, c.distance_mm),
            );
        }
    }
    if ui.button("sweep the task section").clicked() {
        s.sweep_collisions();
    }
    if let Some(hits) = &s.sweep {
        if hits.is_empty() {
            ui.colored_label(GREEN, "sweep: no interference anywhere on the task section");
        } else {
            ui.colored_label(RED, format!("sweep: {} colliding nodes", hits.len()));
            egui::ScrollArea::vertical()
                .max_height(120.0)
                .show(ui, |ui| {
                    for h in hits.iter().take(200) {
                        ui.small(format!(
                            "ρ {:.1}, z {:.1}: {}",
                            h.rho,
                            h.z,
                            h.pairs
                                .iter()
                                .map(|(a, b)| format!("{a} <-> {b}"))
                                .collect::<Vec<_>>()
                                .join("; ")
                        ));
                    }
                });
        }
    }
}

/// The unit shown after a design field's value.
fn field_unit(name: &str) -> &'static str {
    if name.ends_with("_deg") {
        "°"
    } else if name.ends_with("_urad") {
        " µrad"
    } else if name.ends_with("sigma_upper") {
        " µm|µrad"
    } else if name.ends_with("_cost") {
        " (weight)"
    } else {
        " mm"
    }
}

/// The design's dimensions with validation next to the field; load, save, reset.
pub fn design(ui: &mut egui::Ui, s: &mut AppState) {
    let mut draft = s.editor.draft.clone();
    let err_field = s
        .editor
        .error
        .as_ref()
        .map(|(f, _)| f.clone())
        .unwrap_or_default();
    let mut edited = false;
    egui::Grid::new("design")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            let names = draft.fields();
            for (i, (name, _)) in names.iter().enumerate() {
                let label = ui.label(*name);
                let slot = field_mut(&mut draft, i);
                let mut v = *slot;
                if ui
                    .add(
                        egui::DragValue::new(&mut v)
                            .speed(0.5)
                            .max_decimals(4)
                            .suffix(field_unit(name)),
                    )
                    .labelled_by(label.id)
                    .changed()
                {
                    *slot = v;
                    edited = true;
                }
                ui.end_row();
                if err_field == *name
                    && let Some((_, msg)) = &s.editor.error
                {
                    ui.label("");
                    ui.colored_label(RED, msg);
                    ui.end_row();
                }
            }
        });
    if edited {
        s.editor.draft = draft;
        s.apply_draft();
    }
    if let Some((f, msg)) = &s.editor.error
        && f.is_empty()
    {
        ui.colored_label(RED, msg);
    }
    ui.horizontal(|ui| {
        let label = ui.label("file");
        ui.text_edit_singleline(&mut s.editor.path)
            .labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        if ui.button("load").clicked() {
            match crate::design::Design::from_file(std::path::Path::new(&s.editor.path)) {
                Ok(d) => {
                    s.editor.draft = d;
                    if s.apply_draft() {
                        s.editor.message = Some(format!("loaded {}", s.editor.path));
                    }
                }
                Err(e) => s.editor.message = Some(e.to_string()),
            }
        }
        if ui.button("save").clicked() {
            s.editor.message = Some(
                match crate::files::write_atomic(
                    std::path::Path::new(&s.editor.path),
                    s.design.to_toml_string().as_bytes(),
                ) {
                    Ok(()) => format!("saved {}", s.editor.path),
                    Err(e) => format!("could not save '{}': {e}", s.editor.path),
                },
            );
        }
        if ui.button("reset to default").clicked() {
            s.editor.draft = crate::design::Design::default();
            s.apply_draft();
        }
    });
    if let Some(m) = &s.editor.message {
        ui.small(m);
    }
}

/// Mutable access to the design's `i`-th numeric field, in [`crate::design::Design::fields`] order.
fn field_mut(d: &mut crate::design::Design, i: usize) -> &mut f64 {
    match i {
        0 => &mut d.chain12.active_length,
        1 => &mut d.chain12.strut_length,
        2 => &mut d.chain3.active_length,
        3 => &mut d.chain3.strut_length,
        4 => &mut d.chain3.pivot_height,
        5 => &mut d.platform.half_length,
        6 => &mut d.platform.attach_height,
        7 => &mut d.platform.attach_setback,
        8 => &mut d.platform.joint_spacing,
        9 => &mut d.task.rho_min,
        10 => &mut d.task.rho_max,
        11 => &mut d.task.z_min,
        12 => &mut d.task.z_max,
        13 => &mut d.limits.beta12_max_deg,
        14 => &mut d.limits.beta3_min_deg,
        15 => &mut d.allocation.sigma_alpha_max_urad,
        16 => &mut d.allocation.sigma_phi_max_urad,
        17 => &mut d.allocation.sigma_upper,
        18 => &mut d.allocation.length_cost,
        _ => &mut d.allocation.angle_cost,
    }
}

/// A percentage with as many digits as its size needs (0.001 % … 1000 %).
fn percent(p: f64) -> String {
    if p >= 10.0 {
        format!("{p:.0} %")
    } else {
        let digits = (1.0 - p.log10().floor()).clamp(0.0, 6.0) as usize;
        format!("{p:.digits$} %")
    }
}

#[cfg(test)]
mod tests {
    use super::percent;

    #[test]
    fn percentages_keep_two_significant_digits_below_ten() {
        assert_eq!(percent(1234.0), "1234 %");
        assert_eq!(percent(10.0), "10 %");
        assert_eq!(percent(9.6), "9.6 %");
        assert_eq!(percent(1.0), "1.0 %");
        assert_eq!(percent(0.1), "0.10 %");
        assert_eq!(percent(0.012), "0.012 %");
    }
}
