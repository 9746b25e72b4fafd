//! The design of the manipulator: the parameters of docs/model.md §1, read from TOML.
//!
//! Lengths are in mm, angles in degrees (converted to radians by the accessors),
//! allocation bounds in µm / µrad. Every key of a design file is optional: a missing key
//! takes the embedded default design's value (`assets/default-design.toml`); an unknown key
//! is an error naming it.

use serde::{Deserialize, Serialize};
use std::path::Path;

/// The default design, embedded in the binary (docs/model.md §1, "Default design").
pub const DEFAULT_DESIGN_TOML: &str = include_str!("../../../assets/default-design.toml");

/// Why a design could not be read or is not valid. Every variant names the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// The file could not be read.
    #[error("design file '{path}': {message}")]
    Io { path: String, message: String },
    /// The file is not valid TOML or has an unknown key / a value of the wrong type.
    #[error("design file{where_}: {message}")]
    Parse { where_: String, message: String },
    /// A mesh of `[meshes]` could not be read (the message names the key and the file).
    #[error("{0}")]
    Mesh(String),
    /// A value is NaN or infinite.
    #[error("design field '{field}' = {value} is not a finite number")]
    NotFinite { field: &'static str, value: f64 },
    /// A value that must be strictly positive is not.
    #[error("design field '{field}' = {value} must be > 0")]
    NotPositive { field: &'static str, value: f64 },
    /// A value that must not be negative is.
    #[error("design field '{field}' = {value} must be >= 0")]
    Negative { field: &'static str, value: f64 },
    /// The joint spacing is not shorter than a strut.
    #[error(
        "design field 'platform.joint_spacing' = {spacing} must be < '{field}' = {strut} (e < l2)"
    )]
    SpacingTooLarge {
        field: &'static str,
        spacing: f64,
        strut: f64,
    },
    /// `rho_min >= rho_max` or `rho_min <= 0`.
    #[error("design field 'task.rho_min' = {min} must satisfy 0 < rho_min < rho_max = {max}")]
    TaskRho { min: f64, max: f64 },
    /// `z_min >= z_max`.
    #[error("design field 'task.z_min' = {min} must be < task.z_max = {max}")]
    TaskZ { min: f64, max: f64 },
    /// The β limits are not `0 < beta3_min < beta12_max < 180`.
    #[error(
        "design fields 'limits.beta3_min_deg' = {beta3_min}, 'limits.beta12_max_deg' = {beta12_max} must satisfy 0 < beta3_min < beta12_max < 180"
    )]
    BetaLimits { beta3_min: f64, beta12_max: f64 },
}

impl DesignError {
    /// The dotted name of the field the error is about (the first one it names).
    pub fn field(&self) -> Option<&'static str> {
        match self {
            DesignError::NotFinite { field, .. }
            | DesignError::NotPositive { field, .. }
            | DesignError::Negative { field, .. } => Some(field),
            DesignError::SpacingTooLarge { .. } => Some("platform.joint_spacing"),
            DesignError::TaskRho { .. } => Some("task.rho_min"),
            DesignError::TaskZ { .. } => Some("task.z_min"),
            DesignError::BetaLimits { .. } => Some("limits.beta3_min_deg"),
            DesignError::Io { .. } | DesignError::Parse { .. } | DesignError::Mesh(_) => None,
        }
    }
}

/// Chains 1 and 2 (identical by design).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Chain12 {
    /// `l1`, active link length, mm.
    pub active_length: f64,
    /// `l2`, strut length, mm.
    pub strut_length: f64,
}

/// Chain 3, on the carrier.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Chain3 {
    /// `l13`, active link length, mm.
    pub active_length: f64,
    /// `l23`, strut length, mm.
    pub strut_length: f64,
    /// `h`, pivot height, mm.
    pub pivot_height: f64,
}

/// The moving platform.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Platform {
    /// `l0`, platform half-length (tangential), mm.
    pub half_length: f64,
    /// `b0`, chain-3 attachment height above `P`, mm.
    pub attach_height: f64,
    /// `s`, chain-3 attachment set-back from `P` (radially inwards), mm.
    pub attach_setback: f64,
    /// `e`, spherical-joint spacing of every parallelogram, mm.
    pub joint_spacing: f64,
}

