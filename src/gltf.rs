//! The scene as one binary glTF 2.0 file (docs/cli.md "glTF"): what the snapshot shows,
//! minus the overlay, for other tools (CAD viewers, robotics tools, the report's 3D view).
//!
//! - one node per part under a root node `fullcircle`, named by [`part_id`]
//!   (`chain1.active_link`, `chain3.strut_2`, `platform`, …), the hover text in its `extras`;
//! - positions in metres (glTF's unit) in the world frame; the root node's rotation turns
//!   the world's Z-up into glTF's Y-up (−90° about X);
//! - the task ring (walls and the section plane at θ0) with `COLOR_0` vertex colours of the
//!   field at the grid nodes, unlit (`KHR_materials_unlit`) so the colours read as the
//!   legend's; the field's name, unit, minimum and maximum in the root node's `extras`;
//! - `pbrMetallicRoughness` materials with the app's colours (linear, as glTF wants), one per
//!   colour; design B of a comparison as a node `B` with a translucent (`BLEND`) material.
//!
//! The JSON model and the GLB container are the `gltf` crate's; only the vertex data is
//! laid out here.

use crate::render::mesh::{self, Mesh, Solid, Vertex};
use crate::scene::colormap;
use crate::scene::ring::Reach;
use crate::scene::{FieldKind, GlyphShape, Part, Scene, srgb_to_linear};
use glam::{Mat3, Mat4, Vec3};
use gltf::json;
use json::validation::Checked::Valid;
use json::validation::USize64;
use std::borrow::Cow;
use std::collections::BTreeMap;

/// Segments of the exported cylinders and spheres (finer than the renderer's coarsest).
const SEGMENTS: u32 = 24;
const SPHERE_RINGS: u32 = 12;
/// Angular segments of the ring's walls (its field does not vary with the azimuth).
const RING_SEGMENTS: u32 = 64;
/// Opacity of the ring's walls and of the section plane (the renderer's).
const WALL_ALPHA: f32 = 0.55;
const SECTION_ALPHA: f32 = 0.85;
/// The unreachable grey (linear) and its opacity, as the ring's texture has them.
const UNREACHABLE_GREY: f32 = 0.55;
const UNREACHABLE_ALPHA: f32 = 0.6;

/// What the root node's `extras` say besides the field: the design, the motor angles and
/// the platform's position.
#[derive(Debug, Clone)]
pub struct Meta {
    pub design: String,
    pub angles_deg: [f64; 3],
    pub pose_mm: [f64; 3],
}

impl Meta {
    /// Of a design at a configuration (the motor angles θ1..θ3 in degrees, P in mm).
    pub fn of(design: &crate::design::Design, config: &crate::kinematics::Configuration) -> Self {
        let p = config.world().p;
        Self {
            design: design.name.clone(),
            angles_deg: config.theta.map(f64::to_degrees),
            pose_mm: [p.x, p.y, p.z],
        }
    }
}

/// A written scene: the `.glb` bytes and what they hold.
#[derive(Debug, Clone)]
pub struct Glb {
    pub bytes: Vec<u8>,
    /// Nodes (the root, the parts, `B` and its parts, the ring, the glyphs).
    pub nodes: usize,
    pub meshes: usize,
    pub triangles: usize,
}

/// Why a scene could not be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GltfError {
    #[error("the scene is too large for one binary glTF file ({0} bytes)")]
    TooLarge(usize),
    #[error("glTF: {0}")]
    Encode(String),
}

/// The stable node name of a part ([`Part::id`]).
pub fn part_id(part: &Part) -> String {
    part.id()
}

/// One triangle mesh in metres with normals and, for the ring, vertex colours.
#[derive(Default)]
struct Geometry {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    colors: Vec<[f32; 4]>,
    indices: Vec<u32>,
}

