//! Monte Carlo check of an allocation (docs/model.md §8) through the exact solver.
//!
//! Each sample draws every allocated source from its kind's distribution (normal by
//! default; uniform, triangular or truncated normal, all of standard deviation σ, plus an
//! optional mean shift: [`super::distributions`]), the two chains of a shared kind
//! independently, realises it on primitives (`Δld` as strut lengths `±Δld/2`,
//! `Δg` as `δe_C`, `c` as `u_C`) and solves the exact model at every node. The random stream
//! of sample `n` is ChaCha8 seeded with `seed` on stream `n`, so the result does not depend
//! on the thread count. Statistics are streamed: memory is bounded by the node count and the
//! quantile's tail, never by every sample of every node.

use super::correlation::Correlation;
use super::distributions::{Distribution, PartsSample};
use super::sensitivity::{KindGrid, N_KINDS, PoseField};
use super::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use crate::error_model::sources::N_ORIENTATION;
use crate::error_model::{ExactError, PrimitiveErrors, exact};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// Default grid for the Monte Carlo check (docs/cli.md).
pub const DEFAULT_GRID: GridSize = GridSize { nr: 15, nz: 9 };
/// Default sample count.
pub const DEFAULT_SAMPLES: usize = 2000;
/// Most samples accepted.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Settings of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarloSettings {
    pub samples: usize,
    pub seed: u64,
    pub grid: GridSize,
    /// The distribution each kind is drawn from (docs/model.md §8).
    pub distribution: [Distribution; N_KINDS],
    /// The mean shift of each kind, µm / µrad.
    pub shift: [f64; N_KINDS],
    /// The correlation of the orientation sources (docs/model.md §14): draws `z ~ N(0, R)`
    /// by an eigen factor of `R`, each source `σ z` for a normal kind, through the
    /// Gaussian copula otherwise.
    pub correlation: Correlation,
    /// Kinds drawn from measured parts, with replacement (through the copula under a
    /// correlation), instead of their distribution and σ.
    pub parts: [Option<PartsSample>; N_KINDS],
}

impl Default for MonteCarloSettings {
    fn default() -> Self {
        Self {
            samples: DEFAULT_SAMPLES,
            seed: 0,
            grid: DEFAULT_GRID,
            distribution: [Distribution::Normal; N_KINDS],
            shift: [0.0; N_KINDS],
            correlation: Correlation::default(),
            parts: Default::default(),
        }
    }
}

/// Why a run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MonteCarloError {
    #[error("{0} samples: must be between 2 and {MAX_SAMPLES}")]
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
    #[error(
        "the run would hold about {mib} MiB, more than the {limit} MiB limit ({samples} samples on a {grid} grid); use fewer samples or a smaller grid",
        limit = MEMORY_LIMIT_BYTES >> 20
    )]
    Memory {
        samples: usize,
        grid: GridSize,
        mib: usize,
    },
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
    /// The run's own estimate of its peak memory, bytes ([`memory_estimate`]).
    pub memory_bytes: usize,
    /// Per node, the share of samples with `|δα| ≤ 3[σ_α]` and `|θ_z| ≤ 3[σ_φ]`: the
    /// smallest over the nodes and the mean.
    pub yield_worst: f64,
    pub yield_mean: f64,
    /// `10⁶ × (1 − yield_mean)`.
    pub ppm_out: f64,
    /// The Wilson score 95 % interval of the worst node's yield over its samples.
    pub yield_worst_ci95: [f64; 2],
    /// The yield of every node of the grid (ρ-major; `None` where unreachable).
    pub yield_nodes: Vec<Option<f64>>,
    /// `|δα|` at the node of largest first-order σ(δα), and `θ_z` at the node of largest
    /// σ(δφ), binned, with the first-order density.
    pub histogram_alpha: Histogram,
    pub histogram_phi: Histogram,
}

/// Bins of a histogram.
pub const HISTOGRAM_BINS: usize = 60;

