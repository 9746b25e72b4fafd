//! Two designs side by side (docs/cli.md "Comparing two designs"): design B's own
//! allocation problem, certified optimum and global indices, each over B's own task section
//! on the default grid (what `allocate` and `sensitivity` print for B), and B's squared
//! sensitivities on design A's ring nodes, from which the ratio map `σ_B / σ_A` under one
//! tolerance set is drawn (docs/model.md §6 for the fields).

use super::allocation::Problem;
use super::allocation::optimum::{self, Constraint};
use super::sensitivity::{GlobalIndices, KindGrid, N_KINDS};
use super::workspace::{DEFAULT_GRID, TaskGrid};
use crate::design::Design;
use crate::kinematics::{self, Configuration, KinematicsError};

/// What is computed for design B of a comparison.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// B's allocation problem on the default 71×41 grid of its own task section.
    pub problem: Problem,
    /// B's certified optimum (the solver's message when it fails).
    pub optimum: Result<optimum::Optimum, String>,
    /// B's global indices on the default grid.
    pub indices: GlobalIndices,
    /// B's squared sensitivities at design A's ring nodes (`ring_grid`).
    pub ring: KindGrid,
}

impl Comparison {
    /// Computes design B's analyses; `ring_grid` is design A's ring grid (the nodes the
    /// ratio map is drawn on).
    pub fn new(b: &Design, ring_grid: TaskGrid) -> Self {
        Self::new_with(b, ring_grid, &Default::default())
    }

    /// [`Comparison::new`] under a correlation of the orientation sources (the one A's
    /// analyses are under, so the ratio map and the costs compare one model).
    pub fn new_with(
        b: &Design,
        ring_grid: TaskGrid,
        correlation: &crate::analysis::correlation::Correlation,
    ) -> Self {
        let problem = Problem::compute_with(b, DEFAULT_GRID, correlation);
        Self {
            optimum: optimum::solve(&problem).map_err(|e| e.to_string()),
            indices: GlobalIndices::compute(b, DEFAULT_GRID),
            ring: KindGrid::compute_on_with(b, ring_grid, correlation),
            problem,
        }
    }
}

/// Design B at design A's pose: the same platform azimuth θ0, ρ and z, solved by B's
/// inverse kinematics (an error when B cannot reach it).
pub fn same_pose(b: &Design, a: &Configuration) -> Result<Configuration, KinematicsError> {
    kinematics::inverse(b, a.pose)
}

/// `b / a` per entry (1 where both are 0; `None` where only `a` is 0).
pub fn ratios(a: &[f64; N_KINDS], b: &[f64; N_KINDS]) -> [Option<f64>; N_KINDS] {
    std::array::from_fn(|k| ratio(a[k], b[k]))
}

/// `b / a` (1 where both are 0; `None` where only `a` is 0 or either is not finite).
pub fn ratio(a: f64, b: f64) -> Option<f64> {
    if a == 0.0 && b == 0.0 {
        Some(1.0)
    } else {
        Some(b / a).filter(|r| r.is_finite())
    }
}

/// The active bounds of an optimum in words: "σ(δα) at ρ = …, z = …", "dld12 = sup".
pub fn active_bounds(problem: &Problem, o: &optimum::Optimum) -> Vec<String> {
    o.active()
        .iter()
        .map(|c| match c {
            Constraint::Alpha(r) | Constraint::Phi(r) => {
                let (rho, z) = problem.row_point(*r);
                let which = if matches!(c, Constraint::Alpha(_)) {
                    "σ(δα)"
                } else {
                    "σ(δφ)"
                };
                format!("{which} bound at ρ = {rho:.1} mm, z = {z:.1} mm")
            }
            Constraint::Upper(k) => format!(
                "{} at its upper limit",
                crate::error_model::sources::KINDS[*k]
            ),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratios_of_zero_and_of_equal_values() {
        assert_eq!(ratio(0.0, 0.0), Some(1.0));
        assert_eq!(ratio(0.0, 1.0), None);
        assert_eq!(ratio(2.0, 1.0), Some(0.5));
        assert_eq!(ratio(f64::NAN, 1.0), None);
    }

    #[test]
    fn b_equal_to_a_reaches_the_same_pose_with_the_same_angles() {
        let d = Design::default();
        let a = kinematics::inverse(&d, crate::kinematics::Pose::default_for(&d)).unwrap();
        let b = same_pose(&d, &a).unwrap();
        assert_eq!(a.motors().0, b.motors().0);
    }
}
