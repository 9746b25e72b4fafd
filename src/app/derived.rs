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

    /// A coarse stand-in while the design's own analysis is computed off the UI thread (at
    /// start-up): the ring's grid as it is, the problem, contributions and indices on a
    /// 5×3 grid, no optimum. Always shown marked out of date.
    pub fn stand_in(design: &Design) -> Self {
        let coarse = crate::analysis::workspace::GridSize { nr: 5, nz: 3 };
        let correlation = Correlation::default();
        Self {
            gradient: None,
            ring_kinds: KindGrid::compute_with(design, RING_GRID, &correlation),
            contrib: crate::analysis::contributions::ContributionGrid::compute_with(
                design,
                coarse,
                &correlation,
            ),
            problem: Problem::compute_with(design, coarse, &correlation),
            optimum: None,
            indices: GlobalIndices::compute(design, coarse),
        }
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
