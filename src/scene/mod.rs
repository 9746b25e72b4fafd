//! The drawable scene: the mechanism at a configuration as simple solids (cylinders,
//! spheres, boxes), and the colour-mapped workspace ring. Pure data (glam, f32, mm); the
//! renderer draws it and the app hit-tests it.

pub mod colormap;
pub mod interference;
pub mod ring;

use crate::clearance::Solid;
use crate::design::Design;
use crate::kinematics::{Configuration, Vec3 as DVec3};
use crate::mesh::PartMesh;
use glam::{Quat, Vec3};
pub use ring::{FieldKind, RingField};
use std::sync::Arc;

/// A solid primitive, in world coordinates (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A cylinder from `a` to `b`.
    Cylinder { a: Vec3, b: Vec3, radius: f32 },
    /// A sphere.
    Sphere { center: Vec3, radius: f32 },
    /// A box with half extents along its rotated axes.
    Cuboid {
        center: Vec3,
        half: Vec3,
        rotation: Quat,
    },
}

/// What a part is (for colour, hover text and tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    Base,
    Axis,
    /// Chain 3's carrier (turns with θ0).
    Carrier,
    /// Active link of chain `i` (0-based).
    ActiveLink(usize),
    /// Strut `j` of chain `i`.
    Strut(usize, usize),
    /// A spherical joint of chain `i`.
    Joint(usize),
    /// The active joint (pivot) of chain `i`.
    Pivot(usize),
    Platform,
    Spindle,
}

/// One drawable part.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    pub name: String,
    pub role: Role,
    /// Which of the mechanism's parts it is (its stable id, docs/model.md §14).
    pub solid: Solid,
    /// The primitive drawn when the part has no mesh, or primitives are asked for.
    pub shape: Shape,
    /// The part's CAD mesh where the design gives one (docs/model.md §15), placed.
    pub mesh: Option<PlacedMesh>,
    /// Linear RGBA.
    pub color: [f32; 4],
    /// Shown on hover: length, joint angle.
    pub info: String,
}

impl Part {
    /// The stable id of the part (the glTF node name, docs/model.md §14): `chainN.`-prefixed for a chain's parts (the hover name
    /// stays in the node's `extras`).
    pub fn id(&self) -> String {
        self.solid.id()
    }
}

/// A part's mesh at a configuration: the mesh in its part's frame and the frame's
/// transform into the world (mm; a rotation and a translation).
#[derive(Clone)]
pub struct PlacedMesh {
    pub mesh: Arc<PartMesh>,
    pub model: glam::Mat4,
}

impl PlacedMesh {
    /// Of `solid`'s mesh in `design`, at `config` (`None` without one).
    pub fn of(design: &Design, config: &Configuration, solid: Solid) -> Option<Self> {
        let mesh = design.meshes.loaded.as_ref()?.parts.get(&solid)?.clone();
        let f = crate::mesh::frames::frame(design, config, solid);
        let c = |v: &DVec3| glam::Vec4::new(v.x as f32, v.y as f32, v.z as f32, 0.0);
        let mut o = c(&f.origin);
        o.w = 1.0;
        let model = glam::Mat4::from_cols(c(&f.x), c(&f.y), c(&f.z), o);
        Some(Self { mesh, model })
    }

    /// The same mesh placed alike: the file's contents and placement, and every point of
    /// it within 1 µm (the frames' origins, and their axes times the mesh's reach).
    pub fn same_as(&self, other: &PlacedMesh) -> bool {
        let reach = (self.mesh.lo.abs().max(self.mesh.hi.abs()).length() as f32).max(1.0);
        let (a, b) = (self.model, other.model);
        self.mesh.digest == other.mesh.digest
            && a.w_axis.distance(b.w_axis) < 1e-3
            && [
                (a.x_axis, b.x_axis),
                (a.y_axis, b.y_axis),
                (a.z_axis, b.z_axis),
            ]
            .iter()
            .all(|(u, v)| u.distance(*v) * reach < 1e-3)
    }
}

impl PartialEq for PlacedMesh {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.mesh, &other.mesh) && self.model == other.model
    }
}

impl std::fmt::Debug for PlacedMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlacedMesh")
            .field("file", &self.mesh.file)
            .field("model", &self.model)
            .finish()
    }
}

