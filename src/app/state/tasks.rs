//! The background tasks.

use crate::app::worker::GaWorker;

/// The background tasks, each on the one job type ([`crate::app::jobs::Job`]). Adding one is its
/// module and a field here (and, if its runs are for a design, a line in
/// `design_bound_jobs`).
#[derive(Default)]
pub struct Tasks {
    /// The recompute of the analysis after design edits.
    pub recompute: crate::app::recompute::Recompute,
    /// The GA.
    pub worker: GaWorker,
    /// B's analyses.
    pub compare_worker: crate::app::recompute::CompareWorker,
    /// Monte Carlo.
    pub mc: crate::app::montecarlo::McWorker,
    /// Export ▸ Review report….
    pub report: crate::app::report::ReportWorker,
    /// "Optimise dimensions…".
    pub opt: crate::app::optimise::OptWorker,
    /// File reads and writes ([`crate::app::io`]).
    pub files: crate::app::io::FileJobs,
    /// Jobs registered beyond these ([`crate::app::jobs::Registered`]).
    pub registered: crate::app::jobs::Registered,
}
