//! Reading mesh files: STL (binary and ASCII, `stl_io`), Wavefront OBJ (`tobj`) and glTF 2.0
//! / GLB (the `gltf` crate's model; every mesh of the default scene with its node
//! transforms). Every read is bounded: a file over [`FILE_LIMIT`] is refused before it is
//! parsed, and the triangles a file declares are counted against what is left of
//! [`TRIANGLE_LIMIT`] before they are read.

use std::collections::HashMap;
use std::io::Cursor;
use std::path::Path;

/// The most bytes one mesh file (or a glTF's buffer file) may have.
pub const FILE_LIMIT: u64 = 64 << 20;
/// The most triangles the meshes of one design may have in all.
pub const TRIANGLE_LIMIT: usize = 2_000_000;

/// A mesh as read: vertices in the file's unit, each triangle three vertex indices, every
/// vertex shared by the triangles that meet there (exact duplicates merged).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Raw {
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
    /// The file's normals at each triangle's corners, in the order of `triangles` (a zero
    /// vector where the file gives none); empty when the file gives none at all (STL's
    /// facet normals are not read: a facet's own plane is the better normal).
    pub normals: Vec<[[f32; 3]; 3]>,
    /// A digest of the file's bytes.
    pub digest: u64,
}

/// The limit message.
pub fn limit_message() -> String {
    "more than 2,000,000 triangles in all, the limit of a design's meshes".into()
}

/// Whether a path names a mesh file by its extension (`.stl`, `.obj`, `.gltf`, `.glb`).
pub fn is_mesh_path(path: &Path) -> bool {
    (path.extension().and_then(|e| e.to_str()))
        .is_some_and(|e| ["stl", "obj", "gltf", "glb"].contains(&e.to_ascii_lowercase().as_str()))
}

/// Reads `path` by its extension; `budget` is how many triangles may still be read.
pub fn read(path: &Path, budget: usize) -> Result<Raw, String> {
    let ext = (path.extension())
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !matches!(ext.as_str(), "stl" | "obj" | "gltf" | "glb") {
        return Err(format!(
            "unknown mesh format '.{ext}': give a .stl, .obj, .gltf or .glb file"
        ));
    }
    let bytes = crate::files::read_bytes(path, FILE_LIMIT).map_err(|e| e.to_string())?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let mut raw = match ext.as_str() {
        "stl" => stl(&bytes, budget)?,
        "obj" => obj(&bytes, budget)?,
        _ => gltf(&bytes, folder, budget)?,
    };
    check(&raw)?;
    raw.digest = crate::mesh::digest_of(&bytes);
    Ok(raw)
}

/// The checks every format shares: some triangle, finite vertices, indices in range.
fn check(raw: &Raw) -> Result<(), String> {
    if raw.triangles.is_empty() {
        return Err("the file holds no triangles".into());
    }
    if let Some((i, v)) =
        (raw.vertices.iter().enumerate()).find(|(_, v)| !v.iter().all(|x| x.is_finite()))
    {
        return Err(format!(
            "vertex {i} is not finite ({}, {}, {})",
            v[0], v[1], v[2]
        ));
    }
    let n = raw.vertices.len() as u64;
    if let Some((t, tri)) =
        (raw.triangles.iter().enumerate()).find(|(_, t)| t.iter().any(|&i| u64::from(i) >= n))
    {
        return Err(format!(
            "triangle {t} names vertex {:?} of {n}",
            tri.iter().max().copied().unwrap_or(0)
        ));
    }
    Ok(())
}

/// Builds a [`Raw`] from triangles given by their corners, merging exact duplicates.
#[derive(Default)]
struct Builder {
    raw: Raw,
    index: HashMap<[u64; 3], u32>,
    /// Some triangle came with normals: every one has its entry in `raw.normals`.
    normals: bool,
}

