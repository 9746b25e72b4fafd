//! Selective assembly in the app (docs/model.md §16) as a task: the review's struts paired
//! into machines and the plan of how loose matched struts may be, keyed by what they are
//! computed for — the design, σ, the review's `[assembly]` (its struts included) and the
//! Monte Carlo samples a machine — so a result shows only while those are the document's.
//! Without Monte Carlo (0 samples) it runs whenever they change (it takes a fraction of a
//! second); the machines' Monte Carlo runs when asked for.

use super::jobs::Outcome;
use super::task::{Run, Task};
use crate::analysis::montecarlo::MonteCarloSettings;
use crate::analysis::sensitivity::N_KINDS;
use crate::analysis::workspace::GridSize;
use crate::assembly::{self, AssemblyError, AssemblyResult, Plan, ReviewAssembly};
use crate::design::Design;
use std::sync::Arc;

/// What a result was computed for.
#[derive(Debug, Clone, PartialEq)]
pub struct AssemblyKey {
    /// The design's content key.
    pub design: u64,
    pub sigma: [f64; N_KINDS],
    pub assembly: ReviewAssembly,
    /// Monte Carlo samples a machine (0: none), and the distributions and shifts drawn.
    pub monte_carlo: MonteCarloSettings,
}

impl AssemblyKey {
    /// The same inputs, whatever the Monte Carlo.
    pub fn same_inputs(&self, other: &AssemblyKey) -> bool {
        self.design == other.design
            && self.sigma == other.sigma
            && self.assembly == other.assembly
            && self.monte_carlo.distribution == other.monte_carlo.distribution
            && self.monte_carlo.shift == other.monte_carlo.shift
            && self.monte_carlo.parts == other.monte_carlo.parts
    }
}

/// What the panel shows: the machines of the struts (when the review has a struts file),
/// the plan, each or its error.
#[derive(Debug, Clone, PartialEq)]
pub struct AssemblyView {
    pub machines: Option<Result<AssemblyResult, String>>,
    pub plan: Result<Plan, String>,
}

/// Machines whose Monte Carlo is done, and the machines in all (of both assemblies).
pub type Progress = (usize, usize);

/// The assembly task.
pub type AssemblyTask = Task<AssemblyKey, Progress, Arc<AssemblyView>>;

/// The task (a run for inputs no longer the document's is cancelled), keeping the last
/// six results.
pub fn task() -> AssemblyTask {
    Task::new("assembly", "the selective assembly")
        .keeping(6)
        .cancelling_stale()
}

/// The grid of the machines' worst node and of the plan's position error.
pub const GRID: GridSize = assembly::machines::DEFAULT_GRID;

/// An error as the panel says it (a setting by the panel's words, not a flag).
fn words(e: AssemblyError) -> String {
    match e {
        AssemblyError::Setting { key, message } => format!("{}: {message}", key.replace('_', " ")),
        e => e.to_string(),
    }
}

/// The run for `key` on `design`.
pub fn work(
    design: Design,
    key: AssemblyKey,
) -> impl Run<AssemblyKey, Progress, Arc<AssemblyView>> {
    move |ctx| {
        let cancel = ctx.cancel_flag();
        let plan = assembly::plan(
            &design,
            &key.sigma,
            &key.assembly.plan_settings(),
            GRID,
            true,
            &|_| {},
            cancel,
        );
        if ctx.cancelled() {
            return Outcome::Cancelled;
        }
        let machines = key.assembly.struts.as_ref().map(|file| {
            let settings = assembly::AssembleSettings {
                grid: GRID,
                monte_carlo: key.monte_carlo.clone(),
                ..key.assembly.assemble_settings()
            };
            let total = assembly::machines::machines_to_build(&file.struts, settings.machines)
                .map_or(0, |m| 2 * m);
            let progress = |done: usize| ctx.progress((done, total));
            assembly::assemble(
                &design,
                &file.struts,
                &key.sigma,
                &settings,
                &progress,
                cancel,
            )
            .map_err(words)
        });
        if ctx.cancelled() {
            return Outcome::Cancelled;
        }
        Outcome::Done(Arc::new(AssemblyView {
            machines,
            plan: plan.map_err(words),
        }))
    }
}
