//! The background tasks, every one a [`crate::app::task::Task`] (or, for the file queue, a
//! queue over one), registered here once: its field, how it is made, and which of the
//! document's [`Keys`] its inputs have. From that one line the state follows it every frame
//! ([`Tasks::follow`]: stale runs cancelled, results kept by key, a waiting request
//! started), the status bar words its failure, and the window gives it its repaint notice
//! and repaints while it runs.
//!
//! Adding a task is its function (a module beside its kin: ga.rs, sweep.rs …) and its line
//! here (and, for a kind of key no task had, a field of [`Keys`] and its value in
//! `AppState::keys`).

use crate::app::montecarlo::McKey;
use crate::app::task::AnyTask;

/// The content keys of the document now, one per kind of input a task's runs are for.
pub struct Keys {
    /// The design and the correlation of its sources.
    pub design: u64,
    /// The design alone.
    pub design_alone: u64,
    /// Design B, A's ring grid and the correlation.
    pub compare: u64,
    /// A Monte Carlo run's design, σ and settings.
    pub mc: McKey,
    /// The design and the clearance.
    pub sweep: u64,
    /// The selective assembly's design, σ, `[assembly]` and Monte Carlo.
    pub assembly: crate::app::assembly::AssemblyKey,
}

macro_rules! tasks {
    ($($(#[$doc:meta])* $field:ident: $ty:ty = $new:expr, key $key:expr;)*) => {
        /// The background tasks.
        pub struct Tasks {
            $($(#[$doc])* pub $field: $ty,)*
        }

        impl Default for Tasks {
            fn default() -> Self {
                Self { $($field: $new,)* }
            }
        }

        impl Tasks {
            /// Every task, for what they all answer.
            pub fn all(&self) -> Vec<&dyn AnyTask> {
                vec![$(&self.$field as &dyn AnyTask,)*]
            }

            /// Every task, to stop or to give a repaint notice.
            pub fn all_mut(&mut self) -> Vec<&mut dyn AnyTask> {
                vec![$(&mut self.$field as &mut dyn AnyTask,)*]
            }
        }

        impl Tasks {
            /// Follows every task with the key its inputs have now: a run whose inputs
            /// changed is cancelled (for a task that says so), results are kept under
            /// their key, and a request waiting starts.
            pub fn follow(&mut self, keys: &Keys) {
                $({
                    let key = ($key)(keys);
                    self.$field.follow(&key);
                })*
            }
        }
    };
}

tasks! {
    /// A design's analysis (latest wins; the last eight designs' kept).
    analysis: crate::app::recompute::AnalysisTask = crate::app::recompute::analysis_task(),
        key |k: &Keys| k.design;
    /// Design B's analyses.
    compare: crate::app::recompute::CompareTask = crate::app::recompute::compare_task(),
        key |k: &Keys| k.compare;
    /// The GA.
    ga: crate::app::ga::GaTask = crate::app::ga::task(), key |k: &Keys| k.design;
    /// Monte Carlo.
    mc: crate::app::montecarlo::McTask = crate::app::montecarlo::task(),
        key |k: &Keys| k.mc.clone();
    /// "Optimise dimensions…".
    opt: crate::app::optimise::OptTask = crate::app::optimise::task(),
        key |k: &Keys| k.design;
    /// The calibration (of the design alone).
    calibrate: crate::app::calibration::CalTask = crate::app::calibration::task(),
        key |k: &Keys| k.design_alone;
    /// The Design panel's meshes read.
    meshes: crate::app::meshes::MeshTask = crate::app::meshes::task(),
        key |k: &Keys| k.design_alone;
    /// The interference sweep.
    sweep: crate::app::sweep::SweepTask = crate::app::sweep::task(),
        key |k: &Keys| k.sweep;
    /// The Assembly panel's pairing and plan.
    assembly: crate::app::assembly::AssemblyTask = crate::app::assembly::task(),
        key |k: &Keys| k.assembly.clone();
    /// Export ▸ Review report… and Workbook….
    report: crate::app::report::ReportTask = crate::app::report::task(), key |_: &Keys| ();
    /// Start-up loading: the saved document of the session restored.
    load: crate::app::load::LoadTask = crate::app::load::task(), key |_: &Keys| ();
    /// File reads and writes ([`crate::app::io`]), drained by the window.
    files: crate::app::io::FileJobs = Default::default(), key |_: &Keys| ();
}