impl Builder {
    fn vertex(&mut self, v: [f64; 3]) -> u32 {
        // NaN keeps its bit pattern as its identity; the check after reading names it.
        let key = v.map(|x| (x + 0.0).to_bits());
        let n = self.raw.vertices.len() as u32;
        *self.index.entry(key).or_insert_with(|| {
            self.raw.vertices.push(v);
            n
        })
    }

    fn triangle(&mut self, corners: [[f64; 3]; 3]) {
        self.triangle_with(corners, [[0.0; 3]; 3]);
    }

    /// A triangle with the file's normals at its corners (zero where it gives none).
    fn triangle_with(&mut self, corners: [[f64; 3]; 3], normals: [[f32; 3]; 3]) {
        // The normals of the triangles before the first that has any are zero.
        if !self.normals && normals != [[0.0; 3]; 3] {
            self.normals = true;
            self.raw
                .normals
                .resize(self.raw.triangles.len(), [[0.0; 3]; 3]);
        }
        let t = corners.map(|c| self.vertex(c));
        self.raw.triangles.push(t);
        if self.normals {
            self.raw.normals.push(normals);
        }
    }

    /// The mesh, every triangle given normals once one is (zero where none is).
    fn done(mut self) -> Raw {
        if self.normals {
            (self.raw.normals).resize(self.raw.triangles.len(), [[0.0; 3]; 3]);
        }
        self.raw
    }
}

fn stl(bytes: &[u8], budget: usize) -> Result<Raw, String> {
    // "solid" and a space or a line end: ASCII (stl_io wants the space, so a bare
    // "solid" line gets one).
    let ascii = bytes.starts_with(b"solid") && bytes.get(5).is_none_or(|c| c.is_ascii_whitespace());
    // A binary file whose 80-byte header happens to begin with "solid" (some exporters write
    // that) is told by its size: 84 bytes and 50 a triangle, exactly.
    let declared = (bytes.len() >= 84)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64);
    let binary_sized = declared.is_some_and(|n| 84 + 50 * n == bytes.len() as u64);
    let patched;
    let data: &[u8] = if ascii && binary_sized {
        let mut b = bytes.to_vec();
        b[0] = b'_';
        patched = b;
        &patched
    } else if ascii && !bytes.starts_with(b"solid ") {
        let mut b = b"solid ".to_vec();
        b.extend_from_slice(&bytes[5..]);
        patched = b;
        &patched
    } else {
        bytes
    };
    let binary = !ascii || binary_sized;
    if binary {
        let Some(n) = declared else {
            return Err(format!(
                "truncated STL: {} bytes, shorter than a binary STL's 84-byte header",
                bytes.len()
            ));
        };
        if n > budget as u64 {
            return Err(limit_message());
        }
        let needed = 84 + 50 * n;
        if (bytes.len() as u64) < needed {
            return Err(format!(
                "truncated STL: the header gives {n} triangles ({needed} bytes), the file has {}",
                bytes.len()
            ));
        }
    }
    let mut cursor = Cursor::new(data);
    let reader =
        stl_io::create_stl_reader(&mut cursor).map_err(|e| format!("malformed STL: {e}"))?;
    let mut b = Builder::default();
    for (t, tri) in reader.enumerate() {
        let tri = tri.map_err(|e| match non_finite_ascii(bytes) {
            Some(m) => m,
            None => format!("malformed or truncated STL at triangle {t}: {e}"),
        })?;
        if t >= budget {
            return Err(limit_message());
        }
        b.triangle(tri.vertices.map(|v| v.0.map(f64::from)));
    }
    Ok(b.done())
}

/// The first `vertex` line of an ASCII STL with a value that is not finite (stl_io refuses
/// it without saying where), as the message naming its index.
fn non_finite_ascii(bytes: &[u8]) -> Option<String> {
    let text = std::str::from_utf8(bytes).ok()?;
    let corners = text
        .lines()
        .map(str::trim_start)
        .filter(|l| l.starts_with("vertex"));
    for (k, line) in corners.enumerate() {
        let v: Vec<f64> = line
            .split_whitespace()
            .skip(1)
            .filter_map(|x| x.parse().ok())
            .collect();
        if v.iter().any(|x| !x.is_finite()) {
            return Some(format!(
                "vertex {k} is not finite (triangle {}, {line})",
                k / 3
            ));
        }
    }
    None
}

