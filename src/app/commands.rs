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
use super::state::{AppState, DriveMode, GlyphSettings};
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
            _ => return None,
        })
    }
}

/// A command and the gesture it belongs to: the widget being dragged, whose commands make
/// one undo step together.
pub type Gesture = Option<egui::Id>;

impl AppState {
    /// Carries out a command of the state's own (the window's are the app's). Called by
    /// [`FullCircleApp::apply`], which records the undo step.
    pub fn apply(&mut self, command: Command) {
        match command {
            Command::SetName(name) => self.doc.name = name,
            Command::SetSigma(sigma) => self.set_sigma(sigma),
            Command::SetField(field) => self.set_field(field),
            Command::SetCp(cp) => self.set_cp(cp),
            Command::SetDistribution(k, d) => {
                if k < N_KINDS {
                    self.doc.distribution[k] = d.filter(|d| *d != Distribution::Normal);
                }
            }
            Command::SetCorrelation(c) => self.set_correlation(c),
            Command::ApplyDraft(draft) => {
                self.controls.editor.draft = *draft;
                self.apply_draft();
            }
            // A move lets go of the bookmark shown when it leaves it (in the command, so a
            // drag is one step).
            Command::SetMotors(deg) => {
                self.config.set_motors(self.doc.design.as_design(), deg);
                self.follow_configuration();
            }
            Command::SetPose(pose) => {
                self.config.set_pose(self.doc.design.as_design(), pose);
                self.follow_configuration();
            }
            Command::SetPath(t) => {
                self.config.set_path(self.doc.design.as_design(), t);
                self.follow_configuration();
            }
            Command::AddConfiguration(name) => {
                self.add_configuration(&name);
            }
            Command::RenameConfiguration(i, name) => {
                self.rename_configuration(i, &name);
            }
            Command::DeleteConfiguration(i) => self.delete_configuration(i),
            Command::MoveConfiguration(i, up) => self.move_configuration(i, up),
            Command::GotoConfiguration(i) => {
                self.goto_configuration(i);
            }
            Command::SetCompare(spec) => self.set_compare(spec.map(|b| *b)),
            Command::SwapCompare => self.swap_compare(),
            Command::ApplyCompare => self.apply_compare(),
            Command::ApplySearchResult(best) => {
                self.set_compare(Some(super::compare::with(*best, None)));
                self.apply_compare();
            }
            Command::SetCompareView { ghost, ratio } => self.set_compare_view(ghost, ratio),
            Command::SetCalSettings(set) => self.set_cal_settings(set),
            Command::ClearHeldOut => self.clear_held_out(),
            Command::ApplyGaResult => {
                self.apply_ga_result();
            }
            Command::SetDriveMode(mode) => self.config.mode = mode,
            Command::TogglePlay => self.config.playing = !self.config.playing,
            Command::SetClearance(mm) => self.set_clearance(mm),
            Command::SweepCollisions => self.sweep_collisions(),
            Command::StartGa(seed) => {
                let notify = self.notify();
                self.start_ga(seed, move || {
                    if let Some(n) = &notify {
                        n();
                    }
                });
            }
            Command::CancelGa => {
                self.tasks.ga.cancel();
            }
            Command::SetMonteCarlo { samples, seed } => {
                self.controls.mc_samples = samples;
                self.controls.mc_seed = seed;
            }
            Command::StartMonteCarlo => {
                let notify = self.notify();
                self.start_montecarlo(move || {
                    if let Some(n) = &notify {
                        n();
                    }
                });
            }
            Command::CancelMonteCarlo => {
                self.tasks.mc.cancel();
            }
            Command::SetGlyphs(g) => self.controls.glyphs = g,
            Command::SetMarkWorst(on) => self.controls.mark_worst = on,
            Command::StartCalibration(simulate) => self.start_calibration(simulate),
            Command::CancelCalibration => {
                self.tasks.calibrate.cancel();
            }
            Command::SetSimulation(sim) => self.calib.sim = sim,
            Command::SetCommandThrough(on) => self.calib.command_through = on,
            Command::RemapMeasurements => self.remap_measurements(),
            Command::SetMapping(layout) => {
                if let Some(m) = &mut self.calib.mapping {
                    m.layout = layout;
                }
            }
            Command::CloseMapping => self.calib.mapping = None,
            Command::SetOptSettings(settings) => self.controls.opt_settings = *settings,
            Command::StartOptimise => self.start_optimise(),
            Command::CancelOptimise => {
                self.tasks.opt.cancel();
            }
            Command::CancelReport => {
                self.tasks.report.cancel();
            }
            Command::DismissError(i) => {
                if i < self.review.errors.len() {
                    self.review.errors.remove(i);
                }
            }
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
            // The window's (the app carries them out).
            Command::OpenReview
            | Command::SaveReview
            | Command::CompareWith(_)
            | Command::Dialog(_)
            | Command::ExportPng(_) => {}
        }
        // What follows from the change follows by content.
        self.settle();
    }
}
