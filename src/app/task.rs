//! The one task type of the app: every background job (the GA, Monte Carlo, design B's
//! analyses, the design search, the calibration, the report and workbook, the interference
//! sweep, a design's analysis, start-up loading, file reads and writes) is a [`Task`].
//!
//! A task is started with the key of its inputs (a content hash of the design, σ and
//! settings …, `()` for one that belongs to no document state), a first progress and its
//! work, a closure run on its own thread ([`super::jobs::Job`]: run ids, cancel, latest
//! wins, a caught panic, the repaint notice). Its holder follows it once a frame with the
//! key the document has now ([`Task::follow`]):
//!
//! - a result is kept under the key it was computed for (the last few: an undo that brings
//!   the inputs back brings the result back) and shown only while that key is current
//!   ([`Task::result_for`]); one that arrives for another key is counted as dropped;
//! - a task made with [`Task::cancelling_stale`] cancels a run whose key is no longer
//!   current (its result would not be shown);
//! - a run that fails or panics ends as [`Status::Failed`], which [`AnyTask::failure`]
//!   words for the status bar ("the GA: panicked: …"), and the task takes the next run.

use super::jobs::{Ctx, Job, Notify, Outcome, Update};

/// Where a task is.
#[derive(Debug, Clone, PartialEq)]
pub enum Status<P> {
    Idle,
    /// Running, with its latest progress.
    Running(P),
    /// Cancelled, at the progress it had reached.
    Cancelled(P),
    /// The last run finished for the inputs of its key.
    Done,
    /// The last run finished for inputs that had changed meanwhile: kept under its key (an
    /// undo shows it again), not shown now.
    Stale,
    Failed(String),
}

/// What every task answers, whatever its key, progress and result (the status bar, the
/// repaint notice, closing the app).
pub trait AnyTask {
    /// Its name in messages ("the GA").
    fn what(&self) -> &'static str;
    /// "the GA: …" when its last run failed.
    fn failure(&self) -> Option<String>;
    /// Whether a run is in flight.
    fn busy(&self) -> bool;
    /// Stops the run in flight.
    fn stop(&mut self);
    /// Sets the repaint notice.
    fn set_notify(&mut self, notify: Option<Notify>);
}

/// A background task: key `K` (what a run is computed for), progress `P`, result `R`.
pub struct Task<K, P, R> {
    job: Job<K, P, R>,
    what: &'static str,
    pub status: Status<P>,
    /// Every progress of the run in flight (or the last one): a convergence curve.
    pub trace: Vec<P>,
    /// The key of the newest run started.
    started: Option<K>,
    /// Finished results by key, the newest last.
    results: Vec<(K, R)>,
    keep: usize,
    cancel_stale: bool,
    /// A result arrived for the current key since [`Self::take_arrived`].
    arrived: bool,
    /// The first progress of the request waiting ([`Self::request`]).
    first: Option<P>,
    /// Results that arrived for a key that was no longer current.
    pub dropped: usize,
    /// Why the last run that failed failed, until a run succeeds (the status may already
    /// be the next run's).
    failed: Option<String>,
}

