//! The app's whole state and its core logic.

use super::config::ConfigState;
use super::controls::{Controls, DesignEditor, GlyphSettings};
use super::derived::Derived;
use super::key::content_key;
use super::tasks::Tasks;
use crate::analysis::sensitivity::{N_KINDS, PoseField};
use crate::analysis::workspace::GridSize;
use crate::app::derived::Analysis;
use crate::design::Design;
use crate::review::{Compare, DesignSource, Review};
use crate::scene::interference;
use crate::scene::ring::RING_GRID;
use crate::scene::{FieldKind, RingField, Scene};

/// How the message of a design edit that removed bookmarks begins.
const BOOKMARKS_REMOVED: &str = "removed the bookmarks this design cannot reach";

/// The app's whole state: the document (the review, the core's type), the configuration
/// shown, what is derived from them, the background tasks and the controls' inputs.
pub struct AppState {
    /// The document: the review the app edits, undoes and saves, in the app's normal form
    /// (see [`crate::app::document`]): every saved field lives here and nowhere else.
    pub doc: Review,
    /// The key of what the design's results depend on: a hash of the design and the
    /// correlation of its sources ([`content_key`]). Results are stamped with it, so a
    /// result applies only to the state it was computed for, and an undo that brings the
    /// design back brings its results back with it.
    pub design_rev: u64,
    /// The review's file and the controls around it (path, view, messages, name boxes).
    pub review: crate::app::document::ReviewState,
    pub config: ConfigState,
    /// The design's analysis (of [`Derived::analysis_rev`]).
    pub analysis: Analysis,
    /// The Calibration panel: measurements or a simulation, the run on its worker, the
    /// calibrated machine to command through.
    pub calib: crate::app::calibration::CalibState,
    /// What is derived from the document (kept up to date by the state's methods).
    pub derived: Derived,
    /// The background tasks.
    pub tasks: Tasks,
    /// The inputs of the panels' controls.
    pub controls: Controls,
}

impl AppState {
    /// The design (A).
    pub fn design(&self) -> &Design {
        self.doc.design.as_design()
    }

    /// σ per kind, µm / µrad.
    pub fn sigma(&self) -> [f64; N_KINDS] {
        self.doc
            .sigma
            .unwrap_or([self.design().allocation.sigma_upper; N_KINDS])
    }

    /// The map on the ring.
    pub fn field(&self) -> FieldKind {
        self.doc.map.unwrap_or(FieldKind::Pose(PoseField::Alpha))
    }

    /// The comparison with a design B, if one is open.
    pub fn compare(&self) -> Option<&Compare> {
        self.doc.compare.as_ref()
    }

    /// The state for a design, tolerances at the certified optimum.
    pub fn new(design: Design) -> Self {
        let analysis = Analysis::new(&design);
        Self::with_analysis(design, analysis)
    }

    /// A fresh state for `design` (File ▸ New) without computing on the UI thread: the
    /// current state's analysis is kept when it is of the same design, else it stands in
    /// (marked out of date, [`Self::recomputing`]) while the design's own is computed on
    /// the recompute job, and σ becomes that analysis's certified optimum when it arrives.
    /// The jobs' repaint notices are kept.
    pub fn renew(&self, design: Design) -> Self {
        // A copy of the grids (milliseconds), not their computation; it keeps the key of
        // what it was computed for (an analysis still standing in stays marked so).
        let mut s = Self::with_analysis(design, self.analysis.clone());
        s.derived.analysis_rev = self.derived.analysis_rev;
        if let Some(n) = self.recompute_notify() {
            s.tasks.recompute.set_notify(n.clone());
            s.tasks.compare_worker.set_notify(n);
        }
        if s.recomputing() {
            s.controls.adopt_optimum = true;
            s.tasks.recompute.request(
                s.design_rev,
                (s.design().clone(), s.doc.correlation.clone()),
            );
        }
        s
    }

