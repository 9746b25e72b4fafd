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
use crate::mesh::query;
pub use crate::mesh::query::Shape;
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

/// A part of the mechanism, by its stable id (docs/model.md §15; the glTF export's node
/// names). Chains and struts 0-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Solid {
    /// The base drum (ground).
    Base,
    /// The common Z axis (ground).
    Axis,
    /// Chain 3's carrier, turning with θ0.
    Carrier,
    /// The pivot (active joint) of chain `i`.
    Pivot(usize),
    /// Active link of chain `i`.
    ActiveLink(usize),
    /// The link-side joint pair of chain `i`.
    JointPair(usize),
    /// The link-side spherical joint of strut `j` of chain `i` (`C_ij`).
    JointC(usize, usize),
    /// The platform-side spherical joint of strut `j` of chain `i` (`A_ij`).
    JointA(usize, usize),
    /// Strut `j` of chain `i`.
    Strut(usize, usize),
    Platform,
    /// The platform's bracket to chain 3.
    Bracket,
    Spindle,
}

/// How many parts the mechanism has (stable ids, [`Solid::ALL`]).
pub const N_PARTS: usize = 3 + 3 * 9 + 3;

/// The rigid bodies the parts belong to (docs/model.md §15).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    Ground,
    Carrier,
    Link(usize),
    Strut(usize, usize),
    Platform,
}

impl Solid {
    /// Every part, in the order parts are checked: the ground, the carrier, each chain's
    /// pivot, link, struts and joints, the platform's parts.
    pub const ALL: [Solid; N_PARTS] = {
        use Solid::*;
        [
            Base,
            Axis,
            Carrier,
            Pivot(0),
            ActiveLink(0),
            Strut(0, 0),
            Strut(0, 1),
            JointPair(0),
            JointC(0, 0),
            JointC(0, 1),
            JointA(0, 0),
            JointA(0, 1),
            Pivot(1),
            ActiveLink(1),
            Strut(1, 0),
            Strut(1, 1),
            JointPair(1),
            JointC(1, 0),
            JointC(1, 1),
            JointA(1, 0),
            JointA(1, 1),
            Pivot(2),
            ActiveLink(2),
            Strut(2, 0),
            Strut(2, 1),
            JointPair(2),
            JointC(2, 0),
            JointC(2, 1),
            JointA(2, 0),
            JointA(2, 1),
            Platform,
            Bracket,
            Spindle,
        ]
    };

    /// Its stable id (`chain1.active_link`, `chain3.strut_2`, `platform.bracket`, `z_axis`).
    pub fn id(&self) -> String {
        let c = |i: &usize| format!("chain{}", i + 1);
        match self {
            Solid::Base => "base".into(),
            Solid::Axis => "z_axis".into(),
            Solid::Carrier => "chain3.carrier".into(),
            Solid::Pivot(i) => format!("{}.pivot", c(i)),
            Solid::ActiveLink(i) => format!("{}.active_link", c(i)),
            Solid::JointPair(i) => format!("{}.joint_pair", c(i)),
            Solid::JointC(i, j) => format!("{}.joint_C{}", c(i), j + 1),
            Solid::JointA(i, j) => format!("{}.joint_A{}", c(i), j + 1),
            Solid::Strut(i, j) => format!("{}.strut_{}", c(i), j + 1),
            Solid::Platform => "platform".into(),
            Solid::Bracket => "platform.bracket".into(),
            Solid::Spindle => "spindle".into(),
        }
    }

    /// The part of a stable id.
    pub fn from_id(id: &str) -> Option<Solid> {
        Solid::ALL.into_iter().find(|s| s.id() == id)
    }

    /// Its name for people (`active link 1`, `strut 2.1`, `Z axis`, `spherical joint C12`).
    pub fn name(&self) -> String {
        match self {
            Solid::Base => "base".into(),
            Solid::Axis => "Z axis".into(),
            Solid::Carrier => "carrier".into(),
            Solid::Pivot(i) => format!("pivot {}", i + 1),
            Solid::ActiveLink(i) => format!("active link {}", i + 1),
            Solid::JointPair(i) => format!("joint pair {}", i + 1),
            Solid::JointC(i, j) => format!("spherical joint C{}{}", i + 1, j + 1),
            Solid::JointA(i, j) => format!("spherical joint A{}{}", i + 1, j + 1),
            Solid::Strut(i, j) => format!("strut {}.{}", i + 1, j + 1),
            Solid::Platform => "platform".into(),
            Solid::Bracket => "platform bracket".into(),
            Solid::Spindle => "spindle".into(),
        }
    }

