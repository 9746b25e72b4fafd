//! Export ▸ Review report… in the app: the report of the review on screen, built on its own
//! thread (its own headless renderer) with progress and cancel, written atomically; the UI
//! stays live. A later export cancels an earlier one, whose messages are ignored.

use super::runs::Runs;
use crate::report::{self, Inputs, Settings};
use std::path::PathBuf;
use std::sync::atomic::Ordering;

/// Where an export is.
#[derive(Debug, Clone, PartialEq)]
pub enum ReportStatus {
    Idle,
    Running { fraction: f32, what: String },
    Done { path: String, bytes: usize },
    Cancelled,
    Failed(String),
}

enum Msg {
    Progress(f32, String),
    Finished(ReportStatus),
}

/// The UI side of the report worker.
pub struct ReportWorker {
    runs: Runs<Msg>,
    pub status: ReportStatus,
}

impl Default for ReportWorker {
    fn default() -> Self {
        Self {
            runs: Runs::default(),
            status: ReportStatus::Idle,
        }
    }
}

impl ReportWorker {
    /// Builds the report of `inputs` into `path` on a new thread (cancelling any export in
    /// progress); `repaint` is called when there is news.
    pub fn start(
        &mut self,
        inputs: Inputs,
        settings: Settings,
        path: PathBuf,
        repaint: impl Fn() + Send + Sync + 'static,
    ) {
        let (tx, cancel) = self.runs.begin();
        self.status = ReportStatus::Running {
            fraction: 0.0,
            what: "starting".into(),
        };
        let spawned = std::thread::Builder::new()
            .name("fullcircle-report".into())
            .spawn(move || {
                let status = (|| {
                    let mut renderer =
                        report::media::Renderer::headless().map_err(|e| e.to_string())?;
                    let progress = |f: f32, what: &str| {
                        tx.send(Msg::Progress(f, what.to_string()));
                        repaint();
                    };
                    let r = match report::build(
                        &inputs,
                        &settings,
                        &mut renderer,
                        &progress,
                        &cancel,
                    ) {
                        Ok(r) => r,
                        Err(report::ReportError::Cancelled) => return Ok(ReportStatus::Cancelled),
                        Err(e) => return Err(e.to_string()),
                    };
                    if cancel.load(Ordering::Relaxed) {
                        return Ok(ReportStatus::Cancelled);
                    }
                    crate::files::write_atomic(&path, r.html.as_bytes())
                        .map_err(|e| format!("could not save {}: {e}", path.display()))?;
                    Ok(ReportStatus::Done {
                        path: path.display().to_string(),
                        bytes: r.html.len(),
                    })
                })()
                .unwrap_or_else(ReportStatus::Failed);
                tx.send(Msg::Finished(status));
                repaint();
            });
        if let Err(e) = spawned {
            self.status = ReportStatus::Failed(format!("could not start the worker: {e}"));
        }
    }

    /// Cancels the export in progress (nothing is written).
    pub fn cancel(&mut self) {
        if self.runs.cancel() && self.running() {
            self.status = ReportStatus::Cancelled;
        }
    }

    /// Whether an export is in progress.
    pub fn running(&self) -> bool {
        matches!(self.status, ReportStatus::Running { .. })
    }

    /// Drains the worker's messages (an earlier run's are ignored).
    pub fn poll(&mut self) {
        for msg in self.runs.drain() {
            match msg {
                Msg::Progress(fraction, what) if self.running() => {
                    self.status = ReportStatus::Running { fraction, what };
                }
                Msg::Finished(status) => {
                    self.runs.finished();
                    if self.status != ReportStatus::Cancelled {
                        self.status = status;
                    }
                }
                _ => {}
            }
        }
    }
}