    /// The state for a design and its analysis, tolerances at the analysis's certified
    /// optimum.
    fn with_analysis(design: Design, analysis: Analysis) -> Self {
        let sigma = analysis
            .optimum
            .as_ref()
            .map(|o| o.evaluation.sigma)
            .unwrap_or([design.allocation.sigma_upper; N_KINDS]);
        let field = FieldKind::Pose(PoseField::Alpha);
        let ring = RingField::compute(&design, &analysis.ring_kinds, field, &sigma);
        let config = ConfigState::new(&design);
        let key = content_key(&design, Some(&Default::default()));
        let mut s = Self {
            controls: Controls {
                clearance_mm: 0.0,
                editor: DesignEditor {
                    draft: design.clone(),
                    error: None,
                    message: None,
                },
                pending_png: None,
                export_message: None,
                mc_samples: crate::analysis::montecarlo::DEFAULT_SAMPLES,
                mc_seed: 0,
                glyphs: GlyphSettings::default(),
                mark_worst: true,
                opt_settings: Default::default(),
                adopt_optimum: false,
            },
            doc: Review {
                design: DesignSource::Inline(design),
                sigma: Some(sigma),
                map: Some(field),
                ..Review::default()
            },
            design_rev: key,
            review: Default::default(),
            config,
            analysis,
            calib: Default::default(),
            derived: Derived {
                analysis_rev: key,
                ring,
                ring_key: None,
                collisions: Vec::new(),
                sweep: None,
                contributions: None,
                compare_rev: 0,
                compare_result: None,
                compare_grid: None,
            },
            tasks: Tasks::default(),
        };
        s.refresh_contributions();
        s.refresh_collisions();
        s
    }

    /// Sets the tolerances and recomputes the map (a Monte Carlo run for other tolerances
    /// is cancelled: its result would be dropped).
    pub fn set_sigma(&mut self, sigma: [f64; N_KINDS]) {
        // σ chosen: the optimum of an analysis still to come no longer replaces it.
        self.controls.adopt_optimum = false;
        if self.tasks.mc.running() && self.mc_key().sigma != sigma {
            self.tasks.mc.cancel();
        }
        let upper = self.design().allocation.sigma_upper;
        self.doc.sigma = Some(sigma.map(|s| {
            if s.is_finite() {
                s.clamp(1e-4, upper)
            } else {
                upper
            }
        }));
        self.refresh_ring();
        self.refresh_contributions();
    }

    /// Sets the field shown on the ring.
    pub fn set_field(&mut self, field: FieldKind) {
        self.doc.map = Some(field);
        self.refresh_ring();
    }

    /// The ring's field: with a comparison whose ratio is shown and B's analysis in for
    /// A's current ring grid, σ_B/σ_A ([`RingField::for_view`]); else the map.
    pub(super) fn refresh_ring(&mut self) {
        let field = self.field();
        if let FieldKind::Calibration { after } = field {
            self.derived.ring = self.calibration_ring(after);
            return;
        }
        if field == FieldKind::Yield {
            let key = self.mc_key();
            self.derived.ring = match self.tasks.mc.result_for(&key) {
                Some(r) => RingField::yield_of(r),
                None => RingField::compute(
                    self.design(),
                    &self.analysis.ring_kinds,
                    FieldKind::Yield,
                    &self.sigma(),
                ),
            };
            return;
        }
        let b = self
            .compare()
            .filter(|s| s.ratio)
            .and(self.derived.compare_result.as_deref())
            .map(|c| &c.ring);
        self.derived.ring = RingField::for_view(
            self.design(),
            &self.analysis.ring_kinds,
            b,
            field,
            &self.sigma(),
        );
    }

    /// `max_p σ(δα)`, `max_p σ(δφ)` over the 71×41 grid for the current tolerances.
    pub fn max_sigmas(&self) -> (f64, f64) {
        self.analysis.problem.max_sigmas(&self.sigma())
    }

    /// Recomputes the colliding pairs of the current configuration.
    pub fn refresh_collisions(&mut self) {
        self.derived.collisions = interference::Parts::new(self.design(), &self.config.config)
            .collisions(f64::from(self.controls.clearance_mm));
    }

