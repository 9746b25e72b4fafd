//! Deriving by content ([`AppState::derive`]): each derived value is made again only when
//! the key of its inputs changed, and the tasks are followed with the document's keys.

use super::app_state::AppState;
use super::key::hash_of;
use super::tasks::Keys;
use crate::scene::interference::{self, SweepHit};
use crate::scene::{FieldKind, RingField};

impl AppState {
    /// Brings every derived value up to the document: the design's analysis taken from its
    /// task when it is there (else asked for), B's analyses asked for, and the
    /// contributions, the collisions and the ring's field made again where their inputs'
    /// key changed.
    pub fn derive(&mut self) {
        if self.recomputing() {
            let key = self.design_rev;
            if let Some(a) = self.tasks.analysis.result_for(&key) {
                self.analysis = a.clone();
                self.derived.analysis_rev = key;
            } else if self.tasks.analysis.started() != Some(&key) {
                let work = crate::app::recompute::analysis(
                    self.design().clone(),
                    self.doc.correlation.clone(),
                );
                self.tasks.analysis.request(key, (), work);
            }
        }
        // σ left to the certified optimum (File ▸ New, start-up, a review without a
        // tolerance set) becomes it once the design's analysis is in; the window rebases
        // its history on it (it is no edit).
        if self.doc.sigma.is_none() && !self.recomputing() {
            let upper = self.design().allocation.sigma_upper;
            let optimum = self.analysis.optimum.as_ref().map(|o| o.evaluation.sigma);
            self.doc.sigma =
                Some(optimum.unwrap_or([upper; crate::analysis::sensitivity::N_KINDS]));
            self.review.adopted = true;
        }
        if let Some(spec) = &self.doc.compare {
            let key = self.compare_key();
            let asked = self.tasks.compare.started() == Some(&key);
            if self.tasks.compare.result_for(&key).is_none() && !asked {
                let work = crate::app::recompute::comparison(
                    spec.design.design(),
                    self.ring_grid(),
                    self.doc.correlation.clone(),
                );
                self.tasks.compare.request(key, (), work);
            }
        }
        let sigma = self.sigma();
        let cp = self.doc.cp.unwrap_or(1.0);
        let k = hash_of(&(self.derived.analysis_rev, sigma, cp));
        if k != self.derived.keys[0] {
            self.derived.contributions = self.analysis.contrib.evaluate(&sigma, cp);
            self.derived.keys[0] = k;
        }
        let clearance = f64::from(self.controls.clearance_mm);
        let k = hash_of(&(self.design_rev, &self.config.config, clearance));
        if k != self.derived.keys[1] {
            self.derived.collisions =
                interference::Parts::new(self.design(), &self.config.config).collisions(clearance);
            self.derived.keys[1] = k;
        }
        let k = self.ring_key();
        if k != self.derived.keys[2] {
            self.derived.ring = self.make_ring();
            self.derived.keys[2] = k;
        }
    }

    /// What the ring's field is made from: the analysis, the field, σ, and what the field
    /// shows beside them (B's ratio, the Monte Carlo yield, the calibration run).
    fn ring_key(&self) -> u64 {
        let field = self.field();
        let extra = match field {
            FieldKind::Calibration { .. } => hash_of(&(
                self.current_run().map(|r| r.design_rev),
                self.current_run().map(|r| format!("{:?}", r.input)),
            )),
            FieldKind::Yield => hash_of(&(self.mc_key(), self.montecarlo().is_some())),
            _ => hash_of(&(
                self.compare().map(|c| c.ratio),
                self.compare().map(|_| self.compare_key()),
                self.comparison().is_some(),
            )),
        };
        hash_of(&(self.derived.analysis_rev, field, self.sigma(), extra))
    }

