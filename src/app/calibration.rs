//! The Calibration panel's state and worker (docs/model.md §12): the built machine's
//! measurements (a CSV, kept in the review's `[calibration]` table) or a simulated
//! calibration of a random known machine, run on its own thread with progress and cancel
//! (the fit, then the position error before and after calibration over the ring's nodes
//! × 8 azimuths); a result for a design that has since changed is dropped. A calibrated
//! machine — the run's, or one loaded from a `calibrate --out` TOML — can command the
//! Configuration panel's pose through the compensated IK.

use super::jobs::Outcome;
use super::task::{Run, Task};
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

/// The calibration's task: keyed by the design's content key (the design alone); its
/// progress is the stage and the fraction of it done.
pub type CalTask = Task<u64, (&'static str, f64), Box<CalRun>>;

/// The task, keeping the runs of the last four designs.
pub fn task() -> CalTask {
    Task::new("calibrate", "the calibration").keeping(4)
}

/// A run for `design` (key `rev`).
pub fn work(
    design: Design,
    rev: u64,
    input: CalInput,
    grid: GridSize,
) -> impl Run<u64, (&'static str, f64), Box<CalRun>> {
    move |ctx| {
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
    }
}

impl CalibState {
    /// The calibrated machine to command through: the run's, else the loaded one.
    pub fn body<'a>(&'a self, run: Option<&'a CalRun>) -> Option<&'a [f64; N_PARAMS]> {
        run.map(|r| &r.cal().body)
            .or(self.loaded.as_ref().map(|l| &l.1))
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
