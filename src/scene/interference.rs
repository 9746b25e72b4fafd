//! Interference in the drawn scene: the core's one model of the parts as solids
//! ([`fullcircle_core::clearance`], docs/model.md §13) decides; this module maps its solids
//! to the scene's parts so the colliding ones can be highlighted.

pub use fullcircle_core::clearance::{
    Closest, Collision, Parts, Radii, Solid, SweepHit, closest, paired, sweep,
};

use super::Scene;

/// The indices into `scene.parts` of the parts drawn for the solids of `collisions`.
pub fn highlighted(scene: &Scene, collisions: &[Collision]) -> Vec<usize> {
    (scene.parts.iter().enumerate())
        .filter(|(_, p)| collisions.iter().any(|c| c.a == p.solid || c.b == p.solid))
        .map(|(i, _)| i)
        .collect()
}
