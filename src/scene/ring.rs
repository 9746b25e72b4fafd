//! The field shown on the workspace ring: a function of (ρ, z) only, sampled on a grid of
//! the task section (docs/model.md §6).

use crate::analysis::sensitivity::{self, KindGrid, N_KINDS, PoseField};
use crate::analysis::workspace::GridSize;
use crate::design::Design;
use crate::error_model::sources::N_POSITION;
pub use fullcircle_core::field::{FieldError, FieldKind};

/// The grid the ring's field is sampled on (the window and the headless snapshot alike).
pub const RING_GRID: GridSize = GridSize { nr: 36, nz: 21 };

/// Which of two compared designs reach a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reach {
    Both,
    OnlyA,
    OnlyB,
    Neither,
}

/// A field sampled on the task-section grid.
#[derive(Debug, Clone, PartialEq)]
pub struct RingField {
    pub kind: FieldKind,
    pub size: GridSize,
    /// ρ-major values, `None` where unreachable.
    pub values: Vec<Option<f32>>,
    pub min: f32,
    pub max: f32,
    /// For a ratio field, which design reaches each node (empty otherwise).
    pub reach: Vec<Reach>,
    /// For a ratio field, the half-width `m` of its colour scale ([`Self::ratio_span`]).
    span: f32,
}

impl RingField {
    /// From grid values.
    pub fn from_values(kind: FieldKind, size: GridSize, values: Vec<Option<f64>>) -> Self {
        let values: Vec<Option<f32>> = values
            .into_iter()
            .map(|v| v.filter(|x| x.is_finite()).map(|x| x as f32))
            .collect();
        let (min, max) = values
            .iter()
            .flatten()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        let (min, max) = if min.is_finite() {
            (min, max)
        } else {
            (0.0, 0.0)
        };
        Self {
            kind,
            size,
            values,
            min,
            max,
            reach: Vec::new(),
            span: 1.0,
        }
    }

    /// The ratio `σ_B / σ_A` of pose field `field` under one tolerance set `sigma`, node
    /// by node: `a` is design A's grid and `b` design B's sensitivities on the same nodes
    /// ([`KindGrid::compute_on`] with A's grid). A node reached by one design only has no
    /// value and is marked in [`Self::reach`].
    pub fn ratio(a: &KindGrid, b: &KindGrid, field: PoseField, sigma: &[f64; N_KINDS]) -> Self {
        let (fa, fb) = (a.field(field, sigma), b.field(field, sigma));
        let reach: Vec<Reach> = fa
            .iter()
            .zip(&fb)
            .map(|(x, y)| match (x, y) {
                (Some(_), Some(_)) => Reach::Both,
                (Some(_), None) => Reach::OnlyA,
                (None, Some(_)) => Reach::OnlyB,
                (None, None) => Reach::Neither,
            })
            .collect();
        debug_assert_eq!(a.grid, b.grid, "a ratio of maps on one grid");
        let values = fa
            .iter()
            .zip(&fb)
            .map(|(x, y)| match (x, y) {
                // Undefined (σ_A = 0 alone) is left uncoloured.
                (Some(x), Some(y)) => crate::analysis::compare::ratio(*x, *y),
                _ => None,
            })
            .collect();
        let mut f = Self::from_values(FieldKind::Ratio(field), a.grid.size, values);
        f.reach = reach;
        // The scale covers 95 % of the nodes' |ln r|: a few nodes near a singularity, where
        // one σ grows without bound, saturate instead of washing out the rest.
        let mut logs: Vec<f32> = f
            .values
            .iter()
            .flatten()
            .map(|r| r.max(1e-30).ln().abs())
            .collect();
        let k = (0.95 * logs.len() as f32).ceil() as usize;
        let q = if logs.is_empty() {
            0.0
        } else {
            let k = k.clamp(1, logs.len()) - 1;
            *logs.select_nth_unstable_by(k, f32::total_cmp).1
        };
        f.span = q.exp().max(1.001);
        f
    }

    /// The share (%) of kind `k` in the variance of `field` at every node.
    pub fn share(kinds: &KindGrid, field: PoseField, k: usize, sigma: &[f64; N_KINDS]) -> Self {
        let s2 = sigma.map(|s| s * s);
        if let Some(quads) = &kinds.quads {
            // Across kinds: the Euler share σ_k (B σ)_k / σᵀ B σ (docs/model.md §14).
            let values = quads
                .iter()
                .map(|q| {
                    let q = q.as_ref()?;
                    let b = if field == PoseField::Phi {
                        &q.phi
                    } else {
                        &q.alpha
                    };
                    Some(100.0 * crate::analysis::correlation::euler_shares(b, sigma)[k])
                })
                .collect();
            return Self::from_values(FieldKind::Share(field, k), kinds.grid.size, values);
        }
        let values = kinds
            .rows
            .iter()
            .map(|r| {
                let r = r.as_ref()?;
                let m = if field == PoseField::Phi {
                    &r.phi
                } else {
                    &r.alpha
                };
                let total: f64 = m.iter().zip(&s2).map(|(a, b)| a * b).sum();
                Some(if total > 0.0 {
                    100.0 * m[k] * s2[k] / total
                } else {
                    0.0
                })
            })
            .collect();
        Self::from_values(FieldKind::Share(field, k), kinds.grid.size, values)
    }

    /// The Monte Carlo yield (%) per node of a run's grid.
    pub fn yield_of(result: &crate::analysis::montecarlo::MonteCarloResult) -> Self {
        let values = result
            .yield_nodes
            .iter()
            .map(|y| y.map(|y| 100.0 * y))
            .collect();
        Self::from_values(FieldKind::Yield, result.grid, values)
    }

