//! Sensitivity (docs/model.md §6): per-node coefficients `μ_α, μ_φ, μ_r` of every source,
//! their global indices (means over the reachable grid nodes), and per-node maps of
//! `σ(δα)`, `σ(δφ)`, `σ(Δr)` for a set of nine kind tolerances.
//!
//! The maps are evaluated from precomputed squared sensitivities per allocation kind
//! (`M_pk = Σ_{s∈k} μ_s(p)²`), so a tolerance change costs 27 multiply-adds per node.

use super::correlation::{Correlation, KindQuads, quad_value};
use super::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use crate::error_model::ErrorMaps;
use crate::error_model::first_order::OrientationMaps;
use crate::error_model::sources::{KIND_MEMBERS, N_ORIENTATION, N_POSITION, N_SOURCES};
use rayon::prelude::*;

/// Number of allocation kinds (spelled once, with the kinds' names).
pub use crate::error_model::sources::N_KINDS;

/// `μ_α, μ_φ, μ_r` of all 48 sources at one node (position map order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeSensitivity {
    pub mu_alpha: [f64; N_SOURCES],
    pub mu_phi: [f64; N_SOURCES],
    pub mu_r: [f64; N_SOURCES],
}

impl NodeSensitivity {
    /// `μ_α,k = √(J_θ[r,k]² + J_θ[t,k]²)`, `μ_φ,k = |J_θ[z,k]|`, `μ_r,k = ‖J_r[:,k]‖`
    /// (docs/model.md §6); `μ_α = μ_φ = 0` for the position-only sources.
    pub fn of(maps: &ErrorMaps) -> Self {
        let mut out = Self {
            mu_alpha: [0.0; N_SOURCES],
            mu_phi: [0.0; N_SOURCES],
            mu_r: [0.0; N_SOURCES],
        };
        for k in 0..N_SOURCES {
            out.mu_r[k] = maps.position.column(k).norm();
        }
        for k in 0..N_ORIENTATION {
            let c = maps.orientation.column(k);
            out.mu_alpha[N_POSITION + k] = (c[0] * c[0] + c[1] * c[1]).sqrt();
            out.mu_phi[N_POSITION + k] = c[2].abs();
        }
        out
    }
}

/// Squared sensitivities per kind at one node: `M^α_k, M^φ_k, M^r_k`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KindRows {
    pub alpha: [f64; N_KINDS],
    pub phi: [f64; N_KINDS],
    pub r: [f64; N_KINDS],
}

impl KindRows {
    /// The rows under a correlation (docs/model.md §14): independent, the rows of
    /// [`KindRows::of`]; else the diagonals of the kind matrices, with the matrices
    /// themselves where a ρ joins two kinds (the diagonals do not tell σᵀBσ then).
    pub fn of_correlated(
        maps: &OrientationMaps,
        correlation: &Correlation,
    ) -> (Self, Option<KindQuads>) {
        if correlation.is_independent() {
            return (Self::of(maps), None);
        }
        let q = correlation.kind_quads(maps);
        (q.diagonal(), correlation.across_kinds().then_some(q))
    }

    /// `M_pk = Σ_{s ∈ k} μ_s(p)²` (docs/model.md §7) from the node's orientation maps.
    pub fn of(maps: &OrientationMaps) -> Self {
        let mut out = Self::default();
        for (k, members) in KIND_MEMBERS.iter().enumerate() {
            for &m in *members {
                let c = maps.orientation.column(m);
                out.alpha[k] += c[0] * c[0] + c[1] * c[1];
                out.phi[k] += c[2] * c[2];
                out.r[k] += maps.position.column(m).norm_squared();
            }
        }
        out
    }
}

/// The global sensitivity indices over a grid (docs/model.md §6).
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalIndices {
    pub size: GridSize,
    /// Nodes where the configuration does not exist or is singular (left out of the means).
    pub unreachable: usize,
    pub mu_alpha: [f64; N_SOURCES],
    pub mu_phi: [f64; N_SOURCES],
    pub mu_r: [f64; N_SOURCES],
    /// Sources whose columns are zero at every reachable node (docs/model.md §5).
    pub inert: [bool; N_SOURCES],
}

/// Partial sums over a set of nodes.
#[derive(Clone)]
struct Partial {
    count: usize,
    alpha: [f64; N_SOURCES],
    phi: [f64; N_SOURCES],
    r: [f64; N_SOURCES],
    zero: [bool; N_SOURCES],
}

