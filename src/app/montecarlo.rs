//! Monte Carlo in the app (docs/model.md §8) as a task: keyed by what a run is computed
//! for — the design's content key, σ and the settings — so a result shows only while they
//! are what the document has (an undo back to them shows it again).

use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::analysis::montecarlo::{self, MonteCarloResult, MonteCarloSettings};
use crate::analysis::sensitivity::N_KINDS;
use crate::design::Design;
use std::sync::Arc;

/// What a result was computed for.
#[derive(Debug, Clone, PartialEq)]
pub struct McKey {
    pub design_rev: u64,
    pub sigma: [f64; N_KINDS],
    pub settings: MonteCarloSettings,
}

/// The Monte Carlo task: progress is the samples done and the samples asked for.
pub type McTask = Task<McKey, (usize, usize), Arc<MonteCarloResult>>;

/// The task, keeping the last four results.
pub fn task() -> McTask {
    Task::new("montecarlo", "Monte Carlo")
        .keeping(4)
        .cancelling_stale()
}

/// The run for `key` on `design`.
pub fn work(design: Design, key: McKey) -> impl Run<McKey, (usize, usize), Arc<MonteCarloResult>> {
    move |ctx| {
        let samples = key.settings.samples;
        let progress = |done: usize| ctx.progress((done, samples));
        match montecarlo::run(
            &design,
            &key.sigma,
            &key.settings,
            &progress,
            ctx.cancel_flag(),
        ) {
            Ok(result) => Outcome::Done(Arc::new(result)),
            Err(montecarlo::MonteCarloError::Cancelled) => Outcome::Cancelled,
            Err(e) => Outcome::Failed(e.to_string()),
        }
    }
}
