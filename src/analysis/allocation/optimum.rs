//! The certified optimum of the allocation (MODEL.md §7, beyond the article).
//!
//! With `x_k = σ_k²` the problem is `min Σ s_k / x_k` s.t. `M^α x ≤ [σ_α]²`,
//! `M^φ x ≤ [σ_φ]²`, `x ≤ sup²`: a convex objective over a polyhedron. As a second-order
//! cone programme in `(x, t)`: `min Σ s_k t_k` with `t_k x_k ≥ 1`, each written as
//! `(t_k + x_k, t_k − x_k, 2) ∈ SOC₃`. Solved with Clarabel (interior point), which returns
//! primal and dual solutions, so the result carries its duality gap.

use super::{Evaluation, Problem};
use crate::analysis::sensitivity::N_KINDS;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Why the optimum could not be certified.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimumError {
    #[error("the convex solver could not be set up: {0}")]
    Setup(String),
    #[error("the convex solver stopped with status {0}")]
    Status(String),
}

/// Which constraint a dual multiplier belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraint {
    /// `σ(δα)(p) ≤ [σ_α]` for kept row `p`.
    Alpha(usize),
    /// `σ(δφ)(p) ≤ [σ_φ]` for kept row `p`.
    Phi(usize),
    /// `σ_k ≤ sup`.
    Upper(usize),
}

/// The certified optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    pub evaluation: Evaluation,
    /// Every linear constraint with its multiplier (`λ ≥ 0`) and relative slack.
    pub multipliers: Vec<(Constraint, f64, f64)>,
    /// Primal − dual objective.
    pub duality_gap: f64,
    /// Interior-point iterations.
    pub iterations: u32,
}

impl Optimum {
    /// Constraints active at the optimum (relative slack ≤ 1e-6).
    pub fn active(&self) -> Vec<Constraint> {
        self.multipliers
            .iter()
            .filter(|(_, _, slack)| *slack <= 1e-6)
            .map(|(c, _, _)| *c)
            .collect()
    }
}

/// The constraint matrix in triplet form, with a label per linear row.
#[derive(Default)]
struct Triplets {
    ri: Vec<usize>,
    ci: Vec<usize>,
    vals: Vec<f64>,
    b: Vec<f64>,
    labels: Vec<Constraint>,
    row: usize,
}

impl Triplets {
    /// Rows `r · x ≤ bound²`, labelled by `label(index)`.
    fn linear(&mut self, rows: &[[f64; N_KINDS]], bound: f64, label: impl Fn(usize) -> Constraint) {
        for (p, r) in rows.iter().enumerate() {
            for (k, v) in r.iter().enumerate() {
                if *v != 0.0 {
                    self.ri.push(self.row);
                    self.ci.push(k);
                    self.vals.push(*v);
                }
            }
            self.b.push(bound * bound);
            self.labels.push(label(p));
            self.row += 1;
        }
    }
}

