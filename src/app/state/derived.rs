//! What the app derives from its document.

use crate::scene::RingField;
use crate::scene::interference::{Collision, SweepHit};

/// What the app derives from its document: the ring's field, interference, contributions,
/// design B's analyses.
pub struct Derived {
    /// The design revision [`AppState::analysis`] (and the ring's field) belongs to: behind
    /// [`AppState::design_rev`] while a design edit is recomputed off the UI thread.
    pub analysis_rev: u64,
    pub ring: RingField,
    /// The Monte Carlo key the yield map was drawn for.
    pub ring_key: Option<crate::app::montecarlo::McKey>,
    pub collisions: Vec<Collision>,
    pub sweep: Option<Vec<SweepHit>>,
    /// The contributions on 71×41 for the current σ and Cp (live with the sliders).
    pub contributions: Option<crate::analysis::contributions::Contributions>,
    /// Incremented whenever B (or the grid it is evaluated on) changes.
    pub compare_rev: u64,
    /// B's analyses for [`Self::compare_rev`], once they arrived.
    pub compare_result: Option<Box<crate::analysis::compare::Comparison>>,
    /// A's ring grid B's analyses were last asked for.
    pub compare_grid: Option<(
        crate::analysis::workspace::TaskGrid,
        crate::analysis::correlation::Correlation,
    )>,
}
