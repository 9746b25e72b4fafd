//! The article's genetic algorithm for the allocation (docs/model.md §7, Table 3 settings).
//!
//! Real-coded on `log σ` (the feasible region is a tiny corner of the σ box), binary
//! tournaments under the feasibility rules (feasible beats infeasible; among feasible the
//! cheaper wins; among infeasible the smaller violation wins), blend crossover, Gaussian
//! mutation, elitism. Constraint handling keeps the population feasible: every child is
//! repaired by scaling all σ by the common factor that puts the binding constraint exactly
//! on its bound (both constraints are homogeneous of degree 2 in σ, so this is exact), then
//! clipped to `sup`. Deterministic for a seed.

use super::{Evaluation, Problem};
use crate::analysis::sensitivity::N_KINDS;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// GA settings; the defaults are the article's Table 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaSettings {
    pub population: usize,
    pub generations: usize,
    /// Crossover probability per pair.
    pub crossover: f64,
    /// Mutation probability per gene.
    pub mutation: f64,
    pub seed: u64,
    /// Individuals carried over unchanged (elitism).
    pub elite: usize,
    /// Lower end of the search box as a fraction of `sup` (σ ∈ [lower·sup, sup]).
    pub lower_fraction: f64,
}

impl Default for GaSettings {
    fn default() -> Self {
        Self {
            population: 50,
            generations: 400,
            crossover: 0.4,
            mutation: 0.04,
            seed: 0,
            elite: 2,
            lower_fraction: 1e-3,
        }
    }
}

/// Reported after every generation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaProgress {
    /// Generations done (1-based).
    pub generation: usize,
    pub generations: usize,
    /// Best feasible cost so far.
    pub best_cost: Option<f64>,
}

/// The GA's result.
#[derive(Debug, Clone, PartialEq)]
pub struct GaResult {
    pub best: Evaluation,
    /// Best feasible cost after each generation (`None` before the first feasible one).
    pub convergence: Vec<Option<f64>>,
}

/// Why the GA stopped without a result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum GaError {
    #[error("the allocation was cancelled after {generation} generations")]
    Cancelled { generation: usize },
    #[error("GA settings: {0}")]
    Settings(&'static str),
}

#[derive(Clone, Copy)]
struct Individual {
    genes: [f64; N_KINDS],
    eval: Evaluation,
    violation: f64,
}

/// Feasibility rules: is `a` better than `b`?
fn better(a: &Individual, b: &Individual) -> bool {
    match (a.eval.feasible, b.eval.feasible) {
        (true, false) => true,
        (false, true) => false,
        (true, true) => a.eval.cost < b.eval.cost,
        (false, false) => a.violation < b.violation,
    }
}

#[derive(Clone, Copy)]
struct Ga<'a> {
    problem: &'a Problem,
    lo: f64,
    hi: f64,
}

impl Ga<'_> {
    /// Scales σ so the binding constraint sits on its bound, clips to the box, sets inert
    /// kinds (no first-order effect) to `sup`, and evaluates.
    fn repair(&self, genes: [f64; N_KINDS]) -> Individual {
        let p = self.problem;
        let mut sigma = genes.map(|g| g.clamp(self.lo, self.hi).exp());
        for (s, inert) in sigma.iter_mut().zip(&p.inert) {
            if *inert {
                *s = p.sigma_upper;
            }
        }
        let (a, f) = p.max_sigmas(&sigma);
        let la = if a > 0.0 {
            p.sigma_alpha_max / a
        } else {
            f64::INFINITY
        };
        let lf = if f > 0.0 {
            p.sigma_phi_max / f
        } else {
            f64::INFINITY
        };
        let lambda = la.min(lf);
        let (mut a2, mut f2) = (a, f);
        let mut exact = true;
        if lambda.is_finite() {
            // A hair inside the bound so rounding never makes it infeasible.
            let lambda = lambda * (1.0 - 1e-12);
            for s in sigma.iter_mut() {
                let scaled = *s * lambda;
                // Clipping at either end of the box changes the maxima.
                exact &= scaled <= p.sigma_upper && scaled.ln() >= self.lo;
                *s = scaled.min(p.sigma_upper);
            }
            // Both maxima are homogeneous of degree 1 in σ.
            a2 *= lambda;
            f2 *= lambda;
        } else {
            sigma = [p.sigma_upper; N_KINDS];
            exact = false;
        }
        let genes = sigma.map(|s| s.ln().clamp(self.lo, self.hi));
        let sigma = genes.map(f64::exp);
        // exp(ln σ) may differ from σ in the last bit, and clipping changes the maxima:
        // scan again only when clipping happened.
        let (a2, f2) = if exact {
            (a2, f2)
        } else {
            p.max_sigmas(&sigma)
        };
        let eval = p.evaluation_of(sigma, a2, f2);
        Individual {
            genes,
            eval,
            violation: p.violation_of(&sigma, a2, f2),
        }
    }
}