/// One node's samples of `|δα|` (over `[0, 5σ]`) or `θ_z` (over `[−5σ, 5σ]`), σ the
/// first-order standard deviation there, with the first-order (normal) density.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    pub rho_mm: f64,
    pub z_mm: f64,
    /// First-order σ(δα) or σ(δφ) at the node, µrad.
    pub sigma: f64,
    /// The bins span `[lo, hi]`, µrad.
    pub lo: f64,
    pub hi: f64,
    pub counts: Vec<u64>,
    /// Samples below `lo` and above `hi`.
    pub below: u64,
    pub above: u64,
    /// The first-order density (per µrad) at each bin's centre: for `|δα|` that of the
    /// norm of the bivariate normal `(θ_r, θ_t)` (docs/model.md §8), for `θ_z` the normal.
    pub density: Vec<f64>,
}

impl Histogram {
    fn new(rho_mm: f64, z_mm: f64, sigma: f64, signed: bool) -> Self {
        let (lo, hi) = if signed {
            (-5.0 * sigma, 5.0 * sigma)
        } else {
            (0.0, 5.0 * sigma)
        };
        Self {
            rho_mm,
            z_mm,
            sigma,
            lo,
            hi,
            counts: vec![0; HISTOGRAM_BINS],
            below: 0,
            above: 0,
            density: Vec::new(),
        }
    }

    fn push(&mut self, v: f64) {
        let w = (self.hi - self.lo) / HISTOGRAM_BINS as f64;
        if w.is_nan() || w <= 0.0 || v < self.lo {
            self.below += 1;
        } else if v > self.hi {
            self.above += 1;
        } else {
            let i = (((v - self.lo) / w) as usize).min(HISTOGRAM_BINS - 1);
            self.counts[i] += 1;
        }
    }

    /// The centre of bin `i`, µrad.
    pub fn centre(&self, i: usize) -> f64 {
        let w = (self.hi - self.lo) / HISTOGRAM_BINS as f64;
        self.lo + (i as f64 + 0.5) * w
    }

    /// The bin width, µrad.
    pub fn width(&self) -> f64 {
        (self.hi - self.lo) / HISTOGRAM_BINS as f64
    }
}

/// The density of `|x|` for `x ~ N(0, C)` in the plane: `f(r) = r/(2π√det C) ∫₀^{2π}
/// exp(−r² uᵀC⁻¹u / 2) dφ`, `u = (cos φ, sin φ)` (the trapezoid rule over a period,
/// exponentially accurate). `c = [c_rr, c_rt, c_tt]`.
pub fn norm_density_2d(c: [f64; 3], r: f64) -> f64 {
    let det = c[0] * c[2] - c[1] * c[1];
    if det.is_nan() || det <= 0.0 || r < 0.0 {
        return 0.0;
    }
    let (i00, i01, i11) = (c[2] / det, -c[1] / det, c[0] / det);
    let steps = 256;
    let mut sum = 0.0;
    for j in 0..steps {
        let phi = std::f64::consts::TAU * j as f64 / steps as f64;
        let (u, v) = (phi.cos(), phi.sin());
        let q = i00 * u * u + 2.0 * i01 * u * v + i11 * v * v;
        sum += (-0.5 * r * r * q).exp();
    }
    r / (std::f64::consts::TAU * det.sqrt()) * sum * std::f64::consts::TAU / steps as f64
}

/// The normal density of standard deviation `s` at `x`.
pub fn normal_density(s: f64, x: f64) -> f64 {
    if s.is_nan() || s <= 0.0 {
        return 0.0;
    }
    (-0.5 * (x / s).powi(2)).exp() / (s * (std::f64::consts::TAU).sqrt())
}

/// Realises sample `n`'s draw on primitives (every kind normal, no shift).
pub fn sample_errors(sigma: &[f64; N_KINDS], seed: u64, n: usize) -> PrimitiveErrors {
    sample_errors_with(
        sigma,
        &[Distribution::Normal; N_KINDS],
        &[0.0; N_KINDS],
        seed,
        n,
    )
}

/// Realises sample `n`'s draw on primitives: kind `k`'s sources drawn from
/// `distribution[k]` with standard deviation `sigma[k]`, plus `shift[k]`.
pub fn sample_errors_with(
    sigma: &[f64; N_KINDS],
    distribution: &[Distribution; N_KINDS],
    shift: &[f64; N_KINDS],
    seed: u64,
    n: usize,
) -> PrimitiveErrors {
    sample_errors_parts(sigma, distribution, shift, &Default::default(), seed, n)
}