impl Geometry {
    /// A unit solid mapped by `model` (mm → m) with normals by `normal`.
    fn transformed(unit: &Mesh<Vertex>, model: Mat4, normal: Mat3) -> Self {
        let mut g = Self::default();
        for v in &unit.vertices {
            let p = model.transform_point3(Vec3::from(v.position)) * 1e-3;
            let n = (normal * Vec3::from(v.normal)).normalize_or(Vec3::Z);
            g.positions.push(p.to_array());
            g.normals.push(n.to_array());
        }
        g.indices = unit.indices.clone();
        g
    }
}

/// The unit solids, built once per export.
struct Units {
    cylinder: Mesh<Vertex>,
    sphere: Mesh<Vertex>,
    cube: Mesh<Vertex>,
    cone: Mesh<Vertex>,
}

/// The mesh a part is exported as (a mesh of slivers only draws nothing: its primitive
/// stands in).
fn drawn_mesh(part: &Part) -> Option<&crate::scene::PlacedMesh> {
    (part.mesh.as_ref()).filter(|m| !m.mesh.drawable().indices.is_empty())
}

/// A part as drawn: its mesh where it has one (placed in the world, mm → m), else its
/// primitive.
fn solid_geometry(units: &Units, part: &Part) -> Geometry {
    if let Some(m) = drawn_mesh(part) {
        let d = m.mesh.drawable();
        let rot = Mat3::from_mat4(m.model);
        return Geometry {
            positions: (d.positions.iter())
                .map(|p| (m.model.transform_point3(Vec3::from(*p)) * 1e-3).to_array())
                .collect(),
            normals: (d.normals.iter())
                .map(|n| (rot * Vec3::from(*n)).normalize_or(Vec3::Z).to_array())
                .collect(),
            colors: Vec::new(),
            indices: d.indices.clone(),
        };
    }
    let (solid, inst) = mesh::instance(&part.shape, part.color);
    let model = Mat4::from_cols_array_2d(&inst.model);
    let n = |c: [f32; 4]| Vec3::new(c[0], c[1], c[2]);
    let normal = Mat3::from_cols(n(inst.normal[0]), n(inst.normal[1]), n(inst.normal[2]));
    let unit = match solid {
        Solid::Cylinder => &units.cylinder,
        Solid::Sphere => &units.sphere,
        Solid::Cube => &units.cube,
    };
    Geometry::transformed(unit, model, normal)
}

fn glyph_geometry(units: &Units, shape: &GlyphShape) -> Geometry {
    let (unit, axes, origin) = match *shape {
        GlyphShape::Ellipsoid { center, axes } => (&units.sphere, axes, center),
        GlyphShape::Cone { apex, axis, radius } => {
            let z = axis / axis.length().max(1e-6);
            let x = z.any_orthonormal_vector();
            let y = z.cross(x);
            (
                &units.cone,
                Mat3::from_cols(x * radius, y * radius, axis),
                apex,
            )
        }
    };
    let inst = mesh::linear_instance(axes, origin, [1.0; 4]);
    let n = |c: [f32; 4]| Vec3::new(c[0], c[1], c[2]);
    let normal = Mat3::from_cols(n(inst.normal[0]), n(inst.normal[1]), n(inst.normal[2]));
    Geometry::transformed(unit, Mat4::from_cols_array_2d(&inst.model), normal)
}

/// The colour (linear RGBA, before the wall's opacity) of grid node `(i, j)` of the ring's
/// field: the legend's colour map at the node's value, the compare marks where one design
/// alone reaches it, else the unreachable grey.
pub fn node_color(field: &crate::scene::RingField, i: usize, j: usize) -> [f32; 4] {
    let nz = field.size.nz;
    match field.values[i * nz + j] {
        Some(v) => {
            let t = field.scale(v);
            let c = if matches!(field.kind, FieldKind::Ratio(_)) {
                colormap::diverging(t)
            } else {
                colormap::viridis(t)
            };
            let [r, g, b] = c.map(srgb_to_linear);
            [r, g, b, 1.0]
        }
        None => match field.reach.get(i * nz + j) {
            Some(Reach::OnlyA) => crate::scene::linear_rgba(colormap::ONLY_A),
            Some(Reach::OnlyB) => crate::scene::linear_rgba(colormap::ONLY_B),
            _ => [
                UNREACHABLE_GREY,
                UNREACHABLE_GREY,
                UNREACHABLE_GREY,
                UNREACHABLE_ALPHA,
            ],
        },
    }
}

