//! CPU-side geometry: the unit solids drawn instanced, their instance transforms, and the
//! meshes of the ring and the section plane (with the field as a texture) and the
//! ground grid.

use crate::scene::ring::Reach;
use crate::scene::{RingField, Scene, Shape, colormap};
use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Quat, Vec3};

/// A vertex of a unit solid.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Pod, Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

/// Per-instance data of a solid: model matrix, normal matrix (padded columns), colour.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct Instance {
    pub model: [[f32; 4]; 4],
    pub normal: [[f32; 4]; 3],
    pub color: [f32; 4],
}

/// Indexed triangles.
#[derive(Debug, Clone, Default)]
pub struct Mesh<V> {
    pub vertices: Vec<V>,
    pub indices: Vec<u32>,
}

/// Which unit solid an instance uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solid {
    Cylinder,
    Sphere,
    Cube,
}

/// Unit cone: apex at the origin, opening along +Z to a base of radius 1 at z = 1 (capped).
pub fn unit_cone(segments: u32) -> Mesh<Vertex> {
    let mut m = Mesh::default();
    let k = std::f32::consts::FRAC_1_SQRT_2;
    for i in 0..=segments {
        let a = i as f32 / segments as f32 * std::f32::consts::TAU;
        let (s, c) = a.sin_cos();
        // The side's outward normal (45°: radius 1 over height 1).
        let normal = [c * k, s * k, -k];
        m.vertices.push(Vertex {
            position: [0.0, 0.0, 0.0],
            normal,
        });
        m.vertices.push(Vertex {
            position: [c, s, 1.0],
            normal,
        });
    }
    for i in 0..segments {
        let j = 2 * i;
        m.indices.extend([j + 1, j + 2, j + 3]);
    }
    let center = m.vertices.len() as u32;
    m.vertices.push(Vertex {
        position: [0.0, 0.0, 1.0],
        normal: [0.0, 0.0, 1.0],
    });
    for i in 0..=segments {
        let a = i as f32 / segments as f32 * std::f32::consts::TAU;
        let (s, c) = a.sin_cos();
        m.vertices.push(Vertex {
            position: [c, s, 1.0],
            normal: [0.0, 0.0, 1.0],
        });
    }
    for i in 0..segments {
        m.indices.extend([center, center + 1 + i, center + 2 + i]);
    }
    m
}

/// The instance of a linear map `axes` (the unit solid's x, y, z go to its columns) at
/// `origin`: an ellipsoid from the unit sphere, a cone from the unit cone.
pub fn linear_instance(axes: Mat3, origin: Vec3, color: [f32; 4]) -> Instance {
    let model = Mat4::from_cols(
        axes.x_axis.extend(0.0),
        axes.y_axis.extend(0.0),
        axes.z_axis.extend(0.0),
        origin.extend(1.0),
    );
    // Normals go by the inverse transpose (a degenerate axis is kept from dividing by 0).
    let safe = if axes.determinant().abs() > 1e-18 {
        axes
    } else {
        axes + Mat3::from_diagonal(Vec3::splat(1e-6))
    };
    let nm = safe.inverse().transpose();
    let col = |c: Vec3| [c.x, c.y, c.z, 0.0];
    Instance {
        model: model.to_cols_array_2d(),
        normal: [col(nm.x_axis), col(nm.y_axis), col(nm.z_axis)],
        color,
    }
}

/// The instance of a part's mesh placed by `model` (a rotation and a translation: the
/// normals turn by its rotation).
pub fn placed_instance(model: Mat4, color: [f32; 4]) -> Instance {
    let col = |c: glam::Vec4| [c.x, c.y, c.z, 0.0];
    Instance {
        model: model.to_cols_array_2d(),
        normal: [col(model.x_axis), col(model.y_axis), col(model.z_axis)],
        color,
    }
}

