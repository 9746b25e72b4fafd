//! A calibration run as a task (docs/model.md §12): the fit, then the position error
//! before and after calibration over the ring's nodes × 8 azimuths, on its own thread with
//! progress and cancel, keyed by the design alone.

use super::input::{AZIMUTHS, CalInput};
use crate::analysis::workspace::{GridSize, TaskGrid};
use crate::app::jobs::Outcome;
use crate::app::task::{Run, Task};
use crate::calibration::compensate::{ErrorSummary, before_after_observed};
use crate::calibration::{self, Calibration, N_PARAMS, Settings, Study};
use crate::design::Design;
use rayon::prelude::*;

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

impl CalRun {
    /// The calibration.
    pub fn cal(&self) -> &Calibration {
        &self.study.fit.cal
    }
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