/// The task section: ρ × z, swept over every θ0 (a cylindrical ring).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskSection {
    pub rho_min: f64,
    pub rho_max: f64,
    pub z_min: f64,
    pub z_max: f64,
}

/// Joint-angle limits (docs/model.md §1): `β1, β2 ≤ beta12_max`, `β3 ≥ beta3_min`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Limits {
    pub beta12_max_deg: f64,
    pub beta3_min_deg: f64,
}

/// Tolerance-allocation settings (docs/model.md §7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AllocationSettings {
    /// `[σ_α]`, µrad.
    pub sigma_alpha_max_urad: f64,
    /// `[σ_φ]`, µrad.
    pub sigma_phi_max_urad: f64,
    /// `sup σ`, µm or µrad.
    pub sigma_upper: f64,
    /// `s_k` for length kinds.
    pub length_cost: f64,
    /// `s_k` for angle kinds.
    pub angle_cost: f64,
}

/// A complete design (docs/model.md §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Design {
    pub name: String,
    pub chain12: Chain12,
    pub chain3: Chain3,
    pub platform: Platform,
    pub task: TaskSection,
    pub limits: Limits,
    pub allocation: AllocationSettings,
    /// The parts' radii for interference (docs/model.md §13); a radius left out follows
    /// the design's dimensions ([`crate::clearance::Radii::of`]).
    #[serde(skip_serializing_if = "ClearanceTable::is_empty")]
    pub clearance: ClearanceTable,
    /// The parts' CAD meshes (docs/model.md §15), by stable id: the files as the table
    /// names them and, once [`Design::load_meshes`] read them, the meshes.
    #[serde(skip_serializing_if = "crate::mesh::spec::MeshTable::is_empty")]
    pub meshes: crate::mesh::spec::MeshTable,
}

/// The optional `[clearance]` table: the radii of the solids the interference check uses
/// (mm). Each one left out takes its formula of the design ([`crate::clearance::Radii`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClearanceTable {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub link_radius_mm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub strut_radius_mm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub platform_radius_mm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub column_radius_mm: Option<f64>,
}

impl ClearanceTable {
    /// No radius given (the table is not written).
    pub fn is_empty(&self) -> bool {
        self.fields().iter().all(|(_, v)| v.is_none())
    }

    /// Each radius with its dotted name.
    pub fn fields(&self) -> [(&'static str, Option<f64>); 4] {
        [
            ("clearance.link_radius_mm", self.link_radius_mm),
            ("clearance.strut_radius_mm", self.strut_radius_mm),
            ("clearance.platform_radius_mm", self.platform_radius_mm),
            ("clearance.column_radius_mm", self.column_radius_mm),
        ]
    }
}

impl Default for Chain12 {
    fn default() -> Self {
        Self {
            active_length: 325.0,
            strut_length: 425.0,
        }
    }
}
impl Default for Chain3 {
    fn default() -> Self {
        Self {
            active_length: 300.0,
            strut_length: 325.0,
            pivot_height: 50.0,
        }
    }
}
impl Default for Platform {
    fn default() -> Self {
        Self {
            half_length: 60.0,
            attach_height: 40.0,
            attach_setback: 80.0,
            joint_spacing: 80.0,
        }
    }
}
impl Default for TaskSection {
    fn default() -> Self {
        Self {
            rho_min: 300.0,
            rho_max: 650.0,
            z_min: 0.0,
            z_max: 200.0,
        }
    }
}
impl Default for Limits {
    fn default() -> Self {
        Self {
            beta12_max_deg: 140.0,
            beta3_min_deg: 40.0,
        }
    }
}
impl Default for AllocationSettings {
    fn default() -> Self {
        Self {
            sigma_alpha_max_urad: 40.0 / 3.0,
            sigma_phi_max_urad: 10.0,
            sigma_upper: 6.0,
            length_cost: 1.0,
            angle_cost: 1.5,
        }
    }
}

impl Default for Design {
    /// The default design of docs/model.md §1 (identical to `assets/default-design.toml`, which a
    /// test checks).
    fn default() -> Self {
        Self {
            name: "default".to_string(),
            chain12: Chain12::default(),
            chain3: Chain3::default(),
            platform: Platform::default(),
            task: TaskSection::default(),
            limits: Limits::default(),
            allocation: AllocationSettings::default(),
            clearance: ClearanceTable::default(),
            meshes: Default::default(),
        }
    }
}

/// A TOML error of `text` as one line in two parts: where (`", line N"`, empty when the
/// parser gives no place) and what (the parser's message on one line). Every TOML file the
/// program reads (designs, tolerance sets, primitive errors) reports its errors this way.
pub fn toml_error_parts(text: &str, err: &toml::de::Error) -> (String, String) {
    let where_ = match err.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!(", line {line}")
        }
        None => String::new(),
    };
    let message = err
        .message()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    (where_, message)
}

