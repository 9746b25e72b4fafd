//! The Calibration panel's measurements and how they are calibrated (docs/model.md §12): a
//! foreign file's column mapping and units before it loads, how a loaded file was read and
//! its weights, the register / outlier rule / prior settings, the held-out measurements.

use super::super::commands::Command;
use super::super::dialog::DialogPurpose;
use super::super::state::AppState;
use super::panel::AMBER;
use egui::RichText;

/// A labelled choice of a unit in the mapping's grid (one row).
fn unit_choice<U: Copy + PartialEq>(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut U,
    choices: &[U],
    name: fn(U) -> &'static str,
) {
    let l = ui.label(label);
    egui::ComboBox::from_id_salt(("mapping unit", label))
        .selected_text(name(*value))
        .show_ui(ui, |ui| {
            for u in choices {
                ui.selectable_value(value, *u, name(*u));
            }
        })
        .response
        .labelled_by(l.id);
    ui.end_row();
}

/// How the loaded file was read: its columns (where foreign), units, ignored columns,
/// weights.
pub(super) fn read_as(ui: &mut egui::Ui, c: &crate::review::ReviewCalibration) {
    let l = &c.layout;
    if !l.columns.is_empty() {
        ui.small(format!(
            "columns: {}",
            (l.columns.iter())
                .map(|(r, n)| format!("{} ← {n}", r.key()))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    ui.small(format!(
        "x, y, z in {}, angles in {}",
        l.length_unit.name(),
        l.angle_unit.name()
    ));
    if !c.data.ignored_columns.is_empty() {
        ui.small(format!(
            "ignored columns: {}",
            c.data.ignored_columns.join(", ")
        ));
    }
    let u: Vec<f64> = (c.rows().iter()).filter_map(|m| m.u_um).flatten().collect();
    if u.is_empty() {
        ui.small("weights: equal (the file states no uncertainty)");
    } else {
        let (lo, hi) = u
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
        ui.small(format!(
            "weights: 1/u² by the stated uncertainties, u from {lo:.3} to {hi:.3} µm"
        ));
    }
}

/// The column mapping of a foreign file, before it is loaded: its header and first rows,
/// a column for each role, the units.
pub(super) fn mapping(ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
    use crate::calibration::io::{AngleUnit, LengthUnit, Role};
    let Some(shown) = &s.calib.mapping else {
        return;
    };
    // The mapping being chosen, edited here and set by a command when it changes.
    let mut m = shown.clone();
    let mut close = false;
    egui::Frame::group(ui.style()).show(ui, |ui| {
        let name = (m.path.file_name()).map_or_else(
            || m.path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        ui.label(RichText::new(format!("Columns of {name}")).strong())
            .on_hover_text(m.path.display().to_string());
        if !m.message.is_empty() {
            ui.colored_label(AMBER, &m.message);
        }
        egui::ScrollArea::horizontal()
            .id_salt("mapping preview")
            .show(ui, |ui| {
                egui::Grid::new("mapping preview grid")
                    .striped(true)
                    .show(ui, |ui| {
                        for c in &m.preview.columns {
                            ui.label(RichText::new(c).strong());
                        }
                        ui.end_row();
                        for r in &m.preview.rows {
                            for f in r {
                                ui.label(RichText::new(f).small());
                            }
                            ui.end_row();
                        }
                    });
            });
        let optional = [Role::U, Role::Id];
        egui::Grid::new("mapping roles")
            .num_columns(2)
            .show(ui, |ui| {
                for role in Role::ALL
                    .iter()
                    .filter(|r| !matches!(r, Role::Ux | Role::Uy | Role::Uz))
                {
                    let label = ui.label(role.column());
                    let current = m.layout.name(*role).to_string();
                    let present = m.preview.columns.contains(&current);
                    let shown = if present {
                        current.clone()
                    } else {
                        "—".into()
                    };
                    egui::ComboBox::from_id_salt(("mapping", role.key()))
                        .selected_text(shown)
                        .show_ui(ui, |ui| {
                            if optional.contains(role)
                                && ui.selectable_label(!present, "—").clicked()
                            {
                                // Not in the file: the contract's name, which it lacks.
                                m.layout.columns.remove(role);
                            }
                            for c in &m.preview.columns {
                                if ui.selectable_label(*c == current, c).clicked() {
                                    if c == role.column() {
                                        m.layout.columns.remove(role);
                                    } else {
                                        m.layout.columns.insert(*role, c.clone());
                                    }
                                }
                            }
                        })
                        .response
                        .labelled_by(label.id);
                    ui.end_row();
                }
                unit_choice(
                    ui,
                    "x, y, z in",
                    &mut m.layout.length_unit,
                    &[LengthUnit::Mm, LengthUnit::M, LengthUnit::In],
                    LengthUnit::name,
                );
                unit_choice(
                    ui,
                    "angles in",
                    &mut m.layout.angle_unit,
                    &[AngleUnit::Deg, AngleUnit::Rad],
                    AngleUnit::name,
                );
            });
        ui.horizontal(|ui| {
            let ready = m.layout.covers(&m.preview.columns);
            if ui
                .add_enabled(ready, egui::Button::new("load with these columns"))
                .on_disabled_hover_text("map each of the six columns first")
                .clicked()
            {
                cx.push(Command::LoadMeasurementsAs(
                    m.path.clone(),
                    m.layout.clone(),
                ));
            }
            if ui.button("cancel").clicked() {
                close = true;
            }
        });
        ui.small("kept in the review's [calibration] (columns, length_unit, angle_unit)");
    });
    if close {
        cx.push(Command::CloseMapping);
    } else if m.layout != shown.layout {
        cx.push(Command::SetMapping(m.layout));
    }
}

/// How to calibrate: the measuring frame, the outlier rule, the prior (an undoable edit
/// of the review's `[calibration]` once measurements are loaded).
pub(super) fn settings(ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
    use crate::calibration::Prior;
    let mut set = s.cal_settings();
    let before = set;
    ui.horizontal(|ui| {
        ui.checkbox(&mut set.register, "register the measuring frame");
        ui.checkbox(&mut set.robust, "set outliers aside")
            .on_hover_text(
                "the pose with the largest standardised residual is set aside while it exceeds 5× \
                 the others' robust scale (at most 20 % of the poses), and the fit redone",
            );
    });
    ui.horizontal(|ui| {
        ui.label("prior");
        let is_given = matches!(set.prior, Prior::Given(_));
        if ui
            .selectable_label(set.prior == Prior::None, "none")
            .clicked()
        {
            set.prior = Prior::None;
        }
        if ui.selectable_label(is_given, "given").clicked() && !is_given {
            set.prior = Prior::Given([10.0, 10.0]);
        }
        if ui
            .selectable_label(set.prior == Prior::Auto, "auto")
            .on_hover_text("the scale chosen by 5-fold cross-validation over 0.1 … 1000")
            .clicked()
        {
            set.prior = Prior::Auto;
        }
        if let Prior::Given([um, urad]) = &mut set.prior {
            ui.add(
                egui::DragValue::new(um)
                    .range(0.001..=1e6)
                    .speed(0.1)
                    .update_while_editing(false)
                    .suffix(" µm"),
            );
            ui.add(
                egui::DragValue::new(urad)
                    .range(0.001..=1e6)
                    .speed(0.1)
                    .update_while_editing(false)
                    .suffix(" µrad"),
            );
        }
    });
    if set != before {
        cx.push(Command::SetCalSettings(set));
    }
}

/// The held-out measurements the calibration is validated against.
pub(super) fn held_out(
    ui: &mut egui::Ui,
    s: &AppState,
    file: &mut String,
    cx: &mut super::panel::PanelContext,
) {
    let Some(c) = &s.doc.calibration else {
        return;
    };
    ui.horizontal(|ui| {
        let label = ui.label("held-out CSV");
        ui.text_edit_singleline(file).labelled_by(label.id);
        if ui.button("load held-out").clicked() {
            let path = std::path::PathBuf::from(file.as_str());
            cx.push(Command::LoadHeldOut(path));
        }
        if ui.button("browse…").clicked() {
            cx.push(Command::Dialog(DialogPurpose::HeldOut));
        }
    });
    let shown = match (&c.validate, &c.held) {
        (Some(v), Some(h)) => Some(format!(
            "{} held-out poses from {}: not fitted, the calibration validated against them",
            h.rows.len(),
            v.display()
        )),
        _ => None,
    };
    if let Some(text) = shown {
        ui.horizontal(|ui| {
            ui.small(text);
            if ui.small_button("clear").clicked() {
                cx.push(Command::ClearHeldOut);
            }
        });
    }
}
