//! The parts as solids (docs/model.md §13): one physical model of the mechanism's parts
//! that interference and clearance are decided on, and that the drawn scene uses for its
//! sizes, so what is seen touching is what is checked.
//!
//! Every active link and every strut is a capsule of its radius about its axis (`B_i → C_i`
//! for a link, `C_ij → A_ij` for strut `j` of chain `i`); the common Z axis is a capsule
//! about Z. The radii come from the design's `[clearance]` table, each one left out from its
//! formula of the design ([`Radii::of`]), in f64.
//!
//! **The pairing rule.** Parts joined by design are not checked against each other: links 1
//! and 2 share the pivot on Z, link 3 is pinned on Z (`B3 = h ẑ`), and every strut meets its
//! own chain's link and the platform. So a link or a strut is checked against the links and
//! struts of the other chains, and every strut against the Z axis.
//!
//! **The distance** of two capsules is the closest distance of their axis segments less
//! both radii (parry's segment–segment query, exact in f64), clamped at 0 when they overlap.

use crate::analysis::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use crate::kinematics::{Configuration, Vec3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::details::distance_segment_segment;
use parry3d_f64::shape::Segment;
use rayon::prelude::*;
use serde::Serialize;

/// The radii in force for a design (mm): the `[clearance]` table's, else the formulas of
/// the design with `e` = `platform.joint_spacing` — link `clamp(0.12 e, 2, 14)`, strut
/// `clamp(0.05 e, 1, 6)`, platform (its joints and width) `clamp(0.11 e, 2, 11)`, column
/// (the base drum under the axis) `clamp(0.12 ρ_max, 20, 80)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Radii {
    pub link_radius_mm: f64,
    pub strut_radius_mm: f64,
    pub platform_radius_mm: f64,
    pub column_radius_mm: f64,
}

impl Radii {
    /// The radii of `design` (docs/model.md §13).
    pub fn of(design: &Design) -> Self {
        let e = design.e();
        let t = &design.clearance;
        Self {
            link_radius_mm: t.link_radius_mm.unwrap_or((0.12 * e).clamp(2.0, 14.0)),
            strut_radius_mm: t.strut_radius_mm.unwrap_or((0.05 * e).clamp(1.0, 6.0)),
            platform_radius_mm: t.platform_radius_mm.unwrap_or((0.11 * e).clamp(2.0, 11.0)),
            column_radius_mm: t
                .column_radius_mm
                .unwrap_or((0.12 * design.task.rho_max).clamp(20.0, 80.0)),
        }
    }

    /// The radius of the Z axis shaft: a quarter of the link's, at least 1 mm.
    pub fn axis_radius_mm(&self) -> f64 {
        0.25 * self.link_radius_mm.max(4.0)
    }
}

/// Which part a solid is (chains 0-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Solid {
    /// The common Z axis.
    Axis,
    /// Active link of chain `i`.
    ActiveLink(usize),
    /// Strut `j` of chain `i`.
    Strut(usize, usize),
}

impl Solid {
    /// Its name for people (`active link 1`, `strut 2.1`, `Z axis`).
    pub fn name(&self) -> String {
        match self {
            Solid::Axis => "Z axis".into(),
            Solid::ActiveLink(i) => format!("active link {}", i + 1),
            Solid::Strut(i, j) => format!("strut {}.{}", i + 1, j + 1),
        }
    }

    fn chain(&self) -> Option<usize> {
        match self {
            Solid::ActiveLink(i) | Solid::Strut(i, _) => Some(*i),
            Solid::Axis => None,
        }
    }
}

/// Whether two solids are checked against each other (the module's pairing rule).
pub fn paired(a: Solid, b: Solid) -> bool {
    match (a, b) {
        (Solid::ActiveLink(0), Solid::ActiveLink(1))
        | (Solid::ActiveLink(1), Solid::ActiveLink(0)) => false,
        (Solid::Axis, other) | (other, Solid::Axis) => matches!(other, Solid::Strut(..)),
        _ => match (a.chain(), b.chain()) {
            (Some(i), Some(j)) => i != j,
            _ => false,
        },
    }
}

/// A capsule: the segment `a → b` (world, mm) swept by a ball of `radius_mm`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    pub solid: Solid,
    pub a: Vec3,
    pub b: Vec3,
    pub radius_mm: f64,
}

