//! How loose the struts may be when they are matched (docs/model.md §16): batches of `N`
//! struts drawn `d ~ N(0, σ_s²)`, measured with noise `N(0, u²)`, `P = ⌊N(1 − F)/2⌋` pairs
//! chosen by the `rss` rule on the measured values; the largest `σ_s` whose pooled 99.73 %
//! quantile of the true `|Δld|` stays within `3σ*`, against `σ*/√2` for random pairing.

use super::machines::AssemblyError;
use super::pairing::{self, Objective};
use crate::analysis::montecarlo::{QUANTILE, top_count};
use crate::analysis::sensitivity::N_KINDS;
use crate::analysis::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use crate::error_model::sources::{kind_index, source_index};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution as _, StandardNormal};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// The table's batch sizes and spare fractions.
pub const TABLE_BATCHES: [usize; 5] = [6, 12, 24, 48, 96];
pub const TABLE_SPARES: [f64; 3] = [0.0, 1.0 / 6.0, 1.0 / 3.0];
/// The most struts a plan simulates (batches × batch): their two draws (true deviation and
/// noise) and the pooled differences of their pairs are held, 20 bytes a strut (40 MB).
pub const MAX_SIMULATED: usize = 2_000_000;
/// The most steps of the pairing's dynamic programme a trial may take (`K · N · P`): about
/// a second on one core; a plan with an uncertain measurement takes some 40 trials.
pub const MAX_WORK: f64 = 1e9;

/// A plan's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSettings {
    /// `N`, struts measured in a batch.
    pub batch: usize,
    /// `F`, the share of a batch that may be left unused.
    pub spares: f64,
    /// `u`, the measurement's standard uncertainty, µm.
    pub u_um: f64,
    /// `K`, batches simulated.
    pub batches: usize,
    pub seed: u64,
}

impl Default for PlanSettings {
    fn default() -> Self {
        Self {
            batch: 24,
            spares: 1.0 / 6.0,
            u_um: 0.0,
            batches: 2000,
            seed: 0,
        }
    }
}

impl PlanSettings {
    /// The pairs a batch makes: `⌊N (1 − F)/2⌋` (an exact fraction such as 1/6 of 24 is
    /// not lost to rounding).
    pub fn pairs(&self) -> usize {
        ((self.batch as f64 * (1.0 - self.spares)) / 2.0 + 1e-9).floor() as usize
    }

    /// Checks every setting: [`Self::check_values`] and the size of the simulation.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        self.check_values()?;
        self.check_size()
    }

    /// Checks the batch, the spares and the uncertainty each on its own (what a review's
    /// `[assembly]` holds): the setting's name (`batch`, `spares`, `u_um`) and why, the
    /// message starting with the value given.
    pub fn check_values(&self) -> Result<(), (&'static str, String)> {
        if !(2..=10_000).contains(&self.batch) {
            return Err((
                "batch",
                format!("{}: a batch holds 2 to 10,000 struts", self.batch),
            ));
        }
        if !(self.spares.is_finite() && (0.0..=0.9).contains(&self.spares)) {
            return Err((
                "spares",
                format!(
                    "{}: the share of spare struts must be in [0, 0.9]",
                    self.spares
                ),
            ));
        }
        if !(self.u_um.is_finite() && self.u_um >= 0.0) {
            return Err((
                "u_um",
                format!(
                    "{}: the measurement uncertainty must be a number ≥ 0 µm",
                    self.u_um
                ),
            ));
        }
        if self.pairs() == 0 {
            return Err((
                "spares",
                format!(
                    "{} of a batch of {}: no pair is made",
                    self.spares, self.batch
                ),
            ));
        }
        Ok(())
    }

    /// Checks the size of the simulation (`batches`): at most [`MAX_SIMULATED`] struts and
    /// [`MAX_WORK`] steps a trial.
    pub fn check_size(&self) -> Result<(), (&'static str, String)> {
        if self.batches == 0 {
            return Err(("batches", "0: simulate at least one batch".into()));
        }
        if self.batches.saturating_mul(self.batch) > MAX_SIMULATED {
            return Err((
                "batches",
                format!(
                    "{}: {} batches of {} struts are more than {MAX_SIMULATED} struts to simulate",
                    self.batches, self.batches, self.batch
                ),
            ));
        }
        let work = (self.batches as f64) * (self.batch as f64) * (self.pairs() as f64);
        if work > MAX_WORK {
            return Err((
                "batches",
                format!(
                    "{}: pairing {} batches of {} struts takes {work:.1e} steps a trial, more than {MAX_WORK:.0e}; simulate fewer batches or smaller ones",
                    self.batches, self.batches, self.batch
                ),
            ));
        }
        Ok(())
    }

    /// Checks the size of the table's largest cell (batches of the table's largest size,
    /// no spares) with these batches.
    pub fn check_table(&self) -> Result<(), (&'static str, String)> {
        let largest = TABLE_BATCHES.iter().copied().max().unwrap_or(self.batch);
        PlanSettings {
            batch: largest,
            spares: 0.0,
            ..*self
        }
        .check_size()
        .map_err(|(key, m)| (key, format!("{m} (the table's batches of {largest})")))
    }
}

