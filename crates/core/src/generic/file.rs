//! The mechanism file, format 0 (docs/mechanisms.md): its TOML schema, and the checks that
//! turn it into a [`Mechanism`] — each a one-line error naming the field.

use super::{
    Chain, Effect, Mechanism, MechanismError, Mount, PoseKind, Primitive, Source, SourceGroup,
};
use crate::kinematics::Vec3;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The one format this build reads and writes.
pub const FORMAT: i64 = 0;

/// A mechanism file as written (docs/mechanisms.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MechanismFile {
    /// The format version: 0.
    pub format: i64,
    pub name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    pub pose: PoseSpec,
    pub home: HomeSpec,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub follow: Vec<FollowSpec>,
    pub chain: Vec<ChainSpec>,
    pub primitive: Vec<PrimitiveSpec>,
    pub source: Vec<SourceSpec>,
}

/// How a task pose is given: `cylindrical` (θ0 = the azimuth of `P` about `Z`; the platform's
/// nominal orientation is `Rz(θ0)`) or `cartesian` (the platform never turns).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    pub kind: String,
}

/// The pose at which the file's closure is checked and the chains' assembly branches are
/// read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HomeSpec {
    /// `P`, world, mm.
    pub position_mm: [f64; 3],
    /// The motor angles there, degrees (to full precision: the closure must hold to 1e-6 mm).
    pub motors_deg: Vec<f64>,
}

/// A body that turns about `Z` with the platform: a follow joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FollowSpec {
    pub name: String,
    /// `azimuth`: held at the platform's θ0 (neither solved for nor perturbed in the error
    /// model).
    #[serde(rename = "type")]
    pub kind: String,
}

/// One chain: an actuated revolute joint on a mount, a link, a parallelogram to the platform.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainSpec {
    pub name: String,
    /// `base`, or the name of a follow joint.
    pub mount: String,
    pub actuator: ActuatorSpec,
    pub link: LinkSpec,
    pub parallelogram: ParallelogramSpec,
    /// The largest joint angle β at `C` (a warning past it), degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta_max_deg: Option<f64>,
    /// The smallest joint angle β at `C`, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta_min_deg: Option<f64>,
}

/// The actuated joint, in the mount's frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// `revolute`.
    #[serde(rename = "type")]
    pub kind: String,
    pub pivot_mm: [f64; 3],
    /// The turning axis (unit after normalising).
    pub axis: [f64; 3],
    /// The link's direction at motor angle 0 (perpendicular to the axis).
    pub zero: [f64; 3],
    /// The open range of the link's angle about the axis from `zero`, read in the task frame
    /// (the configuration's local frame), degrees.
    pub range_deg: [f64; 2],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    pub length_mm: f64,
    /// The link-side joint line `n`, in the mount's frame at motor angle 0 (it turns with
    /// the link).
    pub joint_line: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParallelogramSpec {
    /// The strut end joints: `spherical`.
    pub joint: String,
    /// `e`, the distance between the two struts' joints on each side, mm.
    pub spacing_mm: f64,
    pub strut_mm: f64,
    /// `A`, the platform-side joint pair's centre, platform frame, mm.
    pub attach_mm: [f64; 3],
    /// The platform-side joint line, platform frame.
    pub joint_line: [f64; 3],
}

/// One error primitive: what it moves, on which chain, along which task-frame axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrimitiveSpec {
    pub name: String,
    pub chain: String,
    /// `pivot.offset`, `pivot.rotation`, `link.length`, `link_joints.rotation`,
    /// `link_joints.spacing`, `platform_joints.offset`, `platform_joints.rotation`,
    /// `platform_joints.spacing`, `strut.length`.
    pub kind: String,
    /// The direction of a vector primitive, task frame `(r, t, z)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<[f64; 3]>,
    /// The strut of `strut.length`: 1 (σ = +1) or 2 (σ = −1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strut: Option<u8>,
}