/// Part colours (sRGB, converted to linear when used).
pub mod palette {
    pub const BASE: [f32; 3] = [0.42, 0.44, 0.48];
    pub const AXIS: [f32; 3] = [0.25, 0.25, 0.28];
    pub const CHAIN: [[f32; 3]; 3] = [[0.16, 0.42, 0.80], [0.90, 0.45, 0.10], [0.20, 0.62, 0.30]];
    pub const STRUT: [[f32; 3]; 3] = [[0.45, 0.65, 0.92], [0.97, 0.70, 0.42], [0.52, 0.82, 0.55]];
    pub const JOINT: [f32; 3] = [0.30, 0.30, 0.33];
    pub const WARNING: [f32; 3] = [0.92, 0.08, 0.08];
    pub const PLATFORM: [f32; 3] = [0.86, 0.78, 0.20];
    pub const SPINDLE: [f32; 3] = [0.60, 0.10, 0.60];
    pub const CARRIER: [f32; 3] = [0.55, 0.58, 0.62];
    /// Design B's ghost in a comparison.
    pub const GHOST: [f32; 3] = [0.78, 0.16, 0.70];
}

/// The opacity of design B's ghost.
pub const GHOST_ALPHA: f32 = 0.42;

/// A translucent glyph (world coordinates, mm), drawn after the solids.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GlyphShape {
    /// The unit sphere mapped by `axes` (its columns are the semi-axes) about `center`.
    Ellipsoid { center: Vec3, axes: glam::Mat3 },
    /// A cone from `apex` along `axis` (its length is the height) to a base of `radius`.
    Cone { apex: Vec3, axis: Vec3, radius: f32 },
}

/// A glyph with its linear RGBA colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Glyph {
    pub shape: GlyphShape,
    pub color: [f32; 4],
}

/// The default magnification of the error ellipsoid (µm drawn as mm).
pub const DEFAULT_MAGNIFICATION: f64 = 1000.0;

/// The tilt cone's magnification over the ellipsoid's.
pub const CONE_FACTOR: f64 = 10.0;

/// Colours of the error glyphs (linear RGBA).
pub fn ellipsoid_color() -> [f32; 4] {
    let mut c = linear_rgba([0.98, 0.50, 0.05]);
    c[3] = 0.55;
    c
}

/// The tilt cone's colour (linear RGBA).
pub fn cone_color() -> [f32; 4] {
    let mut c = linear_rgba([0.05, 0.70, 0.85]);
    c[3] = 0.40;
    c
}

/// The worst node's marker colour (linear RGBA).
pub fn marker_color() -> [f32; 4] {
    linear_rgba([0.95, 0.05, 0.45])
}

/// sRGB component to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear → sRGB-encoded, one channel in [0, 1].
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// An sRGB colour as linear RGBA (opaque).
pub fn linear_rgba(c: [f32; 3]) -> [f32; 4] {
    [
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        1.0,
    ]
}

fn v(p: &DVec3) -> Vec3 {
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}

/// The mechanism and the ring, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub parts: Vec<Part>,
    /// A compared design B at the same pose, drawn as a translucent ghost over the parts
    /// (only its parts that differ from A's); empty without a comparison.
    pub ghost: Vec<Part>,
    /// Design B's name while a ghost is drawn (for the legend).
    pub ghost_name: Option<String>,
    /// Translucent glyphs over the mechanism: the error ellipsoid, the tilt cone, the
    /// worst-node marker.
    pub glyphs: Vec<Glyph>,
    /// Legend lines for the glyphs: a linear colour and its text.
    pub glyph_notes: Vec<([f32; 4], String)>,
    /// The review's notes pinned where they are anchored (drawn by the overlay).
    pub pins: Vec<Pin>,
    pub ring: Option<RingField>,
    /// Platform azimuth θ0 (rad): the section plane is drawn there.
    pub theta0: f32,
    /// Task-section extents (ρ min, ρ max, z min, z max), mm.
    pub task: [f32; 4],
    /// Centre and radius of a sphere holding the mechanism and the ring.
    pub center: Vec3,
    pub radius: f32,
}

/// A note's pin: where it stands (world, mm), its number, whether it is open, whether it is
/// the one highlighted (drawn larger, with its text).
#[derive(Debug, Clone, PartialEq)]
pub struct Pin {
    /// The note's id.
    pub id: String,
    pub position: Vec3,
    pub number: usize,
    pub open: bool,
    pub highlighted: bool,
    pub text: String,
}

