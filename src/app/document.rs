//! The review the app edits (docs/cli.md "Review files"): its name and file, the named
//! configurations, the view, and the tolerance-set file. What the user has on screen — the
//! design, σ, the configurations, the configuration shown, the map and the view — is exactly
//! what [`AppState::to_review`] gives and Save writes; opening a review restores all of it.

use crate::analysis::sensitivity::N_KINDS;
use crate::design::Design;
use crate::render::camera::ViewPreset;
use crate::review::{NamedConfiguration, View};
use std::path::Path;

/// The name Save gives the configuration shown when it is not one of the bookmarks (so a
/// reopened review shows it again).
pub const SHOWN: &str = "shown";

/// What a panel asks the editor to do with the review file at [`ReviewState::path`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReviewRequest {
    Open,
    Save,
    /// Compare with the design in [`ReviewState::compare_path`].
    CompareFile,
    /// Choose design B in the file dialog.
    CompareDialog,
    /// Choose where the review report goes.
    ReportDialog,
    /// Load the measurements CSV in the Calibration panel's box.
    MeasurementsFile,
    /// Choose the measurements CSV in the file dialog.
    MeasurementsDialog,
    /// Save the calibrated machine at the Calibration panel's box.
    CalibrationSave,
    /// Choose where the calibrated machine goes.
    CalibrationSaveDialog,
    /// Choose a calibrated machine (TOML) to load.
    CalibrationLoadDialog,
}

/// `path` made absolute against the working directory (as text).
pub fn absolute(path: &Path) -> String {
    let p = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .map(|d| d.join(path))
            .unwrap_or_else(|_| path.to_path_buf())
    };
    p.display().to_string()
}

/// `path` as a review written at `target` should refer to it: relative to `target`'s folder
/// when it lies below it, absolute otherwise.
pub(crate) fn relative_to_folder(path: &Path, target: &Path) -> String {
    let folder = Path::new(&absolute(target.parent().unwrap_or(Path::new(".")))).to_path_buf();
    let abs = Path::new(&absolute(path)).to_path_buf();
    match abs.strip_prefix(&folder) {
        Ok(rel) => rel.display().to_string(),
        Err(_) => abs.display().to_string(),
    }
}

/// The review's own state in the app.
#[derive(Debug, Clone)]
pub struct ReviewState {
    pub name: String,
    /// The review file's path (the text box of the Export panel).
    pub path: String,
    /// The design file the review refers to and the design read from it: written back as
    /// the path while the design is unchanged, inline once edited.
    pub design_file: Option<(String, Design)>,
    pub configurations: Vec<NamedConfiguration>,
    /// The bookmark shown (cleared when the configuration is moved away from it).
    pub current: Option<String>,
    /// The view the user has (the viewport keeps it up to date).
    pub view: View,
    /// A view for the viewport to take at its next frame (after a review is opened).
    pub view_request: Option<View>,
    /// The tolerance-set file (the Tolerances panel's text box).
    pub tolerance_path: String,
    /// The name box of "add current".
    pub new_name: String,
    /// A configuration's name being typed: its index and the text so far.
    pub renaming: Option<(usize, String)>,
    /// What the last review or tolerance-set action did.
    pub message: Option<String>,
    /// Open or Save asked for by a panel button; the editor carries it out (with the
    /// unsaved-changes prompt and the saved mark) at the end of the frame.
    pub request: Option<ReviewRequest>,
    /// The review's Cp, distributions and shifts (kept as opened: the app does not edit
    /// them yet).
    pub cp: Option<f64>,
    pub distribution: [Option<crate::analysis::distributions::Distribution>; N_KINDS],
    pub shift: [f64; N_KINDS],
    /// The Compare panel's file box (design B) and what its last action did.
    pub compare_path: String,
    pub compare_message: Option<String>,
    /// The design search behind design B, with the design it found (saved as
    /// `[optimisation]` while B is that design).
    pub optimisation: Option<(crate::review::Optimisation, Design)>,
    /// The built machine's measurements (`[calibration]`), loaded in the Calibration panel.
    pub calibration: Option<crate::review::ReviewCalibration>,
}

impl Default for ReviewState {
    fn default() -> Self {
        Self {
            name: "review".into(),
            path: "review.toml".into(),
            design_file: None,
            configurations: Vec::new(),
            current: None,
            view: View::Preset(ViewPreset::Iso),
            view_request: None,
            tolerance_path: "tolerances.toml".into(),
            new_name: String::new(),
            renaming: None,
            message: None,
            request: None,
            cp: None,
            distribution: [None; N_KINDS],
            shift: [0.0; N_KINDS],
            compare_path: "design-b.toml".into(),
            compare_message: None,
            optimisation: None,
            calibration: None,
        }
    }
}
