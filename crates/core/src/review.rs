//! The review document (docs/cli.md "Review files"): one TOML file that holds what a design
//! review looks at — the design (a file beside the review, or inline), a tolerance set, named
//! configurations (bookmarks) and the one shown, the map and the view. The command line and
//! the app read it alike; [`Review::resolve`] turns it into what the scene needs.
//!
//! One pipeline: [`ReviewFile`] is the file as serde reads *and* writes it; loading
//! ([`ReviewFile::load`], the only file I/O) is apart from building and checking the
//! document ([`Review::from_file`], [`Review::validate`], both pure); [`Review::to_file`]
//! gives back the file a document is saved as. One bookmark rule
//! ([`unreachable_bookmarks`]) serves reading, editing and saving.
//!
//! Every table is optional. A relative path inside a review is resolved against the review
//! file's folder, not the working directory. Anything malformed is refused with one line
//! naming the key.

use crate::analysis::allocation::{ToleranceTables, optimum};
use crate::analysis::distributions::Distribution;
use crate::analysis::sensitivity::N_KINDS;
use crate::design::{Design, DesignError};
use crate::error_model::sources::KINDS;
use crate::field::FieldKind;
use crate::kinematics::{self, Configuration, MotorAngles, Pose};
pub use crate::view::{CameraSpec, Section, View, ViewPreset};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

pub use crate::paths::{absolute, relative_from};
use crate::paths::{folder_of, real_folder, relative_to};

/// Why a review was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReviewError {
    /// The file could not be read or written.
    #[error("review file '{path}': {message}")]
    Io { path: String, message: String },
    /// Malformed TOML or a key that does not belong (the message names it).
    #[error("review file '{path}'{where_}: {message}")]
    Parse {
        path: String,
        where_: String,
        message: String,
    },
    /// A value that is not valid (the key is named first).
    #[error("review file '{path}': {key}: {message}")]
    Invalid {
        path: String,
        key: String,
        message: String,
    },
}

/// Where a configuration is: motor angles or a platform position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Place {
    /// `φ1, φ2, φ3`, degrees.
    Angles([f64; 3]),
    /// `x, y, z` of P, mm.
    Pose([f64; 3]),
}

/// A named configuration (a bookmark).
#[derive(Debug, Clone, PartialEq)]
pub struct NamedConfiguration {
    pub name: String,
    pub place: Place,
}

impl NamedConfiguration {
    /// The configuration it stands for on `design`.
    pub fn solve(&self, design: &Design) -> Result<Configuration, kinematics::KinematicsError> {
        match self.place {
            Place::Angles(deg) => {
                kinematics::forward(design, MotorAngles(deg.map(f64::to_radians)))
            }
            Place::Pose([x, y, z]) => kinematics::inverse(design, Pose::from_xyz(x, y, z)?),
        }
    }
}

/// Where the review's design comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum DesignSource {
    /// None given: the embedded default design.
    Default,
    /// A design file: the path as written in the review, and the design read from it.
    File { path: String, design: Design },
    /// A `[design]` table in the review.
    Inline(Design),
}

impl DesignSource {
    /// The design.
    pub fn design(&self) -> Design {
        self.as_design().clone()
    }

    /// The design, borrowed (the embedded default is read once).
    pub fn as_design(&self) -> &Design {
        static EMBEDDED: std::sync::LazyLock<Design> = std::sync::LazyLock::new(Design::embedded);
        match self {
            DesignSource::Default => &EMBEDDED,
            DesignSource::File { design, .. } | DesignSource::Inline(design) => design,
        }
    }

    /// The design file's path, if the design is one.
    pub fn file(&self) -> Option<&str> {
        match self {
            DesignSource::File { path, .. } => Some(path),
            _ => None,
        }
    }
}

/// The `[compare]` table: a second design B beside the review's design A (docs/cli.md
/// "Comparing two designs").
#[derive(Debug, Clone, PartialEq)]
pub struct Compare {
    /// A design file (relative to the review) or an inline `[compare.design]` table.
    pub design: DesignSource,
    /// Draw B as a translucent ghost at A's pose (default true).
    pub ghost: bool,
    /// The ring shows σ_B/σ_A of the map's pose field (default true; else A's map).
    pub ratio: bool,
}

impl Compare {
    /// A comparison with `design` in the default view (ghost and ratio map).
    pub fn of(design: DesignSource) -> Self {
        Self {
            design,
            ghost: true,
            ratio: true,
        }
    }
}

/// The `[optimisation]` table: the design search whose result is design B of the
/// `[compare]` table (docs/cli.md "optimize-design").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Optimisation {
    /// The dimensions varied (dotted names).
    pub vary: Vec<String>,
    /// ± this percentage of the start.
    pub range_pct: f64,
    pub grid: String,
    pub clearance_mm: f64,
    pub seed: u64,
    pub evaluations: usize,
    /// The certified optimal cost of the start and of the best design, on 71×41.
    pub start_cost: f64,
    pub best_cost: f64,
}

