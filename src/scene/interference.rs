//! Interference in the drawn scene: the core's one model of the parts as solids
//! ([`fullcircle_core::clearance`], docs/model.md §13) decides; this module maps its solids
//! to the scene's parts so the colliding ones can be highlighted.

pub use fullcircle_core::clearance::{
    Closest, Collision, Parts, Radii, Solid, SweepHit, closest, paired, sweep,
};

use super::{Role, Scene};

/// The scene role a solid is drawn as.
pub fn role(solid: Solid) -> Role {
    match solid {
        Solid::Axis => Role::Axis,
        Solid::ActiveLink(i) => Role::ActiveLink(i),
        Solid::Strut(i, j) => Role::Strut(i, j),
    }
}

/// The indices into `scene.parts` of the parts drawn for the solids of `collisions`.
pub fn highlighted(scene: &Scene, collisions: &[Collision]) -> Vec<usize> {
    let roles: Vec<Role> = collisions
        .iter()
        .flat_map(|c| [role(c.a), role(c.b)])
        .collect();
    (scene.parts.iter().enumerate())
        .filter(|(_, p)| roles.contains(&p.role))
        .map(|(i, _)| i)
        .collect()
}
