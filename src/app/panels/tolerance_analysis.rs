//! The Tolerances panel's analyses (docs/model.md §7–§8): the contributor chart at the
//! worst node (live with the sliders), the worst-case stack beside ±3σ RSS at the review's
//! Cp, the error ellipsoid and tilt cone, and Monte Carlo on its worker with histograms and
//! the yield per node. Inert kinds are marked wherever a kind is listed.

use super::super::commands::Command;
use super::super::state::AppState;
use super::super::task::Status;
use super::panel::{AMBER, GREEN, RED};
use crate::analysis::contributions::Shares;
use crate::analysis::distributions::Distribution;
use crate::analysis::montecarlo::{Histogram, MAX_SAMPLES};
use crate::analysis::sensitivity::N_KINDS;
use crate::error_model::sources::KINDS;
use crate::scene::FieldKind;
use egui::{Color32, RichText};
use egui_plot::{Bar, BarChart, Line, Plot, PlotPoints, VLine};

/// A kind's name, marked when it is inert for the design.
fn kind_name(s: &AppState, k: usize) -> String {
    crate::error_model::sources::listed(KINDS[k], s.analysis.problem.inert[k])
}

/// The kinds by share, largest first.
fn sorted(shares: &Shares) -> Vec<usize> {
    let mut order: Vec<usize> = (0..N_KINDS).collect();
    order.sort_by(|a, b| shares.at_worst[*b].total_cmp(&shares.at_worst[*a]));
    order
}

/// The shares at the worst node as text, largest first (what the chart shows).
pub fn shares_line(s: &AppState, shares: &Shares) -> String {
    sorted(shares)
        .iter()
        .take(4)
        .map(|k| format!("{} {:.1} %", KINDS[*k], 100.0 * shares.at_worst[*k]))
        .collect::<Vec<_>>()
        .join(" · ")
        + if s.analysis.problem.inert.iter().any(|i| *i) {
            " (inert kinds: 0 %)"
        } else {
            ""
        }
}

fn share_chart(ui: &mut egui::Ui, s: &AppState, what: &str, shares: &Shares) {
    ui.label(format!(
        "{what}: worst node ρ = {:.1} mm, z = {:.1} mm, σ = {:.3} µrad",
        shares.worst_rho_mm, shares.worst_z_mm, shares.worst_sigma
    ));
    share_bars(ui, s, what, shares);
    ui.small(shares_line(s, shares));
}

/// The bars' axis runs to this share (%), leaving room for the labels at the bars' ends.
const SHARE_AXIS_MAX: f64 = 125.0;

