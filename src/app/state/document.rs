//! The app state as a review document: opened from a review, written as one, its bookmarks
//! edited, its tolerance set saved and loaded.

use super::app_state::AppState;
use crate::analysis::allocation;
use crate::app::document::{ReviewState, SHOWN, absolute};
use crate::app::io::{Read, Wrote};
use crate::design::Design;
use crate::render::camera::ViewPreset;
use crate::review::{DesignSource, NamedConfiguration, Overrides, Place, Review, View};
use std::path::Path;

impl AppState {
    /// The state of a review opened from `path`.
    pub fn from_review(review: &Review, path: &Path) -> Self {
        let mut s = AppState::new(review.design.design());
        s.apply_review(review, path);
        s.derive();
        s
    }

    /// The document a review read from `path` makes (what counts as saved of the file; for
    /// `None`, a new review of the embedded design). Computes the design's analysis: on the
    /// start-up task, not a frame.
    pub fn saved_document(review: Option<(&Review, &Path)>) -> crate::app::document::Document {
        match review {
            Some((r, p)) => AppState::from_review(r, p).document(),
            None => AppState::new(Design::embedded()).document(),
        }
    }

    /// The state of a review opened from `path` with nothing computed on the caller's thread
    /// (the window at start-up): the analyses come from their tasks, and σ, where the review
    /// leaves it out, becomes the certified optimum when the analysis arrives.
    pub fn opening(review: &Review, path: &Path) -> Self {
        let mut s = AppState::standing_in(review.design.design());
        s.apply_review(review, path);
        s
    }

    /// Takes a review's design, tolerance set, configurations, configuration shown, map and
    /// view: the review becomes the document, in the app's normal form
    /// ([`crate::app::document`]).
    pub fn apply_review(&mut self, review: &Review, path: &Path) {
        let base = path.parent().unwrap_or(Path::new("."));
        // Kept absolute: a Save As elsewhere writes it relative to the new folder.
        let source = match &review.design {
            DesignSource::File { path: p, design } => DesignSource::File {
                path: absolute(&base.join(p)),
                design: design.clone(),
            },
            other => DesignSource::Inline(other.design()),
        };
        if source.as_design() != self.design() {
            self.set_design_source(source);
        } else {
            self.doc.design = source;
        }
        let view = review.view.unwrap_or(View::Preset(ViewPreset::Iso));
        self.review = ReviewState {
            path: path.display().to_string(),
            view,
            view_request: Some(view),
            message: Some(format!("opened {}", path.display())),
            errors: std::mem::take(&mut self.review.errors),
            ..ReviewState::default()
        };
        self.doc.name = review.name.clone();
        self.doc.configurations = review.configurations.clone();
        self.doc.current = review.current.clone();
        self.doc.distribution = review.distribution;
        // Read from absolute paths (the core's form): a Save As elsewhere writes them
        // relative to the new folder.
        self.doc.parts = review.parts.clone();
        self.doc.shift = review.shift;
        // The struts file's path is absolute, as the core reads it.
        self.doc.assembly = review.assembly.clone();
        self.doc.notes = review.notes.clone();
        // The [tolerance] table stays: the core writes it back while σ is what it gives.
        self.doc.tolerance = review.tolerance;
        self.doc.view = None;
        self.set_correlation(review.correlation.clone());
        // Resolved against the review's folder when it was read; kept absolute.
        self.doc.calibration = review.calibration.clone().map(|mut c| {
            self.calib.settings = c.settings;
            c.measurements = absolute(&c.measurements).into();
            c.validate = c.validate.as_deref().map(|v| absolute(v).into());
            c
        });
        // What the review leaves out takes the defaults of the one resolve the command line
        // and the report use: the certified optimum, the alpha map, the design's default
        // pose.
        // σ left out is left to the certified optimum of the design's analysis (taken from
        // its task when it is in, [`AppState::derive`]), never solved for here.
        let waiting = review.sigma.is_none();
        let resolved = review.resolve(&Overrides {
            sigma: waiting.then(|| self.sigma()),
            ..Overrides::default()
        });
        self.doc.cp = review.cp;
        if let Ok(r) = &resolved {
            self.set_sigma(r.sigma);
            self.set_field(r.field);
        }
        if waiting {
            // The certified optimum, once the analysis is in.
            self.doc.sigma = None;
        }
        self.set_compare(
            review
                .compare
                .as_ref()
                .map(|c| crate::app::compare::of_review(c, path)),
        );
        // After B is set (a new B clears it): the search that found B.
        self.doc.optimisation = review
            .optimisation
            .clone()
            .filter(|_| review.compare.is_some());
        match (review.current_configuration(), resolved) {
            (Some(c), _) => {
                if let Some(i) = self
                    .doc
                    .configurations
                    .iter()
                    .position(|n| n.name == c.name)
                {
                    self.goto_configuration(i);
                }
            }
            (None, Ok(r)) => {
                let p = r.config.pose;
                let design = self.doc.design.as_design();
                self.config
                    .set_pose(design, [p.theta0.to_degrees(), p.rho, p.z]);
            }
            (None, Err(_)) => {}
        }
    }

