//! Design optimisation (docs/model.md §11, beyond the article): the nominal dimensions that
//! make the required accuracy cheapest to manufacture. The objective is the certified
//! optimal tolerance cost `f*(d)` of §7.5 as a function of the nine dimensions `d`, subject
//! to every node of the task grid reachable, every β within its limits and no interference
//! at a clearance over the sweep. The search is CMA-ES ([`cmaes`], a documented
//! implementation after Hansen's tutorial: the crates `cmaes` 0.2, little used and pulling
//! plotters with FreeType by default, and `haru_cmaes`, a one-person port, are not
//! well-kept enough to build on) in the box of ±range around the
//! start, then a local refinement along the design gradient, and the best design is checked
//! again on the 71×41 grid before it is returned.
//!
//! The **design gradient** `∂f*/∂d_j` follows from the envelope theorem: at the optimum
//! `x* = σ*²` with multipliers `λ_p` of the active rows `M_p x ≤ b²`,
//! `∂f*/∂d_j = Σ_p λ_p (∂M_p/∂d_j) · x*` — the rows' derivatives at their (fixed) task
//! nodes by central differences of the kind matrices, nothing re-solved.

use super::allocation::Problem;
use super::allocation::optimum::{self, Constraint, Optimum};
use super::correlation::Correlation;
use super::sensitivity::{KindGrid, KindRows};
use super::workspace::{DEFAULT_GRID, GridSize, TaskGrid};
use crate::clearance::Parts;
use crate::design::{Design, FIELDS};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

pub mod cmaes;

/// How many dimensions a search may vary.
pub const N_DIMENSIONS: usize = 9;

/// The dimensions a search may vary (dotted design-file names), in file order.
pub const DIMENSIONS: [&str; N_DIMENSIONS] = [
    "chain12.active_length",
    "chain12.strut_length",
    "chain3.active_length",
    "chain3.strut_length",
    "chain3.pivot_height",
    "platform.half_length",
    "platform.attach_height",
    "platform.attach_setback",
    "platform.joint_spacing",
];

/// The value of a dimension by its dotted name.
pub fn get(design: &Design, name: &str) -> Option<f64> {
    FIELDS
        .iter()
        .find(|f| f.name == name)
        .map(|f| (f.get)(design))
}

/// Sets a dimension by its dotted name (false for an unknown name).
pub fn set(design: &mut Design, name: &str, value: f64) -> bool {
    match FIELDS.iter().find(|f| f.name == name) {
        Some(f) => {
            *(f.get_mut)(design) = value;
            true
        }
        None => false,
    }
}

/// What the constraints find for a design on a grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check {
    pub nodes: usize,
    pub reachable: usize,
    /// Reachable nodes with a β beyond its limit.
    pub beta_violations: usize,
    /// Reachable nodes where two checked parts come within the clearance.
    pub collisions: usize,
}

impl Check {
    /// Every node reachable, within the β limits and free of interference.
    pub fn ok(&self) -> bool {
        self.reachable == self.nodes && self.beta_violations == 0 && self.collisions == 0
    }

    /// The share of nodes that break a constraint (0 when [`Self::ok`]).
    pub fn violation(&self) -> f64 {
        let n = self.nodes.max(1) as f64;
        ((self.nodes - self.reachable) + self.beta_violations + self.collisions) as f64 / n
    }
}

/// One evaluation of a design: the constraints, and the certified optimal cost when they
/// hold and the optimum solves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignEval {
    pub check: Check,
    pub cost: Option<f64>,
}

impl DesignEval {
    /// Feasible with a cost.
    pub fn valid(&self) -> bool {
        self.check.ok() && self.cost.is_some()
    }
}

/// Evaluates a design on a grid: one configuration per node (IK), its β, its interference
/// at `clearance_mm`, its kind rows, then the certified optimum over the rows.
pub fn evaluate(design: &Design, size: GridSize, clearance_mm: f64) -> DesignEval {
    evaluate_with(design, size, clearance_mm, &Correlation::default())
}

