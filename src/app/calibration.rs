//! The Calibration panel's state and worker (docs/model.md §12): the built machine's
//! measurements (a CSV, kept in the review's `[calibration]` table) or a simulated
//! calibration of a random known machine, run on its own thread with progress and cancel
//! (the fit, then the position error before and after calibration over the ring's nodes
//! × 8 azimuths); a result for a design that has since changed is dropped. A calibrated
//! machine — the run's, or one loaded from a `calibrate --out` TOML — can command the
//! Configuration panel's pose through the compensated IK.

mod compensation;
mod input;
mod run;
mod state;

pub use compensation::Compensation;
pub use input::{AZIMUTHS, CalInput};
pub use run::{CalRun, CalTask, task, work};
pub use state::{CalibState, Mapping, Simulation};
