//! Analyses over the task section: the workspace grid, sensitivity (docs/model.md §6),
//! tolerance allocation (§7), contributions and the worst-case stack (§7), and the Monte
//! Carlo check with its distributions and yield (§8).

pub mod allocation;
pub mod compare;
pub mod contributions;
pub mod correlation;
pub mod design_opt;
pub mod distributions;
pub mod montecarlo;
pub mod sensitivity;
pub mod workspace;
