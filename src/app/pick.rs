//! Picking in the 3D view: which part a ray from the eye meets first, on its mesh where it
//! has one or its primitive as drawn; with a section cut, a surface on the removed side is
//! not met, and a part cut open is met where the ray enters its kept side (its cap).

use crate::scene::{Scene, Shape};
use glam::Vec3;
use parry3d::math::Pose as PPose;
use parry3d::query::{Ray, RayCast};
use parry3d::shape::{Ball, Cuboid, Cylinder};

/// The part whose surface a ray meets first: its mesh where it has one (unless
/// `primitives`), else its primitive as drawn; with a section cut `(n, d)`, a surface on
/// the removed side (`n·p > d`) is not met.
pub fn pick(
    scene: &Scene,
    origin: Vec3,
    dir: Vec3,
    primitives: bool,
    cut: Option<[f32; 4]>,
) -> Option<usize> {
    pick_at(scene, origin, dir, primitives, cut).map(|(i, _)| i)
}

/// [`pick`] with where along the ray the part is met (`origin + t dir`).
pub fn pick_at(
    scene: &Scene,
    origin: Vec3,
    dir: Vec3,
    primitives: bool,
    cut: Option<[f32; 4]>,
) -> Option<(usize, f32)> {
    let mut best: Option<(usize, f32)> = None;
    let plane = cut.map(|c| (Vec3::new(c[0], c[1], c[2]), c[3]));
    for (i, part) in scene.parts.iter().enumerate() {
        let mesh = part.mesh.as_ref().filter(|_| !primitives);
        // The first surface met from a point along the ray (`inside`: 0 when the point is
        // inside the solid).
        let meet = |from: f32, inside: bool| {
            let o = origin + dir * from;
            let t = match mesh {
                Some(m) => pick_mesh(m, o, dir, inside),
                None => pick_shape(&Ray::new(o, dir), part.shape, inside),
            };
            t.map(|t| from + t)
        };
        let mut t = meet(0.0, true);
        // A surface beyond the cut is not there: the part is met where the ray enters the
        // kept side, if it is inside the part there (its cap), else further on.
        if let (Some((n, d)), Some(hit)) = (plane, t)
            && n.dot(origin + dir * hit) > d
        {
            let nd = n.dot(dir);
            let into = (d - n.dot(origin)) / nd;
            t = (nd < 0.0 && into >= 0.0)
                .then(|| meet(into, true))
                .flatten();
        }
        if let Some(t) = t
            && best.is_none_or(|(_, b)| t < b)
        {
            best = Some((i, t));
        }
    }
    best
}

/// Where the ray first meets a placed mesh (the core's exact ray cast, in f64).
/// With `inside`, 0 when the origin is inside a closed mesh.
fn pick_mesh(m: &crate::scene::PlacedMesh, origin: Vec3, dir: Vec3, inside: bool) -> Option<f32> {
    // Into the part's frame (the model is a rotation and a translation).
    let inv = m.model.as_dmat4().inverse();
    let o = inv.transform_point3(origin.as_dvec3());
    let d = inv.transform_vector3(dir.as_dvec3());
    if inside && m.mesh.closed && crate::mesh::query::contains_in_frame(&m.mesh, o) {
        return Some(0.0);
    }
    crate::mesh::query::ray_in_frame(&m.mesh, o, d).map(|s| s as f32)
}

/// Where the ray first meets a primitive as drawn (with `inside`, 0 when its origin is
/// inside the solid).
fn pick_shape(ray: &Ray, shape: Shape, inside: bool) -> Option<f32> {
    {
        let ray = *ray;
        match shape {
            // A flat-ended cylinder, as drawn (a capsule's caps would reach a whole
            // radius past the ends: over the links for the wide base disc).
            Shape::Cylinder { a, b, radius } => {
                let axis = b - a;
                let len = axis.length();
                if len > 1e-6 {
                    let rot = glam::Quat::from_rotation_arc(Vec3::Y, axis / len);
                    Cylinder::new(0.5 * len, radius).cast_ray(
                        &PPose::from_parts(0.5 * (a + b), rot),
                        &ray,
                        f32::MAX,
                        inside,
                    )
                } else {
                    Ball::new(radius).cast_ray(&PPose::from_translation(a), &ray, f32::MAX, inside)
                }
            }
            Shape::Sphere { center, radius } => {
                Ball::new(radius).cast_ray(&PPose::from_translation(center), &ray, f32::MAX, inside)
            }
            Shape::Cuboid {
                center,
                half,
                rotation,
            } => Cuboid::new(half).cast_ray(
                &PPose::from_parts(center, rotation),
                &ray,
                f32::MAX,
                inside,
            ),
        }
    }
}
