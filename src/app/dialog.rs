//! The file dialog (egui_file; code moved from chrome.rs): what it is for, the files it
//! lists (by the purpose's extension, or every file), and what a chosen file does.

use std::path::PathBuf;

/// What a file dialog is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DialogPurpose {
    Open,
    SaveAs,
    ExportPng,
    ExportIndices,
    ExportTolerancesCsv,
    ExportToleranceSet,
    /// Design B of a comparison.
    Compare,
    /// The review report (HTML).
    ExportReport,
    /// The workbook of the report's tables (xlsx).
    ExportWorkbook,
    /// The scene as binary glTF (glb).
    ExportGltf,
    /// The measurements CSV of a calibration.
    Measurements,
    /// Held-out measurements (validation) of a calibration.
    HeldOut,
    /// Where the calibrated machine (TOML) goes.
    SaveCalibration,
    /// A calibrated machine (TOML) to command through.
    LoadCalibration,
    /// Measured struts (CSV) of a selective assembly.
    Struts,
}

impl DialogPurpose {
    /// The file extension the dialog lists (its other files are shown by the dialog's
    /// "show every file" switch): `.toml` for reviews, designs, tolerance sets and
    /// calibrated machines, `.csv` for measurements and tables, and so on.
    pub fn extension(&self) -> &'static str {
        match self {
            DialogPurpose::Open
            | DialogPurpose::SaveAs
            | DialogPurpose::Compare
            | DialogPurpose::ExportToleranceSet
            | DialogPurpose::SaveCalibration
            | DialogPurpose::LoadCalibration => "toml",
            DialogPurpose::ExportPng => "png",
            DialogPurpose::ExportIndices
            | DialogPurpose::ExportTolerancesCsv
            | DialogPurpose::Measurements
            | DialogPurpose::Struts
            | DialogPurpose::HeldOut => "csv",
            DialogPurpose::ExportReport => "html",
            DialogPurpose::ExportWorkbook => "xlsx",
            DialogPurpose::ExportGltf => "glb",
        }
    }
}

/// The file dialog: the one open, with what it is for, and its filter switch.
#[derive(Default)]
pub struct Dialog {
    pub open: Option<(DialogPurpose, egui_file::FileDialog)>,
    /// The dialog lists every file, not only those of its purpose's extension.
    pub show_all_files: bool,
    /// A Save As onto this existing file (refused by the write of this number), waiting
    /// for "replace?" to be answered.
    pub replace: Option<(PathBuf, u64)>,
}

/// `path` with `.toml` added when its name has no extension (Save As "minutes" writes
/// `minutes.toml`).
pub fn with_toml_extension(path: PathBuf) -> PathBuf {
    if path.extension().is_some() {
        path
    } else {
        let mut name = path.file_name().unwrap_or_default().to_os_string();
        name.push(".toml");
        path.with_file_name(name)
    }
}
