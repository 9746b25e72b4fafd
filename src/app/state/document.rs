//! The app state as a review document: opened from a review, written as one, its bookmarks
//! edited, its tolerance set saved and loaded.

use super::AppState;
use crate::analysis::allocation::{self, read_tolerances};
use crate::app::document::{ReviewState, SHOWN, absolute, relative_to_folder};
use crate::design::Design;
use crate::render::camera::ViewPreset;
use crate::review::{DesignSource, NamedConfiguration, Overrides, Place, Review, View};
use std::path::Path;

impl AppState {
    /// The state of a review opened from `path`.
    pub fn from_review(review: &Review, path: &Path) -> Self {
        let mut s = AppState::new(review.design.design());
        s.apply_review(review, path);
        s
    }

    /// Takes a review's design, tolerance set, configurations, configuration shown, map and
    /// view.
    pub fn apply_review(&mut self, review: &Review, path: &Path) {
        let design = review.design.design();
        if design != self.design {
            self.set_design(design);
        }
        self.review = ReviewState {
            name: review.name.clone(),
            path: path.display().to_string(),
            // Kept absolute: a Save As elsewhere writes it relative to the new folder.
            design_file: match &review.design {
                DesignSource::File { path: p, design } => {
                    let base = path.parent().unwrap_or(Path::new("."));
                    Some((absolute(&base.join(p)), design.clone()))
                }
                _ => None,
            },
            configurations: review.configurations.clone(),
            current: review.current.clone(),
            view: review.view.unwrap_or(View::Preset(ViewPreset::Iso)),
            view_request: Some(review.view.unwrap_or(View::Preset(ViewPreset::Iso))),
            tolerance_path: self.review.tolerance_path.clone(),
            new_name: String::new(),
            renaming: None,
            message: Some(format!("opened {}", path.display())),
            request: None,
            cp: review.cp,
            distribution: review.distribution,
            shift: review.shift,
            compare_path: self.review.compare_path.clone(),
            compare_message: None,
            optimisation: review
                .optimisation
                .clone()
                .zip(review.compare.as_ref().map(|c| c.design.design())),
            // Resolved against the review's folder when it was read; kept absolute.
            calibration: review.calibration.clone().map(|mut c| {
                self.calib.register = c.register;
                c.measurements = absolute(&c.measurements).into();
                c
            }),
        };
        // What the review leaves out takes the defaults of the one resolve the command line
        // and the report use: the certified optimum, the alpha map, the design's default
        // pose.
        let resolved = review.resolve(&Overrides::default());
        if let Ok(r) = &resolved {
            self.set_sigma(r.sigma);
            self.set_field(r.field);
        }
        self.set_compare(
            review
                .compare
                .as_ref()
                .map(|c| crate::app::compare::CompareSpec::of_review(c, path)),
        );
        match (review.current_configuration(), resolved) {
            (Some(c), _) => {
                if let Some(i) = self
                    .review
                    .configurations
                    .iter()
                    .position(|n| n.name == c.name)
                {
                    self.goto_configuration(i);
                }
            }
            (None, Ok(r)) => {
                let p = r.config.pose;
                self.config
                    .set_pose(&self.design, [p.theta0.to_degrees(), p.rho, p.z]);
                self.refresh_collisions();
            }
            (None, Err(_)) => {}
        }
    }

    /// The configuration shown, as a place (the motor angles).
    fn shown_place(&self) -> Place {
        Place::Angles(self.config.config.motors().0.map(f64::to_degrees))
    }

    /// Whether a bookmark stands for the configuration shown (its motor angles, mod 360°).
    fn is_shown(&self, c: &NamedConfiguration) -> bool {
        let Ok(config) = c.solve(&self.design) else {
            return false;
        };
        let (a, b) = (config.motors().0, self.config.config.motors().0);
        a.iter().zip(&b).all(|(x, y)| {
            let d = (x - y).rem_euclid(std::f64::consts::TAU);
            d.min(std::f64::consts::TAU - d) < 1e-9
        })
    }

    /// The review of what the user has: the design (as the file while unchanged), σ, the
    /// configurations with the one shown (added as [`SHOWN`] when it is no bookmark), the
    /// map and the view.
    pub fn to_review(&self) -> Review {
        self.to_review_at(Path::new(&self.review.path), true)
    }

