//! What a panel asks for beyond an edit of the state in front of it: reading and writing
//! files, opening a dialog, the review's Open and Save. A panel pushes a [`Command`] into
//! its context; once the panel is drawn the app applies it ([`FullCircleApp::apply`]:
//! the window's own, the rest through [`AppState::apply`]), so no panel touches a file or
//! the window.

use super::FullCircleApp;
use super::dialog::DialogPurpose;
use super::state::AppState;
use crate::design::Design;
use std::path::PathBuf;

/// A request from a panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Read the design file at this path into the editor, and apply it.
    LoadDesignFile(PathBuf),
    /// Write the design in use at this path.
    SaveDesignFile(PathBuf),
    /// Write this design (a search's result) at this path.
    SaveDesignAs(Box<Design>, PathBuf),
    /// Write σ as a tolerance set at this path.
    SaveTolerances(PathBuf),
    /// Read σ from the tolerance set at this path.
    LoadTolerances(PathBuf),
    /// Write the global indices as `<stem>-indices.csv`.
    ExportIndicesCsv(String),
    /// Write the tolerances as `<stem>-tolerances.csv`.
    ExportTolerancesCsv(String),
    /// Read the measurements CSV at this path into the review.
    LoadMeasurements(PathBuf),
    /// Read a measurements file by this column mapping and units.
    LoadMeasurementsAs(PathBuf, crate::calibration::io::Layout),
    /// Read held-out measurements (validation) into the review's calibration.
    LoadHeldOut(PathBuf),
    /// Write the calibrated machine at this path.
    SaveCalibration(PathBuf),
    /// Open the review at the review file's path (after the unsaved-changes prompt).
    OpenReview,
    /// Save the review at its file.
    SaveReview,
    /// Compare with the design (or review) at this path.
    CompareWith(PathBuf),
    /// Open the file dialog for this purpose.
    Dialog(DialogPurpose),
}

impl FullCircleApp {
    /// Carries out a panel's command.
    pub fn apply(&mut self, command: Command) {
        match command {
            Command::OpenReview => {
                let path = PathBuf::from(&self.state.review.path);
                self.state.tasks.files.read(&path, super::io::Read::Review);
            }
            Command::SaveReview => {
                self.chrome.has_file = true;
                self.save();
            }
            Command::CompareWith(path) => self.compare_with(&path),
            Command::Dialog(purpose) => self.open_dialog(purpose),
            other => self.state.apply(other),
        }
    }
}

impl AppState {
    /// Carries out a command of the state's own (the window's are the app's).
    pub fn apply(&mut self, command: Command) {
        match command {
            Command::LoadDesignFile(path) => self.load_design_file(&path),
            Command::SaveDesignFile(path) => {
                let design = self.design().clone();
                self.save_design_file(&design, &path);
            }
            Command::SaveDesignAs(d, path) => self.save_design_file(&d, &path),
            Command::SaveTolerances(path) => self.save_tolerances(&path),
            Command::LoadTolerances(path) => self.load_tolerances(&path),
            Command::ExportIndicesCsv(stem) => self.export_indices_csv(&stem),
            Command::ExportTolerancesCsv(stem) => self.export_tolerances_csv(&stem),
            Command::LoadMeasurements(path) => self.load_measurements(&path),
            Command::LoadMeasurementsAs(path, layout) => self.load_measurements_as(&path, layout),
            Command::LoadHeldOut(path) => self.load_held_out(&path),
            Command::SaveCalibration(path) => self.save_calibration(&path),
            Command::OpenReview
            | Command::SaveReview
            | Command::CompareWith(_)
            | Command::Dialog(_) => {}
        }
    }
}