impl Partial {
    fn empty() -> Self {
        Self {
            count: 0,
            alpha: [0.0; N_SOURCES],
            phi: [0.0; N_SOURCES],
            r: [0.0; N_SOURCES],
            zero: [true; N_SOURCES],
        }
    }
    /// Adds one node's `μ_α, μ_φ, μ_r` (the same as [`NodeSensitivity::of`]) and its zero
    /// columns (the same as [`ErrorMaps::zero_columns`]), straight from the maps' storage
    /// (column-major, three rows).
    fn add_node(&mut self, maps: &ErrorMaps) {
        let pos = maps.position.as_slice();
        let ori = maps.orientation.as_slice();
        let amax = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        self.count += 1;
        for k in 0..N_SOURCES {
            let c = &pos[3 * k..3 * k + 3];
            self.r[k] += (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        }
        for k in 0..N_ORIENTATION {
            let o = &ori[3 * k..3 * k + 3];
            self.alpha[N_POSITION + k] += (o[0] * o[0] + o[1] * o[1]).sqrt();
            self.phi[N_POSITION + k] += o[2].abs();
        }
        // A column already seen non-zero at some node is not inert: test only the others.
        if self.zero.contains(&true) {
            let tol_r = 1e-12 * amax(pos);
            let tol_t = 1e-12 * amax(ori);
            for k in 0..N_SOURCES {
                if self.zero[k] {
                    let mut zero = amax(&pos[3 * k..3 * k + 3]) <= tol_r;
                    if k >= N_POSITION {
                        let o = 3 * (k - N_POSITION);
                        zero &= amax(&ori[o..o + 3]) <= tol_t;
                    }
                    self.zero[k] = zero;
                }
            }
        }
    }

    fn add(&mut self, other: &Partial) {
        self.count += other.count;
        for k in 0..N_SOURCES {
            self.alpha[k] += other.alpha[k];
            self.phi[k] += other.phi[k];
            self.r[k] += other.r[k];
            self.zero[k] &= other.zero[k];
        }
    }
}

impl GlobalIndices {
    /// Means of `μ` over the reachable nodes of the grid, computed in parallel over ρ
    /// columns and summed in a fixed order (the result does not depend on the thread count).
    pub fn compute(design: &Design, size: GridSize) -> Self {
        let grid = TaskGrid::new(design, size);
        let columns: Vec<Partial> = (0..size.nr)
            .into_par_iter()
            .map(|i| {
                let mut p = Partial::empty();
                let rho = grid.rho(i);
                for j in 0..size.nz {
                    let Ok(config) = TaskGrid::configuration(design, rho, grid.z(j)) else {
                        continue;
                    };
                    let Ok(maps) = ErrorMaps::new(design, &config) else {
                        continue;
                    };
                    p.add_node(&maps);
                }
                p
            })
            .collect();
        let mut total = Partial::empty();
        for c in &columns {
            total.add(c);
        }
        let n = total.count.max(1) as f64;
        Self {
            size,
            unreachable: size.nodes() - total.count,
            mu_alpha: total.alpha.map(|v| v / n),
            mu_phi: total.phi.map(|v| v / n),
            mu_r: total.r.map(|v| v / n),
            inert: if total.count == 0 {
                [false; N_SOURCES]
            } else {
                total.zero
            },
        }
    }

    /// Number of reachable nodes the means are over.
    pub fn reachable(&self) -> usize {
        self.size.nodes() - self.unreachable
    }

    /// The indices as CSV, one row per source in the position map's order:
    /// `name,unit,mu_alpha,mu_phi,mu_r,inert` (what `sensitivity --csv` prints and the app
    /// exports).
    pub fn to_csv(&self) -> String {
        let mut s = String::from("name,unit,mu_alpha,mu_phi,mu_r,inert\n");
        for k in 0..N_SOURCES {
            s.push_str(&format!(
                "{},{},{},{},{},{}\n",
                crate::error_model::sources::source_name(k),
                crate::error_model::sources::source_unit(k),
                self.mu_alpha[k],
                self.mu_phi[k],
                self.mu_r[k],
                self.inert[k]
            ));
        }
        s
    }
}

/// Which pose error a map shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PoseField {
    /// `σ(δα)`, tilt, µrad.
    Alpha,
    /// `σ(δφ)`, spin, µrad.
    Phi,
    /// `σ(Δr)`, position, µm.
    Position,
}

impl PoseField {
    /// The name shown to users.
    pub fn label(&self) -> &'static str {
        match self {
            PoseField::Alpha => "σ(δα) tilt",
            PoseField::Phi => "σ(δφ) spin",
            PoseField::Position => "σ(Δr) position",
        }
    }
    /// Unit of the field.
    pub fn unit(&self) -> &'static str {
        match self {
            PoseField::Position => "µm",
            _ => "µrad",
        }
    }
}

