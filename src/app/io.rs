//! Files read and written off the UI thread: File ▸ Open, drops, Compare with…, Save and
//! Save As, the panels' loads and saves (design file, tolerance set, measurements, the
//! calibrated machine) and the exports (CSV, PNG). The UI side asks ([`FileJobs::read`],
//! [`FileJobs::write`]); one [`Job`] carries the requests out one at a time, in the order
//! they were made (a Save then an Open of the same file reads what was saved), reading
//! *and parsing* on its thread; the app applies what comes back ([`Done`]) in a frame.
//!
//! This is the only file of the app that touches the file system for the document (the
//! layering test checks it); the file dialog's folder listing and the session store are
//! the window's own.

use super::jobs::{Notify, Outcome};
use super::task::{AnyTask, Status, Task};
use crate::analysis::sensitivity::N_KINDS;
use crate::calibration::N_PARAMS;
use crate::design::Design;
use crate::review::{self, FileKind, Review, ReviewCalibration};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};

/// What a file is read for.
#[derive(Debug, Clone, PartialEq)]
pub enum Read {
    /// File ▸ Open and drops: a review replaces the document, a design or a tolerance set
    /// goes into it (by what the file holds).
    Open,
    /// A review only (the Export panel's Open).
    Review,
    /// Design B of a comparison: a design file, or a review's design.
    Compare,
    /// A dropped file: a measurements file (a CSV, or a text file whose header names the
    /// six columns) goes to calibration, else onto the Compare panel (`to_compare`) it is
    /// design B, else it is opened. The result comes back as the read it turned out to be.
    Dropped { to_compare: bool },
    /// What dropping a hovering file would do (a label).
    Describe { to_compare: bool },
    /// A measurements file for the Calibration panel: read by `layout`, or (`None`) by its
    /// header — a foreign header comes back as [`Loaded::Foreign`] for the column mapping
    /// to be checked first; with held-out poses read the same way.
    Measurements {
        layout: Option<crate::calibration::io::Layout>,
        validate: Option<PathBuf>,
    },
    /// A measurements file's header and first rows for the column mapping, starting from
    /// this layout (to change the mapping of loaded measurements): a [`Loaded::Foreign`].
    Preview(crate::calibration::io::Layout),
    /// A calibrated machine (`calibrate --out` TOML) to command through.
    Machine,
    /// A design file into the Design panel's editor.
    EditorDesign,
    /// A tolerance set (the Tolerances panel's load).
    Tolerances,
}

/// What a read gave.
#[derive(Debug, Clone)]
pub enum Loaded {
    Review(Box<Review>),
    Design(Box<Design>),
    /// For [`Read::Compare`]: the design, and whether the file is a design file (a review's
    /// design is taken inline: the review is no design file to refer to).
    CompareDesign(Box<Design>, bool),
    Tolerances([f64; N_KINDS]),
    Measurements(ReviewCalibration),
    /// A measurements file whose header does not name the contract's columns: its header
    /// and first rows, the mapping guessed from the names, and why the plain read failed.
    Foreign {
        preview: crate::calibration::io::Preview,
        guess: crate::calibration::io::Layout,
        message: String,
    },
    Machine(Box<[f64; N_PARAMS]>),
    /// For [`Read::Describe`].
    Label(String),
}

/// What a write was, for what follows it.
#[derive(Debug, Clone)]
pub enum Wrote {
    /// The review, with the document it was written from (what the saved mark compares
    /// with once the write succeeded): the app's review and the configuration shown; the
    /// write's number (what waits for it is keyed by it); whether an existing file may be
    /// replaced (a Save As onto one asks first: the write gives [`EXISTS`] back).
    Review {
        saved: Box<(Review, crate::kinematics::Configuration)>,
        id: u64,
        replace: bool,
    },
    /// The Design panel's file.
    EditorDesign,
    /// The Tolerances panel's tolerance set.
    Tolerances,
    /// The Calibration panel's calibrated machine.
    Machine,
    /// An export of the Export panel (CSV, PNG).
    Export,
}

/// A request carried out.
#[derive(Debug, Clone)]
pub enum Done {
    Read {
        path: PathBuf,
        what: Read,
        /// The message names the file (and the line and field where it has them).
        result: Result<Loaded, String>,
    },
    Wrote {
        path: PathBuf,
        what: Wrote,
        result: Result<(), String>,
    },
}

