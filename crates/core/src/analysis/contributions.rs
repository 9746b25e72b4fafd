//! Contributions (docs/model.md §7): which kind eats the error budget. At a node `p` the
//! share of kind `k` in the variance of the tilt is `M^α_pk σ_k² / σ(δα)²(p)` (and likewise
//! for the spin, with `M^φ`); the shares at the worst node sum to 1, and their means over the
//! reachable nodes say which kind matters across the section. Beside the statistical
//! (RSS) figure `3σ(δα)(p)`, the worst-case arithmetic stack `Σ_s μ_α,s(p) T_s` of the
//! drawing tolerances `T = 3·Cp·σ` (every source at its limit, in the worst direction) — never
//! below the RSS since `Σ|aᵢ| ≥ √Σaᵢ²`.

use super::correlation::{Correlation, Quad, quad_times};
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

/// What one node gives for kind σ: `M^α_pk σ_k²`, `M^φ_pk σ_k²` and the two stacks.
struct Node {
    rho: f64,
    z: f64,
    alpha: [f64; N_KINDS],
    phi: [f64; N_KINDS],
    stack_alpha: f64,
    stack_phi: f64,
}

/// The kind of each orientation source (`None` for `c1_z`, `c2_z`).
pub(crate) fn kind_of_source() -> [Option<usize>; N_ORIENTATION] {
    let mut out = [None; N_ORIENTATION];
    for (k, members) in KIND_MEMBERS.iter().enumerate() {
        for &m in *members {
            out[m] = Some(k);
        }
    }
    out
}

/// One node's per-kind sums, independent of σ: `M^α_pk = Σ_{s∈k} (J_r,s² + J_t,s²)`,
/// `M^φ_pk = Σ_{s∈k} J_z,s²` and the stacks' coefficients `L^α_pk = Σ_{s∈k} μ_α,s`,
/// `L^φ_pk = Σ_{s∈k} |J_z,s|`.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeSums {
    pub rho: f64,
    pub z: f64,
    pub m_alpha: [f64; N_KINDS],
    pub m_phi: [f64; N_KINDS],
    pub l_alpha: [f64; N_KINDS],
    pub l_phi: [f64; N_KINDS],
    /// Under a correlation (docs/model.md §14): the kind matrices `B^α_p`, `B^φ_p`, whose
    /// Euler shares `σ_k (B σ)_k` replace `M_pk σ_k²`. Boxed: 720 bytes a node only where
    /// there is a correlation (a grid of independent sources holds 8).
    pub quads: Option<Box<(Quad, Quad)>>,
}

impl NodeSums {
    /// The sums at one `(ρ, z)`; `None` where unreachable or singular.
    pub fn at(design: &Design, rho: f64, z: f64) -> Option<Self> {
        Self::at_with(design, rho, z, &Correlation::default())
    }

    /// [`NodeSums::at`] under a correlation of the orientation sources.
    pub fn at_with(design: &Design, rho: f64, z: f64, correlation: &Correlation) -> Option<Self> {
        let maps = TaskGrid::orientation_maps(design, rho, z)?;
        let mut n = Self {
            rho,
            z,
            m_alpha: [0.0; N_KINDS],
            m_phi: [0.0; N_KINDS],
            l_alpha: [0.0; N_KINDS],
            l_phi: [0.0; N_KINDS],
            quads: (!correlation.is_independent()).then(|| {
                let q = correlation.kind_quads(&maps);
                Box::new((q.alpha, q.phi))
            }),
        };
        for (s, kind) in kind_of_source().iter().enumerate() {
            let Some(k) = *kind else { continue };
            let c = maps.orientation.column(s);
            let a2 = c[0] * c[0] + c[1] * c[1];
            n.m_alpha[k] += a2;
            n.m_phi[k] += c[2] * c[2];
            n.l_alpha[k] += a2.sqrt();
            n.l_phi[k] += c[2].abs();
        }
        Some(n)
    }

