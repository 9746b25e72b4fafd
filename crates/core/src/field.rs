//! What a map shows (docs/cli.md `--map`): one of the pose fields σ(δα), σ(δφ), σ(Δr), one
//! source's sensitivity, a comparison's ratio, a kind's share of the variance, or a run's
//! result (Monte Carlo yield, calibration error). Plain data, read and written as the text
//! `alpha | phi | position | source:NAME | share:alpha|phi:KIND`.

use crate::analysis::sensitivity::PoseField;
use crate::error_model::sources::{self, N_POSITION};

/// Which field colours the ring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FieldKind {
    /// `σ(δα)`, `σ(δφ)` or `σ(Δr)` for the current tolerances.
    Pose(PoseField),
    /// `μ` of one source (48-column index): the orientation sensitivity
    /// `√(μ_α² + μ_φ²)` for an orientation source, `μ_r` for a position-only source.
    Source(usize),
    /// The comparison's ratio `σ_B / σ_A` of a pose field under one tolerance set, node by
    /// node over design A's task section (docs/cli.md "Comparing two designs").
    Ratio(PoseField),
    /// The share of kind `k` in the variance of a pose field at every node,
    /// `M_pk σ_k² / σ²(p)`, in % (docs/model.md §7).
    Share(PoseField, usize),
    /// The Monte Carlo yield per node (the app's last run), in %.
    Yield,
    /// The position error of P (µm, worst over eight azimuths) of the app's last
    /// calibration (docs/model.md §12): before it (`after: false`, the machine commanded by
    /// the nominal IK) or after it (the compensated IK: the true machine's error in a
    /// simulation, else the calibrated prediction's standard deviation).
    Calibration { after: bool },
}

/// Why a map's text was refused (the caller names the field or flag).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldError {
    #[error("'{0}': expected alpha, phi, position, source:NAME or share:alpha|phi:KIND")]
    Unknown(String),
    #[error(
        "'{0}': unknown source (sources: dld1, dg1, c1_r, …, dla1, db1_r, …; `fullcircle sensitivity` lists all 48)"
    )]
    UnknownSource(String),
}

impl FieldKind {
    /// Parses `alpha | phi | position | source:NAME`.
    pub fn parse(text: &str) -> Result<Self, FieldError> {
        match text {
            "alpha" => Ok(Self::Pose(PoseField::Alpha)),
            "phi" => Ok(Self::Pose(PoseField::Phi)),
            "position" => Ok(Self::Pose(PoseField::Position)),
            _ => {
                if let Some(name) = text.strip_prefix("source:") {
                    return sources::source_index(name)
                        .map(Self::Source)
                        .ok_or_else(|| FieldError::UnknownSource(text.to_string()));
                }
                let share = text.strip_prefix("share:").and_then(|rest| {
                    let (field, kind) = rest.split_once(':')?;
                    let field = match field {
                        "alpha" => PoseField::Alpha,
                        "phi" => PoseField::Phi,
                        _ => return None,
                    };
                    let k = sources::KINDS.iter().position(|n| *n == kind)?;
                    Some(Self::Share(field, k))
                });
                share.ok_or_else(|| FieldError::Unknown(text.to_string()))
            }
        }
    }

    /// The text [`Self::parse`] reads back: `alpha | phi | position | source:NAME`.
    pub fn arg(&self) -> String {
        match self {
            Self::Pose(PoseField::Alpha) => "alpha".into(),
            Self::Pose(PoseField::Phi) => "phi".into(),
            Self::Pose(PoseField::Position) => "position".into(),
            Self::Source(k) => format!("source:{}", sources::source_name(*k)),
            // A ratio is the pose field's map in compare mode.
            Self::Ratio(f) => Self::Pose(*f).arg(),
            Self::Share(f, k) => format!(
                "share:{}:{}",
                if *f == PoseField::Phi { "phi" } else { "alpha" },
                sources::KINDS[*k]
            ),
            // The yield belongs to a run, not to the review: saved as the tilt map.
            Self::Yield => "alpha".into(),
            // So does a calibration's error map: saved as the position map.
            Self::Calibration { .. } => "position".into(),
        }
    }

    /// The map a review saves for this one ([`Self::arg`] read back): a ratio as its pose
    /// field, a run's map (yield, calibration) as the pose map it stands on.
    pub fn saved(&self) -> Self {
        match self {
            Self::Ratio(f) => Self::Pose(*f),
            Self::Yield => Self::Pose(PoseField::Alpha),
            Self::Calibration { .. } => Self::Pose(PoseField::Position),
            other => *other,
        }
    }

    /// The pose field whose ratio a compare view shows for this map (`None` for a source
    /// map, which a compare view shows for design A alone).
    pub fn ratio(&self) -> Option<Self> {
        match self {
            Self::Pose(f) | Self::Ratio(f) => Some(Self::Ratio(*f)),
            Self::Source(_) | Self::Share(..) | Self::Yield | Self::Calibration { .. } => None,
        }
    }

    /// The map itself, a ratio read as its pose field.
    pub fn plain(&self) -> Self {
        match self {
            Self::Ratio(f) => Self::Pose(*f),
            other => *other,
        }
    }

    /// Name shown in the legend.
    pub fn label(&self) -> String {
        match self {
            Self::Pose(f) => f.label().to_string(),
            Self::Source(k) if *k >= N_POSITION => {
                format!("μ_θ({}) orientation sensitivity", sources::source_name(*k))
            }
            Self::Source(k) => format!("μ_r({}) position sensitivity", sources::source_name(*k)),
            Self::Ratio(f) => format!(
                "{} ratio B/A",
                match f {
                    PoseField::Alpha => "σ(δα) tilt",
                    PoseField::Phi => "σ(δφ) spin",
                    PoseField::Position => "σ(Δr) position",
                }
            ),
            Self::Share(f, k) => format!(
                "share of {} in {}²",
                sources::KINDS[*k],
                if *f == PoseField::Phi {
                    "σ(δφ)"
                } else {
                    "σ(δα)"
                }
            ),
            Self::Yield => "Monte Carlo yield (|δα| ≤ 3[σ_α], |θ_z| ≤ 3[σ_φ])".into(),
            Self::Calibration { after: false } => "|ΔP| before calibration (nominal IK)".into(),
            Self::Calibration { after: true } => "|ΔP| after calibration (compensated IK)".into(),
        }
    }

    /// Unit shown in the legend.
    pub fn unit(&self) -> String {
        match self {
            Self::Pose(f) => f.unit().to_string(),
            Self::Source(k) => {
                let out = if *k >= N_POSITION { "µrad" } else { "µm" };
                format!("{out}/{}", sources::source_unit(*k))
            }
            Self::Ratio(_) => "×".into(),
            Self::Share(..) | Self::Yield => "%".into(),
            Self::Calibration { .. } => "µm".into(),
        }
    }
}

impl Default for FieldKind {
    /// The tilt map, σ(δα).
    fn default() -> Self {
        Self::Pose(PoseField::Alpha)
    }
}

impl serde::Serialize for FieldKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.arg())
    }
}

impl<'de> serde::Deserialize<'de> for FieldKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        FieldKind::parse(&text).map_err(serde::de::Error::custom)
    }
}
