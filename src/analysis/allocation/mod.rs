//! Tolerance allocation (MODEL.md §7): minimise `f = Σ_k s_k / σ_k²` subject to
//! `max_p σ(δα)(p) ≤ [σ_α]`, `max_p σ(δφ)(p) ≤ [σ_φ]`, `0 < σ_k ≤ sup`.
//!
//! [`Problem`] holds the constraint rows (squared sensitivities per kind, dominated rows
//! pruned); [`ga`] is the article's genetic algorithm and [`optimum`] the certified global
//! optimum of the convex form in `x_k = σ_k²`.

pub mod ga;
pub mod optimum;

use super::sensitivity::{KindGrid, N_KINDS};
use crate::design::Design;
use crate::error_model::sources::{KINDS, kind_index, kind_is_angle};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The allocation problem over a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Orientation-tilt rows `M^α_p` (non-dominated only), µrad² per µm² or µrad².
    pub alpha_rows: Vec<[f64; N_KINDS]>,
    /// Spin rows `M^φ_p` (non-dominated only).
    pub phi_rows: Vec<[f64; N_KINDS]>,
    /// `[σ_α]`, µrad.
    pub sigma_alpha_max: f64,
    /// `[σ_φ]`, µrad.
    pub sigma_phi_max: f64,
    /// `sup σ`.
    pub sigma_upper: f64,
    /// `s_k`.
    pub cost_weights: [f64; N_KINDS],
    /// Kinds whose rows are all zero (no first-order effect on δα or δφ).
    pub inert: [bool; N_KINDS],
    /// Rows before pruning (both families).
    pub rows_before_pruning: usize,
    alpha_cols: Columns,
    phi_cols: Columns,
}

/// Constraint rows grouped in runs of neighbouring grid nodes, each group with its
/// componentwise maximum (envelope). `max_p M_p · x` is exact branch and bound: a group is
/// scanned only when its envelope's value exceeds the best row found so far, and since
/// neighbouring nodes have similar rows, few groups are.
#[derive(Debug, Clone, PartialEq)]
struct Columns {
    rows: Vec<[f64; N_KINDS]>,
    envelopes: Vec<[f64; N_KINDS]>,
}

const GROUP: usize = 16;

impl Columns {
    fn new(rows: &[[f64; N_KINDS]]) -> Self {
        let envelopes = rows
            .chunks(GROUP)
            .map(|g| {
                let mut e = [0.0f64; N_KINDS];
                for r in g {
                    for k in 0..N_KINDS {
                        e[k] = e[k].max(r[k]);
                    }
                }
                e
            })
            .collect();
        Self {
            rows: rows.to_vec(),
            envelopes,
        }
    }

    /// `max_p Σ_k M_pk x_k` (0 for no rows), exactly.
    fn max_dot(&self, x: &[f64; N_KINDS]) -> f64 {
        let dot = |r: &[f64; N_KINDS]| -> f64 { r.iter().zip(x).map(|(a, b)| a * b).sum() };
        let bounds: Vec<f64> = self.envelopes.iter().map(dot).collect();
        let Some(first) = (0..bounds.len()).max_by(|a, b| bounds[*a].total_cmp(&bounds[*b])) else {
            return 0.0;
        };
        let scan = |g: usize, best: f64| -> f64 {
            let end = (g * GROUP + GROUP).min(self.rows.len());
            self.rows[g * GROUP..end]
                .iter()
                .map(dot)
                .fold(best, f64::max)
        };
        let mut best = scan(first, 0.0);
        for (g, ub) in bounds.iter().enumerate() {
            if *ub > best && g != first {
                best = scan(g, best);
            }
        }
        best
    }
}