impl Optimisation {
    /// Checks the table on its own: every varied name a dimension, the range in (0, 100) %,
    /// every number finite.
    pub fn check(&self) -> Result<(), Invalid> {
        use crate::analysis::design_opt::DIMENSIONS;
        if self.vary.iter().any(|v| !DIMENSIONS.contains(&v.as_str())) {
            return Err(Invalid::new(
                "optimisation.vary",
                format!("every name must be one of {}", DIMENSIONS.join(", ")),
            ));
        }
        let finite = [
            self.range_pct,
            self.clearance_mm,
            self.start_cost,
            self.best_cost,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !(finite && self.range_pct > 0.0 && self.range_pct < 100.0) {
            return Err(Invalid::new(
                "optimisation",
                "range_pct must be in (0, 100) and every number finite",
            ));
        }
        Ok(())
    }
}

pub use crate::calibration::io::ReviewCalibration;

/// A review document: what the command line, the app and the report look at, validated.
/// [`Review::to_file`] gives the file it is saved as; reading that file back gives an equal
/// document.
#[derive(Debug, Clone, PartialEq)]
pub struct Review {
    pub name: String,
    pub design: DesignSource,
    /// σ per kind of the review's tolerance set (`None`: the certified optimum).
    pub sigma: Option<[f64; N_KINDS]>,
    /// The tolerance set's process capability (`[review] cp`), per-kind distributions
    /// (`[distribution]`) and mean shifts (`[shift]`).
    pub cp: Option<f64>,
    pub distribution: [Option<Distribution>; N_KINDS],
    /// Kinds drawn from measured parts (`[distribution] kind = { file = … }`) in Monte
    /// Carlo, the file resolved against the review's folder when read.
    pub parts: [Option<crate::analysis::distributions::PartsSample>; N_KINDS],
    pub shift: [f64; N_KINDS],
    /// The `[tolerance]` table the set came from (±T per kind, σ = T/(3·cp)), so another Cp
    /// reads it anew; written back as it was read while σ is still what it gives.
    pub tolerance: Option<[f64; N_KINDS]>,
    /// The map (`None`: alpha).
    pub map: Option<FieldKind>,
    /// `None`: the iso preset.
    pub view: Option<View>,
    /// The section cut of the view (`[review] section`; `None`: none).
    pub section: Option<Section>,
    pub configurations: Vec<NamedConfiguration>,
    /// The configuration shown (a name in [`Self::configurations`]).
    pub current: Option<String>,
    /// A second design to compare with (`[compare]`).
    pub compare: Option<Compare>,
    /// The design search that found design B (`[optimisation]`).
    pub optimisation: Option<Optimisation>,
    /// The built machine's measurements (`[calibration]`).
    pub calibration: Option<ReviewCalibration>,
    /// The correlation of the orientation sources (`[correlation]`; independent by
    /// default).
    pub correlation: crate::analysis::correlation::Correlation,
    /// The selective assembly of the struts (`[assembly]`).
    pub assembly: Option<crate::assembly::ReviewAssembly>,
    /// The review's notes (`[[note]]`), in order.
    pub notes: Vec<crate::notes::Note>,
}

impl Default for Review {
    fn default() -> Self {
        Self {
            name: "review".into(),
            design: DesignSource::Default,
            sigma: None,
            cp: None,
            distribution: [None; N_KINDS],
            parts: Default::default(),
            shift: [0.0; N_KINDS],
            tolerance: None,
            map: None,
            view: None,
            section: None,
            configurations: Vec::new(),
            current: None,
            compare: None,
            optimisation: None,
            calibration: None,
            correlation: Default::default(),
            assembly: None,
            notes: Vec::new(),
        }
    }
}

/// The review file as TOML has it (docs/cli.md "Review files"): serde reads it and writes
/// it, so what is written is what is read. Nothing here is checked beyond its types;
/// [`Review::from_file`] does that.
#[derive(Debug, Default, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReviewFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub review: Option<Header>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<Design>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<BTreeMap<String, f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<BTreeMap<String, f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distribution: Option<BTreeMap<String, crate::analysis::distributions::DistributionEntry>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shift: Option<BTreeMap<String, f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera: Option<CameraSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<CompareFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimisation: Option<Optimisation>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<CalibrationFile>,
    /// The correlation of the orientation sources (docs/model.md §14).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correlation: Option<crate::analysis::correlation::CorrelationTable>,
    /// The selective assembly (docs/model.md §16).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assembly: Option<crate::assembly::AssemblyFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub configuration: Vec<ConfigurationFile>,
    /// The notes (docs/cli.md "Review mark-up").
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub note: Vec<crate::notes::NoteFile>,
}

/// The `[review]` table.
#[derive(Debug, Default, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub section: Option<Section>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cp: Option<f64>,
}

/// The `[calibration]` table.
#[derive(Debug, Default, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationFile {
    pub measurements: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub register: Option<bool>,
    /// A foreign header's names: `{ phi1 = "J1", … }` (the keys of `--columns`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub columns: Option<BTreeMap<String, String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_unit: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_unit: Option<String>,
    /// The unit of a mapped uncertainty column (`um`, `mm`, `m`, `in`; `--u-unit`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_unit: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robust: Option<bool>,
    /// `[UM, URAD]`, `"auto"` or `"none"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior: Option<toml::Value>,
    /// Held-out measurements (relative to the review file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validate: Option<String>,
}