/// One strut type's plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanKind {
    /// `σ*` of the kind's `Δld` in the tolerance set, µm.
    pub sigma_star_um: f64,
    /// `σ*/√2`: each strut's σ when struts are paired at random.
    pub strut_sigma_random_um: f64,
    /// The largest strut σ that matched pairs allow.
    pub strut_sigma_matched_um: f64,
    /// `strut_sigma_matched / strut_sigma_random`.
    pub loosening: f64,
    /// The root-mean-square `Δla` of the chosen pairs (random: `σ_s/√2`; matched: from the
    /// simulation at the matched σ), µm.
    pub dla_sigma_random_um: f64,
    pub dla_sigma_matched_um: f64,
}

/// A table cell: the loosening of both types at one batch and spare share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanCell {
    pub batch: usize,
    pub spares: f64,
    pub loosening12: f64,
    pub loosening3: f64,
}

/// A plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub settings: PlanSettings,
    pub dld12: PlanKind,
    pub dld3: PlanKind,
    /// The worst node's σ(Δr) of the `Δla` sources, random and matched struts, µm.
    pub rms_r_worst_um_random: f64,
    pub rms_r_worst_um_matched: f64,
    /// Over [`TABLE_BATCHES`] × [`TABLE_SPARES`] (empty unless asked for).
    pub table: Vec<PlanCell>,
}

/// The standard normal draws of every batch: `(z, w)` for the struts' true deviations
/// (`σ_s z`) and their measurement noise (`u w`), the same for every `σ_s` tried, so the
/// quantile is a deterministic function of `σ_s` (common random numbers); batch `b`'s
/// stream is ChaCha8 seeded with `seed` on stream `b`.
struct Draws {
    n: usize,
    p: usize,
    z: Vec<f64>,
    w: Vec<f64>,
}

impl Draws {
    fn new(s: &PlanSettings) -> Self {
        let n = s.batch;
        let (z, w): (Vec<Vec<f64>>, Vec<Vec<f64>>) = (0..s.batches)
            .into_par_iter()
            .map(|b| {
                let mut rng = ChaCha8Rng::seed_from_u64(s.seed);
                rng.set_stream(b as u64);
                let z: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
                let w: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
                (z, w)
            })
            .unzip();
        Self {
            n,
            p: s.pairs(),
            z: z.concat(),
            w: w.concat(),
        }
    }

    /// The pooled 99.73 % quantile of the true `|Δld|` of every chosen pair, and the
    /// root-mean-square `Δla`, at strut σ `sigma` and uncertainty `u`.
    fn quantile(&self, sigma: f64, u: f64) -> (f64, f64) {
        let per: Vec<(Vec<f64>, f64)> = self
            .z
            .par_chunks(self.n)
            .zip(self.w.par_chunks(self.n))
            .map(|(z, w)| {
                let measured: Vec<f64> = z.iter().zip(w).map(|(z, w)| sigma * z + u * w).collect();
                let pairs = pairing::pair(&measured, self.p, Objective::Rss)
                    .expect("a batch makes its pairs")
                    .pairs;
                let dld = pairs
                    .iter()
                    .map(|[a, b]| sigma * (z[*a] - z[*b]).abs())
                    .collect();
                let la2 = pairs
                    .iter()
                    .map(|[a, b]| (0.5 * sigma * (z[*a] + z[*b])).powi(2))
                    .sum::<f64>();
                (dld, la2)
            })
            .collect();
        let la2: f64 = per.iter().map(|(_, s)| s).sum();
        let mut all: Vec<f64> = per.into_iter().flat_map(|(d, _)| d).collect();
        let count = all.len();
        // The nearest-rank quantile: the value of rank ⌈q n⌉.
        let k = count - top_count(count, QUANTILE);
        let (_, q, _) = all.select_nth_unstable_by(k, f64::total_cmp);
        (*q, (la2 / count as f64).sqrt())
    }
}

/// The plan of one strut type of tolerance `sigma_star` (σ of its `Δld`).
pub fn plan_kind(
    sigma_star: f64,
    settings: &PlanSettings,
    cancel: &AtomicBool,
) -> Result<PlanKind, AssemblyError> {
    settings
        .check()
        .map_err(|(key, message)| AssemblyError::Setting { key, message })?;
    let draws = Draws::new(settings);
    plan_kind_on(&draws, sigma_star, settings.u_um, cancel)
}

