//! What the app derives from its document, by content: each derived value is kept with
//! the key of the inputs it was made from (a hash of them), and `AppState::derive` makes
//! again only what a changed key says is out of date — no setter refreshes anything by
//! hand. The expensive results come from tasks, kept there under their own keys: the
//! design's analysis, B's analyses, the sweep, Monte Carlo, the calibration.

use crate::scene::RingField;
use crate::scene::interference::Collision;

/// What the app derives from its document: the ring's field, interference, contributions.
pub struct Derived {
    /// The design key `AppState::analysis` (and so the ring's field) belongs to: behind
    /// `AppState::design_rev` while a design edit is computed off the UI thread.
    pub analysis_rev: u64,
    pub ring: RingField,
    /// The colliding pairs of the configuration drawn.
    pub collisions: Vec<Collision>,
    /// The contributions on 71×41 for the current σ and Cp (live with the sliders).
    pub contributions: Option<crate::analysis::contributions::Contributions>,
    /// The keys the three above were made for.
    pub(super) keys: [u64; 3],
}

impl Derived {
    /// Derived values not made yet (the first `AppState::derive` makes them).
    pub fn new(analysis_rev: u64, ring: RingField) -> Self {
        Self {
            analysis_rev,
            ring,
            collisions: Vec::new(),
            contributions: None,
            keys: [0; 3],
        }
    }
}