impl CalibrationFile {
    /// How the table says to read and calibrate its measurements; an error names the key.
    pub fn layout_and_settings(
        &self,
    ) -> Result<(crate::calibration::io::Layout, crate::calibration::Settings), Invalid> {
        use crate::calibration::io::{AngleUnit, Layout, LengthUnit, Role, UncertaintyUnit};
        use crate::calibration::{Prior, Settings};
        let mut layout = Layout::default();
        for (k, name) in self.columns.iter().flatten() {
            let role = Role::ALL.iter().find(|r| r.key() == k).ok_or_else(|| {
                let keys: Vec<&str> = Role::ALL.iter().map(|r| r.key()).collect();
                Invalid::new(
                    &format!("calibration.columns.{k}"),
                    format!("not one of {}", keys.join(", ")),
                )
            })?;
            if name.trim().is_empty() {
                return Err(Invalid::new(
                    &format!("calibration.columns.{k}"),
                    "the column name is empty",
                ));
            }
            layout.columns.insert(*role, name.clone());
        }
        if let Some(u) = &self.length_unit {
            layout.length_unit = LengthUnit::parse(u).ok_or_else(|| {
                Invalid::new(
                    "calibration.length_unit",
                    format!("'{u}': give mm, m or in"),
                )
            })?;
        }
        if let Some(u) = &self.angle_unit {
            layout.angle_unit = AngleUnit::parse(u).ok_or_else(|| {
                Invalid::new("calibration.angle_unit", format!("'{u}': give deg or rad"))
            })?;
        }
        if let Some(u) = &self.u_unit {
            layout.u_unit = UncertaintyUnit::parse(u).ok_or_else(|| {
                Invalid::new("calibration.u_unit", format!("'{u}': give um, mm, m or in"))
            })?;
        }
        let prior = match &self.prior {
            None => Prior::None,
            Some(toml::Value::String(s)) if s == "auto" => Prior::Auto,
            Some(toml::Value::String(s)) if s == "none" => Prior::None,
            Some(toml::Value::Array(a)) => {
                let v: Option<Vec<f64>> = a
                    .iter()
                    .map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
                    .collect();
                match v.as_deref() {
                    Some([um, urad]) => Prior::given(*um, *urad)
                        .map_err(|e| Invalid::new("calibration.prior", e))?,
                    _ => {
                        return Err(Invalid::new(
                            "calibration.prior",
                            "give [UM, URAD], \"auto\" or \"none\"",
                        ));
                    }
                }
            }
            Some(_) => {
                return Err(Invalid::new(
                    "calibration.prior",
                    "give [UM, URAD], \"auto\" or \"none\"",
                ));
            }
        };
        Ok((
            layout,
            Settings {
                register: self.register.unwrap_or(false),
                robust: self.robust.unwrap_or(true),
                prior,
            },
        ))
    }

    /// The table of a review's calibration (defaults left out).
    pub fn of(c: &ReviewCalibration) -> Self {
        use crate::calibration::Prior;
        let l = &c.layout;
        Self {
            measurements: c.measurements.display().to_string(),
            register: c.settings.register.then_some(true),
            columns: (!l.columns.is_empty()).then(|| {
                (l.columns.iter())
                    .map(|(r, n)| (r.key().to_string(), n.clone()))
                    .collect()
            }),
            length_unit: (l.length_unit != Default::default())
                .then(|| l.length_unit.name().to_string()),
            angle_unit: (l.angle_unit != Default::default())
                .then(|| l.angle_unit.name().to_string()),
            u_unit: (l.u_unit != Default::default()).then(|| l.u_unit.name().to_string()),
            robust: (!c.settings.robust).then_some(false),
            prior: match c.settings.prior {
                Prior::None => None,
                Prior::Auto => Some(toml::Value::String("auto".into())),
                Prior::Given([um, urad]) => Some(toml::Value::Array(vec![
                    toml::Value::Float(um),
                    toml::Value::Float(urad),
                ])),
            },
            validate: c.validate.as_ref().map(|v| v.display().to_string()),
        }
    }
}

/// The `[compare]` table.
#[derive(Debug, Default, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareFile {
    /// A path (string) or an inline design (table).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<toml::Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ghost: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ratio: Option<bool>,
}

/// One `[[configuration]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigurationFile {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angles_deg: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose_mm: Option<[f64; 3]>,
}

impl ReviewFile {
    /// Decodes review text (types and keys only); `origin` names it in messages.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ReviewError> {
        toml::from_str(text).map_err(|e| {
            let (where_, message) = crate::design::toml_error_parts(text, &e);
            ReviewError::Parse {
                path: origin.to_string(),
                where_,
                message,
            }
        })
    }

    /// The file's TOML text.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// Reads the files the review refers to (I/O only): the design files of A and B and the
    /// measurements, each against `base`, the review's folder.
    pub fn load(&self, base: &Path) -> Result<Inputs, Invalid> {
        let header = self.review.clone().unwrap_or_default();
        let design = (header.design.as_deref())
            .map(|p| {
                Design::from_file(&relative_to(base, p))
                    .map_err(|e| Invalid::new("review.design", e))
            })
            .transpose()?;
        let compare = match self.compare.as_ref().and_then(|c| c.design.as_ref()) {
            Some(toml::Value::String(p)) => Some(
                Design::from_file(&relative_to(base, p))
                    .map_err(|e| Invalid::new("compare.design", e))?,
            ),
            _ => None,
        };
        // The meshes of inline designs A and B.
        let design_meshes = match &self.design {
            Some(d) if !d.meshes.parts.is_empty() => {
                let mut d = d.clone();
                d.load_meshes(base)
                    .map_err(|e| Invalid::new("design.meshes", e))?;
                d.meshes.loaded
            }
            _ => None,
        };
        let compare_meshes = match self.compare.as_ref().and_then(|c| c.design.as_ref()) {
            Some(toml::Value::Table(t)) if t.contains_key("meshes") => {
                let mut d = Design {
                    meshes: crate::mesh::spec::MeshTable::from_value(&t["meshes"])
                        .map_err(|m| Invalid::new("compare.design", m))?,
                    ..Design::default()
                };
                d.load_meshes(base)
                    .map_err(|e| Invalid::new("compare.design.meshes", e))?;
                d.meshes.loaded
            }
            _ => None,
        };
        let calibration = match self.calibration.as_ref() {
            Some(c) => {
                let (layout, settings) = c.layout_and_settings()?;
                let path = relative_to(base, &c.measurements);
                let validate = c.validate.as_deref().map(|v| relative_to(base, v));
                Some(
                    ReviewCalibration::read(&path, layout, settings, validate.as_deref())
                        .map_err(|e| Invalid::new(&format!("calibration.{}", e.key), e.message))?,
                )
            }
            None => None,
        };
        let struts = match self.assembly.as_ref().and_then(|a| a.struts.as_deref()) {
            Some(p) => Some(
                crate::assembly::StrutsFile::read(&absolute(&relative_to(base, p)))
                    .map_err(|m| Invalid::new("assembly.struts", m))?,
            ),
            None => None,
        };
        let mut parts = Vec::new();
        for (key, entry) in self.distribution.iter().flatten() {
            if let crate::analysis::distributions::DistributionEntry::File { file } = entry {
                let Some(k) = crate::error_model::sources::kind_index(key) else {
                    continue;
                };
                let sample = crate::analysis::distributions::read_parts(
                    &absolute(&relative_to(base, file)),
                    file,
                )
                .map_err(|m| Invalid::new(&format!("distribution.{key}"), m))?;
                parts.push((k, sample));
            }
        }
        Ok(Inputs {
            design,
            compare,
            calibration,
            struts,
            parts,
            design_meshes,
            compare_meshes,
        })
    }
}

