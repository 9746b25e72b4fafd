//! The inputs of the panels' controls (not saved in the review).

use super::editor::DesignEditor;
use super::glyphs::GlyphSettings;

/// The inputs of the panels' controls (not saved in the review).
pub struct Controls {
    /// Pairs closer than this (mm, ≥ 0) count as interfering.
    pub clearance_mm: f32,
    /// Draw the parts' primitives even where the design gives meshes (View ▸ Primitives).
    pub primitives: bool,
    /// Mesh files dropped on the window, the first with the part chosen for it so far (the
    /// prompt asks which part each is, in turn).
    pub mesh_drop: Vec<(std::path::PathBuf, crate::clearance::Solid)>,
    /// The `[meshes]` table being read on the mesh task (what a further edit applies to).
    pub meshes_reading: Option<crate::mesh::spec::MeshTable>,
    pub editor: DesignEditor,
    /// A viewport PNG to save after the next render.
    pub pending_png: Option<String>,
    /// What the last export did (shown in the Export panel).
    pub export_message: Option<String>,
    /// The Monte Carlo run's sample count and seed.
    pub mc_samples: usize,
    pub mc_seed: u64,
    /// The error ellipsoid and tilt cone at the configuration drawn.
    pub glyphs: GlyphSettings,
    /// Mark the worst node of σ(δα) on the section plane.
    pub mark_worst: bool,
    /// The design search's settings.
    pub opt_settings: crate::analysis::design_opt::Settings,
}
