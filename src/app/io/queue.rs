//! The file requests and the one task that carries them out, one at a time, in the order
//! they were made.

use super::carry::carry_out;
use super::request::{Done, Op, Read, Wrote};
use crate::app::jobs::{Notify, Outcome};
use crate::app::task::{AnyTask, Status, Task};
use std::collections::VecDeque;
use std::path::Path;

/// The file requests and the one job that carries them out.
pub struct FileJobs {
    task: Task<(), (), Done>,
    queue: VecDeque<Op>,
    /// Requests made and not yet reported.
    open: usize,
    /// Requests whose thread could not be started, reported at the next poll.
    failed: Vec<Done>,
    /// The request in flight, as a failure to report if its run panics.
    current: Option<Done>,
}

impl Default for FileJobs {
    fn default() -> Self {
        Self {
            task: Task::new("files", "the file job"),
            queue: VecDeque::new(),
            open: 0,
            failed: Vec::new(),
            current: None,
        }
    }
}

impl FileJobs {
    /// The state's tasks are followed every frame; the file queue is drained by the window
    /// instead ([`Self::poll`]), which takes what each request gave.
    pub fn follow(&mut self, _: &()) -> bool {
        false
    }

    /// Reads `path` for `what`.
    pub fn read(&mut self, path: &Path, what: Read) {
        self.push(Op::Read(path.to_path_buf(), what));
    }

    /// Writes `bytes` at `path` atomically (a failed write leaves the old file as it was).
    pub fn write(&mut self, path: &Path, what: Wrote, bytes: Vec<u8>) {
        self.write_with(path, what, move || Ok(bytes));
    }

    /// [`Self::write`] of bytes made on the worker (an encoding that takes a while).
    pub fn write_with(
        &mut self,
        path: &Path,
        what: Wrote,
        bytes: impl FnOnce() -> Result<Vec<u8>, String> + Send + 'static,
    ) {
        self.push(Op::Write(path.to_path_buf(), what, Box::new(bytes)));
    }

    fn push(&mut self, op: Op) {
        self.open += 1;
        self.queue.push_back(op);
        self.next();
    }

    /// Whether a request is waiting or being carried out.
    pub fn busy(&self) -> bool {
        self.open > 0
    }

    /// Starts the next request if none is in flight.
    fn next(&mut self) {
        if self.task.running() {
            return;
        }
        let Some(op) = self.queue.pop_front() else {
            return;
        };
        let failure = match &op {
            Op::Read(path, what) => Done::Read {
                path: path.clone(),
                what: what.clone(),
                result: Err(String::new()),
            },
            Op::Write(path, what, _) => Done::Wrote {
                path: path.clone(),
                what: what.clone(),
                result: Err(String::new()),
            },
        };
        self.current = Some(failure.clone());
        self.task
            .start((), (), move |_| Outcome::Done(carry_out(op)));
        if let Status::Failed(e) = &self.task.status {
            self.current = None;
            // No thread: the request is reported failed, nothing read or written.
            self.failed.push(with_error(failure, e.clone()));
            self.task.status = Status::Idle;
        }
    }

    /// What finished since the last poll, in the order asked.
    pub fn poll(&mut self) -> Vec<Done> {
        self.open -= self.failed.len();
        let mut out: Vec<Done> = std::mem::take(&mut self.failed);
        let was_failed = matches!(self.task.status, Status::Failed(_));
        if self.task.follow(&()) {
            self.open = self.open.saturating_sub(1);
            self.current = None;
            out.extend(self.task.take(&()));
        }
        match &self.task.status {
            // A request whose run panicked is reported failed with what it said (the queue
            // goes on).
            Status::Failed(e) if !was_failed => {
                self.open = self.open.saturating_sub(1);
                let e = e.clone();
                out.extend(self.current.take().map(|d| with_error(d, e)));
            }
            Status::Cancelled(()) | Status::Stale => {
                self.open = self.open.saturating_sub(1);
                self.current = None;
                self.task.status = Status::Idle;
            }
            _ => {}
        }
        self.next();
        if !self.failed.is_empty() {
            out.extend(self.poll());
        }
        out
    }

    /// Waits (at most `limit`) until every request is carried out, and gives what finished.
    pub fn wait(&mut self, limit: std::time::Duration) -> Vec<Done> {
        let start = std::time::Instant::now();
        let mut out = self.poll();
        while self.busy() && start.elapsed() < limit {
            std::thread::sleep(std::time::Duration::from_millis(1));
            out.extend(self.poll());
        }
        out
    }
}

/// A request's report with `e` as its error.
fn with_error(d: Done, e: String) -> Done {
    match d {
        Done::Read { path, what, .. } => Done::Read {
            path,
            what,
            result: Err(e),
        },
        Done::Wrote { path, what, .. } => Done::Wrote {
            path,
            what,
            result: Err(e),
        },
    }
}

impl AnyTask for FileJobs {
    fn what(&self) -> &'static str {
        self.task.what()
    }

    /// A failed request is reported with the request (the status bar has it from there).
    fn failure(&self) -> Option<String> {
        None
    }

    fn busy(&self) -> bool {
        self.busy()
    }

    fn stop(&mut self) {}

    fn set_notify(&mut self, notify: Option<Notify>) {
        self.task.set_notify(notify);
    }
}
