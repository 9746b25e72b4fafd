//! What the error glyphs show.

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
