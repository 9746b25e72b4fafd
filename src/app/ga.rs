//! The allocation GA as a task (docs/model.md §6): a run on its own thread, keyed by the
//! content of the design it allocates for; its progress is the generation and the best
//! feasible cost, whose trace is the convergence curve.

use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::analysis::allocation::Problem;
use crate::analysis::allocation::ga::{self, GaError, GaProgress, GaResult, GaSettings};

/// The GA's task: keyed by the design's content key.
pub type GaTask = Task<u64, GaProgress, GaResult>;

/// The task, keeping the results of the last four designs.
pub fn task() -> GaTask {
    Task::new("ga", "the GA").keeping(4).cancelling_stale()
}

/// The article's settings with `seed`.
pub fn settings(seed: u64) -> GaSettings {
    GaSettings {
        seed,
        ..GaSettings::default()
    }
}

/// Where a run starts.
pub fn first(settings: &GaSettings) -> GaProgress {
    GaProgress {
        generation: 0,
        generations: settings.generations,
        best_cost: None,
    }
}

/// The run: the GA on `problem`, stopping within a generation of a cancel.
pub fn work(problem: Problem, settings: GaSettings) -> impl Run<u64, GaProgress, GaResult> {
    move |ctx| {
        let mut progress = |p: &GaProgress| ctx.progress(*p);
        match ga::run(&problem, &settings, &mut progress, ctx.cancel_flag()) {
            Ok(result) => Outcome::Done(result),
            Err(GaError::Cancelled { .. }) => Outcome::Cancelled,
            Err(e) => Outcome::Failed(e.to_string()),
        }
    }
}

/// The best feasible cost per generation of the run in flight (or the last one).
pub fn convergence(task: &GaTask) -> Vec<[f64; 2]> {
    (task.trace.iter())
        .filter_map(|p| p.best_cost.map(|b| [p.generation as f64, b]))
        .collect()
}
