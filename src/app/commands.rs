//! Every change a panel asks for, as a value ([`Command`]): an edit of the document, a
//! control's setting, a job started or cancelled, a file read or written, a dialog. A
//! panel reads the state (`&AppState`) and pushes commands into its context; once the
//! panel is drawn the app applies them in [`FullCircleApp::apply`], the one function
//! that changes the document and the one place undo records a step (one step a command;
//! the commands of one slider drag, which carry the drag's widget as their gesture, are
//! one step together). Rerun's `SystemCommand` and helix's transactions are the models: a
//! change is a value before it is an effect, so it can be logged, undone, tested and
//! refused.

use super::calibration::Simulation;
use super::dialog::DialogPurpose;
use super::state::{DriveMode, GlyphSettings};
use crate::analysis::correlation::Correlation;
use crate::analysis::distributions::Distribution;
use crate::analysis::sensitivity::N_KINDS;
use crate::design::Design;
use crate::review::Compare;
use crate::scene::FieldKind;
use std::path::PathBuf;

/// A request from a panel (or the menus, the shortcuts, a job's arrival).
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    // The document's edits (each an undo step when it changes the document).
    /// The review's name.
    SetName(String),
    /// The nine tolerances (clamped to the design's bounds).
    SetSigma([f64; N_KINDS]),
    /// The map on the ring.
    SetField(FieldKind),
    /// The process capability (`None`: 1).
    SetCp(Option<f64>),
    /// The distribution of kind `k` for Monte Carlo (`None`: normal).
    SetDistribution(usize, Option<Distribution>),
    /// The correlation of the orientation sources (valid and normalised by the caller).
    SetCorrelation(Correlation),
    /// The design editor's draft, validated and (when valid and reachable) applied.
    ApplyDraft(Box<Design>),
    /// The configuration by motor angles (degrees).
    SetMotors([f64; 3]),
    /// The configuration by pose (θ0 in degrees, ρ, z in mm).
    SetPose([f64; 3]),
    /// The configuration at this point of the play path (0 … 1).
    SetPath(f64),
    /// Bookmarks the configuration shown under this name.
    AddConfiguration(String),
    RenameConfiguration(usize, String),
    DeleteConfiguration(usize),
    /// Moves a bookmark one place up (`true`) or down.
    MoveConfiguration(usize, bool),
    /// Shows a bookmark.
    GotoConfiguration(usize),
    /// Opens (or closes, `None`) a comparison with design B.
    SetCompare(Option<Box<Compare>>),
    SwapCompare,
    /// B becomes the review's design.
    ApplyCompare,
    /// A design search's result becomes the review's design (any comparison closed).
    ApplySearchResult(Box<Design>),
    /// B's ghost and the ratio map on or off.
    SetCompareView {
        ghost: bool,
        ratio: bool,
    },
    /// How the measurements are calibrated.
    SetCalSettings(crate::calibration::Settings),
    /// Lets the held-out measurements go.
    ClearHeldOut,
    /// σ becomes the GA's result (when it is the current design's).
    ApplyGaResult,
    /// A part's mesh: the entry set and the meshes read on their task (the design gets
    /// them when they arrive: an edit of its own), or (`None`) the part's mesh cleared.
    SetMesh(
        crate::clearance::Solid,
        Option<Box<crate::mesh::spec::MeshEntry>>,
    ),
    /// Every mesh cleared.
    ClearMeshes,
    /// The meshes read again from their files (changed on disk).
    ReloadMeshes,
    /// Cancels the meshes being read.
    CancelMeshes,
    /// The view's section cut (`None`: none), as the review saves it.
    SetSection(Option<crate::review::Section>),
    /// The review's `[assembly]` settings (the struts file kept as it is; `None` removes
    /// the table).
    SetAssembly(Option<Box<crate::assembly::ReviewAssembly>>),
    /// Reads a struts file into the review's `[assembly]`.
    LoadStruts(PathBuf),
    /// The review's `[assembly]` keeps no struts file.
    ClearStruts,
    /// A note pinned to a part where a right-click met it (a world point, mm).
    /// A note pinned to a part at a point of the part's frame (mm): where a right-click met
    /// it, turned into the frame of the configuration drawn then.
    AddNote(crate::clearance::Solid, [f64; 3]),
    /// The note of this id gets this text and author.
    EditNote {
        id: String,
        text: String,
        author: String,
    },
    /// The note of this id resolved or reopened.
    SetNoteStatus(String, crate::notes::NoteStatus),
    /// The note of this id deleted.
    DeleteNote(String),
    /// A note at a world point (mm) with this text (a measurement kept).
    AddPointNote([f64; 3], String),
    /// Shows note `i`'s configuration and view.
    GotoNote(String),

    // The controls around the document (no undo step: not saved).
    SetDriveMode(DriveMode),
    TogglePlay,
    /// The interference clearance (mm).
    SetClearance(f32),
    SweepCollisions,
    StartGa(u64),
    CancelGa,
    /// The Monte Carlo run's sample count and seed.
    SetMonteCarlo {
        samples: usize,
        seed: u64,
    },
    StartMonteCarlo,
    CancelMonteCarlo,
    /// The assembly of the inputs now, unless it is in (the Assembly panel, while shown).
    RequestAssembly,
    /// The machines' Monte Carlo, this many samples a machine.
    StartAssemblyMonteCarlo(usize),
    CancelAssembly,
    SetGlyphs(GlyphSettings),
    SetMarkWorst(bool),
    /// A simulated calibration (`true`) or one of the measurements.
    StartCalibration(bool),
    CancelCalibration,
    SetSimulation(Simulation),
    SetCommandThrough(bool),
    /// Opens the column mapping of the loaded measurements.
    RemapMeasurements,
    /// The column mapping being chosen (before loading).
    SetMapping(crate::calibration::io::Layout),
    CloseMapping,
    SetOptSettings(Box<crate::analysis::design_opt::Settings>),
    StartOptimise,
    CancelOptimise,
    CancelReport,
    /// The viewport as PNG at this path, after the next render.
    ExportPng(String),
    /// Dismisses the status bar's error `i`.
    DismissError(usize),

    // Files and the window.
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
    /// File ▸ Open (the dialog; the review's file changes only through it, Save As or a
    /// drop).
    OpenReview,
    /// Save the review at its file (Save As when it has none yet).
    SaveReview,
    /// Compare with the design (or review) at this path.
    CompareWith(PathBuf),
    /// Open the file dialog for this purpose.
    Dialog(DialogPurpose),
}

