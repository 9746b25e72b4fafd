//! CAD meshes of the parts (docs/model.md §15, docs/cli.md "CAD meshes"): the `[meshes]`
//! table of a design ([`spec`]), the files read ([`load`]), each part's frame at a
//! configuration ([`frames`]) and the queries interference is decided on ([`query`]).
//!
//! A mesh is read once per file, placed in its part's frame (unit, `rotate_deg`,
//! `translate_mm`) once per entry, and kept as a parry triangle mesh with its bounding-volume
//! tree; a configuration only moves it (a pose per part). A closed mesh (every edge shared by
//! exactly two triangles, consistently wound) is the solid it bounds.

pub mod draw;
pub mod exact;
pub mod frames;
pub mod load;
pub mod query;
pub mod sample;
pub mod spec;
pub mod synthetic;
pub mod tree;

use crate::clearance::Solid;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::Triangle;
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
    /// Its vertices (mm, the part's frame) and triangles (wound outwards when closed).
    pub vertices: Vec<Vector>,
    pub triangles: Vec<[u32; 3]>,
    /// The triangles by their corners, in the order of `triangles` (what the queries read).
    pub pieces: Vec<Triangle>,
    /// The tree over the pieces ([`tree`]).
    pub tree: tree::Tree,
    /// Its box in its frame.
    pub lo: Vector,
    pub hi: Vector,
    /// Every edge shared by exactly two triangles, wound alike: a solid (its triangles
    /// turned outwards when read).
    pub closed: bool,
    /// The file, as the table names it.
    pub file: String,
    /// The file's normals at the triangles' corners, turned into the part's frame (empty
    /// when it gives none; [`load::Raw::normals`]).
    pub normals: Vec<[[f32; 3]; 3]>,
    /// A digest of the file's bytes and the placement: two meshes alike have the same.
    pub digest: u64,
    /// What the renderer draws, made when first asked for ([`Self::drawable`]).
    drawable: std::sync::OnceLock<draw::Drawable>,
}

impl std::fmt::Debug for PartMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PartMesh")
            .field("file", &self.file)
            .field("triangles", &self.triangles.len())
            .field("closed", &self.closed)
            .finish()
    }
}

impl PartMesh {
    /// Its box in the world at `pose` (the box of its frame's box's corners).
    pub fn aabb(&self, pose: &Pose) -> parry3d_f64::bounding_volume::Aabb {
        let (mut lo, mut hi) = (
            Vector::splat(f64::INFINITY),
            Vector::splat(f64::NEG_INFINITY),
        );
        for k in 0..8 {
            let c = Vector::new(
                if k & 1 == 0 { self.lo.x } else { self.hi.x },
                if k & 2 == 0 { self.lo.y } else { self.hi.y },
                if k & 4 == 0 { self.lo.z } else { self.hi.z },
            );
            let w = pose.transform_point(c);
            lo = lo.min(w);
            hi = hi.max(w);
        }
        parry3d_f64::bounding_volume::Aabb::new(lo, hi)
    }

    /// The triangles to draw, with a normal at each vertex ([`draw::Drawable::of`]), made
    /// once.
    pub fn drawable(&self) -> &draw::Drawable {
        self.drawable.get_or_init(|| draw::Drawable::of(self))
    }