fn obj(bytes: &[u8], budget: usize) -> Result<Raw, String> {
    // The triangles the faces will give, counted before tobj builds them.
    let mut declared = 0usize;
    for line in bytes.split(|&c| c == b'\n') {
        let line = line.trim_ascii_start();
        if line.starts_with(b"f ") || line.starts_with(b"f\t") {
            let corners = line[2..]
                .split(|c| c.is_ascii_whitespace())
                .filter(|t| !t.is_empty())
                .count();
            declared += corners.saturating_sub(2);
            if declared > budget {
                return Err(limit_message());
            }
        }
    }
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::BufReader::new(Cursor::new(bytes));
    // Materials are not read (a missing .mtl is no error).
    let (models, _) = tobj::load_obj_buf(&mut reader, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| format!("malformed OBJ: {e}"))?;
    let mut b = Builder::default();
    for m in models {
        let (p, n) = (&m.mesh.positions, &m.mesh.normals);
        let position = |i: u32| {
            let i = 3 * i as usize;
            p.get(i..i + 3).map(|c| [c[0], c[1], c[2]].map(f64::from))
        };
        // Normals per corner when every corner names one (`vn` in the faces).
        let normal_of = |k: usize| {
            let i = 3 * *m.mesh.normal_indices.get(k)? as usize;
            let c = n.get(i..i + 3)?;
            Some([c[0], c[1], c[2]])
        };
        let with_normals = m.mesh.normal_indices.len() == m.mesh.indices.len();
        for (t, idx) in m.mesh.indices.chunks_exact(3).enumerate() {
            let Some(corners) = idx.iter().map(|&i| position(i)).collect::<Option<Vec<_>>>() else {
                return Err(format!(
                    "triangle {t} names vertex {:?} of {}",
                    idx.iter().max().copied().unwrap_or(0),
                    p.len() / 3
                ));
            };
            let corners = [corners[0], corners[1], corners[2]];
            if with_normals {
                let normal = |c: usize| normal_of(3 * t + c).unwrap_or([0.0; 3]);
                b.triangle_with(corners, [normal(0), normal(1), normal(2)]);
            } else {
                b.triangle(corners);
            }
        }
    }
    Ok(b.done())
}