    /// [`Self::to_review`] for a file written at `target`: the design file's path relative
    /// to `target`'s folder when it lies below it (absolute otherwise). Without `add_shown`
    /// the configuration shown is not added as a bookmark (the session store keeps it apart).
    pub fn to_review_at(&self, target: &Path, add_shown: bool) -> Review {
        let design = match &self.review.design_file {
            Some((path, d)) if *d == self.design => DesignSource::File {
                path: relative_to_folder(Path::new(path), target),
                design: d.clone(),
            },
            _ if self.design == Design::embedded() => DesignSource::Default,
            _ => DesignSource::Inline(self.design.clone()),
        };
        let mut configurations = self.review.configurations.clone();
        let named = |name: &str| configurations.iter().find(|n| n.name == name);
        let current = match self.review.current.as_deref().and_then(named) {
            Some(c) if self.is_shown(c) => Some(c.name.clone()),
            _ => match configurations.iter().find(|n| self.is_shown(n)) {
                Some(c) => Some(c.name.clone()),
                None if !add_shown => None,
                None => {
                    configurations.retain(|n| n.name != SHOWN);
                    configurations.push(NamedConfiguration {
                        name: SHOWN.into(),
                        place: self.shown_place(),
                    });
                    Some(SHOWN.into())
                }
            },
        };
        Review {
            name: self.review.name.clone(),
            design,
            sigma: Some(self.sigma),
            cp: self.review.cp,
            distribution: self.review.distribution,
            shift: self.review.shift,
            // Written as [sigma]: σ itself.
            from_tolerance_table: false,
            map: Some(self.field.saved()),
            view: Some(self.review.view),
            configurations,
            current,
            compare: self.compare.as_ref().map(|c| c.to_review_at(target)),
            optimisation: self
                .review
                .optimisation
                .as_ref()
                .filter(|(_, d)| self.compare.as_ref().is_some_and(|c| c.design == *d))
                .map(|(o, _)| o.clone()),
            calibration: self.review.calibration.as_ref().map(|c| {
                let mut c = c.clone();
                c.measurements = relative_to_folder(&c.measurements, target).into();
                c
            }),
        }
    }

    /// Bookmarks the configuration shown under `name` (trimmed; a name in use is refused).
    pub fn add_configuration(&mut self, name: &str) -> bool {
        let name = name.trim();
        if name.is_empty() || self.review.configurations.iter().any(|c| c.name == name) {
            self.review.message = Some(format!("'{name}': give a name not in use"));
            return false;
        }
        self.review.configurations.push(NamedConfiguration {
            name: name.to_string(),
            place: self.shown_place(),
        });
        self.review.current = Some(name.to_string());
        true
    }

    /// Renames configuration `i` (a name in use, or empty, is refused).
    pub fn rename_configuration(&mut self, i: usize, name: &str) -> bool {
        let name = name.trim();
        let taken = self
            .review
            .configurations
            .iter()
            .enumerate()
            .any(|(j, c)| j != i && c.name == name);
        if name.is_empty() || taken || i >= self.review.configurations.len() {
            self.review.message = Some(format!("'{name}': give a name not in use"));
            return false;
        }
        let old = std::mem::replace(&mut self.review.configurations[i].name, name.to_string());
        if self.review.current.as_deref() == Some(old.as_str()) {
            self.review.current = Some(name.to_string());
        }
        true
    }

    /// Deletes configuration `i`.
    pub fn delete_configuration(&mut self, i: usize) {
        if i < self.review.configurations.len() {
            let c = self.review.configurations.remove(i);
            if self.review.current.as_deref() == Some(c.name.as_str()) {
                self.review.current = None;
            }
        }
    }

    /// Moves configuration `i` one place up (`up`) or down.
    pub fn move_configuration(&mut self, i: usize, up: bool) {
        let n = self.review.configurations.len();
        let j = if up { i.checked_sub(1) } else { Some(i + 1) };
        if let Some(j) = j.filter(|j| *j < n && i < n) {
            self.review.configurations.swap(i, j);
        }
    }

    /// Shows configuration `i` (false, with the reason in the status, if it is unreachable
    /// for the current design).
    pub fn goto_configuration(&mut self, i: usize) -> bool {
        let Some(c) = self.review.configurations.get(i).cloned() else {
            return false;
        };
        let ok = match c.place {
            Place::Angles(a) => self.config.set_motors(&self.design, a),
            Place::Pose([x, y, z]) => {
                let rho = x.hypot(y);
                let theta0 = y.atan2(x).to_degrees();
                self.config.set_pose(&self.design, [theta0, rho, z])
            }
        };
        if ok {
            self.review.current = Some(c.name.clone());
            self.refresh_collisions();
        }
        ok
    }

    /// Clears the bookmark shown when the configuration has moved away from it.
    pub fn follow_configuration(&mut self) {
        if let Some(cur) = &self.review.current
            && !self
                .review
                .configurations
                .iter()
                .any(|c| &c.name == cur && self.is_shown(c))
        {
            self.review.current = None;
        }
    }

    /// Saves σ as a tolerances file (the `--tolerances` schema), atomically.
    pub fn save_tolerances(&mut self) {
        let path = self.review.tolerance_path.clone();
        self.review.message = Some(
            match crate::files::write_atomic(
                Path::new(&path),
                allocation::tolerances_toml(&self.sigma).as_bytes(),
            ) {
                Ok(()) => format!("saved {path}"),
                Err(e) => format!("could not save {path}: {e}"),
            },
        );
    }

    /// Loads σ from a tolerances file.
    pub fn load_tolerances(&mut self) {
        let path = self.review.tolerance_path.clone();
        match read_tolerances(Path::new(&path)) {
            Ok(sigma) => {
                self.set_sigma(sigma);
                self.review.message = Some(format!("loaded {path}"));
            }
            Err(e) => self.review.message = Some(e.to_string()),
        }
    }
}
