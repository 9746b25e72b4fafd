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

    /// The draw of standard deviation `sigma` (mean 0) at the standard normal value `z`
    /// through the Gaussian copula: the distribution's quantile at `Φ(z)` (for the normal
    /// itself, `σ z`: exact).
    pub fn from_normal(&self, z: f64, sigma: f64) -> f64 {
        let u = normal_cdf(z).clamp(1e-300, 1.0 - 1e-16);
        match self {
            Distribution::Normal => z * sigma,
            Distribution::Uniform => (2.0 * u - 1.0) * 3f64.sqrt() * sigma,
            Distribution::Triangular => {
                let c = 6f64.sqrt() * sigma;
                if u < 0.5 {
                    c * (-1.0 + (2.0 * u).sqrt())
                } else {
                    c * (1.0 - (2.0 * (1.0 - u)).sqrt())
                }
            }
            Distribution::TruncNormal => {
                let a = truncnormal_a();
                let (lo, hi) = (normal_cdf(-a), normal_cdf(a));
                3.0 * sigma / a * normal_quantile(lo + u * (hi - lo))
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

/// Measured deviations of one kind's parts (a `[distribution]` entry `{ file = … }`):
/// drawn with replacement in Monte Carlo instead of a distribution of the kind's σ.
#[derive(Debug, Clone)]
pub struct PartsSample {
    /// The file as the table names it (relative to the tolerances file or the review):
    /// what messages and `--json` show.
    pub file: String,
    /// Where it was read from (a review's is absolute, so the review saves it relative to
    /// wherever it is saved).
    pub path: std::path::PathBuf,
    /// The deviations (µm or µrad), in file order.
    pub values: std::sync::Arc<Vec<f64>>,
}

/// Two samples are the same when read from the same file with the same values (the name
/// a table gives it depends on where the table is).
impl PartialEq for PartsSample {
    fn eq(&self, other: &Self) -> bool {
        self.path == other.path && self.values == other.values
    }
}

impl PartsSample {
    /// The sample's mean.
    pub fn mean(&self) -> f64 {
        self.values.iter().sum::<f64>() / self.values.len().max(1) as f64
    }

    /// The sample's standard deviation (about its mean, `n − 1`).
    pub fn sigma(&self) -> f64 {
        let n = self.values.len();
        if n < 2 {
            return 0.0;
        }
        let m = self.mean();
        (self.values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    }
}

/// The most rows a parts file may have.
pub const MAX_PARTS: usize = 1_000_000;

/// Parses a parts file through the one delimited reader ([`crate::delimited`]): a column
/// with the header `deviation` (other columns, such as a part's id, ignored), one number a
/// row, at least 2; errors name the line (and the column).
pub fn parse_parts(text: &str) -> Result<Vec<f64>, String> {
    let table = crate::delimited::read(text, MAX_PARTS).map_err(|e| {
        if e.starts_with("empty file") {
            "empty file: expected the header 'deviation'".to_string()
        } else {
            e
        }
    })?;
    let Some(col) = table.header.iter().position(|h| h == "deviation") else {
        return Err(format!(
            "line {}: '{}': expected the header 'deviation' (a column of measured deviations, µm or µrad)",
            table.header_line,
            table.header.join(&(table.delimiter as char).to_string())
        ));
    };
    let mut numbers = crate::delimited::Numbers::new(table.delimiter);
    let out = (table.rows.iter())
        .map(|r| numbers.parse(&r.fields[col], r, "deviation"))
        .collect::<Result<Vec<f64>, String>>()?;
    if out.len() < 2 {
        return Err(format!(
            "{} measured part(s): at least 2 are needed",
            out.len()
        ));
    }
    Ok(out)
}

/// Reads a parts file ([`parse_parts`]) through the bounded reader; errors name the file.
pub fn read_parts(path: &std::path::Path, named: &str) -> Result<PartsSample, String> {
    let text = crate::files::read_text(path, crate::files::INPUT_LIMIT)
        .map_err(|e| format!("'{}': {e}", path.display()))?;
    let values = parse_parts(&text).map_err(|e| format!("'{}': {e}", path.display()))?;
    Ok(PartsSample {
        file: named.to_string(),
        path: path.to_path_buf(),
        values: std::sync::Arc::new(values),
    })
}

/// A `[distribution]` entry: a distribution's name, or a file of measured parts
/// (`{ file = "parts.csv" }`; any other key is refused, naming it).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum DistributionEntry {
    Name(String),
    File { file: String },
}

impl<'de> serde::Deserialize<'de> for DistributionEntry {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        #[derive(serde::Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Name(String),
            Table(std::collections::BTreeMap<String, toml::Value>),
        }
        match Raw::deserialize(d).map_err(|_| {
            D::Error::custom("expected a distribution's name or { file = \"parts.csv\" }")
        })? {
            Raw::Name(n) => Ok(Self::Name(n)),
            Raw::Table(t) => {
                if let Some(k) = t.keys().find(|k| k.as_str() != "file") {
                    return Err(D::Error::custom(format!(
                        "unknown key '{k}' (an entry of measured parts has only 'file')"
                    )));
                }
                match t.get("file") {
                    Some(toml::Value::String(f)) => Ok(Self::File { file: f.clone() }),
                    _ => Err(D::Error::custom(
                        "give the parts file as file = \"parts.csv\"",
                    )),
                }
            }
        }
    }
}

/// The standard normal CDF `Φ(z)`.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// The standard normal quantile `Φ⁻¹(u)` for `u` in (0, 1): Acklam's rational
/// approximation, refined by one Halley step on `Φ` (to about 1e-15).
pub fn normal_quantile(u: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.383_577_518_672_69e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    if u <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if u >= 1.0 {
        return f64::INFINITY;
    }
    let low = 0.02425;
    let x = if u < low {
        let q = (-2.0 * u.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if u <= 1.0 - low {
        let q = u - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - u).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    // One Halley step.
    let e = normal_cdf(x) - u;
    let g = e * (2.0 * std::f64::consts::PI).sqrt() * (x * x / 2.0).exp();
    x - g / (1.0 + x * g / 2.0)
}

/// The Wilson score interval (95 %) of a proportion of `good` in `n` trials.
pub fn wilson_95(good: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let z = 1.959_963_984_540_054;
    let (n, p) = (n as f64, good as f64 / n as f64);
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * ((p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt()) / d;
    // At the ends the interval reaches 0 or 1 exactly (the rounding would leave it short).
    let lo = if good == 0 { 0.0 } else { (c - h).max(0.0) };
    let hi = if good as f64 == n {
        1.0
    } else {
        (c + h).min(1.0)
    };
    [lo, hi]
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