    /// Bytes held (vertices, triangles, pieces, tree).
    pub fn bytes(&self) -> usize {
        self.vertices.capacity() * std::mem::size_of::<Vector>()
            + self.triangles.capacity() * 12
            + self.pieces.capacity() * std::mem::size_of::<Triangle>()
            + self.tree.bytes()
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

/// Reads every file of `table` (each once), paths relative to `base`: every file first, the
/// triangles counted over the parts (the limit refused before any tree is built), then each
/// entry placed (an entry placed alike shares its mesh).
pub fn load(table: &MeshTable, base: &Path) -> Result<Loaded, MeshError> {
    load_with(table, base, &|_, _| true)
}

/// [`load`], telling `progress(files read, files)` before each file is read (the app's
/// loading bar); it stops, naming the part it stopped at, where `progress` says `false`
/// (cancelled).
pub fn load_with(
    table: &MeshTable,
    base: &Path,
    progress: &dyn Fn(usize, usize) -> bool,
) -> Result<Loaded, MeshError> {
    let fail = |solid: &Solid, entry: &MeshEntry, message: String| MeshError {
        key: solid.id(),
        file: entry.file.clone(),
        message,
    };
    let mut files: HashMap<PathBuf, Arc<load::Raw>> = HashMap::new();
    let mut read = Vec::new();
    let mut total = 0usize;
    let n_files = table.files().len();
    for (solid, entry) in &table.parts {
        let path = crate::paths::relative_to(base, &entry.file);
        let raw = match files.get(&path) {
            Some(r) => r.clone(),
            None => {
                if !progress(files.len(), n_files) {
                    return Err(fail(solid, entry, "cancelled".into()));
                }
                let budget = load::TRIANGLE_LIMIT.saturating_sub(total);
                let r = Arc::new(load::read(&path, budget).map_err(|m| fail(solid, entry, m))?);
                files.insert(path.clone(), r.clone());
                r
            }
        };
        total += raw.triangles.len();
        if total > load::TRIANGLE_LIMIT {
            return Err(fail(solid, entry, load::limit_message()));
        }
        read.push((solid, entry, path, raw));
    }
    let _ = progress(n_files, n_files);
    let mut placed: HashMap<(PathBuf, Placement), Arc<PartMesh>> = HashMap::new();
    let mut parts = BTreeMap::new();
    for (solid, entry, path, raw) in read {
        let placement = Placement::of(table.unit_of(entry), entry);
        let key = (path, placement);
        let mesh = match placed.get(&key) {
            Some(m) => m.clone(),
            None => {
                let m = PartMesh::new(&raw, &key.1, &entry.file);
                let m = Arc::new(m.map_err(|m| fail(solid, entry, m))?);
                placed.insert(key, m.clone());
                m
            }
        };
        parts.insert(*solid, mesh);
    }
    Ok(Loaded::from_parts(parts))
}

impl Loaded {
    /// The meshes of some parts (their triangles counted, their digest taken).
    pub fn from_parts(parts: BTreeMap<Solid, Arc<PartMesh>>) -> Self {
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        for (solid, m) in &parts {
            (solid.id(), m.digest).hash(&mut hasher);
        }
        Self {
            triangles: parts.values().map(|m| m.triangles.len()).sum(),
            digest: hasher.finish(),
            parts,
        }
    }

    /// Makes every part's drawable ([`PartMesh::drawable`]) now (off the UI thread, where a
    /// design is read for the app).
    pub fn prepare_drawables(&self) {
        for m in self.parts.values() {
            m.drawable();
        }
    }

    /// The same meshes but `solid`'s (nothing read again).
    pub fn without(&self, solid: Solid) -> Self {
        let mut parts = self.parts.clone();
        parts.remove(&solid);
        Self::from_parts(parts)
    }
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
        // (+ 0.0: −0.0 and 0.0 are the same placement.)
        [self.scale, a, b, c, x, y, z].map(|v| (v + 0.0).to_bits())
    }

    /// `R_off = Rz(γ) Ry(β) Rx(α)` (docs/model.md §15).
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
        // The normals turned as the points are (a rotation: no inverse transpose needed).
        let turn = |n: [f32; 3]| {
            let v = r * nalgebra::Vector3::from(n.map(f64::from));
            [v.x as f32, v.y as f32, v.z as f32]
        };
        let mut normals: Vec<[[f32; 3]; 3]> = (raw.normals.iter()).map(|c| c.map(turn)).collect();
        let closed = is_closed(&triangles);
        if closed && signed_volume(&vertices, &triangles) < 0.0 {
            for t in &mut triangles {
                t.swap(1, 2);
            }
            for n in &mut normals {
                n.swap(1, 2);
            }
        }
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (raw.digest, placement.bits()).hash(&mut h);
        let (mut lo, mut hi) = (
            Vector::splat(f64::INFINITY),
            Vector::splat(f64::NEG_INFINITY),
        );
        for v in &vertices {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        let pieces: Vec<Triangle> = (triangles.iter())
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                Triangle::new(a, b, c)
            })
            .collect();
        let tree = tree::Tree::new(
            pieces.len(),
            |k| {
                let t = &pieces[k as usize];
                [t.a, t.b, t.c]
            },
            0.0,
        );
        Ok(Self {
            vertices,
            triangles,
            pieces,
            tree,
            lo,
            hi,
            closed,
            file: file.to_string(),
            normals,
            digest: h.finish(),
            drawable: std::sync::OnceLock::new(),
        })
    }
}

/// Every directed edge appears once and its reverse once (a closed, consistently wound
/// surface).
fn is_closed(triangles: &[[u32; 3]]) -> bool {
    let mut edges: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * triangles.len());
    // A triangle with two corners merged (a sliver of an export) has no area and bounds
    // nothing: it is left out.
    for t in triangles
        .iter()
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
    {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *edges.entry((a, b)).or_default() += 1;
        }
    }
    if edges.is_empty() {
        return false;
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