fn plan_kind_on(
    draws: &Draws,
    sigma_star: f64,
    u: f64,
    cancel: &AtomicBool,
) -> Result<PlanKind, AssemblyError> {
    let target = 3.0 * sigma_star;
    let random = sigma_star / std::f64::consts::SQRT_2;
    let matched = if u == 0.0 {
        // q scales with σ_s exactly when the measurement is exact.
        target / draws.quantile(1.0, 0.0).0
    } else {
        // The largest σ_s with q(σ_s) ≤ 3σ*: bracket by doubling, then bisect (geometric).
        let q = |s: f64| draws.quantile(s, u).0;
        let (mut lo, mut hi) = (random, random);
        while q(hi) <= target {
            if cancel.load(Ordering::Relaxed) {
                return Err(AssemblyError::Cancelled);
            }
            hi *= 2.0;
            if hi > 1e9 * random {
                break;
            }
        }
        while q(lo) > target {
            if cancel.load(Ordering::Relaxed) {
                return Err(AssemblyError::Cancelled);
            }
            lo /= 2.0;
            if lo < 1e-9 * random {
                break;
            }
        }
        for _ in 0..40 {
            if cancel.load(Ordering::Relaxed) {
                return Err(AssemblyError::Cancelled);
            }
            let mid = (lo * hi).sqrt();
            if q(mid) <= target {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi / lo < 1.0 + 1e-9 {
                break;
            }
        }
        lo
    };
    if cancel.load(Ordering::Relaxed) {
        return Err(AssemblyError::Cancelled);
    }
    let (_, dla) = draws.quantile(matched, u);
    Ok(PlanKind {
        sigma_star_um: sigma_star,
        strut_sigma_random_um: random,
        strut_sigma_matched_um: matched,
        loosening: matched / random,
        dla_sigma_random_um: random / std::f64::consts::SQRT_2,
        dla_sigma_matched_um: dla,
    })
}

/// The plan for the tolerance set `sigma` (σ*(dld12), σ*(dld3)) on `design`: both types,
/// the position error of their `Δla` at the worst node of `grid`, and with `table` the
/// loosening over [`TABLE_BATCHES`] × [`TABLE_SPARES`]. `progress` gets the steps done (of
/// 2 + 15 with the table).
pub fn plan(
    design: &Design,
    sigma: &[f64; N_KINDS],
    settings: &PlanSettings,
    grid: GridSize,
    table: bool,
    progress: &(dyn Fn(usize) + Sync),
    cancel: &AtomicBool,
) -> Result<Plan, AssemblyError> {
    settings
        .check()
        .and_then(|()| {
            if table {
                settings.check_table()
            } else {
                Ok(())
            }
        })
        .map_err(|(key, message)| AssemblyError::Setting { key, message })?;
    let star = |name: &str| sigma[kind_index(name).expect("a kind")];
    let (s12, s3) = (star("dld12"), star("dld3"));
    for (name, s) in [("dld12", s12), ("dld3", s3)] {
        if !(s.is_finite() && s > 0.0) {
            return Err(AssemblyError::Setting {
                key: "tolerances",
                message: format!("σ({name}) = {s}: the plan needs a positive σ of the struts' Δld"),
            });
        }
    }
    let draws = Draws::new(settings);
    let dld12 = plan_kind_on(&draws, s12, settings.u_um, cancel)?;
    progress(1);
    let dld3 = plan_kind_on(&draws, s3, settings.u_um, cancel)?;
    progress(2);
    // σ(Δr) of the Δla sources at the worst node.
    let columns = ["dla1", "dla2", "dla3"].map(|n| source_index(n).expect("a source"));
    let g = TaskGrid::new(design, grid);
    let norms: Vec<[f64; 3]> = (0..grid.nodes())
        .into_par_iter()
        .filter_map(|k| {
            let (rho, z) = g.point(k);
            let (_, maps) = TaskGrid::evaluate(design, rho, z).ok()?;
            Some(columns.map(|c| maps.position.column(c).norm_squared()))
        })
        .collect();
    if norms.is_empty() {
        return Err(AssemblyError::NoReachableNode);
    }
    let worst = |s12: f64, s3: f64| {
        norms
            .iter()
            .map(|n| (n[0] * s12 * s12 + n[1] * s12 * s12 + n[2] * s3 * s3).sqrt())
            .fold(0.0, f64::max)
    };
    let mut cells = Vec::new();
    if table {
        let mut step = 2;
        for batch in TABLE_BATCHES {
            for spares in TABLE_SPARES {
                let s = PlanSettings {
                    batch,
                    spares,
                    ..*settings
                };
                let d = Draws::new(&s);
                let l12 = plan_kind_on(&d, s12, s.u_um, cancel)?.loosening;
                // With an exact measurement the loosening does not depend on σ*.
                let l3 = if s.u_um == 0.0 {
                    l12
                } else {
                    plan_kind_on(&d, s3, s.u_um, cancel)?.loosening
                };
                cells.push(PlanCell {
                    batch,
                    spares,
                    loosening12: l12,
                    loosening3: l3,
                });
                step += 1;
                progress(step);
            }
        }
    }
    Ok(Plan {
        settings: *settings,
        rms_r_worst_um_random: worst(dld12.dla_sigma_random_um, dld3.dla_sigma_random_um),
        rms_r_worst_um_matched: worst(dld12.dla_sigma_matched_um, dld3.dla_sigma_matched_um),
        dld12,
        dld3,
        table: cells,
    })
}
