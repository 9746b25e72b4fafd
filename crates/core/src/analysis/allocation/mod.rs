//! Tolerance allocation (docs/model.md §7): minimise `f = Σ_k s_k / σ_k²` subject to
//! `max_p σ(δα)(p) ≤ [σ_α]`, `max_p σ(δφ)(p) ≤ [σ_φ]`, `0 < σ_k ≤ sup`.
//!
//! [`Problem`] holds the constraint rows (squared sensitivities per kind, one row per
//! reachable node) under envelope trees ([`rows::RowSet`]) that give the exact maximum over
//! every row in sub-linear time; [`ga`] is the article's genetic algorithm and [`optimum`]
//! the certified global optimum of the convex form in `x_k = σ_k²`.

pub mod ga;
pub mod optimum;
pub mod rows;

use super::correlation::{Correlation, KindQuads, N_QUAD, Quad, products};
use super::distributions::{Distribution, DistributionEntry};
use super::sensitivity::{KindGrid, N_KINDS};
use super::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use crate::error_model::first_order::OrientationFactors;
use crate::error_model::sources::{KINDS, kind_index, kind_is_angle};
use rayon::prelude::*;
use rows::{Row, RowSet};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The allocation problem over a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Orientation-tilt rows `M^α_p` of the reachable nodes, µrad² per µm² or µrad².
    pub alpha: RowSet,
    /// Spin rows `M^φ_p`.
    pub phi: RowSet,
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
    /// Rows of both families (two per reachable node).
    pub rows_before_pruning: usize,
    /// The grid the rows come from.
    pub grid: TaskGrid,
    /// The grid node (ρ-major index) of each row; the same for both families.
    pub node_of_row: Vec<u32>,
    /// The correlation of the orientation sources the rows are for (docs/model.md §14;
    /// independent by default). Within kinds alone it changes only the rows (the kind
    /// matrices' diagonals); across kinds the constraints are `σᵀ B_p σ ≤ b²`:
    pub correlation: Correlation,
    /// the kind matrices of each row's node, tilt and spin, against [`products`]`(σ)`.
    pub quads: Option<(RowSet<N_QUAD>, RowSet<N_QUAD>)>,
}

/// Most grid nodes an allocation under a correlation across kinds accepts: its kind
/// matrices take 720 bytes a node.
pub const MAX_CORRELATED_NODES: usize = 250_000;

/// Most grid nodes an allocation accepts: its rows take 144 bytes a node, twice over while
/// they are gathered, which keeps the peak well under 1 GiB.
pub const MAX_ALLOCATION_NODES: usize = 2_000_000;

impl Problem {
    /// The problem of a design's allocation settings over the rows of a kind grid.
    pub fn new(design: &Design, kinds: &KindGrid) -> Self {
        Self::new_with(design, kinds, &Correlation::default())
    }

    /// [`Problem::new`] for rows computed under `correlation` ([`KindGrid::compute_with`]).
    pub fn new_with(design: &Design, kinds: &KindGrid, correlation: &Correlation) -> Self {
        let mut nodes = Vec::new();
        let mut alpha = Vec::new();
        let mut phi = Vec::new();
        let mut quads: Vec<KindQuads> = Vec::new();
        for (k, r) in kinds.rows.iter().enumerate() {
            if let Some(r) = r {
                nodes.push(k as u32);
                alpha.push(r.alpha);
                phi.push(r.phi);
                if let Some(q) = kinds.quads.as_ref().and_then(|q| q[k]) {
                    quads.push(q);
                }
            }
        }
        let mut p = Self::from_rows(design, kinds.grid, nodes, alpha, phi);
        p.set_quads(correlation, kinds.quads.is_some().then_some(quads));
        p
    }

    /// Takes the correlation and, across kinds, the nodes' kind matrices (in row order).
    fn set_quads(&mut self, correlation: &Correlation, quads: Option<Vec<KindQuads>>) {
        self.correlation = correlation.clone();
        self.quads = quads.map(|q| {
            let (a, p): (Vec<Quad>, Vec<Quad>) = q.iter().map(|q| (q.alpha, q.phi)).unzip();
            (RowSet::new(a), RowSet::new(p))
        });
    }