    /// The configuration shown, as a place (the motor angles).
    fn shown_place(&self) -> Place {
        Place::Angles(self.config.config.motors().0.map(f64::to_degrees))
    }

    /// The bookmark shown, if the configuration is still at it.
    pub fn shown_bookmark(&self) -> Option<String> {
        let named = |name: &str| self.doc.configurations.iter().find(|n| n.name == name);
        (self.doc.current.as_deref())
            .and_then(named)
            .filter(|c| self.is_shown(c))
            .map(|c| c.name.clone())
    }

    /// Whether a bookmark stands for the configuration shown (its motor angles, mod 360°).
    fn is_shown(&self, c: &NamedConfiguration) -> bool {
        let Ok(config) = c.solve(self.design()) else {
            return false;
        };
        let (a, b) = (config.motors().0, self.config.config.motors().0);
        a.iter().zip(&b).all(|(x, y)| {
            let d = (x - y).rem_euclid(std::f64::consts::TAU);
            d.min(std::f64::consts::TAU - d) < 1e-9
        })
    }

    /// The review of what the user has: the document, the configuration shown (added as
    /// [`SHOWN`] when it is no bookmark) and the view.
    pub fn to_review(&self) -> Review {
        self.to_review_at(Path::new(&self.review.path), true)
    }

    /// [`Self::to_review`] for a file written at `target` (the core's
    /// [`Review::to_toml_at`] writes its paths relative to `target`'s folder): the embedded
    /// design as none. Without `add_shown` the configuration shown is not added as a
    /// bookmark (the session store keeps it apart).
    pub fn to_review_at(&self, _target: &Path, add_shown: bool) -> Review {
        let mut review = self.doc.clone();
        review.design = match &self.doc.design {
            DesignSource::File { .. } => self.doc.design.clone(),
            d if *d.as_design() == Design::embedded() => DesignSource::Default,
            d => DesignSource::Inline(d.design()),
        };
        let named = |name: &str| review.configurations.iter().find(|n| n.name == name);
        review.current = match self.doc.current.as_deref().and_then(named) {
            Some(c) if self.is_shown(c) => Some(c.name.clone()),
            _ => match review.configurations.iter().find(|n| self.is_shown(n)) {
                Some(c) => Some(c.name.clone()),
                None if !add_shown => None,
                None => {
                    review.configurations.retain(|n| n.name != SHOWN);
                    review.configurations.push(NamedConfiguration {
                        name: SHOWN.into(),
                        place: self.shown_place(),
                    });
                    Some(SHOWN.into())
                }
            },
        };
        // σ still to become the certified optimum is written as none: the optimum.
        review.sigma = self.doc.sigma.map(|_| self.sigma());
        // Written as [sigma]: σ itself.
        review.map = Some(self.field().saved());
        review.view = Some(self.review.view);
        review.compare = (self.doc.compare.as_ref()).map(crate::app::compare::to_review);
        review
    }

