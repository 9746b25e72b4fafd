//! What a part's mesh looks like drawn: its triangles in f32 with a normal at each vertex
//! (the part's frame, mm). Where the file gives normals they are kept (smooth shading);
//! elsewhere each triangle takes its own plane's normal (flat shading). No GPU type here:
//! the renderer uploads these arrays as they are.

use super::PartMesh;

/// Indexed triangles with a normal at each vertex.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Drawable {
    pub positions: Vec<[f32; 3]>,
    /// Unit normals, on the side the triangle's corners turn counter-clockwise to.
    pub normals: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
}

impl Drawable {
    /// A mesh's triangles (those with no area left out: they draw nothing). A vertex is
    /// shared by the triangles meeting there with the same normal, so a smooth surface is
    /// drawn from about as many vertices as it has and a flat one keeps its edges. A file's
    /// normal pointing against its triangle's winding is turned round (exporters disagree
    /// on the winding, and a closed mesh's was turned outwards when read).
    pub fn of(mesh: &PartMesh) -> Self {
        let mut out = Drawable::default();
        let mut index: std::collections::HashMap<(u32, [u32; 3]), u32> =
            std::collections::HashMap::with_capacity(mesh.vertices.len());
        for (k, t) in mesh.triangles.iter().enumerate() {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            let g = (b - a).cross(c - a);
            let len = g.length();
            if len.is_nan() || len <= 0.0 {
                continue;
            }
            let face = (g / len).to_array().map(|x| x as f32);
            for (corner, &v) in t.iter().enumerate() {
                let given = mesh.normals.get(k).map(|n| n[corner]);
                let n = match given.and_then(unit) {
                    Some(n) if dot(n, face) < 0.0 => n.map(|x| -x),
                    Some(n) => n,
                    None => face,
                };
                let key = (v, n.map(|x| (x + 0.0).to_bits()));
                let next = out.positions.len() as u32;
                let i = *index.entry(key).or_insert_with(|| {
                    let p = mesh.vertices[v as usize];
                    out.positions.push([p.x as f32, p.y as f32, p.z as f32]);
                    out.normals.push(n);
                    next
                });
                out.indices.push(i);
            }
        }
        out
    }

    /// Triangles drawn.
    pub fn triangles(&self) -> usize {
        self.indices.len() / 3
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.positions.capacity() * 12 + self.normals.capacity() * 12 + self.indices.capacity() * 4
    }
}

/// `n` made unit length (`None` when it is zero or not finite).
fn unit(n: [f32; 3]) -> Option<[f32; 3]> {
    let len = dot(n, n).sqrt();
    (len.is_finite() && len > 1e-12).then(|| n.map(|x| x / len))
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
