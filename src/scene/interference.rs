//! Interference checks with parry3d: links and struts as capsules; pairs of different
//! chains, and struts against the Z axis column, that come within a clearance collide.
//! Parts joined by design are not paired: links 1 and 2 share the pivot on Z, link 3 is
//! pinned on Z (B3 = h ẑ), and every strut meets its own chain's link and the platform.

use super::{Part, Role, Scene, Shape};
use crate::analysis::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use parry3d::math::Pose as PPose;
use parry3d::query::details::distance_segment_segment;
use parry3d::shape::Capsule;
use rayon::prelude::*;

/// A colliding pair of parts (indices into `Scene::parts`) and their distance (mm, 0 when
/// they overlap).
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    pub a: usize,
    pub b: usize,
    pub names: (String, String),
    pub distance_mm: f32,
}

fn chain_of(role: Role) -> Option<usize> {
    match role {
        Role::ActiveLink(i) | Role::Strut(i, _) => Some(i),
        _ => None,
    }
}

fn capsule(part: &Part) -> Option<Capsule> {
    match part.shape {
        Shape::Cylinder { a, b, radius } => Some(Capsule::new(a, b, radius)),
        _ => None,
    }
}

/// Whether two parts are checked against each other.
fn paired(a: Role, b: Role) -> bool {
    match (a, b) {
        (Role::ActiveLink(0), Role::ActiveLink(1)) | (Role::ActiveLink(1), Role::ActiveLink(0)) => {
            false
        }
        // Link 3 is pinned on the axis (B3 = h ẑ); links 1 and 2 turn about it.
        (Role::Axis, other) | (other, Role::Axis) => matches!(other, Role::Strut(..)),
        _ => match (chain_of(a), chain_of(b)) {
            (Some(i), Some(j)) => i != j,
            _ => false,
        },
    }
}

/// Colliding pairs in a scene: paired capsules whose surfaces are at most `clearance_mm`
/// apart (0: touching or overlapping).
pub fn collisions(scene: &Scene, clearance_mm: f32) -> Vec<Collision> {
    let caps: Vec<(usize, Role, Capsule)> = scene
        .parts
        .iter()
        .enumerate()
        .filter(|(_, p)| matches!(p.role, Role::ActiveLink(_) | Role::Strut(..) | Role::Axis))
        .filter_map(|(i, p)| capsule(p).map(|c| (i, p.role, c)))
        .collect();
    let id = PPose::IDENTITY;
    let mut out = Vec::new();
    for (n, (i, ri, ci)) in caps.iter().enumerate() {
        for (j, rj, cj) in &caps[n + 1..] {
            if !paired(*ri, *rj) {
                continue;
            }
            // Exact: the axes' closest distance less both radii (parry's general
            // `distance` runs GJK here and is ~0.1 % off on near-parallel axes).
            let axes = distance_segment_segment(&id, &ci.segment, &cj.segment);
            let d = (axes - ci.radius - cj.radius).max(0.0);
            // Overlapping capsules are at 0, so a clearance of 0 means "touching or
            // overlapping".
            if d <= clearance_mm {
                out.push(Collision {
                    a: *i,
                    b: *j,
                    names: (scene.parts[*i].name.clone(), scene.parts[*j].name.clone()),
                    distance_mm: d.max(0.0),
                });
            }
        }
    }
    out
}

/// One colliding node of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepHit {
    pub rho: f64,
    pub z: f64,
    pub pairs: Vec<(String, String)>,
}

/// Checks every reachable node of a grid over the task section (the local frame is the
/// same at every θ0, so one azimuth stands for the ring).
pub fn sweep(design: &Design, size: GridSize, clearance_mm: f32) -> Vec<SweepHit> {
    let grid = TaskGrid::new(design, size);
    let mut hits: Vec<SweepHit> = (0..size.nodes())
        .into_par_iter()
        .filter_map(|k| {
            let (rho, z) = grid.point(k);
            let config = TaskGrid::configuration(design, rho, z).ok()?;
            let scene = Scene::new(design, &config, None);
            let c = collisions(&scene, clearance_mm);
            (!c.is_empty()).then(|| SweepHit {
                rho,
                z,
                pairs: c.into_iter().map(|c| c.names).collect(),
            })
        })
        .collect();
    hits.sort_by(|a, b| a.rho.total_cmp(&b.rho).then(a.z.total_cmp(&b.z)));
    hits
}

/// The closest pair over a sweep of the task section: where, which parts, how far (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct Closest {
    pub rho: f64,
    pub z: f64,
    pub names: (String, String),
    pub distance_mm: f32,
}

/// The smallest distance between any checked pair of parts over every reachable node of a
/// grid (the same pairs and distances as [`collisions`]); `None` when no node is reachable.
pub fn closest(design: &Design, size: GridSize) -> Option<Closest> {
    let grid = TaskGrid::new(design, size);
    (0..size.nodes())
        .into_par_iter()
        .filter_map(|k| {
            let (rho, z) = grid.point(k);
            let config = TaskGrid::configuration(design, rho, z).ok()?;
            let scene = Scene::new(design, &config, None);
            collisions(&scene, f32::INFINITY)
                .into_iter()
                .min_by(|a, b| a.distance_mm.total_cmp(&b.distance_mm))
                .map(|c| Closest {
                    rho,
                    z,
                    names: c.names,
                    distance_mm: c.distance_mm,
                })
        })
        .min_by(|a, b| {
            a.distance_mm
                .total_cmp(&b.distance_mm)
                .then(a.rho.total_cmp(&b.rho))
                .then(a.z.total_cmp(&b.z))
        })
}
