//! How a scene is looked at, as plain data (the review's `view` and `[camera]`): a named
//! preset or an explicit orbit camera. The renderer turns either into its camera.

use serde::{Deserialize, Serialize};

/// Camera presets (docs/cli.md `--view`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewPreset {
    Iso,
    Top,
    Front,
    Side,
}

impl ViewPreset {
    /// Parses `iso | top | front | side`.
    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "iso" => Some(Self::Iso),
            "top" => Some(Self::Top),
            "front" => Some(Self::Front),
            "side" => Some(Self::Side),
            _ => None,
        }
    }
    /// Every preset, for menus.
    pub const ALL: [ViewPreset; 4] = [Self::Iso, Self::Top, Self::Front, Self::Side];
    /// Its name.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Iso => "iso",
            Self::Top => "top",
            Self::Front => "front",
            Self::Side => "side",
        }
    }
}

/// An explicit camera: orbit angles and distance about a target point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    pub yaw_deg: f64,
    pub pitch_deg: f64,
    pub distance_mm: f64,
    pub target_mm: [f64; 3],
}

impl CameraSpec {
    /// Whether every number is finite, the distance positive and the pitch within ±90°
    /// (the message names the fields).
    pub fn check(&self) -> Result<(), String> {
        let ok = [self.yaw_deg, self.pitch_deg, self.distance_mm]
            .iter()
            .chain(&self.target_mm)
            .all(|v| v.is_finite())
            && self.distance_mm > 0.0
            && self.pitch_deg.abs() <= 90.0;
        if ok {
            Ok(())
        } else {
            Err("yaw_deg, pitch_deg (±90), distance_mm (> 0) and target_mm must be finite".into())
        }
    }
}

/// How the scene is looked at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    Preset(ViewPreset),
    Camera(CameraSpec),
}

impl Default for View {
    /// The iso preset.
    fn default() -> Self {
        View::Preset(ViewPreset::Iso)
    }
}