    /// The ring's field: with a comparison whose ratio is shown and B's analysis in for
    /// A's current ring grid, σ_B/σ_A ([`RingField::for_view`]); else the map.
    fn make_ring(&self) -> RingField {
        let field = self.field();
        if let FieldKind::Calibration { after } = field {
            return self.calibration_ring(after);
        }
        if field == FieldKind::Yield {
            return match self.montecarlo() {
                Some(r) => RingField::yield_of(r),
                None => RingField::compute(
                    self.design(),
                    &self.analysis.ring_kinds,
                    FieldKind::Yield,
                    &self.sigma(),
                ),
            };
        }
        let b = (self.compare().filter(|s| s.ratio))
            .and(self.comparison())
            .map(|c| &c.ring);
        RingField::for_view(
            self.design(),
            &self.analysis.ring_kinds,
            b,
            field,
            &self.sigma(),
        )
    }

    /// The sweep of the task section for the design and clearance now, once it is in.
    pub fn sweep(&self) -> Option<&[SweepHit]> {
        (self.tasks.sweep.result_for(&self.sweep_key())).map(|h| h.as_slice())
    }

    /// The document's content keys, one per kind of input.
    pub fn keys(&self) -> Keys {
        Keys {
            design: self.design_rev,
            design_alone: self.design_key(),
            compare: self.compare_key(),
            mc: self.mc_key(),
            sweep: self.sweep_key(),
            assembly: self.assembly_key_now(),
        }
    }

    /// The assembly's key with Monte Carlo of `samples` a machine (0: none).
    pub fn assembly_key(&self, samples: usize) -> crate::app::assembly::AssemblyKey {
        use crate::analysis::distributions::Distribution;
        crate::app::assembly::AssemblyKey {
            design: self.design_key(),
            sigma: self.sigma(),
            assembly: self.doc.assembly.clone().unwrap_or_default(),
            monte_carlo: crate::analysis::montecarlo::MonteCarloSettings {
                samples,
                seed: self.controls.mc_seed,
                distribution: self
                    .doc
                    .distribution
                    .map(|d| d.unwrap_or(Distribution::Normal)),
                shift: self.doc.shift,
                parts: self.doc.parts.clone(),
                ..Default::default()
            },
        }
    }

    /// The assembly's key now: the run asked for last (with its Monte Carlo) while its
    /// inputs are the document's, else the one without Monte Carlo.
    pub fn assembly_key_now(&self) -> crate::app::assembly::AssemblyKey {
        let base = self.assembly_key(0);
        match self.tasks.assembly.started() {
            Some(k) if k.same_inputs(&base) => k.clone(),
            _ => base,
        }
    }

    /// What the Assembly panel shows: the result for the key now, else (while the
    /// machines' Monte Carlo runs) the one without it.
    pub fn assembly_view(&self) -> Option<&crate::app::assembly::AssemblyView> {
        let t = &self.tasks.assembly;
        t.result_for(&self.assembly_key_now())
            .or_else(|| t.result_for(&self.assembly_key(0)))
            .map(|v| v.as_ref())
    }

    /// Asks for the assembly of the inputs now (without Monte Carlo unless it was asked
    /// for), unless it is in or on its way: the Assembly panel asks while it is shown.
    pub fn request_assembly(&mut self) {
        let key = self.assembly_key_now();
        let t = &self.tasks.assembly;
        if t.result_for(&key).is_some() || t.started() == Some(&key) {
            return;
        }
        let work = crate::app::assembly::work(self.design().clone(), key.clone());
        self.tasks.assembly.request(key, (0, 0), work);
    }

    /// Starts the machines' Monte Carlo of `samples` each.
    pub fn start_assembly_mc(&mut self, samples: usize) {
        if samples < 2 {
            return;
        }
        let key = self.assembly_key(samples);
        let work = crate::app::assembly::work(self.design().clone(), key.clone());
        self.tasks.assembly.start(key, (0, 0), work);
    }

    /// Follows every task with the document's keys ([`super::tasks::Tasks::follow`]).
    pub(super) fn follow_tasks(&mut self) {
        let keys = self.keys();
        self.tasks.follow(&keys);
    }

    /// What a sweep is keyed by: the design and the clearance.
    pub fn sweep_key(&self) -> u64 {
        hash_of(&(self.design_key(), self.controls.clearance_mm))
    }
}
