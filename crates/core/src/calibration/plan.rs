//! Pose planning (docs/model.md §12): `N` configurations of the task grid × θ0 that
//! maximise the observability index o1, by a greedy D-optimal choice (each step adds the
//! candidate that most increases the determinant of the information matrix of the base
//! parameters), compared with `N` random candidates.

use super::identify::identifiability;
use super::{N_PARAMS, regressor, regressor_turned};
use crate::analysis::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use crate::kinematics::{self, Configuration, Pose};
use nalgebra::{DMatrix, Matrix3};
use rayon::prelude::*;

/// Azimuths of the candidate set: θ0 = k·360°/AZIMUTHS.
pub const AZIMUTHS: usize = 12;
/// The default grid of the candidates (`calibrate --plan`), and of simulated held-out poses.
pub const CANDIDATE_GRID: GridSize = GridSize { nr: 36, nz: 21 };
/// The most poses a plan may have (each greedy step scans every candidate).
pub const MAX_POSES: usize = 2_000;
/// The most candidates (grid nodes × azimuths): each keeps its 3 × L block (under 1 KiB).
pub const MAX_CANDIDATES: usize = 120_000;

/// Why no plan was made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("{0} poses: between 2 and {MAX_POSES} poses")]
    Poses(usize),
    #[error(
        "{nr}x{nz}: {candidates} candidates (nodes × {AZIMUTHS} azimuths) is more than the {MAX_CANDIDATES} a plan accepts"
    )]
    Candidates {
        nr: usize,
        nz: usize,
        candidates: usize,
    },
    #[error("no node of the task grid is reachable")]
    NoReachableNode,
    #[error("the information matrix lost definiteness")]
    Indefinite,
    #[error("a chosen pose: {0}")]
    Kinematics(kinematics::KinematicsError),
    #[error("the plan was cancelled")]
    Cancelled,
}

/// A pose plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The chosen configurations, in the order chosen.
    pub poses: Vec<Configuration>,
    /// o1 of the chosen set and of `poses.len()` random candidates.
    pub o1: f64,
    pub o1_random: f64,
    /// Candidates considered (reachable nodes × azimuths).
    pub candidates: usize,
}

/// One candidate: a node's regressor at θ0 = 0 and the azimuth index.
struct Candidate {
    node: usize,
    azimuth: usize,
}

/// Plans `n` poses over `grid` × [`AZIMUTHS`] azimuths; `seed` draws the random set.
pub fn plan(design: &Design, grid: GridSize, n: usize, seed: u64) -> Result<Plan, PlanError> {
    plan_observed(design, grid, n, seed, &|| true)
}