/// [`sample_errors_with`] with kinds drawn from measured parts (with replacement, one
/// uniform index a source) where `parts` has them; the other kinds draw as before, from
/// the same stream.
pub fn sample_errors_parts(
    sigma: &[f64; N_KINDS],
    distribution: &[Distribution; N_KINDS],
    shift: &[f64; N_KINDS],
    parts: &[Option<PartsSample>; N_KINDS],
    seed: u64,
    n: usize,
) -> PrimitiveErrors {
    use rand::Rng as _;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(n as u64);
    // The parts' indices come from a stream of their own, and a kind of parts still takes
    // its draw from the main one: every other kind draws exactly as without parts.
    let mut pick = ChaCha8Rng::seed_from_u64(seed ^ 0x7061_7274_7321);
    pick.set_stream(n as u64);
    // Each call draws the next source of the kind given by its position in `KINDS`.
    let mut kind_draw = |k: usize| -> f64 {
        let drawn = shift[k] + distribution[k].sample(&mut rng, sigma[k]);
        match &parts[k] {
            Some(p) => p.values[pick.random_range(0..p.values.len())],
            None => drawn,
        }
    };
    let mut e = PrimitiveErrors::default();
    // Kinds: dld12, dg12, c12_r, c12_t, dld3, dg3, c3_r, c3_t, c3_z.
    for i in 0..2 {
        let dld = kind_draw(0);
        let dg = kind_draw(1);
        let cr = kind_draw(2);
        let ct = kind_draw(3);
        let c = e.chain_mut(i);
        c.dl2_1 = dld / 2.0;
        c.dl2_2 = -dld / 2.0;
        c.de_c = dg;
        c.uc_r = cr;
        c.uc_t = ct;
    }
    let dld = kind_draw(4);
    let dg = kind_draw(5);
    let (cr, ct, cz) = (kind_draw(6), kind_draw(7), kind_draw(8));
    let c = e.chain_mut(2);
    c.dl2_1 = dld / 2.0;
    c.dl2_2 = -dld / 2.0;
    c.de_c = dg;
    c.uc_r = cr;
    c.uc_t = ct;
    c.uc_z = cz;
    e
}

/// A factor `F` of a correlation matrix, `R = F Fᵀ` (eigen: `R` may be singular).
pub fn correlation_factor(c: &Correlation) -> [[f64; N_ORIENTATION]; N_ORIENTATION] {
    let r = c.matrix();
    let m = nalgebra::SMatrix::<f64, N_ORIENTATION, N_ORIENTATION>::from_fn(|i, j| r[i][j]);
    let e = m.symmetric_eigen();
    std::array::from_fn(|i| {
        std::array::from_fn(|j| e.eigenvectors[(i, j)] * e.eigenvalues[j].max(0.0).sqrt())
    })
}

/// Realises sample `n`'s correlated draw on primitives: `z = F w` over the 15 orientation
/// sources with `w` standard normal, source `i` of kind `k` is `shift_k + σ_k z_i` (normal)
/// or the kind's distribution at `Φ(z_i)` (the Gaussian copula); `c1_z`, `c2_z` are 0.
pub fn sample_errors_correlated(
    sigma: &[f64; N_KINDS],
    distribution: &[Distribution; N_KINDS],
    shift: &[f64; N_KINDS],
    factor: &[[f64; N_ORIENTATION]; N_ORIENTATION],
    seed: u64,
    n: usize,
) -> PrimitiveErrors {
    sample_errors_correlated_parts(
        sigma,
        distribution,
        shift,
        &[const { None }; N_KINDS],
        factor,
        seed,
        n,
    )
}

/// [`sample_errors_correlated`] with kinds drawn from measured parts through the copula:
/// source `i` of such a kind is the sample's value at `Φ(z_i)` (`sorted`: each kind's
/// values in ascending order).
pub fn sample_errors_correlated_parts(
    sigma: &[f64; N_KINDS],
    distribution: &[Distribution; N_KINDS],
    shift: &[f64; N_KINDS],
    sorted: &[Option<Vec<f64>>; N_KINDS],
    factor: &[[f64; N_ORIENTATION]; N_ORIENTATION],
    seed: u64,
    n: usize,
) -> PrimitiveErrors {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(n as u64);
    use rand_distr::Distribution as _;
    let w: [f64; N_ORIENTATION] =
        std::array::from_fn(|_| rand_distr::StandardNormal.sample(&mut rng));
    let kinds = super::contributions::kind_of_source();
    let v: [f64; N_ORIENTATION] = std::array::from_fn(|i| {
        let Some(k) = kinds[i] else { return 0.0 };
        let z: f64 = (0..N_ORIENTATION).map(|j| factor[i][j] * w[j]).sum();
        match &sorted[k] {
            Some(v) => {
                let u = super::distributions::normal_cdf(z);
                v[((u * v.len() as f64) as usize).min(v.len() - 1)]
            }
            None => shift[k] + distribution[k].from_normal(z, sigma[k]),
        }
    });
    let mut e = PrimitiveErrors::default();
    for i in 0..3 {
        let s = &v[5 * i..5 * i + 5];
        let c = e.chain_mut(i);
        c.dl2_1 = s[0] / 2.0;
        c.dl2_2 = -s[0] / 2.0;
        c.de_c = s[1];
        c.uc_r = s[2];
        c.uc_t = s[3];
        c.uc_z = s[4];
    }
    e
}

