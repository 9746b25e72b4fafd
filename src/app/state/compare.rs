//! The app state's comparison with a design B: set, recomputed on its job, swapped, shown.

use super::AppState;
use crate::analysis::compare::{self, Comparison};
use crate::analysis::workspace::TaskGrid;
use crate::app::compare::CompareSpec;
use crate::kinematics::{Configuration, KinematicsError};
use crate::scene::ring::RING_GRID;

impl AppState {
    /// Design A's ring grid (the nodes B is evaluated on for the ratio map).
    fn ring_grid(&self) -> TaskGrid {
        TaskGrid::new(&self.design, RING_GRID)
    }

    /// Sets the comparison (`None` closes it). A new design B (or a moved task section of
    /// A) is analysed on the compare worker; until its result arrives the ring shows A's
    /// own map and [`Self::comparing`] says so.
    pub fn set_compare(&mut self, spec: Option<CompareSpec>) {
        let new_design =
            spec.as_ref().map(|s| &s.design) != self.compare.as_ref().map(|s| &s.design);
        self.compare = spec;
        if new_design {
            self.derived.compare_rev += 1;
            self.derived.compare_result = None;
            self.derived.compare_grid = None;
            if let Some(s) = &self.compare {
                let job = (s.design.clone(), self.ring_grid());
                self.derived.compare_grid = Some(job.1);
                self.tasks
                    .compare_worker
                    .request(self.derived.compare_rev, job);
            }
        }
        self.refresh_ring();
    }

    /// Asks for B's analysis anew for the current design A (A's task section may have
    /// moved under the ratio map's nodes).
    pub(in crate::app) fn recompare(&mut self) {
        // Asked again only when A's ring grid moved from the one last asked for (a request
        // for the same grid still computing is left to finish).
        if let Some(s) = &self.compare {
            let job = (s.design.clone(), self.ring_grid());
            if self.derived.compare_grid != Some(job.1) {
                self.derived.compare_rev += 1;
                self.derived.compare_result = None;
                self.derived.compare_grid = Some(job.1);
                self.tasks
                    .compare_worker
                    .request(self.derived.compare_rev, job);
            }
        }
    }

    /// Applies B's analysis when it arrives for the comparison still current.
    pub(in crate::app) fn poll_compare(&mut self) {
        if let Some(c) = self.tasks.compare_worker.poll(self.derived.compare_rev) {
            self.derived.compare_result = Some(c);
            self.refresh_ring();
        }
    }

    /// B's analyses, once computed for the current comparison.
    pub fn comparison(&self) -> Option<&Comparison> {
        self.compare.as_ref()?;
        self.derived.compare_result.as_deref()
    }

    /// Whether B's analysis is still being computed.
    pub fn comparing(&self) -> bool {
        self.compare.is_some() && self.derived.compare_result.is_none()
    }

    /// Design B at A's pose (θ0, ρ, z), or why B cannot reach it.
    pub fn compare_config(&self) -> Option<Result<Configuration, KinematicsError>> {
        let s = self.compare.as_ref()?;
        Some(compare::same_pose(&s.design, &self.config.config))
    }

    /// Swaps A and B: B becomes the review's design (with its file), A the compared one;
    /// the tolerance set and the pose stay.
    pub fn swap_compare(&mut self) {
        let Some(spec) = self.compare.clone() else {
            return;
        };
        let old_a = self.design.clone();
        let old_file = self
            .review
            .design_file
            .as_ref()
            .filter(|(_, d)| *d == old_a)
            .map(|(p, _)| p.clone());
        self.set_design(spec.design.clone());
        self.review.design_file = spec.file.clone().map(|f| (f, spec.design.clone()));
        self.set_compare(Some(CompareSpec {
            design: old_a,
            file: old_file,
            ..spec
        }));
    }

    /// Shows or hides B's ghost and the ratio map.
    pub fn set_compare_view(&mut self, ghost: bool, ratio: bool) {
        if let Some(s) = &mut self.compare {
            s.ghost = ghost;
            s.ratio = ratio;
        }
        self.refresh_ring();
    }
}
