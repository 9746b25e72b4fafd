//! Design edits (and a compared design) recomputed off the UI thread, with the GA worker's
//! discipline: one worker thread takes the latest request (a request that arrives while it computes replaces any
//! request still waiting, so a slider drag costs one computation at a time, not one per
//! step); a result for a design revision that is no longer current is dropped, never shown;
//! the UI thread only ever posts a request and drains a channel.

use super::state::Analysis;
use crate::analysis::compare::Comparison;
use crate::analysis::workspace::TaskGrid;
use crate::design::Design;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Condvar, Mutex};

/// What the UI thread posts and the worker takes.
struct Slot<J> {
    request: Option<(u64, J)>,
    /// Called by the worker after it sent a result (the app asks egui to repaint).
    notify: Option<Arc<dyn Fn() + Send + Sync>>,
    shutdown: bool,
}

type Shared<J> = Arc<(Mutex<Slot<J>>, Condvar)>;

/// The UI side of a latest-wins computation of `R` from a job `J`.
pub struct Latest<J, R> {
    shared: Shared<J>,
    tx: Sender<(u64, Box<R>)>,
    rx: Receiver<(u64, Box<R>)>,
    started: bool,
    compute: fn(&J) -> R,
    /// Results that arrived for a revision that was no longer current (dropped).
    pub dropped: usize,
}

/// A design's analysis after an edit.
pub type Recompute = Latest<Design, Analysis>;

/// A compared design B's analyses, with design A's ring grid (the ratio map's nodes).
pub type CompareWorker = Latest<(Design, TaskGrid), Comparison>;

impl Default for Recompute {
    fn default() -> Self {
        Latest::new(Analysis::new)
    }
}

impl Default for CompareWorker {
    fn default() -> Self {
        Latest::new(|(b, grid)| Comparison::new(b, *grid))
    }
}

impl<J: Send + 'static, R: Send + 'static> Latest<J, R> {
    /// A worker (started at the first request) that computes with `compute`.
    pub fn new(compute: fn(&J) -> R) -> Self {
        let (tx, rx) = channel();
        Self {
            shared: Arc::new((
                Mutex::new(Slot {
                    request: None,
                    notify: None,
                    shutdown: false,
                }),
                Condvar::new(),
            )),
            tx,
            rx,
            started: false,
            compute,
            dropped: 0,
        }
    }
}

impl<J, R> Drop for Latest<J, R> {
    fn drop(&mut self) {
        let (lock, cv) = &*self.shared;
        if let Ok(mut slot) = lock.lock() {
            slot.shutdown = true;
        }
        cv.notify_all();
    }
}

impl<J: Send + 'static, R: Send + 'static> Latest<J, R> {
    /// Sets what the worker calls after each result (e.g. a repaint request).
    pub fn set_notify(&mut self, notify: Arc<dyn Fn() + Send + Sync>) {
        let (lock, _) = &*self.shared;
        if let Ok(mut slot) = lock.lock() {
            slot.notify = Some(notify);
        }
    }

    /// What the worker calls after each result, if set.
    pub fn notify(&self) -> Option<Arc<dyn Fn() + Send + Sync>> {
        let (lock, _) = &*self.shared;
        lock.lock().ok().and_then(|s| s.notify.clone())
    }

    /// Asks for the result of `job` at revision `rev`, replacing any request not yet
    /// taken. Returns at once.
    pub fn request(&mut self, rev: u64, job: J) {
        if !self.started {
            self.start();
        }
        let (lock, cv) = &*self.shared;
        if let Ok(mut slot) = lock.lock() {
            slot.request = Some((rev, job));
        }
        cv.notify_one();
    }

    fn start(&mut self) {
        let shared = self.shared.clone();
        let tx = self.tx.clone();
        let compute = self.compute;
        let spawned = std::thread::Builder::new()
            .name("fullcircle-design".into())
            .spawn(move || worker(shared, tx, compute));
        self.started = spawned.is_ok();
    }

    /// Drains the results without blocking; returns the analysis for `current` if it came,
    /// dropping (and counting) every result for another revision.
    pub fn poll(&mut self, current: u64) -> Option<Box<R>> {
        let mut out = None;
        while let Ok((rev, analysis)) = self.rx.try_recv() {
            if rev == current {
                out = Some(analysis);
            } else {
                self.dropped += 1;
            }
        }
        out
    }

    /// A result as the worker would send it (tests of the stale-result rule).
    #[doc(hidden)]
    pub fn inject(&self, rev: u64, result: R) {
        let _ = self.tx.send((rev, Box::new(result)));
    }
}

fn worker<J, R>(shared: Shared<J>, tx: Sender<(u64, Box<R>)>, compute: fn(&J) -> R) {
    let (lock, cv) = &*shared;
    loop {
        let (job, notify) = {
            let Ok(mut slot) = lock.lock() else { return };
            while slot.request.is_none() && !slot.shutdown {
                slot = match cv.wait(slot) {
                    Ok(s) => s,
                    Err(_) => return,
                };
            }
            if slot.shutdown {
                return;
            }
            (slot.request.take(), slot.notify.clone())
        };
        let Some((rev, job)) = job else { continue };
        let result = compute(&job);
        if tx.send((rev, Box::new(result))).is_err() {
            return;
        }
        if let Some(n) = notify {
            n();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    fn design(l1: f64) -> Design {
        let mut d = Design::default();
        d.chain12.active_length = l1;
        d
    }

    #[test]
    fn the_latest_request_wins_and_stale_results_are_dropped() {
        let mut r = Recompute::default();
        for (rev, l1) in [(1, 321.0), (2, 322.0), (3, 323.0), (4, 324.0)] {
            r.request(rev, design(l1));
        }
        // A result for revision 2 arriving late is not the current one.
        r.inject(2, Analysis::new(&design(322.0)));
        let t0 = Instant::now();
        let got = loop {
            if let Some(a) = r.poll(4) {
                break a;
            }
            assert!(t0.elapsed() < Duration::from_secs(120));
            std::thread::sleep(Duration::from_millis(2));
        };
        assert!(r.dropped >= 1, "the stale result was dropped");
        // The result is revision 4's design, computed here independently.
        let truth = Analysis::new(&design(324.0));
        assert_eq!(got.indices, truth.indices);
        assert_eq!(got.problem, truth.problem);
        // Nothing more for revision 4 is pending: the worker took the latest request, not
        // all four (requests 1–3 were replaced before or while it computed).
        std::thread::sleep(Duration::from_millis(200));
        assert!(r.poll(4).is_none());
    }
}