/// What a review file refers to, read from disk ([`ReviewFile::load`]).
#[derive(Debug, Clone, Default)]
pub struct Inputs {
    /// Design A's file (`review.design`).
    pub design: Option<Design>,
    /// Design B's file (`compare.design = "…"`).
    pub compare: Option<Design>,
    /// The measurements (`[calibration]`).
    pub calibration: Option<ReviewCalibration>,
    /// The `[assembly]` struts file.
    pub struts: Option<crate::assembly::StrutsFile>,
    /// The parts files of `[distribution]` (kind, sample).
    pub parts: Vec<(usize, crate::analysis::distributions::PartsSample)>,
    /// The meshes of an inline design A (`[design.meshes]`).
    pub design_meshes: Option<std::sync::Arc<crate::mesh::Loaded>>,
    /// The meshes of an inline design B (`[compare.design.meshes]`).
    pub compare_meshes: Option<std::sync::Arc<crate::mesh::Loaded>>,
}

/// A value that is not valid, with the key it belongs to (dotted, as in the file).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct Invalid {
    pub key: String,
    pub message: String,
}

impl Invalid {
    fn new(key: &str, message: impl std::fmt::Display) -> Self {
        Self {
            key: key.to_string(),
            message: message.to_string(),
        }
    }

    fn in_file(self, origin: &str) -> ReviewError {
        ReviewError::Invalid {
            path: origin.to_string(),
            key: self.key,
            message: self.message,
        }
    }
}

/// The bookmark rule, one for every place a review is read, edited or saved: a bookmark
/// stays only where the review's design reaches it. Returns the index and the reason of
/// each bookmark the design cannot reach, in order.
pub fn unreachable_bookmarks(
    design: &Design,
    configurations: &[NamedConfiguration],
) -> Vec<(usize, String)> {
    (configurations.iter().enumerate())
        .filter_map(|(i, c)| c.solve(design).err().map(|e| (i, e.to_string())))
        .collect()
}

/// The bookmark rule applied after a design change: removes the bookmarks `design` cannot
/// reach ([`unreachable_bookmarks`]), and `current` when it named one of them; says which.
pub fn apply_bookmark_rule(
    design: &Design,
    configurations: &mut Vec<NamedConfiguration>,
    current: &mut Option<String>,
) -> BookmarkOutcome {
    let gone = unreachable_bookmarks(design, configurations);
    let mut outcome = BookmarkOutcome::default();
    for (i, _) in gone.iter().rev() {
        let c = configurations.remove(*i);
        if current.as_deref() == Some(c.name.as_str()) {
            *current = None;
            outcome.current_cleared = true;
        }
        outcome.removed.insert(0, c.name);
    }
    outcome
}

/// What the bookmark rule did to a document after its design changed.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct BookmarkOutcome {
    /// The bookmarks the new design cannot reach, removed (names, in order).
    pub removed: Vec<String>,
    /// `current` named one of them and was cleared.
    pub current_cleared: bool,
}

impl BookmarkOutcome {
    /// Nothing was removed.
    pub fn is_empty(&self) -> bool {
        self.removed.is_empty()
    }
}

/// What a caller puts in place of the review's own choices before resolving (the command
/// line's explicit flags; the app passes none).
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    pub design: Option<DesignSource>,
    /// The configuration shown, solved by the caller.
    pub config: Option<Configuration>,
    pub map: Option<FieldKind>,
    pub view: Option<View>,
    pub section: Option<Section>,
    pub sigma: Option<[f64; N_KINDS]>,
    pub compare: Option<Compare>,
    /// A correlation of the orientation sources that wins over the review's.
    pub correlation: Option<crate::analysis::correlation::Correlation>,
}

/// What a review gives the scene: everything resolved, nothing left to look up.
#[derive(Debug, Clone)]
pub struct Resolved {
    pub design: Design,
    pub sigma: [f64; N_KINDS],
    /// Where σ came from, for people ("the review's tolerance set", "the certified optimum").
    pub sigma_source: String,
    /// The configuration shown: the review's current one, else the design's default pose.
    pub config: Configuration,
    pub field: FieldKind,
    pub view: View,
    /// The section cut (`None`: the whole scene).
    pub section: Option<Section>,
    /// The compared design B with what is shown of it (ghost, ratio).
    pub compare: Option<Compare>,
    /// The correlation of the orientation sources the maps are under.
    pub correlation: crate::analysis::correlation::Correlation,
    /// The review's notes (pinned in the snapshot unless `--notes off`).
    pub notes: Vec<crate::notes::Note>,
}

/// Why a review could not be resolved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResolveError {
    #[error("certified optimum: {0}")]
    Optimum(String),
    #[error("review.current '{name}': {message}")]
    Current { name: String, message: String },
    #[error("default pose of the design: {0}")]
    DefaultPose(String),
}

