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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::allocation::Evaluation;
    use crate::analysis::sensitivity::KindGrid;
    use crate::analysis::workspace::GridSize;
    use crate::design::Design;
    use std::time::{Duration, Instant};

    fn problem() -> Problem {
        let d = Design::default();
        Problem::new(&d, &KindGrid::compute(&d, GridSize { nr: 15, nz: 9 }))
    }

    /// A result no GA run produces (σ = 0.123 everywhere).
    fn fake() -> GaResult {
        GaResult {
            best: Evaluation {
                sigma: [0.123; N_KINDS],
                cost: 1.0,
                max_sigma_alpha: 0.0,
                max_sigma_phi: 0.0,
                feasible: true,
            },
            convergence: vec![Some(1.0)],
        }
    }

    fn wait_done(w: &mut GaWorker, rev: u64) {
        let t0 = Instant::now();
        while w.running() {
            assert!(t0.elapsed() < Duration::from_secs(120), "{:?}", w.status);
            std::thread::sleep(Duration::from_millis(2));
            w.poll(rev);
        }
    }

    #[test]
    fn a_new_run_replaces_the_old() {
        let p = problem();
        let mut w = GaWorker::default();
        w.start(p.clone(), 1, 0, || {});
        let old = w.run;
        w.start(p.clone(), 2, 0, || {});
        assert_ne!(w.run, old);
        // Messages of the old run that arrive late (as a thread finishing its last
        // generation would send them) must change nothing.
        for msg in [
            WorkerMsg::Progress {
                run: old,
                generation: 7,
                generations: 400,
                best: Some(99.0),
            },
            WorkerMsg::Done {
                run: old,
                design_rev: 0,
                result: fake(),
            },
            WorkerMsg::Failed {
                run: old,
                error: "old".into(),
            },
        ] {
            w.tx.send(msg).unwrap();
        }
        wait_done(&mut w, 0);
        assert_eq!(w.status, WorkerStatus::Done);
        // The result is run 2's: seed 2's GA, computed here independently.
        let settings = GaSettings {
            seed: 2,
            ..GaSettings::default()
        };
        let direct = ga::run(&p, &settings, &mut |_| {}, &AtomicBool::new(false)).unwrap();
        assert_eq!(w.result_for(0), Some(direct.best.sigma));
        assert!(!w.convergence.iter().any(|c| c[1] == 99.0));
        assert_eq!(w.convergence.len(), settings.generations);
    }

    #[test]
    fn a_result_for_a_changed_design_is_discarded() {
        let mut w = GaWorker::default();
        w.start(problem(), 3, 4, || {});
        let run = w.run;
        // The run finished for design revision 4, but the design is now at revision 5.
        w.cancel();
        w.tx.send(WorkerMsg::Done {
            run,
            design_rev: 4,
            result: fake(),
        })
        .unwrap();
        w.poll(5);
        assert_eq!(w.discarded, 1);
        assert!(w.result.is_none());
        assert!(w.result_for(4).is_none() && w.result_for(5).is_none());
        assert!(matches!(&w.status, WorkerStatus::Failed(m) if m.contains("design changed")));
        // The same message for the current design is applied: the discard above is the
        // revision check at work, not a dropped message.
        let mut w = GaWorker::default();
        w.start(problem(), 3, 4, || {});
        let run = w.run;
        w.cancel();
        w.tx.send(WorkerMsg::Done {
            run,
            design_rev: 4,
            result: fake(),
        })
        .unwrap();
        w.poll(4);
        assert_eq!(w.discarded, 0);
        assert_eq!(w.result_for(4), Some([0.123; N_KINDS]));
    }
}
