//! The Calibration panel (docs/model.md §12): the built machine's measurements (file box,
//! browse, drop a CSV on the window) or a simulated calibration of a random known machine;
//! the run on its worker with progress and cancel; rank, the unidentifiable parameters and
//! what each is confounded with, o1–o4, the residuals before and after as histograms, the
//! before/after maps on the ring; saving and loading the calibrated machine. A foreign
//! file's columns and units are mapped before it loads (and kept in the review); the
//! weights, the outlier rule (the poses set aside marked in the histogram and listed), the
//! prior, the held-out validation and the correlated pairs are shown with the fit. Files
//! are opened by the app (a command), not here.

use super::super::calibration::CalInput;
use super::super::commands::Command;
use super::super::dialog::DialogPurpose;
use super::super::state::AppState;
use super::super::task::Status;
use super::calibration_input;
use super::panel::{AMBER, GREEN, RED};
use crate::calibration::{N_PARAMS, param_names};
use crate::scene::FieldKind;
use egui::RichText;
use egui_plot::{Bar, BarChart, Plot};

/// Bins of the residual histograms.
const BINS: usize = 16;

/// The Calibration panel.
pub fn calibration(
    ui: &mut egui::Ui,
    s: &AppState,
    files: &mut Files,
    cx: &mut super::panel::PanelContext,
) {
    ui.label(RichText::new("Measurements of the built machine").strong());
    ui.horizontal(|ui| {
        let label = ui.label("CSV");
        ui.text_edit_singleline(&mut files.csv)
            .labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        if ui.button("load").clicked() {
            let path = std::path::PathBuf::from(&files.csv);
            cx.push(Command::LoadMeasurements(path));
        }
        if ui.button("browse…").clicked() {
            cx.push(Command::Dialog(DialogPurpose::Measurements));
        }
    });
    calibration_input::mapping(ui, s, cx);
    match &s.doc.calibration {
        Some(c) => {
            ui.small(format!(
                "{} poses from {} (saved in the review's [calibration])",
                c.rows().len(),
                c.measurements.display()
            ));
            calibration_input::read_as(ui, c);
            if ui
                .small_button("change the column mapping…")
                .on_hover_text("the file's header and first rows, and which column is which")
                .clicked()
            {
                cx.push(Command::RemapMeasurements);
            }
        }
        None => {
            ui.small(
                "No measurements: load a CSV (phi1_deg,phi2_deg,phi3_deg,x_mm,y_mm,z_mm, or an \
                 instrument's export: its columns are mapped before loading), drop one on the \
                 window, or simulate a calibration below.",
            );
        }
    }
    calibration_input::settings(ui, s, cx);
    calibration_input::held_out(ui, s, &mut files.held_out, cx);
    let idle = !s.tasks.calibrate.running();
    ui.add_enabled_ui(idle && s.doc.calibration.is_some(), |ui| {
        if ui.button("calibrate the measurements").clicked() {
            cx.push(Command::StartCalibration(false));
        }
    });
    ui.separator();
    ui.label(RichText::new("Before building: a simulated calibration").strong());
    let mut sim = s.calib.sim.clone();
    ui.horizontal(|ui| {
        let l = ui.label("poses");
        ui.add(egui::DragValue::new(&mut sim.poses).range(2..=10_000))
            .labelled_by(l.id);
        let l = ui.label("noise (µm)");
        ui.add(
            egui::DragValue::new(&mut sim.noise_um)
                .range(0.0..=100.0)
                .speed(0.01),
        )
        .labelled_by(l.id);
        let l = ui.label("seed");
        ui.add(egui::DragValue::new(&mut sim.seed))
            .labelled_by(l.id);
    });
    ui.horizontal(|ui| {
        let poses = sim.poses;
        let l = ui.label("gross errors (1 mm)");
        ui.add(egui::DragValue::new(&mut sim.outliers).range(0..=poses))
            .labelled_by(l.id)
            .on_hover_text("this many poses mis-measured by 1 mm, as a beam break would");
        let l = ui.label("held-out poses");
        ui.add(egui::DragValue::new(&mut sim.held_out).range(0..=10_000))
            .labelled_by(l.id)
            .on_hover_text("extra random poses measured and not fitted: the validation");
    });
    if sim != s.calib.sim {
        cx.push(Command::SetSimulation(sim));
    }
    ui.add_enabled_ui(idle, |ui| {
        if ui
            .button("simulate a calibration")
            .on_hover_text(
                "a random machine (±20 µm / µrad) measured at a ρ × z grid of poses, calibrated, \
                 and commanded through the calibration",
            )
            .clicked()
        {
            cx.push(Command::StartCalibration(true));
        }
    });
    status(ui, s, cx);
    if let Some(m) = &s.calib.message {
        ui.small(m);
    }
    if s.tasks.calibrate.dropped > 0 {
        ui.small(format!(
            "{} result(s) kept for the design they were computed for: the design changed \
             while they ran",
            s.tasks.calibrate.dropped
        ));
    }
    result(ui, s, cx);
    ui.separator();
    ui.label(RichText::new("The calibrated machine").strong());
    ui.horizontal(|ui| {
        let label = ui.label("TOML");
        ui.text_edit_singleline(&mut files.machine)
            .labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        ui.add_enabled_ui(s.current_run().is_some(), |ui| {
            if ui.button("save").clicked() {
                let path = std::path::PathBuf::from(&files.machine);
                cx.push(Command::SaveCalibration(path));
            }
            if ui.button("save as…").clicked() {
                cx.push(Command::Dialog(DialogPurpose::SaveCalibration));
            }
        });
        if ui.button("load…").clicked() {
            cx.push(Command::Dialog(DialogPurpose::LoadCalibration));
        }
    });
    if let Some((file, _)) = &s.calib.loaded
        && s.tasks.calibrate.latest().is_none()
    {
        ui.small(format!("loaded {file}"));
    }
    ui.add_enabled_ui(s.calibrated_body().is_some(), |ui| {
        let mut through = s.calib.command_through;
        if ui
            .checkbox(
                &mut through,
                "command the Configuration panel's pose through it",
            )
            .changed()
        {
            cx.push(Command::SetCommandThrough(through));
        }
    });
}

