//! The allocation GA on a worker thread: progress and results come back over a channel;
//! the UI thread never waits on it. Starting a run cancels the previous one; messages of
//! older runs are ignored, and a result for a design that has since changed is kept out.

use super::jobs::{Job, Outcome, Update};
use crate::analysis::allocation::Problem;
use crate::analysis::allocation::ga::{self, GaError, GaResult, GaSettings};
use crate::analysis::sensitivity::N_KINDS;
use std::sync::Arc;

/// Where the worker is.
#[derive(Debug, Clone, PartialEq)]
pub enum WorkerStatus {
    Idle,
    Running {
        generation: usize,
        generations: usize,
    },
    Cancelled {
        generation: usize,
    },
    Done,
    Failed(String),
}

/// The GA's UI-side handle (a [`Job`] stamped with the design revision it allocates for).
pub struct GaWorker {
    job: Job<u64, ga::GaProgress, GaResult>,
    pub status: WorkerStatus,
    /// Best feasible cost per generation of the current run (generation, cost).
    pub convergence: Vec<[f64; 2]>,
    /// The last finished run's result and the design revision it was computed for.
    pub result: Option<(u64, GaResult)>,
    /// Results that arrived for a design that had changed (counted, not applied).
    pub discarded: usize,
}

impl Default for GaWorker {
    fn default() -> Self {
        Self {
            job: Job::new("ga"),
            status: WorkerStatus::Idle,
            convergence: Vec::new(),
            result: None,
            discarded: 0,
        }
    }
}

impl GaWorker {
    /// Starts a run (the article's settings, `seed`) on a new thread, cancelling any run in
    /// progress. `repaint` is called from the worker whenever it has news.
    pub fn start(
        &mut self,
        problem: Problem,
        seed: u64,
        design_rev: u64,
        repaint: impl Fn() + Send + Sync + 'static,
    ) {
        self.job.set_notify(Some(Arc::new(repaint)));
        self.convergence.clear();
        let settings = GaSettings {
            seed,
            ..GaSettings::default()
        };
        self.status = WorkerStatus::Running {
            generation: 0,
            generations: settings.generations,
        };
        let started = self.job.start(design_rev, move |ctx| {
            let mut progress = |p: &ga::GaProgress| ctx.progress(*p);
            match ga::run(&problem, &settings, &mut progress, ctx.cancel_flag()) {
                Ok(result) => Outcome::Done(result),
                Err(GaError::Cancelled { .. }) => Outcome::Cancelled,
                Err(e) => Outcome::Failed(e.to_string()),
            }
        });
        if let Err(e) = started {
            self.status = WorkerStatus::Failed(e);
        }
    }

    /// Asks the running GA to stop (it stops within one generation).
    pub fn cancel(&mut self) {
        if self.job.cancel()
            && let WorkerStatus::Running { generation, .. } = self.status
        {
            self.status = WorkerStatus::Cancelled { generation };
        }
    }

    /// Whether a run is in progress.
    pub fn running(&self) -> bool {
        matches!(self.status, WorkerStatus::Running { .. })
    }

    /// Drains the channel without blocking; a result for another design revision than
    /// `design_rev` is discarded.
    pub fn poll(&mut self, design_rev: u64) {
        for u in self.job.poll(&design_rev) {
            match u {
                Update::Progress(p) => {
                    if self.running() {
                        self.status = WorkerStatus::Running {
                            generation: p.generation,
                            generations: p.generations,
                        };
                    }
                    if let Some(b) = p.best_cost {
                        self.convergence.push([p.generation as f64, b]);
                    }
                }
                Update::Done(result) => {
                    self.result = Some((design_rev, result));
                    self.status = WorkerStatus::Done;
                }
                Update::Dropped => {
                    self.discarded += 1;
                    self.status = WorkerStatus::Failed(
                        "the design changed during the run; result discarded".into(),
                    );
                }
                Update::Cancelled => {
                    if let WorkerStatus::Running { generation, .. } = self.status {
                        self.status = WorkerStatus::Cancelled { generation };
                    }
                }
                Update::Failed(e) => self.status = WorkerStatus::Failed(e),
            }
        }
    }

    /// The finished result's σ, if it was computed for `design_rev`.
    pub fn result_for(&self, design_rev: u64) -> Option<[f64; N_KINDS]> {
        self.result
            .as_ref()
            .filter(|(rev, _)| *rev == design_rev)
            .map(|(_, r)| r.best.sigma)
    }

    /// A result as the run's thread would send it for `design_rev` (tests of the stale
    /// rule).
    #[doc(hidden)]
    pub fn inject(&self, design_rev: u64, result: GaResult) {
        self.job.inject(design_rev, result);
    }
}

impl super::jobs::DesignBound for GaWorker {
    /// A run for the design before is cancelled (its result would be discarded).
    fn design_changed(&mut self, _rev: u64) {
        self.cancel();
    }
}
