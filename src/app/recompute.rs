//! Design edits (and a compared design) recomputed off the UI thread, latest request wins
//! ([`Job::request`]): a request that arrives while a computation runs replaces any request
//! still waiting, so a slider drag costs one computation at a time, not one per step; a
//! result for a design revision that is no longer current is dropped, never shown; the UI
//! thread only ever posts a request and drains a channel.

use super::derived::Analysis;
use super::jobs::{Job, Notify, Outcome, Update};
use crate::analysis::compare::Comparison;
use crate::analysis::workspace::TaskGrid;
use crate::design::Design;

/// The UI side of a latest-wins computation of `R` from a job `J`, stamped with the
/// revision it is for.
pub struct Latest<J, R> {
    job: Job<u64, (), Box<R>>,
    compute: fn(&J) -> R,
    /// Results that arrived for a revision that was no longer current (dropped).
    pub dropped: usize,
    /// Why the last computation failed (a panic), until one succeeds.
    failed: Option<String>,
}

/// A design's analysis (under the review's correlation) after an edit of either.
pub type Recompute = Latest<(Design, crate::analysis::correlation::Correlation), Analysis>;

/// A compared design B's analyses, with design A's ring grid (the ratio map's nodes) and the
/// correlation A's analyses are under.
pub type CompareWorker =
    Latest<(Design, TaskGrid, crate::analysis::correlation::Correlation), Comparison>;

impl Default for Recompute {
    fn default() -> Self {
        Latest::new("design", |(d, c)| Analysis::with(d, c))
    }
}

impl Default for CompareWorker {
    fn default() -> Self {
        Latest::new("compare", |(b, grid, c)| Comparison::new_with(b, *grid, c))
    }
}

impl<J: Send + 'static, R: Send + 'static> Latest<J, R> {
    /// A computation with `compute` on threads named after `name`.
    pub fn new(name: &'static str, compute: fn(&J) -> R) -> Self {
        Self {
            job: Job::new(name),
            compute,
            dropped: 0,
            failed: None,
        }
    }

    /// Sets what the worker calls after each result (e.g. a repaint request).
    pub fn set_notify(&mut self, notify: Notify) {
        self.job.set_notify(Some(notify));
    }

    /// What the worker calls after each result, if set.
    pub fn notify(&self) -> Option<Notify> {
        self.job.notify()
    }

    /// Asks for the result of `job` at revision `rev`, replacing any request not yet
    /// taken. Returns at once.
    pub fn request(&mut self, rev: u64, job: J) {
        let compute = self.compute;
        self.job
            .request(rev, move |_| Outcome::Done(Box::new(compute(&job))));
    }

    /// Drains the results without blocking; returns the result for `current` if it came,
    /// dropping (and counting) every result for another revision.
    pub fn poll(&mut self, current: u64) -> Option<Box<R>> {
        let mut out = None;
        for u in self.job.poll(&current) {
            match u {
                Update::Done(r) => {
                    out = Some(r);
                    self.failed = None;
                }
                // A computation that panicked: said, not waited for forever.
                Update::Failed(e) => self.failed = Some(e),
                _ => {}
            }
        }
        self.dropped = self.job.dropped;
        out
    }

    /// Why the last computation failed (it panicked), if it did.
    pub fn failure(&self) -> Option<&str> {
        self.failed.as_deref()
    }

    /// A result as the worker would send it (tests of the stale-result rule).
    #[doc(hidden)]
    pub fn inject(&self, rev: u64, result: R) {
        self.job.inject(rev, Box::new(result));
    }
}
