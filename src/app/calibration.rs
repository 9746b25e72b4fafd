//! The Calibration panel's state and worker (docs/model.md §12): the built machine's
//! measurements (a CSV, kept in the review's `[calibration]` table) or a simulated
//! calibration of a random known machine, run on its own thread with progress and cancel
//! (the fit, then the position error before and after calibration over the ring's nodes
//! × 8 azimuths); a result for a design that has since changed is dropped. A calibrated
//! machine — the run's, or one loaded from a `calibrate --out` TOML — can command the
//! Configuration panel's pose through the compensated IK.

use super::jobs::{Job, Outcome, Update};
use crate::analysis::workspace::{GridSize, TaskGrid};
use crate::calibration::compensate::{ErrorSummary, before_after_observed};
use crate::calibration::{self, Calibration, N_PARAMS, Settings, Study};
use crate::design::Design;
use crate::review::ReviewCalibration;
use rayon::prelude::*;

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

/// A finished run.
#[derive(Debug, Clone, PartialEq)]
pub struct CalRun {
    /// The design revision it was computed for (a later design edit makes it stale).
    pub design_rev: u64,
    pub input: CalInput,
    /// The fit (of the poses the outlier rule kept), the prior, the held-out validation and
    /// the correlated pairs.
    pub study: Study,
    /// The simulated true machine.
    pub truth: Option<[f64; N_PARAMS]>,
    /// The simulated rows given a gross error (from 1).
    pub planted: Vec<usize>,
    /// Per ring node, worst over the azimuths (µm): before and after calibration.
    pub grid: GridSize,
    pub nodes_before: Vec<Option<f64>>,
    pub nodes_after: Vec<Option<f64>>,
    pub before: ErrorSummary,
    pub after: ErrorSummary,
}

