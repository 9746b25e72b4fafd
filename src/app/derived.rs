//! What the app derives from the design (and the correlation of its sources) (computed on the recompute job, docs/model.md
//! §6, §7, §11): the ring's and the allocation's grids, the certified optimum, the indices
//! and the design gradient.

use crate::analysis::allocation::{Problem, optimum};
use crate::analysis::correlation::Correlation;
use crate::analysis::sensitivity::{GlobalIndices, KindGrid};
use crate::analysis::workspace::DEFAULT_GRID;
use crate::design::Design;
use crate::scene::ring::RING_GRID;

/// Everything computed from the design alone.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// `∂f*/∂dimension` of the certified optimal cost (per mm, docs/model.md §11).
    pub gradient: Option<[f64; crate::analysis::design_opt::N_DIMENSIONS]>,
    /// Squared sensitivities on the ring's grid (for the map).
    pub ring_kinds: KindGrid,
    /// The per-kind sums of the contributions on the default 71×41 grid (docs/model.md §7).
    pub contrib: crate::analysis::contributions::ContributionGrid,
    /// The allocation problem on the default 71×41 grid (readouts, GA, optimum).
    pub problem: Problem,
    pub optimum: Option<optimum::Optimum>,
    pub indices: GlobalIndices,
}

impl Analysis {
    /// Computes the design's grids, problem, certified optimum and indices.
    pub fn new(design: &Design) -> Self {
        Self::with(design, &Correlation::default())
    }

    /// [`Analysis::new`] under a correlation of the orientation sources (docs/model.md §14):
    /// the ring's maps, the contributions, the problem and its optimum follow it.
    pub fn with(design: &Design, correlation: &Correlation) -> Self {
        let problem = Problem::compute_with(design, DEFAULT_GRID, correlation);
        let optimum = optimum::solve(&problem).ok();
        Self {
            gradient: optimum
                .as_ref()
                .map(|o| crate::analysis::design_opt::design_gradient(design, &problem, o)),
            ring_kinds: KindGrid::compute_with(design, RING_GRID, correlation),
            contrib: crate::analysis::contributions::ContributionGrid::compute_with(
                design,
                DEFAULT_GRID,
                correlation,
            ),
            optimum,
            indices: GlobalIndices::compute(design, DEFAULT_GRID),
            problem,
        }
    }
}
