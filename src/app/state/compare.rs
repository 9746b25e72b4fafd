//! The app state's comparison with a design B: set, recomputed on its job, swapped, shown.

use super::app_state::AppState;
use crate::analysis::compare::{self, Comparison};
use crate::analysis::workspace::TaskGrid;
use crate::kinematics::{Configuration, KinematicsError};
use crate::review::{Compare, DesignSource};
use crate::scene::ring::RING_GRID;

impl AppState {
    /// Design A's ring grid (the nodes B is evaluated on for the ratio map).
    pub(super) fn ring_grid(&self) -> TaskGrid {
        TaskGrid::new(self.design(), RING_GRID)
    }

    /// Sets the comparison (`None` closes it). A new design B (or a moved task section of
    /// A) is analysed on its task ([`Self::derive`] asks); until its result arrives the
    /// ring shows A's own map and [`Self::comparing`] says so. A new design B is no longer
    /// the one a design search found: the search's record goes.
    pub fn set_compare(&mut self, spec: Option<Compare>) {
        let design_of = |c: &Option<Compare>| c.as_ref().map(|s| s.design.as_design().clone());
        if design_of(&spec) != design_of(&self.doc.compare) {
            self.doc.optimisation = None;
        }
        self.doc.compare = spec;
    }

    /// What B's analyses are keyed by: B, A's ring grid (the ratio map's nodes) and the
    /// correlation A's analyses are under.
    pub fn compare_key(&self) -> u64 {
        match &self.doc.compare {
            Some(s) => super::key::hash_of(&(
                s.design.as_design(),
                self.ring_grid(),
                &self.doc.correlation,
            )),
            None => 0,
        }
    }

    /// B's analyses, once computed for the current comparison.
    pub fn comparison(&self) -> Option<&Comparison> {
        self.doc.compare.as_ref()?;
        self.tasks
            .compare
            .result_for(&self.compare_key())
            .map(|c| c.as_ref())
    }

    /// Whether B's analysis is still being computed.
    pub fn comparing(&self) -> bool {
        self.doc.compare.is_some() && self.comparison().is_none()
    }

    /// Design B at A's pose (θ0, ρ, z), or why B cannot reach it.
    pub fn compare_config(&self) -> Option<Result<Configuration, KinematicsError>> {
        let s = self.doc.compare.as_ref()?;
        Some(compare::same_pose(
            s.design.as_design(),
            &self.config.config,
        ))
    }

    /// Swaps A and B: B becomes the review's design (with its file), A the compared one;
    /// the tolerance set and the pose stay.
    pub fn swap_compare(&mut self) {
        let Some(spec) = self.doc.compare.clone() else {
            return;
        };
        let old_a = match self.doc.design.clone() {
            DesignSource::Default => DesignSource::Inline(self.design().clone()),
            a => a,
        };
        self.set_design_source(spec.design.clone());
        self.set_compare(Some(Compare {
            design: old_a,
            ..spec
        }));
    }

    /// Shows or hides B's ghost and the ratio map.
    pub fn set_compare_view(&mut self, ghost: bool, ratio: bool) {
        if let Some(s) = &mut self.doc.compare {
            s.ghost = ghost;
            s.ratio = ratio;
        }
    }
}