    /// Bookmarks the configuration shown under `name` (trimmed; a name in use is refused).
    pub fn add_configuration(&mut self, name: &str) -> bool {
        let name = name.trim();
        if name.is_empty() || self.doc.configurations.iter().any(|c| c.name == name) {
            self.review.message = Some(format!("'{name}': give a name not in use"));
            return false;
        }
        self.doc.configurations.push(NamedConfiguration {
            name: name.to_string(),
            place: self.shown_place(),
        });
        self.doc.current = Some(name.to_string());
        true
    }

    /// Renames configuration `i` (a name in use, or empty, is refused).
    pub fn rename_configuration(&mut self, i: usize, name: &str) -> bool {
        let name = name.trim();
        let taken = self
            .doc
            .configurations
            .iter()
            .enumerate()
            .any(|(j, c)| j != i && c.name == name);
        if name.is_empty() || taken || i >= self.doc.configurations.len() {
            self.review.message = Some(format!("'{name}': give a name not in use"));
            return false;
        }
        let old = std::mem::replace(&mut self.doc.configurations[i].name, name.to_string());
        if self.doc.current.as_deref() == Some(old.as_str()) {
            self.doc.current = Some(name.to_string());
        }
        // The notes about it follow the new name.
        for n in &mut self.doc.notes {
            if n.configuration.as_deref() == Some(old.as_str()) {
                n.configuration = Some(name.to_string());
            }
        }
        true
    }

    /// Deletes configuration `i`.
    pub fn delete_configuration(&mut self, i: usize) {
        if i < self.doc.configurations.len() {
            let c = self.doc.configurations.remove(i);
            if self.doc.current.as_deref() == Some(c.name.as_str()) {
                self.doc.current = None;
            }
            self.doc.forget_gone_bookmarks_in_notes();
        }
    }

    /// Moves configuration `i` one place up (`up`) or down.
    pub fn move_configuration(&mut self, i: usize, up: bool) {
        let n = self.doc.configurations.len();
        let j = if up { i.checked_sub(1) } else { Some(i + 1) };
        if let Some(j) = j.filter(|j| *j < n && i < n) {
            self.doc.configurations.swap(i, j);
        }
    }

    /// Shows configuration `i` (false, with the reason in the status, if it is unreachable
    /// for the current design).
    pub fn goto_configuration(&mut self, i: usize) -> bool {
        let Some(c) = self.doc.configurations.get(i).cloned() else {
            return false;
        };
        let ok = match c.place {
            Place::Angles(a) => self.config.set_motors(self.doc.design.as_design(), a),
            Place::Pose([x, y, z]) => {
                let rho = x.hypot(y);
                let theta0 = y.atan2(x).to_degrees();
                self.config
                    .set_pose(self.doc.design.as_design(), [theta0, rho, z])
            }
        };
        if ok {
            self.doc.current = Some(c.name.clone());
        }
        ok
    }

    /// Clears the bookmark shown when the configuration has moved away from it.
    pub fn follow_configuration(&mut self) {
        if let Some(cur) = &self.doc.current
            && !self
                .doc
                .configurations
                .iter()
                .any(|c| &c.name == cur && self.is_shown(c))
        {
            self.doc.current = None;
        }
    }

    /// Saves σ as a tolerances file (the `--tolerances` schema), atomically (on the file
    /// job).
    pub fn save_tolerances(&mut self, path: &Path) {
        if let Some(why) = self.sigma_pending() {
            self.review.message = Some(why.into());
            return;
        }
        let text = allocation::tolerances_toml(&self.sigma());
        (self.tasks.files).write(path, Wrote::Tolerances, text.into_bytes());
    }

    /// Loads σ from a tolerances file (on the file job).
    pub fn load_tolerances(&mut self, path: &Path) {
        self.tasks.files.read(path, Read::Tolerances);
    }
}
