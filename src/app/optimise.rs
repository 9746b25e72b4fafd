//! "Optimise dimensions…" in the Design panel: the design search (docs/model.md §11) on its
//! own thread with progress, a live convergence curve and cancel; a result for a design that
//! has since changed is dropped. The result opens as design B in Compare, from where it can
//! be applied (an undoable design edit) or saved.

use super::runs::Runs;
use crate::analysis::design_opt::{self, Outcome, Settings};
use crate::design::Design;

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
    Progress(usize, f64),
    /// The design revision the search started from, and its outcome.
    Done(u64, Box<Result<Outcome, String>>),
}

/// The UI side of the design search.
pub struct OptWorker {
    runs: Runs<Msg>,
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
        Self {
            runs: Runs::default(),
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
        let (tx, cancel) = self.runs.begin();
        self.convergence.clear();
        self.status = OptStatus::Running {
            iteration: 0,
            best: f64::NAN,
        };
        let spawned = std::thread::Builder::new()
            .name("fullcircle-optimise".into())
            .spawn(move || {
                let progress = |it: usize, best: f64| {
                    tx.send(Msg::Progress(it, best));
                    repaint();
                };
                let r = design_opt::optimise(&design, &settings, &progress, &cancel);
                if matches!(r, Err(design_opt::OptimiseError::Cancelled)) {
                    return;
                }
                tx.send(Msg::Done(rev, Box::new(r.map_err(|e| e.to_string()))));
                repaint();
            });
        if let Err(e) = spawned {
            self.status = OptStatus::Failed(format!("could not start the worker: {e}"));
        }
    }

    /// Cancels the search in progress.
    pub fn cancel(&mut self) {
        if self.runs.cancel() && self.running() {
            self.status = OptStatus::Cancelled;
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
        for msg in self.runs.drain() {
            match msg {
                Msg::Progress(iteration, best) if self.running() => {
                    self.convergence.push(best);
                    self.status = OptStatus::Running { iteration, best };
                }
                Msg::Done(rev, r) => {
                    self.runs.finished();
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