/// The shares at the worst node as horizontal bars, largest first, each labelled at its end
/// with the kind and its share, grid lines every 25 %, the axis below; a row's kind and
/// share on hover, and all of them for a screen reader. Drawn with the painter: a slider
/// being dragged redraws it every frame, and a plot widget's layout, grid and tessellation
/// cost a software rasteriser several times as much for the same picture.
fn share_bars(ui: &mut egui::Ui, s: &AppState, what: &str, shares: &Shares) {
    use egui::{Align2, FontId, Rect, Sense, Stroke, StrokeKind, pos2, vec2};
    let order = sorted(shares);
    let names: Vec<String> = order.iter().map(|k| kind_name(s, *k)).collect();
    let size = vec2(ui.available_width(), 170.0);
    let (rect, response) = ui.allocate_exact_size(size, Sense::hover());
    let described: Vec<String> = order
        .iter()
        .zip(&names)
        .map(|(k, name)| format!("{name} {:.1} %", 100.0 * shares.at_worst[*k]))
        .collect();
    response.widget_info(|| {
        egui::WidgetInfo::labeled(
            egui::Role::Figure,
            true,
            format!("{what} shares: {}", described.join(", ")),
        )
    });
    if !ui.is_rect_visible(rect) {
        return;
    }
    let painter = ui.painter_at(rect);
    let line = Color32::from_gray(200);
    let text = ui_text_color();
    // The bars' area, with the axis's ticks and title below it.
    let area = Rect::from_min_max(
        rect.min + vec2(20.0, 2.0),
        pos2(rect.max.x - 2.0, rect.max.y - 34.0),
    );
    let x_of = |v: f64| area.left() + (v / SHARE_AXIS_MAX) as f32 * area.width();
    for tick in [0.0, 25.0, 50.0, 75.0, 100.0, 125.0] {
        let x = x_of(tick);
        let color = if tick == 0.0 || tick == 100.0 {
            Color32::from_gray(120)
        } else {
            line
        };
        painter.vline(x, area.y_range(), Stroke::new(1.0, color));
        if tick <= 100.0 {
            painter.text(
                pos2(x, area.bottom() + 3.0),
                Align2::CENTER_TOP,
                format!("{tick:.0}"),
                FontId::proportional(11.0),
                text,
            );
        }
    }
    painter.rect_stroke(area, 0.0, Stroke::new(1.0, line), StrokeKind::Inside);
    painter.text(
        pos2(area.center().x, rect.bottom()),
        Align2::CENTER_BOTTOM,
        "share of the variance at the worst node (%)",
        FontId::proportional(12.0),
        text,
    );
    let pitch = area.height() / N_KINDS as f32;
    for (i, k) in order.iter().enumerate() {
        let v = 100.0 * shares.at_worst[*k];
        let y = area.top() + (i as f32 + 0.5) * pitch;
        let fill = if s.analysis.problem.inert[*k] {
            Color32::from_gray(170)
        } else {
            Color32::from_rgb(60, 110, 200)
        };
        let bar = Rect::from_min_max(
            pos2(x_of(0.0), y - 0.35 * pitch),
            pos2(x_of(v.clamp(0.0, SHARE_AXIS_MAX)), y + 0.35 * pitch),
        );
        painter.rect_filled(bar, 0.0, fill);
        painter.text(
            pos2(x_of(v.clamp(0.0, 100.0) + 1.5), y),
            Align2::LEFT_CENTER,
            &described[i],
            FontId::proportional(11.0),
            text,
        );
    }
    if let Some(p) = response.hover_pos() {
        let row = ((p.y - area.top()) / pitch).floor();
        if (0.0..N_KINDS as f32).contains(&row) {
            response.on_hover_text_at_pointer(&described[row as usize]);
        }
    }
}

fn ui_text_color() -> Color32 {
    Color32::from_gray(40)
}

/// The contributor chart, the stacks and the Cp setting.
pub fn contributions(ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
    ui.horizontal(|ui| {
        let label = ui.label("process capability Cp");
        let mut cp = s.doc.cp.unwrap_or(1.0);
        let r = ui
            .add(
                egui::DragValue::new(&mut cp)
                    .range(0.1..=10.0)
                    .speed(0.01)
                    .update_while_editing(false)
                    .fixed_decimals(2),
            )
            .labelled_by(label.id);
        if r.changed() {
            cx.push_from(Command::SetCp(Some(cp)), &r);
        }
        ui.small("(drawing tolerance ±3·Cp·σ)");
    });
    let mut mark = s.controls.mark_worst;
    if ui
        .checkbox(
            &mut mark,
            "mark the worst node of σ(δα) on the section plane",
        )
        .changed()
    {
        cx.push(Command::SetMarkWorst(mark));
    }
    let Some(c) = s.derived.contributions.clone() else {
        ui.colored_label(RED, "no node of the task section is reachable");
        return;
    };
    share_chart(ui, s, "σ(δα) tilt", &c.alpha);
    share_chart(ui, s, "σ(δφ) spin", &c.phi);
    let cp = s.doc.cp.unwrap_or(1.0);
    egui::Grid::new("stacks")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            ui.strong("max over the grid");
            ui.strong("worst case Σ μ T");
            ui.strong("±3σ RSS");
            ui.end_row();
            for (what, wc, rss) in [
                ("δα tilt", c.worst_case_alpha, c.rss3_alpha),
                ("δφ spin", c.worst_case_phi, c.rss3_phi),
            ] {
                ui.label(what);
                ui.monospace(format!("{wc:.2} µrad"));
                ui.monospace(format!("{rss:.2} µrad"));
                ui.end_row();
            }
        });
    ui.small(format!(
        "T = ±3·Cp·σ at Cp = {cp:.2}; the stack puts every source at its limit in the worst \
         direction, the RSS adds them in quadrature (grid {})",
        c.size
    ));
}

