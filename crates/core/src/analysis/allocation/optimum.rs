//! The certified optimum of the allocation (docs/model.md §7, beyond the article).
//!
//! With `x_k = σ_k²` the problem is `min Σ s_k / x_k` s.t. `M^α x ≤ [σ_α]²`,
//! `M^φ x ≤ [σ_φ]²`, `x ≤ sup²`: a convex objective over a polyhedron. As a second-order
//! cone programme in `(x, t)`: `min Σ s_k t_k` with `t_k x_k ≥ 1`, each written as
//! `(t_k + x_k, t_k − x_k, 2) ∈ SOC₃`. Solved with Clarabel (interior point), which returns
//! primal and dual solutions, so the result carries its duality gap.
//!
//! Only a few nodes near the task section's boundary are ever active, so the programme is
//! solved by cutting planes: on a small working set of rows, then every row is scanned once
//! (through the envelope trees, [`super::rows`]) for the ones the solution violates, the
//! most violated join the set, and it is solved again; a few rounds settle it. The last
//! solution satisfies every row and is optimal for a relaxation, hence optimal for the whole
//! problem, and its dual (zero on the rows left out) is feasible for the whole dual, so the
//! duality gap and the KKT conditions certify it over every row.
//!
//! Each kind's variable is scaled by the largest `x_k` the bounds allow it alone, so the
//! solver sees numbers near 1 whatever the size of the bounds.

use super::rows::{Row, RowSet};
use super::{Evaluation, Problem};
use crate::analysis::correlation::{N_QUAD, Quad, products, quad_index};
use crate::analysis::sensitivity::N_KINDS;
use crate::error_model::sources::KINDS;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Why the optimum could not be certified.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimumError {
    #[error("the convex solver could not be set up: {0}")]
    Setup(String),
    /// The interior-point method stopped without a solution to its tolerances.
    #[error(
        "the convex solver stopped with status {status} after {iterations} iterations: the bounds [σ_α] = {sigma_alpha} µrad and [σ_φ] = {sigma_phi} µrad need σ between {sigma_low:.3e} and sigma_upper = {sigma_upper} (a spread of {spread:.1e}), too wide for the solver's precision; loosen the bounds or lower allocation.sigma_upper, or change length_cost / angle_cost to nearer 1"
    )]
    Numerical {
        status: String,
        iterations: u32,
        sigma_alpha: f64,
        sigma_phi: f64,
        sigma_low: f64,
        sigma_upper: f64,
        spread: f64,
    },
    /// No row is reachable.
    #[error("the allocation has no constraint row (no reachable node)")]
    Empty,
    #[error("constraint generation did not settle in {0} rounds")]
    Rounds(usize),
}

/// Which constraint a dual multiplier belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraint {
    /// `σ(δα)(p) ≤ [σ_α]` for row `p` of [`Problem::alpha_rows`].
    Alpha(usize),
    /// `σ(δφ)(p) ≤ [σ_φ]` for row `p` of [`Problem::phi_rows`].
    Phi(usize),
    /// `σ_k² ≤ γ_k`: the bound `σ_k ≤ sup`, or, where the rows allow kind `k` less than
    /// `sup` even alone, that smaller implied bound (which is then never active).
    Upper(usize),
}

/// The certified optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    pub evaluation: Evaluation,
    /// The linear constraints of the last working set with their multipliers (`λ ≥ 0`, for
    /// the constraints written as `M_p · x ≤ b²` and `x_k ≤ γ_k`, see [`Constraint::Upper`])
    /// and relative slacks; every other row has multiplier 0.
    pub multipliers: Vec<(Constraint, f64, f64)>,
    /// Primal − dual objective, in cost units (the solver's gap times `W`; decoupled kinds,
    /// whose solver weight is 1, add a negligible part).
    pub duality_gap: f64,
    /// Interior-point iterations, all rounds together.
    pub iterations: u32,
    /// Cutting-plane rounds (solves).
    pub rounds: usize,
    /// Rows in the last working set (both families).
    pub working_rows: usize,
    /// The largest relative violation `M_p · x / b² − 1` over every row (≤ 1e-9).
    pub max_violation: f64,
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