/// Unit cylinder along +Z from z = 0 to 1, radius 1, with caps.
pub fn unit_cylinder(segments: u32) -> Mesh<Vertex> {
    let mut m = Mesh::default();
    for i in 0..=segments {
        let a = i as f32 / segments as f32 * std::f32::consts::TAU;
        let (s, c) = a.sin_cos();
        m.vertices.push(Vertex {
            position: [c, s, 0.0],
            normal: [c, s, 0.0],
        });
        m.vertices.push(Vertex {
            position: [c, s, 1.0],
            normal: [c, s, 0.0],
        });
    }
    for i in 0..segments {
        let k = 2 * i;
        m.indices.extend([k, k + 2, k + 1, k + 1, k + 2, k + 3]);
    }
    for (z, nz) in [(0.0f32, -1.0f32), (1.0, 1.0)] {
        let center = m.vertices.len() as u32;
        m.vertices.push(Vertex {
            position: [0.0, 0.0, z],
            normal: [0.0, 0.0, nz],
        });
        for i in 0..=segments {
            let a = i as f32 / segments as f32 * std::f32::consts::TAU;
            let (s, c) = a.sin_cos();
            m.vertices.push(Vertex {
                position: [c, s, z],
                normal: [0.0, 0.0, nz],
            });
        }
        for i in 0..segments {
            let (a, b) = (center + 1 + i, center + 2 + i);
            if nz > 0.0 {
                m.indices.extend([center, a, b]);
            } else {
                m.indices.extend([center, b, a]);
            }
        }
    }
    m
}

/// Unit UV sphere.
pub fn unit_sphere(segments: u32, rings: u32) -> Mesh<Vertex> {
    let mut m = Mesh::default();
    for r in 0..=rings {
        let phi = r as f32 / rings as f32 * std::f32::consts::PI;
        let (sp, cp) = phi.sin_cos();
        for s in 0..=segments {
            let th = s as f32 / segments as f32 * std::f32::consts::TAU;
            let (st, ct) = th.sin_cos();
            let p = [sp * ct, sp * st, cp];
            m.vertices.push(Vertex {
                position: p,
                normal: p,
            });
        }
    }
    let w = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let a = r * w + s;
            let b = a + w;
            m.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    m
}

/// Unit cube [−1, 1]³ with face normals.
pub fn unit_cube() -> Mesh<Vertex> {
    let mut m = Mesh::default();
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    for (n, u, v) in faces {
        let (n, u, v) = (Vec3::from(n), Vec3::from(u), Vec3::from(v));
        let base = m.vertices.len() as u32;
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let p = n + a * u + b * v;
            m.vertices.push(Vertex {
                position: p.into(),
                normal: n.into(),
            });
        }
        m.indices
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    m
}

/// The instance transform of a shape: which unit solid, model and normal matrices.
pub fn instance(shape: &Shape, color: [f32; 4]) -> (Solid, Instance) {
    let (solid, rot, scale, translate) = match *shape {
        Shape::Cylinder { a, b, radius } => {
            let d = b - a;
            let len = d.length().max(1e-6);
            let rot = Quat::from_rotation_arc(Vec3::Z, d / len);
            (Solid::Cylinder, rot, Vec3::new(radius, radius, len), a)
        }
        Shape::Sphere { center, radius } => {
            (Solid::Sphere, Quat::IDENTITY, Vec3::splat(radius), center)
        }
        Shape::Cuboid {
            center,
            half,
            rotation,
        } => (Solid::Cube, rotation, half, center),
    };
    let model = Mat4::from_scale_rotation_translation(scale, rot, translate);
    let nm = Mat3::from_quat(rot) * Mat3::from_diagonal(Vec3::ONE / scale.max(Vec3::splat(1e-6)));
    let col = |c: Vec3| [c.x, c.y, c.z, 0.0];
    (
        solid,
        Instance {
            model: model.to_cols_array_2d(),
            normal: [col(nm.x_axis), col(nm.y_axis), col(nm.z_axis)],
            color,
        },
    )
}