fn status(ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
    match s.tasks.calibrate.status.clone() {
        Status::Running((stage, fraction)) => {
            ui.horizontal(|ui| {
                ui.add(
                    egui::ProgressBar::new(fraction as f32)
                        .desired_width(220.0)
                        .text(format!("{stage} {:.0} %", 100.0 * fraction)),
                );
                if ui.button("cancel").clicked() {
                    cx.push(Command::CancelCalibration);
                }
            });
        }
        Status::Cancelled(_) => {
            ui.colored_label(AMBER, "calibration cancelled");
        }
        Status::Failed(e) => {
            ui.colored_label(RED, format!("calibration failed: {e}"));
        }
        Status::Idle | Status::Done | Status::Stale => {}
    }
}

fn result(ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
    // Borrowed, not cloned each frame: a click on the ring's before/after is applied after.
    let mut pick = None;
    // The design's run, else the last one (of another design: marked).
    let last = s.tasks.calibrate.latest().map(|(_, r)| r.as_ref());
    if let Some(r) = s.calibration_run().or(last) {
        // A run of measurements or settings since changed (or undone) is marked, not shown
        // as current.
        if r.design_rev != s.design_key() {
            ui.colored_label(
                AMBER,
                "the design changed since this run: calibrate again (undo brings it back)",
            );
        } else if let CalInput::Measured(c) = &r.input
            && s.doc.calibration.as_ref() != Some(c)
        {
            ui.colored_label(
                AMBER,
                "the measurements or how they are calibrated changed since this run: \
                 calibrate again",
            );
        }
        draw_result(ui, r, s.field(), &mut pick);
    }
    if let Some(after) = pick {
        cx.push(Command::SetField(FieldKind::Calibration { after }));
    }
}