/// [`plan`], asking `go_on` before each greedy step (false: stop, [`PlanError::Cancelled`]).
pub fn plan_observed(
    design: &Design,
    grid: GridSize,
    n: usize,
    seed: u64,
    go_on: &(dyn Fn() -> bool + Sync),
) -> Result<Plan, PlanError> {
    if !(2..=MAX_POSES).contains(&n) {
        return Err(PlanError::Poses(n));
    }
    if grid.nodes().saturating_mul(AZIMUTHS) > MAX_CANDIDATES {
        return Err(PlanError::Candidates {
            nr: grid.nr,
            nz: grid.nz,
            candidates: grid.nodes().saturating_mul(AZIMUTHS),
        });
    }
    let task = TaskGrid::new(design, grid);
    // Each reachable node's regressor at θ0 = 0; the azimuths turn it.
    let nodes: Vec<(usize, DMatrix<f64>)> = (0..grid.nodes())
        .into_par_iter()
        .filter_map(|k| {
            let (rho, z) = task.point(k);
            let c = TaskGrid::configuration(design, rho, z).ok()?;
            regressor(design, &c).map(|a| (k, a))
        })
        .collect();
    if nodes.is_empty() {
        return Err(PlanError::NoReachableNode);
    }
    let angle = |a: usize| std::f64::consts::TAU * a as f64 / AZIMUTHS as f64;
    let candidates: Vec<Candidate> = (0..nodes.len())
        .flat_map(|node| (0..AZIMUTHS).map(move |azimuth| Candidate { node, azimuth }))
        .collect();
    let turned = |c: &Candidate| regressor_turned(&nodes[c.node].1, angle(c.azimuth));
    // The base parameters of the whole candidate set and its column scale (rms over poses).
    // The stacked regressor is not kept: its information matrix AᵀA = V Λ Vᵀ gives a 60 × 60
    // square root Λ^½ Vᵀ with the same column norms, rank and singular values.
    let mut info = DMatrix::<f64>::zeros(N_PARAMS, N_PARAMS);
    for c in &candidates {
        let a = turned(c);
        info += a.transpose() * &a;
    }
    let eig = info.clone().symmetric_eigen();
    let root = DMatrix::from_fn(N_PARAMS, N_PARAMS, |r, c| {
        eig.eigenvalues[r].max(0.0).sqrt() * eig.eigenvectors[(c, r)]
    });
    let id = identifiability(&root, candidates.len());
    let base = id.base;
    let l = base.len();
    let scale: Vec<f64> = base
        .iter()
        .map(|k| {
            (info[(*k, *k)] / candidates.len() as f64)
                .sqrt()
                .max(1e-300)
        })
        .collect();
    let blocks: Vec<DMatrix<f64>> = candidates
        .par_iter()
        .map(|c| {
            let a = turned(c);
            DMatrix::from_fn(3, l, |r, j| a[(r, base[j])] / scale[j])
        })
        .collect();
    // Greedy D-optimal: det(M + BᵀB) = det(M) det(I + B M⁻¹ Bᵀ); M starts as a small ridge.
    let mut m = DMatrix::<f64>::identity(l, l) * 1e-6;
    let mut taken = vec![false; candidates.len()];
    let mut chosen = Vec::with_capacity(n.min(candidates.len()));
    for _ in 0..n.min(candidates.len()) {
        if !go_on() {
            return Err(PlanError::Cancelled);
        }
        let chol = m.clone().cholesky().ok_or(PlanError::Indefinite)?;
        let best = blocks
            .par_iter()
            .enumerate()
            .filter(|(i, _)| !taken[*i])
            .map(|(i, b)| {
                let g = chol.l().solve_lower_triangular(&b.transpose());
                let g = g.unwrap_or_else(|| DMatrix::zeros(l, 3));
                let s = Matrix3::identity()
                    + Matrix3::from_iterator((g.transpose() * &g).iter().copied());
                (i, s.determinant())
            })
            .reduce(
                || (usize::MAX, f64::NEG_INFINITY),
                |a, b| {
                    if b.1 > a.1 || (b.1 == a.1 && b.0 < a.0) {
                        b
                    } else {
                        a
                    }
                },
            );
        if best.0 == usize::MAX {
            break;
        }
        taken[best.0] = true;
        m += blocks[best.0].transpose() * &blocks[best.0];
        chosen.push(best.0);
    }
    let configuration = |c: &Candidate| {
        let (rho, z) = task.point(nodes[c.node].0);
        kinematics::inverse(
            design,
            Pose {
                theta0: angle(c.azimuth),
                rho,
                z,
            },
        )
        .map_err(PlanError::Kinematics)
    };
    let o1_of = |set: &[usize]| {
        let mut a = DMatrix::zeros(3 * set.len(), N_PARAMS);
        for (i, c) in set.iter().enumerate() {
            a.view_mut((3 * i, 0), (3, N_PARAMS))
                .copy_from(&turned(&candidates[*c]));
        }
        identifiability(&a, set.len()).o[0]
    };
    let random = random_subset(candidates.len(), chosen.len(), seed);
    Ok(Plan {
        o1: o1_of(&chosen),
        o1_random: o1_of(&random),
        poses: chosen
            .iter()
            .map(|c| configuration(&candidates[*c]))
            .collect::<Result<_, _>>()?,
        candidates: candidates.len(),
    })
}

/// `k` distinct indices below `n`, seeded (a partial Fisher–Yates shuffle).
pub fn random_subset(n: usize, k: usize, seed: u64) -> Vec<usize> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_91a2);
    let mut idx: Vec<usize> = (0..n).collect();
    for i in 0..k.min(n) {
        let j = rng.random_range(i..n);
        idx.swap(i, j);
    }
    idx.truncate(k.min(n));
    idx
}

/// The configurations of `k` random candidates of the same set (for comparisons).
pub fn random_poses(design: &Design, grid: GridSize, k: usize, seed: u64) -> Vec<Configuration> {
    let task = TaskGrid::new(design, grid);
    let n = grid.nodes() * AZIMUTHS;
    random_subset(n, n, seed)
        .into_iter()
        .filter_map(|i| {
            let (rho, z) = task.point(i / AZIMUTHS);
            let theta0 = std::f64::consts::TAU * (i % AZIMUTHS) as f64 / AZIMUTHS as f64;
            kinematics::inverse(design, Pose { theta0, rho, z }).ok()
        })
        .take(k)
        .collect()
}