/// A flat identification colour for part `i`, sRGB-encoded (the flat pipeline writes it
/// unchanged, so it lands exactly as [`id_color_srgb8`]): used by tests to segment a
/// render.
pub fn id_color(i: usize) -> [f32; 4] {
    let [r, g, b] = id_color_srgb8(i).map(|c| c as f32 / 255.0);
    [r, g, b, 1.0]
}

/// The 8-bit sRGB colour [`id_color`] renders as.
pub fn id_color_srgb8(i: usize) -> [u8; 3] {
    let k = i as u32 + 1;
    [
        ((k * 67) % 200 + 40) as u8,
        ((k * 131) % 200 + 40) as u8,
        ((k * 29) % 200 + 40) as u8,
    ]
}

/// Texels of the field texture per grid interval (the texture holds the colour-mapped
/// field at this density; the GPU interpolates between texels).
pub const FIELD_TEXELS_PER_CELL: usize = 4;

/// The colour-mapped field as an RGBA8 texture (sRGB-encoded colour; alpha 255 where the
/// field is defined, 60 % where the node is unreachable, drawn grey): `(width, height,
/// bytes)`, x along ρ, y along z, texel `(i, j)` at grid coordinates
/// `u = i / (width − 1)`, `w = j / (height − 1)`. The value is interpolated bilinearly
/// between grid nodes and only then mapped to colour, so the colours between nodes are
/// those of the interpolated field, not a blend of the nodes' colours. A ratio field is
/// mapped on the diverging scale ([`RingField::scale`]), and where a cell has no value its
/// texels take the colour of the nearest node's [`Reach`]: opaque [`colormap::ONLY_A`] or
/// [`colormap::ONLY_B`] where one design alone reaches it, else the unreachable grey.
pub fn field_texture(field: &RingField) -> (u32, u32, Vec<u8>) {
    let k = FIELD_TEXELS_PER_CELL;
    let (nr, nz) = (field.size.nr, field.size.nz);
    let (w, h) = ((nr - 1) * k + 1, (nz - 1) * k + 1);
    let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    let grey = byte(crate::scene::linear_to_srgb(0.55));
    let ratio = matches!(field.kind, crate::scene::FieldKind::Ratio(_));
    let lut = if ratio {
        diverging_lut()
    } else {
        viridis_lut()
    };
    let [only_a, only_b] = [colormap::ONLY_A, colormap::ONLY_B].map(|c| c.map(byte));
    // Texel `i` along one axis: the cell it lies in and its fraction across it.
    let cell = |i: usize, n: usize| {
        let c = (i / k).min(n - 2);
        (c, (i - c * k) as f32 / k as f32)
    };
    let mut bytes = Vec::with_capacity(w * h * 4);
    for j in 0..h {
        let (cj, fy) = cell(j, nz);
        for i in 0..w {
            let (ci, fx) = cell(i, nr);
            match field.bilinear(ci, cj, fx, fy) {
                Some(v) => {
                    let t = field.scale(v);
                    bytes.extend(lut[(t * (LUT_SIZE - 1) as f32 + 0.5) as usize]);
                    bytes.push(255);
                }
                None => {
                    // A ratio marks the nodes one design alone reaches (nearest node).
                    let u = i as f32 / (w - 1) as f32;
                    let v = j as f32 / (h - 1) as f32;
                    match field.reach_near(u, v) {
                        Some(Reach::OnlyA) => bytes.extend([only_a[0], only_a[1], only_a[2], 255]),
                        Some(Reach::OnlyB) => bytes.extend([only_b[0], only_b[1], only_b[2], 255]),
                        _ => bytes.extend([grey, grey, grey, 153]),
                    }
                }
            }
        }
    }
    (w as u32, h as u32, bytes)
}

/// Entries of the 8-bit viridis table [`field_texture`] looks colours up in: fine enough
/// that the lookup is within 0.2/255 of [`colormap::viridis`].
const LUT_SIZE: usize = 4096;

