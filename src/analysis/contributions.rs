//! Contributions (docs/model.md §7): which kind eats the error budget. At a node `p` the
//! share of kind `k` in the variance of the tilt is `M^α_pk σ_k² / σ(δα)²(p)` (and likewise
//! for the spin, with `M^φ`); the shares at the worst node sum to 1, and their means over the
//! reachable nodes say which kind matters across the section. Beside the statistical
//! (RSS) figure `3σ(δα)(p)`, the worst-case arithmetic stack `Σ_s μ_α,s(p) T_s` of the
//! drawing tolerances `T = 3·Cp·σ` (every source at its limit, in the worst direction) — never
//! below the RSS since `Σ|aᵢ| ≥ √Σaᵢ²`.

use super::sensitivity::N_KINDS;
use super::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use crate::error_model::sources::{KIND_MEMBERS, N_ORIENTATION};
use rayon::prelude::*;

/// The kinds' shares for one error (tilt or spin).
#[derive(Debug, Clone, PartialEq)]
pub struct Shares {
    /// The node where σ is largest: ρ, z (mm) and σ there (µrad).
    pub worst_rho_mm: f64,
    pub worst_z_mm: f64,
    pub worst_sigma: f64,
    /// Shares of the variance at the worst node, per kind (sum 1).
    pub at_worst: [f64; N_KINDS],
    /// Means over the reachable nodes of the shares, per kind.
    pub mean: [f64; N_KINDS],
}

/// Contributions and stacks over a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Contributions {
    pub size: GridSize,
    pub alpha: Shares,
    pub phi: Shares,
    /// `max_p Σ_s μ_α,s T_s` and `max_p Σ_s |J_θ[z,s]| T_s`, µrad.
    pub worst_case_alpha: f64,
    pub worst_case_phi: f64,
    /// `max_p 3σ(δα)(p)`, `max_p 3σ(δφ)(p)`, µrad.
    pub rss3_alpha: f64,
    pub rss3_phi: f64,
    pub reachable: usize,
}

/// What one node gives.
struct Node {
    rho: f64,
    z: f64,
    /// `M^α_pk σ_k²`, `M^φ_pk σ_k²`.
    alpha: [f64; N_KINDS],
    phi: [f64; N_KINDS],
    stack_alpha: f64,
    stack_phi: f64,
}

/// The kind of each orientation source (`None` for `c1_z`, `c2_z`).
fn kind_of_source() -> [Option<usize>; N_ORIENTATION] {
    let mut out = [None; N_ORIENTATION];
    for (k, members) in KIND_MEMBERS.iter().enumerate() {
        for &m in *members {
            out[m] = Some(k);
        }
    }
    out
}

fn node(
    design: &Design,
    rho: f64,
    z: f64,
    s2: &[f64; N_KINDS],
    t: &[f64; N_KINDS],
) -> Option<Node> {
    let maps = TaskGrid::orientation_maps(design, rho, z)?;
    let kinds = kind_of_source();
    let mut n = Node {
        rho,
        z,
        alpha: [0.0; N_KINDS],
        phi: [0.0; N_KINDS],
        stack_alpha: 0.0,
        stack_phi: 0.0,
    };
    for (s, kind) in kinds.iter().enumerate() {
        let Some(k) = *kind else { continue };
        let c = maps.orientation.column(s);
        let a2 = c[0] * c[0] + c[1] * c[1];
        n.alpha[k] += a2 * s2[k];
        n.phi[k] += c[2] * c[2] * s2[k];
        n.stack_alpha += a2.sqrt() * t[k];
        n.stack_phi += c[2].abs() * t[k];
    }
    Some(n)
}

fn shares(nodes: &[Node], pick: impl Fn(&Node) -> &[f64; N_KINDS]) -> Shares {
    let total = |n: &Node| pick(n).iter().sum::<f64>();
    let worst = nodes
        .iter()
        .max_by(|a, b| total(a).total_cmp(&total(b)))
        .expect("at least one reachable node");
    let share = |n: &Node| -> [f64; N_KINDS] {
        let t = total(n);
        std::array::from_fn(|k| if t > 0.0 { pick(n)[k] / t } else { 0.0 })
    };
    let mut mean = [0.0; N_KINDS];
    for n in nodes {
        for (m, s) in mean.iter_mut().zip(share(n)) {
            *m += s;
        }
    }
    Shares {
        worst_rho_mm: worst.rho,
        worst_z_mm: worst.z,
        worst_sigma: total(worst).sqrt(),
        at_worst: share(worst),
        mean: mean.map(|m| m / nodes.len() as f64),
    }
}

