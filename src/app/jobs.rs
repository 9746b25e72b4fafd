//! One background job for every long task of the app (the GA, Monte Carlo, a compared
//! design's analyses, a calibration, the design search, the report, a design's recompute):
//! an input moved to its own thread, progress, a cancel flag, a run id, a result, the stale
//! rule and a repaint notice — one mechanism, so every task behaves alike.
//!
//! - **Run id.** Starting a run cancels the one before; messages of earlier runs are dropped
//!   when drained, so a late message never overwrites a newer state.
//! - **Stale rule.** Each run is stamped with what it was computed for (the design revision,
//!   or a key such as a Monte Carlo run's σ and settings); a result whose stamp is not the
//!   caller's current one is dropped and counted, never shown.
//! - **Latest wins.** A task that cannot stop part-way (a design's analysis) is started with
//!   [`Job::request`]: while a run is in flight the newest request waits (replacing any
//!   older waiting one) and starts when the run ends, so a slider drag costs one
//!   computation at a time.
//! - **Repaint.** The worker calls the job's notice after every message (the app asks egui
//!   for a frame), so the UI thread only ever drains a channel.
//!
//! A run is a closure `FnOnce(&Ctx<S, P, R>) -> Outcome<R>`. The app holds every job through
//! the one task type ([`super::task::Task`]), which adds the status, the results kept by
//! their key and the stale rule's bookkeeping.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome<R> {
    Done(R),
    Cancelled,
    Failed(String),
}

/// What the UI side learns from a poll, for the current run only.
#[derive(Debug, Clone, PartialEq)]
pub enum Update<P, R> {
    Progress(P),
    /// The run finished for the stamp the caller has now.
    Done(R),
    /// The run finished for another stamp: dropped (and counted).
    Dropped,
    Cancelled,
    Failed(String),
}

enum Event<S, P, R> {
    Progress(P),
    Finished(S, Outcome<R>),
}

/// The repaint notice.
pub type Notify = Arc<dyn Fn() + Send + Sync>;

/// What a run's thread reports with and checks.
pub struct Ctx<S, P, R> {
    run: u64,
    tx: Sender<(u64, Event<S, P, R>)>,
    cancel: Arc<AtomicBool>,
    notify: Option<Notify>,
}

impl<S, P, R> Ctx<S, P, R> {
    /// Reports progress (ignored once the UI side is gone or a newer run started).
    pub fn progress(&self, p: P) {
        let _ = self.tx.send((self.run, Event::Progress(p)));
        self.repaint();
    }

    /// Whether the run was asked to stop.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// The cancel flag, for library calls that take one.
    pub fn cancel_flag(&self) -> &AtomicBool {
        &self.cancel
    }

    fn repaint(&self) {
        if let Some(n) = &self.notify {
            n();
        }
    }
}

type Work<S, P, R> = Box<dyn FnOnce(&Ctx<S, P, R>) -> Outcome<R> + Send>;

/// The UI side of one kind of background task: stamp `S` (what a run is for), progress
/// `P`, result `R`.
pub struct Job<S, P, R> {
    name: &'static str,
    run: u64,
    cancel: Option<Arc<AtomicBool>>,
    tx: Sender<(u64, Event<S, P, R>)>,
    rx: Receiver<(u64, Event<S, P, R>)>,
    notify: Option<Notify>,
    /// A request waiting for the run in flight to end ([`Self::request`]).
    waiting: Option<(S, Work<S, P, R>)>,
    /// A thread that could not be started, reported at the next poll.
    failed: Option<String>,
    /// Results that arrived for a stamp that was no longer current (dropped).
    pub dropped: usize,
    /// The last of them with its stamp, for a holder that keeps results by what they were
    /// computed for ([`Self::take_stale`]).
    stale: Option<(S, R)>,
    /// The stamp of the run in flight.
    flying: Option<S>,
}