/// Relative violation above which a row joins the working set.
const VIOLATION_TOL: f64 = 1e-9;
/// Rows added per family per round (the most violated).
const ADD_PER_ROUND: usize = 16;
/// Rounds before giving up.
const MAX_ROUNDS: usize = 100;

/// The rows that are largest for a few directions `x` (unit vectors, all ones): the
/// starting working set.
pub fn seed_rows(rows: &RowSet) -> Vec<usize> {
    let mut dirs: Vec<Row> = (0..N_KINDS)
        .map(|k| std::array::from_fn(|j| if j == k { 1.0 } else { 0.0 }))
        .collect();
    dirs.push([1.0; N_KINDS]);
    let mut out: Vec<usize> = dirs
        .iter()
        .filter_map(|x| rows.argmax(x).map(|(i, _)| i))
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Rows violated at `x` by more than [`VIOLATION_TOL`] and not in the working set, most
/// violated first (at most `n`), and the largest relative violation over every row.
fn violated<const N: usize>(
    rows: &RowSet<N>,
    x: &[f64; N],
    bound: f64,
    work: &[bool],
    n: usize,
) -> (Vec<usize>, f64) {
    let b = bound * bound;
    let worst = rows.max_dot(x) / b - 1.0;
    let mut v: Vec<(usize, f64)> = rows
        .above(x, b * (1.0 + VIOLATION_TOL))
        .into_iter()
        .filter(|(i, _)| !work[*i])
        .collect();
    v.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    (v.into_iter().take(n).map(|(i, _)| i).collect(), worst)
}

/// The default tolerance set of a design (what maps, Monte Carlo and the app start from
/// when none is given): the certified optimum on the default 71×41 grid.
pub fn default_sigma(design: &crate::design::Design) -> Result<[f64; N_KINDS], OptimumError> {
    Ok(solve(&Problem::default_for(design))?.evaluation.sigma)
}

/// [`default_sigma`] under a correlation of the orientation sources.
pub fn default_sigma_with(
    design: &crate::design::Design,
    correlation: &crate::analysis::correlation::Correlation,
) -> Result<[f64; N_KINDS], OptimumError> {
    if correlation.is_independent() {
        return default_sigma(design);
    }
    let p = Problem::compute_with(
        design,
        crate::analysis::workspace::DEFAULT_GRID,
        correlation,
    );
    Ok(solve(&p)?.evaluation.sigma)
}

/// The certified optimum, starting from [`seed_rows`].
pub fn solve(problem: &Problem) -> Result<Optimum, OptimumError> {
    solve_from(
        problem,
        &seed_rows(&problem.alpha),
        &seed_rows(&problem.phi),
    )
}

/// The certified optimum by constraint generation from the working sets `start_alpha` and
/// `start_phi` (row indices; out-of-range ones are ignored). The result does not depend on
/// them beyond the solver's tolerances; with every row given it is one full solve.
pub fn solve_from(
    problem: &Problem,
    start_alpha: &[usize],
    start_phi: &[usize],
) -> Result<Optimum, OptimumError> {
    if problem.alpha.is_empty() && problem.phi.is_empty() {
        return Err(OptimumError::Empty);
    }
    let mut in_a = vec![false; problem.alpha.len()];
    let mut in_p = vec![false; problem.phi.len()];
    let mut work_a = Vec::new();
    let mut work_p = Vec::new();
    let add = |work: &mut Vec<usize>, flags: &mut [bool], idx: &[usize]| {
        for &i in idx {
            if i < flags.len() && !flags[i] {
                flags[i] = true;
                work.push(i);
            }
        }
    };
    add(&mut work_a, &mut in_a, start_alpha);
    add(&mut work_p, &mut in_p, start_phi);
    let scale = Scale::of(problem);
    let mut iterations = 0;
    for round in 1..=MAX_ROUNDS {
        let mut o = match &problem.quads {
            Some(q) => solve_subset_quad(problem, q, &scale, &work_a, &work_p)?,
            None => solve_subset(problem, &scale, &work_a, &work_p)?,
        };
        iterations += o.iterations;
        let ((va, wa), (vp, wp)) = match &problem.quads {
            // Across kinds: the rows are the kind matrices against the products σ_k σ_l.
            Some((qa, qp)) => {
                let x = products(&o.evaluation.sigma);
                (
                    violated(qa, &x, problem.sigma_alpha_max, &in_a, ADD_PER_ROUND),
                    violated(qp, &x, problem.sigma_phi_max, &in_p, ADD_PER_ROUND),
                )
            }
            None => {
                let x = o.evaluation.sigma.map(|s| s * s);
                (
                    violated(
                        &problem.alpha,
                        &x,
                        problem.sigma_alpha_max,
                        &in_a,
                        ADD_PER_ROUND,
                    ),
                    violated(
                        &problem.phi,
                        &x,
                        problem.sigma_phi_max,
                        &in_p,
                        ADD_PER_ROUND,
                    ),
                )
            }
        };
        if va.is_empty() && vp.is_empty() {
            o.iterations = iterations;
            o.rounds = round;
            o.working_rows = work_a.len() + work_p.len();
            o.max_violation = wa.max(wp);
            return Ok(o);
        }
        add(&mut work_a, &mut in_a, &va);
        add(&mut work_p, &mut in_p, &vp);
    }
    Err(OptimumError::Rounds(MAX_ROUNDS))
}

/// Per-kind variable scales `γ_k`: the largest `x_k` that the bounds allow kind `k` alone,
/// `min(sup², [σ_α]²/max_p M^α_pk, [σ_φ]²/max_p M^φ_pk)`; the solver works on `y = x/γ`,
/// whose entries lie in (0, 1], and on the cost divided by `W = Σ s_k/γ_k`.
struct Scale {
    gamma: Row,
    w: f64,
    /// Kinds in no row at all (inert): decoupled from everything, optimal at `sup`
    /// whatever their weight, so the solver gets weight 1 for them rather than a weight that
    /// may be negligible beside the others'.
    decoupled: [bool; N_KINDS],
}

impl Scale {
    fn of(problem: &Problem) -> Self {
        let (ea, ep) = (problem.alpha.envelope(), problem.phi.envelope());
        let sup2 = problem.sigma_upper * problem.sigma_upper;
        let gamma: Row = std::array::from_fn(|k| {
            let mut g = sup2;
            if ea[k] > 0.0 {
                g = g.min(problem.sigma_alpha_max.powi(2) / ea[k]);
            }
            if ep[k] > 0.0 {
                g = g.min(problem.sigma_phi_max.powi(2) / ep[k]);
            }
            g
        });
        let decoupled: [bool; N_KINDS] = std::array::from_fn(|k| ea[k] == 0.0 && ep[k] == 0.0);
        let w: f64 = (0..N_KINDS)
            .filter(|k| !decoupled[*k])
            .map(|k| problem.cost_weights[k] / gamma[k])
            .sum();
        Self {
            gamma,
            w: if w > 0.0 { w } else { 1.0 },
            decoupled,
        }
    }

    /// The solver's cost weight of kind `k`.
    fn weight(&self, k: usize, s_k: f64) -> f64 {
        if self.decoupled[k] {
            1.0
        } else {
            s_k / self.gamma[k] / self.w
        }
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
    /// Factor from the scaled row's multiplier to the original constraint's.
    to_original: Vec<f64>,
    row: usize,
}

impl Triplets {
    /// The row `a · y ≤ rhs` (nonzero entries only).
    fn linear(&mut self, a: &Row, rhs: f64, label: Constraint, to_original: f64) {
        for (k, v) in a.iter().enumerate() {
            if *v != 0.0 {
                self.ri.push(self.row);
                self.ci.push(k);
                self.vals.push(*v);
            }
        }
        self.b.push(rhs);
        self.labels.push(label);
        self.to_original.push(to_original);
        self.row += 1;
    }
}

/// The SOCP on the rows `rows_a` of `M^α` and `rows_p` of `M^φ`, in scaled variables.
fn solve_subset(
    problem: &Problem,
    scale: &Scale,
    rows_a: &[usize],
    rows_p: &[usize],
) -> Result<Optimum, OptimumError> {
    let n = N_KINDS;
    let g = &scale.gamma;
    // Variables z = [y_0..y_8, t_0..t_8]; cost Σ (s_k/γ_k)/W · t_k with t_k y_k ≥ 1.
    let nvar = 2 * n;
    let mut q = vec![0.0; nvar];
    for k in 0..n {
        q[n + k] = scale.weight(k, problem.cost_weights[k]);
    }

    // A row M_p · x ≤ b² reads (M_pk γ_k / b²) · y ≤ 1; its multiplier z maps back to
    // λ = z W / b² for the original constraint (the cost was divided by W).
    let mut t = Triplets::default();
    let families = [
        (problem.alpha.rows(), rows_a, problem.sigma_alpha_max, true),
        (problem.phi.rows(), rows_p, problem.sigma_phi_max, false),
    ];
    for (rows, idx, bound, is_alpha) in families {
        let b2 = bound * bound;
        for &i in idx {
            let a: Row = std::array::from_fn(|k| rows[i][k] * g[k] / b2);
            let label = if is_alpha {
                Constraint::Alpha(i)
            } else {
                Constraint::Phi(i)
            };
            t.linear(&a, 1.0, label, scale.w / b2);
        }
    }
    let sup2 = problem.sigma_upper * problem.sigma_upper;
    for k in 0..n {
        let mut unit = [0.0; N_KINDS];
        unit[k] = 1.0;
        // x_k ≤ γ_k, i.e. y_k ≤ 1: where γ_k = sup² this is the bound σ_k ≤ sup; elsewhere
        // it is implied by the full problem's rows (the row with the largest M_pk alone
        // allows no more) and keeps every working set bounded. From the stationarity of the
        // kind's cost term, λ = ν (s_k/γ_k²)/q_k (= ν W/γ_k for a coupled kind).
        let s_k = problem.cost_weights[k];
        let to_original = s_k / (g[k] * g[k]) / scale.weight(k, s_k);
        t.linear(&unit, 1.0, Constraint::Upper(k), to_original);
    }
    let n_linear = t.row;
    // SOC blocks: s = b − A z = (y_k + t_k, t_k − y_k, 2).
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
        to_original,
        row,
    } = t;
    let a = CscMatrix::new_from_triplets(row, nvar, ri, ci, vals);
    let mut cones = vec![SupportedConeT::NonnegativeConeT(n_linear)];
    cones.extend((0..n).map(|_| SupportedConeT::SecondOrderConeT(3)));
    let sol = &run_clarabel(problem, scale, &q, &a, &b, &cones)?;
    let sigma: [f64; N_KINDS] =
        std::array::from_fn(|k| (sol.x[k] * g[k]).clamp(f64::MIN_POSITIVE, sup2).sqrt());
    let evaluation = problem.evaluate(sigma);
    let multipliers = labels
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let slack = sol.s[i] / b[i];
            (*c, sol.z[i].max(0.0) * to_original[i], slack.max(0.0))
        })
        .collect();
    Ok(Optimum {
        evaluation,
        multipliers,
        duality_gap: scale.w * (sol.obj_val - sol.obj_val_dual).abs(),
        iterations: sol.iterations,
        rounds: 1,
        working_rows: rows_a.len() + rows_p.len(),
        max_violation: 0.0,
    })
}