/// Sizes of the drawn solids relative to the design (mm).
struct Sizes {
    link: f32,
    strut: f32,
    joint: f32,
}

impl Scene {
    /// Builds the mechanism's parts at a configuration (docs/model.md §1 joint points); joints
    /// whose β is beyond its limit are drawn in the warning colour.
    pub fn new(design: &Design, config: &Configuration, ring: Option<RingField>) -> Self {
        Self::build(design, config, ring, true)
    }

    fn build(
        design: &Design,
        config: &Configuration,
        ring: Option<RingField>,
        labels: bool,
    ) -> Self {
        // Texts are formatted only when wanted.
        let text = |f: &dyn Fn() -> String| if labels { f() } else { String::new() };
        let g = config.world();
        let e = design.e() as f32;
        // The parts' radii of the one physical model (docs/model.md §13).
        let radii = interference::Radii::of(design);
        let sz = Sizes {
            link: radii.link_radius_mm as f32,
            strut: radii.strut_radius_mm as f32,
            joint: radii.platform_radius_mm as f32,
        };
        let frame = &config.frame;
        let (r_hat, z_hat) = (v(&frame.r), Vec3::Z);
        let betas = config.betas();
        let beta_ok = config.beta_ok(design);
        let mut parts = Vec::new();
        let task = &design.task;
        let rho_max = task.rho_max as f32;
        let h = design.h() as f32;

        // Fixed base: a squat drum under the common Z axis, and the axis itself.
        let base_r = radii.column_radius_mm as f32;
        parts.push(Part {
            name: text(&|| "base".into()),
            role: Role::Base,
            solid: Solid::Base,
            mesh: None,
            shape: Shape::Cylinder {
                a: Vec3::new(0.0, 0.0, -0.5 * base_r),
                b: Vec3::new(0.0, 0.0, -0.1 * base_r),
                radius: base_r,
            },
            color: linear_rgba(palette::BASE),
            info: text(&|| "fixed base".into()),
        });
        let top = (task.z_max as f32).max(h) + 0.4 * base_r;
        parts.push(Part {
            name: text(&|| "Z axis".into()),
            role: Role::Axis,
            solid: Solid::Axis,
            mesh: None,
            shape: Shape::Cylinder {
                a: Vec3::new(0.0, 0.0, -0.1 * base_r),
                b: Vec3::new(0.0, 0.0, top),
                radius: radii.axis_radius_mm() as f32,
            },
            color: linear_rgba(palette::AXIS),
            info: text(&|| "common axis Z of chains 1, 2 and the carrier".into()),
        });
        // Chain 3's carrier: an arm from the axis out to the pivot B3, turning with θ0.
        let b3 = v(&g.b[2]);
        parts.push(Part {
            name: text(&|| "carrier".into()),
            role: Role::Carrier,
            solid: Solid::Carrier,
            mesh: None,
            shape: Shape::Cuboid {
                center: b3 - 0.5 * sz.link * z_hat,
                half: Vec3::new(1.2 * sz.link, 1.2 * sz.link, 0.5 * sz.link),
                rotation: Quat::from_rotation_z(config.pose.theta0 as f32),
            },
            color: linear_rgba(palette::CARRIER),
            info: text(&|| {
                format!(
                    "chain-3 carrier at θ0 = {:.2}°, pivot height h = {:.1} mm",
                    config.pose.theta0.to_degrees(),
                    design.h()
                )
            }),
        });

        for i in 0..3 {
            let (b, c, a) = (v(&g.b[i]), v(&g.c[i]), v(&g.a[i]));
            let chain = i + 1;
            parts.push(Part {
                name: text(&|| format!("pivot {chain}")),
                role: Role::Pivot(i),
                solid: Solid::Pivot(i),
                mesh: None,
                shape: Shape::Sphere {
                    center: b,
                    radius: 1.2 * sz.joint,
                },
                color: linear_rgba(palette::JOINT),
                info: text(&|| {
                    format!(
                        "active joint of chain {chain}, θ{chain} = {:.3}°",
                        config.theta[i].to_degrees()
                    )
                }),
            });
            parts.push(Part {
                name: text(&|| format!("active link {chain}")),
                role: Role::ActiveLink(i),
                solid: Solid::ActiveLink(i),
                mesh: None,
                shape: Shape::Cylinder {
                    a: b,
                    b: c,
                    radius: sz.link,
                },
                color: linear_rgba(palette::CHAIN[i]),
                info: text(&|| {
                    format!(
                        "l = {:.1} mm, θ{chain} = {:.3}°",
                        design.active_length(i),
                        config.theta[i].to_degrees()
                    )
                }),
            });
            // Joint-pair cross bar at C_i and A_i.
            let n = v(&g.n[i]);
            let half = 0.5 * e * n;
            let warn = !beta_ok[i];
            let joint_color = if warn {
                linear_rgba(palette::WARNING)
            } else {
                linear_rgba(palette::JOINT)
            };
            let beta_text = text(&|| {
                let limit = if i < 2 {
                    format!("limit ≤ {}°", design.limits.beta12_max_deg)
                } else {
                    format!("limit ≥ {}°", design.limits.beta3_min_deg)
                };
                format!(
                    "β{chain} = {:.2}° ({limit}{})",
                    betas[i].to_degrees(),
                    if warn { ", VIOLATED" } else { "" }
                )
            });
            parts.push(Part {
                name: text(&|| format!("link-side joint pair {chain}")),
                role: Role::Joint(i),
                solid: Solid::JointPair(i),
                mesh: None,
                shape: Shape::Cylinder {
                    a: c - half,
                    b: c + half,
                    radius: 0.6 * sz.link,
                },
                color: joint_color,
                info: text(&|| {
                    format!("joint pair at C{chain}, spacing e = {e:.1} mm, {beta_text}")
                }),
            });
            for (j, sign) in [1.0f32, -1.0].iter().enumerate() {
                let cj = c + *sign * half;
                let aj = a + *sign * half;
                parts.push(Part {
                    name: text(&|| format!("strut {chain}.{}", j + 1)),
                    role: Role::Strut(i, j),
                    solid: Solid::Strut(i, j),
                    mesh: None,
                    shape: Shape::Cylinder {
                        a: cj,
                        b: aj,
                        radius: sz.strut,
                    },
                    color: linear_rgba(palette::STRUT[i]),
                    info: text(&|| format!("l2 = {:.1} mm, {beta_text}", design.strut_length(i))),
                });
                for (p, side) in [(cj, "C"), (aj, "A")] {
                    parts.push(Part {
                        name: text(&|| format!("spherical joint {side}{chain}{}", j + 1)),
                        role: Role::Joint(i),
                        solid: if side == "C" {
                            Solid::JointC(i, j)
                        } else {
                            Solid::JointA(i, j)
                        },
                        mesh: None,
                        shape: Shape::Sphere {
                            center: p,
                            radius: sz.joint,
                        },
                        color: joint_color,
                        info: beta_text.clone(),
                    });
                }
            }
        }

        // The platform: 2·l0 long along t̂ through P, a bracket to chain 3's attachment,
        // and a short spindle axis below P.
        let p = v(&g.p);
        let l0 = design.l0() as f32;
        let rot = Quat::from_rotation_z(config.pose.theta0 as f32);
        let thick = (0.6 * sz.link).max(4.0);
        parts.push(Part {
            name: text(&|| "platform".into()),
            role: Role::Platform,
            solid: Solid::Platform,
            mesh: None,
            shape: Shape::Cuboid {
                center: p,
                half: Vec3::new(1.6 * sz.link, l0 + sz.joint, thick),
                rotation: rot,
            },
            color: linear_rgba(palette::PLATFORM),
            info: text(&|| {
                format!(
                    "2·l0 = {:.1} mm at ρ = {:.2} mm, z = {:.2} mm, θ0 = {:.2}°",
                    2.0 * design.l0(),
                    config.pose.rho,
                    config.pose.z,
                    config.pose.theta0.to_degrees()
                )
            }),
        });
        let a3 = v(&g.a[2]);
        parts.push(Part {
            name: text(&|| "platform bracket".into()),
            role: Role::Platform,
            solid: Solid::Bracket,
            mesh: None,
            shape: Shape::Cylinder {
                a: p - 0.2 * sz.link * r_hat,
                b: a3,
                radius: 0.8 * sz.link,
            },
            color: linear_rgba(palette::PLATFORM),
            info: text(&|| {
                format!(
                    "to chain 3: s = {:.1} mm, b0 = {:.1} mm",
                    design.s(),
                    design.b0()
                )
            }),
        });
        let spindle_len = (1.5 * l0).clamp(20.0, 120.0);
        parts.push(Part {
            name: text(&|| "spindle".into()),
            role: Role::Spindle,
            solid: Solid::Spindle,
            mesh: None,
            shape: Shape::Cylinder {
                a: p,
                b: p - spindle_len * z_hat,
                radius: 0.45 * sz.link,
            },
            color: linear_rgba(palette::SPINDLE),
            info: text(&|| format!("spindle axis through P, {:.1} mm shown", spindle_len)),
        });

        // Each part with a mesh in the design carries it, placed in its frame.
        if design.meshes.loaded.is_some() {
            for p in &mut parts {
                p.mesh = PlacedMesh::of(design, config, p.solid);
            }
        }

        let task_arr = [
            task.rho_min as f32,
            task.rho_max as f32,
            task.z_min as f32,
            task.z_max as f32,
        ];
        let reach =
            (design.l1().max(design.l13() + design.s()) + design.l2().max(design.l23())) as f32;
        let radius = rho_max.max(reach * 0.9) * 1.05;
        let zc = 0.5 * (task.z_min as f32 + task.z_max as f32);
        Self {
            parts,
            ghost: Vec::new(),
            ghost_name: None,
            glyphs: Vec::new(),
            glyph_notes: Vec::new(),
            pins: Vec::new(),
            ring,
            theta0: config.pose.theta0 as f32,
            task: task_arr,
            center: Vec3::new(0.0, 0.0, zc),
            radius,
        }
    }