    /// The problem on the default 71×41 grid (the app's readouts and GA, the default
    /// tolerance set).
    pub fn default_for(design: &Design) -> Self {
        Self::compute(design, super::workspace::DEFAULT_GRID)
    }

    /// The problem over a grid, computed node by node without keeping anything but the two
    /// rows of each reachable node (what `allocate` uses on large grids).
    pub fn compute(design: &Design, size: GridSize) -> Self {
        let grid = TaskGrid::new(design, size);
        let (nodes, (alpha, phi)): (Vec<u32>, (Vec<Row>, Vec<Row>)) = (0..size.nodes())
            .into_par_iter()
            .with_min_len(256)
            .filter_map(|k| {
                let (rho, z) = grid.point(k);
                let g = crate::kinematics::local_at(design, rho, z).ok()?;
                let f = OrientationFactors::of_local(design, &g).ok()?;
                Some((k as u32, super::sensitivity::KindRows::tilt_spin(&f)))
            })
            .unzip();
        Self::from_rows(design, grid, nodes, alpha, phi)
    }

    /// [`Problem::compute`] under a correlation of the orientation sources (independent:
    /// the same problem).
    pub fn compute_with(design: &Design, size: GridSize, correlation: &Correlation) -> Self {
        if correlation.is_independent() {
            return Self::compute(design, size);
        }
        Self::new_with(
            design,
            &KindGrid::compute_with(design, size, correlation),
            correlation,
        )
    }

    fn from_rows(
        design: &Design,
        grid: TaskGrid,
        node_of_row: Vec<u32>,
        alpha: Vec<Row>,
        phi: Vec<Row>,
    ) -> Self {
        let a = &design.allocation;
        let alpha = RowSet::new(alpha);
        let phi = RowSet::new(phi);
        let (ea, ep) = (alpha.envelope(), phi.envelope());
        let max_entry = ea.iter().chain(&ep).fold(0.0f64, |m, v| m.max(*v));
        let inert =
            std::array::from_fn(|k| ea[k] <= 1e-24 * max_entry && ep[k] <= 1e-24 * max_entry);
        Self {
            rows_before_pruning: alpha.len() + phi.len(),
            grid,
            node_of_row,
            alpha,
            phi,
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
            correlation: Correlation::default(),
            quads: None,
        }
    }

    /// The tilt rows `M^α_p`, in grid order (reachable nodes only).
    pub fn alpha_rows(&self) -> &[Row] {
        self.alpha.rows()
    }

    /// The spin rows `M^φ_p`.
    pub fn phi_rows(&self) -> &[Row] {
        self.phi.rows()
    }

    /// `(ρ, z)` in mm of the node behind row `row` (of either family).
    pub fn row_point(&self, row: usize) -> (f64, f64) {
        self.grid.point(self.node_of_row[row] as usize)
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
        if let Some((qa, qp)) = &self.quads {
            let x = products(sigma);
            return (qa.max_dot(&x).sqrt(), qp.max_dot(&x).sqrt());
        }
        let x = sigma.map(|s| s * s);
        (self.alpha.max_dot(&x).sqrt(), self.phi.max_dot(&x).sqrt())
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

/// The tables of a tolerance set as a file (or a review) holds them: `[tolerance]`
/// (`±T = 3·Cp·σ`) or `[sigma]`, each keyed by the nine kind names; the optional process
/// capability `cp` (default 1), and `[distribution]` (kind → distribution name) and `[shift]`
/// (kind → mean shift, µm or µrad) for Monte Carlo.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceTables {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cp: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<BTreeMap<String, f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<BTreeMap<String, f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distribution: Option<BTreeMap<String, DistributionEntry>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shift: Option<BTreeMap<String, f64>>,
    /// `[correlation]` (docs/model.md §14), read by [`ToleranceTables::correlation`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correlation: Option<super::correlation::CorrelationTable>,
}

/// A tolerance set: σ per kind, the process capability its drawing tolerances are read and
/// printed with (`±T = 3·Cp·σ`), and per kind an optional distribution and a mean shift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToleranceSet {
    pub sigma: [f64; N_KINDS],
    pub cp: f64,
    pub distribution: [Option<Distribution>; N_KINDS],
    pub shift: [f64; N_KINDS],
}

