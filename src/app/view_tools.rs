//! What the View menu's tools hold for the 3D view: the primitives switch, the section cut
//! with its handle, and the measuring mode, with what each asked for this frame.

use glam::Vec3;

/// The view's tools (not the document: the section is the review's, copied in each frame).
#[derive(Debug, Clone, Default)]
pub struct ViewTools {
    /// Draw (and pick) the primitives even where the design gives meshes (View ▸
    /// Primitives).
    pub primitives: bool,
    /// The review's section cut, drawn and picked through.
    pub section: Option<crate::review::Section>,
    /// The section's handle is being dragged.
    pub handle_drag: bool,
    /// The section the handle was dragged to this frame, with the drag's widget (one undo
    /// step a drag), for the app to apply.
    pub section_request: Option<(crate::review::Section, egui::Id)>,
    /// The measuring mode (View ▸ Measure).
    pub measure: super::measure::Measure,
    /// A click in the measuring mode this frame: the ray and whether Shift was held, for
    /// the app to measure with its design and configuration.
    pub measure_click: Option<(Vec3, Vec3, bool)>,
    /// Where the last right-click met a part: the part, the point in its frame (at the
    /// configuration drawn then) and its name, for the context menu's "add a note here".
    pub note_pick: Option<(crate::clearance::Solid, [f64; 3], String)>,
    /// "add a note here" chosen this frame (the part and the point in its frame), for the
    /// app to add.
    pub note_request: Option<(crate::clearance::Solid, [f64; 3])>,
}