fn draw_result(
    ui: &mut egui::Ui,
    r: &super::super::calibration::CalRun,
    field: FieldKind,
    pick: &mut Option<bool>,
) {
    let cal = r.cal();
    let study = &r.study;
    let names = param_names();
    ui.separator();
    ui.label(
        RichText::new(match &r.input {
            CalInput::Measured(c) => format!("Calibrated from {}", c.measurements.display()),
            CalInput::Simulated {
                seed,
                noise_um,
                poses,
                outliers,
                ..
            } => format!(
                "Simulated: seed {seed}, {poses} poses, noise {noise_um} µm{}",
                if *outliers > 0 {
                    format!(", {outliers} gross errors")
                } else {
                    String::new()
                }
            ),
        })
        .strong(),
    );
    let what = if r.truth.is_some() {
        "true machine"
    } else {
        "calibrated machine"
    };
    egui::Grid::new("calibration figures")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            let row = |ui: &mut egui::Ui, a: &str, b: String| {
                ui.label(a);
                ui.label(b);
                ui.end_row();
            };
            row(
                ui,
                "rank",
                format!(
                    "{} of {N_PARAMS} ({} unidentifiable)",
                    cal.rank,
                    cal.unidentifiable.len()
                ),
            );
            row(ui, "condition", format!("{:.3e}", cal.condition));
            row(
                ui,
                "o1 · o2",
                format!("{:.4e} · {:.4e}", cal.o[0], cal.o[1]),
            );
            row(
                ui,
                "o3 · o4",
                format!("{:.4e} · {:.4e}", cal.o[2], cal.o[3]),
            );
            row(
                ui,
                "residual (µm)",
                format!(
                    "rms {:.4}, max {:.4} (before: rms {:.3})",
                    cal.residual_rms,
                    cal.residual_max,
                    crate::calibration::ErrorSummary::of(&cal.residuals_before).rms_um
                ),
            );
            row(ui, "iterations", cal.iterations.to_string());
            row(
                ui,
                "weights",
                match cal.chi2_per_dof {
                    Some(c) if c.is_finite() => {
                        format!("by the stated uncertainties: χ²/dof {c:.3}")
                    }
                    Some(_) => "by the stated uncertainties (no spare row for χ²/dof)".into(),
                    None => "equal (the poses state no uncertainty)".into(),
                },
            );
            row(
                ui,
                "prior",
                match study.prior {
                    Some([um, urad]) => format!(
                        "{um} µm, {urad} µrad ({})",
                        if study.prior_chosen {
                            "chosen by 5-fold cross-validation"
                        } else {
                            "given"
                        }
                    ),
                    None => "none (the identifiable combinations only)".into(),
                },
            );
            row(
                ui,
                "outliers",
                if study.fit.rejected.is_empty() {
                    format!("none set aside of {} poses", study.fit.kept.len())
                } else {
                    format!(
                        "{} set aside (rows {}); the fit is of the other {}",
                        study.fit.rejected.len(),
                        (study.fit.rejected.iter())
                            .map(|x| x.row.to_string())
                            .collect::<Vec<_>>()
                            .join(", "),
                        study.fit.kept.len()
                    )
                },
            );
            if !r.planted.is_empty() {
                row(
                    ui,
                    "gross errors planted",
                    format!(
                        "rows {}",
                        (r.planted.iter())
                            .map(usize::to_string)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                );
            }
            if let Some(v) = &study.validation {
                row(
                    ui,
                    &format!("held out ({} poses), nominal", v.poses),
                    format!(
                        "rms {:.3}, max {:.3} µm",
                        v.nominal.rms_um, v.nominal.max_um
                    ),
                );
                row(
                    ui,
                    "held out, calibrated",
                    format!(
                        "rms {:.4}, max {:.4} µm",
                        v.calibrated.rms_um, v.calibrated.max_um
                    ),
                );
                row(
                    ui,
                    "improvement",
                    format!(
                        "{:.1} % (1 − calibrated / nominal rms)",
                        100.0 * v.improvement
                    ),
                );
            }
            if let Some(reg) = &cal.register {
                let t = reg.translation_mm;
                let w = reg.rotation_deg();
                row(
                    ui,
                    "measuring frame",
                    format!(
                        "[{:.4}, {:.4}, {:.4}] mm, [{:.5}, {:.5}, {:.5}]°",
                        t.x, t.y, t.z, w.x, w.y, w.z
                    ),
                );
            }
            row(
                ui,
                "|ΔP| nominal IK (µm)",
                format!("rms {:.3}, max {:.3}", r.before.rms_um, r.before.max_um),
            );
            row(
                ui,
                if r.truth.is_some() {
                    "|ΔP| compensated (µm)"
                } else {
                    "σ(P) compensated (µm)"
                },
                format!("rms {:.4}, max {:.4}", r.after.rms_um, r.after.max_um),
            );
        });
    ui.small(format!(
        "|ΔP| of the {what} over the ring's nodes × {} azimuths",
        super::super::calibration::AZIMUTHS
    ));
    ui.horizontal(|ui| {
        ui.label("ring:");
        for (after, text) in [(false, "before"), (true, "after")] {
            let on = field == FieldKind::Calibration { after };
            if ui.selectable_label(on, text).clicked() {
                *pick = Some(after);
            }
        }
    });
    ui.label("residual per pose (µm)");
    histogram(
        ui,
        "before",
        &cal.residuals_before,
        egui::Color32::from_rgb(200, 90, 40),
    );
    let rejected: Vec<f64> = study.fit.rejected.iter().map(|x| x.residual_um).collect();
    histogram_marked(ui, "after", &cal.residuals, &rejected);
    if !study.fit.rejected.is_empty() {
        egui::CollapsingHeader::new(format!(
            "set aside as outliers ({})",
            study.fit.rejected.len()
        ))
        .id_salt("rejected")
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("rejected table")
                .num_columns(3)
                .striped(true)
                .show(ui, |ui| {
                    ui.label(RichText::new("row").strong());
                    ui.label(RichText::new("id").strong());
                    ui.label(RichText::new("residual (µm)").strong());
                    ui.end_row();
                    for x in &study.fit.rejected {
                        ui.label(x.row.to_string());
                        ui.label(r.input.id(x.row));
                        ui.colored_label(RED, format!("{:.3}", x.residual_um));
                        ui.end_row();
                    }
                });
            ui.small("each against the model fitted without it");
        });
    }
    egui::CollapsingHeader::new(format!(
        "correlated pairs, |ρ| > {} ({})",
        crate::calibration::study::CORRELATED,
        study.correlated.len()
    ))
    .id_salt("correlated")
    .show(ui, |ui| {
        if study.correlated.is_empty() {
            ui.small("the poses tell every identified value apart");
        }
        egui::Grid::new("correlated table")
            .num_columns(3)
            .striped(true)
            .show(ui, |ui| {
                for (a, b, rho) in &study.correlated {
                    ui.label(&names[*a]);
                    ui.label(&names[*b]);
                    ui.label(format!("ρ = {rho:+.3}"));
                    ui.end_row();
                }
            });
    });
    egui::CollapsingHeader::new(format!("identified ({})", cal.identified.len()))
        .id_salt("identified")
        .show(ui, |ui| {
            egui::Grid::new("identified table")
                .num_columns(3)
                .striped(true)
                .show(ui, |ui| {
                    ui.label(RichText::new("parameter").strong());
                    ui.label(RichText::new("value").strong());
                    ui.label(RichText::new("std").strong());
                    ui.end_row();
                    for (k, v, sd) in &cal.identified {
                        ui.label(&names[*k]);
                        ui.label(format!("{v:.4}"));
                        ui.label(if sd.is_finite() {
                            format!("{sd:.3e}")
                        } else {
                            "— (no spare row)".into()
                        });
                        ui.end_row();
                    }
                });
        });
    egui::CollapsingHeader::new(format!("unidentifiable ({})", cal.unidentifiable.len()))
        .id_salt("unidentifiable")
        .default_open(true)
        .show(ui, |ui| {
            for (k, combo) in &cal.unidentifiable {
                ui.label(format!(
                    "{}  =  {}",
                    names[*k],
                    crate::calibration::combination(combo)
                ));
            }
        });
}