impl ToleranceSet {
    /// σ alone (Cp 1, no distribution given, no shift).
    pub fn of_sigma(sigma: [f64; N_KINDS]) -> Self {
        Self {
            sigma,
            cp: 1.0,
            distribution: [None; N_KINDS],
            shift: [0.0; N_KINDS],
        }
    }
}

/// Checks a process capability (`cp` in a file, `--cp`): finite and > 0.
pub fn check_cp(cp: f64) -> Result<f64, String> {
    if cp.is_finite() && cp > 0.0 {
        Ok(cp)
    } else {
        Err(format!("cp = {cp} must be a finite number > 0"))
    }
}

fn kind_key(which: &str, key: &str) -> Result<usize, String> {
    kind_index(key).ok_or_else(|| {
        format!(
            "[{which}]: unknown kind '{key}' (kinds: {})",
            KINDS.join(", ")
        )
    })
}

impl ToleranceTables {
    /// The kinds whose `[distribution]` entry is a file of measured parts, with the file as
    /// named (relative to the file that names it).
    pub fn part_files(&self) -> Result<Vec<(usize, String)>, String> {
        let mut out = Vec::new();
        for (key, entry) in self.distribution.iter().flatten() {
            if let DistributionEntry::File { file } = entry {
                out.push((kind_key("distribution", key)?, file.clone()));
            }
        }
        Ok(out)
    }

    /// Whether neither σ table is given.
    pub fn is_empty(&self) -> bool {
        self.tolerance.is_none() && self.sigma.is_none()
    }

    /// σ per kind at the file's own Cp.
    pub fn sigma(&self) -> Result<[f64; N_KINDS], String> {
        Ok(self.set(None)?.sigma)
    }

    /// The set: exactly one of the two σ tables, every kind present, each value finite and
    /// above 0; `cp` (the file's, unless `cp_override` is given) scales a `[tolerance]` table
    /// (`σ = T/(3·Cp)`); distributions by name and finite shifts. The message names the
    /// table or the kind.
    pub fn set(&self, cp_override: Option<f64>) -> Result<ToleranceSet, String> {
        let cp = match cp_override.or(self.cp) {
            Some(c) => check_cp(c)?,
            None => 1.0,
        };
        let (table, factor, which) = match (&self.tolerance, &self.sigma) {
            (Some(t), None) => (t, 1.0 / (3.0 * cp), "tolerance"),
            (None, Some(s)) => (s, 1.0, "sigma"),
            (Some(_), Some(_)) => return Err("give [tolerance] or [sigma], not both".into()),
            (None, None) => return Err("needs a [tolerance] or a [sigma] table".into()),
        };
        for key in table.keys() {
            kind_key(which, key)?;
        }
        let mut sigma = [0.0; N_KINDS];
        for (k, name) in KINDS.iter().enumerate() {
            let v = *table
                .get(*name)
                .ok_or_else(|| format!("[{which}]: kind '{name}' is missing"))?;
            if !v.is_finite() || v <= 0.0 {
                return Err(format!(
                    "[{which}]: kind '{name}' = {v} must be a finite number > 0"
                ));
            }
            sigma[k] = v * factor;
        }
        let mut distribution = [None; N_KINDS];
        for (key, entry) in self.distribution.iter().flatten() {
            let k = kind_key("distribution", key)?;
            let DistributionEntry::Name(name) = entry else {
                // Measured parts ([`ToleranceTables::part_files`]).
                continue;
            };
            distribution[k] = Some(Distribution::parse(name).ok_or_else(|| {
                format!(
                    "[distribution]: {key} = '{name}': expected normal, uniform, triangular, truncnormal or {{ file = \"parts.csv\" }}"
                )
            })?);
        }
        let parts: Vec<usize> = self.part_files()?.into_iter().map(|(k, _)| k).collect();
        let mut shift = [0.0; N_KINDS];
        for (key, v) in self.shift.iter().flatten() {
            let k = kind_key("shift", key)?;
            if parts.contains(&k) {
                return Err(format!(
                    "[shift]: {key}: its distribution is a file of measured parts, whose values carry their own mean"
                ));
            }
            if !v.is_finite() {
                return Err(format!("[shift]: {key} = {v} must be a finite number"));
            }
            shift[k] = *v;
        }
        Ok(ToleranceSet {
            sigma,
            cp,
            distribution,
            shift,
        })
    }
}