impl<K, P, R> Task<K, P, R>
where
    K: PartialEq + Clone + Send + 'static,
    P: Clone + Send + 'static,
    R: Send + 'static,
{
    /// A task whose threads are named `fullcircle-{name}` and whose messages call it
    /// `what`; it keeps the last result.
    pub fn new(name: &'static str, what: &'static str) -> Self {
        Self {
            job: Job::new(name),
            what,
            status: Status::Idle,
            trace: Vec::new(),
            started: None,
            results: Vec::new(),
            keep: 1,
            cancel_stale: false,
            arrived: false,
            first: None,
            dropped: 0,
            failed: None,
        }
    }

    /// Keeps the last `n` results, each under its key.
    pub fn keeping(mut self, n: usize) -> Self {
        self.keep = n.max(1);
        self
    }

    /// A run whose key is no longer current is cancelled when the task is followed.
    pub fn cancelling_stale(mut self) -> Self {
        self.cancel_stale = true;
        self
    }

    /// The repaint notice, if set.
    pub fn notify(&self) -> Option<Notify> {
        self.job.notify()
    }

    /// Starts `work` for `key` (cancelling the run in flight), at progress `first`.
    pub fn start(
        &mut self,
        key: K,
        first: P,
        work: impl FnOnce(&Ctx<K, P, R>) -> Outcome<R> + Send + 'static,
    ) {
        self.trace.clear();
        self.started = Some(key.clone());
        self.status = Status::Running(first);
        if let Err(e) = self.job.start(key, work) {
            self.failed = Some(e.clone());
            self.status = Status::Failed(e);
        }
    }

    /// Latest wins: starts `work` for `key` now if no run is in flight, else keeps it to
    /// start when the run in flight ends (replacing a request still waiting).
    pub fn request(
        &mut self,
        key: K,
        first: P,
        work: impl FnOnce(&Ctx<K, P, R>) -> Outcome<R> + Send + 'static,
    ) {
        self.started = Some(key.clone());
        self.first = Some(first.clone());
        // Back to the key of the run in flight (an undo while it computes): that run's
        // result is the one wanted, and nothing more.
        if self.job.flying() == Some(&key) {
            self.job.forget_waiting();
            return;
        }
        self.status = Status::Running(first);
        self.job.request(key, work);
    }

    /// Asks the run in flight to stop; whether one was in flight.
    pub fn cancel(&mut self) -> bool {
        let was = self.job.cancel();
        if was && let Status::Running(p) = &self.status {
            self.status = Status::Cancelled(p.clone());
        }
        was
    }

    /// Whether a run is in flight.
    pub fn running(&self) -> bool {
        matches!(self.status, Status::Running(_))
    }

    /// The key of the newest run started.
    pub fn started(&self) -> Option<&K> {
        self.started.as_ref()
    }

    /// Drains the messages for the key current now: a result is kept under its key, and
    /// is the current result when that key is `current`; a run for another key is
    /// cancelled when the task cancels stale runs. Whether a result for `current` arrived.
    pub fn follow(&mut self, current: &K) -> bool {
        if self.cancel_stale && self.running() && self.started.as_ref() != Some(current) {
            self.cancel();
        }
        let mut arrived = false;
        for u in self.job.poll(current) {
            match u {
                Update::Progress(p) => {
                    if self.running() {
                        self.status = Status::Running(p.clone());
                    }
                    self.trace.push(p);
                }
                // A run cancelled is not applied, whatever it had finished.
                Update::Done(_) if matches!(self.status, Status::Cancelled(_)) => {}
                Update::Done(r) => {
                    self.failed = None;
                    self.keep_result(current.clone(), r);
                    arrived = true;
                    if !self.job.running() {
                        self.status = Status::Done;
                    }
                }
                Update::Dropped => {
                    if let Some((k, r)) = self.job.take_stale() {
                        self.keep_result(k, r);
                    }
                    if !self.job.running() {
                        self.status = Status::Stale;
                    }
                }
                Update::Cancelled => {
                    if let Status::Running(p) = &self.status {
                        self.status = Status::Cancelled(p.clone());
                    }
                }
                Update::Failed(e) => {
                    self.failed = Some(e.clone());
                    self.status = Status::Failed(e);
                }
            }
        }
        // A request that was waiting has started.
        if self.job.running()
            && !self.running()
            && let Some(p) = self.first.clone()
        {
            self.status = Status::Running(p);
        }
        self.dropped = self.job.dropped;
        self.arrived |= arrived;
        arrived
    }

    fn keep_result(&mut self, key: K, r: R) {
        self.results.retain(|(k, _)| *k != key);
        self.results.push((key, r));
        if self.results.len() > self.keep {
            self.results.remove(0);
        }
    }

    /// Whether a result for the current key arrived since the last call (and forgets it).
    pub fn take_arrived(&mut self) -> bool {
        std::mem::take(&mut self.arrived)
    }

    /// The result computed for `key`, if one is kept.
    pub fn result_for(&self, key: &K) -> Option<&R> {
        self.results
            .iter()
            .rev()
            .find(|(k, _)| k == key)
            .map(|(_, r)| r)
    }

    /// The newest result kept, with its key.
    pub fn latest(&self) -> Option<&(K, R)> {
        self.results.last()
    }

    /// Keeps `result` as computed for `key` (one computed elsewhere: the first analysis).
    pub fn insert(&mut self, key: K, result: R) {
        self.keep_result(key, result);
    }

    /// Takes the result kept for `key` out of the task.
    pub fn take(&mut self, key: &K) -> Option<R> {
        let i = self.results.iter().position(|(k, _)| k == key)?;
        Some(self.results.remove(i).1)
    }

    /// Forgets every result kept.
    pub fn clear(&mut self) {
        self.results.clear();
    }

    /// A result as the run's thread would send it for `key` (tests of the stale rule).
    #[doc(hidden)]
    pub fn inject(&self, key: K, result: R) {
        self.job.inject(key, result);
    }
}

impl<K, P, R> AnyTask for Task<K, P, R>
where
    K: PartialEq + Clone + Send + 'static,
    P: Clone + Send + 'static,
    R: Send + 'static,
{
    fn what(&self) -> &'static str {
        self.what
    }

    fn failure(&self) -> Option<String> {
        self.failed.as_ref().map(|e| format!("{}: {e}", self.what))
    }

    fn busy(&self) -> bool {
        self.running()
    }

    fn stop(&mut self) {
        self.cancel();
    }

    fn set_notify(&mut self, notify: Option<Notify>) {
        self.job.set_notify(notify);
    }
}

/// A task's work: what runs on its thread (the function each task's module gives).
pub trait Run<K, P, R>: FnOnce(&Ctx<K, P, R>) -> Outcome<R> + Send + 'static {}

impl<K, P, R, F: FnOnce(&Ctx<K, P, R>) -> Outcome<R> + Send + 'static> Run<K, P, R> for F {}
