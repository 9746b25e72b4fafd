//! The `[meshes]` table of a design file (docs/cli.md "CAD meshes"): which file gives each
//! part's mesh, in which unit, and how it is placed in the part's frame.
//!
//! Read by hand from a TOML value (not derived), so every refusal names its key: an unknown
//! part id lists the valid ones, an unknown unit lists the units.

use crate::clearance::Solid;
use serde::de::Error as _;
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;
use std::sync::Arc;

/// The unit a mesh file's coordinates are in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Unit {
    #[default]
    Mm,
    M,
    In,
}

impl Unit {
    /// `mm`, `m` or `in`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "mm" => Some(Unit::Mm),
            "m" => Some(Unit::M),
            "in" => Some(Unit::In),
            _ => None,
        }
    }

    /// Its name in a file.
    pub fn name(self) -> &'static str {
        match self {
            Unit::Mm => "mm",
            Unit::M => "m",
            Unit::In => "in",
        }
    }

    /// Millimetres per unit.
    pub fn to_mm(self) -> f64 {
        match self {
            Unit::Mm => 1.0,
            Unit::M => 1000.0,
            Unit::In => 25.4,
        }
    }
}

/// One part's mesh: a file, its unit (the table's when left out) and its placement in the
/// part's frame, `p = R_off q + t_off` with `R_off = Rz(γ) Ry(β) Rx(α)` (docs/model.md §15).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshEntry {
    /// As written: relative to the file that names it, or absolute.
    pub file: String,
    pub unit: Option<Unit>,
    /// `[α, β, γ]`, degrees.
    pub rotate_deg: [f64; 3],
    pub translate_mm: [f64; 3],
}

impl MeshEntry {
    /// Only a file is given (written as a plain string).
    fn is_plain(&self) -> bool {
        self.unit.is_none() && self.rotate_deg == [0.0; 3] && self.translate_mm == [0.0; 3]
    }
}

/// The `[meshes]` table: the parts given as meshes, by stable id, and the meshes once read
/// ([`crate::mesh::Loaded`], not written; [`crate::design::Design::load_meshes`] reads them).
#[derive(Clone, Default)]
pub struct MeshTable {
    /// The default unit of the entries (`mm` when left out).
    pub unit: Option<Unit>,
    pub parts: BTreeMap<Solid, MeshEntry>,
    /// The meshes read from the files, once [`crate::design::Design::load_meshes`] ran.
    pub loaded: Option<Arc<crate::mesh::Loaded>>,
}

impl MeshTable {
    /// The files the table names, each once, in the order of its parts (as held: absolute
    /// once the design was read from a file).
    pub fn files(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for e in self.parts.values() {
            if !out.contains(&e.file) {
                out.push(e.file.clone());
            }
        }
        out
    }

    /// No part is given a mesh (the table is not written).
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty() && self.unit.is_none()
    }

    /// The unit of `entry`: its own, else the table's, else mm.
    pub fn unit_of(&self, entry: &MeshEntry) -> Unit {
        entry.unit.or(self.unit).unwrap_or_default()
    }

    /// Every file path rewritten by `f`.
    pub fn map_paths(&mut self, f: &dyn Fn(&str) -> String) {
        for e in self.parts.values_mut() {
            e.file = f(&e.file);
        }
    }

    /// The table from a TOML value (`[meshes]`), every refusal naming its key.
    pub fn from_value(value: &toml::Value) -> Result<Self, String> {
        let table = value
            .as_table()
            .ok_or("meshes: expected a table of part ids and mesh files")?;
        let mut out = MeshTable::default();
        for (key, v) in table {
            if key == "unit" {
                out.unit = Some(unit_of(v, "meshes.unit")?);
                continue;
            }
            let solid = Solid::from_id(key).ok_or_else(|| {
                format!(
                    "meshes.\"{key}\"{}: unknown part id; the ids are {}",
                    match v
                        .as_str()
                        .or_else(|| v.get("file").and_then(|f| f.as_str()))
                    {
                        Some(f) => format!(" ('{f}')"),
                        None => String::new(),
                    },
                    Solid::ALL
                        .iter()
                        .map(|s| s.id())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })?;
            let entry = match v {
                toml::Value::String(file) => MeshEntry {
                    file: file.clone(),
                    ..MeshEntry::default()
                },
                toml::Value::Table(t) => entry_of(key, t)?,
                _ => {
                    return Err(format!(
                        "meshes.\"{key}\": expected a file name or a table {{ file, unit, rotate_deg, translate_mm }}"
                    ));
                }
            };
            if entry.file.trim().is_empty() {
                return Err(format!("meshes.\"{key}\": the file name is empty"));
            }
            out.parts.insert(solid, entry);
        }
        Ok(out)
    }
}

