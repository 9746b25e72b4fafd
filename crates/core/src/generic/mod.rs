//! A second, numeric engine: the mechanism read from a file (docs/mechanisms.md), solved by
//! Newton's method and differentiated with forward-mode dual numbers (num-dual).
//!
//! Nothing here uses the closed forms of `kinematics` or the hand-derived maps of
//! `error_model::first_order`: forward kinematics is Newton on the closure equations (the
//! exact solver's loop, generalised to the motor angles and a follow joint), inverse
//! kinematics Newton per chain warm-started from a neighbouring configuration with the
//! assembly branch of the file's home pose checked, and the error maps the implicit
//! derivative of the perturbed closure (docs/model.md §4) at the nominal configuration. It
//! is what the hand-derived maps are checked against, column by column; it is not yet wired
//! to the analyses.

mod closure;
mod export;
pub mod file;
mod maps;
mod solve;
mod vec3;

pub use export::export;
pub use file::{FORMAT, MechanismFile};
pub use maps::{NumericExact, NumericMaps};
pub use solve::{ChainReport, Solution};

use crate::kinematics::Vec3;
use nalgebra::DMatrix;

/// Radians as the degrees a file gave (`-60`, not `-59.99999999999999`): rounded to 1e-9°.
pub fn degrees(rad: f64) -> f64 {
    (rad.to_degrees() * 1e9).round() / 1e9
}

/// How a task pose is given and how the platform is nominally oriented there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseKind {
    /// θ0 = the azimuth of `P` about `Z`; the platform's nominal orientation is `Rz(θ0)`; the
    /// task frame is the local radial frame `(r̂, t̂, ẑ)`.
    Cylindrical,
    /// The platform never turns; the task frame is the world frame.
    Cartesian,
}

/// What a chain's actuator is fixed to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mount {
    Base,
    /// The follow joint: `Rz(θ0)` about the `Z` axis.
    Follow,
}

/// One chain, checked, in its mount's frame (mm, rad, unit directions).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Chain {
    pub name: String,
    pub mount: Mount,
    pub pivot: Vec3,
    pub axis: Vec3,
    pub zero: Vec3,
    /// The open range of the link's angle in the task frame, rad.
    pub range: (f64, f64),
    pub length: f64,
    pub link_line: Vec3,
    pub spacing: f64,
    pub strut: f64,
    /// Platform frame.
    pub attach: Vec3,
    pub platform_line: Vec3,
    pub beta_max: Option<f64>,
    pub beta_min: Option<f64>,
}

/// What one primitive moves (docs/model.md §4), with its task-frame direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Effect {
    /// `Δb`, µm.
    PivotOffset(Vec3),
    /// `u_B`, µrad: the active joint's frame turns about the pivot.
    PivotRotation(Vec3),
    /// `Δl1`, µm.
    LinkLength,
    /// `u_C`, µrad: the link-side joint pair turns about its centre.
    LinkJointsRotation(Vec3),
    /// `δe_C`, µm.
    LinkJointsSpacing,
    /// `Δa`, µm.
    PlatformOffset(Vec3),
    /// `u_A`, µrad.
    PlatformRotation(Vec3),
    /// `δe_A`, µm.
    PlatformSpacing,
    /// `Δl2_j`, µm (0-based strut).
    StrutLength(usize),
}

impl Effect {
    pub(crate) fn is_angle(&self) -> bool {
        matches!(
            self,
            Effect::PivotRotation(_) | Effect::LinkJointsRotation(_) | Effect::PlatformRotation(_)
        )
    }
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Primitive {
    pub name: String,
    pub chain: usize,
    pub effect: Effect,
}

/// Which map rows a source has a column in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SourceGroup {
    /// A column of J_θ and of J_r.
    Orientation,
    /// A column of J_r only (it does not turn the platform).
    Position,
}

/// An error source of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Source {
    pub name: String,
    pub group: SourceGroup,
    /// Whether its unit is µrad (it combines angle primitives), else µm.
    pub angle: bool,
}

/// A checked mechanism, its home configuration solved.
#[derive(Debug, Clone)]
pub struct Mechanism {
    name: String,
    kind: PoseKind,
    follows: bool,
    chains: Vec<Chain>,
    primitives: Vec<Primitive>,
    sources: Vec<Source>,
    /// `S` (sources × primitives): each source's value from the primitives'.
    combination: DMatrix<f64>,
    /// `Sᵀ (S Sᵀ)⁻¹`: source columns from primitive columns, `J_s = J_p S⁺`.
    pinv: DMatrix<f64>,
    home: Solution,
    /// The sign of `((A − B) × (C − B)) · axis` per chain at home: its assembly branch.
    branch: [f64; 3],
}

impl Mechanism {
    /// Reads and checks a mechanism file's text.
    pub fn from_toml(text: &str) -> Result<Self, MechanismError> {
        MechanismFile::parse(text)?.build()
    }
    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn kind(&self) -> PoseKind {
        self.kind
    }
    pub fn chain_names(&self) -> Vec<&str> {
        self.chains.iter().map(|c| c.name.as_str()).collect()
    }
    pub fn primitive_names(&self) -> Vec<&str> {
        self.primitives.iter().map(|p| p.name.as_str()).collect()
    }
    pub fn sources(&self) -> &[Source] {
        &self.sources
    }
    /// The home configuration (closed to the residual tolerance).
    pub fn home(&self) -> &Solution {
        &self.home
    }
    /// The index of a primitive by name.
    pub fn primitive_index(&self, name: &str) -> Option<usize> {
        self.primitives.iter().position(|p| p.name == name)
    }
    /// The limits of β per chain: `(min, max)`, rad.
    pub fn beta_limits(&self) -> Vec<(Option<f64>, Option<f64>)> {
        self.chains
            .iter()
            .map(|c| (c.beta_min, c.beta_max))
            .collect()
    }
}

/// Why a mechanism file is refused, or the engine has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MechanismError {
    #[error("mechanism file{where_}: {message}")]
    Parse { where_: String, message: String },
    #[error("mechanism file: {field} {message}")]
    Field { field: String, message: String },
    #[error("mechanism file: {field} = '{found}': unknown joint type (format 0 knows '{known}')")]
    UnknownJointType {
        field: String,
        found: String,
        known: &'static str,
    },
    #[error("mechanism file: source '{source_name}' names an unknown primitive '{primitive}'")]
    UnknownPrimitive {
        source_name: String,
        primitive: String,
    },
    #[error(
        "mechanism file: the closure does not close at the home pose: {chain} strut {strut} is off by {residual_mm:.3e} mm (more than {tolerance_mm:e} mm; give home.motors_deg to full precision)"
    )]
    HomeResidual {
        chain: String,
        strut: usize,
        residual_mm: f64,
        tolerance_mm: f64,
    },
    #[error(
        "singular configuration{at}: the closure Jacobian has condition number {condition:.3e} (> 1e8)"
    )]
    Singular { at: String, condition: f64 },
    #[error("{field} = {value} is not a finite number")]
    NotFinite { field: String, value: f64 },
    #[error("the pose is on the Z axis (rho = {rho_mm} mm): the platform azimuth is undefined")]
    OnAxis { rho_mm: f64 },
    #[error("unreachable: {chain} {why}")]
    Unreachable { chain: String, why: String },
    #[error("unreachable: no assembly for these motor angles ({why})")]
    NoAssembly { why: String },
    #[error("numeric exact solver: {0}")]
    Exact(String),
}