/// The checked parts of the mechanism at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Parts {
    pub radii: Radii,
    /// The Z axis, then per chain its link and its two struts.
    pub capsules: Vec<Capsule>,
}

impl Parts {
    /// The solids at `config` (docs/model.md §1 joint points; a strut's ends are the joint
    /// centres `C_i ± ½ e n̂_i`, `A_i ± ½ e n̂_i`).
    pub fn new(design: &Design, config: &Configuration) -> Self {
        let radii = Radii::of(design);
        let g = config.world();
        let column = radii.column_radius_mm;
        let top = design.task.z_max.max(design.h()) + 0.4 * column;
        let mut capsules = vec![Capsule {
            solid: Solid::Axis,
            a: Vec3::new(0.0, 0.0, -0.1 * column),
            b: Vec3::new(0.0, 0.0, top),
            radius_mm: radii.axis_radius_mm(),
        }];
        let half_e = 0.5 * design.e();
        for i in 0..3 {
            capsules.push(Capsule {
                solid: Solid::ActiveLink(i),
                a: g.b[i],
                b: g.c[i],
                radius_mm: radii.link_radius_mm,
            });
            let half = half_e * g.n[i];
            for (j, sign) in [1.0, -1.0].into_iter().enumerate() {
                capsules.push(Capsule {
                    solid: Solid::Strut(i, j),
                    a: g.c[i] + sign * half,
                    b: g.a[i] + sign * half,
                    radius_mm: radii.strut_radius_mm,
                });
            }
        }
        Self { radii, capsules }
    }

    /// Every paired couple with its surface distance (mm, ≥ 0).
    pub fn distances(&self) -> Vec<Collision> {
        let v = |p: &Vec3| Vector::new(p.x, p.y, p.z);
        let mut out = Vec::new();
        for (n, ci) in self.capsules.iter().enumerate() {
            for cj in &self.capsules[n + 1..] {
                if !paired(ci.solid, cj.solid) {
                    continue;
                }
                let axes = distance_segment_segment(
                    &Pose::IDENTITY,
                    &Segment::new(v(&ci.a), v(&ci.b)),
                    &Segment::new(v(&cj.a), v(&cj.b)),
                );
                out.push(Collision {
                    a: ci.solid,
                    b: cj.solid,
                    distance_mm: (axes - ci.radius_mm - cj.radius_mm).max(0.0),
                });
            }
        }
        out
    }

    /// The paired couples whose surfaces are at most `clearance_mm` apart (0: touching or
    /// overlapping).
    pub fn collisions(&self, clearance_mm: f64) -> Vec<Collision> {
        let mut d = self.distances();
        d.retain(|c| c.distance_mm <= clearance_mm);
        d
    }
}

/// Two paired solids and their surface distance (mm, 0 when they overlap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collision {
    pub a: Solid,
    pub b: Solid,
    pub distance_mm: f64,
}

impl Collision {
    /// The two parts' names.
    pub fn names(&self) -> (String, String) {
        (self.a.name(), self.b.name())
    }
}

/// The colliding couples at the configuration of one task node.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepHit {
    pub rho: f64,
    pub z: f64,
    pub pairs: Vec<(String, String)>,
}

/// Interference over a grid of the task section, every reachable node checked once: the
/// colliding nodes at a clearance and the closest approach.
#[derive(Debug, Clone, PartialEq)]
pub struct Survey {
    /// Nodes where some couple is within the clearance, by ρ then z.
    pub hits: Vec<SweepHit>,
    /// The closest couple over the reachable nodes (`None`: none is reachable).
    pub closest: Option<Closest>,
}

/// What one reachable node of a sweep gives: its hit (couples within the clearance) and
/// its closest couple.
fn node_check(
    design: &Design,
    grid: &TaskGrid,
    k: usize,
    clearance_mm: f64,
) -> Option<(Option<SweepHit>, Option<Closest>)> {
    let (rho, z) = grid.point(k);
    let config = TaskGrid::configuration(design, rho, z).ok()?;
    let d = Parts::new(design, &config).distances();
    let pairs: Vec<(String, String)> = (d.iter())
        .filter(|c| c.distance_mm <= clearance_mm)
        .map(Collision::names)
        .collect();
    let hit = (!pairs.is_empty()).then_some(SweepHit { rho, z, pairs });
    let closest = (d.iter())
        .min_by(|a, b| a.distance_mm.total_cmp(&b.distance_mm))
        .map(|c| Closest {
            rho,
            z,
            names: c.names(),
            distance_mm: c.distance_mm,
        });
    Some((hit, closest))
}

