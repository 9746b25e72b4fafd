//! "Optimise dimensions…" in the Design panel: the design search (docs/model.md §11) as a
//! task with progress (the iteration and the best cost, whose trace is the convergence
//! curve) and cancel, keyed by the content of the design it started from. Its result
//! carries what it started from — the settings (its `[optimisation]` record) and design B
//! then (a result never replaces a B opened meanwhile).

use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::analysis::design_opt::{self, Settings};
use crate::design::Design;

/// A finished search and what it started from.
#[derive(Debug, Clone)]
pub struct Search {
    pub outcome: design_opt::Outcome,
    pub settings: Settings,
    pub compare: Option<crate::review::Compare>,
}

/// The design search's task: progress is the iteration and the best cost so far.
pub type OptTask = Task<u64, (usize, f64), Box<Search>>;

/// The task.
pub fn task() -> OptTask {
    Task::new("optimise", "the design search").cancelling_stale()
}

/// The search from `design` with `settings` (design B then: `compare`).
pub fn work(
    design: Design,
    settings: Settings,
    compare: Option<crate::review::Compare>,
) -> impl Run<u64, (usize, f64), Box<Search>> {
    move |ctx| {
        let progress = |it: usize, best: f64| ctx.progress((it, best));
        match design_opt::optimise(&design, &settings, &progress, ctx.cancel_flag()) {
            Ok(outcome) => Outcome::Done(Box::new(Search {
                outcome,
                settings,
                compare,
            })),
            Err(design_opt::OptimiseError::Cancelled) => Outcome::Cancelled,
            Err(e) => Outcome::Failed(e.to_string()),
        }
    }
}
