//! The distance of two parts' solids, each a capsule (a primitive) or a placed mesh
//! ([`PartMesh`] at a pose), exact in f64:
//!
//! - capsule–capsule: the axis segments' distance less both radii (parry's
//!   segment–segment query);
//! - capsule–mesh: parry's capsule–triangle-mesh distance over the mesh's tree;
//! - mesh–mesh: both trees traversed together (parry's leaf pairs), a pair of nodes skipped
//!   when their boxes are farther apart than the best distance found so far, each pair of
//!   leaves by GJK on the two triangles.
//!
//! Surfaces at a positive distance may still be one inside the other: a closed mesh is a
//! solid, so when the other part's box lies inside its box, one of the other part's points
//! is tested inside it (ray parity, three directions, majority), and a part inside another
//! interferes (distance 0).

use super::PartMesh;
use crate::kinematics::Vec3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{Capsule, Segment};
use std::cell::Cell;
use std::sync::Arc;

/// A part's solid in the world.
#[derive(Debug, Clone)]
pub enum Shape {
    /// The segment `a → b` (world, mm) swept by a ball of `radius_mm`.
    Capsule { a: Vec3, b: Vec3, radius_mm: f64 },
    /// A mesh at a pose (its part's frame).
    Mesh { mesh: Arc<PartMesh>, pose: Pose },
}

fn v(p: &Vec3) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

fn nv(p: Vector) -> Vec3 {
    Vec3::new(p.x, p.y, p.z)
}

impl Shape {
    /// Its box in the world.
    pub fn aabb(&self) -> Aabb {
        match self {
            Shape::Capsule { a, b, radius_mm } => {
                let r = Vector::splat(*radius_mm);
                Aabb::new(v(a).min(v(b)) - r, v(a).max(v(b)) + r)
            }
            Shape::Mesh { mesh, pose } => mesh.mesh.aabb(pose),
        }
    }

    /// A point of the solid (for the inside test).
    fn some_point(&self) -> Vector {
        match self {
            Shape::Capsule { a, .. } => v(a),
            Shape::Mesh { mesh, pose } => pose.transform_point(mesh.mesh.vertices()[0]),
        }
    }
}

/// The distance between the boxes (0 when they overlap): a lower bound of the solids'.
pub fn aabb_gap(a: &Aabb, b: &Aabb) -> f64 {
    let gap = (a.mins - b.maxs).max(b.mins - a.maxs).max(Vector::ZERO);
    gap.length()
}

fn inside(outer: &Aabb, inner: &Aabb) -> bool {
    outer.mins.cmple(inner.mins).all() && inner.maxs.cmple(outer.maxs).all()
}

/// The surface distance of two solids (mm, 0 when they touch, overlap or one holds the
/// other) when it is at most `cutoff`; `None` when it is more.
pub fn distance(a: &Shape, b: &Shape, cutoff: f64) -> Option<f64> {
    let (ba, bb) = (a.aabb(), b.aabb());
    let surface = match (a, b) {
        (
            Shape::Capsule {
                a: p,
                b: q,
                radius_mm: r1,
            },
            Shape::Capsule {
                a: s,
                b: t,
                radius_mm: r2,
            },
        ) => {
            let axes = query::details::distance_segment_segment(
                &Pose::IDENTITY,
                &Segment::new(v(p), v(q)),
                &Segment::new(v(s), v(t)),
            );
            let d = (axes - r1 - r2).max(0.0);
            return (d <= cutoff).then_some(d);
        }
        _ if aabb_gap(&ba, &bb) > cutoff => None,
        (Shape::Mesh { mesh, pose }, c @ Shape::Capsule { .. })
        | (c @ Shape::Capsule { .. }, Shape::Mesh { mesh, pose }) => {
            let Shape::Capsule {
                a: p,
                b: q,
                radius_mm,
            } = c
            else {
                unreachable!()
            };
            let cap = Capsule::new(v(p), v(q), *radius_mm);
            let d = query::distance(pose, &mesh.mesh, &Pose::IDENTITY, &cap)
                .map(|d| d.distance.max(0.0))
                .unwrap_or(f64::INFINITY);
            (d <= cutoff).then_some(d)
        }
        (Shape::Mesh { mesh: m1, pose: p1 }, Shape::Mesh { mesh: m2, pose: p2 }) => {
            mesh_mesh(m1, p1, m2, p2, cutoff).map(|(d, _)| d)
        }
    };
    if surface == Some(0.0) {
        return surface;
    }
    if holds(a, &ba, b, &bb) || holds(b, &bb, a, &ba) {
        return Some(0.0);
    }
    surface
}