    /// The rigid body it belongs to.
    pub fn body(&self) -> Body {
        match self {
            Solid::Base | Solid::Axis => Body::Ground,
            Solid::Carrier => Body::Carrier,
            Solid::Pivot(i) | Solid::ActiveLink(i) | Solid::JointPair(i) | Solid::JointC(i, _) => {
                Body::Link(*i)
            }
            Solid::Strut(i, j) => Body::Strut(*i, *j),
            Solid::JointA(..) | Solid::Platform | Solid::Bracket | Solid::Spindle => Body::Platform,
        }
    }

    /// Whether it has a primitive solid (a capsule) when it has no mesh: the Z axis, the
    /// active links and the struts (docs/model.md §13).
    pub fn has_primitive(&self) -> bool {
        matches!(self, Solid::Axis | Solid::ActiveLink(_) | Solid::Strut(..))
    }
}

/// Two bodies joined by design (docs/model.md §15), never checked against each other.
fn joined(a: Body, b: Body) -> bool {
    use Body::*;
    a == b
        || match (a, b) {
            (Ground, Link(_)) | (Link(_), Ground) => true,
            (Link(0), Link(1)) | (Link(1), Link(0)) => true,
            (Ground, Carrier) | (Carrier, Ground) => true,
            (Carrier, Link(2)) | (Link(2), Carrier) => true,
            (Link(i), Strut(j, _)) | (Strut(j, _), Link(i)) => i == j,
            (Strut(i, _), Strut(j, _)) => i == j,
            (Strut(..), Platform) | (Platform, Strut(..)) => true,
            _ => false,
        }
}

/// Whether two parts are checked against each other (the pairing rule of docs/model.md
/// §15: every pair of bodies but those joined by design).
pub fn paired(a: Solid, b: Solid) -> bool {
    !joined(a.body(), b.body())
}

/// One part's solid at a configuration.
#[derive(Debug, Clone)]
pub struct PartSolid {
    pub solid: Solid,
    pub shape: Shape,
}

impl PartSolid {
    /// A mesh, not a primitive.
    pub fn is_mesh(&self) -> bool {
        matches!(self.shape, Shape::Mesh { .. })
    }
}

/// The checked parts of the mechanism at one configuration.
#[derive(Debug, Clone)]
pub struct Parts {
    pub radii: Radii,
    /// Every part that is a solid, in [`Solid::ALL`]'s order: those with a mesh, and the Z
    /// axis, links and struts without one as capsules.
    pub solids: Vec<PartSolid>,
}

/// Which parts of a design are checked as meshes and which as primitives (ids).
pub fn solids_of(design: &Design) -> (Vec<String>, Vec<String>) {
    let loaded = design.meshes.loaded.as_deref();
    let mesh = |s: &Solid| loaded.is_some_and(|l| l.parts.contains_key(s));
    let meshes = Solid::ALL
        .iter()
        .filter(|s| mesh(s))
        .map(Solid::id)
        .collect();
    let primitives = (Solid::ALL.iter())
        .filter(|s| !mesh(s) && s.has_primitive())
        .map(Solid::id)
        .collect();
    (meshes, primitives)
}

impl Parts {
    /// The solids at `config` (docs/model.md §1 joint points; a strut's ends are the joint
    /// centres `C_i ± ½ e n̂_i`, `A_i ± ½ e n̂_i`; a mesh at its part's frame, §15).
    pub fn new(design: &Design, config: &Configuration) -> Self {
        let radii = Radii::of(design);
        let g = config.world();
        let column = radii.column_radius_mm;
        let top = design.task.z_max.max(design.h()) + 0.4 * column;
        let half_e = 0.5 * design.e();
        let loaded = design.meshes.loaded.as_deref();
        let mut solids = Vec::new();
        for solid in Solid::ALL {
            let shape = match (loaded.and_then(|l| l.parts.get(&solid)), solid) {
                (Some(mesh), _) => Shape::Mesh {
                    mesh: mesh.clone(),
                    pose: crate::mesh::frames::frame(design, config, solid).pose(),
                },
                (None, Solid::Axis) => Shape::Capsule {
                    a: Vec3::new(0.0, 0.0, -0.1 * column),
                    b: Vec3::new(0.0, 0.0, top),
                    radius_mm: radii.axis_radius_mm(),
                },
                (None, Solid::ActiveLink(i)) => Shape::Capsule {
                    a: g.b[i],
                    b: g.c[i],
                    radius_mm: radii.link_radius_mm,
                },
                (None, Solid::Strut(i, j)) => {
                    let half = [1.0, -1.0][j] * half_e * g.n[i];
                    Shape::Capsule {
                        a: g.c[i] + half,
                        b: g.a[i] + half,
                        radius_mm: radii.strut_radius_mm,
                    }
                }
                _ => continue,
            };
            solids.push(PartSolid { solid, shape });
        }
        Self { radii, solids }
    }

