//! The Calibration panel's state: the settings, the simulation's settings, a mapping
//! waiting, a loaded machine, command-through.

use super::run::CalRun;
use crate::calibration::{self, N_PARAMS, Settings};

/// The panel's state.
#[derive(Default)]
pub struct CalibState {
    /// How to calibrate while no measurements are loaded (the next load takes it; once
    /// loaded, the review's `[calibration]` holds it); the simulation's outlier rule and
    /// prior.
    pub settings: Settings,
    /// The simulation's settings.
    pub sim: Simulation,
    /// A foreign measurements file waiting for its column mapping to be checked.
    pub mapping: Option<Mapping>,
    /// A calibrated machine read from a TOML (its file), used when there is no run.
    pub loaded: Option<(String, [f64; N_PARAMS])>,
    /// The Configuration panel commands through the calibrated machine.
    pub command_through: bool,
    pub message: Option<String>,
}

impl CalibState {
    /// The calibrated machine to command through: the run's, else the loaded one.
    pub fn body<'a>(&'a self, run: Option<&'a CalRun>) -> Option<&'a [f64; N_PARAMS]> {
        run.map(|r| &r.cal().body)
            .or(self.loaded.as_ref().map(|l| &l.1))
    }
}

/// A simulated calibration's settings (the panel's "Before building").
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    pub seed: u64,
    pub noise_um: f64,
    pub poses: usize,
    /// Poses given a gross error of 1 mm.
    pub outliers: usize,
    /// Extra random poses measured and held out.
    pub held_out: usize,
}

impl Default for Simulation {
    fn default() -> Self {
        Self {
            seed: 0,
            noise_um: 0.0,
            poses: 60,
            outliers: 0,
            held_out: 0,
        }
    }
}

/// A measurements file whose columns are being mapped before it is loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct Mapping {
    pub path: std::path::PathBuf,
    pub preview: calibration::io::Preview,
    /// The mapping as the user has it (guessed from the names at first).
    pub layout: calibration::io::Layout,
    /// Why the file was not read as it is, or why the last mapping failed.
    pub message: String,
}
