//! The review document (docs/cli.md "Review files"): one TOML file that holds what a design
//! review looks at — the design (a file beside the review, or inline), a tolerance set, named
//! configurations (bookmarks) and the one shown, the map and the view. The command line and
//! the app read it alike; [`Review::resolve`] turns it into what the scene needs.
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
pub use crate::view::{CameraSpec, View, ViewPreset};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
        match self {
            DesignSource::Default => Design::embedded(),
            DesignSource::File { design, .. } | DesignSource::Inline(design) => design.clone(),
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

pub use crate::calibration::io::ReviewCalibration;

/// A review document.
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
    pub shift: [f64; N_KINDS],
    /// The set came from a `[tolerance]` table (σ = T/(3·cp)), so another Cp reads it anew.
    pub from_tolerance_table: bool,
    /// `alpha | phi | position | source:NAME` (`None`: alpha).
    pub map: Option<String>,
    /// `None`: the iso preset.
    pub view: Option<View>,
    pub configurations: Vec<NamedConfiguration>,
    /// The configuration shown (a name in [`Self::configurations`]).
    pub current: Option<String>,
    /// A second design to compare with (`[compare]`).
    pub compare: Option<Compare>,
    /// The design search that found design B (`[optimisation]`).
    pub optimisation: Option<Optimisation>,
    /// The built machine's measurements (`[calibration]`).
    pub calibration: Option<ReviewCalibration>,
}

impl Default for Review {
    fn default() -> Self {
        Self {
            name: "review".into(),
            design: DesignSource::Default,
            sigma: None,
            cp: None,
            distribution: [None; N_KINDS],
            shift: [0.0; N_KINDS],
            from_tolerance_table: false,
            map: None,
            view: None,
            configurations: Vec::new(),
            current: None,
            compare: None,
            optimisation: None,
            calibration: None,
        }
    }
}