fn diverging_lut() -> &'static [[u8; 3]] {
    static LUT: std::sync::OnceLock<Vec<[u8; 3]>> = std::sync::OnceLock::new();
    LUT.get_or_init(|| {
        (0..LUT_SIZE)
            .map(|i| {
                colormap::diverging(i as f32 / (LUT_SIZE - 1) as f32)
                    .map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
            })
            .collect()
    })
}

fn viridis_lut() -> &'static [[u8; 3]] {
    static LUT: std::sync::OnceLock<Vec<[u8; 3]>> = std::sync::OnceLock::new();
    LUT.get_or_init(|| {
        (0..LUT_SIZE)
            .map(|i| {
                colormap::viridis(i as f32 / (LUT_SIZE - 1) as f32)
                    .map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
            })
            .collect()
    })
}

/// A vertex of the ring: position, normal, grid coordinates `(u, w)` across the task
/// section (for the field texture) and opacity.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Pod, Zeroable)]
pub struct RingVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
    pub alpha: f32,
}

/// A vertex of the ground grid: position and sRGB-encoded colour.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Pod, Zeroable)]
pub struct LineVertex {
    pub position: [f32; 3],
    pub color: [f32; 4],
}

/// Angular segments of the ring.
pub const RING_SEGMENTS: u32 = 96;

/// Opacity of the ring's walls and of the section plane.
const WALL_ALPHA: f32 = 0.55;
const SECTION_ALPHA: f32 = 0.85;

/// The ring's four walls (outer, inner, top, bottom) and the radial section plane at the
/// platform's azimuth. The field is a texture over `(u, w)` and does not vary with the
/// azimuth, so each wall is one quad per angular segment and the section one quad; the
/// section's indices start at the returned count (walls are drawn with back faces culled,
/// the section two-sided).
pub fn ring_mesh(scene: &Scene) -> (Mesh<RingVertex>, usize) {
    let [r0, r1, z0, z1] = scene.task;
    let mut m = Mesh::default();
    // A wall: the quad strip swept by the segment from (u_a, w_a) to (u_b, w_b) of the
    // section, normal `n(cos θ, sin θ)`.
    let mut wall = |a: [f32; 2], b: [f32; 2], normal: &dyn Fn(f32, f32) -> [f32; 3]| {
        let base = m.vertices.len() as u32;
        for s in 0..=RING_SEGMENTS {
            let th = s as f32 / RING_SEGMENTS as f32 * std::f32::consts::TAU;
            let (st, ct) = th.sin_cos();
            for uv in [a, b] {
                let rho = r0 + (r1 - r0) * uv[0];
                let z = z0 + (z1 - z0) * uv[1];
                m.vertices.push(RingVertex {
                    position: [rho * ct, rho * st, z],
                    normal: normal(ct, st),
                    uv,
                    alpha: WALL_ALPHA,
                });
            }
        }
        for s in 0..RING_SEGMENTS {
            let a = base + 2 * s;
            m.indices.extend([a, a + 2, a + 1, a + 1, a + 2, a + 3]);
        }
    };
    wall([1.0, 0.0], [1.0, 1.0], &|c, s| [c, s, 0.0]);
    wall([0.0, 0.0], [0.0, 1.0], &|c, s| [-c, -s, 0.0]);
    wall([0.0, 1.0], [1.0, 1.0], &|_, _| [0.0, 0.0, 1.0]);
    wall([0.0, 0.0], [1.0, 0.0], &|_, _| [0.0, 0.0, -1.0]);
    // Wind every wall triangle counter-clockwise seen from outside the ring (its vertex
    // normal), so back faces can be culled: fewer translucent layers to blend.
    for tri in m.indices.chunks_exact_mut(3) {
        let p = |i: u32| Vec3::from(m.vertices[i as usize].position);
        let n = Vec3::from(m.vertices[tri[0] as usize].normal);
        let g = (p(tri[1]) - p(tri[0])).cross(p(tri[2]) - p(tri[0]));
        if g.dot(n) < 0.0 {
            tri.swap(1, 2);
        }
    }
    let walls = m.indices.len();
    // The section plane at θ0.
    let (st, ct) = scene.theta0.sin_cos();
    let base = m.vertices.len() as u32;
    for (u, w) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
        let rho = r0 + (r1 - r0) * u;
        let z = z0 + (z1 - z0) * w;
        m.vertices.push(RingVertex {
            position: [rho * ct, rho * st, z],
            normal: [-st, ct, 0.0],
            uv: [u, w],
            alpha: SECTION_ALPHA,
        });
    }
    m.indices
        .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    (m, walls)
}

