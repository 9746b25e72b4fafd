//! What every worker of the app shares: the number of the current run, its cancel flag and
//! the channel its thread reports on. Starting a run cancels the one before, and messages of
//! earlier runs are dropped when drained, so a late message never overwrites a newer state.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

/// The UI side of a worker's runs, carrying messages `M`.
pub struct Runs<M> {
    run: u64,
    cancel: Option<Arc<AtomicBool>>,
    tx: Sender<(u64, M)>,
    rx: Receiver<(u64, M)>,
}

impl<M> Default for Runs<M> {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self {
            run: 0,
            cancel: None,
            tx,
            rx,
        }
    }
}

/// What a run's thread reports with.
pub struct Reporter<M> {
    run: u64,
    tx: Sender<(u64, M)>,
}

impl<M> Reporter<M> {
    /// Sends a message of this run (ignored once the UI side is gone).
    pub fn send(&self, msg: M) {
        let _ = self.tx.send((self.run, msg));
    }
}

impl<M> Runs<M> {
    /// Cancels the run in progress and begins a new one: its reporter and cancel flag, for
    /// its thread.
    pub fn begin(&mut self) -> (Reporter<M>, Arc<AtomicBool>) {
        self.cancel();
        self.run += 1;
        let cancel = Arc::new(AtomicBool::new(false));
        self.cancel = Some(cancel.clone());
        (
            Reporter {
                run: self.run,
                tx: self.tx.clone(),
            },
            cancel,
        )
    }

    /// Asks the run in progress to stop; whether there was one.
    pub fn cancel(&mut self) -> bool {
        match self.cancel.take() {
            Some(c) => {
                c.store(true, Ordering::Relaxed);
                true
            }
            None => false,
        }
    }

    /// The current run has finished (there is nothing left to cancel).
    pub fn finished(&mut self) {
        self.cancel = None;
    }

    /// The current run's messages so far, in order (earlier runs' are dropped).
    pub fn drain(&mut self) -> Vec<M> {
        let mut out = Vec::new();
        while let Ok((run, msg)) = self.rx.try_recv() {
            if run == self.run {
                out.push(msg);
            }
        }
        out
    }

    /// A message as the current run's thread would send it (tests).
    pub fn inject(&self, msg: M) {
        let _ = self.tx.send((self.run, msg));
    }
}