/// Solves `min qᵀz` s.t. `b − A z ∈ cones` (no quadratic term) with Clarabel at the
/// tolerances the certificate needs; a solve that stops short of them is
/// [`OptimumError::Numerical`], naming the spread of σ the bounds ask for.
fn run_clarabel(
    problem: &Problem,
    scale: &Scale,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
) -> Result<clarabel::solver::DefaultSolution<f64>, OptimumError> {
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-10,
        tol_gap_rel: 1e-10,
        tol_feas: 1e-10,
        max_iter: 200,
        ..DefaultSettings::default()
    };
    let p = CscMatrix::zeros((q.len(), q.len()));
    let mut solver = DefaultSolver::new(&p, q, a, b, cones, settings)
        .map_err(|e| OptimumError::Setup(e.to_string()))?;
    solver.solve();
    let sol = solver.solution;
    if !matches!(
        sol.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        let sigma_low = (scale.gamma.iter())
            .fold(f64::INFINITY, |m, v| m.min(*v))
            .sqrt();
        return Err(OptimumError::Numerical {
            status: format!("{:?}", sol.status),
            iterations: sol.iterations,
            sigma_alpha: problem.sigma_alpha_max,
            sigma_phi: problem.sigma_phi_max,
            sigma_low,
            sigma_upper: problem.sigma_upper,
            spread: problem.sigma_upper / sigma_low,
        });
    }
    Ok(sol)
}