/// Where a section cut `(n, d)` (n horizontal) meets the ring: its cut faces, as strips
/// across the task section with the field's grid coordinates at each vertex (ρ is not
/// linear along a cut off the axis, so each face is 48 strips), drawn as the section
/// plane is.
pub fn ring_cap(scene: &Scene, plane: [f32; 4]) -> Mesh<RingVertex> {
    let [r0, r1, z0, z1] = scene.task;
    let n = Vec3::new(plane[0], plane[1], 0.0).normalize_or(Vec3::Y);
    let d = plane[3];
    // The plane's points d n + s a + z ẑ, a the horizontal direction in it.
    let a = Vec3::new(n.y, -n.x, 0.0);
    let mut m = Mesh::default();
    if d.abs() >= r1 {
        return m;
    }
    let s1 = (r1 * r1 - d * d).sqrt();
    let s0 = (r0 * r0 - d * d).max(0.0).sqrt();
    // One face through the hole's side or two beside it.
    let spans: Vec<(f32, f32)> = if d.abs() < r0 {
        vec![(-s1, -s0), (s0, s1)]
    } else {
        vec![(-s1, s1)]
    };
    const STRIPS: u32 = 48;
    for (lo, hi) in spans {
        let base = m.vertices.len() as u32;
        for k in 0..=STRIPS {
            let s = lo + (hi - lo) * k as f32 / STRIPS as f32;
            let rho = (d * d + s * s).sqrt();
            let u = ((rho - r0) / (r1 - r0)).clamp(0.0, 1.0);
            for (z, w) in [(z0, 0.0), (z1, 1.0)] {
                m.vertices.push(RingVertex {
                    position: (n * d + a * s + Vec3::Z * z).into(),
                    normal: n.into(),
                    uv: [u, w],
                    alpha: SECTION_ALPHA,
                });
            }
        }
        for k in 0..STRIPS {
            let i = base + 2 * k;
            m.indices.extend([i, i + 2, i + 1, i + 1, i + 2, i + 3]);
        }
    }
    m
}

/// The ground grid at height `z`: thin unlit quads every `step` mm, every fifth darker
/// and wider.
pub fn ground_grid(extent: f32, step: f32, z: f32) -> Mesh<LineVertex> {
    let mut m = Mesh::default();
    let n = (extent / step).ceil() as i32;
    let e = n as f32 * step;
    let minor = [0.70, 0.72, 0.76, 1.0];
    let major = [0.55, 0.57, 0.62, 1.0];
    let w = (extent / 700.0).max(0.6);
    let mut quad = |a: Vec3, b: Vec3, half_w: Vec3, color: [f32; 4]| {
        let base = m.vertices.len() as u32;
        for p in [a - half_w, b - half_w, b + half_w, a + half_w] {
            m.vertices.push(LineVertex {
                position: p.into(),
                color,
            });
        }
        m.indices
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    };
    for i in -n..=n {
        let t = i as f32 * step;
        let (c, width) = if i % 5 == 0 {
            (major, 1.6 * w)
        } else {
            (minor, w)
        };
        quad(
            Vec3::new(t, -e, z),
            Vec3::new(t, e, z),
            Vec3::new(width, 0.0, 0.0),
            c,
        );
        quad(
            Vec3::new(-e, t, z),
            Vec3::new(e, t, z),
            Vec3::new(0.0, width, 0.0),
            c,
        );
    }
    m
}