/// What a write that may not replace a file gives back when the file exists.
pub const EXISTS: &str = "the file exists";

/// The bytes of a write, made on the worker (a PNG is encoded there).
type Bytes = Box<dyn FnOnce() -> Result<Vec<u8>, String> + Send>;

enum Op {
    Read(PathBuf, Read),
    Write(PathBuf, Wrote, Bytes),
}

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

/// One request, on the worker.
fn carry_out(op: Op) -> Done {
    match op {
        Op::Read(path, what) => {
            let what = match what {
                Read::Dropped { .. } if is_measurements(&path) => Read::Measurements {
                    layout: None,
                    validate: None,
                },
                Read::Dropped {
                    to_compare: true, ..
                } => Read::Compare,
                Read::Dropped { .. } => Read::Open,
                other => other,
            };
            let result = read(&path, what.clone());
            Done::Read { path, what, result }
        }
        Op::Write(path, what, bytes) => {
            if let Wrote::Review { replace: false, .. } = what
                && std::fs::symlink_metadata(&path).is_ok()
            {
                return Done::Wrote {
                    path,
                    what,
                    result: Err(EXISTS.into()),
                };
            }
            // The error as the file system says it; the app words the message.
            let result = bytes()
                .and_then(|b| crate::files::write_atomic(&path, &b).map_err(|e| e.to_string()));
            Done::Wrote { path, what, result }
        }
    }
}

/// Reads and parses a file for `what`; a refusal names the file (and line and field).
fn read(path: &Path, what: Read) -> Result<Loaded, String> {
    let shown = path.display().to_string();
    let text = || {
        crate::files::read_text(path, crate::files::INPUT_LIMIT)
            .map_err(|e| format!("'{shown}': {e}"))
    };
    match what {
        Read::Dropped { .. } => Err(format!("'{shown}': not told what it is")),
        Read::Describe { to_compare } => Ok(Loaded::Label(describe(path, to_compare))),
        Read::Review => match review::classify(&text()?) {
            Ok(FileKind::Review) => Review::read(path)
                .map(|r| Loaded::Review(Box::new(r)))
                .map_err(|e| e.to_string()),
            _ => Err(format!(
                "'{shown}' is not a review file (File ▸ Open takes designs and tolerance sets)"
            )),
        },
        Read::Measurements { layout, validate } => measurements(path, layout, validate),
        Read::Preview(layout) => {
            let text = crate::calibration::io::read_file(path)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(Loaded::Foreign {
                preview: crate::calibration::io::preview(&text, 5),
                guess: layout,
                message: String::new(),
            })
        }
        Read::Machine => crate::files::read_text(path, crate::files::INPUT_LIMIT)
            .map_err(|e| e.to_string())
            .and_then(|t| crate::calibration::io::read_toml(&t))
            .map(|b| Loaded::Machine(Box::new(b)))
            .map_err(|e| format!("{shown}: {e}")),
        Read::EditorDesign => Design::from_file(path)
            .map(|d| Loaded::Design(Box::new(d)))
            .map_err(|e| e.to_string()),
        Read::Tolerances => crate::analysis::allocation::read_tolerances(path)
            .map(Loaded::Tolerances)
            .map_err(|e| e.to_string()),
        Read::Open => {
            let text = text()?;
            match review::classify(&text).map_err(|e| format!("'{shown}': {e}"))? {
                FileKind::Review => Review::read(path)
                    .map(|r| Loaded::Review(Box::new(r)))
                    .map_err(|e| e.to_string()),
                FileKind::Design => match Design::from_toml_str(&text) {
                    Ok(d) if !review::reaches_task_section(&d) => Err(format!(
                        "design file '{shown}': no node of its task section is reachable"
                    )),
                    Ok(d) => Ok(Loaded::Design(Box::new(d))),
                    Err(e) => Err(format!("design file '{shown}': {e}")),
                },
                FileKind::Tolerances => {
                    crate::analysis::allocation::parse_tolerances(&text, &shown)
                        .map(Loaded::Tolerances)
                        .map_err(|e| e.to_string())
                }
            }
        }
        Read::Compare => {
            let text = text()?;
            let (d, is_file) =
                match review::classify(&text).map_err(|e| format!("'{shown}': {e}"))? {
                    FileKind::Design => Design::from_toml_str(&text)
                        .map(|d| (d, true))
                        .map_err(|e| format!("design file '{shown}': {e}"))?,
                    FileKind::Review => Review::read(path)
                        .map(|r| (r.design.design(), false))
                        .map_err(|e| e.to_string())?,
                    FileKind::Tolerances => {
                        return Err(format!(
                            "'{shown}' is a tolerance set; compare with a design or a review"
                        ));
                    }
                };
            if review::reaches_task_section(&d) {
                Ok(Loaded::CompareDesign(Box::new(d), is_file))
            } else {
                Err(format!(
                    "design file '{shown}': no node of its task section is reachable"
                ))
            }
        }
    }
}