fn one_line_toml_error(text: &str, err: &toml::de::Error) -> DesignError {
    let (where_, message) = toml_error_parts(text, err);
    DesignError::Parse { where_, message }
}

/// What a numeric design field must satisfy on its own (docs/model.md §1, "Design
/// validation"); the rules between fields are in [`Design::validate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldRule {
    /// `> 0`.
    Positive,
    /// `≥ 0`.
    NonNegative,
    /// Any finite value (bounded by a rule between fields).
    Finite,
}

/// One numeric field of a design: its dotted name (as in the file and in messages), its
/// unit, its own rule, and how to read and write it.
pub struct FieldSpec {
    pub name: &'static str,
    /// `"mm"`, `"deg"`, `"urad"`, `"um|urad"` or `""` (a weight).
    pub unit: &'static str,
    pub rule: FieldRule,
    pub get: fn(&Design) -> f64,
    pub get_mut: fn(&mut Design) -> &mut f64,
}

/// The table of every numeric design field, in file order: the one place the names, units
/// and rules are spelled ([`Design::fields`], [`Design::validate`] and the app's editor read
/// it).
macro_rules! field_table {
    ($($table:ident . $key:ident : $unit:literal, $rule:ident;)*) => {
        /// Every numeric field of a design.
        pub const FIELDS: [FieldSpec; N_FIELDS] = [$(
            FieldSpec {
                name: concat!(stringify!($table), ".", stringify!($key)),
                unit: $unit,
                rule: FieldRule::$rule,
                get: |d| d.$table.$key,
                get_mut: |d| &mut d.$table.$key,
            },
        )*];
    };
}

/// Number of numeric fields of a design.
pub const N_FIELDS: usize = 20;

field_table! {
    chain12.active_length: "mm", Positive;
    chain12.strut_length: "mm", Positive;
    chain3.active_length: "mm", Positive;
    chain3.strut_length: "mm", Positive;
    chain3.pivot_height: "mm", NonNegative;
    platform.half_length: "mm", Positive;
    platform.attach_height: "mm", NonNegative;
    platform.attach_setback: "mm", NonNegative;
    platform.joint_spacing: "mm", Positive;
    task.rho_min: "mm", Finite;
    task.rho_max: "mm", Finite;
    task.z_min: "mm", Finite;
    task.z_max: "mm", Finite;
    limits.beta12_max_deg: "deg", Finite;
    limits.beta3_min_deg: "deg", Finite;
    allocation.sigma_alpha_max_urad: "urad", Positive;
    allocation.sigma_phi_max_urad: "urad", Positive;
    allocation.sigma_upper: "um|urad", Positive;
    allocation.length_cost: "", Positive;
    allocation.angle_cost: "", Positive;
}

impl Design {
    /// The embedded default design, parsed from `assets/default-design.toml`.
    pub fn embedded() -> Self {
        // The embedded file is checked by the test `embedded_equals_default`; a failure
        // here is a build defect, so fall back to the identical hard-coded default.
        Self::from_toml_str(DEFAULT_DESIGN_TOML).unwrap_or_default()
    }