/// The cone programme on the working rows when a correlation joins kinds (docs/model.md
/// §14): in scaled variables `y_k = σ_k / √γ_k`, `min Σ w_k t_k` with `t_k ≥ v_k²` and
/// `v_k y_k ≥ 1` (so `t_k ≥ 1/y_k²`; both rotated cones written as `SOC₃`), each working
/// node's `‖L_pᵀ y‖ ≤ 1` with `L_p L_pᵀ = S B_p S / b²` (an eigen factor: `B_p` may be
/// singular) a cone `SOC_{1+r}`, and `σ_k ≤ sup`. The multipliers are reported for the
/// constraints in squared form, `σᵀ B_p σ ≤ b²` and `σ_k² ≤ sup²`, as the independent
/// programme reports them, so the design gradient and the KKT check read them alike.
fn solve_subset_quad(
    problem: &Problem,
    quads: &(RowSet<N_QUAD>, RowSet<N_QUAD>),
    scale: &Scale,
    rows_a: &[usize],
    rows_p: &[usize],
) -> Result<Optimum, OptimumError> {
    let n = N_KINDS;
    let g = &scale.gamma;
    let sk: [f64; N_KINDS] = std::array::from_fn(|k| g[k].sqrt());
    // Variables z = [y (9), v (9), t (9)].
    let nvar = 3 * n;
    let mut q = vec![0.0; nvar];
    for k in 0..n {
        q[2 * n + k] = scale.weight(k, problem.cost_weights[k]);
    }
    let (mut ri, mut ci, mut vals, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut row = 0usize;
    let push = |r: usize,
                c: usize,
                v: f64,
                ri: &mut Vec<usize>,
                ci: &mut Vec<usize>,
                vals: &mut Vec<f64>| {
        if v != 0.0 {
            ri.push(r);
            ci.push(c);
            vals.push(v);
        }
    };
    // σ_k ≤ sup, i.e. y_k ≤ sup/√γ_k: across kinds a kind alone at √γ_k is not the most
    // it may take (another's error may cancel part of its own), so only sup bounds it.
    let sup = problem.sigma_upper;
    for (k, s) in sk.iter().enumerate() {
        push(row, k, 1.0, &mut ri, &mut ci, &mut vals);
        b.push(sup / s);
        row += 1;
    }
    let mut cones = vec![SupportedConeT::NonnegativeConeT(n)];
    // v_k y_k ≥ 1: (v + y, v − y, 2) ∈ SOC₃; t_k ≥ v_k²: (t + 1, t − 1, 2v) ∈ SOC₃.
    for k in 0..n {
        let (y, v, t) = (k, n + k, 2 * n + k);
        push(row, v, -1.0, &mut ri, &mut ci, &mut vals);
        push(row, y, -1.0, &mut ri, &mut ci, &mut vals);
        push(row + 1, v, -1.0, &mut ri, &mut ci, &mut vals);
        push(row + 1, y, 1.0, &mut ri, &mut ci, &mut vals);
        b.extend([0.0, 0.0, 2.0]);
        row += 3;
        cones.push(SupportedConeT::SecondOrderConeT(3));
        push(row, t, -1.0, &mut ri, &mut ci, &mut vals);
        push(row + 1, t, -1.0, &mut ri, &mut ci, &mut vals);
        push(row + 2, v, -2.0, &mut ri, &mut ci, &mut vals);
        b.extend([1.0, -1.0, 0.0]);
        row += 3;
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    // Each working node: (1, L_pᵀ y) ∈ SOC.
    let mut node_cones: Vec<(Constraint, usize, f64)> = Vec::new();
    let families = [
        (quads.0.rows(), rows_a, problem.sigma_alpha_max, true),
        (quads.1.rows(), rows_p, problem.sigma_phi_max, false),
    ];
    for (rows, idx, bound, is_alpha) in families {
        let b2 = bound * bound;
        for &i in idx {
            let m = nalgebra::SMatrix::<f64, N_KINDS, N_KINDS>::from_fn(|k, l| {
                rows[i][quad_index(k, l)] * sk[k] * sk[l] / b2
            });
            let e = m.symmetric_eigen();
            let top = e.eigenvalues.iter().fold(0.0f64, |a, v| a.max(*v));
            let start = row;
            b.push(1.0);
            row += 1;
            for (c, lam) in e.eigenvalues.iter().enumerate() {
                if *lam <= 1e-14 * top {
                    continue;
                }
                let f = lam.sqrt();
                for k in 0..n {
                    push(
                        row,
                        k,
                        -f * e.eigenvectors[(k, c)],
                        &mut ri,
                        &mut ci,
                        &mut vals,
                    );
                }
                b.push(0.0);
                row += 1;
            }
            cones.push(SupportedConeT::SecondOrderConeT(row - start));
            let label = if is_alpha {
                Constraint::Alpha(i)
            } else {
                Constraint::Phi(i)
            };
            node_cones.push((label, start, b2));
        }
    }
    let a = CscMatrix::new_from_triplets(row, nvar, ri, ci, vals);
    let sol = &run_clarabel(problem, scale, &q, &a, &b, &cones)?;
    let sigma: [f64; N_KINDS] =
        std::array::from_fn(|k| (sol.x[k] * sk[k]).clamp(f64::MIN_POSITIVE.sqrt(), sup));
    let evaluation = problem.evaluate(sigma);
    let x_sol = products(&sigma);
    let mut multipliers = Vec::new();
    for (label, start, b2) in node_cones {
        // ‖L ᵀy‖ ≤ 1 with multiplier z₀ is, in squared form (h = yᵀ B̃ y − 1 = (σᵀBσ − b²)/b²),
        // z₀ / (2‖Lᵀy‖); back in cost units and in σᵀBσ ≤ b²: × W / b².
        let value = {
            let (Constraint::Alpha(i) | Constraint::Phi(i)) = label else {
                unreachable!()
            };
            let rows: &[Quad] = if matches!(label, Constraint::Alpha(_)) {
                quads.0.rows()
            } else {
                quads.1.rows()
            };
            rows[i].iter().zip(&x_sol).map(|(a, b)| a * b).sum::<f64>()
        };
        let norm = (value / b2).max(0.0).sqrt().max(1e-300);
        let lambda = sol.z[start].max(0.0) / (2.0 * norm) * scale.w / b2;
        multipliers.push((label, lambda, (1.0 - value / b2).max(0.0)));
    }
    for k in 0..n {
        // y_k ≤ sup/√γ_k with multiplier z: in σ_k ≤ sup it is z W / √γ_k; in σ_k² ≤ sup²
        // that over 2σ_k.
        let s_k = problem.cost_weights[k];
        let to_sigma = s_k / g[k] / scale.weight(k, s_k) / sk[k];
        let lambda = sol.z[k].max(0.0) * to_sigma / (2.0 * sigma[k]);
        multipliers.push((
            Constraint::Upper(k),
            lambda,
            (1.0 - sigma[k] * sigma[k] / (sup * sup)).max(0.0),
        ));
    }
    Ok(Optimum {
        evaluation,
        multipliers,
        duality_gap: scale.w * (sol.obj_val - sol.obj_val_dual).abs(),
        iterations: sol.iterations,
        rounds: 1,
        working_rows: rows_a.len() + rows_p.len(),
        max_violation: 0.0,
    })
}

/// The name of a constraint for people: `sigma_alpha row 17`, `dld12 <= sup`.
pub fn constraint_name(c: &Constraint) -> String {
    match c {
        Constraint::Alpha(p) => format!("sigma_alpha row {p}"),
        Constraint::Phi(p) => format!("sigma_phi row {p}"),
        Constraint::Upper(k) => format!("{} <= sup", KINDS[*k]),
    }
}
