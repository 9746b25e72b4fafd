//! A design's analysis and design B's analyses as tasks, latest request wins
//! ([`super::task::Task::request`]): a request made while a computation runs replaces any
//! request still waiting, so a slider drag costs one computation at a time. Each result is
//! kept under the content key it was computed for — the last eight designs' analyses — so
//! an undo back to a design shows its analysis at once, with nothing recomputed.

use super::derived::Analysis;
use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::analysis::compare::Comparison;
use crate::analysis::correlation::Correlation;
use crate::analysis::workspace::TaskGrid;
use crate::design::Design;
use std::sync::Arc;

/// A design's analysis under the review's correlation, keyed by their content key.
pub type AnalysisTask = Task<u64, (), Arc<Analysis>>;

/// Design B's analyses on A's ring grid under A's correlation, keyed by their content.
pub type CompareTask = Task<u64, (), Arc<Comparison>>;

/// The analysis task, keeping the analyses of the last eight designs.
pub fn analysis_task() -> AnalysisTask {
    Task::new("design", "the design's analysis").keeping(8)
}

/// The analysis of `design` under `correlation`.
pub fn analysis(design: Design, correlation: Correlation) -> impl Run<u64, (), Arc<Analysis>> {
    move |_| Outcome::Done(Arc::new(Analysis::with(&design, &correlation)))
}

/// B's task, keeping the last four.
pub fn compare_task() -> CompareTask {
    Task::new("compare", "design B's analyses").keeping(4)
}

/// B's analyses on `grid` under `correlation`.
pub fn comparison(
    b: Design,
    grid: TaskGrid,
    correlation: Correlation,
) -> impl Run<u64, (), Arc<Comparison>> {
    move |_| Outcome::Done(Arc::new(Comparison::new_with(&b, grid, &correlation)))
}
