//! The allocation GA on a worker thread: progress and results come back over a channel;
//! the UI thread never waits on it. Starting a run cancels the previous one; messages of
//! older runs are ignored, and a result for a design that has since changed is kept out.

use crate::analysis::allocation::Problem;
use crate::analysis::allocation::ga::{self, GaError, GaResult, GaSettings};
use crate::analysis::sensitivity::N_KINDS;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

/// What the worker sends.
#[derive(Debug, Clone, PartialEq)]
pub enum WorkerMsg {
    Progress {
        run: u64,
        generation: usize,
        generations: usize,
        best: Option<f64>,
    },
    Done {
        run: u64,
        design_rev: u64,
        result: GaResult,
    },
    Cancelled {
        run: u64,
        generation: usize,
    },
    Failed {
        run: u64,
        error: String,
    },
}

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

/// The GA worker's UI-side handle.
pub struct GaWorker {
    run: u64,
    cancel: Option<Arc<AtomicBool>>,
    tx: Sender<WorkerMsg>,
    rx: Receiver<WorkerMsg>,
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
        let (tx, rx) = channel();
        Self {
            run: 0,
            cancel: None,
            tx,
            rx,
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
        repaint: impl Fn() + Send + 'static,
    ) {
        self.cancel();
        self.run += 1;
        let run = self.run;
        let cancel = Arc::new(AtomicBool::new(false));
        self.cancel = Some(cancel.clone());
        self.convergence.clear();
        let settings = GaSettings {
            seed,
            ..GaSettings::default()
        };
        self.status = WorkerStatus::Running {
            generation: 0,
            generations: settings.generations,
        };
        let tx = self.tx.clone();
        std::thread::Builder::new()
            .name("fullcircle-ga".into())
            .spawn(move || {
                let mut progress = |p: &ga::GaProgress| {
                    let _ = tx.send(WorkerMsg::Progress {
                        run,
                        generation: p.generation,
                        generations: p.generations,
                        best: p.best_cost,
                    });
                    repaint();
                };
                let msg = match ga::run(&problem, &settings, &mut progress, &cancel) {
                    Ok(result) => WorkerMsg::Done {
                        run,
                        design_rev,
                        result,
                    },
                    Err(GaError::Cancelled { generation }) => {
                        WorkerMsg::Cancelled { run, generation }
                    }
                    Err(e) => WorkerMsg::Failed {
                        run,
                        error: e.to_string(),
                    },
                };
                let _ = tx.send(msg);
                repaint();
            })
            .map(|_| ())
            .unwrap_or_else(|e| {
                self.status = WorkerStatus::Failed(format!("could not start the worker: {e}"))
            });
    }

    /// Asks the running GA to stop (it stops within one generation).
    pub fn cancel(&mut self) {
        if let Some(c) = self.cancel.take() {
            c.store(true, Ordering::Relaxed);
            if let WorkerStatus::Running { generation, .. } = self.status {
                self.status = WorkerStatus::Cancelled { generation };
            }
        }
    }

    /// Whether a run is in progress.
    pub fn running(&self) -> bool {
        matches!(self.status, WorkerStatus::Running { .. })
    }

    /// Drains the channel without blocking.
    pub fn poll(&mut self, design_rev: u64) {
        while let Ok(msg) = self.rx.try_recv() {
            match msg {
                WorkerMsg::Progress {
                    run,
                    generation,
                    generations,
                    best,
                } if run == self.run => {
                    if self.running() {
                        self.status = WorkerStatus::Running {
                            generation,
                            generations,
                        };
                    }
                    if let Some(b) = best {
                        self.convergence.push([generation as f64, b]);
                    }
                }
                WorkerMsg::Done {
                    run,
                    design_rev: rev,
                    result,
                } if run == self.run => {
                    self.cancel = None;
                    if rev == design_rev {
                        self.result = Some((rev, result));
                        self.status = WorkerStatus::Done;
                    } else {
                        self.discarded += 1;
                        self.status = WorkerStatus::Failed(
                            "the design changed during the run; result discarded".into(),
                        );
                    }
                }
                WorkerMsg::Cancelled { run, generation } if run == self.run => {
                    self.cancel = None;
                    self.status = WorkerStatus::Cancelled { generation };
                }
                WorkerMsg::Failed { run, error } if run == self.run => {
                    self.cancel = None;
                    self.status = WorkerStatus::Failed(error);
                }
                _ => {} // an older run's message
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
}