/// Drops rows dominated by another row (every entry ≤ the other's): for `x ≥ 0` such a row
/// can never be the binding one, so the maximum over the kept rows is the maximum over all.
pub fn prune_dominated(rows: &[[f64; N_KINDS]]) -> Vec<[f64; N_KINDS]> {
    let mut order: Vec<usize> = (0..rows.len()).collect();
    // Larger sums first: a dominating row has a sum at least as large.
    order.sort_by(|&a, &b| {
        let sa: f64 = rows[a].iter().sum();
        let sb: f64 = rows[b].iter().sum();
        sb.total_cmp(&sa).then(a.cmp(&b))
    });
    let mut kept: Vec<usize> = Vec::new();
    for &i in &order {
        let r = &rows[i];
        let dominated = kept
            .iter()
            .any(|&k| rows[k].iter().zip(r).all(|(a, b)| a >= b));
        if !dominated {
            kept.push(i);
        }
    }
    // Back in grid order, so neighbouring nodes stay neighbours.
    kept.sort_unstable();
    kept.into_iter().map(|i| rows[i]).collect()
}

impl Problem {
    /// The problem of a design's allocation settings over the rows of a kind grid.
    pub fn new(design: &Design, kinds: &KindGrid) -> Self {
        let rows: Vec<_> = kinds.rows.iter().flatten().collect();
        let alpha: Vec<_> = rows.iter().map(|r| r.alpha).collect();
        let phi: Vec<_> = rows.iter().map(|r| r.phi).collect();
        let a = &design.allocation;
        let max_entry = rows
            .iter()
            .flat_map(|r| r.alpha.iter().chain(r.phi.iter()))
            .fold(0.0f64, |m, v| m.max(*v));
        let inert = std::array::from_fn(|k| {
            rows.iter()
                .all(|r| r.alpha[k] <= 1e-24 * max_entry && r.phi[k] <= 1e-24 * max_entry)
        });
        let alpha_rows = prune_dominated(&alpha);
        let phi_rows = prune_dominated(&phi);
        Self {
            rows_before_pruning: alpha.len() + phi.len(),
            alpha_cols: Columns::new(&alpha_rows),
            phi_cols: Columns::new(&phi_rows),
            alpha_rows,
            phi_rows,
            sigma_alpha_max: a.sigma_alpha_max_urad,
            sigma_phi_max: a.sigma_phi_max_urad,
            sigma_upper: a.sigma_upper,
            cost_weights: std::array::from_fn(|k| {
                if kind_is_angle(k) {
                    a.angle_cost
                } else {
                    a.length_cost
                }
            }),
            inert,
        }
    }

    /// `f = Σ s_k / σ_k²`.
    pub fn cost(&self, sigma: &[f64; N_KINDS]) -> f64 {
        sigma
            .iter()
            .zip(&self.cost_weights)
            .map(|(s, w)| w / (s * s))
            .sum()
    }

    /// `max_p σ(δα)(p)` and `max_p σ(δφ)(p)` for kind σ.
    pub fn max_sigmas(&self, sigma: &[f64; N_KINDS]) -> (f64, f64) {
        let x = sigma.map(|s| s * s);
        (
            self.alpha_cols.max_dot(&x).sqrt(),
            self.phi_cols.max_dot(&x).sqrt(),
        )
    }

    /// Total constraint violation (0 when feasible), in relative terms.
    pub fn violation(&self, sigma: &[f64; N_KINDS]) -> f64 {
        let (a, p) = self.max_sigmas(sigma);
        self.violation_of(sigma, a, p)
    }

    /// The violation of σ whose maxima `a`, `p` are already known.
    pub fn violation_of(&self, sigma: &[f64; N_KINDS], a: f64, p: f64) -> f64 {
        let mut v =
            (a / self.sigma_alpha_max - 1.0).max(0.0) + (p / self.sigma_phi_max - 1.0).max(0.0);
        for s in sigma {
            v += (s / self.sigma_upper - 1.0).max(0.0);
            if *s <= 0.0 {
                v += 1.0;
            }
        }
        v
    }

    /// Evaluates a tolerance set.
    pub fn evaluate(&self, sigma: [f64; N_KINDS]) -> Evaluation {
        let (a, p) = self.max_sigmas(&sigma);
        self.evaluation_of(sigma, a, p)
    }

