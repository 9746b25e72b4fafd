//! The distance of two parts' solids, each a capsule (a primitive) or a placed mesh
//! ([`PartMesh`] at a pose), exact in f64:
//!
//! - capsule–capsule: the axis segments' distance less both radii (parry's
//!   segment–segment query);
//! - capsule–mesh and mesh–mesh: two trees descended together best first ([`super::tree`];
//!   a capsule is cut into pieces about its diameter long), each pair of leaves by the
//!   closed-form triangle–triangle or segment–triangle distance ([`super::exact`]).
//!
//! Surfaces at a positive distance may still be one inside the other: a closed mesh is a
//! solid, so one of the other part's points is tested inside it (first against its own box,
//! then by ray parity along three directions, the majority deciding), and a part inside
//! another interferes (distance 0).

use super::PartMesh;
use super::exact;
use crate::kinematics::Vec3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::Segment;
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
            Shape::Mesh { mesh, pose } => mesh.aabb(pose),
        }
    }

    /// A point of the solid (for the inside test).
    fn some_point(&self) -> Vector {
        match self {
            Shape::Capsule { a, .. } => v(a),
            Shape::Mesh { mesh, pose } => pose.transform_point(mesh.vertices[0]),
        }
    }
}

/// The distance between the boxes (0 when they overlap): a lower bound of the solids'.
pub fn aabb_gap(a: &Aabb, b: &Aabb) -> f64 {
    let gap = (a.mins - b.maxs).max(b.mins - a.maxs).max(Vector::ZERO);
    gap.length()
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
        (
            Shape::Mesh { mesh, pose },
            Shape::Capsule {
                a: p,
                b: q,
                radius_mm,
            },
        )
        | (
            Shape::Capsule {
                a: p,
                b: q,
                radius_mm,
            },
            Shape::Mesh { mesh, pose },
        ) => mesh_capsule(mesh, pose, p, q, *radius_mm, cutoff).map(|(d, _)| d),
        (Shape::Mesh { mesh: m1, pose: p1 }, Shape::Mesh { mesh: m2, pose: p2 }) => {
            mesh_mesh(m1, p1, m2, p2, cutoff).map(|(d, _)| d)
        }
    };
    if surface == Some(0.0) {
        return surface;
    }
    if holds(a, b) || holds(b, a) {
        return Some(0.0);
    }
    surface
}

/// `outer` is a closed mesh and holds `inner` (their surfaces apart).
fn holds(outer: &Shape, inner: &Shape) -> bool {
    match outer {
        // (Not the boxes first: a mesh's world box is its frame's box turned, looser than
        // the mesh, so a part wholly inside could poke out of it; `contains` rejects a
        // point outside the outer mesh's own box at once.)
        Shape::Mesh { mesh, pose } if mesh.closed => contains(mesh, pose, inner.some_point()),
        _ => false,
    }
}

/// Whether the closed `mesh` at `pose` holds the world point `p` (ray parity along three
/// skew directions, the majority deciding, so a ray through an edge does not mislead).
pub fn contains(mesh: &PartMesh, pose: &Pose, p: Vector) -> bool {
    contains_in_frame(mesh, pose.inverse_transform_point(p))
}

/// [`contains`] with the point given in the mesh's own frame.
pub fn contains_in_frame(mesh: &PartMesh, local: Vector) -> bool {
    if !(mesh.lo.cmple(local).all() && local.cmple(mesh.hi).all()) {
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
            let mut crossings = 0usize;
            mesh.tree.visit(
                |lo, hi| ray_hits_box(local, inv, lo, hi),
                |k| {
                    let t = &mesh.pieces[k as usize];
                    crossings += usize::from(
                        exact::crossing(local, dir, t.a, t.b, t.c).is_some_and(|s| s > 0.0),
                    );
                },
            );
            crossings % 2 == 1
        })
        .count();
    votes >= 2
}

/// Where the world ray `o + s d` (s ≥ 0) first meets the surface of `mesh` at `pose`, as
/// its `s` (picking a part in the view).
pub fn ray(mesh: &PartMesh, pose: &Pose, o: Vector, d: Vector) -> Option<f64> {
    ray_in_frame(
        mesh,
        pose.inverse_transform_point(o),
        pose.rotation.inverse() * d,
    )
}

/// [`ray`] with the ray given in the mesh's own frame.
pub fn ray_in_frame(mesh: &PartMesh, lo: Vector, ld: Vector) -> Option<f64> {
    let inv = Vector::ONE / ld;
    let best = std::cell::Cell::new(f64::INFINITY);
    mesh.tree.visit(
        |a, b| ray_hits_box(lo, inv, a, b) && box_near(lo, inv, a, b) <= best.get(),
        |k| {
            let t = &mesh.pieces[k as usize];
            if let Some(s) = exact::crossing(lo, ld, t.a, t.b, t.c).filter(|s| *s >= 0.0) {
                best.set(best.get().min(s));
            }
        },
    );
    Some(best.get()).filter(|s| s.is_finite())
}

