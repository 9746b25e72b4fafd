//! Analyses over the task section: the workspace grid, sensitivity (docs/model.md §6),
//! tolerance allocation (§7) and the Monte Carlo check (§8).

pub mod allocation;
pub mod montecarlo;
pub mod sensitivity;
pub mod workspace;
