//! The Export panel: the viewport as PNG, the indices and the tolerances as CSV (written
//! by the state, atomically).

use super::super::commands::Command;
use super::super::dialog::DialogPurpose;
use super::super::state::AppState;

/// The export buttons; the context says whether there is a 3D view to save. The review's
/// file is shown, not edited: it changes only through File ▸ Open, Save As and a drop.
pub fn export(
    ui: &mut egui::Ui,
    s: &AppState,
    boxes: &mut Boxes,
    cx: &mut super::panel::PanelContext,
) {
    ui.strong("review");
    ui.horizontal(|ui| {
        let label = ui.label("review name");
        // The name follows each keystroke (so a save or a close never misses what was
        // typed); the typing is one gesture, one undo step, until the field loses focus.
        let mut text = s.doc.name.clone();
        let edit = ui.text_edit_singleline(&mut text).labelled_by(label.id);
        if edit.changed() {
            cx.push_typed(Command::SetName(text), &edit);
        }
    });
    ui.horizontal(|ui| {
        ui.label("review file");
        match &cx.review_file {
            Some(f) => ui.monospace(f),
            None => ui.weak("not saved yet"),
        };
    });
    ui.horizontal(|ui| {
        if ui.button("open review…").clicked() {
            cx.push(Command::OpenReview);
        }
        if ui.button("save review").clicked() {
            cx.push(Command::SaveReview);
        }
        if ui.button("save review as…").clicked() {
            cx.push(Command::Dialog(DialogPurpose::SaveAs));
        }
    });
    if let Some(m) = &s.review.message {
        ui.small(m);
    }
    ui.separator();
    ui.strong("exports");
    ui.horizontal(|ui| {
        let label = ui.label("file stem");
        ui.text_edit_singleline(&mut boxes.stem)
            .labelled_by(label.id);
    });
    let stem = &boxes.stem;
    if ui.button("save viewport PNG").clicked() {
        cx.push(Command::ExportPng(format!("{stem}.png")));
    }
    if ui.button("save indices CSV").clicked() {
        cx.push(Command::ExportIndicesCsv(stem.clone()));
    }
    if ui.button("save tolerances CSV").clicked() {
        cx.push(Command::ExportTolerancesCsv(stem.clone()));
    }
    if let Some(m) = &s.controls.export_message {
        ui.small(m);
    }
    ui.separator();
    ui.strong("review report");
    ui.label("one self-contained HTML file: the views, the analyses, the drawing table");
    ui.horizontal(|ui| {
        if ui
            .add_enabled(
                !s.tasks.report.running(),
                egui::Button::new("save review report…"),
            )
            .clicked()
        {
            cx.push(Command::Dialog(DialogPurpose::ExportReport));
        }
        if ui
            .add_enabled(
                !s.tasks.report.running(),
                egui::Button::new("save workbook…"),
            )
            .on_hover_text("the report's tables, one sheet each (xlsx)")
            .clicked()
        {
            cx.push(Command::Dialog(DialogPurpose::ExportWorkbook));
        }
        if ui
            .add_enabled(s.tasks.report.running(), egui::Button::new("cancel report"))
            .clicked()
        {
            cx.push(Command::CancelReport);
        }
    });
    use super::super::task::Status;
    match &s.tasks.report.status {
        Status::Idle | Status::Stale => {}
        Status::Running((fraction, what)) => {
            ui.add(egui::ProgressBar::new(*fraction).text(format!("{what}…")));
        }
        Status::Done => {
            if let Some((_, w)) = s.tasks.report.latest() {
                let (path, bytes) = (&w.path, w.bytes);
                ui.colored_label(super::panel::GREEN, format!("saved {path} ({bytes} bytes)"));
            }
        }
        Status::Cancelled(_) => {
            ui.colored_label(super::panel::AMBER, "report cancelled; nothing written");
        }
        Status::Failed(e) => {
            ui.colored_label(super::panel::RED, e.clone());
        }
    }
}

/// The Export tab's boxes: the file stem.
pub struct Boxes {
    stem: String,
}

/// The Export tab, with its boxes.
pub struct ExportPanel {
    boxes: Boxes,
}

impl Default for ExportPanel {
    fn default() -> Self {
        Self {
            boxes: Boxes {
                stem: "fullcircle".into(),
            },
        }
    }
}

impl super::panel::Panel for ExportPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Export
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
        export(ui, s, &mut self.boxes, cx);
    }
}