    /// Sets the interference clearance (mm; negative or non-finite reads as 0) and
    /// rechecks; an earlier sweep no longer applies.
    pub fn set_clearance(&mut self, mm: f32) {
        self.controls.clearance_mm = if mm.is_finite() { mm.max(0.0) } else { 0.0 };
        self.refresh_collisions();
        self.derived.sweep = None;
    }

    /// Sweeps the task section for collisions.
    pub fn sweep_collisions(&mut self) {
        self.derived.sweep = Some(interference::sweep(
            self.design(),
            RING_GRID,
            f64::from(self.controls.clearance_mm),
        ));
    }

    /// The scene to draw: with a comparison, design B as a ghost at A's pose where B
    /// reaches it.
    pub fn scene(&self) -> Scene {
        let mut scene = Scene::new(
            self.design(),
            &self.config.config,
            Some(self.derived.ring.clone()),
        );
        scene = match (self.compare(), self.compare_config()) {
            (Some(spec), Some(Ok(b))) if spec.ghost => {
                scene.with_ghost(spec.design.as_design(), &b)
            }
            _ => scene,
        };
        if self.controls.glyphs.show
            && let Some(e) = self.error_at()
        {
            scene = scene.with_error_glyphs(&e, self.controls.glyphs.magnification);
        }
        if self.controls.mark_worst
            && let Some(c) = &self.derived.contributions
        {
            let w = &c.alpha;
            scene = scene.with_marker(
                w.worst_rho_mm,
                w.worst_z_mm,
                format!(
                    "worst σ(δα) node: ρ {:.0}, z {:.0} mm",
                    w.worst_rho_mm, w.worst_z_mm
                ),
            );
        }
        scene
    }

    /// The pose error at the configuration drawn (ellipsoid, tilt and spin σ), for σ and
    /// the position-only σ of [`Self::glyphs`].
    pub fn error_at(&self) -> Option<crate::analysis::contributions::ErrorAt> {
        crate::analysis::contributions::ErrorAt::of_correlated(
            self.design(),
            &self.config.config,
            &self.sigma(),
            self.controls.glyphs.position_sigma,
            &self.doc.correlation,
        )
        .ok()
    }

    /// Replaces the design (validated by the caller). The cheap parts (configuration,
    /// collisions) follow at once; the analysis (grids, problem, certified optimum,
    /// indices) is recomputed off the UI thread and applied by [`Self::tick`] when it
    /// arrives for the design still current ([`Self::recomputing`] until then). A GA run
    /// for the old design is cancelled and its result will be discarded.
    pub fn set_design(&mut self, design: Design) {
        // The design file stays the source while the design is the file's.
        let source = match &self.doc.design {
            DesignSource::File { design: d, .. } if *d == design => self.doc.design.clone(),
            _ => DesignSource::Inline(design),
        };
        self.set_design_source(source);
    }

    /// [`Self::set_design`] with where the design comes from (a design file, or inline).
    pub fn set_design_source(&mut self, source: DesignSource) {
        self.doc.design = source;
        self.follow_design();
        // The one bookmark rule (docs/cli.md "Review files"): a bookmark this design cannot
        // reach is removed, so what is saved can be reopened (undo brings it back).
        let outcome = crate::review::apply_bookmark_rule(
            self.doc.design.as_design(),
            &mut self.doc.configurations,
            &mut self.doc.current,
        );
        if !outcome.is_empty() {
            self.review.message = Some(format!(
                "{BOOKMARKS_REMOVED}: {}",
                outcome.removed.join(", ")
            ));
        }
    }

    /// Puts a design back as undo and redo do: what follows a new design follows, but not
    /// the bookmark rule (the document restored carries its own bookmarks) and no message
    /// about bookmarks.
    pub(crate) fn restore_design_source(&mut self, source: DesignSource) {
        self.doc.design = source;
        self.follow_design();
        if (self.review.message.as_deref()).is_some_and(|m| m.starts_with(BOOKMARKS_REMOVED)) {
            self.review.message = None;
        }
    }

