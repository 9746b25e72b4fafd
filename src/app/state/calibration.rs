//! The app state's calibration: measurements into the review, a run started and applied,
//! the before/after maps, the calibrated machine saved, loaded and commanded through.

use super::app_state::AppState;
use crate::app::calibration::{CalInput, Compensation, Mapping};
use crate::app::io::{Loaded, Read, Wrote};
use crate::calibration::{self, Settings, io::Layout};
use crate::scene::{FieldKind, RingField};
use std::path::Path;

impl AppState {
    /// How the measurements are calibrated: the review's `[calibration]` when loaded, else
    /// the defaults the next load takes.
    pub fn cal_settings(&self) -> Settings {
        (self.doc.calibration.as_ref()).map_or(self.calib.settings, |c| c.settings)
    }

    /// Sets how to calibrate: an undoable edit of the review's `[calibration]` when
    /// measurements are loaded, else the defaults the next load takes.
    pub fn set_cal_settings(&mut self, settings: Settings) {
        match &mut self.doc.calibration {
            Some(c) => c.settings = settings,
            None => self.calib.settings = settings,
        }
    }

    /// Reads a measurements file into the review by its header (an undoable edit, once
    /// read on the file job); a foreign header opens the column mapping first; a bad file
    /// changes nothing and the panel names the line.
    pub fn load_measurements(&mut self, path: &Path) {
        let what = Read::Measurements {
            layout: None,
            validate: None,
        };
        self.tasks.files.read(path, what);
    }

    /// Reads a measurements file by a column mapping and units (the mapping's "load"): the
    /// held-out file, if the review has one for this file, is read the same way.
    pub fn load_measurements_as(&mut self, path: &Path, layout: Layout) {
        let validate = (self.doc.calibration.as_ref())
            .filter(|c| c.measurements == path)
            .and_then(|c| c.validate.clone());
        let what = Read::Measurements {
            layout: Some(layout),
            validate,
        };
        self.tasks.files.read(path, what);
    }

    /// Opens the column mapping of the loaded measurements (to change it).
    pub fn remap_measurements(&mut self) {
        if let Some(c) = &self.doc.calibration {
            self.calib.mapping = None;
            let path = c.measurements.clone();
            let layout = c.layout.clone();
            self.tasks.files.read(&path, Read::Preview(layout));
        }
    }

    /// Reads held-out measurements (the same layout as the measurements) into the review.
    pub fn load_held_out(&mut self, path: &Path) {
        let Some(c) = &self.doc.calibration else {
            self.calib.message = Some("load the measurements first".into());
            return;
        };
        let what = Read::Measurements {
            layout: Some(c.layout.clone()),
            validate: Some(path.to_path_buf()),
        };
        let measurements = c.measurements.clone();
        self.tasks.files.read(&measurements, what);
    }

    /// Drops the held-out measurements from the review.
    pub fn clear_held_out(&mut self) {
        if let Some(c) = &mut self.doc.calibration {
            c.validate = None;
            c.held = None;
        }
    }

    /// Takes measurements read from `path` (or a foreign header to map, or says why they
    /// were not read); `mapped`: the read was by a mapping the user chose.
    pub(in crate::app) fn put_measurements(
        &mut self,
        path: &Path,
        mapped: bool,
        read: Result<Loaded, String>,
    ) -> bool {
        match read {
            Ok(Loaded::Measurements(mut c)) => {
                self.calib.message = Some(format!(
                    "{} measured poses from {}{}",
                    c.rows().len(),
                    path.display(),
                    match &c.held {
                        Some(h) => format!(", {} held out", h.rows.len()),
                        None => String::new(),
                    }
                ));
                c.settings = self.cal_settings();
                // Absolute, as every path of the document is (a box's path is relative to
                // the working directory, not to the review's folder).
                c.measurements = crate::review::absolute(&c.measurements);
                c.validate = c.validate.as_deref().map(crate::review::absolute);
                self.calib.mapping = None;
                self.doc.calibration = Some(c);
                true
            }
            Ok(Loaded::Foreign {
                preview,
                guess,
                message,
            }) => {
                self.calib.message = None;
                self.calib.mapping = Some(Mapping {
                    path: path.to_path_buf(),
                    preview,
                    layout: guess,
                    message,
                });
                false
            }
            Ok(_) => {
                self.calib.message = Some(format!("'{}' holds no measurements", path.display()));
                false
            }
            Err(e) => {
                // A mapping that did not read stays open with the reason.
                match &mut self.calib.mapping {
                    Some(m) if mapped && m.path == path => m.message = e,
                    _ => self.calib.message = Some(e),
                }
                false
            }
        }
    }

