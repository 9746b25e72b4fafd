//! Export ▸ Review report… and Export ▸ Workbook… in the app: the report (or its tables as
//! a workbook) of the review on screen, built on its own
//! thread (its own headless renderer) with progress and cancel, written atomically; the UI
//! stays live. A later export cancels an earlier one, whose messages are ignored.

use super::jobs::{Job, Outcome, Update};
use crate::report::{self, Inputs, Settings};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Where an export is.
#[derive(Debug, Clone, PartialEq)]
pub enum ReportStatus {
    Idle,
    Running { fraction: f32, what: String },
    Done { path: String, bytes: usize },
    Cancelled,
    Failed(String),
}

/// What an export writes.
#[derive(Debug, Clone, PartialEq)]
pub enum ReportTarget {
    /// The review report (HTML).
    Html(PathBuf),
    /// The workbook of the report's tables (xlsx).
    Workbook(PathBuf),
}

/// The UI side of the report's export (a [`Job`]; a later export cancels an earlier one).
pub struct ReportWorker {
    job: Job<(), (f32, String), ReportStatus>,
    pub status: ReportStatus,
}

impl Default for ReportWorker {
    fn default() -> Self {
        Self {
            job: Job::new("report"),
            status: ReportStatus::Idle,
        }
    }
}

impl ReportWorker {
    /// Builds the report of `inputs` into `path` on a new thread (cancelling any export in
    /// progress); `repaint` is called when there is news. The files named in `read` (those
    /// that exist) are read there too and go into the inputs' hashed files.
    pub fn start(
        &mut self,
        mut inputs: Inputs,
        read: Vec<String>,
        settings: Settings,
        target: ReportTarget,
        repaint: impl Fn() + Send + Sync + 'static,
    ) {
        self.job.set_notify(Some(Arc::new(repaint)));
        self.status = ReportStatus::Running {
            fraction: 0.0,
            what: "starting".into(),
        };
        let started = self.job.start((), move |ctx| {
            for p in read {
                if let Ok(bytes) =
                    crate::files::read_bytes(Path::new(&p), crate::files::MEASUREMENTS_LIMIT)
                {
                    inputs.files.push((p, bytes));
                }
            }
            let status = (|| {
                let mut renderer =
                    report::media::Renderer::headless().map_err(|e| e.to_string())?;
                let progress = |f: f32, what: &str| ctx.progress((f, what.to_string()));
                let r = match report::build(
                    &inputs,
                    &settings,
                    &mut renderer,
                    &progress,
                    ctx.cancel_flag(),
                ) {
                    Ok(r) => r,
                    Err(report::ReportError::Cancelled) => return Ok(ReportStatus::Cancelled),
                    Err(e) => return Err(e.to_string()),
                };
                if ctx.cancelled() {
                    return Ok(ReportStatus::Cancelled);
                }
                let (path, bytes) = match &target {
                    ReportTarget::Html(p) => (p, r.html.into_bytes()),
                    ReportTarget::Workbook(p) => (p, report::workbook::to_xlsx(&r.sheets)?),
                };
                crate::files::write_atomic(path, &bytes)
                    .map_err(|e| format!("could not save {}: {e}", path.display()))?;
                Ok(ReportStatus::Done {
                    path: path.display().to_string(),
                    bytes: bytes.len(),
                })
            })();
            match status {
                Ok(ReportStatus::Cancelled) => Outcome::Cancelled,
                Ok(s) => Outcome::Done(s),
                Err(e) => Outcome::Failed(e),
            }
        });
        if let Err(e) = started {
            self.status = ReportStatus::Failed(e);
        }
    }

    /// Cancels the export in progress (nothing is written).
    pub fn cancel(&mut self) {
        if self.job.cancel() && self.running() {
            self.status = ReportStatus::Cancelled;
        }
    }

    /// Whether an export is in progress.
    pub fn running(&self) -> bool {
        matches!(self.status, ReportStatus::Running { .. })
    }

    /// Drains the worker's messages (an earlier run's are ignored).
    pub fn poll(&mut self) {
        for u in self.job.poll(&()) {
            match u {
                Update::Progress((fraction, what)) if self.running() => {
                    self.status = ReportStatus::Running { fraction, what };
                }
                Update::Done(status) if self.status != ReportStatus::Cancelled => {
                    self.status = status;
                }
                Update::Failed(e) if self.status != ReportStatus::Cancelled => {
                    self.status = ReportStatus::Failed(e);
                }
                Update::Cancelled => self.status = ReportStatus::Cancelled,
                _ => {}
            }
        }
    }
}