    /// What follows a new design: the jobs told, the analysis asked for, σ within the
    /// new bound, the configuration, the editor, interference and B's analyses.
    fn follow_design(&mut self) {
        self.design_rev = content_key(self.design(), Some(&self.doc.correlation));
        // The one rule for every job (jobs::DesignBound), the state's and the registered.
        let rev = self.design_rev;
        for job in self.design_bound_jobs() {
            job.design_changed(rev);
        }
        for job in self.tasks.registered.iter_mut() {
            job.design_changed(rev);
        }
        // The calibration belongs to the design alone (not its correlation).
        let key = self.design_key();
        crate::app::jobs::DesignBound::design_changed(&mut self.calib, key);
        let design = self.design().clone();
        // Back to the design the analysis shown is of (an undo): nothing to recompute.
        if self.recomputing() {
            self.tasks.recompute.request(
                self.design_rev,
                (design.clone(), self.doc.correlation.clone()),
            );
        }
        let upper = design.allocation.sigma_upper;
        self.doc.sigma = Some(self.sigma().map(|s| s.min(upper)));
        self.config.redesign(&design);
        self.controls.editor.draft = design;
        self.controls.editor.error = None;
        self.refresh_collisions();
        self.derived.sweep = None;
        self.recompare();
    }

    /// Sets the correlation of the orientation sources (an undoable edit of the review's
    /// `[correlation]`): the analysis is recomputed under it off the UI thread, as after a
    /// design edit, and the GA, Monte Carlo and design runs for the old one are let go; a
    /// finished calibration (which does not depend on it) is kept.
    pub fn set_correlation(&mut self, correlation: crate::analysis::correlation::Correlation) {
        if correlation == self.doc.correlation {
            return;
        }
        self.doc.correlation = correlation;
        self.design_rev = content_key(self.design(), Some(&self.doc.correlation));
        let rev = self.design_rev;
        for job in self.design_bound_jobs() {
            job.design_changed(rev);
        }
        if self.recomputing() {
            self.tasks
                .recompute
                .request(rev, (self.design().clone(), self.doc.correlation.clone()));
        }
        self.recompare();
    }

    /// Every job whose runs are computed for a design and its correlation (what a change
    /// of either tells; the calibration, of the design alone, is told apart).
    fn design_bound_jobs(&mut self) -> [&mut dyn crate::app::jobs::DesignBound; 3] {
        [
            &mut self.tasks.worker,
            &mut self.tasks.mc,
            &mut self.tasks.opt,
        ]
    }

    /// The content key of the design alone (what a calibration run belongs to).
    pub fn design_key(&self) -> u64 {
        content_key(self.design(), None)
    }

    /// The repaint callback of the design recomputation (kept across File ▸ New).
    pub fn recompute_notify(&self) -> Option<std::sync::Arc<dyn Fn() + Send + Sync>> {
        self.tasks.recompute.notify()
    }

    /// Whether the analysis shown belongs to an earlier design (being recomputed).
    pub fn recomputing(&self) -> bool {
        self.derived.analysis_rev != self.design_rev
    }