/// An error source: a named linear combination of primitive values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SourceSpec {
    pub name: String,
    /// `orientation` (a column of J_θ and J_r) or `position` (of J_r only).
    pub group: String,
    /// Coefficient per primitive name.
    pub of: BTreeMap<String, f64>,
}

const PRIMITIVE_KINDS: &[&str] = &[
    "pivot.offset",
    "pivot.rotation",
    "link.length",
    "link_joints.rotation",
    "link_joints.spacing",
    "platform_joints.offset",
    "platform_joints.rotation",
    "platform_joints.spacing",
    "strut.length",
];

fn field(field: impl Into<String>, message: impl Into<String>) -> MechanismError {
    MechanismError::Field {
        field: field.into(),
        message: message.into(),
    }
}

fn finite(name: &str, v: f64) -> Result<f64, MechanismError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(field(name, format!("= {v} is not a finite number")))
    }
}

fn vec3(name: &str, v: [f64; 3]) -> Result<Vec3, MechanismError> {
    for (k, x) in v.iter().enumerate() {
        finite(&format!("{name}[{k}]"), *x)?;
    }
    Ok(Vec3::from(v))
}

fn unit(name: &str, v: [f64; 3]) -> Result<Vec3, MechanismError> {
    let v = vec3(name, v)?;
    // Scaled by its largest component first, so that no size overflows the norm.
    let big = v.amax();
    if big <= 1e-12 {
        return Err(field(name, "is a zero vector (a direction is needed)"));
    }
    let v = v / big;
    Ok(v / v.norm())
}

/// A name: not empty, no control characters (it goes into one-line messages and tables).
fn name(at: &str, n: &str) -> Result<(), MechanismError> {
    if n.trim().is_empty() || n.chars().any(char::is_control) {
        return Err(field(
            format!("{at}.name"),
            format!("{n:?}: give a name without control characters"),
        ));
    }
    Ok(())
}

fn positive(name: &str, v: f64) -> Result<f64, MechanismError> {
    if finite(name, v)? > 0.0 {
        Ok(v)
    } else {
        Err(field(name, format!("{v} must be > 0")))
    }
}

fn joint_type(name: &str, found: &str, known: &'static str) -> Result<(), MechanismError> {
    if found == known {
        Ok(())
    } else {
        Err(MechanismError::UnknownJointType {
            field: name.to_string(),
            found: found.to_string(),
            known,
        })
    }
}

impl MechanismFile {
    /// Parses a mechanism file's text; the version is read (and refused by name) before the
    /// rest of the schema.
    pub fn parse(text: &str) -> Result<Self, MechanismError> {
        let value: toml::Table = toml::from_str(text).map_err(|e| {
            let (where_, message) = crate::design::toml_error_parts(text, &e);
            MechanismError::Parse { where_, message }
        })?;
        match value.get("format") {
            None => {
                return Err(field(
                    "format",
                    "missing (format 0 files start `format = 0`)",
                ));
            }
            Some(toml::Value::Integer(FORMAT)) => {}
            Some(other) => {
                return Err(field(
                    "format",
                    format!("= {other}: this fullcircle reads mechanism files of format {FORMAT}"),
                ));
            }
        }
        toml::from_str(text).map_err(|e| {
            let (where_, message) = crate::design::toml_error_parts(text, &e);
            MechanismError::Parse { where_, message }
        })
    }

