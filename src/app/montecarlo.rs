//! Monte Carlo in the app (docs/model.md §8): a run on its own thread with progress and
//! cancel, keyed by what it was computed for — the design revision, σ and the settings — so
//! a result for a changed design or tolerance set is dropped, never shown.

use super::jobs::{Job, Outcome, Update};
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

/// Where a run is.
#[derive(Debug, Clone, PartialEq)]
pub enum McStatus {
    Idle,
    Running { done: usize, samples: usize },
    Cancelled,
    Done,
    Failed(String),
}

/// The UI side of the Monte Carlo runs (a [`Job`] stamped with the run's key).
pub struct McWorker {
    job: Job<McKey, usize, Box<MonteCarloResult>>,
    pub status: McStatus,
    /// The last result, with what it was computed for.
    pub result: Option<(McKey, Box<MonteCarloResult>)>,
    /// Results dropped because the design or the tolerance set had changed.
    pub dropped: usize,
}

impl Default for McWorker {
    fn default() -> Self {
        Self {
            job: Job::new("montecarlo"),
            status: McStatus::Idle,
            result: None,
            dropped: 0,
        }
    }
}

impl McWorker {
    /// Starts a run for `key` on `design` (cancelling any run in progress); `repaint` is
    /// called from the worker when it has news.
    pub fn start(
        &mut self,
        design: Design,
        key: McKey,
        repaint: impl Fn() + Send + Sync + 'static,
    ) {
        self.job.set_notify(Some(Arc::new(repaint)));
        self.status = McStatus::Running {
            done: 0,
            samples: key.settings.samples,
        };
        let k = key.clone();
        let started = self.job.start(key, move |ctx| {
            let progress = |done: usize| ctx.progress(done);
            match montecarlo::run(&design, &k.sigma, &k.settings, &progress, ctx.cancel_flag()) {
                Ok(result) => Outcome::Done(Box::new(result)),
                Err(montecarlo::MonteCarloError::Cancelled) => Outcome::Cancelled,
                Err(e) => Outcome::Failed(e.to_string()),
            }
        });
        if let Err(e) = started {
            self.status = McStatus::Failed(e);
        }
    }

    /// Cancels the run in progress, if any.
    pub fn cancel(&mut self) {
        if self.job.cancel() && self.running() {
            self.status = McStatus::Cancelled;
        }
    }

    /// Whether a run is in progress.
    pub fn running(&self) -> bool {
        matches!(self.status, McStatus::Running { .. })
    }

    /// Drains the worker's messages: messages of older runs are ignored, and a result whose
    /// key is not `current` (the design or σ changed meanwhile) is dropped. Whether a result
    /// arrived.
    pub fn poll(&mut self, current: &McKey) -> bool {
        let mut changed = false;
        for u in self.job.poll(current) {
            match u {
                Update::Progress(done) if self.running() => {
                    if let McStatus::Running { samples, .. } = self.status {
                        self.status = McStatus::Running { done, samples };
                    }
                }
                Update::Done(result) => {
                    self.result = Some((current.clone(), result));
                    self.status = McStatus::Done;
                    changed = true;
                }
                Update::Dropped => self.status = McStatus::Idle,
                Update::Cancelled => self.status = McStatus::Cancelled,
                Update::Failed(e) => self.status = McStatus::Failed(e),
                Update::Progress(_) => {}
            }
        }
        self.dropped = self.job.dropped;
        changed
    }

    /// The result, when it was computed for `current`.
    pub fn result_for(&self, current: &McKey) -> Option<&MonteCarloResult> {
        self.result
            .as_ref()
            .filter(|(k, _)| k == current)
            .map(|(_, r)| r.as_ref())
    }

    /// A result as the worker would send it (tests of the stale-result rule).
    #[doc(hidden)]
    pub fn inject(&self, key: McKey, result: MonteCarloResult) {
        self.job.inject(key, Box::new(result));
    }
}

impl super::jobs::DesignBound for McWorker {
    /// A run for the design before is cancelled (its result would be dropped).
    fn design_changed(&mut self, _rev: u64) {
        self.cancel();
    }
}