    /// The paired couples (indices into `solids`), in order.
    fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let n = self.solids.len();
        (0..n)
            .flat_map(move |i| (i + 1..n).map(move |j| (i, j)))
            .filter(|&(i, j)| paired(self.solids[i].solid, self.solids[j].solid))
    }

    fn collision(&self, i: usize, j: usize, distance_mm: f64) -> Collision {
        Collision {
            a: self.solids[i].solid,
            b: self.solids[j].solid,
            distance_mm,
        }
    }

    /// Every paired couple with its surface distance (mm, ≥ 0).
    pub fn distances(&self) -> Vec<Collision> {
        (self.pairs())
            .filter_map(|(i, j)| {
                let d =
                    query::distance(&self.solids[i].shape, &self.solids[j].shape, f64::INFINITY)?;
                Some(self.collision(i, j, d))
            })
            .collect()
    }

    /// The paired couples whose surfaces are at most `clearance_mm` apart (0: touching or
    /// overlapping), in order.
    pub fn collisions(&self, clearance_mm: f64) -> Vec<Collision> {
        (self.pairs())
            .filter_map(|(i, j)| {
                let d =
                    query::distance(&self.solids[i].shape, &self.solids[j].shape, clearance_mm)?;
                Some(self.collision(i, j, d))
            })
            .collect()
    }

    /// Every checked couple with its distance and its two closest points (world, mm),
    /// closest first (ties in the order of [`Solid::ALL`]): `fullcircle clearance`.
    pub fn clearances(&self) -> Vec<(Collision, [Vec3; 2])> {
        let mut out: Vec<(usize, Collision, [Vec3; 2])> = (self.pairs().enumerate())
            .filter_map(|(k, (i, j))| {
                let (a, b) = (&self.solids[i].shape, &self.solids[j].shape);
                let d = query::distance(a, b, f64::INFINITY)?;
                Some((k, self.collision(i, j, d), query::closest_points(a, b)))
            })
            .collect();
        out.sort_by(|x, y| {
            x.1.distance_mm
                .total_cmp(&y.1.distance_mm)
                .then(x.0.cmp(&y.0))
        });
        out.into_iter().map(|(_, c, p)| (c, p)).collect()
    }

    /// The clearance of two parts with its two closest points, or why it is not measured:
    /// the two are one body or joined by design, or one has no solid (neither a mesh nor a
    /// checked primitive).
    pub fn between(&self, a: Solid, b: Solid) -> Result<(Collision, [Vec3; 2]), String> {
        if a == b {
            return Err(format!("'{}' twice: name two parts", a.id()));
        }
        if !paired(a, b) {
            return Err(format!(
                "'{}' and '{}' are joined by design ({}): their clearance is not checked",
                a.id(),
                b.id(),
                if a.body() == b.body() {
                    "parts of one body"
                } else {
                    "a joint between their bodies"
                }
            ));
        }
        let find = |s: Solid| {
            self.solids.iter().position(|p| p.solid == s).ok_or_else(|| {
                format!(
                    "'{}' has no solid to measure (no mesh, and its primitive is not checked): give it a mesh in [meshes]",
                    s.id()
                )
            })
        };
        let (i, j) = (find(a)?, find(b)?);
        let (sa, sb) = (&self.solids[i].shape, &self.solids[j].shape);
        let d = query::distance(sa, sb, f64::INFINITY).unwrap_or(f64::INFINITY);
        Ok((self.collision(i, j, d), query::closest_points(sa, sb)))
    }

    /// Whether a part is measured as its mesh.
    pub fn is_mesh(&self, s: Solid) -> bool {
        self.solids.iter().any(|p| p.solid == s && p.is_mesh())
    }

    /// The couples within `clearance_mm` and the closest couple (the first in order of
    /// those equally close) with its two closest points, each pair's distance computed only
    /// where its boxes' gap could beat what is known.
    pub fn survey(&self, clearance_mm: f64) -> (Vec<Collision>, Option<(Collision, [Vec3; 2])>) {
        self.survey_of(clearance_mm, &|_, _| true)
    }

    /// [`Parts::survey`] over the couples `which` takes.
    pub fn survey_of(
        &self,
        clearance_mm: f64,
        which: &dyn Fn(Solid, Solid) -> bool,
    ) -> (Vec<Collision>, Option<(Collision, [Vec3; 2])>) {
        self.survey_below(clearance_mm, which, f64::INFINITY)
    }

    /// [`Parts::survey_of`] where only a couple at most `bound` apart may be the closest
    /// (a closer one is known elsewhere): a couple farther than both `bound` and the
    /// clearance is not measured, and the closest is `None` when none is that close.
    pub fn survey_below(
        &self,
        clearance_mm: f64,
        which: &dyn Fn(Solid, Solid) -> bool,
        bound: f64,
    ) -> (Vec<Collision>, Option<(Collision, [Vec3; 2])>) {
        let boxes: Vec<_> = self.solids.iter().map(|s| s.shape.aabb()).collect();
        let mut order: Vec<(f64, usize, (usize, usize))> = (self.pairs().enumerate())
            .filter(|(_, (i, j))| which(self.solids[*i].solid, self.solids[*j].solid))
            .map(|(k, (i, j))| (query::aabb_gap(&boxes[i], &boxes[j]), k, (i, j)))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut hits: Vec<(usize, Collision)> = Vec::new();
        let mut best: Option<(f64, usize, (usize, usize))> = None;
        for &(gap, k, (i, j)) in &order {
            let known = best.map_or(bound, |b| b.0.min(bound));
            let cutoff = clearance_mm.max(known);
            if gap > cutoff {
                break;
            }
            let Some(d) = query::distance(&self.solids[i].shape, &self.solids[j].shape, cutoff)
            else {
                continue;
            };
            if d <= clearance_mm {
                hits.push((k, self.collision(i, j, d)));
            }
            if d <= bound && best.is_none_or(|b| (d, k) < (b.0, b.1)) {
                best = Some((d, k, (i, j)));
            }
        }
        hits.sort_by_key(|h| h.0);
        let closest = best.map(|(d, _, (i, j))| {
            let pts = query::closest_points(&self.solids[i].shape, &self.solids[j].shape);
            (self.collision(i, j, d), pts)
        });
        (hits.into_iter().map(|h| h.1).collect(), closest)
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
    let (mut within, closest) = Parts::new(design, &config).survey(clearance_mm);
    let mut closest = closest.map(|c| (c, 0.0));
    // The mechanism turns with θ0 but the ground does not: a ground mesh (the base, the
    // Z axis) is checked against the rest at every 10° of θ0 too.
    let ground_mesh = (design.meshes.loaded.as_deref())
        .is_some_and(|l| l.parts.keys().any(|s| s.body() == Body::Ground));
    if ground_mesh {
        let ground = |a: Solid, b: Solid| a.body() == Body::Ground || b.body() == Body::Ground;
        for step in 1..GROUND_AZIMUTHS {
            let theta0 = std::f64::consts::TAU * step as f64 / GROUND_AZIMUTHS as f64;
            let pose = crate::kinematics::Pose { theta0, rho, z };
            let Ok(config) = crate::kinematics::inverse(design, pose) else {
                continue;
            };
            // Only a ground couple closer than the closest known can change it.
            let bound = closest
                .as_ref()
                .map_or(f64::INFINITY, |(c, _)| c.0.distance_mm);
            let (w, c) = Parts::new(design, &config).survey_below(clearance_mm, &ground, bound);
            for hit in w {
                if !within.iter().any(|x| (x.a, x.b) == (hit.a, hit.b)) {
                    within.push(hit);
                }
            }
            if let Some(c) = c
                && closest
                    .as_ref()
                    .is_none_or(|(b, _)| c.0.distance_mm < b.0.distance_mm)
            {
                closest = Some((c, theta0));
            }
        }
    }
    let pairs: Vec<(String, String)> = within.iter().map(Collision::names).collect();
    let hit = (!pairs.is_empty()).then_some(SweepHit { rho, z, pairs });
    let closest = closest.map(|((c, [p, q]), theta0)| Closest {
        rho,
        z,
        theta0_deg: theta0.to_degrees(),
        names: c.names(),
        distance_mm: c.distance_mm,
        points_mm: [[p.x, p.y, p.z], [q.x, q.y, q.z]],
    });
    Some((hit, closest))
}

/// The azimuths a ground mesh is checked at, over the full turn (every 10°).
pub const GROUND_AZIMUTHS: usize = 36;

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

/// Checks every reachable node of a grid over the task section at `clearance_mm`: the
/// mechanism turns with θ0 as a whole, so one azimuth (θ0 = 0) stands for the ring, but for
/// a ground mesh, checked against the rest at every 10° ([`GROUND_AZIMUTHS`]). Memory: the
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
    /// The azimuth it is at: 0, but for a ground mesh (checked at every 10°).
    pub theta0_deg: f64,
    /// The two closest points (world at that θ0, mm): on each part's surface; one point
    /// twice where they touch, overlap or one holds the other.
    pub points_mm: [[f64; 3]; 2],
}

/// The smallest distance between any paired couple over every reachable node of a grid
/// (ties to the lower ρ, then z); `None` when no node is reachable.
pub fn closest(design: &Design, size: GridSize) -> Option<Closest> {
    survey(design, size, 0.0).closest
}