    /// Adds design B at `config_b` (the same pose as A's) as the ghost: B's parts in
    /// [`palette::GHOST`] at [`GHOST_ALPHA`] opacity, leaving out those that coincide with
    /// A's (within 1 µm), so what the ghost shows is what differs.
    pub fn with_ghost(mut self, design_b: &Design, config_b: &Configuration) -> Self {
        let b = Scene::new(design_b, config_b, None);
        let same = |x: &Shape, y: &Shape| {
            let close = |p: Vec3, q: Vec3| p.distance(q) < 1e-3;
            match (x, y) {
                (
                    Shape::Cylinder { a, b, radius },
                    Shape::Cylinder {
                        a: a2,
                        b: b2,
                        radius: r2,
                    },
                ) => close(*a, *a2) && close(*b, *b2) && (radius - r2).abs() < 1e-3,
                (
                    Shape::Sphere { center, radius },
                    Shape::Sphere {
                        center: c2,
                        radius: r2,
                    },
                ) => close(*center, *c2) && (radius - r2).abs() < 1e-3,
                (
                    Shape::Cuboid {
                        center,
                        half,
                        rotation,
                    },
                    Shape::Cuboid {
                        center: c2,
                        half: h2,
                        rotation: q2,
                    },
                ) => {
                    // Every corner within 1 µm: the centres, and each half-axis turned.
                    close(*center, *c2)
                        && [Vec3::X, Vec3::Y, Vec3::Z]
                            .iter()
                            .all(|e| close(*rotation * (*e * *half), *q2 * (*e * *h2)))
                }
                _ => false,
            }
        };
        let mut color = linear_rgba(palette::GHOST);
        color[3] = GHOST_ALPHA;
        self.ghost_name = Some(design_b.name.clone());
        self.ghost = b
            .parts
            .into_iter()
            .enumerate()
            .filter(|(i, p)| {
                // What is drawn is compared: the meshes where both have one, else the
                // primitives.
                self.parts.get(*i).is_none_or(|a| match (&a.mesh, &p.mesh) {
                    (None, None) => !same(&a.shape, &p.shape),
                    (Some(x), Some(y)) => !x.same_as(y),
                    _ => true,
                })
            })
            .map(|(_, mut p)| {
                p.name = format!("B: {}", p.name);
                p.color = color;
                p
            })
            .collect();
        self
    }