/// A histogram of the kept poses' residuals on their own scale, those set aside as
/// outliers in red: in their bin, or as one bar past the axis' end (their values listed).
fn histogram_marked(ui: &mut egui::Ui, name: &str, v: &[f64], marked: &[f64]) {
    let m = crate::calibration::residual_bins_marked(v, marked, BINS);
    let kept: Vec<Bar> = (m.bins.iter())
        .map(|(centre, width, c, _)| Bar::new(*centre, *c as f64).width(width * 0.9))
        .collect();
    let mut set_aside: Vec<Bar> = (m.bins.iter())
        .filter(|b| b.3 > 0)
        .map(|(centre, width, c, k)| {
            Bar::new(*centre, *k as f64)
                .base_offset(*c as f64)
                .width(width * 0.9)
        })
        .collect();
    if m.beyond > 0
        && let Some(last) = m.bins.last()
    {
        set_aside.push(Bar::new(last.0 + 2.0 * last.1, m.beyond as f64).width(last.1 * 0.9));
    }
    Plot::new(format!("residuals {name}"))
        .height(90.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .x_axis_label(format!("{name} (µm)"))
        .show(ui, |p| {
            p.bar_chart(BarChart::new(name.to_string(), kept).color(GREEN));
            if !set_aside.is_empty() {
                p.bar_chart(BarChart::new("set aside", set_aside).color(RED));
            }
        });
    if m.beyond > 0 {
        let (lo, hi) = m.beyond_range;
        ui.small(format!(
            "red: set aside as outliers; the bar past the axis' end stands for {} pose(s) of \
             {lo:.3}–{hi:.3} µm",
            m.beyond
        ));
    }
}

/// A histogram of per-pose residuals.
fn histogram(ui: &mut egui::Ui, name: &str, v: &[f64], color: egui::Color32) {
    let bars: Vec<Bar> = crate::calibration::residual_bins(v, BINS)
        .into_iter()
        .map(|(centre, width, c)| Bar::new(centre, c as f64).width(width * 0.9))
        .collect();
    Plot::new(format!("residuals {name}"))
        .height(90.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .x_axis_label(format!("{name} (µm)"))
        .show(ui, |p| {
            p.bar_chart(BarChart::new(name.to_string(), bars).color(color));
        });
}

/// The Calibration panel's file boxes: the measurements CSV and the calibrated machine.
#[derive(Debug)]
pub struct Files {
    pub csv: String,
    pub machine: String,
    pub held_out: String,
}

impl Default for Files {
    fn default() -> Self {
        Self {
            csv: "measurements.csv".into(),
            machine: "calibration.toml".into(),
            held_out: "held-out.csv".into(),
        }
    }
}

/// The Calibration tab.
#[derive(Default)]
pub struct CalibrationPanel {
    files: Files,
}

impl super::panel::Panel for CalibrationPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Calibration
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
        calibration(ui, s, &mut self.files, cx);
    }
}