impl ReviewFile {
    /// Every path the file names, rewritten: `f(path)` for the design files of A and B,
    /// the measurements, the held-out measurements and (with `parts`) the parts files.
    fn map_paths(&mut self, f: &dyn Fn(&str) -> String, parts: bool) {
        if let Some(h) = &mut self.review
            && let Some(d) = &mut h.design
        {
            *d = f(d);
        }
        if let Some(c) = &mut self.compare
            && let Some(toml::Value::String(d)) = &mut c.design
        {
            *d = f(d);
        }
        // The mesh files of inline designs (a design file's own are relative to it).
        if let Some(d) = &mut self.design {
            d.meshes.map_paths(f);
        }
        if let Some(c) = &mut self.compare
            && let Some(toml::Value::Table(t)) = &mut c.design
            && let Some(toml::Value::Table(meshes)) = t.get_mut("meshes")
        {
            for (key, v) in meshes.iter_mut() {
                match v {
                    toml::Value::String(p) if key != "unit" => *p = f(p),
                    toml::Value::Table(e) => {
                        if let Some(toml::Value::String(p)) = e.get_mut("file") {
                            *p = f(p);
                        }
                    }
                    _ => {}
                }
            }
        }
        if let Some(a) = &mut self.assembly
            && let Some(p) = &mut a.struts
        {
            *p = f(p);
        }
        if let Some(c) = &mut self.calibration {
            c.measurements = f(&c.measurements);
            if let Some(v) = &mut c.validate {
                *v = f(v);
            }
        }
        for entry in (self.distribution.iter_mut())
            .flat_map(|d| d.values_mut())
            .filter(|_| parts)
        {
            if let crate::analysis::distributions::DistributionEntry::File { file } = entry {
                *file = f(file);
            }
        }
    }

    /// Its paths made absolute against `base`, the folder the file is read from (a parts
    /// file keeps the name the table gives it, which `--json` shows; it is read from its
    /// absolute path, [`Self::load`]).
    pub fn resolve_paths(&mut self, base: &Path) {
        // The folder as the file system has it (links followed), so a `..` after it means
        // what it means to the OS.
        let base = real_folder(base);
        self.map_paths(&|p| crate::paths::resolved(&base, p), false);
    }

    /// Its absolute paths (as a read review holds them) made relative to `folder`, where
    /// the file is written; a relative one (a document built by hand) is already relative
    /// to the file and stays as it is.
    pub fn relative_paths(&mut self, folder: &Path) {
        self.map_paths(&|p| crate::paths::relative_for(folder, p), true);
    }
}