fn gltf(bytes: &[u8], folder: &Path, budget: usize) -> Result<Raw, String> {
    use gltf::buffer::Source;
    let g = gltf::Gltf::from_slice(bytes).map_err(|e| format!("malformed glTF: {e}"))?;
    let mut buffers: Vec<Vec<u8>> = Vec::new();
    let mut total = 0u64;
    for (i, b) in g.buffers().enumerate() {
        // A file's buffers may hold four times the file limit in all.
        total += b.length() as u64;
        if total > 4 * FILE_LIMIT {
            return Err(format!(
                "its buffers hold more than {} in all",
                crate::files::limit_text(4 * FILE_LIMIT)
            ));
        }
        let data = match b.source() {
            Source::Bin if i > 0 => {
                return Err(format!(
                    "malformed glTF: buffer {i} has no uri (only buffer 0 is the GLB's chunk)"
                ));
            }
            Source::Bin => g
                .blob
                .clone()
                .ok_or_else(|| format!("glTF buffer {i}: the GLB has no binary chunk"))?,
            Source::Uri(uri) if uri.starts_with("data:") => {
                use base64::Engine as _;
                let payload = uri
                    .split_once(',')
                    .map(|(_, p)| p)
                    .ok_or_else(|| format!("glTF buffer {i}: a data URI without data"))?;
                base64::engine::general_purpose::STANDARD
                    .decode(payload)
                    .map_err(|e| format!("glTF buffer {i}: its data URI is not base64 ({e})"))?
            }
            Source::Uri(uri) => {
                let p = folder.join(uri.replace("%20", " "));
                crate::files::read_bytes(&p, FILE_LIMIT)
                    .map_err(|e| format!("glTF buffer {i} '{}': {e}", p.display()))?
            }
        };
        if data.len() < b.length() {
            return Err(format!(
                "truncated glTF: buffer {i} has {} of its {} bytes",
                data.len(),
                b.length()
            ));
        }
        buffers.push(data);
    }
    let scene = (g.default_scene())
        .or_else(|| g.scenes().next())
        .ok_or("glTF: the file has no scene")?;
    let mut out = Builder::default();
    let mut count = 0usize;
    let mut stack: Vec<(gltf::Node, [[f64; 4]; 4])> =
        scene.nodes().map(|n| (n, IDENTITY)).collect();
    let mut positions_read = 0usize;
    let mut seen = vec![false; g.nodes().len()];
    while let Some((node, parent)) = stack.pop() {
        // A scene is a tree: a node reached twice (a cycle, or two parents) is refused.
        match seen.get_mut(node.index()) {
            Some(s) if !*s => *s = true,
            _ => {
                return Err(format!(
                    "malformed glTF: node {} is reached twice (a scene's nodes form a tree)",
                    node.index()
                ));
            }
        }
        let local = node.transform().matrix().map(|c| c.map(f64::from));
        let m = mul(&parent, &local);
        for child in node.children() {
            stack.push((child, m));
        }
        let Some(mesh) = node.mesh() else { continue };
        for (k, prim) in mesh.primitives().enumerate() {
            if prim.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let name = format!("glTF mesh {} primitive {k}", mesh.index());
            let positions = prim
                .get(&gltf::Semantic::Positions)
                .ok_or_else(|| format!("{name}: no POSITION"))?;
            check_accessor(&positions, &buffers, &name)?;
            if positions.data_type() != gltf::accessor::DataType::F32
                || positions.dimensions() != gltf::accessor::Dimensions::Vec3
                || positions.normalized()
            {
                return Err(format!("{name}: POSITION must be three 32-bit floats"));
            }
            let n_idx = match prim.indices() {
                Some(a) => {
                    check_accessor(&a, &buffers, &name)?;
                    use gltf::accessor::DataType as T;
                    if !matches!(a.data_type(), T::U8 | T::U16 | T::U32)
                        || a.dimensions() != gltf::accessor::Dimensions::Scalar
                    {
                        return Err(format!(
                            "{name}: indices must be unsigned 8-, 16- or 32-bit scalars"
                        ));
                    }
                    a.count()
                }
                None => positions.count(),
            };
            count += n_idx / 3;
            // The positions read count too (a mesh reused by many nodes is read for each).
            positions_read += positions.count();
            if count > budget || positions_read > 3 * TRIANGLE_LIMIT {
                return Err(limit_message());
            }
            let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
            let pos: Vec<[f64; 3]> = reader
                .read_positions()
                .ok_or_else(|| format!("{name}: its positions cannot be read"))?
                .map(|p| apply(&m, p.map(f64::from)))
                .collect();
            // The normals, turned by the node's transform (the inverse transpose of its
            // linear part) and normalised when drawn.
            let normals: Option<Vec<[f32; 3]>> = match prim.get(&gltf::Semantic::Normals) {
                Some(a) => {
                    check_accessor(&a, &buffers, &name)?;
                    if a.data_type() != gltf::accessor::DataType::F32
                        || a.dimensions() != gltf::accessor::Dimensions::Vec3
                        || a.count() != positions.count()
                    {
                        return Err(format!(
                            "{name}: NORMAL must be three 32-bit floats for each position"
                        ));
                    }
                    let nm = normal_matrix(&m);
                    reader
                        .read_normals()
                        .map(|n| n.map(|v| turn(&nm, v)).collect())
                }
                None => None,
            };
            let mirrored = nalgebra::Matrix3::from_fn(|r, c| m[c][r]).determinant() < 0.0;
            let idx: Vec<u32> = match reader.read_indices() {
                Some(i) => i.into_u32().collect(),
                None => (0..pos.len() as u32).collect(),
            };
            for t in idx.chunks_exact(3) {
                let corner = |i: u32| {
                    pos.get(i as usize)
                        .copied()
                        .ok_or_else(|| format!("{name}: index {i} of {} positions", pos.len()))
                };
                // A mirroring node turns the winding round (glTF 2.0 §3.7.4): turned back.
                let t = if mirrored {
                    [t[0], t[2], t[1]]
                } else {
                    [t[0], t[1], t[2]]
                };
                let corners = [corner(t[0])?, corner(t[1])?, corner(t[2])?];
                match &normals {
                    Some(n) => {
                        let at = |i: u32| n.get(i as usize).copied().unwrap_or([0.0; 3]);
                        out.triangle_with(corners, [at(t[0]), at(t[1]), at(t[2])]);
                    }
                    None => out.triangle(corners),
                }
            }
        }
    }
    Ok(out.done())
}