/// The ring: its four walls swept about Z and the section plane at θ0, vertices at the
/// field's grid nodes (metres), coloured by [`node_color`].
fn ring_geometry(scene: &Scene) -> Option<Geometry> {
    let field = scene.ring.as_ref()?;
    let (nr, nz) = (field.size.nr, field.size.nz);
    if nr < 2 || nz < 2 || field.values.len() != nr * nz {
        return None;
    }
    let [r0, r1, z0, z1] = scene.task;
    let rho = |i: usize| r0 + (r1 - r0) * i as f32 / (nr - 1) as f32;
    let zed = |j: usize| z0 + (z1 - z0) * j as f32 / (nz - 1) as f32;
    let mut g = Geometry::default();
    let with_alpha = |mut c: [f32; 4], a: f32| {
        c[3] *= a;
        c
    };
    // A wall: the strip of section nodes `nodes` swept through a full turn, its outward
    // normal `normal(cos θ, sin θ)`.
    let mut wall = |nodes: &[(usize, usize)], normal: &dyn Fn(f32, f32) -> Vec3| {
        let base = g.positions.len() as u32;
        let k = nodes.len() as u32;
        for s in 0..=RING_SEGMENTS {
            let th = s as f32 / RING_SEGMENTS as f32 * std::f32::consts::TAU;
            let (st, ct) = th.sin_cos();
            for &(i, j) in nodes {
                let p = Vec3::new(rho(i) * ct, rho(i) * st, zed(j)) * 1e-3;
                g.positions.push(p.to_array());
                g.normals.push(normal(ct, st).to_array());
                g.colors
                    .push(with_alpha(node_color(field, i, j), WALL_ALPHA));
            }
        }
        for s in 0..RING_SEGMENTS {
            for n in 0..k - 1 {
                let a = base + s * k + n;
                let b = a + k;
                g.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
            }
        }
    };
    let outer: Vec<_> = (0..nz).map(|j| (nr - 1, j)).collect();
    let inner: Vec<_> = (0..nz).map(|j| (0, j)).collect();
    let top: Vec<_> = (0..nr).map(|i| (i, nz - 1)).collect();
    let bottom: Vec<_> = (0..nr).map(|i| (i, 0)).collect();
    wall(&outer, &|c, s| Vec3::new(c, s, 0.0));
    wall(&inner, &|c, s| Vec3::new(-c, -s, 0.0));
    wall(&top, &|_, _| Vec3::Z);
    wall(&bottom, &|_, _| -Vec3::Z);
    // Wind every wall triangle counter-clockwise seen from outside (glTF's front face).
    for tri in g.indices.chunks_exact_mut(3) {
        let p = |i: u32| Vec3::from(g.positions[i as usize]);
        let n = Vec3::from(g.normals[tri[0] as usize]);
        if (p(tri[1]) - p(tri[0])).cross(p(tri[2]) - p(tri[0])).dot(n) < 0.0 {
            tri.swap(1, 2);
        }
    }
    // The section plane at θ0: the grid itself.
    let (st, ct) = scene.theta0.sin_cos();
    let base = g.positions.len() as u32;
    for i in 0..nr {
        for j in 0..nz {
            let p = Vec3::new(rho(i) * ct, rho(i) * st, zed(j)) * 1e-3;
            g.positions.push(p.to_array());
            g.normals.push([-st, ct, 0.0]);
            g.colors
                .push(with_alpha(node_color(field, i, j), SECTION_ALPHA));
        }
    }
    let at = |i: usize, j: usize| base + (i * nz + j) as u32;
    for i in 0..nr - 1 {
        for j in 0..nz - 1 {
            g.indices.extend([
                at(i, j),
                at(i + 1, j),
                at(i + 1, j + 1),
                at(i, j),
                at(i + 1, j + 1),
                at(i, j + 1),
            ]);
        }
    }
    Some(g)
}

