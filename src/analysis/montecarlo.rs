//! Monte Carlo check of an allocation (docs/model.md §8) through the exact solver.
//!
//! Each sample draws every allocated source from `N(0, σ_kind²)` (the two chains of a
//! shared kind independently), realises it on primitives (`Δld` as strut lengths `±Δld/2`,
//! `Δg` as `δe_C`, `c` as `u_C`) and solves the exact model at every node. The random stream
//! of sample `n` is ChaCha8 seeded with `seed` on stream `n`, so the result does not depend
//! on the thread count.

use super::sensitivity::{KindGrid, N_KINDS, PoseField};
use super::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use crate::error_model::{ExactError, PrimitiveErrors, exact};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Default grid for the Monte Carlo check (docs/cli.md).
pub const DEFAULT_GRID: GridSize = GridSize { nr: 15, nz: 9 };
/// Default sample count.
pub const DEFAULT_SAMPLES: usize = 2000;
/// Most samples accepted.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Settings of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonteCarloSettings {
    pub samples: usize,
    pub seed: u64,
    pub grid: GridSize,
}

impl Default for MonteCarloSettings {
    fn default() -> Self {
        Self {
            samples: DEFAULT_SAMPLES,
            seed: 0,
            grid: DEFAULT_GRID,
        }
    }
}

/// Why a run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MonteCarloError {
    #[error("--samples {0}: must be between 2 and {MAX_SAMPLES}")]
    Samples(usize),
    #[error("no node of the Monte Carlo grid is reachable")]
    NoReachableNode,
    #[error("sample {sample} at rho = {rho:.3} mm, z = {z:.3} mm: {source}")]
    Solve {
        sample: usize,
        rho: f64,
        z: f64,
        source: ExactError,
    },
    #[error("the Monte Carlo run was cancelled")]
    Cancelled,
}

/// The statistics of docs/model.md §8.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarloResult {
    pub samples: usize,
    pub grid: GridSize,
    /// Nodes used (reachable).
    pub nodes: usize,
    /// First-order `max_p σ(δα)`, `max_p σ(δφ)`, µrad.
    pub predicted_max_sigma_alpha: f64,
    pub predicted_max_sigma_phi: f64,
    /// Empirical `max_p √mean(θ_r² + θ_t²)`, `max_p √mean(θ_z²)`, µrad.
    pub empirical_max_sigma_alpha: f64,
    pub empirical_max_sigma_phi: f64,
    /// `max_p` of the 99.73 % quantiles of `|δα|` and `|θ_z|`, µrad.
    pub q9973_alpha: f64,
    pub q9973_phi: f64,
    /// `max_p` RMS(exact − first order)/RMS(first order) of the orientation error over the
    /// samples: the size of the nonlinearity.
    pub nonlinearity: f64,
    pub bound_alpha: f64,
    pub bound_phi: f64,
    /// Both empirical maxima within `bound × (1 + 3/√(2N))`.
    pub ok: bool,
}

/// Realises sample `n`'s draw on primitives.
pub fn sample_errors(sigma: &[f64; N_KINDS], seed: u64, n: usize) -> PrimitiveErrors {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(n as u64);
    let mut draw = |s: f64| -> f64 {
        let z: f64 = StandardNormal.sample(&mut rng);
        z * s
    };
    let mut e = PrimitiveErrors::default();
    // Kinds: dld12, dg12, c12_r, c12_t, dld3, dg3, c3_r, c3_t, c3_z.
    for i in 0..2 {
        let dld = draw(sigma[0]);
        let dg = draw(sigma[1]);
        let cr = draw(sigma[2]);
        let ct = draw(sigma[3]);
        let c = e.chain_mut(i);
        c.dl2_1 = dld / 2.0;
        c.dl2_2 = -dld / 2.0;
        c.de_c = dg;
        c.uc_r = cr;
        c.uc_t = ct;
    }
    let dld = draw(sigma[4]);
    let dg = draw(sigma[5]);
    let (cr, ct, cz) = (draw(sigma[6]), draw(sigma[7]), draw(sigma[8]));
    let c = e.chain_mut(2);
    c.dl2_1 = dld / 2.0;
    c.dl2_2 = -dld / 2.0;
    c.de_c = dg;
    c.uc_r = cr;
    c.uc_t = ct;
    c.uc_z = cz;
    e
}

/// Nearest-rank quantile of a sorted slice.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

