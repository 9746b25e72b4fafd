//! Monte Carlo in the app (docs/model.md §8): a run on its own thread with progress and
//! cancel, keyed by what it was computed for — the design revision, σ and the settings — so
//! a result for a changed design or tolerance set is dropped, never shown.

use super::runs::Runs;
use crate::analysis::montecarlo::{self, MonteCarloResult, MonteCarloSettings};
use crate::analysis::sensitivity::N_KINDS;
use crate::design::Design;

/// What a result was computed for.
#[derive(Debug, Clone, PartialEq)]
pub struct McKey {
    pub design_rev: u64,
    pub sigma: [f64; N_KINDS],
    pub settings: MonteCarloSettings,
}

/// What the worker sends.
#[derive(Debug, Clone)]
pub enum McMsg {
    Progress {
        done: usize,
    },
    Done {
        key: McKey,
        result: Box<MonteCarloResult>,
    },
    Failed {
        error: String,
    },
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

/// The UI side of the Monte Carlo worker.
pub struct McWorker {
    runs: Runs<McMsg>,
    pub status: McStatus,
    /// The last result, with what it was computed for.
    pub result: Option<(McKey, Box<MonteCarloResult>)>,
    /// Results dropped because the design or the tolerance set had changed.
    pub dropped: usize,
}

impl Default for McWorker {
    fn default() -> Self {
        Self {
            runs: Runs::default(),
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
        let (tx, cancel) = self.runs.begin();
        self.status = McStatus::Running {
            done: 0,
            samples: key.settings.samples,
        };
        let spawned = std::thread::Builder::new()
            .name("fullcircle-montecarlo".into())
            .spawn(move || {
                let progress = |done: usize| {
                    tx.send(McMsg::Progress { done });
                    repaint();
                };
                let msg =
                    match montecarlo::run(&design, &key.sigma, &key.settings, &progress, &cancel) {
                        Ok(result) => McMsg::Done {
                            key,
                            result: Box::new(result),
                        },
                        Err(montecarlo::MonteCarloError::Cancelled) => return,
                        Err(e) => McMsg::Failed {
                            error: e.to_string(),
                        },
                    };
                tx.send(msg);
                repaint();
            });
        if let Err(e) = spawned {
            self.status = McStatus::Failed(format!("could not start the worker: {e}"));
        }
    }

    /// Cancels the run in progress, if any.
    pub fn cancel(&mut self) {
        if self.runs.cancel() && self.running() {
            self.status = McStatus::Cancelled;
        }
    }

    /// Whether a run is in progress.
    pub fn running(&self) -> bool {
        matches!(self.status, McStatus::Running { .. })
    }

    /// Drains the worker's messages: messages of older runs are ignored, and a result whose
    /// key is not `current` (the design or σ changed meanwhile) is dropped.
    pub fn poll(&mut self, current: &McKey) -> bool {
        let mut changed = false;
        for msg in self.runs.drain() {
            match msg {
                McMsg::Progress { done } if self.running() => {
                    if let McStatus::Running { samples, .. } = self.status {
                        self.status = McStatus::Running { done, samples };
                    }
                }
                McMsg::Done { key, result } => {
                    self.runs.finished();
                    if key == *current {
                        self.result = Some((key, result));
                        self.status = McStatus::Done;
                        changed = true;
                    } else {
                        self.dropped += 1;
                        self.status = McStatus::Idle;
                    }
                }
                McMsg::Failed { error } => {
                    self.runs.finished();
                    self.status = McStatus::Failed(error);
                }
                _ => {}
            }
        }
        changed
    }

    /// The result, when it was computed for `current`.
    pub fn result_for(&self, current: &McKey) -> Option<&MonteCarloResult> {
        self.result
            .as_ref()
            .filter(|(k, _)| k == current)
            .map(|(_, r)| r.as_ref())
    }

    /// A message as the worker would send it (tests of the stale-result rule).
    #[doc(hidden)]
    pub fn inject(&self, key: McKey, result: MonteCarloResult) {
        self.runs.inject(McMsg::Done {
            key,
            result: Box::new(result),
        });
    }
}
