//! Export ▸ Review report… in the app: the report of the review on screen, built on its own
//! thread (its own headless renderer) with progress and cancel, written atomically; the UI
//! stays live. A later export cancels an earlier one, whose messages are ignored.

use crate::report::{self, Inputs, Settings};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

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
    Progress(u64, f32, String),
    Finished(u64, ReportStatus),
}

/// The UI side of the report worker.
pub struct ReportWorker {
    run: u64,
    cancel: Option<Arc<AtomicBool>>,
    tx: Sender<Msg>,
    rx: Receiver<Msg>,
    pub status: ReportStatus,
}

impl Default for ReportWorker {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self {
            run: 0,
            cancel: None,
            tx,
            rx,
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
        self.cancel();
        self.run += 1;
        let run = self.run;
        let cancel = Arc::new(AtomicBool::new(false));
        self.cancel = Some(cancel.clone());
        self.status = ReportStatus::Running {
            fraction: 0.0,
            what: "starting".into(),
        };
        let tx = self.tx.clone();
        let spawned = std::thread::Builder::new()
            .name("fullcircle-report".into())
            .spawn(move || {
                let status = (|| {
                    let mut renderer =
                        report::media::Renderer::headless().map_err(|e| e.to_string())?;
                    let progress = |f: f32, what: &str| {
                        let _ = tx.send(Msg::Progress(run, f, what.to_string()));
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
                let _ = tx.send(Msg::Finished(run, status));
                repaint();
            });
        if let Err(e) = spawned {
            self.status = ReportStatus::Failed(format!("could not start the worker: {e}"));
        }
    }

    /// Cancels the export in progress (nothing is written).
    pub fn cancel(&mut self) {
        if let Some(c) = self.cancel.take() {
            c.store(true, Ordering::Relaxed);
            if self.running() {
                self.status = ReportStatus::Cancelled;
            }
        }
    }

    /// Whether an export is in progress.
    pub fn running(&self) -> bool {
        matches!(self.status, ReportStatus::Running { .. })
    }

    /// Drains the worker's messages (an earlier run's are ignored).
    pub fn poll(&mut self) {
        while let Ok(msg) = self.rx.try_recv() {
            match msg {
                Msg::Progress(run, fraction, what) if run == self.run && self.running() => {
                    self.status = ReportStatus::Running { fraction, what };
                }
                Msg::Finished(run, status) if run == self.run => {
                    self.cancel = None;
                    if self.status != ReportStatus::Cancelled {
                        self.status = status;
                    }
                }
                _ => {}
            }
        }
    }
}