    /// The evaluation of σ whose maxima `a`, `p` are already known.
    pub fn evaluation_of(&self, sigma: [f64; N_KINDS], a: f64, p: f64) -> Evaluation {
        Evaluation {
            sigma,
            cost: self.cost(&sigma),
            max_sigma_alpha: a,
            max_sigma_phi: p,
            feasible: self.violation_of(&sigma, a, p) <= 1e-9,
        }
    }
}

/// A tolerance set and how it fares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    pub sigma: [f64; N_KINDS],
    pub cost: f64,
    pub max_sigma_alpha: f64,
    pub max_sigma_phi: f64,
    pub feasible: bool,
}

/// Why a tolerances file was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TolerancesError {
    #[error("tolerances file '{path}': {message}")]
    File { path: String, message: String },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TolerancesFile {
    tolerance: Option<BTreeMap<String, f64>>,
    sigma: Option<BTreeMap<String, f64>>,
}

/// Parses a tolerances file (INTERFACE.md "Tolerances"): exactly one of `[tolerance]`
/// (`±T = 3σ`) or `[sigma]`, keyed by the nine kinds. Returns σ per kind.
pub fn parse_tolerances(text: &str, origin: &str) -> Result<[f64; N_KINDS], TolerancesError> {
    let err = |message: String| TolerancesError::File {
        path: origin.to_string(),
        message,
    };
    let file: TolerancesFile =
        toml::from_str(text).map_err(|e| err(e.message().lines().collect::<Vec<_>>().join(" ")))?;
    let (table, factor) = match (file.tolerance, file.sigma) {
        (Some(t), None) => (t, 1.0 / 3.0),
        (None, Some(s)) => (s, 1.0),
        (Some(_), Some(_)) => return Err(err("give [tolerance] or [sigma], not both".into())),
        (None, None) => return Err(err("needs a [tolerance] or a [sigma] table".into())),
    };
    for key in table.keys() {
        if kind_index(key).is_none() {
            return Err(err(format!(
                "unknown kind '{key}' (kinds: {})",
                KINDS.join(", ")
            )));
        }
    }
    let mut sigma = [0.0; N_KINDS];
    for (k, name) in KINDS.iter().enumerate() {
        let v = *table
            .get(*name)
            .ok_or_else(|| err(format!("kind '{name}' is missing")))?;
        if !v.is_finite() || v <= 0.0 {
            return Err(err(format!(
                "kind '{name}' = {v} must be a finite number > 0"
            )));
        }
        sigma[k] = v * factor;
    }
    Ok(sigma)
}

/// Reads a tolerances file.
pub fn read_tolerances(path: &Path) -> Result<[f64; N_KINDS], TolerancesError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| TolerancesError::File {
        path: origin.clone(),
        message: e.to_string(),
    })?;
    parse_tolerances(&text, &origin)
}

/// The article's Table 4 allocation, shipped as `assets/article-table4.toml`.
pub const ARTICLE_TABLE4_TOML: &str = include_str!("../../../assets/article-table4.toml");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pruning_keeps_the_maximum() {
        let rows = vec![
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [2.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.5, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [2.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ];
        let kept = prune_dominated(&rows);
        assert_eq!(kept.len(), 2);
    }

    #[test]
    fn article_table4_parses() {
        let s = parse_tolerances(ARTICLE_TABLE4_TOML, "table4").unwrap();
        assert_eq!(s[0], 4.0 / 3.0);
        assert_eq!(s[8], 13.0 / 3.0);
    }

    #[test]
    fn tolerances_file_errors_name_the_kind() {
        let e = parse_tolerances("[sigma]\ndld12 = 1\n", "f")
            .unwrap_err()
            .to_string();
        assert!(e.contains("dg12"), "{e}");
        let e = parse_tolerances("[sigma]\nfoo = 1\n", "f")
            .unwrap_err()
            .to_string();
        assert!(e.contains("foo"), "{e}");
    }
}