    fn node(&self, sigma: &[f64; N_KINDS], s2: &[f64; N_KINDS], t: &[f64; N_KINDS]) -> Node {
        let dot =
            |a: &[f64; N_KINDS], b: &[f64; N_KINDS]| a.iter().zip(b).map(|(x, y)| x * y).sum();
        let (alpha, phi) = match self.quads.as_deref() {
            Some((qa, qp)) => {
                let euler = |q: &Quad| -> [f64; N_KINDS] {
                    let b = quad_times(q, sigma);
                    std::array::from_fn(|k| sigma[k] * b[k])
                };
                (euler(qa), euler(qp))
            }
            None => (
                std::array::from_fn(|k| self.m_alpha[k] * s2[k]),
                std::array::from_fn(|k| self.m_phi[k] * s2[k]),
            ),
        };
        Node {
            rho: self.rho,
            z: self.z,
            alpha,
            phi,
            stack_alpha: dot(&self.l_alpha, t),
            stack_phi: dot(&self.l_phi, t),
        }
    }
}

/// The per-kind sums at every reachable node of a grid, computed once per design, so the
/// contributions for any σ are a few multiply-adds per node (live with the sliders).
#[derive(Debug, Clone, PartialEq)]
pub struct ContributionGrid {
    pub size: GridSize,
    pub nodes: Vec<NodeSums>,
}

impl ContributionGrid {
    /// The sums over `design`'s task section on a grid of `size`, in parallel.
    pub fn compute(design: &Design, size: GridSize) -> Self {
        Self::compute_with(design, size, &Correlation::default())
    }

    /// [`ContributionGrid::compute`] under a correlation: the shares are then Euler shares
    /// `σ_k (B σ)_k / σᵀ B σ`, which still sum to 1.
    pub fn compute_with(design: &Design, size: GridSize, correlation: &Correlation) -> Self {
        let grid = TaskGrid::new(design, size);
        // Memory once: the nodes go into one allocation of the grid's size, computed in
        // parallel a chunk at a time (a parallel collect of the whole grid holds it twice).
        const CHUNK: usize = 1 << 16;
        let mut nodes = Vec::with_capacity(size.nodes());
        for start in (0..size.nodes()).step_by(CHUNK) {
            let end = (start + CHUNK).min(size.nodes());
            let part: Vec<Option<NodeSums>> = (start..end)
                .into_par_iter()
                .with_min_len(64)
                .map(|k| {
                    let (rho, z) = grid.point(k);
                    NodeSums::at_with(design, rho, z, correlation)
                })
                .collect();
            nodes.extend(part.into_iter().flatten());
        }
        Self { size, nodes }
    }

