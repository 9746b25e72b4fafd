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
use crate::error_model::first_order::{MapFactors, OrientationFactors, OrientationMaps};
use crate::error_model::sources::{KIND_MEMBERS, N_ORIENTATION, N_POSITION, N_SOURCES};
use crate::kinematics;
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

    /// The tilt and spin rows `M^α_k`, `M^φ_k` of a node from the factors of its orientation
    /// map: each member source's column `A_θ⁻¹[:, i] b` formed as the map forms it, so the
    /// rows are [`KindRows::of`]'s bit for bit, without the position map `J_rθ J_θ` (the
    /// allocation's per-node path).
    #[inline]
    pub fn tilt_spin(f: &OrientationFactors) -> ([f64; N_KINDS], [f64; N_KINDS]) {
        let (mut alpha, mut phi) = ([0.0; N_KINDS], [0.0; N_KINDS]);
        for (k, members) in KIND_MEMBERS.iter().enumerate() {
            for &m in *members {
                let c = f.a_inv.column(m / 5) * f.b[m / 5][m % 5];
                alpha[k] += c[0] * c[0] + c[1] * c[1];
                phi[k] += c[2] * c[2];
            }
        }
        (alpha, phi)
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
    /// How many of `zero` are still true, and which (the first `zeros` entries).
    zeros: usize,
    zero_list: [u8; N_SOURCES],
}

impl Partial {
    fn empty() -> Self {
        Self {
            count: 0,
            alpha: [0.0; N_SOURCES],
            phi: [0.0; N_SOURCES],
            r: [0.0; N_SOURCES],
            zero: [true; N_SOURCES],
            zeros: N_SOURCES,
            zero_list: std::array::from_fn(|k| k as u8),
        }
    }
    /// Adds one node's `μ_α, μ_φ, μ_r` and zero columns from the maps' factors
    /// ([`MapFactors`]: each column a 3 × 3 matrix's column times a scalar `v`, so its norm
    /// is `|v|` times that column's, its largest entry `|v|` times that column's largest):
    /// the same as [`NodeSensitivity::of`] and [`ErrorMaps::zero_columns`] to rounding,
    /// without forming the 3 × 48 map.
    #[allow(clippy::needless_range_loop)] // chain i indexes the factors and the sums
    fn add_factors(&mut self, f: &MapFactors) {
        self.count += 1;
        // Per chain i: the norms (and largest entries) of the 3 × 3 columns the chain's
        // source columns are multiples of.
        let mut amax = [[0.0f64; 3]; 3];
        for i in 0..3 {
            let (w, a, p) = (f.w_inv.column(i), f.a_inv.column(i), f.jr_a_inv.column(i));
            let nw = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            let nxy = (a[0] * a[0] + a[1] * a[1]).sqrt();
            let nz = a[2].abs();
            let np = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            for (r, e) in self.r[11 * i..11 * i + 11].iter_mut().zip(&f.e[i]) {
                *r += e.abs() * nw;
            }
            let k = N_POSITION + 5 * i;
            for (m, b) in f.b[i].iter().enumerate() {
                let b = b.abs();
                self.alpha[k + m] += b * nxy;
                self.phi[k + m] += b * nz;
                self.r[k + m] += b * np;
            }
            let am = |c: nalgebra::VectorView3<f64>| c[0].abs().max(c[1].abs()).max(c[2].abs());
            amax[i] = [am(w), am(a), am(p)];
        }
        // A column already seen non-zero at some node is not inert: test only the others,
        // against the node's largest entry of `J_r` and of `J_θ`.
        if self.zeros > 0 {
            self.test_zero(f, &amax);
        }
    }

    /// The zero-column test of [`ErrorMaps::zero_columns`] on the factors: `amax[i]` are the
    /// largest entries of column `i` of `W⁻¹`, `A_θ⁻¹` and `J_rθ A_θ⁻¹`. A column whose
    /// scalar is exactly 0 is zero whatever the tolerance (the structurally inert sources,
    /// all that is left after the first nodes): the tolerances are formed only when a
    /// candidate's scalar is not 0.
    #[allow(clippy::needless_range_loop)] // chain i indexes the factors and `amax`
    fn test_zero(&mut self, f: &MapFactors, amax: &[[f64; 3]; 3]) {
        let scalar = |k: usize| {
            if k < N_POSITION {
                (k / 11, f.e[k / 11][k % 11].abs(), false)
            } else {
                let o = k - N_POSITION;
                (o / 5, f.b[o / 5][o % 5].abs(), true)
            }
        };
        let mut tol: Option<(f64, f64)> = None;
        let mut kept = 0;
        for n in 0..self.zeros {
            let k = self.zero_list[n] as usize;
            let (i, v, orientation) = scalar(k);
            let zero = v == 0.0 || {
                let (tol_r, tol_t) = *tol.get_or_insert_with(|| {
                    let most = |row: &[f64]| row.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    let (mut top_r, mut top_t) = (0.0f64, 0.0f64);
                    for i in 0..3 {
                        let (e, b) = (most(&f.e[i]), most(&f.b[i]));
                        top_r = top_r.max(e * amax[i][0]).max(b * amax[i][2]);
                        top_t = top_t.max(b * amax[i][1]);
                    }
                    (1e-12 * top_r, 1e-12 * top_t)
                });
                if orientation {
                    v * amax[i][2] <= tol_r && v * amax[i][1] <= tol_t
                } else {
                    v * amax[i][0] <= tol_r
                }
            };
            if zero {
                self.zero_list[kept] = k as u8;
                kept += 1;
            } else {
                self.zero[k] = false;
            }
        }
        self.zeros = kept;
    }

    fn add(&mut self, other: &Partial) {
        self.count += other.count;
        for k in 0..N_SOURCES {
            self.alpha[k] += other.alpha[k];
            self.phi[k] += other.phi[k];
            self.r[k] += other.r[k];
            self.zero[k] &= other.zero[k];
        }
        self.zeros = 0;
        for k in 0..N_SOURCES {
            if self.zero[k] {
                self.zero_list[self.zeros] = k as u8;
                self.zeros += 1;
            }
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
                    let Ok(g) = kinematics::local_at(design, rho, grid.z(j)) else {
                        continue;
                    };
                    let Ok(f) = MapFactors::of_local(design, &g) else {
                        continue;
                    };
                    p.add_factors(&f);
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