/// [`evaluate`] with the optimum under a correlation of the orientation sources.
pub fn evaluate_with(
    design: &Design,
    size: GridSize,
    clearance_mm: f64,
    correlation: &Correlation,
) -> DesignEval {
    let nodes = size.nodes();
    let empty = Check {
        nodes,
        reachable: 0,
        beta_violations: 0,
        collisions: 0,
    };
    if design.validate().is_err() {
        return DesignEval {
            check: empty,
            cost: None,
        };
    }
    let grid = TaskGrid::new(design, size);
    type Rows = Option<(KindRows, Option<crate::analysis::correlation::KindQuads>)>;
    let per_node: Vec<(Rows, bool, bool, bool)> = (0..nodes)
        .into_par_iter()
        .with_min_len(16)
        .map(|k| {
            let (rho, z) = grid.point(k);
            let Ok(config) = TaskGrid::configuration(design, rho, z) else {
                return (None, false, false, false);
            };
            let beta = config.beta_ok(design).contains(&false);
            let hit = !Parts::new(design, &config)
                .collisions(clearance_mm)
                .is_empty();
            // The rows as the allocation forms them (TaskGrid::orientation_maps), so the
            // cost is the certified optimum `allocate` prints for the design.
            let rows = TaskGrid::orientation_maps(design, rho, z)
                .map(|m| KindRows::of_correlated(&m, correlation));
            (rows, true, beta, hit)
        })
        .collect();
    let check = Check {
        nodes,
        reachable: per_node.iter().filter(|n| n.1).count(),
        beta_violations: per_node.iter().filter(|n| n.2).count(),
        collisions: per_node.iter().filter(|n| n.3).count(),
    };
    if !check.ok() {
        return DesignEval { check, cost: None };
    }
    let across = correlation.across_kinds();
    let quads = across.then(|| per_node.iter().map(|n| n.0.and_then(|r| r.1)).collect());
    let kinds = KindGrid {
        grid,
        rows: per_node.into_iter().map(|n| n.0.map(|r| r.0)).collect(),
        quads,
    };
    let problem = Problem::new_with(design, &kinds, correlation);
    let cost = optimum::solve(&problem).ok().map(|o| o.evaluation.cost);
    DesignEval { check, cost }
}

/// `∂f*/∂d` of the certified optimal cost for each of [`DIMENSIONS`] (per mm), by the
/// envelope theorem from the optimum's multipliers (module docs).
pub fn design_gradient(design: &Design, problem: &Problem, opt: &Optimum) -> [f64; N_DIMENSIONS] {
    let x = opt.evaluation.sigma.map(|s| s * s);
    let active: Vec<(Constraint, f64)> = opt
        .multipliers
        .iter()
        .filter(|(c, l, _)| *l > 0.0 && !matches!(c, Constraint::Upper(_)))
        .map(|(c, l, _)| (*c, *l))
        .collect();
    // Each active row's value σᵀ B_p σ (M_p · x when the rows tell it) at a design.
    let sigma = opt.evaluation.sigma;
    let corr = &problem.correlation;
    let value_at = |d: &Design, rho: f64, z: f64, alpha: bool| -> Option<f64> {
        let m = TaskGrid::orientation_maps(d, rho, z)?;
        if problem.quads.is_some() {
            let q = corr.kind_quads(&m);
            let q = if alpha { q.alpha } else { q.phi };
            return Some(crate::analysis::correlation::quad_value(&q, &sigma));
        }
        let (k, _) = KindRows::of_correlated(&m, corr);
        let row = if alpha { k.alpha } else { k.phi };
        Some(row.iter().zip(&x).map(|(p, q)| p * q).sum::<f64>())
    };
    std::array::from_fn(|j| {
        let v = get(design, DIMENSIONS[j]).unwrap_or(0.0);
        let h = 1e-4 * v.abs().max(1.0);
        let (mut up, mut down) = (design.clone(), design.clone());
        set(&mut up, DIMENSIONS[j], v + h);
        set(&mut down, DIMENSIONS[j], v - h);
        active
            .iter()
            .map(|(c, lambda)| {
                let (Constraint::Alpha(r) | Constraint::Phi(r)) = *c else {
                    return 0.0;
                };
                let alpha = matches!(c, Constraint::Alpha(_));
                let (rho, z) = problem.row_point(r);
                let (Some(a), Some(b)) =
                    (value_at(&up, rho, z, alpha), value_at(&down, rho, z, alpha))
                else {
                    return 0.0;
                };
                lambda * (a - b) / (2.0 * h)
            })
            .sum()
    })
}