impl Review {
    /// Reads and checks a review file; relative paths in it are taken from its folder.
    pub fn read(path: &Path) -> Result<Self, ReviewError> {
        let text = crate::files::read_text(path, crate::files::INPUT_LIMIT).map_err(|e| {
            ReviewError::Io {
                path: path.display().to_string(),
                message: e.to_string(),
            }
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::parse(&text, &path.display().to_string(), base)
    }

    /// Parses and checks review text; `origin` names it in messages and `base` is the
    /// folder relative paths are resolved against: decode ([`ReviewFile::from_toml`]), load
    /// what it refers to ([`ReviewFile::load`]), build ([`Self::from_file`]) and check
    /// ([`Self::validate`]).
    pub fn parse(text: &str, origin: &str, base: &Path) -> Result<Self, ReviewError> {
        let mut file = ReviewFile::from_toml(text, origin)?;
        // Every path absolute: the document is the same wherever it was read from.
        file.resolve_paths(base);
        let inputs = file.load(base).map_err(|e| e.in_file(origin))?;
        let review = Self::from_file(file, inputs).map_err(|e| e.in_file(origin))?;
        review.validate().map_err(|e| e.in_file(origin))?;
        Ok(review)
    }

    /// The document of a decoded file and what it refers to (pure): each value is checked
    /// on its own; [`Self::validate`] checks the document as a whole.
    pub fn from_file(raw: ReviewFile, inputs: Inputs) -> Result<Self, Invalid> {
        let invalid = |key: &str, message: String| Invalid::new(key, message);
        let header = raw.review.unwrap_or_default();
        let design = match (header.design, raw.design) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "review.design",
                    "give a design file or an inline [design] table, not both".into(),
                ));
            }
            (Some(p), None) => match inputs.design {
                Some(design) => DesignSource::File { path: p, design },
                None => return Err(invalid("review.design", format!("'{p}' was not read"))),
            },
            (None, Some(mut d)) => {
                d.validate()
                    .map_err(|e: DesignError| invalid("design", e.to_string()))?;
                d.meshes.loaded = inputs.design_meshes.clone();
                DesignSource::Inline(d)
            }
            (None, None) => DesignSource::Default,
        };
        if let Some(cp) = header.cp {
            crate::analysis::allocation::check_cp(cp).map_err(|m| invalid("review.cp", m))?;
        }
        let extras = raw.distribution.is_some() || raw.shift.is_some();
        let tolerance_table = raw
            .tolerance
            .as_ref()
            .map(|t| std::array::from_fn(|k| t.get(KINDS[k]).copied().unwrap_or(f64::NAN)));
        let tables = ToleranceTables {
            cp: header.cp,
            tolerance: raw.tolerance,
            sigma: raw.sigma,
            distribution: raw.distribution,
            shift: raw.shift,
            correlation: None,
        };
        let correlation = match &raw.correlation {
            Some(t) => crate::analysis::correlation::Correlation::from_table(t)
                .map_err(|e| invalid(&e.key, e.message))?,
            None => Default::default(),
        };
        let set = if tables.is_empty() {
            if extras {
                return Err(invalid(
                    "tolerance set",
                    "[distribution] and [shift] need a [sigma] or [tolerance] table".into(),
                ));
            }
            None
        } else {
            Some(tables.set(None).map_err(|m| invalid("tolerance set", m))?)
        };
        let map = (header.map.as_deref())
            .map(FieldKind::parse)
            .transpose()
            .map_err(|e| invalid("review.map", e.to_string()))?;
        let section = match header.section {
            Some(s) => {
                s.check(design.as_design().task.rho_max)
                    .map_err(|m| invalid("review.section", m))?;
                Some(s)
            }
            None => None,
        };
        let view = match (header.view, raw.camera) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "review.view",
                    "give a view preset or a [camera] table, not both".into(),
                ));
            }
            (Some(v), None) => Some(View::Preset(ViewPreset::parse(&v).ok_or_else(|| {
                invalid(
                    "review.view",
                    format!("'{v}': expected iso, top, front or side"),
                )
            })?)),
            (None, Some(c)) => {
                c.check().map_err(|m| invalid("camera", m))?;
                Some(View::Camera(c))
            }
            (None, None) => None,
        };
        let notes = {
            let names: Vec<&str> = raw.configuration.iter().map(|c| c.name.as_str()).collect();
            crate::notes::check_notes(&raw.note, &names).map_err(|(key, m)| invalid(&key, m))?
        };
        let mut configurations: Vec<NamedConfiguration> = Vec::new();
        for (i, c) in raw.configuration.into_iter().enumerate() {
            let key = configuration_key(i, &c.name);
            let place = match (c.angles_deg, c.pose_mm) {
                (Some(a), None) => Place::Angles(a),
                (None, Some(p)) => Place::Pose(p),
                (Some(_), Some(_)) => {
                    return Err(invalid(&key, "give angles_deg or pose_mm, not both".into()));
                }
                (None, None) => {
                    return Err(invalid(&key, "needs angles_deg or pose_mm".into()));
                }
            };
            if c.name.trim().is_empty() {
                return Err(invalid(&key, "the name is empty".into()));
            }
            if configurations.iter().any(|o| o.name == c.name) {
                return Err(invalid(
                    &key,
                    "a configuration of that name comes earlier".into(),
                ));
            }
            configurations.push(NamedConfiguration {
                name: c.name,
                place,
            });
        }
        let compare = match raw.compare {
            None => None,
            Some(c) => {
                let design = match c.design {
                    None => {
                        return Err(invalid(
                            "compare.design",
                            "give design B as a file (design = \"b.toml\") or an inline [compare.design] table".into(),
                        ));
                    }
                    Some(toml::Value::String(p)) => match inputs.compare {
                        Some(design) => DesignSource::File { path: p, design },
                        None => {
                            return Err(invalid("compare.design", format!("'{p}' was not read")));
                        }
                    },
                    Some(toml::Value::Table(t)) => {
                        let mut d: Design =
                            toml::Value::Table(t)
                                .try_into()
                                .map_err(|e: toml::de::Error| {
                                    invalid("compare.design", e.message().trim().to_string())
                                })?;
                        d.validate()
                            .map_err(|e| invalid("compare.design", e.to_string()))?;
                        d.meshes.loaded = inputs.compare_meshes.clone();
                        DesignSource::Inline(d)
                    }
                    Some(other) => {
                        return Err(invalid(
                            "compare.design",
                            format!(
                                "expected a file name or a table, found a {}",
                                other.type_str()
                            ),
                        ));
                    }
                };
                Some(Compare {
                    design,
                    ghost: c.ghost.unwrap_or(true),
                    ratio: c.ratio.unwrap_or(true),
                })
            }
        };
        if let Some(o) = &raw.optimisation {
            o.check()?;
        }
        let assembly = match &raw.assembly {
            Some(a) => Some(
                crate::assembly::ReviewAssembly::from_file(a, inputs.struts)
                    .map_err(|(key, m)| invalid(&key, m))?,
            ),
            None => None,
        };
        Ok(Self {
            name: header.name.unwrap_or_else(|| "review".into()),
            design,
            sigma: set.map(|s| s.sigma),
            cp: header.cp,
            distribution: set.map_or([None; N_KINDS], |s| s.distribution),
            parts: {
                let mut p: [Option<crate::analysis::distributions::PartsSample>; N_KINDS] =
                    Default::default();
                for (k, sample) in inputs.parts {
                    p[k] = Some(sample);
                }
                p
            },
            shift: set.map_or([0.0; N_KINDS], |s| s.shift),
            tolerance: tolerance_table,
            map,
            view,
            section,
            configurations,
            current: header.current,
            compare,
            optimisation: raw.optimisation,
            calibration: inputs.calibration,
            correlation,
            assembly,
            notes,
        })
    }

    /// Checks the document as a whole (pure, no file read): design A and design B each
    /// reach their task section, every bookmark is reachable on design A (the bookmark rule,
    /// [`unreachable_bookmarks`]), `current` names a bookmark, and an `[optimisation]` has
    /// the `[compare]` that holds its result. What the app saves passes it.
    pub fn validate(&self) -> Result<(), Invalid> {
        let design = self.design.design();
        if !reaches_task_section(&design) {
            let key = match self.design {
                DesignSource::File { .. } => "review.design",
                _ => "design",
            };
            return Err(Invalid::new(
                key,
                "no node of the design's task section is reachable",
            ));
        }
        if let Some(c) = &self.compare
            && !reaches_task_section(&c.design.design())
        {
            return Err(Invalid::new(
                "compare.design",
                "no node of design B's task section is reachable",
            ));
        }
        if let Some((i, message)) = unreachable_bookmarks(&design, &self.configurations)
            .into_iter()
            .next()
        {
            let key = configuration_key(i, &self.configurations[i].name);
            return Err(Invalid::new(&key, message));
        }
        if self.optimisation.is_some() && self.compare.is_none() {
            return Err(Invalid::new(
                "optimisation",
                "needs the [compare] table that holds its result",
            ));
        }
        let mut ids = std::collections::HashSet::new();
        for n in &self.notes {
            if !ids.insert(n.id.as_str()) {
                return Err(Invalid::new(
                    &format!("note '{}'.id", n.id),
                    "the id is given twice (a note's id is unique in the review)",
                ));
            }
            if let Some(c) = &n.configuration
                && !self.configurations.iter().any(|b| &b.name == c)
            {
                return Err(Invalid::new(
                    &format!("note '{}'.configuration", n.id),
                    format!("'{c}' names no [[configuration]]"),
                ));
            }
        }
        if let Some(cur) = &self.current
            && !self.configurations.iter().any(|c| &c.name == cur)
        {
            return Err(Invalid::new(
                "review.current",
                format!("'{cur}' names no [[configuration]]"),
            ));
        }
        Ok(())
    }

    /// Applies the bookmark rule after design A changed ([`apply_bookmark_rule`]); a note
    /// about a bookmark removed keeps its anchor and is about no configuration.
    pub fn apply_bookmark_rule(&mut self) -> BookmarkOutcome {
        let design = self.design.design();
        let outcome = apply_bookmark_rule(&design, &mut self.configurations, &mut self.current);
        self.forget_gone_bookmarks_in_notes();
        outcome
    }

    /// A note about a bookmark the review no longer has is about no configuration.
    pub fn forget_gone_bookmarks_in_notes(&mut self) {
        for n in &mut self.notes {
            if let Some(c) = &n.configuration
                && !self.configurations.iter().any(|b| &b.name == c)
            {
                n.configuration = None;
            }
        }
    }

    /// The file this document is saved as ([`Self::from_file`] of it gives it back).
    pub fn to_file(&self) -> ReviewFile {
        // Every field is named here, so a field added to the review does not build until it
        // is written (from_file's struct literal does the same for reading).
        let Review {
            name: _,
            design: _,
            sigma: _,
            cp: _,
            distribution: _,
            parts: _,
            shift: _,
            tolerance: _,
            map: _,
            view: _,
            section: _,
            configurations: _,
            current: _,
            compare: _,
            optimisation: _,
            calibration: _,
            correlation: _,
            assembly: _,
            notes: _,
        } = self;
        let kind_map = |f: &dyn Fn(usize) -> Option<f64>| -> BTreeMap<String, f64> {
            (0..N_KINDS)
                .filter_map(|k| f(k).map(|v| (KINDS[k].to_string(), v)))
                .collect()
        };
        let design_value = |d: &Design| toml::Value::try_from(d).ok();
        let header = Header {
            name: Some(self.name.clone()),
            design: match &self.design {
                DesignSource::File { path, .. } => Some(path.clone()),
                _ => None,
            },
            map: self.map.map(|m| m.arg()),
            view: match &self.view {
                Some(View::Preset(p)) => Some(p.name().to_string()),
                _ => None,
            },
            section: self.section,
            current: self.current.clone(),
            cp: self.cp,
        };
        // The `[tolerance]` table as read, while σ is still what it gives at the review's
        // Cp (σ = T·(1/(3·cp)), as reading computes it); else `[sigma]`.
        let factor = 1.0 / (3.0 * self.cp.unwrap_or(1.0));
        let tolerance = self
            .tolerance
            .filter(|t| self.sigma == Some(t.map(|v| v * factor)));
        let sigma = match tolerance {
            Some(_) => None,
            None => self.sigma.map(|s| kind_map(&|k| Some(s[k]))),
        };
        use crate::analysis::distributions::DistributionEntry;
        let distribution = (self.sigma.is_some()
            && (self.distribution.iter().any(Option::is_some)
                || self.parts.iter().any(Option::is_some)))
        .then(|| {
            (0..N_KINDS)
                .filter_map(|k| match (&self.parts[k], self.distribution[k]) {
                    (Some(p), _) => Some((
                        KINDS[k].to_string(),
                        DistributionEntry::File {
                            file: p.path.display().to_string(),
                        },
                    )),
                    (None, Some(d)) => Some((
                        KINDS[k].to_string(),
                        DistributionEntry::Name(d.name().to_string()),
                    )),
                    (None, None) => None,
                })
                .collect()
        });
        let shift = (self.sigma.is_some() && self.shift.iter().any(|s| *s != 0.0))
            .then(|| kind_map(&|k| (self.shift[k] != 0.0).then_some(self.shift[k])));
        ReviewFile {
            review: Some(header),
            design: match &self.design {
                DesignSource::Inline(d) => Some(d.clone()),
                _ => None,
            },
            sigma,
            tolerance: tolerance.map(|t| kind_map(&|k| Some(t[k]))),
            distribution,
            shift,
            camera: match &self.view {
                Some(View::Camera(c)) => Some(*c),
                _ => None,
            },
            compare: self.compare.as_ref().map(|c| CompareFile {
                ghost: Some(c.ghost),
                ratio: Some(c.ratio),
                design: match &c.design {
                    DesignSource::File { path, .. } => Some(toml::Value::String(path.clone())),
                    DesignSource::Inline(d) => design_value(d),
                    // B is the embedded default: written inline, so the file says which.
                    DesignSource::Default => design_value(&Design::embedded()),
                },
            }),
            optimisation: self.optimisation.clone(),
            calibration: self.calibration.as_ref().map(CalibrationFile::of),
            correlation: (!self.correlation.is_independent()).then(|| self.correlation.to_table()),
            assembly: self
                .assembly
                .as_ref()
                .map(crate::assembly::ReviewAssembly::to_file),
            note: self.notes.iter().map(crate::notes::Note::to_file).collect(),
            configuration: (self.configurations.iter())
                .map(|c| ConfigurationFile {
                    name: c.name.clone(),
                    angles_deg: match c.place {
                        Place::Angles(a) => Some(a),
                        Place::Pose(_) => None,
                    },
                    pose_mm: match c.place {
                        Place::Pose(p) => Some(p),
                        Place::Angles(_) => None,
                    },
                })
                .collect(),
        }
    }

    /// The review as TOML text (what [`Self::write`] writes; [`Self::parse`] reads it back
    /// equal).
    pub fn to_toml_string(&self) -> Result<String, ReviewError> {
        self.to_file().to_toml().map_err(|e| ReviewError::Io {
            path: self.name.clone(),
            message: format!("cannot be written as TOML: {e}"),
        })
    }

    /// The review as the TOML text of a file at `target`: its paths relative to `target`'s
    /// folder (with `..` where they climb), so reading it back there gives this document.
    pub fn to_toml_at(&self, target: &Path) -> Result<String, ReviewError> {
        let mut file = self.to_file();
        file.relative_paths(&folder_of(target));
        file.to_toml().map_err(|e| ReviewError::Io {
            path: target.display().to_string(),
            message: format!("cannot be written as TOML: {e}"),
        })
    }

    /// Saves the review at `path`, atomically (a failed write leaves the old file as it
    /// was), its paths written relative to where it is saved ([`Self::to_toml_at`]).
    pub fn save_to(&self, path: &Path) -> Result<(), ReviewError> {
        let text = self.to_toml_at(path)?;
        crate::files::write_atomic(path, text.as_bytes()).map_err(|e| ReviewError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }

    /// [`Self::save_to`].
    pub fn write(&self, path: &Path) -> Result<(), ReviewError> {
        self.save_to(path)
    }

    /// The review's σ read at process capability `cp`: a `[tolerance]` table (±T) means
    /// σ = T/(3·cp), so another Cp reads it anew; a `[sigma]` table is σ itself.
    pub fn sigma_at_cp(&self, cp: f64) -> Option<[f64; N_KINDS]> {
        let sigma = self.sigma?;
        let own = self.cp.unwrap_or(1.0);
        Some(if self.tolerance.is_some() {
            sigma.map(|s| s * own / cp)
        } else {
            sigma
        })
    }

    /// The configuration named `current`, if any.
    pub fn current_configuration(&self) -> Option<&NamedConfiguration> {
        let cur = self.current.as_ref()?;
        self.configurations.iter().find(|c| &c.name == cur)
    }

    /// Resolves the review, with `overrides` in place of its own choices, into what the
    /// scene needs: the design, σ (the review's set, or the certified optimum), the
    /// configuration shown (the current one, else the design's default pose), the field
    /// (alpha unless given) and the view (iso unless given). The command line, the app and
    /// the report all resolve here.
    pub fn resolve(&self, overrides: &Overrides) -> Result<Resolved, ResolveError> {
        let design = overrides.design.as_ref().unwrap_or(&self.design).design();
        let correlation =
            (overrides.correlation.clone()).unwrap_or_else(|| self.correlation.clone());
        let (sigma, sigma_source) = match overrides.sigma.or(self.sigma) {
            Some(s) => (s, "the review's tolerance set".to_string()),
            None => (
                optimum::default_sigma_with(&design, &correlation)
                    .map_err(|e| ResolveError::Optimum(e.to_string()))?,
                "the certified optimum".to_string(),
            ),
        };
        let config = match (&overrides.config, self.current_configuration()) {
            (Some(c), _) => *c,
            (None, Some(c)) => c.solve(&design).map_err(|e| ResolveError::Current {
                name: c.name.clone(),
                message: e.to_string(),
            })?,
            (None, None) => kinematics::inverse(&design, Pose::default_for(&design))
                .map_err(|e| ResolveError::DefaultPose(e.to_string()))?,
        };
        let rho_max = design.task.rho_max;
        Ok(Resolved {
            design,
            sigma,
            sigma_source,
            config,
            field: overrides.map.or(self.map).unwrap_or_default(),
            view: overrides.view.or(self.view).unwrap_or_default(),
            // (Within the resolved design's ring: an override of the design may shrink it.)
            section: overrides.section.or(self.section).map(|mut s| {
                s.offset_mm = s.offset_mm.clamp(-rho_max, rho_max);
                s
            }),
            compare: overrides.compare.clone().or_else(|| self.compare.clone()),
            correlation,
            notes: self.notes.clone(),
        })
    }
}

