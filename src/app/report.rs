//! Export ▸ Review report… and Export ▸ Workbook… in the app: the report (or its tables as
//! a workbook) of the review on screen, built as a task (its own headless renderer) with
//! progress and cancel, written atomically; the UI stays live. A later export cancels an
//! earlier one, whose messages are ignored.

use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::report::{self, Inputs, Settings};
use std::path::{Path, PathBuf};

/// What an export writes.
#[derive(Debug, Clone, PartialEq)]
pub enum ReportTarget {
    Html(PathBuf),
    Workbook(PathBuf),
}

/// What a finished export wrote: the file and its size in bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    pub path: String,
    pub bytes: usize,
}

/// The export's task: progress is the fraction done and what it is doing. It belongs to
/// no document state (it is of what was on screen when it started).
pub type ReportTask = Task<(), (f32, String), Written>;

/// The task.
pub fn task() -> ReportTask {
    Task::new("report", "the export")
}

/// Where a run starts.
pub fn first() -> (f32, String) {
    (0.0, "starting".into())
}

/// The export: reads the files named in `read` (on its thread), builds the report and
/// writes `target` atomically.
pub fn work(
    mut inputs: Inputs,
    read: Vec<String>,
    settings: Settings,
    target: ReportTarget,
) -> impl Run<(), (f32, String), Written> {
    move |ctx| {
        for p in read {
            // (A mesh file may be as large as a mesh may be.)
            let limit = if crate::mesh::load::is_mesh_path(Path::new(&p)) {
                crate::mesh::load::FILE_LIMIT
            } else {
                crate::files::MEASUREMENTS_LIMIT
            };
            if let Ok(bytes) = crate::files::read_bytes(Path::new(&p), limit) {
                inputs.files.push((p, bytes));
            }
        }
        let mut renderer = match report::media::Renderer::headless() {
            Ok(r) => r,
            Err(e) => return Outcome::Failed(e.to_string()),
        };
        let progress = |f: f32, what: &str| ctx.progress((f, what.to_string()));
        let r = match report::build(
            &inputs,
            &settings,
            &mut renderer,
            &progress,
            ctx.cancel_flag(),
        ) {
            Ok(r) => r,
            Err(report::ReportError::Cancelled) => return Outcome::Cancelled,
            Err(e) => return Outcome::Failed(e.to_string()),
        };
        if ctx.cancelled() {
            return Outcome::Cancelled;
        }
        let (path, bytes) = match &target {
            ReportTarget::Html(p) => (p, r.html.into_bytes()),
            ReportTarget::Workbook(p) => match report::workbook::to_xlsx(&r.sheets) {
                Ok(b) => (p, b),
                Err(e) => return Outcome::Failed(e),
            },
        };
        match crate::files::write_atomic(path, &bytes) {
            Ok(()) => Outcome::Done(Written {
                path: path.display().to_string(),
                bytes: bytes.len(),
            }),
            Err(e) => Outcome::Failed(format!("could not save {}: {e}", path.display())),
        }
    }
}
