//! The Design panel's meshes (docs/cli.md "CAD meshes") as a task: a `[meshes]` table read
//! off the UI thread with its files counted as they are read, keyed by the design it was
//! asked for (a design changed meanwhile drops the result). What arrives becomes the
//! design's meshes as an edit of its own (one undo step).

use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::mesh::spec::MeshTable;
use std::sync::Arc;

/// Files read so far and the files in all.
pub type Progress = (usize, usize);

/// The loading task: keyed by the content of the design it was asked for.
pub type MeshTask = Task<u64, Progress, Arc<MeshTable>>;

/// The task (a run for a design no longer shown is cancelled).
pub fn task() -> MeshTask {
    Task::new("meshes", "the mesh loading")
        .keeping(2)
        .cancelling_stale()
}

/// Reads `table`'s files (paths absolute, or relative to the working folder) into it.
pub fn work(mut table: MeshTable) -> impl Run<u64, Progress, Arc<MeshTable>> {
    move |ctx| {
        let progress = |i: usize, n: usize| {
            ctx.progress((i, n));
            !ctx.cancelled()
        };
        match crate::mesh::load_with(&table, std::path::Path::new("."), &progress) {
            Ok(loaded) => {
                // What the renderer draws is made here, not in the first frame.
                loaded.prepare_drawables();
                table.loaded = Some(Arc::new(loaded));
                Outcome::Done(Arc::new(table))
            }
            Err(_) if ctx.cancelled() => Outcome::Cancelled,
            Err(e) => Outcome::Failed(e.to_string()),
        }
    }
}
