//! "Optimise dimensions…" in the Design panel: the design search (docs/model.md §11) on its
//! own thread with progress, a live convergence curve and cancel; a result for a design that
//! has since changed is dropped. The result opens as design B in Compare, from where it can
//! be applied (an undoable design edit) or saved.

use crate::analysis::design_opt::{self, Outcome, Settings};
use crate::design::Design;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

/// Where a search is.
#[derive(Debug, Clone, PartialEq)]
pub enum OptStatus {
    Idle,
    Running { iteration: usize, best: f64 },
    Cancelled,
    Done,
    Failed(String),
}

enum Msg {
    Progress(u64, usize, f64),
    Done(u64, u64, Box<Result<Outcome, String>>),
}

/// The UI side of the design search.
pub struct OptWorker {
    run: u64,
    cancel: Option<Arc<AtomicBool>>,
    tx: Sender<Msg>,
    rx: Receiver<Msg>,
    pub status: OptStatus,
    /// Best cost per iteration of the current run.
    pub convergence: Vec<f64>,
    /// The last finished run's outcome, with the design revision it started from.
    pub result: Option<(u64, Outcome)>,
    /// Results dropped because the design changed while they were computed.
    pub dropped: usize,
}

impl Default for OptWorker {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self {
            run: 0,
            cancel: None,
            tx,
            rx,
            status: OptStatus::Idle,
            convergence: Vec::new(),
            result: None,
            dropped: 0,
        }
    }
}

impl OptWorker {
    /// Starts a search from `design` (revision `rev`), cancelling any search in progress.
    pub fn start(
        &mut self,
        design: Design,
        rev: u64,
        settings: Settings,
        repaint: impl Fn() + Send + Sync + 'static,
    ) {
        self.cancel();
        self.run += 1;
        let run = self.run;
        let cancel = Arc::new(AtomicBool::new(false));
        self.cancel = Some(cancel.clone());
        self.convergence.clear();
        self.status = OptStatus::Running {
            iteration: 0,
            best: f64::NAN,
        };
        let tx = self.tx.clone();
        let spawned = std::thread::Builder::new()
            .name("fullcircle-optimise".into())
            .spawn(move || {
                let progress = |it: usize, best: f64| {
                    let _ = tx.send(Msg::Progress(run, it, best));
                    repaint();
                };
                let r = design_opt::optimise(&design, &settings, &progress, &cancel);
                if matches!(r, Err(design_opt::OptimiseError::Cancelled)) {
                    return;
                }
                let _ = tx.send(Msg::Done(run, rev, Box::new(r.map_err(|e| e.to_string()))));
                repaint();
            });
        if let Err(e) = spawned {
            self.status = OptStatus::Failed(format!("could not start the worker: {e}"));
        }
    }

    /// Cancels the search in progress.
    pub fn cancel(&mut self) {
        if let Some(c) = self.cancel.take() {
            c.store(true, Ordering::Relaxed);
            if self.running() {
                self.status = OptStatus::Cancelled;
            }
        }
    }

    /// Whether a search is in progress.
    pub fn running(&self) -> bool {
        matches!(self.status, OptStatus::Running { .. })
    }

    /// Drains the messages; returns the outcome that arrived for design revision
    /// `current`, if one did (an outcome for another revision is dropped).
    pub fn poll(&mut self, current: u64) -> Option<Outcome> {
        let mut out = None;
        while let Ok(msg) = self.rx.try_recv() {
            match msg {
                Msg::Progress(run, iteration, best) if run == self.run && self.running() => {
                    self.convergence.push(best);
                    self.status = OptStatus::Running { iteration, best };
                }
                Msg::Done(run, rev, r) if run == self.run => {
                    self.cancel = None;
                    match *r {
                        Ok(o) if rev == current => {
                            self.status = OptStatus::Done;
                            self.result = Some((rev, o.clone()));
                            out = Some(o);
                        }
                        Ok(_) => {
                            self.dropped += 1;
                            self.status = OptStatus::Idle;
                        }
                        Err(e) => self.status = OptStatus::Failed(e),
                    }
                }
                _ => {}
            }
        }
        out
    }
}