    /// Applies a recomputed analysis if one arrived for the current design.
    fn poll_recompute(&mut self) {
        if let Some(analysis) = self.tasks.recompute.poll(self.design_rev) {
            self.analysis = *analysis;
            self.derived.analysis_rev = self.design_rev;
            if std::mem::take(&mut self.controls.adopt_optimum)
                && let Some(o) = &self.analysis.optimum
            {
                self.doc.sigma = Some(o.evaluation.sigma);
            }
            self.refresh_ring();
            self.refresh_contributions();
        }
        self.poll_compare();
        let key = self.mc_key();
        let arrived = self.tasks.mc.poll(&key);
        // The yield map follows its result, and clears when the settings it was for change.
        if self.field() == FieldKind::Yield
            && (arrived || self.derived.ring_key.as_ref() != Some(&key))
        {
            self.derived.ring_key = Some(key);
            self.refresh_ring();
        }
        self.tasks.report.poll();
        self.poll_calibration();
        // A search's result opens as design B in Compare, recorded with the settings it
        // ran with; a design B opened while it ran stays (the result waits in the Design
        // panel: "compare with it").
        if let Some(o) = self.tasks.opt.poll(self.design_rev) {
            let Some((st, compare_then)) = self.tasks.opt.started.clone() else {
                return;
            };
            if self.doc.compare.as_ref().map(|c| &c.design)
                != compare_then.as_ref().map(|c| &c.design)
            {
                self.review.compare_message = Some(
                    "the design search finished; design B was changed while it ran, so its \
                     result waits in the Design panel (compare with it)"
                        .into(),
                );
                return;
            }
            let record = crate::review::Optimisation {
                vary: st
                    .vary
                    .iter()
                    .map(|j| crate::analysis::design_opt::DIMENSIONS[*j].to_string())
                    .collect(),
                range_pct: 100.0 * st.range,
                grid: st.grid.to_string(),
                clearance_mm: st.clearance_mm,
                seed: st.seed,
                evaluations: o.evaluations,
                start_cost: o.start_cost,
                best_cost: o.best_cost,
            };
            self.set_compare(Some(Compare::of(DesignSource::Inline(o.best))));
            self.doc.optimisation = Some(record);
        }
    }

    /// Validates the editor's draft and, when valid and reachable, applies it.
    pub fn apply_draft(&mut self) -> bool {
        match self.controls.editor.draft.validate() {
            Err(e) => {
                self.controls.editor.error =
                    Some((e.field().unwrap_or("").to_string(), e.to_string()));
                false
            }
            Ok(()) => {
                let grid = crate::analysis::workspace::TaskGrid::new(
                    &self.controls.editor.draft,
                    GridSize { nr: 11, nz: 7 },
                );
                let reachable = grid
                    .nodes(&self.controls.editor.draft)
                    .iter()
                    .any(|n| n.result.is_ok());
                if !reachable {
                    self.controls.editor.error = Some((
                        "task.rho_min".into(),
                        "no node of the task section is reachable".into(),
                    ));
                    return false;
                }
                self.set_design(self.controls.editor.draft.clone());
                true
            }
        }
    }

    /// Starts the GA on the worker (cancelling any run in progress); not while the
    /// design's analysis is being recomputed (its problem would be the old design's).
    pub fn start_ga(&mut self, seed: u64, repaint: impl Fn() + Send + Sync + 'static) {
        if self.recomputing() {
            return;
        }
        self.tasks.worker.start(
            self.analysis.problem.clone(),
            seed,
            self.design_rev,
            repaint,
        );
    }

    /// Applies the GA's result to the tolerances, if it belongs to the current design.
    pub fn apply_ga_result(&mut self) -> bool {
        match self.tasks.worker.result_for(self.design_rev) {
            Some(sigma) => {
                self.set_sigma(sigma);
                true
            }
            None => false,
        }
    }

    /// What the jobs say failed (each job's last run).
    fn job_failures(&self) -> Vec<String> {
        use crate::app::calibration::CalStatus;
        use crate::app::montecarlo::McStatus;
        use crate::app::optimise::OptStatus;
        use crate::app::report::ReportStatus;
        use crate::app::worker::WorkerStatus;
        let mut out = Vec::new();
        if let WorkerStatus::Failed(e) = &self.tasks.worker.status {
            out.push(format!("the GA: {e}"));
        }
        if let McStatus::Failed(e) = &self.tasks.mc.status {
            out.push(format!("Monte Carlo: {e}"));
        }
        if let OptStatus::Failed(e) = &self.tasks.opt.status {
            out.push(format!("the design search: {e}"));
        }
        if let CalStatus::Failed(e) = &self.calib.status {
            out.push(format!("the calibration: {e}"));
        }
        if let ReportStatus::Failed(e) = &self.tasks.report.status {
            out.push(format!("the export: {e}"));
        }
        if let Some(e) = self.tasks.recompute.failure() {
            out.push(format!("the design's analysis: {e}"));
        }
        if let Some(e) = self.tasks.compare_worker.failure() {
            out.push(format!("design B's analyses: {e}"));
        }
        out
    }