/// The file as TOML sees it.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReview {
    review: Option<RawHeader>,
    design: Option<Design>,
    sigma: Option<BTreeMap<String, f64>>,
    tolerance: Option<BTreeMap<String, f64>>,
    distribution: Option<BTreeMap<String, String>>,
    shift: Option<BTreeMap<String, f64>>,
    camera: Option<CameraSpec>,
    configuration: Option<Vec<RawConfiguration>>,
    compare: Option<RawCompare>,
    optimisation: Option<Optimisation>,
    calibration: Option<RawCalibration>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCalibration {
    measurements: String,
    register: Option<bool>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCompare {
    /// A path (string) or an inline design (table).
    design: Option<toml::Value>,
    ghost: Option<bool>,
    ratio: Option<bool>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHeader {
    name: Option<String>,
    design: Option<String>,
    map: Option<String>,
    view: Option<String>,
    current: Option<String>,
    cp: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfiguration {
    name: String,
    angles_deg: Option<[f64; 3]>,
    pose_mm: Option<[f64; 3]>,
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
    /// The compared design B with what is shown of it (ghost, ratio).
    pub compare: Option<Compare>,
}

fn relative_to(base: &Path, path: &str) -> PathBuf {
    let p = Path::new(path);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        base.join(p)
    }
}

impl Review {
    /// Reads and checks a review file; relative paths in it are taken from its folder.
    pub fn read(path: &Path) -> Result<Self, ReviewError> {
        let text = std::fs::read_to_string(path).map_err(|e| ReviewError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::parse(&text, &path.display().to_string(), base)
    }

    /// Parses and checks review text; `origin` names it in messages and `base` is the
    /// folder relative paths are resolved against.
    pub fn parse(text: &str, origin: &str, base: &Path) -> Result<Self, ReviewError> {
        let invalid = |key: &str, message: String| ReviewError::Invalid {
            path: origin.to_string(),
            key: key.to_string(),
            message,
        };
        let raw: RawReview = toml::from_str(text).map_err(|e| {
            let (where_, message) = crate::design::toml_error_parts(text, &e);
            ReviewError::Parse {
                path: origin.to_string(),
                where_,
                message,
            }
        })?;
        let header = raw.review.unwrap_or_default();
        let design = match (header.design, raw.design) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "review.design",
                    "give a design file or an inline [design] table, not both".into(),
                ));
            }
            (Some(p), None) => {
                let file = relative_to(base, &p);
                let design = Design::from_file(&file)
                    .map_err(|e| invalid("review.design", e.to_string()))?;
                DesignSource::File { path: p, design }
            }
            (None, Some(d)) => {
                d.validate()
                    .map_err(|e: DesignError| invalid("design", e.to_string()))?;
                DesignSource::Inline(d)
            }
            (None, None) => DesignSource::Default,
        };
        if let Some(cp) = header.cp {
            crate::analysis::allocation::check_cp(cp).map_err(|m| invalid("review.cp", m))?;
        }
        let extras = raw.distribution.is_some() || raw.shift.is_some();
        let from_tolerance_table = raw.tolerance.is_some();
        let tables = ToleranceTables {
            cp: header.cp,
            tolerance: raw.tolerance,
            sigma: raw.sigma,
            distribution: raw.distribution,
            shift: raw.shift,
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
        if let Some(m) = &header.map {
            FieldKind::parse(m).map_err(|e| invalid("review.map", e.to_string()))?;
        }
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
        let d = design.design();
        let mut configurations: Vec<NamedConfiguration> = Vec::new();
        for (i, c) in raw
            .configuration
            .unwrap_or_default()
            .into_iter()
            .enumerate()
        {
            let key = format!("configuration[{}] '{}'", i + 1, c.name);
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
            let named = NamedConfiguration {
                name: c.name,
                place,
            };
            named.solve(&d).map_err(|e| invalid(&key, e.to_string()))?;
            configurations.push(named);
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
                    Some(toml::Value::String(p)) => {
                        let file = relative_to(base, &p);
                        let design = Design::from_file(&file)
                            .map_err(|e| invalid("compare.design", e.to_string()))?;
                        DesignSource::File { path: p, design }
                    }
                    Some(toml::Value::Table(t)) => {
                        let d: Design =
                            toml::Value::Table(t)
                                .try_into()
                                .map_err(|e: toml::de::Error| {
                                    invalid("compare.design", e.message().trim().to_string())
                                })?;
                        d.validate()
                            .map_err(|e| invalid("compare.design", e.to_string()))?;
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
                if !reaches_task_section(&design.design()) {
                    return Err(invalid(
                        "compare.design",
                        "no node of design B's task section is reachable".into(),
                    ));
                }
                Some(Compare {
                    design,
                    ghost: c.ghost.unwrap_or(true),
                    ratio: c.ratio.unwrap_or(true),
                })
            }
        };
        if let Some(o) = &raw.optimisation {
            if compare.is_none() {
                return Err(invalid(
                    "optimisation",
                    "needs the [compare] table that holds its result".into(),
                ));
            }
            if o.vary
                .iter()
                .any(|v| !crate::analysis::design_opt::DIMENSIONS.contains(&v.as_str()))
            {
                return Err(invalid(
                    "optimisation.vary",
                    format!(
                        "every name must be one of {}",
                        crate::analysis::design_opt::DIMENSIONS.join(", ")
                    ),
                ));
            }
            let finite = [o.range_pct, o.clearance_mm, o.start_cost, o.best_cost]
                .iter()
                .all(|v| v.is_finite());
            if !(finite && o.range_pct > 0.0 && o.range_pct < 100.0) {
                return Err(invalid(
                    "optimisation",
                    "range_pct must be in (0, 100) and every number finite".into(),
                ));
            }
        }
        let calibration = (raw.calibration.as_ref())
            .map(|c| {
                let path = relative_to(base, &c.measurements);
                ReviewCalibration::read(&path, c.register.unwrap_or(false))
            })
            .transpose()
            .map_err(|m| invalid("calibration.measurements", m))?;
        if let Some(cur) = &header.current
            && !configurations.iter().any(|c| &c.name == cur)
        {
            return Err(invalid(
                "review.current",
                format!("'{cur}' names no [[configuration]]"),
            ));
        }
        Ok(Self {
            name: header.name.unwrap_or_else(|| "review".into()),
            design,
            sigma: set.map(|s| s.sigma),
            cp: header.cp,
            distribution: set.map_or([None; N_KINDS], |s| s.distribution),
            shift: set.map_or([0.0; N_KINDS], |s| s.shift),
            from_tolerance_table,
            map: header.map,
            view,
            configurations,
            current: header.current,
            compare,
            optimisation: raw.optimisation,
            calibration,
        })
    }

    /// The review as TOML text (what [`Self::write`] writes; [`Self::parse`] reads it back
    /// equal).
    pub fn to_toml_string(&self) -> String {
        let q = |s: &str| toml::Value::String(s.to_string()).to_string();
        let mut out = String::from("[review]\n");
        out.push_str(&format!("name = {}\n", q(&self.name)));
        if let DesignSource::File { path, .. } = &self.design {
            out.push_str(&format!("design = {}\n", q(path)));
        }
        if let Some(m) = &self.map {
            out.push_str(&format!("map = {}\n", q(m)));
        }
        if let Some(View::Preset(p)) = &self.view {
            out.push_str(&format!("view = {}\n", q(p.name())));
        }
        if let Some(c) = &self.current {
            out.push_str(&format!("current = {}\n", q(c)));
        }
        if let Some(cp) = self.cp {
            out.push_str(&format!("cp = {cp:?}\n"));
        }
        if let DesignSource::Inline(d) = &self.design {
            // The design-file schema, nested under [design].
            let text = d.to_toml_string();
            let table: toml::Table = toml::from_str(&text).unwrap_or_default();
            let mut wrapped = toml::Table::new();
            wrapped.insert("design".into(), toml::Value::Table(table));
            out.push('\n');
            out.push_str(&toml::to_string_pretty(&wrapped).unwrap_or_default());
        }
        if let Some(sigma) = &self.sigma {
            out.push_str("\n[sigma]\n");
            for (k, name) in KINDS.iter().enumerate() {
                out.push_str(&format!("{name} = {:?}\n", sigma[k]));
            }
            if self.distribution.iter().any(Option::is_some) {
                out.push_str("\n[distribution]\n");
                for (k, d) in self.distribution.iter().enumerate() {
                    if let Some(d) = d {
                        out.push_str(&format!("{} = {}\n", KINDS[k], q(d.name())));
                    }
                }
            }
            if self.shift.iter().any(|s| *s != 0.0) {
                out.push_str("\n[shift]\n");
                for (k, v) in self.shift.iter().enumerate() {
                    if *v != 0.0 {
                        out.push_str(&format!("{} = {v:?}\n", KINDS[k]));
                    }
                }
            }
        }
        if let Some(View::Camera(c)) = &self.view {
            out.push_str(&format!(
                "\n[camera]\nyaw_deg = {:?}\npitch_deg = {:?}\ndistance_mm = {:?}\ntarget_mm = [{:?}, {:?}, {:?}]\n",
                c.yaw_deg, c.pitch_deg, c.distance_mm, c.target_mm[0], c.target_mm[1], c.target_mm[2]
            ));
        }
        if let Some(c) = &self.compare {
            out.push_str("\n[compare]\n");
            if let DesignSource::File { path, .. } = &c.design {
                out.push_str(&format!("design = {}\n", q(path)));
            }
            out.push_str(&format!("ghost = {}\nratio = {}\n", c.ghost, c.ratio));
            let inline = match &c.design {
                DesignSource::Inline(d) => Some(d.clone()),
                // B is the embedded default: written inline, so the file says which.
                DesignSource::Default => Some(Design::embedded()),
                DesignSource::File { .. } => None,
            };
            if let Some(d) = inline {
                let table: toml::Table = toml::from_str(&d.to_toml_string()).unwrap_or_default();
                let mut design = toml::Table::new();
                design.insert("design".into(), toml::Value::Table(table));
                let mut wrapped = toml::Table::new();
                wrapped.insert("compare".into(), toml::Value::Table(design));
                out.push('\n');
                out.push_str(&toml::to_string_pretty(&wrapped).unwrap_or_default());
            }
        }
        if let Some(o) = &self.optimisation {
            let mut wrapped = toml::Table::new();
            if let Ok(toml::Value::Table(t)) = toml::Value::try_from(o) {
                wrapped.insert("optimisation".into(), toml::Value::Table(t));
            }
            out.push('\n');
            out.push_str(&toml::to_string_pretty(&wrapped).unwrap_or_default());
        }
        if let Some(c) = &self.calibration {
            out.push_str(&format!(
                "\n[calibration]\nmeasurements = {}\nregister = {}\n",
                q(&c.measurements.display().to_string()),
                c.register
            ));
        }
        for c in &self.configurations {
            out.push_str(&format!("\n[[configuration]]\nname = {}\n", q(&c.name)));
            match c.place {
                Place::Angles(a) => out.push_str(&format!(
                    "angles_deg = [{:?}, {:?}, {:?}]\n",
                    a[0], a[1], a[2]
                )),
                Place::Pose(p) => {
                    out.push_str(&format!("pose_mm = [{:?}, {:?}, {:?}]\n", p[0], p[1], p[2]))
                }
            }
        }
        out
    }

    /// Writes the review atomically (a failed write leaves the old file as it was).
    pub fn write(&self, path: &Path) -> Result<(), ReviewError> {
        crate::files::write_atomic(path, self.to_toml_string().as_bytes()).map_err(|e| {
            ReviewError::Io {
                path: path.display().to_string(),
                message: e.to_string(),
            }
        })
    }

    /// The review's σ read at process capability `cp`: a `[tolerance]` table (±T) means
    /// σ = T/(3·cp), so another Cp reads it anew; a `[sigma]` table is σ itself.
    pub fn sigma_at_cp(&self, cp: f64) -> Option<[f64; N_KINDS]> {
        let sigma = self.sigma?;
        let own = self.cp.unwrap_or(1.0);
        Some(if self.from_tolerance_table {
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

    /// Resolves the review into what the scene needs: the design, σ (the review's set, or
    /// the certified optimum), the configuration shown (the current one, else the design's
    /// default pose), the field and the view.
    pub fn resolve(&self) -> Result<Resolved, String> {
        let design = self.design.design();
        let (sigma, sigma_source) = match self.sigma {
            Some(s) => (s, "the review's tolerance set".to_string()),
            None => (
                optimum::default_sigma(&design).map_err(|e| format!("certified optimum: {e}"))?,
                "the certified optimum".to_string(),
            ),
        };
        let config = match self.current_configuration() {
            Some(c) => c
                .solve(&design)
                .map_err(|e| format!("review.current '{}': {e}", c.name))?,
            None => kinematics::inverse(&design, Pose::default_for(&design))
                .map_err(|e| format!("default pose of the design: {e}"))?,
        };
        let field =
            FieldKind::parse(self.map.as_deref().unwrap_or("alpha")).map_err(|e| e.to_string())?;
        Ok(Resolved {
            design,
            sigma,
            sigma_source,
            config,
            field,
            view: self.view.unwrap_or(View::Preset(ViewPreset::Iso)),
            compare: self.compare.clone(),
        })
    }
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