    /// The file as TOML.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).expect("a mechanism file serialises");
        format!(
            "# A fullcircle mechanism file (format 0; docs/mechanisms.md).\n# Lengths in mm, angles in degrees; primitives in µm and µrad on the task frame (r, t, z).\n\n{body}"
        )
    }

    /// Checks every field and builds the mechanism (its home configuration solved, its
    /// closure and joint lines checked there).
    pub fn build(&self) -> Result<Mechanism, MechanismError> {
        if self.format != FORMAT {
            return Err(field(
                "format",
                format!(
                    "= {}: this fullcircle reads mechanism files of format {FORMAT}",
                    self.format
                ),
            ));
        }
        let kind = match self.pose.kind.as_str() {
            "cylindrical" => PoseKind::Cylindrical,
            "cartesian" => PoseKind::Cartesian,
            other => {
                return Err(field(
                    "pose.kind",
                    format!("'{other}' is not a pose kind (cylindrical or cartesian)"),
                ));
            }
        };
        if self.primitive.is_empty() || self.source.is_empty() {
            return Err(field(
                if self.primitive.is_empty() {
                    "primitive"
                } else {
                    "source"
                },
                "is empty: a mechanism file lists its error primitives and its sources",
            ));
        }
        for (k, f) in self.follow.iter().enumerate() {
            name(&format!("follow[{k}]"), &f.name)?;
            if self.follow[..k].iter().any(|o| o.name == f.name) {
                return Err(field(
                    format!("follow[{k}].name"),
                    format!("'{}' is given twice", f.name),
                ));
            }
            joint_type(
                &format!("follow[{k}].type ({})", f.name),
                &f.kind,
                "azimuth",
            )?;
            if kind != PoseKind::Cylindrical {
                return Err(field(
                    format!("follow[{k}] ({})", f.name),
                    "an azimuth follow joint needs pose.kind = \"cylindrical\"",
                ));
            }
        }
        if self.chain.len() != 3 {
            return Err(field(
                "chain",
                format!(
                    "{} chains: format 0 mechanisms have three parallelogram chains (six strut equations for the platform's six coordinates)",
                    self.chain.len()
                ),
            ));
        }
        let mut chains = Vec::with_capacity(3);
        for (i, c) in self.chain.iter().enumerate() {
            chains.push(self.chain_of(i, c, kind)?);
        }
        for (i, c) in chains.iter().enumerate() {
            if chains[..i].iter().any(|o| o.name == c.name) {
                return Err(field(
                    format!("chain[{i}].name"),
                    format!("'{}' is given twice", c.name),
                ));
            }
        }
        let mut primitives: Vec<Primitive> = Vec::with_capacity(self.primitive.len());
        for (k, p) in self.primitive.iter().enumerate() {
            name(&format!("primitive[{k}]"), &p.name)?;
            let at = format!("primitive[{k}] ({})", p.name);
            if primitives.iter().any(|o| o.name == p.name) {
                return Err(field(format!("{at}.name"), "is given twice"));
            }
            let Some(chain) = chains.iter().position(|c| c.name == p.chain) else {
                return Err(field(
                    format!("{at}.chain"),
                    format!("'{}' is not a chain of this file", p.chain),
                ));
            };
            let axis = |p: &PrimitiveSpec| match p.axis {
                Some(a) => unit(&format!("{at}.axis"), a),
                None => Err(field(
                    format!("{at}.axis"),
                    format!("missing: a {} needs a direction", p.kind),
                )),
            };
            let effect = match p.kind.as_str() {
                "pivot.offset" => Effect::PivotOffset(axis(p)?),
                "pivot.rotation" => Effect::PivotRotation(axis(p)?),
                "link.length" => Effect::LinkLength,
                "link_joints.rotation" => Effect::LinkJointsRotation(axis(p)?),
                "link_joints.spacing" => Effect::LinkJointsSpacing,
                "platform_joints.offset" => Effect::PlatformOffset(axis(p)?),
                "platform_joints.rotation" => Effect::PlatformRotation(axis(p)?),
                "platform_joints.spacing" => Effect::PlatformSpacing,
                "strut.length" => match p.strut {
                    Some(s @ (1 | 2)) => Effect::StrutLength(usize::from(s - 1)),
                    Some(s) => {
                        return Err(field(
                            format!("{at}.strut"),
                            format!("{s}: a parallelogram has struts 1 and 2"),
                        ));
                    }
                    None => {
                        return Err(field(
                            format!("{at}.strut"),
                            "missing: strut.length needs strut = 1 or 2",
                        ));
                    }
                },
                other => {
                    return Err(field(
                        format!("{at}.kind"),
                        format!(
                            "'{other}' is not a primitive kind (one of {})",
                            PRIMITIVE_KINDS.join(", ")
                        ),
                    ));
                }
            };
            let vector = matches!(
                effect,
                Effect::PivotOffset(_)
                    | Effect::PivotRotation(_)
                    | Effect::LinkJointsRotation(_)
                    | Effect::PlatformOffset(_)
                    | Effect::PlatformRotation(_)
            );
            if !vector && p.axis.is_some() {
                return Err(field(
                    format!("{at}.axis"),
                    format!("a {} has no direction: leave it out", p.kind),
                ));
            }
            if !matches!(effect, Effect::StrutLength(_)) && p.strut.is_some() {
                return Err(field(
                    format!("{at}.strut"),
                    format!("only a strut.length names a strut, not a {}", p.kind),
                ));
            }
            primitives.push(Primitive {
                name: p.name.clone(),
                chain,
                effect,
            });
        }
        let mut sources: Vec<Source> = Vec::with_capacity(self.source.len());
        let mut s = DMatrix::zeros(self.source.len(), primitives.len());
        for (k, src) in self.source.iter().enumerate() {
            name(&format!("source[{k}]"), &src.name)?;
            let at = format!("source[{k}] ({})", src.name);
            if sources.iter().any(|o| o.name == src.name) {
                return Err(field(format!("{at}.name"), "is given twice"));
            }
            let group = match src.group.as_str() {
                "orientation" => SourceGroup::Orientation,
                "position" => SourceGroup::Position,
                other => {
                    return Err(field(
                        format!("{at}.group"),
                        format!("'{other}' is not a group (orientation or position)"),
                    ));
                }
            };
            if src.of.is_empty() {
                return Err(field(
                    format!("{at}.of"),
                    "is empty: a source combines at least one primitive",
                ));
            }
            for (name, coef) in &src.of {
                let Some(j) = primitives.iter().position(|p| &p.name == name) else {
                    return Err(MechanismError::UnknownPrimitive {
                        source_name: src.name.clone(),
                        primitive: name.clone(),
                    });
                };
                let c = finite(&format!("{at}.of.\"{name}\""), *coef)?;
                if c.abs() > 1e6 {
                    return Err(field(
                        format!("{at}.of.\"{name}\""),
                        format!("{c} is beyond ±1e6"),
                    ));
                }
                s[(k, j)] = c;
            }
            let units: Vec<bool> = primitives
                .iter()
                .zip(s.row(k).iter())
                .filter(|(_, c)| **c != 0.0)
                .map(|(p, _)| p.effect.is_angle())
                .collect();
            if units.iter().any(|&a| a) && units.iter().any(|&a| !a) {
                return Err(field(
                    format!("{at}.of"),
                    "combines µm and µrad primitives: a source has one unit",
                ));
            }
            sources.push(Source {
                name: src.name.clone(),
                group,
                angle: primitives
                    .iter()
                    .zip(s.row(k).iter())
                    .any(|(p, c)| *c != 0.0 && p.effect.is_angle()),
            });
        }
        let sst = &s * s.transpose();
        let eig = sst.clone().symmetric_eigenvalues();
        let independent = eig.min() > 1e-12 * eig.max();
        let (true, Some(chol)) = (independent, sst.cholesky()) else {
            return Err(field(
                "source",
                "the sources are not independent combinations of the primitives",
            ));
        };
        let source_pinv = s.transpose() * chol.inverse();
        let motors = &self.home.motors_deg;
        if motors.len() != 3 {
            return Err(field(
                "home.motors_deg",
                format!("{} angles for 3 chains", motors.len()),
            ));
        }
        let mut home_motors = [0.0; 3];
        for (k, m) in motors.iter().enumerate() {
            home_motors[k] = finite(&format!("home.motors_deg[{k}]"), *m)?.to_radians();
        }
        let position = vec3("home.position_mm", self.home.position_mm)?;
        let mut m = Mechanism {
            name: self.name.clone(),
            kind,
            follows: !self.follow.is_empty(),
            chains,
            primitives,
            sources,
            combination: s,
            pinv: source_pinv,
            home: super::Solution::default(),
            branch: [0.0; 3],
        };
        m.set_home(position, home_motors)?;
        Ok(m)
    }

    fn chain_of(&self, i: usize, c: &ChainSpec, kind: PoseKind) -> Result<Chain, MechanismError> {
        name(&format!("chain[{i}]"), &c.name)?;
        let at = format!("chain[{i}] ({})", c.name);
        let mount = if c.mount == "base" {
            Mount::Base
        } else if self.follow.iter().any(|f| f.name == c.mount) {
            Mount::Follow
        } else {
            return Err(field(
                format!("{at}.mount"),
                format!(
                    "'{}' is neither 'base' nor a follow joint of this file",
                    c.mount
                ),
            ));
        };
        let a = &c.actuator;
        joint_type(&format!("{at}.actuator.type"), &a.kind, "revolute")?;
        joint_type(
            &format!("{at}.parallelogram.joint"),
            &c.parallelogram.joint,
            "spherical",
        )?;
        let axis = unit(&format!("{at}.actuator.axis"), a.axis)?;
        let zero = unit(&format!("{at}.actuator.zero"), a.zero)?;
        if zero.dot(&axis).abs() > 1e-9 {
            return Err(field(
                format!("{at}.actuator.zero"),
                "is not perpendicular to the axis",
            ));
        }
        let pivot = vec3(&format!("{at}.actuator.pivot_mm"), a.pivot_mm)?;
        if kind == PoseKind::Cylindrical
            && mount == Mount::Base
            && (axis.cross(&Vec3::z()).norm() > 1e-12 || pivot.xy().norm() > 0.0)
        {
            return Err(field(
                format!("{at}.actuator"),
                "a cylindrical mechanism turns its base chains about the Z axis (axis ±Z, pivot on Z)",
            ));
        }
        let [lo, hi] = a.range_deg;
        finite(&format!("{at}.actuator.range_deg[0]"), lo)?;
        finite(&format!("{at}.actuator.range_deg[1]"), hi)?;
        if !(lo < hi && hi - lo <= 360.0) {
            return Err(field(
                format!("{at}.actuator.range_deg"),
                format!("[{lo}, {hi}] is not a range of at most 360°"),
            ));
        }
        let pg = &c.parallelogram;
        let spacing = positive(&format!("{at}.parallelogram.spacing_mm"), pg.spacing_mm)?;
        let strut = positive(&format!("{at}.parallelogram.strut_mm"), pg.strut_mm)?;
        if spacing >= strut {
            return Err(field(
                format!("{at}.parallelogram.spacing_mm"),
                format!("{spacing} must be < strut_mm ({strut})"),
            ));
        }
        for (name, b) in [
            ("beta_max_deg", c.beta_max_deg),
            ("beta_min_deg", c.beta_min_deg),
        ] {
            if let Some(b) = b
                && !(finite(&format!("{at}.{name}"), b)? > 0.0 && b < 180.0)
            {
                return Err(field(
                    format!("{at}.{name}"),
                    format!("{b} is not in (0°, 180°)"),
                ));
            }
        }
        if let (Some(lo), Some(hi)) = (c.beta_min_deg, c.beta_max_deg)
            && lo >= hi
        {
            return Err(field(
                format!("{at}.beta_min_deg"),
                format!("{lo} must be < beta_max_deg ({hi})"),
            ));
        }
        Ok(Chain {
            name: c.name.clone(),
            mount,
            pivot,
            axis,
            zero,
            range: (lo.to_radians(), hi.to_radians()),
            length: positive(&format!("{at}.link.length_mm"), c.link.length_mm)?,
            link_line: unit(&format!("{at}.link.joint_line"), c.link.joint_line)?,
            spacing,
            strut,
            attach: vec3(&format!("{at}.parallelogram.attach_mm"), pg.attach_mm)?,
            platform_line: unit(&format!("{at}.parallelogram.joint_line"), pg.joint_line)?,
            beta_max: c.beta_max_deg.map(f64::to_radians),
            beta_min: c.beta_min_deg.map(f64::to_radians),
        })
    }
}