/// `outer` is a closed mesh and holds `inner` (their surfaces apart).
fn holds(outer: &Shape, outer_box: &Aabb, inner: &Shape, inner_box: &Aabb) -> bool {
    match outer {
        Shape::Mesh { mesh, pose } if mesh.closed && inside(outer_box, inner_box) => {
            contains(mesh, pose, inner.some_point())
        }
        _ => false,
    }
}

/// Whether the closed `mesh` at `pose` holds the world point `p` (ray parity along three
/// skew directions, the majority deciding, so a ray through an edge does not mislead).
pub fn contains(mesh: &PartMesh, pose: &Pose, p: Vector) -> bool {
    let local = pose.inverse_transform_point(p);
    let lb = mesh.mesh.local_aabb();
    if !(lb.mins.cmple(local).all() && local.cmple(lb.maxs).all()) {
        return false;
    }
    const DIRECTIONS: [[f64; 3]; 3] = [
        [0.577_215_664_9, 0.618_033_988_7, 0.532_088_886_2],
        [-0.690_983_005_6, 0.151_397_836_9, 0.706_850_282_1],
        [0.267_949_192_4, -0.894_427_191_0, -0.358_979_079_3],
    ];
    let votes = (DIRECTIONS.iter())
        .filter(|d| {
            let dir = Vector::from_array(**d).normalize();
            let inv = Vector::ONE / dir;
            let crossings = (mesh.mesh.bvh())
                .leaves(|node| ray_hits_box(local, inv, node.mins(), node.maxs()))
                .filter(|&t| {
                    let tri = mesh.mesh.triangle(t);
                    ray_crosses(local, dir, tri.a, tri.b, tri.c)
                })
                .count();
            crossings % 2 == 1
        })
        .count();
    votes >= 2
}

/// The ray `o + s d` (s ≥ 0; `inv` = 1/d) meets the box.
fn ray_hits_box(o: Vector, inv: Vector, mins: Vector, maxs: Vector) -> bool {
    let t1 = (mins - o) * inv;
    let t2 = (maxs - o) * inv;
    let near = t1.min(t2).max_element();
    let far = t1.max(t2).min_element();
    far >= near.max(0.0)
}

/// Möller–Trumbore: the ray from `o` along `d` crosses the triangle at some `s > 0`.
fn ray_crosses(o: Vector, d: Vector, a: Vector, b: Vector, c: Vector) -> bool {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return false;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let q = s.cross(e1);
    let w = d.dot(q) * inv;
    if w < 0.0 || u + w > 1.0 {
        return false;
    }
    e2.dot(q) * inv > 0.0
}

/// The box `b` (in its frame) as a box of the frame `pos12` maps it into.
fn moved(b: &Aabb, rot_abs: &[[f64; 3]; 3], pos12: &Pose) -> Aabb {
    let c = pos12.transform_point(b.center());
    let h = b.half_extents();
    let e = Vector::new(
        rot_abs[0][0] * h.x + rot_abs[0][1] * h.y + rot_abs[0][2] * h.z,
        rot_abs[1][0] * h.x + rot_abs[1][1] * h.y + rot_abs[1][2] * h.z,
        rot_abs[2][0] * h.x + rot_abs[2][1] * h.y + rot_abs[2][2] * h.z,
    );
    Aabb::new(c - e, c + e)
}

