//! "Optimise dimensions…" in the Design panel: the design search (docs/model.md §11) on its
//! own thread with progress, a live convergence curve and cancel; a result for a design that
//! has since changed is dropped. The result opens as design B in Compare, from where it can
//! be applied (an undoable design edit) or saved.

use super::jobs::Job;
use super::jobs::Outcome::{Cancelled, Done, Failed};
use super::jobs::Update;
use crate::analysis::design_opt::{self, Outcome, Settings};
use crate::design::Design;
use std::sync::Arc;

/// Where a search is.
#[derive(Debug, Clone, PartialEq)]
pub enum OptStatus {
    Idle,
    Running { iteration: usize, best: f64 },
    Cancelled,
    Done,
    Failed(String),
}

/// The UI side of the design search (a [`Job`] stamped with the design revision it
/// started from).
pub struct OptWorker {
    job: Job<u64, (usize, f64), Box<Outcome>>,
    pub status: OptStatus,
    /// Best cost per iteration of the current run.
    pub convergence: Vec<f64>,
    /// The last finished run's outcome, with the design revision it started from.
    pub result: Option<(u64, Outcome)>,
    /// Results dropped because the design changed while they were computed.
    pub dropped: usize,
    /// What the run in flight (or the last one) started from: its settings (what its
    /// `[optimisation]` record says, whatever the panel's fields say by the time it ends)
    /// and design B then (a result never replaces a B opened meanwhile).
    pub started: Option<(Settings, Option<crate::review::Compare>)>,
}

impl Default for OptWorker {
    fn default() -> Self {
        Self {
            job: Job::new("optimise"),
            status: OptStatus::Idle,
            convergence: Vec::new(),
            result: None,
            dropped: 0,
            started: None,
        }
    }
}

impl OptWorker {
    /// Starts a search from `design` (revision `rev`, design B `compare`), cancelling any
    /// search in progress.
    pub fn start(
        &mut self,
        design: Design,
        rev: u64,
        settings: Settings,
        compare: Option<crate::review::Compare>,
        repaint: impl Fn() + Send + Sync + 'static,
    ) {
        self.started = Some((settings.clone(), compare));
        self.job.set_notify(Some(Arc::new(repaint)));
        self.convergence.clear();
        self.status = OptStatus::Running {
            iteration: 0,
            best: f64::NAN,
        };
        let started = self.job.start(rev, move |ctx| {
            let progress = |it: usize, best: f64| ctx.progress((it, best));
            match design_opt::optimise(&design, &settings, &progress, ctx.cancel_flag()) {
                Ok(o) => Done(Box::new(o)),
                Err(design_opt::OptimiseError::Cancelled) => Cancelled,
                Err(e) => Failed(e.to_string()),
            }
        });
        if let Err(e) = started {
            self.status = OptStatus::Failed(e);
        }
    }

    /// Cancels the search in progress.
    pub fn cancel(&mut self) {
        if self.job.cancel() && self.running() {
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
        for u in self.job.poll(&current) {
            match u {
                Update::Progress((iteration, best)) if self.running() => {
                    self.convergence.push(best);
                    self.status = OptStatus::Running { iteration, best };
                }
                Update::Done(o) => {
                    self.status = OptStatus::Done;
                    self.result = Some((current, (*o).clone()));
                    out = Some(*o);
                }
                Update::Dropped => self.status = OptStatus::Idle,
                Update::Cancelled => self.status = OptStatus::Cancelled,
                Update::Failed(e) => self.status = OptStatus::Failed(e),
                Update::Progress(_) => {}
            }
        }
        self.dropped = self.job.dropped;
        out
    }
}

impl super::jobs::DesignBound for OptWorker {
    /// A run for the design before is cancelled (its result would be dropped).
    fn design_changed(&mut self, _rev: u64) {
        self.cancel();
    }
}