/// The file being built: the JSON root and the binary chunk.
struct Builder {
    root: json::Root,
    bin: Vec<u8>,
    buffer: json::Index<json::Buffer>,
    materials: BTreeMap<([u32; 4], bool, bool), json::Index<json::Material>>,
    triangles: usize,
}

impl Builder {
    fn new() -> Self {
        let mut root = json::Root::default();
        let buffer = root.push(json::Buffer {
            byte_length: USize64(0),
            extensions: None,
            extras: None,
            name: None,
            uri: None,
        });
        Self {
            root,
            bin: Vec::new(),
            buffer,
            materials: BTreeMap::new(),
            triangles: 0,
        }
    }

    /// Appends raw data as one buffer view (4-byte aligned: every component here is 4 bytes).
    fn view(
        &mut self,
        bytes: &[u8],
        target: json::buffer::Target,
    ) -> json::Index<json::buffer::View> {
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: self.buffer,
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            extensions: None,
            extras: None,
            name: None,
            target: Some(Valid(target)),
        })
    }

    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        type_: json::accessor::Type,
        component: json::accessor::ComponentType,
        target: json::buffer::Target,
        bounds: Option<([f32; 3], [f32; 3])>,
    ) -> json::Index<json::Accessor> {
        let view = self.view(bytes, target);
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: Some(USize64(0)),
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: None,
            type_: Valid(type_),
            min: bounds.map(|(lo, _)| json::Value::from(lo.to_vec())),
            max: bounds.map(|(_, hi)| json::Value::from(hi.to_vec())),
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// A material of a linear RGBA colour (blended when translucent), or the ring's: unlit,
    /// white, coloured by its vertices.
    fn material(&mut self, color: [f32; 4], ring: bool) -> json::Index<json::Material> {
        self.material_sided(color, ring, false)
    }

    /// [`Self::material`], double-sided when `two_sided` (an open mesh: seen from behind
    /// too, as the renderer draws it).
    fn material_sided(
        &mut self,
        color: [f32; 4],
        ring: bool,
        two_sided: bool,
    ) -> json::Index<json::Material> {
        let key = (color.map(f32::to_bits), ring, two_sided);
        if let Some(m) = self.materials.get(&key) {
            return *m;
        }
        let blend = ring || color[3] < 1.0;
        let name = if ring {
            "ring".to_string()
        } else {
            format!("material_{}", self.materials.len())
        };
        let m = self.root.push(json::Material {
            alpha_mode: Valid(if blend {
                json::material::AlphaMode::Blend
            } else {
                json::material::AlphaMode::Opaque
            }),
            double_sided: ring || blend || two_sided,
            name: Some(name),
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor(if ring {
                    [1.0; 4]
                } else {
                    color.map(|c| c.clamp(0.0, 1.0))
                }),
                metallic_factor: json::material::StrengthFactor(if ring { 0.0 } else { 0.1 }),
                roughness_factor: json::material::StrengthFactor(0.6),
                ..Default::default()
            },
            extensions: ring.then_some(json::extensions::material::Material {
                unlit: Some(json::extensions::material::Unlit {}),
            }),
            ..Default::default()
        });
        self.materials.insert(key, m);
        m
    }

    /// A mesh of one primitive, and the node that holds it.
    fn node(
        &mut self,
        name: String,
        g: &Geometry,
        material: json::Index<json::Material>,
        extras: Option<serde_json::Value>,
    ) -> json::Index<json::Node> {
        use json::accessor::{ComponentType as C, Type as T};
        use json::buffer::Target::{ArrayBuffer, ElementArrayBuffer};
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for p in &g.positions {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let n = g.positions.len();
        let positions = self.accessor(
            bytemuck::cast_slice(&g.positions),
            n,
            T::Vec3,
            C::F32,
            ArrayBuffer,
            Some((lo, hi)),
        );
        let normals = self.accessor(
            bytemuck::cast_slice(&g.normals),
            n,
            T::Vec3,
            C::F32,
            ArrayBuffer,
            None,
        );
        let mut attributes = BTreeMap::new();
        attributes.insert(Valid(json::mesh::Semantic::Positions), positions);
        attributes.insert(Valid(json::mesh::Semantic::Normals), normals);
        if !g.colors.is_empty() {
            let colors = self.accessor(
                bytemuck::cast_slice(&g.colors),
                n,
                T::Vec4,
                C::F32,
                ArrayBuffer,
                None,
            );
            attributes.insert(Valid(json::mesh::Semantic::Colors(0)), colors);
        }
        // 16-bit indices where they fit (every mesh here but a very fine ring), padded to 4
        // bytes so the next view stays aligned.
        let indices = if n <= usize::from(u16::MAX) {
            let mut short: Vec<u16> = g.indices.iter().map(|&i| i as u16).collect();
            let count = short.len();
            if count % 2 == 1 {
                short.push(0);
            }
            let bytes: &[u8] = bytemuck::cast_slice(&short);
            self.accessor(bytes, count, T::Scalar, C::U16, ElementArrayBuffer, None)
        } else {
            let bytes: &[u8] = bytemuck::cast_slice(&g.indices);
            self.accessor(
                bytes,
                g.indices.len(),
                T::Scalar,
                C::U32,
                ElementArrayBuffer,
                None,
            )
        };
        self.triangles += g.indices.len() / 3;
        let mesh = self.root.push(json::Mesh {
            extensions: None,
            extras: None,
            name: Some(name.clone()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: None,
                indices: Some(indices),
                material: Some(material),
                mode: Valid(json::mesh::Mode::Triangles),
                targets: None,
            }],
            weights: None,
        });
        self.root.push(json::Node {
            mesh: Some(mesh),
            name: Some(name),
            extras: extras.and_then(raw),
            ..Default::default()
        })
    }
}

