//! CAD meshes of the parts (docs/model.md §14, docs/cli.md "CAD meshes"): the `[meshes]`
//! table of a design ([`spec`]), the files read ([`load`]), each part's frame at a
//! configuration ([`frames`]) and the queries interference is decided on ([`query`]).
//!
//! A mesh is read once per file, placed in its part's frame (unit, `rotate_deg`,
//! `translate_mm`) once per entry, and kept as a parry triangle mesh with its bounding-volume
//! tree; a configuration only moves it (a pose per part). A closed mesh (every edge shared by
//! exactly two triangles, consistently wound) is the solid it bounds.

pub mod frames;
pub mod load;
pub mod query;
pub mod spec;

use crate::clearance::Solid;
use parry3d_f64::math::Vector;
use parry3d_f64::shape::TriMesh;
use spec::{MeshEntry, MeshTable, Unit};
use std::collections::{BTreeMap, HashMap};
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why a design's meshes could not be read: the key and the file, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("meshes.\"{key}\" = '{file}': {message}")]
pub struct MeshError {
    pub key: String,
    pub file: String,
    pub message: String,
}

/// One part's mesh in its part's frame (mm).
pub struct PartMesh {
    pub mesh: TriMesh,
    /// Every edge shared by exactly two triangles, wound alike: a solid (its triangles
    /// turned outwards when read).
    pub closed: bool,
    /// The file, as the table names it.
    pub file: String,
}

impl std::fmt::Debug for PartMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PartMesh")
            .field("file", &self.file)
            .field("triangles", &self.mesh.num_triangles())
            .field("closed", &self.closed)
            .finish()
    }
}

/// A design's meshes once read.
#[derive(Debug)]
pub struct Loaded {
    pub parts: BTreeMap<Solid, Arc<PartMesh>>,
    /// Triangles over every part (a file named twice counts twice).
    pub triangles: usize,
    /// A digest of every file's bytes and every placement: two tables read alike have the
    /// same digest.
    pub digest: u64,
}

/// A stable 64-bit digest (FNV-1a) of some bytes.
pub fn digest_of(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Reads every file of `table` (each once), paths relative to `base`.
pub fn load(table: &MeshTable, base: &Path) -> Result<Loaded, MeshError> {
    let mut files: HashMap<PathBuf, Arc<load::Raw>> = HashMap::new();
    let mut placed: HashMap<(PathBuf, Placement), Arc<PartMesh>> = HashMap::new();
    let mut parts = BTreeMap::new();
    let mut total = 0usize;
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    for (solid, entry) in &table.parts {
        let fail = |message: String| MeshError {
            key: solid.id(),
            file: entry.file.clone(),
            message,
        };
        let path = crate::paths::relative_to(base, &entry.file);
        let raw = match files.get(&path) {
            Some(r) => r.clone(),
            None => {
                let r = Arc::new(
                    load::read(&path, load::TRIANGLE_LIMIT.saturating_sub(total)).map_err(fail)?,
                );
                files.insert(path.clone(), r.clone());
                r
            }
        };
        total += raw.triangles.len();
        if total > load::TRIANGLE_LIMIT {
            return Err(fail(load::limit_message()));
        }
        let placement = Placement::of(table.unit_of(entry), entry);
        (solid.id(), raw.digest, placement.bits()).hash(&mut hasher);
        let key = (path, placement);
        let mesh = match placed.get(&key) {
            Some(m) => m.clone(),
            None => {
                let m = Arc::new(PartMesh::new(&raw, &key.1, &entry.file).map_err(fail)?);
                placed.insert(key, m.clone());
                m
            }
        };
        parts.insert(*solid, mesh);
    }
    Ok(Loaded {
        parts,
        triangles: total,
        digest: hasher.finish(),
    })
}

/// How an entry's file is placed in its part's frame: the unit's scale, `R_off` and `t_off`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub scale: f64,
    pub rotate_deg: [f64; 3],
    pub translate_mm: [f64; 3],
}

impl Placement {
    fn of(unit: Unit, e: &MeshEntry) -> Self {
        Self {
            scale: unit.to_mm(),
            rotate_deg: e.rotate_deg,
            translate_mm: e.translate_mm,
        }
    }

    fn bits(&self) -> [u64; 7] {
        let [a, b, c] = self.rotate_deg;
        let [x, y, z] = self.translate_mm;
        [self.scale, a, b, c, x, y, z].map(f64::to_bits)
    }

    /// `R_off = Rz(γ) Ry(β) Rx(α)` (docs/model.md §14).
    pub fn rotation(&self) -> nalgebra::Rotation3<f64> {
        let [a, b, c] = self.rotate_deg.map(f64::to_radians);
        nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), c)
            * nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::y_axis(), b)
            * nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::x_axis(), a)
    }

    /// A file's point `q` in the part's frame, mm: `R_off (scale q) + t_off`.
    pub fn apply(&self, q: [f64; 3]) -> [f64; 3] {
        let r = self.rotation();
        let p = r * nalgebra::Vector3::from(q.map(|x| x * self.scale))
            + nalgebra::Vector3::from(self.translate_mm);
        [p.x, p.y, p.z]
    }
}

impl Eq for Placement {}
impl Hash for Placement {
    fn hash<H: Hasher>(&self, h: &mut H) {
        self.bits().hash(h)
    }
}

impl PartMesh {
    /// `raw` placed by `placement`, its solid found (closed or not) and, when closed, its
    /// triangles wound outwards.
    fn new(raw: &load::Raw, placement: &Placement, file: &str) -> Result<Self, String> {
        let r = placement.rotation();
        let t = nalgebra::Vector3::from(placement.translate_mm);
        let vertices: Vec<Vector> = (raw.vertices.iter())
            .map(|q| {
                let p = r * nalgebra::Vector3::from(q.map(|x| x * placement.scale)) + t;
                Vector::new(p.x, p.y, p.z)
            })
            .collect();
        let mut triangles = raw.triangles.clone();
        let closed = is_closed(&triangles);
        if closed && signed_volume(&vertices, &triangles) < 0.0 {
            for t in &mut triangles {
                t.swap(1, 2);
            }
        }
        let mesh =
            TriMesh::new(vertices, triangles).map_err(|e| format!("not a triangle mesh: {e}"))?;
        Ok(Self {
            mesh,
            closed,
            file: file.to_string(),
        })
    }
}

/// Every directed edge appears once and its reverse once (a closed, consistently wound
/// surface).
fn is_closed(triangles: &[[u32; 3]]) -> bool {
    let mut edges: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * triangles.len());
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if a == b {
                return false;
            }
            *edges.entry((a, b)).or_default() += 1;
        }
    }
    edges
        .iter()
        .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
}

/// The volume a closed surface bounds, positive when its triangles turn outwards.
fn signed_volume(v: &[Vector], triangles: &[[u32; 3]]) -> f64 {
    (triangles.iter())
        .map(|t| {
            let [a, b, c] = t.map(|i| v[i as usize]);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}