/// The key of the `i`-th `[[configuration]]` in messages.
fn configuration_key(i: usize, name: &str) -> String {
    format!("configuration[{}] '{}'", i + 1, name)
}

/// Whether a design reaches some node of an 11×7 grid of its task section (a design that
/// reaches none is refused where one is opened).
pub fn reaches_task_section(d: &Design) -> bool {
    use crate::analysis::workspace::{GridSize, Reachability, TaskGrid};
    Reachability::of(d, &TaskGrid::new(d, GridSize { nr: 11, nz: 7 })).reachable > 0
}

/// What a TOML file holds, told from its tables (for opening and dropping files).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    Review,
    Design,
    Tolerances,
}

impl FileKind {
    /// Its name for people.
    pub fn name(&self) -> &'static str {
        match self {
            FileKind::Review => "review",
            FileKind::Design => "design",
            FileKind::Tolerances => "tolerance set",
        }
    }
}

/// Tells a review, a design and a tolerance set apart by their keys: a review has
/// `[review]`, `[design]`, `[camera]`, `[[configuration]]` or `[compare]`; a design has the design's
/// tables (or only `name`); a tolerance set has only `[sigma]` or `[tolerance]`. The error
/// names the file's line when it is not TOML.
pub fn classify(text: &str) -> Result<FileKind, String> {
    let table: toml::Table = toml::from_str(text).map_err(|e| {
        let (where_, message) = crate::design::toml_error_parts(text, &e);
        match where_.strip_prefix(", ") {
            Some(line) => format!("{line}: {message}"),
            None => message,
        }
    })?;
    let has = |k: &str| table.contains_key(k);
    let review = [
        "review",
        "design",
        "camera",
        "configuration",
        "compare",
        "optimisation",
        "calibration",
        "assembly",
        "note",
    ];
    let design = [
        "name",
        "chain12",
        "chain3",
        "platform",
        "task",
        "limits",
        "allocation",
        "clearance",
    ];
    if review.iter().any(|k| has(k)) {
        Ok(FileKind::Review)
    } else if design.iter().any(|k| has(k)) {
        Ok(FileKind::Design)
    } else if has("sigma") || has("tolerance") {
        Ok(FileKind::Tolerances)
    } else {
        Err("neither a review, a design nor a tolerance set (no table of any of them)".into())
    }
}
