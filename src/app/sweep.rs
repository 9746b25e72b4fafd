//! The interference sweep of the task section (the Interference panel's "sweep") as a task:
//! every node of the ring's grid at every azimuth checked for colliding parts, off the UI
//! thread, keyed by the design and the clearance it was made for.

use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::design::Design;
use crate::scene::interference::{self, SweepHit};
use crate::scene::ring::RING_GRID;
use std::sync::Arc;

/// The sweep's task: keyed by the content of the design and the clearance.
pub type SweepTask = Task<u64, (), Arc<Vec<SweepHit>>>;

/// The task, keeping the last four sweeps.
pub fn task() -> SweepTask {
    Task::new("sweep", "the interference sweep")
        .keeping(4)
        .cancelling_stale()
}

/// The sweep of `design` at `clearance_mm`.
pub fn work(design: Design, clearance_mm: f64) -> impl Run<u64, (), Arc<Vec<SweepHit>>> {
    move |_| {
        Outcome::Done(Arc::new(interference::sweep(
            &design,
            RING_GRID,
            clearance_mm,
        )))
    }
}
