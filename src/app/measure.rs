//! The viewport's measuring mode (docs/cli.md "Review mark-up"): click two points on parts
//! for their distance and a dimension line; Shift-click two parts for their clearance, with
//! the two closest points, the figure `fullcircle clearance` prints; Esc leaves. Pure state
//! (a scene, rays and the core's clearance): the viewport feeds it clicks and draws what
//! it holds, and tests drive it without a window.

use crate::clearance::{Parts, Solid};
use crate::design::Design;
use crate::kinematics::Configuration;
use crate::scene::Scene;
use glam::Vec3;

/// What has been measured.
#[derive(Debug, Clone, PartialEq)]
pub enum Measurement {
    /// Two points picked on parts (world, mm) and their distance.
    Points { a: Vec3, b: Vec3, distance_mm: f64 },
    /// Two parts' clearance: the core's figure and its two closest points (world, mm).
    Clearance {
        a: Solid,
        b: Solid,
        distance_mm: f64,
        points_mm: [[f64; 3]; 2],
    },
    /// Why two parts' clearance is not measured (joined by design, no solid).
    Refused(String),
}

impl Measurement {
    /// What a note keeps of it: the middle of its two points (world, mm) and its line;
    /// `None` for a refusal.
    pub fn note(&self) -> Option<([f64; 3], String)> {
        let (a, b) = match self {
            Measurement::Points { a, b, .. } => (
                [a.x, a.y, a.z].map(f64::from),
                [b.x, b.y, b.z].map(f64::from),
            ),
            Measurement::Clearance { points_mm, .. } => (points_mm[0], points_mm[1]),
            Measurement::Refused(_) => return None,
        };
        let mid = std::array::from_fn(|k| 0.5 * (a[k] + b[k]));
        let text = match self {
            Measurement::Points { distance_mm, .. } => format!(
                "measured {distance_mm:.3} mm from ({:.1}, {:.1}, {:.1}) to ({:.1}, {:.1}, {:.1}) mm",
                a[0], a[1], a[2], b[0], b[1], b[2]
            ),
            other => format!("measured {}", other.text()),
        };
        Some((mid, text))
    }

    /// The line the viewport shows (and a note could keep).
    pub fn text(&self) -> String {
        match self {
            Measurement::Points { distance_mm, .. } => format!("{distance_mm:.3} mm"),
            Measurement::Clearance {
                a, b, distance_mm, ..
            } => format!(
                "clearance {distance_mm:.3} mm between {} and {}",
                a.name(),
                b.name()
            ),
            Measurement::Refused(m) => m.clone(),
        }
    }
}

/// The measuring mode's state.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Measure {
    /// The mode is on.
    pub on: bool,
    /// The first point picked (a plain click), waiting for the second.
    pub first_point: Option<Vec3>,
    /// The first part picked (a Shift-click), waiting for the second.
    pub first_part: Option<Solid>,
    /// The last measurement.
    pub last: Option<Measurement>,
}

impl Measure {
    /// A click along the ray `origin + t dir` on `scene` (its meshes unless `primitives`;
    /// `cut` the section plane): a plain click picks a point, a Shift-click a part; the
    /// second of two completes a measurement (a clearance from `design` at `config`).
    #[allow(clippy::too_many_arguments)]
    pub fn click(
        &mut self,
        scene: &Scene,
        origin: Vec3,
        dir: Vec3,
        shift: bool,
        primitives: bool,
        cut: Option<[f32; 4]>,
        design: &Design,
        config: &Configuration,
    ) {
        let Some((i, t)) = super::pick::pick_at(scene, origin, dir, primitives, cut) else {
            return;
        };
        if shift {
            self.first_point = None;
            let part = scene.parts[i].solid;
            match self.first_part.take() {
                None => self.first_part = Some(part),
                Some(first) => self.last = Some(clearance(design, config, first, part)),
            }
        } else {
            self.first_part = None;
            let p = origin + dir * t;
            match self.first_point.take() {
                None => self.first_point = Some(p),
                Some(a) => {
                    self.last = Some(Measurement::Points {
                        a,
                        b: p,
                        distance_mm: a.as_dvec3().distance(p.as_dvec3()),
                    })
                }
            }
        }
    }

    /// Leaves the mode (Esc), forgetting what was picked.
    pub fn leave(&mut self) {
        *self = Self::default();
    }
}

/// Two parts' clearance as `fullcircle clearance --parts A,B` gives it.
pub fn clearance(design: &Design, config: &Configuration, a: Solid, b: Solid) -> Measurement {
    match Parts::new(design, config).between(a, b) {
        Ok((c, [p, q])) => Measurement::Clearance {
            a: c.a,
            b: c.b,
            distance_mm: c.distance_mm,
            points_mm: [[p.x, p.y, p.z], [q.x, q.y, q.z]],
        },
        Err(e) => Measurement::Refused(e),
    }
}