    /// Adds the pose error at the configuration drawn, magnified `magnification` times: the
    /// 3σ position ellipsoid at P (its semi-axes `3√λ` of the covariance along the
    /// eigenvectors) and the cone of the 3σ tilt about the spindle axis (apex at P, along
    /// the drawn spindle, half-angle `10 × magnification × 3σ(δα)`, [`CONE_FACTOR`]), with
    /// their legend lines.
    pub fn with_error_glyphs(
        mut self,
        error: &crate::analysis::contributions::ErrorAt,
        magnification: f64,
    ) -> Self {
        let Some(spindle) = self.parts_with(Role::Spindle).next() else {
            return self;
        };
        let Shape::Cylinder { a: p, b: end, .. } = spindle.shape else {
            return self;
        };
        let e = &error.ellipsoid;
        // µm × magnification, drawn in mm.
        let scale = 1e-3 * magnification;
        let axis = |i: usize| {
            let d = e.directions[i];
            Vec3::new(d.x as f32, d.y as f32, d.z as f32) * (e.axes_um[i] * scale) as f32
        };
        self.glyphs.push(Glyph {
            shape: GlyphShape::Ellipsoid {
                center: p,
                axes: glam::Mat3::from_cols(axis(0), axis(1), axis(2)),
            },
            color: ellipsoid_color(),
        });
        // The cone is magnified ten times more than the ellipsoid: a tilt of micro-radians
        // at the ellipsoid's scale would open by a fraction of a degree.
        let cone_mag = CONE_FACTOR * magnification;
        let tilt = 3.0 * error.tilt_sigma_urad * 1e-6 * cone_mag;
        let height = end - p;
        self.glyphs.push(Glyph {
            shape: GlyphShape::Cone {
                apex: p,
                axis: height,
                radius: height.length() * tilt.min(1.5).tan() as f32,
            },
            color: cone_color(),
        });
        let mag = |m: f64| {
            if m.fract() == 0.0 && m.abs() < 1e12 {
                format!("{}", m as i64)
            } else {
                format!("{m:.4}")
            }
        };
        self.glyph_notes.push((
            ellipsoid_color(),
            format!(
                "3σ position ×{}: {:.1} × {:.1} × {:.1} µm",
                mag(magnification),
                e.axes_um[0],
                e.axes_um[1],
                e.axes_um[2]
            ),
        ));
        self.glyph_notes.push((
            cone_color(),
            format!(
                "3σ(δα) tilt cone ×{}: {:.2} µrad",
                mag(cone_mag),
                3.0 * error.tilt_sigma_urad
            ),
        ));
        self
    }

