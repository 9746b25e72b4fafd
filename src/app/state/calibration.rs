//! The app state's calibration: measurements into the review, a run started and applied,
//! the before/after maps, the calibrated machine saved, loaded and commanded through.

use super::AppState;
use crate::app::calibration::{CalInput, Compensation};
use crate::app::io::{Read, Wrote};
use crate::calibration;
use crate::review::ReviewCalibration;
use crate::scene::{FieldKind, RingField};
use std::path::Path;

impl AppState {
    /// The register switch: the review's measurements' when loaded, else the default the
    /// next load takes.
    pub fn register(&self) -> bool {
        (self.doc.calibration.as_ref()).map_or(self.calib.register, |c| c.register)
    }

    /// Reads a measurements CSV into the review (an undoable edit, once read on the file
    /// job); a bad file changes nothing and the panel names the line.
    pub fn load_measurements(&mut self, path: &Path) {
        let register = self.calib.register;
        (self.tasks.files).read(path, Read::Measurements { register });
    }

    /// Takes measurements read from `path` (or says why they were not).
    pub(in crate::app) fn put_measurements(
        &mut self,
        path: &Path,
        read: Result<ReviewCalibration, String>,
    ) -> bool {
        match read {
            Ok(c) => {
                self.calib.message = Some(format!(
                    "{} measured poses from {}",
                    c.rows.len(),
                    path.display()
                ));
                self.doc.calibration = Some(c);
                true
            }
            Err(e) => {
                self.calib.message = Some(e);
                false
            }
        }
    }

    /// Starts calibrating the review's measurements, or a simulation.
    pub fn start_calibration(&mut self, simulate: bool) {
        let input = if simulate {
            CalInput::Simulated {
                seed: self.calib.seed,
                noise_um: self.calib.noise_um.clamp(0.0, 1e4),
                poses: self.calib.poses.clamp(2, calibration::io::MAX_ROWS),
            }
        } else {
            match &self.doc.calibration {
                // The review's register switch (the one value the panel shows and undo
                // restores).
                Some(c) => CalInput::Measured(c.clone()),
                None => {
                    self.calib.message = Some("load measurements first".into());
                    return;
                }
            }
        };
        let notify = self.recompute_notify();
        self.calib.start(
            self.design().clone(),
            self.design_rev,
            input,
            self.analysis.ring_kinds.grid.size,
            move || {
                if let Some(n) = &notify {
                    n();
                }
            },
        );
    }

    /// Applies a finished run: the before/after maps follow it.
    pub(in crate::app) fn poll_calibration(&mut self) {
        if self.calib.poll(self.design_rev) && matches!(self.field(), FieldKind::Calibration { .. })
        {
            self.refresh_ring();
        }
    }

    /// The ring's before/after field of the last run (uncoloured without one, or on
    /// another grid).
    pub(in crate::app) fn calibration_ring(&self, after: bool) -> RingField {
        let kind = FieldKind::Calibration { after };
        match &self.calib.result {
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

    /// Writes the run's calibrated machine as TOML (atomically, on the file job).
    pub fn save_calibration(&mut self, path: &Path) {
        let Some(r) = &self.calib.result else {
            self.calib.message = Some("nothing to save: run a calibration first".into());
            return;
        };
        let text = calibration::io::write_toml(&r.cal);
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
                self.calib.result = None;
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
        let body = self.calib.body()?;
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
