//! The Configuration panel: motor-angle or pose sliders, the live readout with the β
//! limits coloured, the play path across the task section.

use super::super::commands::Command;
use super::super::state::{AppState, ConfigStatus, DriveMode};
use super::panel::{AMBER, GREEN, RED};
use egui::RichText;

/// Motor angles / pose sliders, the readout, the play path.
pub fn configuration(
    ui: &mut egui::Ui,
    s: &AppState,
    names: &mut Names,
    cx: &mut super::panel::PanelContext,
) {
    ui.spacing_mut().slider_width = 230.0;
    ui.horizontal(|ui| {
        ui.label("drive by");
        let mut mode = s.config.mode;
        ui.selectable_value(&mut mode, DriveMode::Motors, "motor angles (FK)");
        ui.selectable_value(&mut mode, DriveMode::Pose, "pose (IK)");
        if mode != s.config.mode {
            cx.push(Command::SetDriveMode(mode));
        }
    });
    // The slider that moved (its response: a drag is one gesture).
    let mut moved: Option<egui::Response> = None;
    let mut track = |r: egui::Response| {
        if r.changed() {
            moved = Some(r);
        }
    };
    match s.config.mode {
        DriveMode::Motors => {
            let mut deg = s.config.motors_deg;
            for (i, d) in deg.iter_mut().enumerate() {
                track(
                    ui.add(
                        egui::Slider::new(d, 0.0..=360.0)
                            .text(format!("φ{} (°)", i + 1))
                            .custom_formatter(|v, _| format!("{v:.2}")),
                    ),
                );
            }
            if let Some(r) = moved.take() {
                cx.push_from(Command::SetMotors(deg), &r);
            }
        }
        DriveMode::Pose => {
            let t = s.design().task;
            let mut p = s.config.pose;
            track(
                ui.add(
                    egui::Slider::new(&mut p[0], 0.0..=360.0)
                        .text("θ0 (°)")
                        .custom_formatter(|v, _| format!("{v:.2}")),
                ),
            );
            let pad_r = 0.15 * (t.rho_max - t.rho_min);
            let pad_z = 0.25 * (t.z_max - t.z_min);
            track(
                ui.add(
                    egui::Slider::new(&mut p[1], (t.rho_min - pad_r).max(1.0)..=t.rho_max + pad_r)
                        .text("ρ (mm)")
                        .custom_formatter(|v, _| format!("{v:.2}")),
                ),
            );
            track(
                ui.add(
                    egui::Slider::new(&mut p[2], t.z_min - pad_z..=t.z_max + pad_z)
                        .text("z (mm)")
                        .custom_formatter(|v, _| format!("{v:.2}")),
                ),
            );
            if let Some(r) = moved.take() {
                cx.push_from(Command::SetPose(p), &r);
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
            cx.push(Command::TogglePlay);
        }
        let mut t = s.config.path_t;
        let r = ui.add(
            egui::Slider::new(&mut t, 0.0..=1.0)
                .text("path")
                .custom_formatter(|v, _| format!("{v:.3}")),
        );
        if r.changed() {
            cx.push_from(Command::SetPath(t), &r);
        }
    });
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
    calibrated(ui, s, cx);
    bookmarks(ui, s, names, cx);
}

/// With a calibrated machine (the Calibration panel's): the pose shown commanded through
/// it — the compensated motor angles beside the nominal ones, and where the calibrated
/// machine puts P with each.
fn calibrated(ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
    if s.calibrated_body().is_none() {
        return;
    }
    ui.separator();
    let mut through = s.calib.command_through;
    if ui
        .checkbox(&mut through, "command through the calibrated machine")
        .changed()
    {
        cx.push(Command::SetCommandThrough(through));
    }
    if !s.calib.command_through {
        return;
    }
    match s.compensation() {
        Some(Ok(c)) => {
            let miss = |p: [f64; 3]| {
                ((p[0] - c.target[0]).powi(2)
                    + (p[1] - c.target[1]).powi(2)
                    + (p[2] - c.target[2]).powi(2))
                .sqrt()
                    * 1e3
            };
            egui::Grid::new("compensation")
                .num_columns(3)
                .striped(true)
                .show(ui, |ui| {
                    ui.label("");
                    ui.label(RichText::new("nominal").strong());
                    ui.label(RichText::new("calibrated").strong());
                    ui.end_row();
                    for i in 0..3 {
                        ui.label(format!("φ{} command", i + 1));
                        ui.monospace(format!("{:10.5}°", c.nominal_deg[i]));
                        ui.monospace(format!(
                            "{:10.5}° ({:+.2} arcsec)",
                            c.compensated_deg[i],
                            (c.compensated_deg[i] - c.nominal_deg[i]) * 3600.0
                        ));
                        ui.end_row();
                    }
                    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                        ui.label(format!("P {axis} (mm)"));
                        ui.monospace(format!("{:10.5}", c.p_nominal[k]));
                        ui.monospace(format!("{:10.5}", c.p_compensated[k]));
                        ui.end_row();
                    }
                    ui.label("|P − target|");
                    ui.monospace(format!("{:.3} µm", miss(c.p_nominal)));
                    ui.monospace(format!("{:.4} µm", miss(c.p_compensated)));
                    ui.end_row();
                });
            ui.small(
                "P of the calibrated machine (exact model) at the nominal IK's angles and at the \
                 compensated ones; send the compensated angles to the motors.",
            );
        }
        Some(Err(e)) => {
            ui.colored_label(RED, format!("no compensation here: {e}"));
        }
        None => {}
    }
}

