//! The app state's analyses that run beside the editing: the live contributions and the
//! process capability, Monte Carlo, the review report and the design search on their
//! tasks, and applying a compared design (docs/cli.md "The desktop app").

use super::app_state::AppState;

impl AppState {
    /// Sets the process capability (drawing tolerances ±3·Cp·σ); `None` is 1.
    pub fn set_cp(&mut self, cp: Option<f64>) {
        self.doc.cp = cp.filter(|c| c.is_finite() && *c > 0.0);
    }

    /// What a Monte Carlo run for the current state is keyed by.
    pub fn mc_key(&self) -> crate::app::montecarlo::McKey {
        use crate::analysis::distributions::Distribution;
        crate::app::montecarlo::McKey {
            design_rev: self.design_rev,
            sigma: self.sigma(),
            settings: crate::analysis::montecarlo::MonteCarloSettings {
                samples: self.controls.mc_samples,
                seed: self.controls.mc_seed,
                distribution: self
                    .doc
                    .distribution
                    .map(|d| d.unwrap_or(Distribution::Normal)),
                shift: self.doc.shift,
                correlation: self.doc.correlation.clone(),
                parts: self.doc.parts.clone(),
                ..Default::default()
            },
        }
    }

    /// Starts Monte Carlo for the current design, σ and settings on its worker.
    pub fn start_montecarlo(&mut self, repaint: impl Fn() + Send + Sync + 'static) {
        if self.recomputing() {
            return;
        }
        use crate::app::task::AnyTask;
        self.tasks.mc.set_notify(Some(std::sync::Arc::new(repaint)));
        let key = self.mc_key();
        let first = (0, key.settings.samples);
        let work = crate::app::montecarlo::work(self.design().clone(), key.clone());
        self.tasks.mc.start(key, first, work);
    }

    /// Starts the review report of what is on screen, written to `path` (docs/cli.md
    /// "report"), on its worker.
    /// `saved`: the review has a file (its hash goes in; a review never saved is
    /// "unsaved").
    pub fn start_report(&mut self, path: &std::path::Path, saved: bool) {
        self.start_export(
            crate::app::report::ReportTarget::Html(path.to_path_buf()),
            saved,
        );
    }

    /// Starts the workbook of the report's tables (docs/cli.md "report", `--xlsx`) of what
    /// is on screen, written to `path`, on the report's worker.
    pub fn start_workbook(&mut self, path: &std::path::Path, saved: bool) {
        self.start_export(
            crate::app::report::ReportTarget::Workbook(path.to_path_buf()),
            saved,
        );
    }

    fn start_export(&mut self, target: crate::app::report::ReportTarget, saved: bool) {
        let (path, flag) = match &target {
            crate::app::report::ReportTarget::Html(p) => (p.clone(), "--out"),
            crate::app::report::ReportTarget::Workbook(p) => (p.clone(), "--xlsx"),
        };
        let review = self.to_review();
        // Read on the report's thread: the review file, and only the files that hold what
        // is on screen (the design file while the design is unchanged, B's file).
        // A review never saved has no file: whatever lies at its default path is not it.
        let review_file = saved.then_some(self.review.path.as_str());
        let mut read: Vec<String> = (review_file.into_iter())
            .chain(self.doc.design.file())
            .chain(self.compare().and_then(|c| c.design.file()))
            .map(str::to_string)
            .collect();
        // And the CAD meshes of the designs on screen.
        let b = self.compare().map(|c| c.design.as_design().meshes.files());
        for f in (self.design().meshes.files().into_iter()).chain(b.into_iter().flatten()) {
            if !read.contains(&f) {
                read.push(f);
            }
        }
        let inputs = crate::report::Inputs {
            review,
            files: Vec::new(),
            command: match review_file {
                Some(f) => format!(
                    "fullcircle report --review '{f}' {flag} '{}' (the review as saved; this \
                     report is of the app's review on screen)",
                    path.display()
                ),
                None => format!(
                    "none: the review is unsaved (save it, then fullcircle report --review \
                     FILE {flag} '{}')",
                    path.display()
                ),
            },
            unsaved: !saved,
        };
        let work =
            crate::app::report::work(inputs, read, crate::report::Settings::default(), target);
        self.tasks
            .report
            .start((), crate::app::report::first(), work);
    }

    /// Starts "Optimise dimensions…" from the current design on its worker.
    pub fn start_optimise(&mut self) {
        if self.recomputing() {
            return;
        }
        // The search's optimal cost is under the review's correlation.
        let settings = crate::analysis::design_opt::Settings {
            correlation: self.doc.correlation.clone(),
            ..self.controls.opt_settings.clone()
        };
        let work =
            crate::app::optimise::work(self.design().clone(), settings, self.doc.compare.clone());
        self.tasks.opt.start(self.design_rev, (0, f64::NAN), work);
    }

    /// Makes the compared design B the review's design (an undoable edit; A's file is let
    /// go, B keeps being compared until closed).
    pub fn apply_compare(&mut self) {
        if let Some(spec) = self.doc.compare.clone() {
            self.set_design_source(spec.design);
            self.set_compare(None);
        }
    }

    /// The last Monte Carlo result, when it belongs to the current design, σ and settings.
    pub fn montecarlo(&self) -> Option<&crate::analysis::montecarlo::MonteCarloResult> {
        self.tasks.mc.result_for(&self.mc_key()).map(|r| r.as_ref())
    }
}