    /// Pins the review's `notes` (numbered from 1 in their order) where they are anchored
    /// at `config`; `highlight` is the note (by index) drawn larger with its text.
    pub fn with_notes(
        mut self,
        design: &Design,
        config: &Configuration,
        notes: &[crate::notes::Note],
        highlight: Option<usize>,
    ) -> Self {
        self.pins = notes
            .iter()
            .enumerate()
            .map(|(i, n)| Pin {
                id: n.id.clone(),
                position: v(&n.world_point(design, config)),
                number: i + 1,
                open: n.status == crate::notes::NoteStatus::Open,
                highlighted: highlight == Some(i),
                text: n.text.clone(),
            })
            .collect();
        self
    }

    /// Marks the grid node `(ρ, z)` on the section plane (the worst node of a map).
    pub fn with_marker(mut self, rho: f64, z: f64, label: String) -> Self {
        let (s, c) = self.theta0.sin_cos();
        let center = Vec3::new(rho as f32 * c, rho as f32 * s, z as f32);
        let r = (0.02 * (self.task[1] - self.task[0])).clamp(3.0, 12.0);
        self.glyphs.push(Glyph {
            shape: GlyphShape::Ellipsoid {
                center,
                axes: glam::Mat3::from_diagonal(Vec3::splat(r)),
            },
            color: marker_color(),
        });
        self.glyph_notes.push((marker_color(), label));
        self
    }

    /// The parts that interfere at `config` (docs/model.md §14: pairs of different bodies
    /// closer than nothing, meshes where the design gives them) drawn in the warning colour.
    pub fn with_interference(mut self, design: &Design, config: &Configuration) -> Self {
        let hits = crate::clearance::Parts::new(design, config).collisions(0.0);
        let warn = linear_rgba(palette::WARNING);
        for i in interference::highlighted(&self, &hits) {
            self.parts[i].color = warn;
        }
        self
    }

    /// Every part (and the ghost's) drawn as its primitive.
    pub fn without_meshes(mut self) -> Self {
        for p in self.parts.iter_mut().chain(&mut self.ghost) {
            p.mesh = None;
        }
        self
    }

    /// Parts with a role.
    pub fn parts_with(&self, role: Role) -> impl Iterator<Item = &Part> {
        self.parts.iter().filter(move |p| p.role == role)
    }
}