/// Where the ray enters the box (0 when it starts inside).
fn box_near(o: Vector, inv: Vector, mins: Vector, maxs: Vector) -> f64 {
    let t1 = (mins - o) * inv;
    let t2 = (maxs - o) * inv;
    t1.min(t2).max_element().max(0.0)
}

/// The ray `o + s d` (s ≥ 0; `inv` = 1/d) meets the box.
fn ray_hits_box(o: Vector, inv: Vector, mins: Vector, maxs: Vector) -> bool {
    let t1 = (mins - o) * inv;
    let t2 = (maxs - o) * inv;
    let near = t1.min(t2).max_element();
    let far = t1.max(t2).min_element();
    far >= near.max(0.0)
}

/// The closest points of two meshes' surfaces when at most `cutoff` apart (the first
/// mesh's frame): `(distance, (x1, x2))`.
fn mesh_mesh(
    m1: &PartMesh,
    p1: &Pose,
    m2: &PartMesh,
    p2: &Pose,
    cutoff: f64,
) -> Option<(f64, (Vector, Vector))> {
    let pos12 = p1.inv_mul(p2);
    let tri = |t: &parry3d_f64::shape::Triangle| [t.a, t.b, t.c];
    let moved = |t: &parry3d_f64::shape::Triangle| tri(t).map(|x| pos12.transform_point(x));
    let (d, (i, j)) = super::tree::closest(&m1.tree, &m2.tree, &pos12, cutoff, |i, j, best| {
        let (t1, t2) = (tri(&m1.pieces[i as usize]), moved(&m2.pieces[j as usize]));
        // The triangles' boxes first.
        let (lo1, hi1) = (t1[0].min(t1[1]).min(t1[2]), t1[0].max(t1[1]).max(t1[2]));
        let (lo2, hi2) = (t2[0].min(t2[1]).min(t2[2]), t2[0].max(t2[1]).max(t2[2]));
        let gap = (lo1 - hi2).max(lo2 - hi1).max(Vector::ZERO).length();
        if gap > best {
            return None;
        }
        let (x, y) = exact::triangle_triangle(t1, t2);
        Some(x.distance(y))
    })?;
    let pts = exact::triangle_triangle(tri(&m1.pieces[i as usize]), moved(&m2.pieces[j as usize]));
    Some((d, pts))
}

/// The closest points of a mesh's surface and a capsule when at most `cutoff` apart (the
/// mesh's frame): `(distance, (on the mesh, on the capsule))`. The capsule is cut into
/// pieces about its diameter long (at most 256), with a tree of their own.
fn mesh_capsule(
    mesh: &PartMesh,
    pose: &Pose,
    a: &Vec3,
    b: &Vec3,
    r: f64,
    cutoff: f64,
) -> Option<(f64, (Vector, Vector))> {
    let (a, b) = (
        pose.inverse_transform_point(v(a)),
        pose.inverse_transform_point(v(b)),
    );
    let n = (((b - a).length() / (2.0 * r.max(1e-3))).ceil() as usize).clamp(1, 256);
    let segs: Vec<(Vector, Vector)> = (0..n)
        .map(|k| {
            let (s, t) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
            (a + (b - a) * s, a + (b - a) * t)
        })
        .collect();
    let tree = super::tree::Tree::new(
        segs.len(),
        |k| {
            let (p, q) = segs[k as usize];
            [p, q, q]
        },
        r,
    );
    let seg_tri = |i: u32, k: u32| {
        let t = &mesh.pieces[i as usize];
        let (p, q) = segs[k as usize];
        exact::segment_triangle(p, q, [t.a, t.b, t.c])
    };
    let (d, (i, k)) =
        super::tree::closest(&mesh.tree, &tree, &Pose::IDENTITY, cutoff, |i, k, _| {
            let (x, y) = seg_tri(i, k);
            Some((x.distance(y) - r).max(0.0))
        })?;
    let (x, y) = seg_tri(i, k);
    // x on the axis, y on the mesh: the capsule's surface point towards y.
    let gap = x.distance(y);
    let on_capsule = if gap > r { x + (y - x) * (r / gap) } else { y };
    Some((d, (y, on_capsule)))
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
                Some((_, (x, y))) => [p1.transform_point(x), p1.transform_point(y)],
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
        ) => match mesh_capsule(mesh, pose, p, q, *radius_mm, f64::INFINITY) {
            Some((_, (x, y))) => [pose.transform_point(x), pose.transform_point(y)],
            None => [a.some_point(); 2],
        },
        (
            Shape::Capsule {
                a: p,
                b: q,
                radius_mm,
            },
            Shape::Mesh { mesh, pose },
        ) => match mesh_capsule(mesh, pose, p, q, *radius_mm, f64::INFINITY) {
            Some((_, (x, y))) => [pose.transform_point(y), pose.transform_point(x)],
            None => [b.some_point(); 2],
        },
    };
    let surface = (pts[1] - pts[0]).length();
    if surface > 0.0 {
        if holds(a, b) {
            return [nv(b.some_point()); 2];
        }
        if holds(b, a) {
            return [nv(a.some_point()); 2];
        }
    }
    pts.map(nv)
}
