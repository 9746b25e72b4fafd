//! The Export panel: the viewport as PNG, the indices and the tolerances as CSV (written
//! by the state, atomically).

use super::super::commands::Command;
use super::super::dialog::DialogPurpose;
use super::super::state::AppState;

/// The export buttons; the context says whether there is a 3D view to save.
pub fn export(
    ui: &mut egui::Ui,
    s: &mut AppState,
    stem: &mut String,
    cx: &mut super::PanelContext,
) {
    ui.strong("review");
    ui.horizontal(|ui| {
        let label = ui.label("review name");
        ui.text_edit_singleline(&mut s.doc.name)
            .labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        let label = ui.label("review file");
        ui.text_edit_singleline(&mut s.review.path)
            .labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        if ui.button("open review").clicked() {
            cx.commands.push(Command::OpenReview);
        }
        if ui.button("save review").clicked() {
            cx.commands.push(Command::SaveReview);
        }
    });
    if let Some(m) = &s.review.message {
        ui.small(m);
    }
    ui.separator();
    ui.strong("exports");
    ui.horizontal(|ui| {
        let label = ui.label("file stem");
        ui.text_edit_singleline(stem).labelled_by(label.id);
    });
    if ui.button("save viewport PNG").clicked() {
        s.controls.export_message = Some(if cx.has_viewport {
            // Saved at the end of the frame, after the viewport rendered.
            let path = format!("{stem}.png");
            s.controls.pending_png = Some(path.clone());
            format!("saving {path} …")
        } else {
            "no viewport to save".into()
        });
    }
    if ui.button("save indices CSV").clicked() {
        cx.commands.push(Command::ExportIndicesCsv(stem.clone()));
    }
    if ui.button("save tolerances CSV").clicked() {
        cx.commands.push(Command::ExportTolerancesCsv(stem.clone()));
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
            cx.commands
                .push(Command::Dialog(DialogPurpose::ExportReport));
        }
        if ui
            .add_enabled(
                !s.tasks.report.running(),
                egui::Button::new("save workbook…"),
            )
            .on_hover_text("the report's tables, one sheet each (xlsx)")
            .clicked()
        {
            cx.commands
                .push(Command::Dialog(DialogPurpose::ExportWorkbook));
        }
        if ui
            .add_enabled(s.tasks.report.running(), egui::Button::new("cancel report"))
            .clicked()
        {
            s.tasks.report.cancel();
        }
    });
    use super::super::report::ReportStatus;
    match &s.tasks.report.status {
        ReportStatus::Idle => {}
        ReportStatus::Running { fraction, what } => {
            ui.add(egui::ProgressBar::new(*fraction).text(format!("{what}…")));
        }
        ReportStatus::Done { path, bytes } => {
            ui.colored_label(super::GREEN, format!("saved {path} ({bytes} bytes)"));
        }
        ReportStatus::Cancelled => {
            ui.colored_label(super::AMBER, "report cancelled; nothing written");
        }
        ReportStatus::Failed(e) => {
            ui.colored_label(super::RED, e.clone());
        }
    }
}

/// The Export tab, with its file stem box.
pub struct ExportPanel {
    stem: String,
}

impl Default for ExportPanel {
    fn default() -> Self {
        Self {
            stem: "fullcircle".into(),
        }
    }
}

impl super::Panel for ExportPanel {
    fn tab(&self) -> crate::app::Tab {
        crate::app::Tab::Export
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &mut AppState, cx: &mut super::PanelContext) {
        export(ui, s, &mut self.stem, cx);
    }
}