/// Where a run is.
#[derive(Debug, Clone, PartialEq)]
pub enum CalStatus {
    Idle,
    Running { stage: &'static str, fraction: f64 },
    Cancelled,
    Done,
    Failed(String),
}

/// The panel's state.
pub struct CalibState {
    /// The run: a [`Job`] stamped with the design revision it calibrates.
    job: Job<u64, (&'static str, f64), Box<CalRun>>,
    pub status: CalStatus,
    pub result: Option<CalRun>,
    /// Results dropped because the design changed while they were computed.
    pub dropped: usize,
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

impl Default for CalibState {
    fn default() -> Self {
        Self {
            job: Job::new("calibrate"),
            status: CalStatus::Idle,
            result: None,
            dropped: 0,
            settings: Settings::default(),
            sim: Simulation::default(),
            mapping: None,
            loaded: None,
            command_through: false,
            message: None,
        }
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

/// The whole run, on the worker thread.
fn run(
    design: &Design,
    input: CalInput,
    grid: GridSize,
    progress: &(dyn Fn(&'static str, f64) -> bool + Sync),
) -> Result<CalRun, String> {
    let simulated;
    let held_sim;
    let mut planted = Vec::new();
    let (m, truth, settings, held): (&[calibration::Measurement], _, _, _) = match &input {
        CalInput::Measured(c) => (c.rows(), None, c.settings, c.held_rows()),
        CalInput::Simulated {
            seed,
            noise_um,
            poses,
            outliers,
            held_out,
            settings,
        } => {
            let truth = calibration::random_body(*seed, 20.0);
            let configs = calibration::simulated_poses(design, *poses);
            let mut m = calibration::measure(design, &configs, &truth, *noise_um, *seed)
                .map_err(|e| format!("the exact model: {e}"))?;
            let n = (*outliers).min(m.len());
            planted = calibration::add_gross_errors(&mut m, n, 1.0, *seed)
                .into_iter()
                .map(|i| i + 1)
                .collect();
            simulated = m;
            // Held-out poses as `calibrate --simulate --validate-poses`: random candidates
            // of the plan's grid, measured with the same noise.
            held_sim = if *held_out > 0 {
                let grid = calibration::plan::CANDIDATE_GRID;
                let p = calibration::plan::random_poses(design, grid, *held_out, seed ^ 0x5eed);
                Some(
                    calibration::measure(design, &p, &truth, *noise_um, seed ^ 0x5eed)
                        .map_err(|e| format!("the exact model: {e}"))?,
                )
            } else {
                None
            };
            let s = Settings {
                register: false,
                ..*settings
            };
            (&simulated[..], Some(truth), s, held_sim.as_deref())
        }
    };
    let study = calibration::study(design, m, settings, held, &|stage, f| {
        progress(stage, 0.3 * f)
    })
    .map_err(|e| e.to_string())?;
    let cal = &study.fit.cal;
    let observe = |f: f64| progress("before and after", 0.3 + 0.7 * f);
    // Before: the machine (true, else calibrated) commanded by the nominal IK; after: the
    // true machine by the compensated IK, or without a truth the calibrated prediction's σ.
    let reference = truth.unwrap_or(cal.body);
    let calibrated = truth.is_some().then_some(&cal.body);
    let ba = before_after_observed(design, &reference, calibrated, grid, AZIMUTHS, &observe)
        .ok_or("cancelled")?;
    let nodes_before: Vec<Option<f64>> = ba
        .nodes_before
        .iter()
        .map(|v| v.is_finite().then_some(*v))
        .collect();
    let (nodes_after, after) = if truth.is_some() {
        let v = ba
            .nodes_after
            .iter()
            .map(|v| v.is_finite().then_some(*v))
            .collect();
        (v, ba.after)
    } else {
        let task = TaskGrid::new(design, grid);
        let v: Vec<Option<f64>> = (0..grid.nodes())
            .into_par_iter()
            .map(|k| {
                nodes_before[k]?;
                let (rho, z) = task.point(k);
                let c = TaskGrid::configuration(design, rho, z).ok()?;
                let a0 = calibration::regressor(design, &c)?;
                // NaN (no noise estimate: no spare row) leaves the node uncoloured.
                let worst = (0..AZIMUTHS)
                    .map(|a| {
                        let th = std::f64::consts::TAU * a as f64 / AZIMUTHS as f64;
                        cal.p_sigma(&calibration::regressor_turned(&a0, th))
                    })
                    .try_fold(0.0, |m: f64, v| v.is_finite().then(|| m.max(v)))?;
                Some(worst)
            })
            .collect();
        let vals: Vec<f64> = v.iter().flatten().copied().collect();
        let summary = ErrorSummary::of(&vals);
        (v, summary)
    };
    Ok(CalRun {
        design_rev: 0,
        input,
        study,
        truth,
        planted,
        grid,
        nodes_before,
        nodes_after,
        before: ba.before,
        after,
    })
}

impl CalRun {
    /// The calibration.
    pub fn cal(&self) -> &Calibration {
        &self.study.fit.cal
    }
}

impl CalibState {
    /// Starts a run for `design` (revision `rev`), cancelling any in progress.
    pub fn start(
        &mut self,
        design: Design,
        rev: u64,
        input: CalInput,
        grid: GridSize,
        repaint: impl Fn() + Send + Sync + 'static,
    ) {
        self.job.set_notify(Some(std::sync::Arc::new(repaint)));
        self.status = CalStatus::Running {
            stage: "fit",
            fraction: 0.0,
        };
        let started = self.job.start(rev, move |ctx| {
            let progress = |stage: &'static str, f: f64| {
                ctx.progress((stage, f));
                !ctx.cancelled()
            };
            let r = run(&design, input, grid, &progress);
            if ctx.cancelled() {
                return Outcome::Cancelled;
            }
            match r {
                Ok(mut run) => {
                    run.design_rev = rev;
                    Outcome::Done(Box::new(run))
                }
                Err(e) => Outcome::Failed(e),
            }
        });
        if let Err(e) = started {
            self.status = CalStatus::Failed(e);
        }
    }

    /// Cancels the run in progress.
    pub fn cancel(&mut self) {
        if self.job.cancel() && self.running() {
            self.status = CalStatus::Cancelled;
        }
    }

    /// Whether a run is in progress.
    pub fn running(&self) -> bool {
        matches!(self.status, CalStatus::Running { .. })
    }

    /// Drains the messages; whether a result for revision `current` arrived (one for
    /// another revision is dropped).
    pub(crate) fn poll(&mut self, current: u64) -> bool {
        let mut arrived = false;
        for u in self.job.poll(&current) {
            match u {
                Update::Progress((stage, fraction)) if self.running() => {
                    self.status = CalStatus::Running { stage, fraction };
                }
                Update::Done(run) => {
                    self.status = CalStatus::Done;
                    self.result = Some(*run);
                    arrived = true;
                }
                Update::Dropped => self.status = CalStatus::Idle,
                Update::Cancelled => self.status = CalStatus::Cancelled,
                Update::Failed(e) => self.status = CalStatus::Failed(e),
                Update::Progress(_) => {}
            }
        }
        self.dropped = self.job.dropped;
        arrived
    }

    /// The calibrated machine to command through: the run's, else the loaded one.
    pub fn body(&self) -> Option<&[f64; N_PARAMS]> {
        self.result
            .as_ref()
            .map(|r| &r.cal().body)
            .or(self.loaded.as_ref().map(|l| &l.1))
    }
}

impl super::jobs::DesignBound for CalibState {
    /// A design edit (`rev`: the design's key): a finished run belongs to the design it
    /// was computed for — kept, but neither shown as current, saved nor commanded through
    /// until that design is back (an undo); a run in flight is dropped when it arrives.
    fn design_changed(&mut self, rev: u64) {
        match &self.result {
            Some(r) if r.design_rev != rev => {
                self.message = Some(
                    "the design changed: calibrate again (the last result is for the design \
                     before; undo brings it back)"
                        .into(),
                );
                if matches!(self.status, CalStatus::Done) {
                    self.status = CalStatus::Idle;
                }
            }
            Some(_) => self.message = None,
            None => {}
        }
    }
}

/// What commanding through a calibrated machine does at the pose shown.
#[derive(Debug, Clone, PartialEq)]
pub struct Compensation {
    pub target: [f64; 3],
    pub nominal_deg: [f64; 3],
    pub compensated_deg: [f64; 3],
    /// The calibrated machine's P at the nominal angles and at the compensated ones.
    pub p_nominal: [f64; 3],
    pub p_compensated: [f64; 3],
}
