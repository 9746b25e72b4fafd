//! What a calibration run calibrates: the review's measurements or a simulation.

use crate::calibration::Settings;
use crate::review::ReviewCalibration;

/// Azimuths of the before/after maps (as `calibrate --simulate`).
pub const AZIMUTHS: usize = 8;

/// What a run calibrates.
#[derive(Debug, Clone, PartialEq)]
pub enum CalInput {
    /// The review's measurements.
    Measured(ReviewCalibration),
    /// A random machine (±20 µm / µrad from the seed) measured at `poses` poses with
    /// Gaussian noise, `outliers` of them with a gross error of 1 mm, and `held_out` more
    /// random poses held out, as `calibrate --simulate --outliers --validate-poses`.
    Simulated {
        seed: u64,
        noise_um: f64,
        poses: usize,
        outliers: usize,
        held_out: usize,
        /// The outlier rule and the prior (no measuring frame to register).
        settings: Settings,
    },
}

impl CalInput {
    /// The label of row `row` (from 1) of the measurements: the file's id, else "".
    pub fn id(&self, row: usize) -> &str {
        match self {
            Self::Measured(c) => c.id(row),
            Self::Simulated { .. } => "",
        }
    }
}