/// The rows of a family that are largest for a few directions `x` (unit vectors, all
/// ones): the starting working set.
fn seed_rows(rows: &[[f64; N_KINDS]]) -> Vec<usize> {
    let mut dirs: Vec<[f64; N_KINDS]> = (0..N_KINDS)
        .map(|k| std::array::from_fn(|j| if j == k { 1.0 } else { 0.0 }))
        .collect();
    dirs.push([1.0; N_KINDS]);
    let mut out: Vec<usize> = dirs
        .iter()
        .filter_map(|x| argmax(rows, x).map(|(i, _)| i))
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

fn dot(r: &[f64; N_KINDS], x: &[f64; N_KINDS]) -> f64 {
    r.iter().zip(x).map(|(a, b)| a * b).sum()
}

fn argmax(rows: &[[f64; N_KINDS]], x: &[f64; N_KINDS]) -> Option<(usize, f64)> {
    rows.iter()
        .enumerate()
        .map(|(i, r)| (i, dot(r, x)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// Rows violated at `x` by more than a relative 1e-9, most violated first (at most `n`).
fn violated(
    rows: &[[f64; N_KINDS]],
    x: &[f64; N_KINDS],
    bound: f64,
    work: &[usize],
    n: usize,
) -> Vec<usize> {
    let b = bound * bound;
    let mut v: Vec<(usize, f64)> = rows
        .iter()
        .enumerate()
        .filter(|(i, _)| !work.contains(i))
        .map(|(i, r)| (i, dot(r, x) / b - 1.0))
        .filter(|(_, e)| *e > 1e-9)
        .collect();
    v.sort_by(|a, b| b.1.total_cmp(&a.1));
    v.into_iter().take(n).map(|(i, _)| i).collect()
}

/// Solves the convex form to high accuracy by constraint generation: the SOCP is solved
/// on a working set of grid rows, every row is checked at its solution, and the most
/// violated rows join the set until none is violated. The last solution is feasible for
/// every row and optimal for a relaxation, hence optimal for the whole problem; its dual
/// (zero on the rows left out) certifies the gap.
pub fn solve(problem: &Problem) -> Result<Optimum, OptimumError> {
    let mut work_a = seed_rows(&problem.alpha_rows);
    let mut work_p = seed_rows(&problem.phi_rows);
    let mut iterations = 0;
    for _ in 0..100 {
        let mut o = solve_subset(problem, &work_a, &work_p)?;
        iterations += o.iterations;
        let x = o.evaluation.sigma.map(|s| s * s);
        let va = violated(
            &problem.alpha_rows,
            &x,
            problem.sigma_alpha_max,
            &work_a,
            16,
        );
        let vp = violated(&problem.phi_rows, &x, problem.sigma_phi_max, &work_p, 16);
        if va.is_empty() && vp.is_empty() {
            o.iterations = iterations;
            return Ok(o);
        }
        work_a.extend(va);
        work_p.extend(vp);
    }
    Err(OptimumError::Status(
        "constraint generation did not settle in 100 rounds".into(),
    ))
}

/// The SOCP on the rows `rows_a` of `M^α` and `rows_p` of `M^φ`.
fn solve_subset(
    problem: &Problem,
    rows_a: &[usize],
    rows_p: &[usize],
) -> Result<Optimum, OptimumError> {
    let n = N_KINDS;
    // Variables z = [x_0..x_8, t_0..t_8].
    let nvar = 2 * n;
    let mut q = vec![0.0; nvar];
    q[n..].copy_from_slice(&problem.cost_weights);
    let p = CscMatrix::zeros((nvar, nvar));

    let mut t = Triplets::default();
    let pick =
        |rows: &[[f64; N_KINDS]], idx: &[usize]| idx.iter().map(|i| rows[*i]).collect::<Vec<_>>();
    t.linear(
        &pick(&problem.alpha_rows, rows_a),
        problem.sigma_alpha_max,
        |j| Constraint::Alpha(rows_a[j]),
    );
    t.linear(
        &pick(&problem.phi_rows, rows_p),
        problem.sigma_phi_max,
        |j| Constraint::Phi(rows_p[j]),
    );
    for k in 0..n {
        let mut unit = [0.0; N_KINDS];
        unit[k] = 1.0;
        t.linear(&[unit], problem.sigma_upper, |_| Constraint::Upper(k));
    }
    let n_linear = t.row;
    // SOC blocks: s = b − A z = (x_k + t_k, t_k − x_k, 2).
    for k in 0..n {
        let r = t.row;
        t.ri.extend([r, r, r + 1, r + 1]);
        t.ci.extend([k, n + k, k, n + k]);
        t.vals.extend([-1.0, -1.0, 1.0, -1.0]);
        t.b.extend([0.0, 0.0, 2.0]);
        t.row += 3;
    }
    let Triplets {
        ri,
        ci,
        vals,
        b,
        labels,
        row,
    } = t;
    let a = CscMatrix::new_from_triplets(row, nvar, ri, ci, vals);
    let mut cones = vec![SupportedConeT::NonnegativeConeT(n_linear)];
    cones.extend((0..n).map(|_| SupportedConeT::SecondOrderConeT(3)));
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-10,
        tol_gap_rel: 1e-10,
        tol_feas: 1e-10,
        max_iter: 200,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings)
        .map_err(|e| OptimumError::Setup(e.to_string()))?;
    solver.solve();
    let sol = &solver.solution;
    if !matches!(
        sol.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return Err(OptimumError::Status(format!("{:?}", sol.status)));
    }
    let sigma: [f64; N_KINDS] = std::array::from_fn(|k| {
        sol.x[k]
            .clamp(f64::MIN_POSITIVE, problem.sigma_upper.powi(2))
            .sqrt()
    });
    let evaluation = problem.evaluate(sigma);
    let multipliers = labels
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let slack = sol.s[i] / b[i];
            (*c, sol.z[i].max(0.0), slack.max(0.0))
        })
        .collect();
    Ok(Optimum {
        evaluation,
        multipliers,
        duality_gap: (sol.obj_val - sol.obj_val_dual).abs(),
        iterations: sol.iterations,
    })
}