    /// Parses and validates a design from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, DesignError> {
        let design: Design = toml::from_str(text).map_err(|e| one_line_toml_error(text, &e))?;
        design.validate()?;
        Ok(design)
    }

    /// Reads, parses and validates a design file.
    pub fn from_file(path: &Path) -> Result<Self, DesignError> {
        let text = crate::files::read_text(path, crate::files::INPUT_LIMIT).map_err(|e| {
            DesignError::Io {
                path: path.display().to_string(),
                message: e.to_string(),
            }
        })?;
        Self::from_toml_at(&text, path).map_err(|e| match e {
            DesignError::Parse { where_, message } => DesignError::Parse {
                where_: format!(" '{}'{}", path.display(), where_),
                message,
            },
            DesignError::Mesh(m) => {
                DesignError::Mesh(format!("design file '{}': {m}", path.display()))
            }
            other => other,
        })
    }

    /// Parses, validates and reads the meshes of the text of the design file `path` (read
    /// already): the meshes' paths are taken from its folder. Errors do not name `path`
    /// ([`Design::from_file`]'s do).
    pub fn from_toml_at(text: &str, path: &Path) -> Result<Self, DesignError> {
        let mut design = Self::from_toml_str(text)?;
        // The meshes' paths absolute (the design is the same wherever it was read from),
        // then read.
        // The folder as the file system has it (links followed), so a `..` in a mesh path
        // means what it means to the OS, as a review's paths do.
        let folder = crate::paths::real_folder(path.parent().unwrap_or(Path::new(".")));
        design
            .meshes
            .map_paths(&|p| crate::paths::resolved(&folder, p));
        design.load_meshes(&folder)?;
        Ok(design)
    }

    /// Reads the meshes `[meshes]` names (relative paths taken from `folder`); nothing to
    /// do without the table. A design read by [`Design::from_file`] has its meshes read.
    pub fn load_meshes(&mut self, folder: &Path) -> Result<(), DesignError> {
        if self.meshes.parts.is_empty() {
            self.meshes.loaded = None;
            return Ok(());
        }
        let loaded = crate::mesh::load(&self.meshes, folder)
            .map_err(|e| DesignError::Mesh(e.to_string()))?;
        self.meshes.loaded = Some(std::sync::Arc::new(loaded));
        Ok(())
    }

    /// The design as TOML for a file in `folder`: the meshes' paths relative to it.
    pub fn to_toml_in(&self, folder: &Path) -> String {
        let mut d = self.clone();
        d.meshes
            .map_paths(&|p| crate::paths::relative_for(folder, p));
        d.to_toml_string()
    }

    /// Serialises the design to TOML.
    pub fn to_toml_string(&self) -> String {
        // Serialising plain structs of f64 and a String cannot fail.
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// Every numeric field with its dotted name, in file order ([`FIELDS`]).
    pub fn fields(&self) -> [(&'static str, f64); N_FIELDS] {
        std::array::from_fn(|i| (FIELDS[i].name, (FIELDS[i].get)(self)))
    }

    /// Mutable access to the `i`-th field of [`FIELDS`] (what the app's editor changes).
    pub fn field_mut(&mut self, i: usize) -> Option<&mut f64> {
        FIELDS.get(i).map(|f| (f.get_mut)(self))
    }

    /// Checks the rules of docs/model.md §1 ("Design validation"), the first broken rule
    /// returned as a typed error naming the field and value.
    pub fn validate(&self) -> Result<(), DesignError> {
        for (field, value) in self.fields() {
            if !value.is_finite() {
                return Err(DesignError::NotFinite { field, value });
            }
        }
        for (spec, (field, value)) in FIELDS.iter().zip(self.fields()) {
            match spec.rule {
                FieldRule::Positive if value <= 0.0 => {
                    return Err(DesignError::NotPositive { field, value });
                }
                FieldRule::NonNegative if value < 0.0 => {
                    return Err(DesignError::Negative { field, value });
                }
                _ => {}
            }
        }
        for (field, value) in self.clearance.fields() {
            match value {
                Some(value) if !value.is_finite() => {
                    return Err(DesignError::NotFinite { field, value });
                }
                Some(value) if value <= 0.0 => {
                    return Err(DesignError::NotPositive { field, value });
                }
                _ => {}
            }
        }
        let e = self.platform.joint_spacing;
        for (field, strut) in [
            ("chain12.strut_length", self.chain12.strut_length),
            ("chain3.strut_length", self.chain3.strut_length),
        ] {
            if e >= strut {
                return Err(DesignError::SpacingTooLarge {
                    field,
                    spacing: e,
                    strut,
                });
            }
        }
        let t = &self.task;
        if !(t.rho_min > 0.0 && t.rho_min < t.rho_max) {
            return Err(DesignError::TaskRho {
                min: t.rho_min,
                max: t.rho_max,
            });
        }
        if t.z_min >= t.z_max {
            return Err(DesignError::TaskZ {
                min: t.z_min,
                max: t.z_max,
            });
        }
        let l = &self.limits;
        if !(0.0 < l.beta3_min_deg
            && l.beta3_min_deg < l.beta12_max_deg
            && l.beta12_max_deg < 180.0)
        {
            return Err(DesignError::BetaLimits {
                beta3_min: l.beta3_min_deg,
                beta12_max: l.beta12_max_deg,
            });
        }
        Ok(())
    }

    /// `l1`, mm.
    pub fn l1(&self) -> f64 {
        self.chain12.active_length
    }
    /// `l2`, mm.
    pub fn l2(&self) -> f64 {
        self.chain12.strut_length
    }
    /// `l13`, mm.
    pub fn l13(&self) -> f64 {
        self.chain3.active_length
    }
    /// `l23`, mm.
    pub fn l23(&self) -> f64 {
        self.chain3.strut_length
    }
    /// `h`, mm.
    pub fn h(&self) -> f64 {
        self.chain3.pivot_height
    }
    /// `l0`, mm.
    pub fn l0(&self) -> f64 {
        self.platform.half_length
    }
    /// `b0`, mm.
    pub fn b0(&self) -> f64 {
        self.platform.attach_height
    }
    /// `s`, mm.
    pub fn s(&self) -> f64 {
        self.platform.attach_setback
    }
    /// `e`, mm.
    pub fn e(&self) -> f64 {
        self.platform.joint_spacing
    }
    /// Strut length of chain `i` (0-based), mm.
    pub fn strut_length(&self, chain: usize) -> f64 {
        if chain < 2 { self.l2() } else { self.l23() }
    }
    /// Active link length of chain `i` (0-based), mm.
    pub fn active_length(&self, chain: usize) -> f64 {
        if chain < 2 { self.l1() } else { self.l13() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_equals_default() {
        let parsed = Design::from_toml_str(DEFAULT_DESIGN_TOML).expect("embedded design parses");
        assert_eq!(parsed, Design::default());
    }

    #[test]
    fn missing_keys_take_defaults() {
        let d = Design::from_toml_str("[chain12]\nactive_length = 330.0\n").unwrap();
        assert_eq!(d.chain12.active_length, 330.0);
        assert_eq!(d.chain12.strut_length, 425.0);
        assert_eq!(d.task, TaskSection::default());
    }

    #[test]
    fn unknown_key_is_named() {
        let e = Design::from_toml_str("[chain12]\nactive_lenght = 330.0\n").unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("active_lenght"), "{msg}");
        assert!(!msg.contains('\n'), "{msg}");
    }

    #[test]
    fn each_rule_names_its_field() {
        let cases: &[(&str, &str)] = &[
            ("[chain12]\nactive_length = -1.0", "chain12.active_length"),
            ("[chain3]\nstrut_length = 0.0", "chain3.strut_length"),
            (
                "[platform]\nattach_setback = -5.0",
                "platform.attach_setback",
            ),
            (
                "[platform]\njoint_spacing = 500.0",
                "platform.joint_spacing",
            ),
            ("[task]\nrho_min = 700.0", "task.rho_min"),
            ("[task]\nz_min = 300.0", "task.z_min"),
            ("[limits]\nbeta3_min_deg = 150.0", "limits.beta3_min_deg"),
            ("[allocation]\nsigma_upper = 0.0", "allocation.sigma_upper"),
            ("[chain3]\npivot_height = nan", "chain3.pivot_height"),
        ];
        for (text, field) in cases {
            let msg = Design::from_toml_str(text).unwrap_err().to_string();
            assert!(msg.contains(field), "{text}: {msg}");
        }
    }

    #[test]
    fn round_trip_toml() {
        let d = Design::default();
        assert_eq!(Design::from_toml_str(&d.to_toml_string()).unwrap(), d);
    }
}
