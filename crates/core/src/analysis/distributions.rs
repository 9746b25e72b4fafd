//! The distributions a Monte Carlo run draws each kind's errors from (docs/model.md §8), all
//! with mean 0 (before any shift) and standard deviation σ of the kind:
//!
//! - `normal`: N(0, σ²);
//! - `uniform`: uniform on ±√3 σ;
//! - `triangular`: symmetric triangular on ±√6 σ (the difference of two uniforms);
//! - `truncnormal`: N(0, s²) truncated to ±3σ, with `s` chosen so that its standard deviation
//!   is σ. With `a = 3σ/s` the truncation point in units of `s`, a truncated standard normal
//!   has variance `v(a) = 1 − 2aφ(a)/(2Φ(a) − 1)`, so `σ = s √v(a)` and `3σ = a s` give
//!   `a² = 9 v(a)`: one number, the same for every σ ([`truncnormal_a`]).

use rand::Rng;
use rand_distr::{Distribution as _, StandardNormal};

/// A distribution of one kind's errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Distribution {
    #[default]
    Normal,
    Uniform,
    Triangular,
    TruncNormal,
}

impl Distribution {
    /// Every distribution, in the order of the command line's choices.
    pub const ALL: [Distribution; 4] = [
        Distribution::Normal,
        Distribution::Uniform,
        Distribution::Triangular,
        Distribution::TruncNormal,
    ];

    /// Its name on the command line and in files.
    pub fn name(&self) -> &'static str {
        match self {
            Distribution::Normal => "normal",
            Distribution::Uniform => "uniform",
            Distribution::Triangular => "triangular",
            Distribution::TruncNormal => "truncnormal",
        }
    }

    /// Parses a name.
    pub fn parse(text: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|d| d.name() == text)
    }

    /// One draw with standard deviation `sigma` (mean 0).
    pub fn sample(&self, rng: &mut impl Rng, sigma: f64) -> f64 {
        if sigma == 0.0 {
            return 0.0;
        }
        match self {
            Distribution::Normal => {
                let z: f64 = StandardNormal.sample(rng);
                z * sigma
            }
            Distribution::Uniform => (2.0 * rng.random::<f64>() - 1.0) * 3f64.sqrt() * sigma,
            Distribution::Triangular => {
                (rng.random::<f64>() - rng.random::<f64>()) * 6f64.sqrt() * sigma
            }
            Distribution::TruncNormal => {
                let a = truncnormal_a();
                let s = 3.0 * sigma / a;
                // Rejection: P(|Z| ≤ a) ≈ 0.997, so this loops about once.
                loop {
                    let z: f64 = StandardNormal.sample(rng);
                    if z.abs() <= a {
                        return z * s;
                    }
                }
            }
        }
    }

    /// The probability that a draw lies within ±`k`σ of the mean (for the analytic yield
    /// of a one-source case).
    pub fn within(&self, k: f64) -> f64 {
        let k = k.max(0.0);
        match self {
            Distribution::Normal => libm::erf(k / std::f64::consts::SQRT_2),
            Distribution::Uniform => (k / 3f64.sqrt()).min(1.0),
            Distribution::Triangular => {
                let c = 6f64.sqrt();
                if k >= c {
                    1.0
                } else {
                    let t = k / c;
                    1.0 - (1.0 - t) * (1.0 - t)
                }
            }
            Distribution::TruncNormal => {
                let a = truncnormal_a();
                // In units of s: ±k σ is ±k a/3 s, capped at the truncation ±a.
                let x = (k * a / 3.0).min(a);
                libm::erf(x / std::f64::consts::SQRT_2) / libm::erf(a / std::f64::consts::SQRT_2)
            }
        }
    }
}

/// Variance of a standard normal truncated to ±a.
pub fn truncated_variance(a: f64) -> f64 {
    let phi = (-0.5 * a * a).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let mass = libm::erf(a / std::f64::consts::SQRT_2);
    1.0 - 2.0 * a * phi / mass
}

/// The truncation point `a` (in units of `s`) of [`Distribution::TruncNormal`]: the root of
/// `a² = 9 v(a)` (bisection to machine precision; about 2.9545).
pub fn truncnormal_a() -> f64 {
    static A: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *A.get_or_init(|| {
        // f(a) = a² − 9 v(a) is negative at 2 and positive at 3.
        let f = |a: f64| a * a - 9.0 * truncated_variance(a);
        let (mut lo, mut hi) = (2.0, 3.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn every_distribution_has_standard_deviation_sigma() {
        // Analytic: truncnormal's s √v(a) = σ exactly at the root.
        let a = truncnormal_a();
        assert!((a * a - 9.0 * truncated_variance(a)).abs() < 1e-12);
        assert!((2.954..2.955).contains(&a), "{a}");
        let s = 3.0 * 2.5 / a;
        assert!((s * truncated_variance(a).sqrt() - 2.5).abs() < 1e-12);
        // Sampled: 200 000 draws each, within 4 standard errors of σ and of mean 0.
        let n = 200_000;
        for d in Distribution::ALL {
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            let sigma = 1.7;
            let xs: Vec<f64> = (0..n).map(|_| d.sample(&mut rng, sigma)).collect();
            let mean = xs.iter().sum::<f64>() / n as f64;
            let sd = (xs.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
            assert!(
                mean.abs() < 4.0 * sigma / (n as f64).sqrt(),
                "{d:?} mean {mean}"
            );
            // The standard error of an RMS estimate is below σ/√n for these tails.
            assert!(
                (sd / sigma - 1.0).abs() < 4.0 / (n as f64).sqrt(),
                "{d:?} sd {sd}"
            );
            // Bounded ones stay in their support.
            let bound = match d {
                Distribution::Normal => f64::INFINITY,
                Distribution::Uniform => 3f64.sqrt() * sigma,
                Distribution::Triangular => 6f64.sqrt() * sigma,
                Distribution::TruncNormal => 3.0 * sigma,
            };
            assert!(xs.iter().all(|x| x.abs() <= bound), "{d:?}");
            // The share within ±2σ matches `within`.
            let inside = xs.iter().filter(|x| x.abs() <= 2.0 * sigma).count() as f64 / n as f64;
            let p = d.within(2.0);
            assert!(
                (inside - p).abs() < 4.0 * (p * (1.0 - p) / n as f64).sqrt() + 1e-9,
                "{d:?}"
            );
        }
        assert!((Distribution::Normal.within(3.0) - 0.99730).abs() < 5e-6);
        assert_eq!(
            Distribution::parse("truncnormal"),
            Some(Distribution::TruncNormal)
        );
        assert_eq!(Distribution::parse("cauchy"), None);
    }
}