/// The largest values seen, at most `k` of them (a min-heap): enough for a nearest-rank
/// upper quantile of a stream whose length is known, in `k` values of memory.
#[derive(Debug, Clone)]
struct TopK {
    k: usize,
    heap: std::collections::BinaryHeap<std::cmp::Reverse<Ordered>>,
}

/// An `f64` ordered by `total_cmp` (the values here are finite and ≥ 0).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ordered(f64);
impl Eq for Ordered {}
impl PartialOrd for Ordered {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Ordered {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl TopK {
    fn new(k: usize) -> Self {
        Self {
            k,
            heap: std::collections::BinaryHeap::with_capacity(k),
        }
    }
    fn push(&mut self, v: f64) {
        if self.heap.len() < self.k {
            self.heap.push(std::cmp::Reverse(Ordered(v)));
        } else if let Some(mut min) = self.heap.peek_mut()
            && v > min.0.0
        {
            *min = std::cmp::Reverse(Ordered(v));
        }
    }
    /// The smallest kept value: the `k`-th largest of the stream.
    fn kth_largest(&self) -> f64 {
        self.heap.peek().map_or(0.0, |m| m.0.0)
    }
}

/// The 99.73 % level of the quantiles.
pub const QUANTILE: f64 = 0.9973;

/// How many of the largest values of `n` give the nearest-rank `q` quantile exactly: the
/// quantile is the value of rank `⌈q n⌉`, the `(n − ⌈q n⌉ + 1)`-th largest.
pub fn top_count(n: usize, q: f64) -> usize {
    let rank = ((q * n as f64).ceil() as usize).clamp(1, n);
    n - rank + 1
}

/// Nearest-rank quantile of a sorted slice (the reference the streaming store is tested
/// against).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

/// Most memory a run may take for its per-node statistics and sample blocks.
pub const MEMORY_LIMIT_BYTES: usize = 256 << 20;

/// What the process holds besides the run (code, allocator, thread stacks), measured as
/// the peak resident size of a small run.
const PROCESS_BASELINE_BYTES: usize = 12 << 20;

/// Samples drawn, realised and solved together (one block at every node).
const BLOCK: usize = 4096;

/// Bytes a run of `samples` on `nodes` nodes holds at its peak: per node four sums, the two
/// top-`k` stores of the quantiles, the node's configuration and maps; the block of
/// realised errors; and the process itself.
pub fn memory_estimate(samples: usize, nodes: usize) -> usize {
    let k = top_count(samples.max(1), QUANTILE);
    let per_node = 2 * k * std::mem::size_of::<Ordered>()
        + std::mem::size_of::<NodeStats>()
        + std::mem::size_of::<(f64, f64, crate::kinematics::Configuration)>()
        + std::mem::size_of::<crate::error_model::ErrorMaps>()
        + std::mem::size_of::<Option<super::sensitivity::KindRows>>();
    let block = samples.min(BLOCK) * (std::mem::size_of::<PrimitiveErrors>() + N_ORIENTATION * 8);
    nodes * per_node + block + PROCESS_BASELINE_BYTES
}

/// Per-node running statistics.
struct NodeStats {
    /// Σ |δα|², Σ θ_z², Σ |θ − θ_lin|², Σ |θ_lin|², in sample order.
    sums: [f64; 4],
    /// Samples within both yield limits.
    good: usize,
    alpha: TopK,
    phi: TopK,
    /// The first sample whose exact solve failed here.
    failed: Option<(usize, ExactError)>,
    /// The histograms kept at this node (the worst nodes only).
    hist_alpha: Option<Histogram>,
    hist_phi: Option<Histogram>,
}

/// Runs the check for kind standard deviations `sigma`. `progress` receives the number of
/// samples done; `cancel` stops the run.
///
/// Memory is bounded: samples are drawn in blocks of 4096, every node keeps running sums
/// (accumulated in sample order, so the result does not depend on the thread count) and the
/// largest `N − ⌈0.9973 N⌉ + 1` values of `|δα|` and `|θ_z|`, from which the nearest-rank
/// quantile is exact. A run whose estimate ([`memory_estimate`]) passes
/// [`MEMORY_LIMIT_BYTES`] is refused before it starts.
pub fn run(
    design: &Design,
    sigma: &[f64; N_KINDS],
    settings: &MonteCarloSettings,
    progress: &(dyn Fn(usize) + Sync),
    cancel: &AtomicBool,
) -> Result<MonteCarloResult, MonteCarloError> {
    run_inner(design, sigma, settings, None, progress, cancel)
}

/// [`run`] for one built machine whose struts are known (docs/model.md §16): every sample
/// draws as [`run`] does, then takes the strut length errors `Δl2_1, Δl2_2` of chain `i`
/// from `struts[i]` (µm) instead of its drawn `±Δld/2`, so the machine's `Δld` (and `Δla`)
/// are fixed and every other source is random.
pub fn run_with_struts(
    design: &Design,
    sigma: &[f64; N_KINDS],
    settings: &MonteCarloSettings,
    struts: &[[f64; 2]; 3],
    progress: &(dyn Fn(usize) + Sync),
    cancel: &AtomicBool,
) -> Result<MonteCarloResult, MonteCarloError> {
    run_inner(design, sigma, settings, Some(struts), progress, cancel)
}

fn run_inner(
    design: &Design,
    sigma: &[f64; N_KINDS],
    settings: &MonteCarloSettings,
    struts: Option<&[[f64; 2]; 3]>,
    progress: &(dyn Fn(usize) + Sync),
    cancel: &AtomicBool,
) -> Result<MonteCarloResult, MonteCarloError> {
    let n = settings.samples;
    if !(2..=MAX_SAMPLES).contains(&n) {
        return Err(MonteCarloError::Samples(n));
    }
    // A kind drawn from measured parts has the sample's σ (the first-order prediction's).
    let mut sigma = *sigma;
    for (k, p) in settings.parts.iter().enumerate() {
        if let Some(p) = p {
            sigma[k] = p.sigma();
        }
    }
    let sigma = &sigma;
    let bytes = memory_estimate(n, settings.grid.nodes());
    if bytes > MEMORY_LIMIT_BYTES {
        return Err(MonteCarloError::Memory {
            samples: n,
            grid: settings.grid,
            mib: bytes.div_ceil(1 << 20),
        });
    }
    let grid = TaskGrid::new(design, settings.grid);
    let indexed: Vec<_> = (0..settings.grid.nodes())
        .into_par_iter()
        .filter_map(|k| {
            let (rho, z) = grid.point(k);
            TaskGrid::evaluate(design, rho, z)
                .ok()
                .map(|r| (k, (rho, z, r)))
        })
        .collect();
    if indexed.is_empty() {
        return Err(MonteCarloError::NoReachableNode);
    }
    let (grid_index, nodes): (Vec<usize>, Vec<_>) = indexed.into_iter().unzip();
    // First-order (θ_r, θ_t) covariance and σ(δφ)² per node, for the worst nodes and the
    // histograms' densities.
    let kinds_of = super::contributions::kind_of_source();
    let correlated = !settings.correlation.is_independent();
    let r = settings.correlation.matrix();
    let factor = correlated.then(|| correlation_factor(&settings.correlation));
    let sorted: [Option<Vec<f64>>; N_KINDS] = std::array::from_fn(|k| {
        settings.parts[k].as_ref().map(|p| {
            let mut v = p.values.to_vec();
            v.sort_by(f64::total_cmp);
            v
        })
    });
    let first_order = |maps: &crate::error_model::ErrorMaps| {
        let mut c = [0.0; 4];
        if correlated {
            // Σ_ij R_ij σ_i σ_j J_i J_jᵀ.
            for (i, ki) in kinds_of.iter().enumerate() {
                let Some(ki) = *ki else { continue };
                for (j, kj) in kinds_of.iter().enumerate() {
                    let Some(kj) = *kj else { continue };
                    if r[i][j] == 0.0 {
                        continue;
                    }
                    let s2 = r[i][j] * sigma[ki] * sigma[kj];
                    let (a, b) = (maps.orientation.column(i), maps.orientation.column(j));
                    c[0] += a[0] * b[0] * s2;
                    c[1] += a[0] * b[1] * s2;
                    c[2] += a[1] * b[1] * s2;
                    c[3] += a[2] * b[2] * s2;
                }
            }
            return c;
        }
        for (src, kind) in kinds_of.iter().enumerate() {
            let Some(kind) = *kind else { continue };
            let s2 = sigma[kind] * sigma[kind];
            let j = maps.orientation.column(src);
            c[0] += j[0] * j[0] * s2;
            c[1] += j[0] * j[1] * s2;
            c[2] += j[1] * j[1] * s2;
            c[3] += j[2] * j[2] * s2;
        }
        c
    };
    let moments: Vec<[f64; 4]> = nodes.iter().map(|(_, _, (_, m))| first_order(m)).collect();
    let argmax = |f: &dyn Fn(&[f64; 4]) -> f64| {
        (0..moments.len())
            .max_by(|a, b| f(&moments[*a]).total_cmp(&f(&moments[*b])))
            .unwrap_or(0)
    };
    let worst_alpha = argmax(&|c| c[0] + c[2]);
    let worst_phi = argmax(&|c| c[3]);
    let k = top_count(n, QUANTILE);
    let mut stats: Vec<NodeStats> = (0..nodes.len())
        .map(|p| {
            let (rho, z, _) = &nodes[p];
            let c = &moments[p];
            NodeStats {
                sums: [0.0; 4],
                good: 0,
                alpha: TopK::new(k),
                phi: TopK::new(k),
                failed: None,
                hist_alpha: (p == worst_alpha)
                    .then(|| Histogram::new(*rho, *z, (c[0] + c[2]).sqrt(), false)),
                hist_phi: (p == worst_phi).then(|| Histogram::new(*rho, *z, c[3].sqrt(), true)),
            }
        })
        .collect();
    let limit_alpha = 3.0 * design.allocation.sigma_alpha_max_urad;
    let limit_phi = 3.0 * design.allocation.sigma_phi_max_urad;
    let mut done = 0;
    while done < n {
        if cancel.load(Ordering::Relaxed) {
            return Err(MonteCarloError::Cancelled);
        }
        // Blocks of at most 4096 samples, and at least 50 of them for a long run, so that
        // progress comes in steps of about 2 % (the result does not depend on the blocks:
        // each node takes its samples in order whatever their grouping).
        let end = (done + BLOCK.min(n.div_ceil(50).max(64))).min(n);
        let block: Vec<(PrimitiveErrors, nalgebra::SVector<f64, N_ORIENTATION>)> = (done..end)
            .into_par_iter()
            .map(|s| {
                let mut e = match &factor {
                    Some(f) => sample_errors_correlated_parts(
                        sigma,
                        &settings.distribution,
                        &settings.shift,
                        &sorted,
                        f,
                        settings.seed,
                        s,
                    ),
                    None => sample_errors_parts(
                        sigma,
                        &settings.distribution,
                        &settings.shift,
                        &settings.parts,
                        settings.seed,
                        s,
                    ),
                };
                if let Some(struts) = struts {
                    for (i, [a, b]) in struts.iter().enumerate() {
                        let c = e.chain_mut(i);
                        c.dl2_1 = *a;
                        c.dl2_2 = *b;
                    }
                }
                let o = nalgebra::SVector::<f64, N_ORIENTATION>::from_column_slice(
                    &e.orientation_sources(),
                );
                (e, o)
            })
            .collect();
        stats
            .par_iter_mut()
            .zip(&nodes)
            .for_each(|(st, (_, _, (config, maps)))| {
                if st.failed.is_some() {
                    return;
                }
                for (b, (errors, orient)) in block.iter().enumerate() {
                    if cancel.load(Ordering::Relaxed) {
                        return;
                    }
                    let sol = match exact::solve(design, config, errors) {
                        Ok(sol) => sol,
                        Err(e) => {
                            st.failed = Some((done + b, e));
                            return;
                        }
                    };
                    let lin = maps.orientation * orient;
                    let t = sol.theta_urad;
                    let a2 = t.x * t.x + t.y * t.y;
                    let p2 = t.z * t.z;
                    st.sums[0] += a2;
                    st.sums[1] += p2;
                    st.sums[2] += (t - lin).norm_squared();
                    st.sums[3] += lin.norm_squared();
                    st.alpha.push(a2.sqrt());
                    st.phi.push(p2.sqrt());
                    if let Some(h) = &mut st.hist_alpha {
                        h.push(a2.sqrt());
                    }
                    if let Some(h) = &mut st.hist_phi {
                        h.push(t.z);
                    }
                    if a2.sqrt() <= limit_alpha && p2.sqrt() <= limit_phi {
                        st.good += 1;
                    }
                }
            });
        if cancel.load(Ordering::Relaxed) {
            return Err(MonteCarloError::Cancelled);
        }
        // The first failure in (sample, node) order, whatever the threads did.
        if let Some((p, (sample, e))) = stats
            .iter()
            .enumerate()
            .filter_map(|(p, st)| st.failed.as_ref().map(|f| (p, f)))
            .min_by_key(|(p, (sample, _))| (*sample, *p))
        {
            let (rho, z, _) = &nodes[p];
            return Err(MonteCarloError::Solve {
                sample: *sample,
                rho: *rho,
                z: *z,
                source: e.clone(),
            });
        }
        done = end;
        progress(done);
    }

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
        memory_bytes: bytes,
        yield_worst: 1.0,
        yield_mean: 0.0,
        ppm_out: 0.0,
        yield_worst_ci95: [0.0, 1.0],
        yield_nodes: vec![None; settings.grid.nodes()],
        histogram_alpha: Histogram::new(0.0, 0.0, 0.0, false),
        histogram_phi: Histogram::new(0.0, 0.0, 0.0, true),
    };
    for (p, st) in stats.iter_mut().enumerate() {
        result.yield_nodes[grid_index[p]] = Some(st.good as f64 / n as f64);
        let c = moments[p];
        if let Some(mut h) = st.hist_alpha.take() {
            h.density = (0..HISTOGRAM_BINS)
                .map(|i| norm_density_2d([c[0], c[1], c[2]], h.centre(i)))
                .collect();
            result.histogram_alpha = h;
        }
        if let Some(mut h) = st.hist_phi.take() {
            h.density = (0..HISTOGRAM_BINS)
                .map(|i| normal_density(h.sigma, h.centre(i)))
                .collect();
            result.histogram_phi = h;
        }
    }
    for st in &stats {
        let [sa, sp, dev, lin] = st.sums;
        let r = &mut result;
        let y = st.good as f64 / n as f64;
        r.yield_worst = r.yield_worst.min(y);
        r.empirical_max_sigma_alpha = r.empirical_max_sigma_alpha.max((sa / n as f64).sqrt());
        r.empirical_max_sigma_phi = r.empirical_max_sigma_phi.max((sp / n as f64).sqrt());
        r.q9973_alpha = r.q9973_alpha.max(st.alpha.kth_largest());
        r.q9973_phi = r.q9973_phi.max(st.phi.kth_largest());
        if lin > 0.0 {
            r.nonlinearity = r.nonlinearity.max((dev / lin).sqrt());
        }
    }
    let worst_good = stats.iter().map(|st| st.good).min().unwrap_or(0);
    result.yield_worst_ci95 = super::distributions::wilson_95(worst_good, n);
    let kinds = KindGrid::compute_with(design, settings.grid, &settings.correlation);
    result.predicted_max_sigma_alpha = kinds.max(PoseField::Alpha, sigma);
    result.predicted_max_sigma_phi = kinds.max(PoseField::Phi, sigma);
    let good: usize = stats.iter().map(|st| st.good).sum();
    result.yield_mean = good as f64 / (n * stats.len()) as f64;
    result.ppm_out = 1e6 * (1.0 - result.yield_mean);
    let slack = 1.0 + 3.0 / (2.0 * n as f64).sqrt();
    result.ok = result.empirical_max_sigma_alpha <= result.bound_alpha * slack
        && result.empirical_max_sigma_phi <= result.bound_phi * slack;
    Ok(result)
}