/// The Configuration panel's own text: the name box of "add current" and a bookmark's
/// name while it is typed.
#[derive(Debug, Default)]
pub struct Names {
    pub new_name: String,
    /// The bookmark being renamed: its index, its name when the typing began, the text.
    pub renaming: Option<(usize, String, String)>,
}

/// The review's named configurations: go to, rename, reorder, delete; add the one shown.
fn bookmarks(
    ui: &mut egui::Ui,
    s: &AppState,
    names: &mut Names,
    cx: &mut super::panel::PanelContext,
) {
    ui.separator();
    ui.strong("named configurations");
    let mut action: Option<(usize, &str)> = None;
    let mut rename: Option<(usize, String)> = None;
    let n = s.doc.configurations.len();
    // A name being typed whose bookmark is gone or renamed (an undo) is let go.
    if let Some((i, was, _)) = &names.renaming
        && s.doc.configurations.get(*i).is_none_or(|c| c.name != *was)
    {
        names.renaming = None;
    }
    for i in 0..n {
        let name = s.doc.configurations[i].name.clone();
        let shown = s.doc.current.as_deref() == Some(name.as_str());
        // While a name is being typed it lives in the panel's buffer; it becomes the new
        // name when the field loses focus.
        let editing = names.renaming.as_ref().filter(|(j, ..)| *j == i);
        let mut text = editing.map_or_else(|| name.clone(), |(.., t)| t.clone());
        ui.horizontal(|ui| {
            let label = ui.label(format!("#{}", i + 1));
            let edit = ui
                .add(
                    egui::TextEdit::singleline(&mut text)
                        .desired_width(130.0)
                        .id_salt(("configuration name", i)),
                )
                .labelled_by(label.id);
            if edit.lost_focus() {
                names.renaming = None;
                if text != name {
                    rename = Some((i, text.clone()));
                }
            } else if edit.has_focus() {
                names.renaming = Some((i, name.clone(), text.clone()));
            }
            if ui
                .selectable_label(shown, "go to")
                .on_hover_text(format!("go to {name}"))
                .clicked()
            {
                action = Some((i, "go"));
            }
            if ui.add_enabled(i > 0, egui::Button::new("up")).clicked() {
                action = Some((i, "up"));
            }
            if ui
                .add_enabled(i + 1 < n, egui::Button::new("down"))
                .clicked()
            {
                action = Some((i, "down"));
            }
            if ui.button("delete").clicked() {
                action = Some((i, "delete"));
            }
        });
    }
    if let Some((i, name)) = rename {
        cx.push(Command::RenameConfiguration(i, name));
    }
    match action {
        Some((i, "go")) => cx.push(Command::GotoConfiguration(i)),
        Some((i, "up")) => cx.push(Command::MoveConfiguration(i, true)),
        Some((i, "down")) => cx.push(Command::MoveConfiguration(i, false)),
        Some((i, "delete")) => cx.push(Command::DeleteConfiguration(i)),
        _ => {}
    }
    ui.horizontal(|ui| {
        let label = ui.label("name");
        ui.add(egui::TextEdit::singleline(&mut names.new_name).desired_width(130.0))
            .labelled_by(label.id);
        if ui.button("add current").clicked() {
            let name = std::mem::take(&mut names.new_name);
            let name = if name.trim().is_empty() {
                format!("configuration {}", s.doc.configurations.len() + 1)
            } else {
                name
            };
            cx.push(Command::AddConfiguration(name));
        }
    });
}

fn readout(ui: &mut egui::Ui, s: &AppState) {
    let c = &s.config.config;
    let p = c.pose.xyz();
    let beta = c.betas().map(f64::to_degrees);
    let ok = c.beta_ok(s.design());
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
        s.design().limits.beta12_max_deg,
        s.design().limits.beta3_min_deg
    ));
}

/// The Configuration tab.
#[derive(Default)]
pub struct ConfigurationPanel {
    names: Names,
}

impl super::panel::Panel for ConfigurationPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Configuration
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
        configuration(ui, s, &mut self.names, cx);
    }
}