/// The design gradient on the default 71×41 grid (what `allocate --method optimum` adds).
pub fn default_gradient(design: &Design) -> Option<[f64; N_DIMENSIONS]> {
    let problem = Problem::compute(design, DEFAULT_GRID);
    let opt = optimum::solve(&problem).ok()?;
    Some(design_gradient(design, &problem, &opt))
}

/// Settings of a search (docs/cli.md "optimize-design").
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Indices into [`DIMENSIONS`] of the dimensions varied.
    pub vary: Vec<usize>,
    /// ± this fraction of the start value (0 < range < 1).
    pub range: f64,
    pub grid: GridSize,
    pub clearance_mm: f64,
    pub seed: u64,
    pub evaluations: usize,
    /// The correlation of the orientation sources the optimal cost is under.
    pub correlation: Correlation,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            vary: (0..N_DIMENSIONS).collect(),
            range: 0.15,
            grid: GridSize { nr: 36, nz: 21 },
            clearance_mm: 0.0,
            seed: 0,
            evaluations: 1200,
            correlation: Correlation::default(),
        }
    }
}

/// Why a search gave no design.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimiseError {
    #[error("the start design: {0}")]
    Start(String),
    #[error(
        "no valid design found: every design tried breaks reachability, the β limits or the clearance on the {0} check (try a smaller range or clearance)"
    )]
    NoValid(GridSize),
    #[error("the search was cancelled")]
    Cancelled,
}

/// A search's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The start's and the best design's certified optimal cost on the 71×41 grid.
    pub start_cost: f64,
    pub best: Design,
    pub best_cost: f64,
    pub evaluations: usize,
    /// Best valid cost after each CMA-ES iteration (the start's before the first valid).
    pub convergence: Vec<f64>,
}

/// The design at search point `u ∈ [−1, 1]^n` (each varied dimension at start × (1 + range·u)).
pub fn design_at(start: &Design, s: &Settings, u: &[f64]) -> Design {
    let mut d = start.clone();
    for (i, j) in s.vary.iter().enumerate() {
        let v0 = get(start, DIMENSIONS[*j]).unwrap_or(0.0);
        set(
            &mut d,
            DIMENSIONS[*j],
            v0 * (1.0 + s.range * u[i].clamp(-1.0, 1.0)),
        );
    }
    d
}