/// The closest distance of two meshes' surfaces when at most `cutoff`, with the two
/// triangles it is between.
fn mesh_mesh(
    m1: &PartMesh,
    p1: &Pose,
    m2: &PartMesh,
    p2: &Pose,
    cutoff: f64,
) -> Option<(f64, (u32, u32))> {
    let pos12 = p1.inv_mul(p2);
    let r = parry3d_f64::math::Mat3::from_quat(pos12.rotation);
    // Row-major |R|.
    let rot_abs: [[f64; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| r.col(j)[i].abs()));
    let best = Cell::new(cutoff);
    let mut found = None;
    let pairs = m1.mesh.bvh().leaf_pairs(m2.mesh.bvh(), |n1, n2| {
        aabb_gap(&n1.aabb(), &moved(&n2.aabb(), &rot_abs, &pos12)) <= best.get()
    });
    for (i, j) in pairs {
        let t1 = m1.mesh.triangle(i);
        let t2 = m2.mesh.triangle(j);
        let d = query::details::distance_support_map_support_map(&pos12, &t1, &t2).max(0.0);
        if d <= best.get() && found.is_none_or(|(fd, _)| d < fd) {
            best.set(d);
            found = Some((d, (i, j)));
            if d == 0.0 {
                break;
            }
        }
    }
    found
}

/// The two closest points of two solids (world, mm): on each surface; where they touch or
/// overlap, a point they share (twice); where one holds the other, a point of the inner one
/// (twice).
pub fn closest_points(a: &Shape, b: &Shape) -> [Vec3; 2] {
    let pts = match (a, b) {
        (
            Shape::Capsule {
                a: p,
                b: q,
                radius_mm: r1,
            },
            Shape::Capsule {
                a: s,
                b: t,
                radius_mm: r2,
            },
        ) => {
            let cp = query::details::closest_points_segment_segment(
                &Pose::IDENTITY,
                &Segment::new(v(p), v(q)),
                &Segment::new(v(s), v(t)),
                f64::MAX,
            );
            let (x, y) = match cp {
                ClosestPoints::WithinMargin(x, y) => (x, y),
                _ => (v(p), v(s)),
            };
            let gap = (y - x).length();
            let dir = if gap > 0.0 { (y - x) / gap } else { Vector::X };
            if gap >= r1 + r2 {
                [x + dir * *r1, y - dir * *r2]
            } else {
                // Overlapping: the middle of the stretch of the line inside both balls.
                let m = x + dir * (0.5 * (gap - r2 + r1));
                [m, m]
            }
        }
        (Shape::Mesh { mesh: m1, pose: p1 }, Shape::Mesh { mesh: m2, pose: p2 }) => {
            match mesh_mesh(m1, p1, m2, p2, f64::INFINITY) {
                Some((_, (i, j))) => {
                    let (t1, t2) = (m1.mesh.triangle(i), m2.mesh.triangle(j));
                    points(p1, &t1, p2, &t2)
                }
                None => [a.some_point(); 2],
            }
        }
        (
            Shape::Mesh { mesh, pose },
            Shape::Capsule {
                a: p,
                b: q,
                radius_mm,
            },
        ) => {
            let cap = Capsule::new(v(p), v(q), *radius_mm);
            points(pose, &mesh.mesh, &Pose::IDENTITY, &cap)
        }
        (
            Shape::Capsule {
                a: p,
                b: q,
                radius_mm,
            },
            Shape::Mesh { mesh, pose },
        ) => {
            let cap = Capsule::new(v(p), v(q), *radius_mm);
            points(&Pose::IDENTITY, &cap, pose, &mesh.mesh)
        }
    };
    let surface = (pts[1] - pts[0]).length();
    let (ba, bb) = (a.aabb(), b.aabb());
    if surface > 0.0 {
        if holds(a, &ba, b, &bb) {
            return [nv(b.some_point()); 2];
        }
        if holds(b, &bb, a, &ba) {
            return [nv(a.some_point()); 2];
        }
    }
    pts.map(nv)
}

/// parry's closest points; where the shapes intersect, the middle of their contact points.
fn points(
    p1: &Pose,
    g1: &dyn parry3d_f64::shape::Shape,
    p2: &Pose,
    g2: &dyn parry3d_f64::shape::Shape,
) -> [Vector; 2] {
    match query::closest_points(p1, g1, p2, g2, f64::MAX) {
        Ok(ClosestPoints::WithinMargin(x, y)) => [x, y],
        _ => match query::contact(p1, g1, p2, g2, 0.0) {
            Ok(Some(c)) => {
                let m = 0.5 * (c.point1 + c.point2);
                [m, m]
            }
            _ => [p1.translation, p1.translation],
        },
    }
}