/// The closer of two closest couples (ties to the lower ρ, then z).
fn closer(a: Option<Closest>, b: Option<Closest>) -> Option<Closest> {
    match (a, b) {
        (Some(a), Some(b)) => {
            let order = a
                .distance_mm
                .total_cmp(&b.distance_mm)
                .then(a.rho.total_cmp(&b.rho))
                .then(a.z.total_cmp(&b.z));
            Some(if order.is_le() { a } else { b })
        }
        (a, b) => a.or(b),
    }
}

/// Checks every reachable node of a grid over the task section (the local frame is the
/// same at every θ0, so one azimuth stands for the ring) at `clearance_mm`. Memory: the
/// colliding nodes only (each node's distances are folded as they come).
pub fn survey(design: &Design, size: GridSize, clearance_mm: f64) -> Survey {
    let grid = TaskGrid::new(design, size);
    let (mut hits, closest) = (0..size.nodes())
        .into_par_iter()
        .filter_map(|k| node_check(design, &grid, k, clearance_mm))
        .fold(
            || (Vec::new(), None),
            |(mut hits, best): (Vec<SweepHit>, Option<Closest>), (hit, c)| {
                hits.extend(hit);
                (hits, closer(best, c))
            },
        )
        .reduce(
            || (Vec::new(), None),
            |(mut a, ca), (b, cb)| {
                a.extend(b);
                (a, closer(ca, cb))
            },
        );
    hits.sort_by(|a, b| a.rho.total_cmp(&b.rho).then(a.z.total_cmp(&b.z)));
    Survey { hits, closest }
}

/// A sweep's figures without its list (bounded memory on any grid): how many nodes
/// interfere, the first of them (by ρ then z) and the closest couple.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveySummary {
    pub colliding: usize,
    pub first: Option<SweepHit>,
    pub closest: Option<Closest>,
}

/// [`survey`]'s figures, folded as the nodes come: memory independent of the grid.
pub fn survey_summary(design: &Design, size: GridSize, clearance_mm: f64) -> SurveySummary {
    let grid = TaskGrid::new(design, size);
    let first_of = |a: Option<SweepHit>, b: Option<SweepHit>| match (a, b) {
        (Some(a), Some(b)) => Some(
            if a.rho.total_cmp(&b.rho).then(a.z.total_cmp(&b.z)).is_le() {
                a
            } else {
                b
            },
        ),
        (a, b) => a.or(b),
    };
    let empty = || SurveySummary {
        colliding: 0,
        first: None,
        closest: None,
    };
    (0..size.nodes())
        .into_par_iter()
        .filter_map(|k| node_check(design, &grid, k, clearance_mm))
        .fold(empty, |s, (hit, c)| SurveySummary {
            colliding: s.colliding + usize::from(hit.is_some()),
            first: first_of(s.first, hit),
            closest: closer(s.closest, c),
        })
        .reduce(empty, |a, b| SurveySummary {
            colliding: a.colliding + b.colliding,
            first: first_of(a.first, b.first),
            closest: closer(a.closest, b.closest),
        })
}

/// The colliding nodes of [`survey`].
pub fn sweep(design: &Design, size: GridSize, clearance_mm: f64) -> Vec<SweepHit> {
    survey(design, size, clearance_mm).hits
}

/// The closest couple over a sweep of the task section: where, which parts, how far.
#[derive(Debug, Clone, PartialEq)]
pub struct Closest {
    pub rho: f64,
    pub z: f64,
    pub names: (String, String),
    pub distance_mm: f64,
}

/// The smallest distance between any paired couple over every reachable node of a grid
/// (ties to the lower ρ, then z); `None` when no node is reachable.
pub fn closest(design: &Design, size: GridSize) -> Option<Closest> {
    survey(design, size, 0.0).closest
}