/// Searches for the cheapest valid design (module docs). `progress` hears the iteration and
/// the best cost so far; `cancel` stops it between iterations.
pub fn optimise(
    start: &Design,
    s: &Settings,
    progress: &(dyn Fn(usize, f64) + Sync),
    cancel: &AtomicBool,
) -> Result<Outcome, OptimiseError> {
    start
        .validate()
        .map_err(|e| OptimiseError::Start(e.to_string()))?;
    let first = evaluate_with(start, s.grid, s.clearance_mm, &s.correlation);
    let start_cost = match (first.valid(), first.cost) {
        (true, Some(c)) => c,
        _ => {
            return Err(OptimiseError::Start(format!(
                "it is not valid on the {} search grid ({} of {} nodes reachable, {} beyond a β limit, {} with interference)",
                s.grid,
                first.check.reachable,
                first.check.nodes,
                first.check.beta_violations,
                first.check.collisions
            )));
        }
    };
    // Infeasible points rank behind every feasible one, by how much they break.
    let penalty = 1e3 * start_cost;
    let objective = |u: &[f64]| -> (f64, Option<f64>) {
        let outside: f64 = u.iter().map(|v| (v.abs() - 1.0).max(0.0).powi(2)).sum();
        let e = evaluate_with(
            &design_at(start, s, u),
            s.grid,
            s.clearance_mm,
            &s.correlation,
        );
        match (e.valid(), e.cost) {
            (true, Some(c)) if outside == 0.0 => (c, Some(c)),
            (true, Some(c)) => (c + penalty * outside, None),
            _ => (penalty * (1.0 + e.check.violation() + outside), None),
        }
    };
    let n = s.vary.len();
    // The valid candidates seen, best first (a few kept for the final check).
    let mut kept: Vec<(f64, Vec<f64>)> = vec![(start_cost, vec![0.0; n])];
    let mut convergence = Vec::new();
    let mut evaluations = 1;
    if n > 0 {
        let mut es = cmaes::Cmaes::new(vec![0.0; n], 0.3, s.seed);
        while evaluations < s.evaluations {
            if cancel.load(Ordering::Relaxed) {
                return Err(OptimiseError::Cancelled);
            }
            let points = es.ask();
            let values: Vec<(f64, Option<f64>)> = points.par_iter().map(|u| objective(u)).collect();
            evaluations += points.len();
            for (u, (_, valid)) in points.iter().zip(&values) {
                if let Some(c) = valid {
                    kept.push((*c, u.clone()));
                }
            }
            kept.sort_by(|a, b| a.0.total_cmp(&b.0));
            kept.truncate(16);
            es.tell(&points, &values.iter().map(|v| v.0).collect::<Vec<_>>());
            let best = kept[0].0;
            convergence.push(best);
            progress(convergence.len(), best);
            if es.converged() {
                break;
            }
        }
        // Local refinement along the design gradient (projected into the box), accepted
        // only where valid and cheaper.
        let (mut best_c, mut best_u) = kept[0].clone();
        for _ in 0..6 {
            if cancel.load(Ordering::Relaxed) {
                return Err(OptimiseError::Cancelled);
            }
            let d = design_at(start, s, &best_u);
            let problem = Problem::compute_with(&d, s.grid, &s.correlation);
            let Ok(opt) = optimum::solve(&problem) else {
                break;
            };
            let g = design_gradient(&d, &problem, &opt);
            // In search units: ∂f/∂u_i = ∂f/∂d_j · start_j · range.
            let gu: Vec<f64> = s
                .vary
                .iter()
                .map(|j| g[*j] * get(start, DIMENSIONS[*j]).unwrap_or(0.0) * s.range)
                .collect();
            let norm = gu.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm.is_nan() || norm <= 0.0 {
                break;
            }
            let mut improved = false;
            let mut step = 0.05;
            for _ in 0..5 {
                let u: Vec<f64> = best_u
                    .iter()
                    .zip(&gu)
                    .map(|(u, g)| (u - step * g / norm).clamp(-1.0, 1.0))
                    .collect();
                evaluations += 1;
                if let (_, Some(c)) = objective(&u)
                    && c < best_c
                {
                    best_c = c;
                    best_u = u.clone();
                    kept.push((c, u));
                    improved = true;
                    break;
                }
                step *= 0.5;
            }
            if !improved {
                break;
            }
        }
        kept.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    // The start's cost on the full grid, to compare like with like.
    let start_cost = evaluate_with(start, DEFAULT_GRID, s.clearance_mm, &s.correlation)
        .cost
        .unwrap_or(start_cost);
    // The final check on the full grid: the best candidate that passes it.
    for (_, u) in &kept {
        let d = design_at(start, s, u);
        let full = evaluate_with(&d, DEFAULT_GRID, s.clearance_mm, &s.correlation);
        if let (true, Some(c)) = (full.valid(), full.cost) {
            let mut best = d;
            if best != *start {
                best.name = format!("{} (optimised)", start.name);
            }
            return Ok(Outcome {
                start_cost,
                best,
                best_cost: c,
                evaluations,
                convergence,
            });
        }
    }
    Err(OptimiseError::NoValid(DEFAULT_GRID))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_evaluation_on_36x21() {
        let d = Design::default();
        let t0 = std::time::Instant::now();
        let e = evaluate(&d, GridSize { nr: 36, nz: 21 }, 0.0);
        eprintln!("evaluation {:?}", t0.elapsed());

        assert!(e.valid(), "{e:?}");
    }
}
