//! The inputs of the panels' controls (not saved in the review) and the design editor.

use crate::design::Design;

/// The design editor: a working copy with per-field validation messages.
#[derive(Debug, Clone)]
pub struct DesignEditor {
    pub draft: Design,
    /// The validation message and the field it names.
    pub error: Option<(String, String)>,
    pub message: Option<String>,
}

/// The inputs of the panels' controls (not saved in the review).
pub struct Controls {
    /// Pairs closer than this (mm, ≥ 0) count as interfering.
    pub clearance_mm: f32,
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

/// What the error glyphs show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlyphSettings {
    pub show: bool,
    /// µm drawn as µm × this (the tilt cone ten times more).
    pub magnification: f64,
    /// σ of the 33 position-only sources, µm or µrad.
    pub position_sigma: f64,
}

impl Default for GlyphSettings {
    fn default() -> Self {
        Self {
            show: false,
            magnification: crate::scene::DEFAULT_MAGNIFICATION,
            position_sigma: 10.0,
        }
    }
}
