//! The Design panel: every dimension from the design's field table, validated as it is
//! edited, with the message next to the field it names; load, save, reset.

use super::super::state::AppState;
use super::RED;
use crate::design::FIELDS;

/// The suffix shown after a value of a field's unit.
fn unit_suffix(unit: &str) -> &'static str {
    match unit {
        "deg" => "°",
        "urad" => " µrad",
        "um|urad" => " µm|µrad",
        "" => " (weight)",
        _ => " mm",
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
            for (i, spec) in FIELDS.iter().enumerate() {
                let name = spec.name;
                let label = ui.label(name);
                let Some(slot) = draft.field_mut(i) else {
                    continue;
                };
                let mut v = *slot;
                if ui
                    .add(
                        egui::DragValue::new(&mut v)
                            .speed(0.5)
                            .max_decimals(4)
                            .suffix(unit_suffix(spec.unit)),
                    )
                    .labelled_by(label.id)
                    .changed()
                {
                    *slot = v;
                    edited = true;
                }
                ui.end_row();
                if err_field == name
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
            s.load_design_file();
        }
        if ui.button("save").clicked() {
            s.save_design_file();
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