    /// Starts calibrating the review's measurements, or a simulation.
    pub fn start_calibration(&mut self, simulate: bool) {
        let input = if simulate {
            let c = &self.calib.sim;
            CalInput::Simulated {
                seed: c.seed,
                noise_um: c.noise_um.clamp(0.0, 1e4),
                poses: c.poses.clamp(2, calibration::io::MAX_ROWS),
                outliers: c.outliers.min(c.poses),
                held_out: c.held_out.min(calibration::io::MAX_ROWS),
                // The settings the panel shows (the review's once measurements are loaded);
                // a simulation has no measuring frame to register.
                settings: Settings {
                    register: false,
                    ..self.cal_settings()
                },
            }
        } else {
            match &self.doc.calibration {
                // The review's settings (the values the panel shows and undo restores).
                Some(c) => CalInput::Measured(c.clone()),
                None => {
                    self.calib.message = Some("load measurements first".into());
                    return;
                }
            }
        };
        let work = crate::app::calibration::work(
            self.design().clone(),
            self.design_key(),
            input,
            self.analysis.ring_kinds.grid.size,
        );
        self.tasks
            .calibrate
            .start(self.design_key(), ("fit", 0.0), work);
    }

    /// The last calibration run of the design as it is (kept by the design's key: after an
    /// edit it is the design before's, and an undo brings it back).
    pub fn calibration_run(&self) -> Option<&crate::app::calibration::CalRun> {
        (self.tasks.calibrate.result_for(&self.design_key())).map(|r| r.as_ref())
    }

    /// The ring's before/after field of the last run (uncoloured without one, or on
    /// another grid).
    pub(in crate::app) fn calibration_ring(&self, after: bool) -> RingField {
        let kind = FieldKind::Calibration { after };
        match self.current_run() {
            Some(r) if r.grid == self.analysis.ring_kinds.grid.size => RingField::from_values(
                kind,
                r.grid,
                if after {
                    r.nodes_after.clone()
                } else {
                    r.nodes_before.clone()
                },
            ),
            _ => RingField::compute(
                self.design(),
                &self.analysis.ring_kinds,
                kind,
                &self.sigma(),
            ),
        }
    }

    /// The calibration run, when it is of the measurements the review holds now (a run of
    /// measurements or settings since changed — or undone — is out of date: shown as such,
    /// never saved or commanded through).
    pub fn current_run(&self) -> Option<&crate::app::calibration::CalRun> {
        let key = self.design_key();
        self.calibration_run().filter(|r| {
            r.design_rev == key
                && match &r.input {
                    CalInput::Measured(c) => self.doc.calibration.as_ref() == Some(c),
                    _ => true,
                }
        })
    }

    /// The calibrated machine to command through: the current run's, else the loaded one.
    pub fn calibrated_body(&self) -> Option<&[f64; calibration::N_PARAMS]> {
        // A run made (for this design or another) is what commands; the loaded machine
        // only while there is none.
        match self.tasks.calibrate.latest() {
            Some(_) => self.current_run().map(|r| &r.cal().body),
            None => self.calib.loaded.as_ref().map(|l| &l.1),
        }
    }

    /// Writes the run's calibrated machine as TOML (atomically, on the file job).
    pub fn save_calibration(&mut self, path: &Path) {
        if self.calibration_run().is_some() && self.current_run().is_none() {
            self.calib.message = Some(
                "not saved: the measurements or how they are calibrated changed since this \
                 run (calibrate again)"
                    .into(),
            );
            return;
        }
        let Some(r) = self.calibration_run() else {
            self.calib.message = Some("nothing to save: run a calibration first".into());
            return;
        };
        let text = calibration::io::write_toml(r.cal());
        (self.tasks.files).write(path, Wrote::Machine, text.into_bytes());
    }

    /// Reads a calibrated machine (a `calibrate --out` TOML) to command through.
    pub fn load_calibration(&mut self, path: &Path) {
        self.tasks.files.read(path, Read::Machine);
    }

    /// Takes a calibrated machine read from `path` (or says why it was not).
    pub(in crate::app) fn put_machine(
        &mut self,
        path: &Path,
        read: Result<[f64; calibration::N_PARAMS], String>,
    ) {
        match read {
            Ok(body) => {
                self.calib.loaded = Some((path.display().to_string(), body));
                // The loaded machine is the one to command through now.
                self.tasks.calibrate.clear();
                self.calib.command_through = true;
                self.calib.message =
                    Some(format!("loaded the calibrated machine {}", path.display()));
            }
            Err(e) => self.calib.message = Some(e),
        }
    }

    /// For the Configuration panel: the compensated motor angles (degrees) for the pose
    /// shown, and the calibrated machine's P (mm) at the nominal and at the compensated
    /// angles; `None` without a calibrated machine.
    pub fn compensation(&self) -> Option<Result<Compensation, String>> {
        let body = self.calibrated_body()?;
        let c = &self.config.config;
        let target = c.frame.to_world(&c.local.p);
        Some((|| {
            let phi =
                calibration::compensated_ik(self.design(), body, [target.x, target.y, target.z])?;
            let cc = crate::kinematics::forward(self.design(), phi).map_err(|e| e.to_string())?;
            let at = |c: &crate::kinematics::Configuration| {
                calibration::exact_p(self.design(), c, body).map_err(|e| e.to_string())
            };
            Ok(Compensation {
                target: [target.x, target.y, target.z],
                nominal_deg: c.motors().0.map(f64::to_degrees),
                compensated_deg: phi.0.map(f64::to_degrees),
                p_nominal: at(c)?.into(),
                p_compensated: at(&cc)?.into(),
            })
        })())
    }
}