/// A tolerance set as a tolerances file (`[sigma]`, the nine kinds in order): what the app
/// saves and [`parse_tolerances`] reads back.
pub fn tolerances_toml(sigma: &[f64; N_KINDS]) -> String {
    let tables = ToleranceTables {
        sigma: Some(
            (KINDS.iter().zip(sigma))
                .map(|(name, s)| (name.to_string(), *s))
                .collect(),
        ),
        ..ToleranceTables::default()
    };
    // A table of numbers: serialising cannot fail. TOML writes the shortest text that
    // reads back as the same f64.
    let body = toml::to_string(&tables).unwrap_or_default();
    format!(
        "# Standard deviations per allocation kind (µm for lengths, µrad for angles); T = ±3σ.\n{body}"
    )
}

/// Parses a tolerances file (docs/cli.md "Tolerances"): exactly one of `[tolerance]`
/// (`±T = 3σ` at Cp 1) or `[sigma]`, keyed by the nine kinds. Returns σ per kind.
pub fn parse_tolerances(text: &str, origin: &str) -> Result<[f64; N_KINDS], TolerancesError> {
    Ok(parse_tolerance_set(text, origin, None)?.sigma)
}

/// Parses a whole tolerance set; `cp` (from `--cp`) wins over the file's own.
pub fn parse_tolerance_set(
    text: &str,
    origin: &str,
    cp: Option<f64>,
) -> Result<ToleranceSet, TolerancesError> {
    let err = |message: String| TolerancesError::File {
        path: origin.to_string(),
        message,
    };
    let tables: ToleranceTables = toml::from_str(text).map_err(|e| {
        let (where_, message) = crate::design::toml_error_parts(text, &e);
        match where_.strip_prefix(", ") {
            Some(line) => err(format!("{line}: {message}")),
            None => err(message),
        }
    })?;
    tables.set(cp).map_err(err)
}

/// The measured parts a tolerances file's `[distribution]` names (`{ file = … }`), read
/// relative to the file's folder: per kind, `None` where the kind has none.
pub fn read_tolerance_parts(
    path: &Path,
) -> Result<[Option<super::distributions::PartsSample>; N_KINDS], TolerancesError> {
    let origin = path.display().to_string();
    let err = |message: String| TolerancesError::File {
        path: origin.clone(),
        message,
    };
    let text =
        crate::files::read_text(path, crate::files::INPUT_LIMIT).map_err(|e| err(e.to_string()))?;
    let tables: ToleranceTables = toml::from_str(&text).map_err(|e| {
        let (where_, message) = crate::design::toml_error_parts(&text, &e);
        err(format!("{}{message}", where_.trim_start_matches(", ")))
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut out: [Option<super::distributions::PartsSample>; N_KINDS] = Default::default();
    for (k, file) in tables.part_files().map_err(&err)? {
        let sample = super::distributions::read_parts(&base.join(&file), &file)
            .map_err(|m| err(format!("[distribution] {}: {m}", KINDS[k])))?;
        out[k] = Some(sample);
    }
    Ok(out)
}

/// Reads a tolerances file's σ.
pub fn read_tolerances(path: &Path) -> Result<[f64; N_KINDS], TolerancesError> {
    Ok(read_tolerance_set(path, None)?.sigma)
}

/// Reads a whole tolerance set; `cp` (from `--cp`) wins over the file's own.
pub fn read_tolerance_set(path: &Path, cp: Option<f64>) -> Result<ToleranceSet, TolerancesError> {
    let origin = path.display().to_string();
    let text = crate::files::read_text(path, crate::files::INPUT_LIMIT).map_err(|e| {
        TolerancesError::File {
            path: origin.clone(),
            message: e.to_string(),
        }
    })?;
    parse_tolerance_set(&text, &origin, cp)
}

/// The article's Table 4 allocation, shipped as `assets/article-table4.toml`.
pub const ARTICLE_TABLE4_TOML: &str = include_str!("../../../../../assets/article-table4.toml");

#[cfg(test)]
mod tests {
    use super::*;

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