fn unit_of(v: &toml::Value, key: &str) -> Result<Unit, String> {
    let s = v
        .as_str()
        .ok_or_else(|| format!("{key}: expected a unit (mm, m or in)"))?;
    Unit::parse(s).ok_or_else(|| format!("{key} = '{s}': unknown unit; use mm, m or in"))
}

fn entry_of(key: &str, t: &toml::Table) -> Result<MeshEntry, String> {
    let file = match t.get("file") {
        Some(toml::Value::String(f)) => f.clone(),
        Some(_) => return Err(format!("meshes.\"{key}\".file: expected a file name")),
        None => return Err(format!("meshes.\"{key}\": the table needs a file")),
    };
    let mut e = MeshEntry {
        file: file.clone(),
        ..MeshEntry::default()
    };
    for (k, v) in t {
        let name = format!("meshes.\"{key}\".{k} ('{file}')");
        match k.as_str() {
            "file" => {}
            "unit" => e.unit = Some(unit_of(v, &name)?),
            "rotate_deg" => e.rotate_deg = triple(v, &name)?,
            "translate_mm" => e.translate_mm = triple(v, &name)?,
            _ => {
                return Err(format!(
                    "meshes.\"{key}\".{k}: unknown key; expected file, unit, rotate_deg or translate_mm"
                ));
            }
        }
    }
    Ok(e)
}

fn triple(v: &toml::Value, name: &str) -> Result<[f64; 3], String> {
    let bad = || format!("{name}: expected three finite numbers [x, y, z]");
    let a = v.as_array().filter(|a| a.len() == 3).ok_or_else(bad)?;
    let mut out = [0.0; 3];
    for (o, x) in out.iter_mut().zip(a) {
        *o = match x {
            toml::Value::Float(f) => *f,
            toml::Value::Integer(i) => *i as f64,
            _ => return Err(bad()),
        };
        if !o.is_finite() {
            return Err(bad());
        }
    }
    Ok(out)
}

impl PartialEq for MeshTable {
    /// The same table naming the same content (the meshes read are compared by their
    /// digest, not triangle by triangle).
    fn eq(&self, other: &Self) -> bool {
        self.unit == other.unit
            && self.parts == other.parts
            && self.loaded.as_ref().map(|l| l.digest) == other.loaded.as_ref().map(|l| l.digest)
    }
}

impl std::fmt::Debug for MeshTable {
    /// The table and the digest of what was read (a content key hashes this text: it must
    /// change with the files' bytes and stay short).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshTable")
            .field("unit", &self.unit)
            .field("parts", &self.parts)
            .field("loaded", &self.loaded.as_ref().map(|l| l.digest))
            .finish()
    }
}

impl Serialize for MeshTable {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        if let Some(u) = self.unit {
            m.serialize_entry("unit", u.name())?;
        }
        // Plain entries first: TOML writes a key's value before any sub-table.
        for (solid, e) in self.parts.iter().filter(|(_, e)| e.is_plain()) {
            m.serialize_entry(&solid.id(), &e.file)?;
        }
        for (solid, e) in self.parts.iter().filter(|(_, e)| !e.is_plain()) {
            let mut t = toml::Table::new();
            t.insert("file".into(), e.file.clone().into());
            if let Some(u) = e.unit {
                t.insert("unit".into(), u.name().into());
            }
            let arr = |v: [f64; 3]| toml::Value::Array(v.map(toml::Value::Float).to_vec());
            if e.rotate_deg != [0.0; 3] {
                t.insert("rotate_deg".into(), arr(e.rotate_deg));
            }
            if e.translate_mm != [0.0; 3] {
                t.insert("translate_mm".into(), arr(e.translate_mm));
            }
            m.serialize_entry(&solid.id(), &t)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for MeshTable {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = toml::Value::deserialize(d)?;
        MeshTable::from_value(&v).map_err(D::Error::custom)
    }
}