impl Contributions {
    /// The contributions of kind σ (µm/µrad) with drawing tolerances `T = 3·cp·σ` over a
    /// grid; `None` when no node is reachable.
    pub fn compute(
        design: &Design,
        size: GridSize,
        sigma: &[f64; N_KINDS],
        cp: f64,
    ) -> Option<Self> {
        let grid = TaskGrid::new(design, size);
        let s2 = sigma.map(|s| s * s);
        let t = sigma.map(|s| 3.0 * cp * s);
        let nodes: Vec<Node> = (0..size.nodes())
            .into_par_iter()
            .with_min_len(64)
            .filter_map(|k| {
                let (rho, z) = grid.point(k);
                node(design, rho, z, &s2, &t)
            })
            .collect();
        if nodes.is_empty() {
            return None;
        }
        let max = |f: &dyn Fn(&Node) -> f64| nodes.iter().map(f).fold(0.0, f64::max);
        Some(Self {
            size,
            alpha: shares(&nodes, |n| &n.alpha),
            phi: shares(&nodes, |n| &n.phi),
            worst_case_alpha: max(&|n| n.stack_alpha),
            worst_case_phi: max(&|n| n.stack_phi),
            rss3_alpha: max(&|n| 3.0 * n.alpha.iter().sum::<f64>().sqrt()),
            rss3_phi: max(&|n| 3.0 * n.phi.iter().sum::<f64>().sqrt()),
            reachable: nodes.len(),
        })
    }
}

/// The position error's covariance at one configuration and its 3σ ellipsoid
/// (docs/model.md §7): `C = J_r diag(σ²) J_rᵀ` over all 48 sources — the orientation sources
/// at their kind's σ (`c1_z`, `c2_z`, of no kind, at 0), the 33 position-only sources at
/// `position_sigma` — in µm², world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionEllipsoid {
    /// `C`, µm², world frame.
    pub covariance_um2: nalgebra::Matrix3<f64>,
    /// The same in the local frame `(r̂, t̂, ẑ)`.
    pub covariance_local_um2: nalgebra::Matrix3<f64>,
    /// Semi-axes at 3σ, µm, largest first: `3√λ` of `C`'s eigenvalues.
    pub axes_um: [f64; 3],
    /// Their unit directions, world frame.
    pub directions: [nalgebra::Vector3<f64>; 3],
}

impl PositionEllipsoid {
    /// The ellipsoid of the maps at a configuration for kind σ and the position-only σ.
    pub fn of(
        maps: &crate::error_model::ErrorMaps,
        frame: &crate::kinematics::LocalFrame,
        sigma: &[f64; N_KINDS],
        position_sigma: f64,
    ) -> Self {
        use crate::error_model::sources::{N_POSITION, N_SOURCES};
        let kinds = kind_of_source();
        let var: [f64; N_SOURCES] = std::array::from_fn(|s| {
            if s < N_POSITION {
                position_sigma * position_sigma
            } else {
                kinds[s - N_POSITION].map_or(0.0, |k| sigma[k] * sigma[k])
            }
        });
        let j = &maps.position;
        let mut local = nalgebra::Matrix3::zeros();
        for (s, v) in var.iter().enumerate() {
            let c = j.column(s);
            local += c * c.transpose() * *v;
        }
        let r = nalgebra::Matrix3::from_columns(&[
            frame.to_world(&nalgebra::Vector3::x()),
            frame.to_world(&nalgebra::Vector3::y()),
            frame.to_world(&nalgebra::Vector3::z()),
        ]);
        let world = r * local * r.transpose();
        // Symmetric to the last bit before the eigen-solve.
        let world = 0.5 * (world + world.transpose());
        let eig = nalgebra::SymmetricEigen::new(world);
        let mut order = [0usize, 1, 2];
        order.sort_by(|a, b| eig.eigenvalues[*b].total_cmp(&eig.eigenvalues[*a]));
        Self {
            covariance_um2: world,
            covariance_local_um2: local,
            axes_um: order.map(|i| 3.0 * eig.eigenvalues[i].max(0.0).sqrt()),
            directions: order.map(|i| eig.eigenvectors.column(i).into_owned()),
        }
    }
}