fn raw(v: serde_json::Value) -> Option<Box<serde_json::value::RawValue>> {
    serde_json::value::to_raw_value(&v).ok()
}

/// The scene as a `.glb` (module docs). `meta` goes into the root node's `extras`.
pub fn to_glb(scene: &Scene, meta: &Meta) -> Result<Glb, GltfError> {
    let units = Units {
        cylinder: mesh::unit_cylinder(SEGMENTS),
        sphere: mesh::unit_sphere(SEGMENTS, SPHERE_RINGS),
        cube: mesh::unit_cube(),
        cone: mesh::unit_cone(SEGMENTS),
    };
    let mut b = Builder::new();
    let mut children = Vec::new();
    let part_node = |b: &mut Builder, p: &Part, id: String| {
        let g = solid_geometry(&units, p);
        let mesh = drawn_mesh(p);
        let m = b.material_sided(p.color, false, mesh.is_some_and(|m| !m.mesh.closed));
        let mut extras = serde_json::json!({"label": p.name, "info": p.info});
        if let Some(m) = mesh {
            extras["mesh"] = m.mesh.file.clone().into();
        }
        b.node(id, &g, m, Some(extras))
    };
    for p in &scene.parts {
        let n = part_node(&mut b, p, part_id(p));
        children.push(n);
    }
    if !scene.ghost.is_empty() {
        let parts: Vec<_> = (scene.ghost.iter())
            .map(|p| part_node(&mut b, p, format!("B.{}", part_id(p))))
            .collect();
        let node = b.root.push(json::Node {
            name: Some("B".into()),
            children: Some(parts),
            extras: scene
                .ghost_name
                .as_ref()
                .and_then(|n| raw(serde_json::json!({ "design": n }))),
            ..Default::default()
        });
        children.push(node);
    }
    if let Some(g) = ring_geometry(scene) {
        let m = b.material([1.0; 4], true);
        let n = b.node("ring".into(), &g, m, None);
        children.push(n);
    }
    for (i, glyph) in scene.glyphs.iter().enumerate() {
        let g = glyph_geometry(&units, &glyph.shape);
        let m = b.material(glyph.color, false);
        let kind = match glyph.shape {
            GlyphShape::Ellipsoid { .. } => "ellipsoid",
            GlyphShape::Cone { .. } => "cone",
        };
        let note = scene.glyph_notes.get(i).map(|(_, t)| t.clone());
        let n = b.node(
            format!("glyph_{}.{kind}", i + 1),
            &g,
            m,
            note.map(|t| serde_json::json!({ "label": t })),
        );
        children.push(n);
    }
    // The notes: a node each (at its pin, no mesh) under `notes`.
    if !scene.pins.is_empty() {
        let pins: Vec<_> = (scene.pins.iter())
            .map(|p| {
                b.root.push(json::Node {
                    name: Some(format!("note.{}", p.id)),
                    translation: Some((p.position * 1e-3).to_array()),
                    extras: raw(serde_json::json!({
                        "id": p.id,
                        "text": p.text,
                        "status": if p.open { "open" } else { "resolved" },
                    })),
                    ..Default::default()
                })
            })
            .collect();
        let node = b.root.push(json::Node {
            name: Some("notes".into()),
            children: Some(pins),
            ..Default::default()
        });
        children.push(node);
    }
    let field = scene.ring.as_ref();
    let extras = serde_json::json!({
        "field": field.map(|f| f.kind.label()),
        "unit": field.map(|f| f.kind.unit()),
        "min": field.map(|f| f.min as f64),
        "max": field.map(|f| f.max as f64),
        "design": meta.design,
        "angles_deg": meta.angles_deg,
        "pose_mm": meta.pose_mm,
    });
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let root = b.root.push(json::Node {
        name: Some("fullcircle".into()),
        children: Some(children),
        // −90° about X: the world's +Z goes to glTF's +Y.
        rotation: Some(json::scene::UnitQuaternion([-h, 0.0, 0.0, h])),
        extras: raw(extras),
        ..Default::default()
    });
    let scene_index = b.root.push(json::Scene {
        extensions: None,
        extras: None,
        name: Some("fullcircle".into()),
        nodes: vec![root],
    });
    b.root.scene = Some(scene_index);
    b.root.asset.generator = Some(format!("fullcircle {}", env!("CARGO_PKG_VERSION")));
    b.root.extensions_used = vec!["KHR_materials_unlit".into()];
    let len = b.bin.len();
    if len > u32::MAX as usize / 2 {
        return Err(GltfError::TooLarge(len));
    }
    b.root.buffers[0].byte_length = USize64::from(len);
    let nodes = b.root.nodes.len();
    let meshes = b.root.meshes.len();
    let json = json::serialize::to_vec(&b.root).map_err(|e| GltfError::Encode(e.to_string()))?;
    let glb = gltf::binary::Glb {
        header: gltf::binary::Header {
            magic: *b"glTF",
            version: 2,
            length: 0, // to_vec computes the length it writes
        },
        json: Cow::Owned(json),
        bin: Some(Cow::Owned(b.bin)),
    };
    let bytes = glb.to_vec().map_err(|e| GltfError::Encode(e.to_string()))?;
    Ok(Glb {
        bytes,
        nodes,
        meshes,
        triangles: b.triangles,
    })
}
