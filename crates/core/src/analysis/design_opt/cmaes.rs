//! CMA-ES, the covariance matrix adaptation evolution strategy (Hansen, "The CMA Evolution
//! Strategy: A Tutorial", 2016, with its default parameters): ask for a population of
//! points drawn from `N(m, σ² C)`, tell their values, and the mean, step size `σ` and
//! covariance `C` adapt (weighted recombination of the better half, cumulative step-size
//! adaptation, rank-one and rank-μ updates). Deterministic for a seed (ChaCha8).

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// The strategy's state.
pub struct Cmaes {
    n: usize,
    lambda: usize,
    mu: usize,
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    chi_n: f64,
    mean: DVector<f64>,
    sigma: f64,
    cov: DMatrix<f64>,
    /// `B` (eigenvectors) and `D` (square roots of the eigenvalues) of `C`.
    b: DMatrix<f64>,
    d: DVector<f64>,
    p_sigma: DVector<f64>,
    p_c: DVector<f64>,
    generation: usize,
    rng: ChaCha8Rng,
    /// The draws `z` of the last `ask`, in order.
    last_z: Vec<DVector<f64>>,
}

impl Cmaes {
    /// A strategy in `n = mean.len()` dimensions from `mean` with step size `sigma`.
    pub fn new(mean: Vec<f64>, sigma: f64, seed: u64) -> Self {
        let n = mean.len().max(1);
        let nf = n as f64;
        let lambda = 4 + (3.0 * nf.ln()).floor() as usize;
        let mu = lambda / 2;
        let raw: Vec<f64> = (0..mu)
            .map(|i| (mu as f64 + 0.5).ln() - ((i + 1) as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu =
            (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        Self {
            n,
            lambda,
            mu,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
            mean: DVector::from_vec(if mean.is_empty() { vec![0.0] } else { mean }),
            sigma,
            cov: DMatrix::identity(n, n),
            b: DMatrix::identity(n, n),
            d: DVector::from_element(n, 1.0),
            p_sigma: DVector::zeros(n),
            p_c: DVector::zeros(n),
            generation: 0,
            rng: ChaCha8Rng::seed_from_u64(seed),
            last_z: Vec::new(),
        }
    }

    /// The population size λ.
    pub fn population(&self) -> usize {
        self.lambda
    }

    /// The current step size.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The current mean.
    pub fn mean(&self) -> Vec<f64> {
        self.mean.iter().copied().collect()
    }

    /// λ new points `m + σ B D z`, `z ~ N(0, I)`.
    pub fn ask(&mut self) -> Vec<Vec<f64>> {
        self.last_z = (0..self.lambda)
            .map(|_| DVector::from_fn(self.n, |_, _| StandardNormal.sample(&mut self.rng)))
            .collect();
        self.last_z
            .iter()
            .map(|z| {
                let y = &self.b * z.component_mul(&self.d);
                (&self.mean + y * self.sigma).iter().copied().collect()
            })
            .collect()
    }

    /// Updates the distribution from the values of the last `ask`'s points (smaller is
    /// better; ties keep the order asked).
    pub fn tell(&mut self, points: &[Vec<f64>], values: &[f64]) {
        let n = self.n;
        let mut order: Vec<usize> = (0..points.len().min(values.len())).collect();
        order.sort_by(|a, b| values[*a].total_cmp(&values[*b]).then(a.cmp(b)));
        let x = |i: usize| DVector::from_column_slice(&points[i]);
        let old_mean = self.mean.clone();
        let mut mean = DVector::zeros(n);
        for (w, i) in self.weights.iter().zip(&order) {
            mean += x(*i) * *w;
        }
        let y_w = (&mean - &old_mean) / self.sigma;
        // C^(-1/2) y_w = B D⁻¹ Bᵀ y_w.
        let inv_sqrt =
            &self.b * DMatrix::from_diagonal(&self.d.map(|v| 1.0 / v)) * self.b.transpose();
        let cs = self.c_sigma;
        self.p_sigma =
            &self.p_sigma * (1.0 - cs) + inv_sqrt * &y_w * (cs * (2.0 - cs) * self.mu_eff).sqrt();
        self.generation += 1;
        let norm_ps = self.p_sigma.norm();
        let h_sigma = norm_ps / (1.0 - (1.0 - cs).powi(2 * self.generation as i32)).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * self.chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        let cc = self.c_c;
        self.p_c = &self.p_c * (1.0 - cc) + &y_w * (h * (cc * (2.0 - cc) * self.mu_eff).sqrt());
        let mut rank_mu = DMatrix::zeros(n, n);
        for (w, i) in self.weights.iter().zip(order.iter().take(self.mu)) {
            let y = (x(*i) - &old_mean) / self.sigma;
            rank_mu += &y * y.transpose() * *w;
        }
        let delta = (1.0 - h) * cc * (2.0 - cc);
        self.cov = &self.cov * (1.0 - self.c_1 - self.c_mu)
            + (&self.p_c * self.p_c.transpose() + &self.cov * delta) * self.c_1
            + rank_mu * self.c_mu;
        self.sigma *= ((cs / self.d_sigma) * (norm_ps / self.chi_n - 1.0)).exp();
        self.mean = mean;
        // Symmetric to the last bit, then B and D.
        let c = (&self.cov + self.cov.transpose()) * 0.5;
        let eig = SymmetricEigen::new(c.clone());
        self.cov = c;
        self.b = eig.eigenvectors;
        self.d = eig.eigenvalues.map(|v| v.max(1e-30).sqrt());
    }

    /// Whether the distribution has shrunk below any use (σ·max D < 1e-9).
    pub fn converged(&self) -> bool {
        self.sigma * self.d.max() < 1e-9
    }
}

/// Minimises `f` over `n` variables from `start` with step `sigma`, at most `evaluations`
/// evaluations (the population evaluated in turn): the best point and value.
pub fn minimise(
    f: &dyn Fn(&[f64]) -> f64,
    start: Vec<f64>,
    sigma: f64,
    evaluations: usize,
    seed: u64,
) -> (Vec<f64>, f64) {
    let mut es = Cmaes::new(start.clone(), sigma, seed);
    let mut best = (start.clone(), f(&start));
    let mut used = 1;
    while used < evaluations && !es.converged() {
        let pts = es.ask();
        let vals: Vec<f64> = pts.iter().map(|p| f(p)).collect();
        used += pts.len();
        for (p, v) in pts.iter().zip(&vals) {
            if *v < best.1 {
                best = (p.clone(), *v);
            }
        }
        es.tell(&pts, &vals);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_finds_the_minimum_of_a_rotated_ellipsoid() {
        // f = Σ 10^(3i/(n−1)) (Rx)_i² with a fixed rotation: ill-conditioned, minimum 0 at 0.
        let n = 5;
        let f = |x: &[f64]| -> f64 {
            let y: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| ((i + 2 * j) as f64).cos() * x[j]).sum())
                .collect();
            (0..n)
                .map(|i| 10f64.powf(3.0 * i as f64 / (n - 1) as f64) * y[i] * y[i])
                .sum()
        };
        let (x, v) = minimise(&f, vec![1.0; n], 0.5, 6000, 1);
        assert!(v < 1e-10, "{v} at {x:?}");
    }

    #[test]
    fn it_finds_a_known_constrained_minimum_and_is_deterministic() {
        // min |x − (0.8, 0.8, 0, 0)|² s.t. x0 + x1 ≤ 1 (a death penalty): at (0.5, 0.5, 0, 0).
        let f = |x: &[f64]| -> f64 {
            let g = x[0] + x[1] - 1.0;
            let obj = (x[0] - 0.8).powi(2) + (x[1] - 0.8).powi(2) + x[2] * x[2] + x[3] * x[3];
            if g > 0.0 { 10.0 + g } else { obj }
        };
        let a = minimise(&f, vec![0.0; 4], 0.3, 8000, 7);
        let b = minimise(&f, vec![0.0; 4], 0.3, 8000, 7);
        assert_eq!(a, b, "the same seed, the same result");
        let (x, v) = a;
        assert!((v - 0.18).abs() < 1e-4, "{v}");
        assert!(
            (x[0] - 0.5).abs() < 0.01 && (x[1] - 0.5).abs() < 0.01,
            "{x:?}"
        );
        assert!(x[0] + x[1] <= 1.0);
    }
}