impl Command {
    /// What undoing it undoes, for the Edit menu (`None`: told by what changed).
    pub fn label(&self) -> Option<&'static str> {
        Some(match self {
            Command::SetName(_) => "review name",
            Command::SetSigma(_) | Command::ApplyGaResult => "tolerance change",
            Command::SetField(_) => "map change",
            Command::SetCp(_) => "Cp change",
            Command::SetDistribution(..) => "distribution change",
            Command::SetCorrelation(_) => "correlation",
            Command::ApplyDraft(_) | Command::ApplyCompare | Command::ApplySearchResult(_) => {
                "design edit"
            }
            Command::SetMotors(_) | Command::SetPose(_) | Command::SetPath(_) => {
                "configuration move"
            }
            Command::AddConfiguration(_)
            | Command::RenameConfiguration(..)
            | Command::DeleteConfiguration(_)
            | Command::MoveConfiguration(..) => "named configurations",
            Command::GotoConfiguration(_) => "configuration move",
            Command::SwapCompare => "swap of A and B",
            Command::SetCompareView { .. } => "comparison change",
            Command::SetCalSettings(_) | Command::ClearHeldOut => "measurements",
            Command::SetMesh(_, None) | Command::ClearMeshes => "mesh cleared",
            Command::SetSection(_) => "section change",
            Command::SetAssembly(_) => "assembly settings",
            Command::ClearStruts => "struts cleared",
            Command::AddNote(..) | Command::AddPointNote(..) => "note added",
            Command::EditNote { .. } => "note edit",
            Command::SetNoteStatus(..) => "note status",
            Command::DeleteNote(_) => "note deleted",
            Command::GotoNote(_) => "configuration move",
            _ => return None,
        })
    }
}

/// A command and the gesture it belongs to: the widget being dragged, whose commands make
/// one undo step together.
pub type Gesture = Option<egui::Id>;