/// Whether a file is a measurements CSV (its first line is the calibration header).
fn is_measurements(path: &Path) -> bool {
    use std::io::Read as _;
    let by_name = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| ["csv", "tsv", "txt"].contains(&e.to_ascii_lowercase().as_str()));
    let Ok(f) = std::fs::File::open(path) else {
        return false;
    };
    let mut head = Vec::new();
    let _ = f.take(4096).read_to_end(&mut head);
    // The header's lines only (a cut at the last line end, not inside a field).
    let head = String::from_utf8_lossy(&head);
    let head = head.rfind('\n').map_or(&head[..], |i| &head[..i]);
    let preview = crate::calibration::io::preview(head, 0);
    by_name || crate::calibration::io::Layout::default().covers(&preview.columns)
}

/// Reads a measurements file (and its held-out poses) by `layout`, or by its header: a
/// header that does not name the six columns is a [`Loaded::Foreign`] with its preview.
fn measurements(
    path: &Path,
    layout: Option<crate::calibration::io::Layout>,
    validate: Option<PathBuf>,
) -> Result<Loaded, String> {
    use crate::calibration::io::{self, Layout};
    let settings = crate::calibration::Settings::default();
    let read = |layout: Layout| {
        ReviewCalibration::read(path, layout, settings, validate.as_deref()).map_err(|e| e.message)
    };
    match layout {
        Some(l) => read(l).map(Loaded::Measurements),
        None => {
            let text = io::read_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let preview = io::preview(&text, 5);
            if Layout::default().covers(&preview.columns) {
                return read(Layout::default()).map(Loaded::Measurements);
            }
            let message = match io::parse_measurements(&text, &Layout::default()) {
                Err(e) => e,
                Ok(_) => String::new(),
            };
            let guess = Layout::guess(&preview.columns);
            Ok(Loaded::Foreign {
                preview,
                guess,
                message,
            })
        }
    }
}

/// A file's name and what it holds (or why it cannot be told).
fn file_kind(path: &Path) -> (String, Result<FileKind, String>) {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let kind = crate::files::read_text(path, crate::files::INPUT_LIMIT)
        .map_err(|e| e.to_string())
        .and_then(|t| review::classify(&t));
    (name, kind)
}

/// What dropping a file will do (onto the Compare panel: `to_compare`).
fn describe(path: &Path, to_compare: bool) -> String {
    if is_measurements(path) {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        return format!("drop to calibrate with the measurements '{name}'");
    }
    match (file_kind(path), to_compare) {
        ((name, Ok(FileKind::Design)), true) => {
            format!("drop to compare with the design '{name}'")
        }
        ((name, Ok(FileKind::Review)), true) => {
            format!("drop to compare with the design of the review '{name}'")
        }
        ((name, Ok(FileKind::Tolerances)), true) => {
            format!("'{name}' is a tolerance set, not a design")
        }
        ((name, Ok(FileKind::Review)), false) => format!("drop to open the review '{name}'"),
        ((name, Ok(FileKind::Design)), false) => format!("drop to use the design '{name}'"),
        ((name, Ok(FileKind::Tolerances)), false) => {
            format!("drop to use the tolerance set '{name}'")
        }
        ((name, Err(e)), _) => format!("'{name}' cannot be opened: {e}"),
    }
}