    /// The contributions for kind σ (µm/µrad) with drawing tolerances `T = 3·cp·σ`; `None`
    /// when no node is reachable.
    pub fn evaluate(&self, sigma: &[f64; N_KINDS], cp: f64) -> Option<Contributions> {
        if self.nodes.is_empty() {
            return None;
        }
        let s2 = sigma.map(|s| s * s);
        let t = sigma.map(|s| 3.0 * cp * s);
        let nodes: Vec<Node> = self.nodes.iter().map(|n| n.node(sigma, &s2, &t)).collect();
        let max = |f: &dyn Fn(&Node) -> f64| nodes.iter().map(f).fold(0.0, f64::max);
        Some(Contributions {
            size: self.size,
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
    /// grid; `None` when no node is reachable. ([`ContributionGrid`] keeps the per-design
    /// part for repeated σ.)
    pub fn compute(
        design: &Design,
        size: GridSize,
        sigma: &[f64; N_KINDS],
        cp: f64,
    ) -> Option<Self> {
        ContributionGrid::compute(design, size).evaluate(sigma, cp)
    }

    /// [`Contributions::compute`] under a correlation of the orientation sources.
    pub fn compute_with(
        design: &Design,
        size: GridSize,
        sigma: &[f64; N_KINDS],
        cp: f64,
        correlation: &Correlation,
    ) -> Option<Self> {
        ContributionGrid::compute_with(design, size, correlation).evaluate(sigma, cp)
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
        Self::of_local(local, frame)
    }

    /// [`PositionEllipsoid::of`] under a correlation of the orientation sources: their block
    /// of `C` is `Σ_ij R_ij σ_k(i) σ_k(j) J_i J_jᵀ`.
    pub fn of_correlated(
        maps: &crate::error_model::ErrorMaps,
        frame: &crate::kinematics::LocalFrame,
        sigma: &[f64; N_KINDS],
        position_sigma: f64,
        correlation: &Correlation,
    ) -> Self {
        use crate::error_model::sources::N_POSITION;
        if correlation.is_independent() {
            return Self::of(maps, frame, sigma, position_sigma);
        }
        let kinds = kind_of_source();
        let r = correlation.matrix();
        let j = &maps.position;
        let mut local = nalgebra::Matrix3::zeros();
        for s in 0..N_POSITION {
            let c = j.column(s);
            local += c * c.transpose() * (position_sigma * position_sigma);
        }
        for (a, ka) in kinds.iter().enumerate() {
            let Some(ka) = *ka else { continue };
            for (b, kb) in kinds.iter().enumerate() {
                let Some(kb) = *kb else { continue };
                if r[a][b] == 0.0 {
                    continue;
                }
                let (ca, cb) = (j.column(N_POSITION + a), j.column(N_POSITION + b));
                local += ca * cb.transpose() * (r[a][b] * sigma[ka] * sigma[kb]);
            }
        }
        Self::of_local(0.5 * (local + local.transpose()), frame)
    }

    fn of_local(local: nalgebra::Matrix3<f64>, frame: &crate::kinematics::LocalFrame) -> Self {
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

/// The pose error at one configuration for a tolerance set (docs/model.md §7): the 3σ
/// position ellipsoid and the first-order σ of the tilt and the spin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorAt {
    pub ellipsoid: PositionEllipsoid,
    /// `σ(δα) = √Σ_s (J_r,s² + J_t,s²) σ_k(s)²`, µrad (orientation sources of a kind).
    pub tilt_sigma_urad: f64,
    /// `σ(δφ) = √Σ_s J_z,s² σ_k(s)²`, µrad.
    pub spin_sigma_urad: f64,
}

impl ErrorAt {
    /// At `config` for kind σ and the position-only σ (µm or µrad).
    pub fn of(
        design: &Design,
        config: &crate::kinematics::Configuration,
        sigma: &[f64; N_KINDS],
        position_sigma: f64,
    ) -> Result<Self, crate::error_model::FirstOrderError> {
        let maps = crate::error_model::ErrorMaps::new(design, config)?;
        Ok(Self::of_maps(&maps, &config.frame, sigma, position_sigma))
    }

    /// [`ErrorAt::of`] under a correlation of the orientation sources (docs/model.md §14).
    pub fn of_correlated(
        design: &Design,
        config: &crate::kinematics::Configuration,
        sigma: &[f64; N_KINDS],
        position_sigma: f64,
        correlation: &Correlation,
    ) -> Result<Self, crate::error_model::FirstOrderError> {
        let maps = crate::error_model::ErrorMaps::new(design, config)?;
        if correlation.is_independent() {
            return Ok(Self::of_maps(&maps, &config.frame, sigma, position_sigma));
        }
        let om = crate::error_model::first_order::OrientationMaps::new(design, config)?;
        let q = correlation.kind_quads(&om);
        Ok(Self {
            ellipsoid: PositionEllipsoid::of_correlated(
                &maps,
                &config.frame,
                sigma,
                position_sigma,
                correlation,
            ),
            tilt_sigma_urad: super::correlation::quad_value(&q.alpha, sigma)
                .max(0.0)
                .sqrt(),
            spin_sigma_urad: super::correlation::quad_value(&q.phi, sigma)
                .max(0.0)
                .sqrt(),
        })
    }

    /// The same from maps already computed at a configuration with local frame `frame`.
    pub fn of_maps(
        maps: &crate::error_model::ErrorMaps,
        frame: &crate::kinematics::LocalFrame,
        sigma: &[f64; N_KINDS],
        position_sigma: f64,
    ) -> Self {
        let (mut a2, mut p2) = (0.0, 0.0);
        for (s, kind) in kind_of_source().iter().enumerate() {
            let Some(k) = *kind else { continue };
            let c = maps.orientation.column(s);
            let s2 = sigma[k] * sigma[k];
            a2 += (c[0] * c[0] + c[1] * c[1]) * s2;
            p2 += c[2] * c[2] * s2;
        }
        Self {
            ellipsoid: PositionEllipsoid::of(maps, frame, sigma, position_sigma),
            tilt_sigma_urad: a2.sqrt(),
            spin_sigma_urad: p2.sqrt(),
        }
    }
}