    /// Per-frame bookkeeping: worker messages, the play path; a job that failed since the
    /// last frame is put in the status bar.
    pub fn tick(&mut self, dt: f64) {
        let failed = self.job_failures();
        self.tick_jobs(dt);
        for f in self.job_failures() {
            if !failed.contains(&f) {
                self.review.errors.push(f);
            }
        }
    }

    fn tick_jobs(&mut self, dt: f64) {
        self.poll_recompute();
        self.follow_configuration();
        self.tasks.worker.poll(self.design_rev);
        if self.config.playing {
            let t = self.config.path_t + dt / 20.0;
            let design = self.doc.design.as_design();
            self.config.set_path(design, t);
            self.refresh_collisions();
        }
    }
}

impl AppState {
    /// The global indices as CSV ([`GlobalIndices::to_csv`], as `sensitivity --csv`).
    pub fn indices_csv(&self) -> String {
        self.analysis.indices.to_csv()
    }

    /// Loads the design file at `path` into the editor (on the file job) and applies it
    /// when valid; the outcome goes to the editor's message.
    pub fn load_design_file(&mut self, path: &std::path::Path) {
        (self.tasks.files).read(path, crate::app::io::Read::EditorDesign);
    }

    /// Saves `design` (the one in use, the editor's draft, a search's result) at `path`,
    /// atomically (on the file job); the outcome goes to the editor's message.
    pub fn save_design_file(&mut self, design: &Design, path: &std::path::Path) {
        let text = design.to_toml_string();
        let what = crate::app::io::Wrote::EditorDesign;
        self.tasks.files.write(path, what, text.into_bytes());
    }

    /// Writes `text` to `path` atomically (on the file job); the export message says how
    /// it went.
    pub fn export_text(&mut self, path: String, text: &str) {
        let what = crate::app::io::Wrote::Export;
        (self.tasks.files).write(std::path::Path::new(&path), what, text.as_bytes().to_vec());
    }

    /// Writes the scene drawn (minus the overlay) as binary glTF to `path` (on the file job;
    /// docs/cli.md "glTF"): the same file `--headless --gltf` writes for this review.
    pub fn export_gltf(&mut self, path: String) {
        let meta = crate::gltf::Meta::of(self.design(), &self.config.config);
        match crate::gltf::to_glb(&self.scene(), &meta) {
            Ok(glb) => {
                let what = crate::app::io::Wrote::Export;
                (self.tasks.files).write(std::path::Path::new(&path), what, glb.bytes);
            }
            Err(e) => self.controls.export_message = Some(format!("{path}: {e}")),
        }
    }

    /// Exports the global indices as `<stem>-indices.csv`.
    pub fn export_indices_csv(&mut self, stem: &str) {
        let path = format!("{stem}-indices.csv");
        self.export_text(path, &self.indices_csv());
    }

    /// Exports the tolerances as `<stem>-tolerances.csv`.
    pub fn export_tolerances_csv(&mut self, stem: &str) {
        let path = format!("{stem}-tolerances.csv");
        self.export_text(path, &self.tolerances_csv());
    }

    /// The current tolerances as CSV (kind, unit, σ, ±3σ).
    pub fn tolerances_csv(&self) -> String {
        let mut out = String::from("kind,unit,sigma,tolerance\n");
        for (k, s) in self.sigma().into_iter().enumerate() {
            out.push_str(&format!(
                "{},{},{},{}\n",
                crate::error_model::sources::KINDS[k],
                crate::error_model::sources::kind_unit(k),
                s,
                3.0 * s
            ));
        }
        out
    }
}
