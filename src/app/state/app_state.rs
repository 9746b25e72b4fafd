//! The app's whole state and its core logic.

use super::config::ConfigState;
use super::controls::Controls;
use super::derived::Derived;
use super::editor::DesignEditor;
use super::glyphs::GlyphSettings;
use super::key::content_key;
use super::tasks::Tasks;
use crate::analysis::sensitivity::{N_KINDS, PoseField};
use crate::analysis::workspace::GridSize;
use crate::app::derived::Analysis;
use crate::design::Design;
use crate::review::{Compare, DesignSource, Review};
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
    pub analysis: std::sync::Arc<Analysis>,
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

    /// σ per kind, µm / µrad. While σ is left to the certified optimum still to come (the
    /// document's σ is none), the optimum of the analysis shown stands in (within the
    /// design's bound; the bound without one).
    pub fn sigma(&self) -> [f64; N_KINDS] {
        let upper = self.design().allocation.sigma_upper;
        self.doc
            .sigma
            .unwrap_or_else(|| match &self.analysis.optimum {
                Some(o) => o.evaluation.sigma.map(|s| s.min(upper)),
                None => [upper; N_KINDS],
            })
    }

    /// Why σ cannot be written yet: it is left to the certified optimum of an analysis
    /// still being computed.
    pub fn sigma_pending(&self) -> Option<&'static str> {
        self.doc.sigma.is_none().then_some(
            "σ becomes the certified optimum once the design's analysis is in: try again in a \
             moment",
        )
    }

    /// The map on the ring.
    pub fn field(&self) -> FieldKind {
        self.doc.map.unwrap_or(FieldKind::Pose(PoseField::Alpha))
    }

    /// The comparison with a design B, if one is open.
    pub fn compare(&self) -> Option<&Compare> {
        self.doc.compare.as_ref()
    }

    /// The state for a design, tolerances at the certified optimum (its analysis computed
    /// here, on the caller's thread: tools and tests; the window stands in instead,
    /// [`Self::standing_in`]).
    pub fn new(design: Design) -> Self {
        let analysis = std::sync::Arc::new(Analysis::new(&design));
        let mut s = Self::with_analysis(design, analysis.clone());
        s.tasks.analysis.insert(s.design_rev, analysis);
        s.derive();
        s
    }

    /// The state for a design with nothing computed on the caller's thread (the window at
    /// start-up): a coarse stand-in analysis, marked out of date ([`Self::recomputing`]),
    /// while the design's own is computed on its task; σ becomes its certified optimum
    /// when it arrives.
    pub fn standing_in(design: Design) -> Self {
        let analysis = std::sync::Arc::new(Analysis::stand_in(&design));
        let mut s = Self::with_analysis(design, analysis);
        s.derived.analysis_rev = 0;
        // σ is the certified optimum, once the analysis is in.
        s.doc.sigma = None;
        s.derive();
        s
    }

    /// A fresh state for `design` (File ▸ New) without computing on the UI thread: the
    /// design's analysis when this state has it (by content), else the current one stands
    /// in (marked out of date, [`Self::recomputing`]) while the design's own is computed on
    /// its task, and σ becomes that analysis's certified optimum when it arrives. The
    /// tasks' repaint notice is kept.
    pub fn renew(&self, design: Design) -> Self {
        let key = content_key(&design, Some(&Default::default()));
        let (analysis, rev) = match self.tasks.analysis.result_for(&key) {
            Some(a) => (a.clone(), key),
            // A stand-in keeps the key of what it was computed for.
            None => (self.analysis.clone(), self.derived.analysis_rev),
        };
        let mut s = Self::with_analysis(design, analysis.clone());
        s.derived.analysis_rev = rev;
        if rev == key {
            s.tasks.analysis.insert(key, analysis);
        }
        s.set_notify(self.notify());
        if s.recomputing() {
            s.doc.sigma = None;
        }
        s.derive();
        s
    }

    /// Gives every task the repaint notice (the window asks egui for a frame).
    pub fn set_notify(&mut self, notify: Option<std::sync::Arc<dyn Fn() + Send + Sync>>) {
        for t in self.tasks.all_mut() {
            t.set_notify(notify.clone());
        }
    }

    /// The tasks' repaint notice, if set.
    pub fn notify(&self) -> Option<std::sync::Arc<dyn Fn() + Send + Sync>> {
        self.tasks.analysis.notify()
    }

    /// The state for a design and its analysis, tolerances at the analysis's certified
    /// optimum.
    fn with_analysis(design: Design, analysis: std::sync::Arc<Analysis>) -> Self {
        let sigma = analysis
            .optimum
            .as_ref()
            .map(|o| o.evaluation.sigma)
            .unwrap_or([design.allocation.sigma_upper; N_KINDS]);
        let field = FieldKind::Pose(PoseField::Alpha);
        let ring = RingField::compute(&design, &analysis.ring_kinds, field, &sigma);
        let config = ConfigState::new(&design);
        let key = content_key(&design, Some(&Default::default()));
        Self {
            controls: Controls {
                clearance_mm: 0.0,
                primitives: false,
                mesh_drop: Vec::new(),
                meshes_reading: None,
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
            derived: Derived::new(key, ring),
            tasks: Tasks::default(),
        }
    }

    /// Sets the tolerances (non-finite or out-of-range values are clamped). What follows
    /// from them follows by content ([`Self::derive`]); a Monte Carlo run for other
    /// tolerances is cancelled when its task is next followed.
    pub fn set_sigma(&mut self, sigma: [f64; N_KINDS]) {
        // σ chosen (Some): the optimum of an analysis still to come no longer replaces it.
        let upper = self.design().allocation.sigma_upper;
        self.doc.sigma = Some(sigma.map(|s| {
            if s.is_finite() {
                s.clamp(1e-4, upper)
            } else {
                upper
            }
        }));
    }

    /// Sets the field shown on the ring.
    pub fn set_field(&mut self, field: FieldKind) {
        self.doc.map = Some(field);
    }

    /// `max_p σ(δα)`, `max_p σ(δφ)` over the 71×41 grid for the current tolerances.
    pub fn max_sigmas(&self) -> (f64, f64) {
        self.analysis.problem.max_sigmas(&self.sigma())
    }

    /// Sets the interference clearance (mm; negative or non-finite reads as 0); a sweep
    /// at another clearance no longer shows.
    pub fn set_clearance(&mut self, mm: f32) {
        self.controls.clearance_mm = if mm.is_finite() { mm.max(0.0) } else { 0.0 };
    }

    /// Sweeps the task section for collisions, on its task ([`Self::sweep`] once in).
    pub fn sweep_collisions(&mut self) {
        let work =
            crate::app::sweep::work(self.design().clone(), f64::from(self.controls.clearance_mm));
        self.tasks.sweep.start(self.sweep_key(), (), work);
    }

    /// The scene to draw: with a comparison, design B as a ghost at A's pose where B
    /// reaches it.
    pub fn scene(&self) -> Scene {
        let mut scene = Scene::new(
            self.design(),
            &self.config.config,
            Some(self.derived.ring.clone()),
        )
        .with_notes(self.design(), &self.config.config, &self.doc.notes, None);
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
        // A section cut stays within the new design's ring (so the review saves readable).
        let rho_max = self.doc.design.as_design().task.rho_max;
        if let Some(s) = &mut self.doc.section {
            s.offset_mm = s.offset_mm.clamp(-rho_max, rho_max);
        }
        self.follow_design();
        // The one bookmark rule (docs/cli.md "Review files"): a bookmark this design cannot
        // reach is removed, so what is saved can be reopened (undo brings it back).
        let outcome = crate::review::apply_bookmark_rule(
            self.doc.design.as_design(),
            &mut self.doc.configurations,
            &mut self.doc.current,
        );
        self.doc.forget_gone_bookmarks_in_notes();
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

    /// What follows a new design: its key, σ within the new bound, the configuration and
    /// the editor. The rest follows by content: the tasks with the new key, the derived
    /// values ([`Self::derive`]).
    fn follow_design(&mut self) {
        self.design_rev = content_key(self.design(), Some(&self.doc.correlation));
        let design = self.design().clone();
        let upper = design.allocation.sigma_upper;
        self.doc.sigma = (self.doc.sigma).map(|sigma| sigma.map(|s| s.min(upper)));
        self.config.redesign(&design);
        self.controls.editor.draft = design;
        self.controls.editor.error = None;
    }

    /// Sets the correlation of the orientation sources (an undoable edit of the review's
    /// `[correlation]`): the analysis is computed under it off the UI thread, as after a
    /// design edit; a finished calibration (which does not depend on it) is kept.
    pub fn set_correlation(&mut self, correlation: crate::analysis::correlation::Correlation) {
        self.doc.correlation = correlation;
        self.design_rev = content_key(self.design(), Some(&self.doc.correlation));
    }

    /// The content key of the design alone (what a calibration run belongs to).
    pub fn design_key(&self) -> u64 {
        content_key(self.design(), None)
    }

    /// Whether the analysis shown belongs to an earlier design (being recomputed).
    pub fn recomputing(&self) -> bool {
        self.derived.analysis_rev != self.design_rev
    }

    /// A design search's result that arrived: it opens as design B in Compare, recorded
    /// with the settings it ran with; a design B opened while it ran stays (the result
    /// waits in the Design panel: "compare with it").
    fn take_search(&mut self) {
        if !self.tasks.opt.take_arrived() {
            return;
        }
        let Some(search) = self.tasks.opt.result_for(&self.design_rev).cloned() else {
            return;
        };
        if self.doc.compare.as_ref().map(|c| &c.design)
            != search.compare.as_ref().map(|c| &c.design)
        {
            self.review.compare_message = Some(
                "the design search finished; design B was changed while it ran, so its \
                 result waits in the Design panel (compare with it)"
                    .into(),
            );
            return;
        }
        let (st, o) = (&search.settings, &search.outcome);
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
        self.set_compare(Some(Compare::of(DesignSource::Inline(o.best.clone()))));
        self.doc.optimisation = Some(record);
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

    /// Starts the GA on its task (cancelling any run in progress); not while the
    /// design's analysis is being recomputed (its problem would be the old design's).
    pub fn start_ga(&mut self, seed: u64, repaint: impl Fn() + Send + Sync + 'static) {
        if self.recomputing() {
            return;
        }
        use crate::app::task::AnyTask;
        self.tasks.ga.set_notify(Some(std::sync::Arc::new(repaint)));
        let settings = crate::app::ga::settings(seed);
        let first = crate::app::ga::first(&settings);
        let work = crate::app::ga::work(self.analysis.problem.clone(), settings);
        self.tasks.ga.start(self.design_rev, first, work);
    }

    /// The GA's σ for the current design, if a run for it finished.
    pub fn ga_result(&self) -> Option<[f64; N_KINDS]> {
        (self.tasks.ga.result_for(&self.design_rev)).map(|r| r.best.sigma)
    }

    /// Applies the GA's result to the tolerances, if it belongs to the current design.
    pub fn apply_ga_result(&mut self) -> bool {
        match self.ga_result() {
            Some(sigma) => {
                self.set_sigma(sigma);
                self.derive();
                true
            }
            None => false,
        }
    }

    /// What the tasks say failed (each task's last run).
    fn job_failures(&self) -> Vec<String> {
        self.tasks
            .all()
            .iter()
            .filter_map(|t| t.failure())
            .collect()
    }

    /// Reads the design's meshes as `change` leaves its table, on the mesh task (what
    /// arrives becomes the design's meshes: [`Self::take_meshes`]).
    ///
    /// While a reading runs, the change applies to the table it reads (which it replaces):
    /// two edits in a row both arrive.
    pub fn load_meshes_with(&mut self, change: impl FnOnce(&mut crate::mesh::spec::MeshTable)) {
        let mut table = (self.controls.meshes_reading.clone())
            .filter(|_| self.tasks.meshes.running())
            .unwrap_or_else(|| self.design().meshes.clone());
        change(&mut table);
        table.loaded = None;
        if table.parts.is_empty() {
            self.tasks.meshes.cancel();
            self.controls.meshes_reading = None;
            return self.clear_meshes(None);
        }
        let n = table.files().len();
        self.controls.meshes_reading = Some(table.clone());
        let work = crate::app::meshes::work(table);
        self.tasks.meshes.start(self.design_key(), (0, n), work);
    }

    /// Clears one part's mesh (`Some`) or all: nothing is read again (but while a reading
    /// runs, the part leaves the table it reads).
    pub fn clear_meshes(&mut self, solid: Option<crate::clearance::Solid>) {
        if let Some(s) = solid
            && self.tasks.meshes.running()
        {
            return self.load_meshes_with(|t| {
                t.parts.remove(&s);
            });
        }
        self.tasks.meshes.cancel();
        self.controls.meshes_reading = None;
        let mut d = self.design().clone();
        match solid {
            Some(s) => {
                d.meshes.parts.remove(&s);
                d.meshes.loaded = (d.meshes.loaded.as_ref())
                    .filter(|_| !d.meshes.parts.is_empty())
                    .map(|l| std::sync::Arc::new(l.without(s)));
            }
            None => {
                d.meshes.parts.clear();
                d.meshes.loaded = None;
            }
        }
        self.adopt_meshes(d);
    }

    /// The design with its meshes changed becomes the design; the editor keeps what is
    /// being typed in it (and its message), with the new meshes.
    fn adopt_meshes(&mut self, d: Design) {
        let editor = self.controls.editor.clone();
        let meshes = d.meshes.clone();
        self.set_design(d);
        self.controls.editor = editor;
        self.controls.editor.draft.meshes = meshes;
    }

    /// Meshes that arrived for the design shown become its meshes.
    fn take_meshes(&mut self) {
        if !self.tasks.meshes.running() {
            self.controls.meshes_reading = None;
        }
        if !self.tasks.meshes.take_arrived() {
            return;
        }
        if let Some(t) = self.tasks.meshes.result_for(&self.design_key()).cloned() {
            let mut d = self.design().clone();
            d.meshes = (*t).clone();
            self.adopt_meshes(d);
        }
    }

    /// Follows the tasks (what arrived is taken, stale runs cancelled; a task that failed
    /// is put in the status bar) and derives what changed. Once a frame: a result never
    /// arrives in the middle of a command (it would join the command's undo step).
    pub fn settle(&mut self) {
        let failed = self.job_failures();
        self.follow_tasks();
        self.take_search();
        self.take_meshes();
        self.derive();
        for f in self.job_failures() {
            if !failed.contains(&f) {
                self.review.errors.push(f);
            }
        }
    }

    /// Per-frame bookkeeping: the play path, the tasks followed, the derived values.
    pub fn tick(&mut self, dt: f64) {
        self.follow_configuration();
        if self.config.playing {
            let t = self.config.path_t + dt / 20.0;
            let design = self.doc.design.as_design();
            self.config.set_path(design, t);
        }
        self.settle();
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
        // The meshes' paths relative to the file written.
        let folder = crate::review::absolute(path.parent().unwrap_or(std::path::Path::new(".")));
        let text = design.to_toml_in(&folder);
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
        let scene = self.scene();
        // Encoded on the file job.
        let what = crate::app::io::Wrote::Export;
        (self.tasks.files).write_with(std::path::Path::new(&path), what, move || {
            crate::gltf::to_glb(&scene, &meta)
                .map(|glb| glb.bytes)
                .map_err(|e| e.to_string())
        });
    }

    /// Exports the global indices as `<stem>-indices.csv`.
    pub fn export_indices_csv(&mut self, stem: &str) {
        let path = format!("{stem}-indices.csv");
        self.export_text(path, &self.indices_csv());
    }

    /// Exports the tolerances as `<stem>-tolerances.csv`.
    pub fn export_tolerances_csv(&mut self, stem: &str) {
        if let Some(why) = self.sigma_pending() {
            self.controls.export_message = Some(why.into());
            return;
        }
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