    /// The ring's field of a view: with design B's sensitivities on A's nodes (`b`) and the
    /// ratio shown, σ_B/σ_A of the map's pose field; else the map itself (a source map has
    /// no ratio). The app and the headless snapshot both draw this.
    pub fn for_view(
        design: &Design,
        a: &KindGrid,
        b: Option<&KindGrid>,
        kind: FieldKind,
        sigma: &[f64; N_KINDS],
    ) -> Self {
        match (b.filter(|b| b.grid == a.grid), kind.ratio()) {
            (Some(b), Some(FieldKind::Ratio(f))) => Self::ratio(a, b, f, sigma),
            _ => Self::compute(design, a, kind.plain(), sigma),
        }
    }

    /// The half-width `m` of a ratio field's colour scale: it runs from `1/m` to `m` with 1
    /// in the middle; `m` covers 95 % of the nodes (at least 1.001), ratios beyond it
    /// saturate. 1 for another field.
    pub fn ratio_span(&self) -> f32 {
        self.span
    }

    /// A value's place on the colour scale, in [0, 1]: linear over [min, max] (0.5 when
    /// they are equal); for a ratio, logarithmic and centred on 1.
    pub fn scale(&self, v: f32) -> f32 {
        let t = match self.kind {
            FieldKind::Ratio(_) => {
                let m = self.ratio_span().ln();
                0.5 + 0.5 * v.max(1e-30).ln() / m
            }
            _ => {
                let span = self.max - self.min;
                if span > 0.0 {
                    (v - self.min) / span
                } else {
                    0.5
                }
            }
        };
        if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Samples a pose field for tolerances from precomputed squared sensitivities.
    pub fn pose(kinds: &KindGrid, field: PoseField, sigma: &[f64; N_KINDS]) -> Self {
        Self::from_values(
            FieldKind::Pose(field),
            kinds.grid.size,
            kinds.field(field, sigma),
        )
    }

    /// Samples a source's sensitivity.
    pub fn source(design: &Design, size: GridSize, source: usize) -> Self {
        let vals = sensitivity::source_field(design, size, source)
            .into_iter()
            .map(|m| {
                m.map(
                    |[a, p, r]| {
                        if source >= N_POSITION { a.hypot(p) } else { r }
                    },
                )
            })
            .collect();
        Self::from_values(FieldKind::Source(source), size, vals)
    }

    /// Computes any field kind.
    pub fn compute(
        design: &Design,
        kinds: &KindGrid,
        kind: FieldKind,
        sigma: &[f64; N_KINDS],
    ) -> Self {
        match kind {
            FieldKind::Pose(f) => Self::pose(kinds, f, sigma),
            FieldKind::Source(k) => Self::source(design, kinds.grid.size, k),
            // Without design B a ratio is 1 everywhere A reaches.
            FieldKind::Ratio(f) => Self::ratio(kinds, kinds, f, sigma),
            FieldKind::Share(f, k) => Self::share(kinds, f, k, sigma),
            // Without a run there is no yield or calibration: every node uncoloured.
            FieldKind::Yield | FieldKind::Calibration { .. } => {
                Self::from_values(kind, kinds.grid.size, vec![None; kinds.rows.len()])
            }
        }
    }

    /// The field bilinear in grid cell `(i, j)` (nodes `i, i + 1` along ρ and `j, j + 1`
    /// along z) at fractions `fx, fy ∈ [0, 1]` across it; `None` where a corner node is
    /// unreachable. The one interpolation the ring's texture and its tests share.
    pub fn bilinear(&self, i: usize, j: usize, fx: f32, fy: f32) -> Option<f32> {
        let nz = self.size.nz;
        let at = |i: usize, j: usize| self.values[i * nz + j];
        let (a, b, c, d) = (at(i, j)?, at(i + 1, j)?, at(i, j + 1)?, at(i + 1, j + 1)?);
        Some(a * (1.0 - fx) * (1.0 - fy) + b * fx * (1.0 - fy) + c * (1.0 - fx) * fy + d * fx * fy)
    }

    /// Value normalised to [0, 1] over [min, max] (`None` where unreachable), bilinear in
    /// grid coordinates `u ∈ [0, 1]` along ρ and `w ∈ [0, 1]` along z.
    pub fn normalised(&self, u: f32, w: f32) -> Option<f32> {
        let (nr, nz) = (self.size.nr, self.size.nz);
        let x = u.clamp(0.0, 1.0) * (nr - 1) as f32;
        let y = w.clamp(0.0, 1.0) * (nz - 1) as f32;
        let (i, j) = ((x as usize).min(nr - 2), (y as usize).min(nz - 2));
        let v = self.bilinear(i, j, x - i as f32, y - j as f32)?;
        Some(self.scale(v))
    }

    /// Which design reaches the grid node nearest `(u, w)` (a ratio field; `None` for
    /// another field).
    pub fn reach_near(&self, u: f32, w: f32) -> Option<Reach> {
        if self.reach.is_empty() {
            return None;
        }
        let (nr, nz) = (self.size.nr, self.size.nz);
        let i = (u.clamp(0.0, 1.0) * (nr - 1) as f32).round() as usize;
        let j = (w.clamp(0.0, 1.0) * (nz - 1) as f32).round() as usize;
        self.reach.get(i.min(nr - 1) * nz + j.min(nz - 1)).copied()
    }
}