/// The error ellipsoid and tilt cone at the configuration drawn.
pub fn glyphs(ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
    let mut g = s.controls.glyphs;
    ui.checkbox(
        &mut g.show,
        "show the 3σ position ellipsoid and tilt cone at P",
    );
    ui.horizontal(|ui| {
        let label = ui.label("magnification ×");
        ui.add(
            egui::DragValue::new(&mut g.magnification)
                .range(1.0..=1e6)
                .speed(10.0),
        )
        .labelled_by(label.id);
        ui.small(format!(
            "(cone ×{:.0})",
            crate::scene::CONE_FACTOR * g.magnification
        ));
    });
    ui.horizontal(|ui| {
        let label = ui.label("σ of the position-only sources");
        ui.add(
            egui::Slider::new(&mut g.position_sigma, 0.0..=50.0)
                .suffix(" µm / µrad")
                .fixed_decimals(1),
        )
        .labelled_by(label.id);
    });
    if g != s.controls.glyphs {
        cx.push(Command::SetGlyphs(g));
    }
    match s.error_at() {
        Some(e) => {
            let a = e.ellipsoid.axes_um;
            ui.label(format!(
                "3σ position ellipsoid: {:.2} × {:.2} × {:.2} µm",
                a[0], a[1], a[2]
            ));
            ui.label(format!(
                "3σ(δα) tilt {:.2} µrad, 3σ(δφ) spin {:.2} µrad at this configuration",
                3.0 * e.tilt_sigma_urad,
                3.0 * e.spin_sigma_urad
            ));
        }
        None => {
            ui.colored_label(AMBER, "no error maps at this configuration (singular)");
        }
    }
}

fn histogram(
    ui: &mut egui::Ui,
    id: &str,
    title: &str,
    h: &Histogram,
    samples: usize,
    bounds: &[f64],
) {
    ui.label(format!(
        "{title} at ρ = {:.1} mm, z = {:.1} mm (first-order σ {:.3} µrad; {} samples outside the bins)",
        h.rho_mm,
        h.z_mm,
        h.sigma,
        h.below + h.above
    ));
    let w = h.width();
    let n = samples.max(1) as f64;
    let bars: Vec<Bar> = (0..h.counts.len())
        .map(|i| {
            Bar::new(h.centre(i), h.counts[i] as f64 / (n * w))
                .width(w)
                .fill(Color32::from_rgb(120, 150, 210))
        })
        .collect();
    let density: PlotPoints = (0..h.density.len())
        .map(|i| [h.centre(i), h.density[i]])
        .collect();
    Plot::new(id)
        .height(140.0)
        .allow_scroll(false)
        .allow_drag(false)
        .x_axis_label("µrad")
        .y_axis_label("density (1/µrad)")
        .show(ui, |p| {
            p.bar_chart(BarChart::new(format!("{title} samples"), bars));
            p.line(
                Line::new("first-order normal density", density)
                    .color(Color32::from_rgb(200, 60, 40))
                    .width(2.0),
            );
            for b in bounds {
                p.vline(
                    VLine::new("bound 3[σ]", *b)
                        .color(Color32::from_rgb(30, 140, 60))
                        .width(1.5),
                );
            }
        });
}