impl<S: PartialEq + Clone + Send + 'static, P: Send + 'static, R: Send + 'static> Job<S, P, R> {
    /// A job whose threads are named `fullcircle-{name}`.
    pub fn new(name: &'static str) -> Self {
        let (tx, rx) = channel();
        Self {
            name,
            run: 0,
            cancel: None,
            tx,
            rx,
            notify: None,
            waiting: None,
            failed: None,
            dropped: 0,
            stale: None,
            flying: None,
        }
    }

    /// Sets the repaint notice the worker calls after every message.
    pub fn set_notify(&mut self, notify: Option<Notify>) {
        self.notify = notify;
    }

    /// The repaint notice, if set.
    pub fn notify(&self) -> Option<Notify> {
        self.notify.clone()
    }

    /// Starts `work` for `stamp` on its own thread, cancelling the run in progress (whose
    /// messages are dropped from now on). An error says the thread could not be started.
    pub fn start(
        &mut self,
        stamp: S,
        work: impl FnOnce(&Ctx<S, P, R>) -> Outcome<R> + Send + 'static,
    ) -> Result<(), String> {
        self.waiting = None;
        self.launch(stamp, Box::new(work))
    }

    /// Latest wins: starts `work` for `stamp` now if nothing is in flight, else keeps it
    /// (replacing any request still waiting) to start when the run in flight ends. The run
    /// in flight is not cancelled; its result is dropped by the stale rule if its stamp is
    /// no longer current.
    pub fn request(
        &mut self,
        stamp: S,
        work: impl FnOnce(&Ctx<S, P, R>) -> Outcome<R> + Send + 'static,
    ) {
        if self.running() {
            self.waiting = Some((stamp, Box::new(work)));
        } else if let Err(e) = self.launch(stamp, Box::new(work)) {
            self.failed = Some(e);
        }
    }

    fn launch(&mut self, stamp: S, work: Work<S, P, R>) -> Result<(), String> {
        self.cancel();
        self.run += 1;
        let cancel = Arc::new(AtomicBool::new(false));
        self.cancel = Some(cancel.clone());
        self.flying = Some(stamp.clone());
        let ctx = Ctx {
            run: self.run,
            tx: self.tx.clone(),
            cancel,
            notify: self.notify.clone(),
        };
        std::thread::Builder::new()
            .name(format!("fullcircle-{}", self.name))
            .spawn(move || {
                // A run that panics ends as a failure, so its holder is never left waiting
                // for it (and the message says what the panic said).
                let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&ctx)))
                    .unwrap_or_else(|p| Outcome::Failed(panic_message(p.as_ref())));
                let _ = ctx.tx.send((ctx.run, Event::Finished(stamp, outcome)));
                ctx.repaint();
            })
            .map(|_| ())
            .map_err(|e| {
                self.cancel = None;
                format!("could not start the {} worker: {e}", self.name)
            })
    }

    /// Asks the run in progress to stop (and forgets a waiting request); whether one was
    /// in progress.
    pub fn cancel(&mut self) -> bool {
        self.waiting = None;
        match self.cancel.take() {
            Some(c) => {
                c.store(true, Ordering::Relaxed);
                true
            }
            None => false,
        }
    }

    /// The stamp of the run in flight, if one is.
    pub fn flying(&self) -> Option<&S> {
        self.flying.as_ref().filter(|_| self.running())
    }

    /// Forgets the request waiting, if any (the run in flight goes on).
    pub fn forget_waiting(&mut self) {
        self.waiting = None;
    }

    /// Whether a run is in flight (started and neither finished nor cancelled).
    pub fn running(&self) -> bool {
        self.cancel.is_some()
    }

    /// Drains the current run's messages without blocking. A finished run's result is
    /// [`Update::Done`] when its stamp is `current`, else [`Update::Dropped`]; a waiting
    /// request starts once the run in flight has ended.
    pub fn poll(&mut self, current: &S) -> Vec<Update<P, R>> {
        let mut out: Vec<Update<P, R>> =
            self.failed.take().map(Update::Failed).into_iter().collect();
        while let Ok((run, event)) = self.rx.try_recv() {
            if run != self.run {
                continue;
            }
            match event {
                Event::Progress(p) => {
                    if self.running() {
                        out.push(Update::Progress(p));
                    }
                }
                Event::Finished(stamp, outcome) => {
                    self.cancel = None;
                    out.push(match outcome {
                        Outcome::Done(r) if stamp == *current => Update::Done(r),
                        Outcome::Done(r) => {
                            self.dropped += 1;
                            self.stale = Some((stamp, r));
                            Update::Dropped
                        }
                        Outcome::Cancelled => Update::Cancelled,
                        Outcome::Failed(e) => Update::Failed(e),
                    });
                }
            }
        }
        if !self.running()
            && let Some((stamp, work)) = self.waiting.take()
            && let Err(e) = self.launch(stamp, work)
        {
            out.push(Update::Failed(e));
        }
        out
    }

    /// The last result that arrived for a stamp no longer current (counted in
    /// [`Self::dropped`]), with its stamp.
    pub fn take_stale(&mut self) -> Option<(S, R)> {
        self.stale.take()
    }

    /// A result as the current run's thread would send it for `stamp` (tests of the stale
    /// rule).
    #[doc(hidden)]
    pub fn inject(&self, stamp: S, result: R) {
        let _ = self
            .tx
            .send((self.run, Event::Finished(stamp, Outcome::Done(result))));
    }
}

/// What a panic said, as a failure's message: "panicked: …".
pub fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    let what = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "no message".into());
    format!("panicked: {what}")
}

impl<S, P, R> Drop for Job<S, P, R> {
    /// A job let go (its holder replaced, the app closed) stops its run.
    fn drop(&mut self) {
        if let Some(c) = self.cancel.take() {
            c.store(true, Ordering::Relaxed);
        }
    }
}
