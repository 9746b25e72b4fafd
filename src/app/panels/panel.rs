//! What every panel is: the [`Panel`] trait, the [`PanelContext`] its commands go to, and
//! the few helpers and colours the panels share.

use crate::analysis::sensitivity::PoseField;
use crate::app::commands::{Command, Gesture};
use crate::app::state::AppState;
use crate::app::tab::Tab;
use crate::error_model::sources::{self, N_SOURCES};
use crate::scene::FieldKind;
use egui::Color32;

/// What a panel may know of the window around it, and where it puts its commands.
pub struct PanelContext {
    /// A 3D viewport is drawn (not in UI tests).
    pub has_viewport: bool,
    /// The review's file, once it has one (opened or saved).
    pub review_file: Option<String>,
    /// What the panel asks the app to do after it is drawn, each with the gesture it is
    /// part of (a drag's commands are one undo step).
    pub commands: Vec<(Command, Gesture)>,
}

impl PanelContext {
    /// Asks for `command` (a step of its own).
    pub fn push(&mut self, command: Command) {
        self.commands.push((command, None));
    }

    /// Asks for `command` typed into the field of `response`: while it has focus its
    /// commands are one gesture (one undo step).
    pub fn push_typed(&mut self, command: Command, response: &egui::Response) {
        self.commands.push((command, Some(response.id)));
    }

    /// Asks for `command` made by the widget of `response`: while it is being dragged its
    /// commands are one gesture (one undo step).
    pub fn push_from(&mut self, command: Command, response: &egui::Response) {
        let gesture = (response.dragged() || response.drag_stopped()).then_some(response.id);
        self.commands.push((command, gesture));
    }
}

/// One side panel.
pub trait Panel {
    /// The tab it is shown under.
    fn tab(&self) -> Tab;
    /// Draws the panel for the app state (read only: changes are commands in `cx`).
    fn ui(&mut self, ui: &mut egui::Ui, state: &AppState, cx: &mut PanelContext);
}

/// Says, while a design edit is being recomputed, that the figures below are the previous
/// design's.
pub(super) fn recomputing_note(ui: &mut egui::Ui, s: &AppState) {
    if s.recomputing() {
        ui.colored_label(AMBER, "recomputing for the edited design…");
    }
}

/// Warning colours.
pub const RED: Color32 = Color32::from_rgb(210, 40, 40);
pub const AMBER: Color32 = Color32::from_rgb(200, 120, 0);
pub const GREEN: Color32 = Color32::from_rgb(30, 140, 60);

/// The field selector's entries.
pub fn field_choices() -> Vec<(FieldKind, String)> {
    let mut v = vec![
        (FieldKind::Pose(PoseField::Alpha), "σ(δα) tilt".to_string()),
        (FieldKind::Pose(PoseField::Phi), "σ(δφ) spin".to_string()),
        (
            FieldKind::Pose(PoseField::Position),
            "σ(Δr) position".to_string(),
        ),
    ];
    v.push((FieldKind::Yield, "Monte Carlo yield".to_string()));
    for k in 0..N_SOURCES {
        v.push((
            FieldKind::Source(k),
            format!("μ of {}", sources::source_name(k)),
        ));
    }
    v
}

/// A percentage with as many digits as its size needs (0.001 % … 1000 %).
pub fn percent(p: f64) -> String {
    if p >= 10.0 {
        format!("{p:.0} %")
    } else {
        let digits = (1.0 - p.log10().floor()).clamp(0.0, 6.0) as usize;
        format!("{p:.digits$} %")
    }
}