/// Runs the check for kind standard deviations `sigma`. `progress` receives the number of
/// samples done; `cancel` stops the run.
pub fn run(
    design: &Design,
    sigma: &[f64; N_KINDS],
    settings: &MonteCarloSettings,
    progress: &(dyn Fn(usize) + Sync),
    cancel: &AtomicBool,
) -> Result<MonteCarloResult, MonteCarloError> {
    let n = settings.samples;
    if !(2..=MAX_SAMPLES).contains(&n) {
        return Err(MonteCarloError::Samples(n));
    }
    let grid = TaskGrid::new(design, settings.grid);
    let nodes: Vec<_> = grid
        .nodes(design)
        .into_iter()
        .filter_map(|node| node.result.ok().map(|r| (node.rho, node.z, r)))
        .collect();
    if nodes.is_empty() {
        return Err(MonteCarloError::NoReachableNode);
    }
    let done = AtomicUsize::new(0);
    // Per sample, per node: (|δα|², θ_z², |θ − θ_lin|², |θ_lin|²).
    let per_sample: Vec<Vec<[f64; 4]>> = (0..n)
        .into_par_iter()
        .map(|s| {
            if cancel.load(Ordering::Relaxed) {
                return Err(MonteCarloError::Cancelled);
            }
            let errors = sample_errors(sigma, settings.seed, s);
            let orient = errors.orientation_sources();
            let mut out = Vec::with_capacity(nodes.len());
            for (rho, z, (config, maps)) in &nodes {
                let sol = exact::solve(design, config, &errors).map_err(|source| {
                    MonteCarloError::Solve {
                        sample: s,
                        rho: *rho,
                        z: *z,
                        source,
                    }
                })?;
                let lin =
                    maps.orientation * nalgebra::SVector::<f64, 15>::from_column_slice(&orient);
                let t = sol.theta_urad;
                out.push([
                    t.x * t.x + t.y * t.y,
                    t.z * t.z,
                    (t - lin).norm_squared(),
                    lin.norm_squared(),
                ]);
            }
            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
            if d.is_multiple_of(64) || d == n {
                progress(d);
            }
            Ok(out)
        })
        .collect::<Result<_, _>>()?;

    let mut result = MonteCarloResult {
        samples: n,
        grid: settings.grid,
        nodes: nodes.len(),
        predicted_max_sigma_alpha: 0.0,
        predicted_max_sigma_phi: 0.0,
        empirical_max_sigma_alpha: 0.0,
        empirical_max_sigma_phi: 0.0,
        q9973_alpha: 0.0,
        q9973_phi: 0.0,
        nonlinearity: 0.0,
        bound_alpha: design.allocation.sigma_alpha_max_urad,
        bound_phi: design.allocation.sigma_phi_max_urad,
        ok: false,
    };
    let mut alpha = vec![0.0; n];
    let mut phi = vec![0.0; n];
    for p in 0..nodes.len() {
        let (mut sa, mut sp, mut dev, mut lin) = (0.0, 0.0, 0.0, 0.0);
        for (s, row) in per_sample.iter().enumerate() {
            let v = row[p];
            sa += v[0];
            sp += v[1];
            dev += v[2];
            lin += v[3];
            alpha[s] = v[0].sqrt();
            phi[s] = v[1].sqrt();
        }
        alpha.sort_by(f64::total_cmp);
        phi.sort_by(f64::total_cmp);
        let r = &mut result;
        r.empirical_max_sigma_alpha = r.empirical_max_sigma_alpha.max((sa / n as f64).sqrt());
        r.empirical_max_sigma_phi = r.empirical_max_sigma_phi.max((sp / n as f64).sqrt());
        r.q9973_alpha = r.q9973_alpha.max(quantile(&alpha, 0.9973));
        r.q9973_phi = r.q9973_phi.max(quantile(&phi, 0.9973));
        if lin > 0.0 {
            r.nonlinearity = r.nonlinearity.max((dev / lin).sqrt());
        }
    }
    let kinds = KindGrid::compute(design, settings.grid);
    result.predicted_max_sigma_alpha = kinds.max(PoseField::Alpha, sigma);
    result.predicted_max_sigma_phi = kinds.max(PoseField::Phi, sigma);
    let slack = 1.0 + 3.0 / (2.0 * n as f64).sqrt();
    result.ok = result.empirical_max_sigma_alpha <= result.bound_alpha * slack
        && result.empirical_max_sigma_phi <= result.bound_phi * slack;
    Ok(result)
}