/// Monte Carlo: settings, run and cancel on the worker, results.
pub fn montecarlo(ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
    let (mut samples, mut seed) = (s.controls.mc_samples, s.controls.mc_seed);
    ui.horizontal(|ui| {
        let label = ui.label("samples");
        ui.add(
            egui::DragValue::new(&mut samples)
                .range(2..=MAX_SAMPLES.min(200_000))
                .speed(50),
        )
        .labelled_by(label.id);
        let label = ui.label("seed");
        ui.add(egui::DragValue::new(&mut seed))
            .labelled_by(label.id);
    });
    if (samples, seed) != (s.controls.mc_samples, s.controls.mc_seed) {
        cx.push(Command::SetMonteCarlo { samples, seed });
    }
    egui::CollapsingHeader::new("distribution per kind")
        .default_open(false)
        .show(ui, |ui| {
            egui::Grid::new("distributions")
                .num_columns(2)
                .show(ui, |ui| {
                    for k in 0..N_KINDS {
                        ui.label(kind_name(s, k));
                        let current = s.doc.distribution[k].unwrap_or(Distribution::Normal);
                        let mut chosen = current;
                        egui::ComboBox::from_id_salt(("distribution", k))
                            .selected_text(current.name())
                            .show_ui(ui, |ui| {
                                for d in Distribution::ALL {
                                    ui.selectable_value(&mut chosen, d, d.name());
                                }
                            });
                        if chosen != current {
                            let d = (chosen != Distribution::Normal).then_some(chosen);
                            cx.push(Command::SetDistribution(k, d));
                        }
                        ui.end_row();
                    }
                });
        });
    ui.horizontal(|ui| {
        if ui
            .add_enabled(!s.recomputing(), egui::Button::new("run Monte Carlo"))
            .clicked()
        {
            cx.push(Command::StartMonteCarlo);
        }
        if ui
            .add_enabled(
                s.tasks.mc.running(),
                egui::Button::new("cancel Monte Carlo"),
            )
            .clicked()
        {
            cx.push(Command::CancelMonteCarlo);
        }
    });
    match &s.tasks.mc.status {
        Status::Running((done, samples)) => {
            ui.add(
                egui::ProgressBar::new(*done as f32 / (*samples).max(1) as f32)
                    .text(format!("{done} / {samples} samples")),
            );
        }
        Status::Cancelled(_) => {
            ui.colored_label(AMBER, "Monte Carlo cancelled");
        }
        Status::Failed(e) => {
            ui.colored_label(RED, e.clone());
        }
        Status::Idle | Status::Done | Status::Stale => {}
    }
    let Some(r) = s.montecarlo().cloned() else {
        if s.tasks.mc.latest().is_some() {
            ui.small("the last result was for another design, tolerance set or settings");
        }
        return;
    };
    ui.colored_label(
        if r.ok { GREEN } else { RED },
        format!(
            "max σ(δα) {:.3} (first order {:.3}), max σ(δφ) {:.3} (first order {:.3}) µrad: {}",
            r.empirical_max_sigma_alpha,
            r.predicted_max_sigma_alpha,
            r.empirical_max_sigma_phi,
            r.predicted_max_sigma_phi,
            if r.ok {
                "within the bounds"
            } else {
                "BEYOND the bounds"
            }
        ),
    );
    ui.label(
        RichText::new(format!(
            "yield: worst node {:.3} %, mean {:.3} %, {:.0} PPM out",
            100.0 * r.yield_worst,
            100.0 * r.yield_mean,
            r.ppm_out
        ))
        .strong(),
    );
    if ui
        .add_enabled(
            s.field() != FieldKind::Yield,
            egui::Button::new("show the yield on the ring"),
        )
        .clicked()
    {
        cx.push(Command::SetField(FieldKind::Yield));
    }
    let ba = 3.0 * r.bound_alpha;
    let bp = 3.0 * r.bound_phi;
    histogram(
        ui,
        "hist alpha",
        "|δα|",
        &r.histogram_alpha,
        r.samples,
        &[ba],
    );
    histogram(
        ui,
        "hist phi",
        "θ_z",
        &r.histogram_phi,
        r.samples,
        &[-bp, bp],
    );
}
