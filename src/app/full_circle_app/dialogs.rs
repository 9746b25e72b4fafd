//! The app's dialogs (the `impl` of [`FullCircleApp`] moved from dialog.rs, where its types stay).

use crate::app::dialog::*;
use crate::app::full_circle_app::FullCircleApp;
use crate::app::tab::Tab;
use std::path::{Path, PathBuf};

impl FullCircleApp {
    /// Opens a file dialog for `purpose`, in the review's folder (what waited for another
    /// dialog is let go: that dialog is gone).
    pub fn open_dialog(&mut self, purpose: DialogPurpose) {
        if let Some((None, _)) = &self.chrome.saves.after {
            self.chrome.saves.after = None;
        }
        let folder = Path::new(&self.state.review.path)
            .parent()
            .filter(|p| p.is_dir())
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        self.open_dialog_in(purpose, folder);
    }

    /// Opens a file dialog for `purpose` in `folder`, listing the purpose's files (or every
    /// file, with [`Dialog::show_all_files`]).
    fn open_dialog_in(&mut self, purpose: DialogPurpose, folder: PathBuf) {
        let mut d = match purpose {
            DialogPurpose::Open
            | DialogPurpose::Compare
            | DialogPurpose::Measurements
            | DialogPurpose::HeldOut
            | DialogPurpose::Struts
            | DialogPurpose::LoadCalibration => {
                egui_file::FileDialog::open_file().initial_path(folder)
            }
            _ => {
                let name = match purpose {
                    DialogPurpose::SaveAs => "review.toml",
                    DialogPurpose::ExportPng => "fullcircle.png",
                    DialogPurpose::ExportIndices => "fullcircle-indices.csv",
                    DialogPurpose::ExportTolerancesCsv => "fullcircle-tolerances.csv",
                    DialogPurpose::ExportReport => "review.html",
                    DialogPurpose::ExportWorkbook => "review.xlsx",
                    DialogPurpose::ExportGltf => "fullcircle.glb",
                    DialogPurpose::SaveCalibration => "calibration.toml",
                    _ => "tolerances.toml",
                };
                egui_file::FileDialog::save_file()
                    .initial_path(folder)
                    .default_filename(name)
            }
        }
        .title(match purpose {
            DialogPurpose::Open => "Open a review, design or tolerance set",
            DialogPurpose::SaveAs => "Save the review as",
            DialogPurpose::Compare => "Compare with design B (a design or a review)",
            DialogPurpose::Measurements => "Measurements of the built machine (CSV)",
            DialogPurpose::HeldOut => "Held-out measurements to validate against (CSV)",
            DialogPurpose::Struts => "Measured struts (CSV: id, chain, length_mm or deviation_um)",
            DialogPurpose::LoadCalibration => "A calibrated machine (calibrate --out TOML)",
            DialogPurpose::SaveCalibration => "Save the calibrated machine as",
            _ => "Export to",
        });
        if !self.chrome.dialog.show_all_files {
            let ext = purpose.extension();
            d = d.show_files_filter(Box::new(move |p: &Path| {
                p.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext))
            }));
        }
        d.open();
        self.chrome.dialog.open = Some((purpose, d));
    }

    pub(super) fn dialogs(&mut self, ctx: &egui::Context) {
        let Some((purpose, dialog)) = &mut self.chrome.dialog.open else {
            return;
        };
        let purpose = *purpose;
        dialog.show(ctx);
        // The filter switch, in a strip of its own under the dialog: toggling it lists the
        // folder again with the other filter.
        let folder = dialog.directory().to_path_buf();
        let mut all = self.chrome.dialog.show_all_files;
        let toggled = egui::Area::new(egui::Id::unique("file dialog filter"))
            .anchor(egui::Align2::CENTER_BOTTOM, egui::vec2(0.0, -12.0))
            .order(egui::Order::Foreground)
            .show(ctx, |ui| {
                egui::Frame::popup(ui.style())
                    .show(ui, |ui| {
                        ui.checkbox(
                            &mut all,
                            format!("show every file (not only .{})", purpose.extension()),
                        )
                        .changed()
                    })
                    .inner
            })
            .inner;
        if toggled {
            self.chrome.dialog.show_all_files = all;
            self.open_dialog_in(purpose, folder);
            return;
        }
        match dialog.state() {
            egui_file::State::Selected => {
                let path = dialog.path().map(Path::to_path_buf);
                self.chrome.dialog.open = None;
                if let Some(p) = path {
                    self.dialog_chose(purpose, p);
                }
            }
            egui_file::State::Cancelled | egui_file::State::Closed => {
                self.chrome.dialog.open = None;
                // Cancelling the Save As of the prompt cancels what waited for it (another
                // dialog's cancel leaves a save in flight and what waits for it alone).
                if purpose == DialogPurpose::SaveAs
                    && let Some((None, _)) = &self.chrome.saves.after
                {
                    self.chrome.saves.after = None;
                }
            }
            egui_file::State::Open => {}
        }
    }

    fn dialog_chose(&mut self, purpose: DialogPurpose, path: PathBuf) {
        let shown = path.display().to_string();
        match purpose {
            DialogPurpose::Open => self.open_path(&path),
            DialogPurpose::Compare => self.compare_with(&path),
            // What waited for the Save As follows once the review is written.
            DialogPurpose::SaveAs => self.save_as(path),
            DialogPurpose::ExportPng => {
                self.state.controls.pending_png = Some(shown);
            }
            DialogPurpose::ExportIndices => {
                let text = self.state.indices_csv();
                self.state.export_text(shown, &text);
            }
            DialogPurpose::ExportTolerancesCsv => {
                let text = self.state.tolerances_csv();
                self.state.export_text(shown, &text);
            }
            DialogPurpose::ExportToleranceSet => {
                let text = crate::analysis::allocation::tolerances_toml(&self.state.sigma());
                self.state.export_text(shown, &text);
            }
            DialogPurpose::ExportGltf => {
                self.state.export_gltf(shown);
            }
            DialogPurpose::ExportWorkbook => {
                self.state.start_workbook(&path, self.chrome.has_file);
                self.tab = Tab::Export;
            }
            DialogPurpose::ExportReport => {
                self.state.start_report(&path, self.chrome.has_file);
                self.tab = Tab::Export;
            }
            DialogPurpose::Measurements => {
                self.state.load_measurements(&path);
                self.tab = Tab::Calibration;
            }
            DialogPurpose::HeldOut => {
                self.state.load_held_out(&path);
                self.tab = Tab::Calibration;
            }
            DialogPurpose::SaveCalibration => {
                self.state.save_calibration(&path);
            }
            DialogPurpose::Struts => {
                self.state
                    .tasks
                    .files
                    .read(&path, crate::app::io::Read::Struts);
                self.tab = Tab::Assembly;
            }
            DialogPurpose::LoadCalibration => {
                self.state.load_calibration(&path);
                self.tab = Tab::Calibration;
            }
        }
    }
}
