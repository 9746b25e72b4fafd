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

use super::jobs::{Job, Notify, Outcome, Update};
use crate::analysis::sensitivity::N_KINDS;
use crate::calibration::N_PARAMS;
use crate::design::Design;
use crate::review::{self, FileKind, Review, ReviewCalibration};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};

/// What a file is read for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Read {
    /// File ▸ Open and drops: a review replaces the document, a design or a tolerance set
    /// goes into it (by what the file holds).
    Open,
    /// A review only (the Export panel's Open).
    Review,
    /// Design B of a comparison: a design file, or a review's design.
    Compare,
    /// A dropped file: a measurements CSV goes to calibration (with the register switch),
    /// else onto the Compare panel (`to_compare`) it is design B, else it is opened. The
    /// result comes back as the read it turned out to be.
    Dropped { to_compare: bool, register: bool },
    /// What dropping a hovering file would do (a label).
    Describe { to_compare: bool },
    /// A measurements CSV for the Calibration panel (with the register switch it takes).
    Measurements { register: bool },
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
    Machine(Box<[f64; N_PARAMS]>),
    /// For [`Read::Describe`].
    Label(String),
}

/// What a write was, for what follows it.
#[derive(Debug, Clone)]
pub enum Wrote {
    /// The review, with the document it was written from (what the saved mark compares
    /// with once the write succeeded): the app's review and the configuration shown.
    Review(Box<(Review, crate::kinematics::Configuration)>),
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

/// The bytes of a write, made on the worker (a PNG is encoded there).
type Bytes = Box<dyn FnOnce() -> Result<Vec<u8>, String> + Send>;

enum Op {
    Read(PathBuf, Read),
    Write(PathBuf, Wrote, Bytes),
}

/// The file requests and the one job that carries them out.
pub struct FileJobs {
    job: Job<(), (), Done>,
    queue: VecDeque<Op>,
    /// Requests made and not yet reported.
    open: usize,
    /// Requests whose thread could not be started, reported at the next poll.
    failed: Vec<Done>,
}

impl Default for FileJobs {
    fn default() -> Self {
        Self {
            job: Job::new("files"),
            queue: VecDeque::new(),
            open: 0,
            failed: Vec::new(),
        }
    }
}

impl FileJobs {
    /// Sets the repaint notice (a finished request asks for a frame).
    pub fn set_notify(&mut self, notify: Notify) {
        self.job.set_notify(Some(notify));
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
        if self.job.running() {
            return;
        }
        let Some(op) = self.queue.pop_front() else {
            return;
        };
        let failure = match &op {
            Op::Read(path, what) => Done::Read {
                path: path.clone(),
                what: *what,
                result: Err(String::new()),
            },
            Op::Write(path, what, _) => Done::Wrote {
                path: path.clone(),
                what: what.clone(),
                result: Err(String::new()),
            },
        };
        if let Err(e) = self.job.start((), move |_| Outcome::Done(carry_out(op))) {
            // No thread: the request is reported failed, nothing read or written.
            self.failed.push(match failure {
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
            });
        }
    }

    /// What finished since the last poll, in the order asked.
    pub fn poll(&mut self) -> Vec<Done> {
        self.open -= self.failed.len();
        let mut out: Vec<Done> = std::mem::take(&mut self.failed);
        for u in self.job.poll(&()) {
            match u {
                Update::Done(d) => {
                    self.open = self.open.saturating_sub(1);
                    out.push(d);
                }
                Update::Failed(_) | Update::Cancelled | Update::Dropped => {
                    self.open = self.open.saturating_sub(1);
                }
                Update::Progress(()) => {}
            }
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

/// One request, on the worker.
fn carry_out(op: Op) -> Done {
    match op {
        Op::Read(path, what) => {
            let what = match what {
                Read::Dropped { register, .. } if is_measurements(&path) => {
                    Read::Measurements { register }
                }
                Read::Dropped {
                    to_compare: true, ..
                } => Read::Compare,
                Read::Dropped { .. } => Read::Open,
                other => other,
            };
            let result = read(&path, what);
            Done::Read { path, what, result }
        }
        Op::Write(path, what, bytes) => {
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
    let text = || std::fs::read_to_string(path).map_err(|e| format!("'{shown}': {e}"));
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
        Read::Measurements { register } => {
            ReviewCalibration::read(path, register).map(Loaded::Measurements)
        }
        Read::Machine => std::fs::read_to_string(path)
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
    use std::io::{BufRead, Read as _};
    let Ok(f) = std::fs::File::open(path) else {
        return false;
    };
    let mut first = String::new();
    let _ = std::io::BufReader::new(f).take(4096).read_line(&mut first);
    first.trim().trim_start_matches('\u{feff}') == crate::calibration::io::HEADER
}

/// A file's name and what it holds (or why it cannot be told).
fn file_kind(path: &Path) -> (String, Result<FileKind, String>) {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let kind = std::fs::read_to_string(path)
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
