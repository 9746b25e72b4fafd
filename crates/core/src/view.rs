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

/// A section cut (docs/cli.md "Review mark-up"): the plane through the Z axis at the
/// azimuth ψ, shifted by `offset_mm` along its normal `(−sin ψ, cos ψ, 0)`; what lies
/// beyond it (`n·p > offset`) is removed and the solids it cuts are capped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    pub psi_deg: f64,
    #[serde(default)]
    pub offset_mm: f64,
}

impl Section {
    /// Parses `PSI_DEG[,OFFSET_MM]`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut it = text.split(',').map(str::trim);
        let num = |s: Option<&str>, what: &str| -> Result<Option<f64>, String> {
            match s {
                None => Ok(None),
                Some(s) => s
                    .parse::<f64>()
                    .map(Some)
                    .map_err(|_| format!("'{text}': the {what} '{s}' is not a number")),
            }
        };
        let psi = num(it.next(), "angle")?
            .ok_or_else(|| format!("'{text}': give PSI_DEG[,OFFSET_MM]"))?;
        let offset = num(it.next(), "offset")?.unwrap_or(0.0);
        if it.next().is_some() {
            return Err(format!(
                "'{text}': give PSI_DEG[,OFFSET_MM], two numbers at most"
            ));
        }
        Ok(Self {
            psi_deg: psi,
            offset_mm: offset,
        })
    }

    /// Refused: a non-finite angle or offset, an offset beyond the ring (`|offset| >
    /// rho_max`: the plane would miss the task ring altogether).
    pub fn check(&self, rho_max_mm: f64) -> Result<(), String> {
        if !self.psi_deg.is_finite() {
            return Err(format!("the angle {} is not a finite number", self.psi_deg));
        }
        if !self.offset_mm.is_finite() {
            return Err(format!(
                "the offset {} is not a finite number",
                self.offset_mm
            ));
        }
        if self.offset_mm.abs() > rho_max_mm {
            return Err(format!(
                "the offset {} mm is beyond the ring (|offset| ≤ ρ_max = {rho_max_mm} mm)",
                self.offset_mm
            ));
        }
        Ok(())
    }

    /// The plane `(n, d)`: removed where `n·p > d`.
    pub fn plane(&self) -> ([f64; 3], f64) {
        let (s, c) = self.psi_deg.to_radians().sin_cos();
        ([-s, c, 0.0], self.offset_mm)
    }
}