/// An accessor's bytes lie inside its view and its view inside its buffer (the reader
/// would otherwise read past them); sparse accessors are refused.
fn check_accessor(a: &gltf::Accessor, buffers: &[Vec<u8>], name: &str) -> Result<(), String> {
    if a.sparse().is_some() {
        return Err(format!("{name}: sparse accessors are not read"));
    }
    let Some(view) = a.view() else {
        return Err(format!("{name}: accessor {} has no buffer view", a.index()));
    };
    let buffer = buffers
        .get(view.buffer().index())
        .map(Vec::len)
        .unwrap_or(0);
    let elem = a.size();
    let stride = view.stride().unwrap_or(elem);
    if stride < elem {
        return Err(format!(
            "malformed glTF: accessor {} has a stride of {stride} bytes, less than its {elem}-byte elements",
            a.index()
        ));
    }
    if a.count() == 0 {
        return Err(format!("{name}: accessor {} is empty", a.index()));
    }
    let need = (a.count() - 1)
        .checked_mul(stride)
        .and_then(|x| x.checked_add(a.offset()))
        .and_then(|x| x.checked_add(elem));
    let end = view.offset().checked_add(view.length());
    if end.is_none_or(|e| e > buffer) || need.is_none_or(|n| n > view.length()) {
        return Err(format!(
            "truncated glTF: accessor {} reaches past its buffer",
            a.index()
        ));
    }
    Ok(())
}

const IDENTITY: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// `a · b` of column-major 4×4 matrices.
fn mul(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut out = [[0.0; 4]; 4];
    for (c, col) in out.iter_mut().enumerate() {
        for (r, v) in col.iter_mut().enumerate() {
            *v = (0..4).map(|k| a[k][r] * b[c][k]).sum();
        }
    }
    out
}

/// The inverse transpose of a transform's linear part (rows of the inverse as columns):
/// what turns its normals. A singular one (a node scaled to nothing) leaves them as they
/// are.
fn normal_matrix(m: &[[f64; 4]; 4]) -> nalgebra::Matrix3<f64> {
    let a = nalgebra::Matrix3::from_fn(|r, c| m[c][r]);
    a.try_inverse()
        .map(|i| i.transpose())
        .unwrap_or_else(nalgebra::Matrix3::identity)
}

fn turn(nm: &nalgebra::Matrix3<f64>, n: [f32; 3]) -> [f32; 3] {
    let v = nm * nalgebra::Vector3::from(n.map(f64::from));
    [v.x as f32, v.y as f32, v.z as f32]
}

fn apply(m: &[[f64; 4]; 4], p: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|r| m[0][r] * p[0] + m[1][r] * p[1] + m[2][r] * p[2] + m[3][r])
}