/// The squared sensitivities per kind at every node of a grid: what live tolerance maps
/// and the allocation are computed from.
#[derive(Debug, Clone)]
pub struct KindGrid {
    pub grid: TaskGrid,
    /// `None` at unreachable or singular nodes (ρ-major order). Under a correlation the
    /// diagonals of the kind matrices.
    pub rows: Vec<Option<KindRows>>,
    /// The kind matrices of every node where a correlation joins two kinds (docs/model.md
    /// §14); `None` otherwise (the rows tell every σ).
    pub quads: Option<Vec<Option<KindQuads>>>,
}

impl KindGrid {
    /// Evaluates the maps at every node, in parallel.
    pub fn compute(design: &Design, size: GridSize) -> Self {
        Self::compute_on(design, TaskGrid::new(design, size))
    }

    /// Evaluates `design`'s maps at the nodes of `grid`, which may be another design's
    /// task section (a comparison evaluates design B on design A's nodes).
    pub fn compute_on(design: &Design, grid: TaskGrid) -> Self {
        Self::compute_on_with(design, grid, &Correlation::default())
    }

    /// [`KindGrid::compute`] under a correlation of the orientation sources.
    pub fn compute_with(design: &Design, size: GridSize, correlation: &Correlation) -> Self {
        Self::compute_on_with(design, TaskGrid::new(design, size), correlation)
    }

    /// [`KindGrid::compute_on`] under a correlation of the orientation sources.
    pub fn compute_on_with(design: &Design, grid: TaskGrid, correlation: &Correlation) -> Self {
        let size = grid.size;
        let both: Vec<Option<(KindRows, Option<KindQuads>)>> = (0..size.nodes())
            .into_par_iter()
            .map(|k| {
                let (rho, z) = grid.point(k);
                TaskGrid::orientation_maps(design, rho, z)
                    .map(|maps| KindRows::of_correlated(&maps, correlation))
            })
            .collect();
        let quads = correlation
            .across_kinds()
            .then(|| both.iter().map(|n| n.as_ref().and_then(|n| n.1)).collect());
        let rows = both.into_iter().map(|n| n.map(|n| n.0)).collect();
        Self { grid, rows, quads }
    }

    /// Unreachable node count.
    pub fn unreachable(&self) -> usize {
        self.rows.iter().filter(|r| r.is_none()).count()
    }

    /// Fills `out` (one value per node, NaN-free: unreachable nodes get `None`) with the
    /// field `σ = √(Σ_k M_pk σ_k²)` for kind standard deviations `sigma` (µm / µrad), or
    /// `√(σᵀ B_p σ)` under a correlation that joins kinds.
    pub fn field_into(&self, field: PoseField, sigma: &[f64; N_KINDS], out: &mut Vec<Option<f64>>) {
        let s2 = sigma.map(|s| s * s);
        out.clear();
        if let Some(quads) = &self.quads {
            out.par_extend(quads.par_iter().with_min_len(4096).map(|q| {
                q.as_ref().map(|q| {
                    let m = match field {
                        PoseField::Alpha => &q.alpha,
                        PoseField::Phi => &q.phi,
                        PoseField::Position => &q.r,
                    };
                    quad_value(m, sigma).max(0.0).sqrt()
                })
            }));
            return;
        }
        out.par_extend(self.rows.par_iter().with_min_len(4096).map(|r| {
            r.as_ref().map(|r| {
                let m = match field {
                    PoseField::Alpha => &r.alpha,
                    PoseField::Phi => &r.phi,
                    PoseField::Position => &r.r,
                };
                m.iter().zip(&s2).map(|(a, b)| a * b).sum::<f64>().sqrt()
            })
        }));
    }

    /// The field at every node, as a new vector.
    pub fn field(&self, field: PoseField, sigma: &[f64; N_KINDS]) -> Vec<Option<f64>> {
        let mut out = Vec::with_capacity(self.rows.len());
        self.field_into(field, sigma, &mut out);
        out
    }

    /// Maximum of the field over reachable nodes (0 when none is reachable).
    pub fn max(&self, field: PoseField, sigma: &[f64; N_KINDS]) -> f64 {
        self.field(field, sigma)
            .into_iter()
            .flatten()
            .fold(0.0, f64::max)
    }
}

/// `(μ_α, μ_φ, μ_r)` of one source (48-column index) at every node (for a `source:NAME`
/// map), `None` at unreachable nodes.
pub fn source_field(design: &Design, size: GridSize, source: usize) -> Vec<Option<[f64; 3]>> {
    let grid = TaskGrid::new(design, size);
    (0..size.nodes())
        .into_par_iter()
        .map(|k| {
            let (rho, z) = grid.point(k);
            TaskGrid::evaluate(design, rho, z).ok().map(|(_, maps)| {
                let s = NodeSensitivity::of(&maps);
                [s.mu_alpha[source], s.mu_phi[source], s.mu_r[source]]
            })
        })
        .collect()
}