/// Runs the GA. `progress` is called after every generation; `cancel` is checked before
/// every generation, so cancelling stops it within one generation.
pub fn run(
    problem: &Problem,
    settings: &GaSettings,
    progress: &mut dyn FnMut(&GaProgress),
    cancel: &AtomicBool,
) -> Result<GaResult, GaError> {
    if settings.population < 2 {
        return Err(GaError::Settings("population must be at least 2"));
    }
    if settings.generations == 0 {
        return Err(GaError::Settings("generations must be at least 1"));
    }
    if !(0.0..=1.0).contains(&settings.crossover) || !(0.0..=1.0).contains(&settings.mutation) {
        return Err(GaError::Settings("probabilities must lie in [0, 1]"));
    }
    let ga = Ga {
        problem,
        lo: (problem.sigma_upper * settings.lower_fraction).ln(),
        hi: problem.sigma_upper.ln(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let span = ga.hi - ga.lo;
    // Mutation step: a tenth of the box in log σ.
    let step = Normal::new(0.0, 0.1 * span).map_err(|_| GaError::Settings("bad box"))?;
    let mut pop: Vec<Individual> = (0..settings.population)
        .map(|_| ga.repair(std::array::from_fn(|_| rng.random_range(ga.lo..=ga.hi))))
        .collect();
    let elite = settings.elite.min(settings.population);
    let mut convergence = Vec::with_capacity(settings.generations);
    let mut best_so_far: Option<Individual> = None;
    for generation in 0..settings.generations {
        if cancel.load(Ordering::Relaxed) {
            return Err(GaError::Cancelled { generation });
        }
        pop.sort_by(|a, b| {
            if better(a, b) {
                std::cmp::Ordering::Less
            } else if better(b, a) {
                std::cmp::Ordering::Greater
            } else {
                std::cmp::Ordering::Equal
            }
        });
        let mut next: Vec<Individual> = pop[..elite].to_vec();
        let tournament = |rng: &mut ChaCha8Rng, pop: &[Individual]| -> Individual {
            let a = &pop[rng.random_range(0..pop.len())];
            let b = &pop[rng.random_range(0..pop.len())];
            if better(b, a) { *b } else { *a }
        };
        // Children's genes come from the one seeded stream, in order; their repair and
        // evaluation (pure functions) then run in parallel, so the result does not depend
        // on the thread count.
        let mut children: Vec<[f64; N_KINDS]> = Vec::with_capacity(settings.population);
        while elite + children.len() < settings.population {
            let pa = tournament(&mut rng, &pop);
            let pb = tournament(&mut rng, &pop);
            let (mut ca, mut cb) = (pa.genes, pb.genes);
            if rng.random_bool(settings.crossover) {
                // Blend crossover (BLX-0.5) per gene.
                for k in 0..N_KINDS {
                    let (x, y) = (pa.genes[k], pb.genes[k]);
                    let (lo, hi) = (x.min(y), x.max(y));
                    let d = 0.5 * (hi - lo);
                    ca[k] = rng.random_range(lo - d..=hi + d);
                    cb[k] = rng.random_range(lo - d..=hi + d);
                }
            }
            for child in [&mut ca, &mut cb] {
                for g in child.iter_mut() {
                    if rng.random_bool(settings.mutation) {
                        *g += step.sample(&mut rng);
                    }
                }
            }
            children.push(ca);
            if elite + children.len() < settings.population {
                children.push(cb);
            }
        }
        next.par_extend(children.into_par_iter().map(|g| ga.repair(g)));
        pop = next;
        for ind in &pop {
            if best_so_far.is_none_or(|b| better(ind, &b)) {
                best_so_far = Some(*ind);
            }
        }
        let best_cost = best_so_far.filter(|b| b.eval.feasible).map(|b| b.eval.cost);
        convergence.push(best_cost);
        progress(&GaProgress {
            generation: generation + 1,
            generations: settings.generations,
            best_cost,
        });
    }
    let best = best_so_far.map(|b| b.eval).unwrap_or_else(|| pop[0].eval);
    Ok(GaResult { best, convergence })
}
