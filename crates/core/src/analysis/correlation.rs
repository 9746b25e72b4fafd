//! Correlated orientation sources (docs/model.md §14): a correlation matrix `R` among the
//! 15 orientation sources (a tolerances file's or review's `[correlation]`: `within_kind`,
//! the ρ between the two sources of each shared kind, and `pairs` of any two sources),
//! checked positive semidefinite; per node the kind matrices
//! `B_p[k,l] = Σ_{i∈k, j∈l} R_ij (a_i a_j + b_i b_j)` (tilt; `g_i g_j` for the spin, the
//! position columns' dot products for Δr), so that `σ(δα)²(p) = σᵀ B^α_p σ`; and the Euler
//! shares `σ_k (B σ)_k / σᵀ B σ`.
//!
//! A kind matrix is held as its upper triangle, row-major ([`Quad`]): `σᵀ B σ` is then the
//! dot product with the products `σ_k σ_l` (twice off the diagonal, [`products`]), all
//! non-negative, so the allocation's envelope trees bound it as they bound the independent
//! rows. With `R = I` nothing here is used: the independent code paths give today's numbers
//! exactly.

use crate::error_model::first_order::OrientationMaps;
use crate::error_model::sources::{
    KIND_MEMBERS, KINDS, N_KINDS, N_ORIENTATION, ORIENTATION_SOURCES,
};
use serde::{Deserialize, Serialize};

/// Entries of a kind matrix's upper triangle.
pub const N_QUAD: usize = N_KINDS * (N_KINDS + 1) / 2;

/// A symmetric 9 × 9 kind matrix as its upper triangle, row-major.
pub type Quad = [f64; N_QUAD];

/// The position in a [`Quad`] of entry `(k, l)` (either order).
pub const fn quad_index(k: usize, l: usize) -> usize {
    let (k, l) = if k <= l { (k, l) } else { (l, k) };
    k * N_KINDS - k * (k + 1) / 2 + l
}

/// The products `σ_k σ_l` (twice off the diagonal) that a [`Quad`] is dotted with.
pub fn products(sigma: &[f64; N_KINDS]) -> Quad {
    let mut out = [0.0; N_QUAD];
    for k in 0..N_KINDS {
        for l in k..N_KINDS {
            let f = if k == l { 1.0 } else { 2.0 };
            out[quad_index(k, l)] = f * sigma[k] * sigma[l];
        }
    }
    out
}

/// `σᵀ B σ`.
pub fn quad_value(q: &Quad, sigma: &[f64; N_KINDS]) -> f64 {
    q.iter().zip(products(sigma)).map(|(a, b)| a * b).sum()
}

/// `(B σ)_k`.
pub fn quad_times(q: &Quad, sigma: &[f64; N_KINDS]) -> [f64; N_KINDS] {
    std::array::from_fn(|k| (0..N_KINDS).map(|l| q[quad_index(k, l)] * sigma[l]).sum())
}

/// The full matrix of a [`Quad`].
pub fn quad_matrix(q: &Quad) -> [[f64; N_KINDS]; N_KINDS] {
    std::array::from_fn(|k| std::array::from_fn(|l| q[quad_index(k, l)]))
}

/// The Euler shares `σ_k (B σ)_k / σᵀ B σ` (they sum to 1; all 0 when `σᵀ B σ = 0`).
pub fn euler_shares(q: &Quad, sigma: &[f64; N_KINDS]) -> [f64; N_KINDS] {
    let total = quad_value(q, sigma);
    let b = quad_times(q, sigma);
    std::array::from_fn(|k| {
        if total > 0.0 {
            sigma[k] * b[k] / total
        } else {
            0.0
        }
    })
}

/// The `[correlation]` table as a file holds it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorrelationTable {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub within_kind: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pairs: Option<Vec<PairTable>>,
}

/// One entry of `pairs`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairTable {
    pub a: String,
    pub b: String,
    pub rho: f64,
}

/// Why a `[correlation]` table was refused: the key (dotted, as in the file) and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct CorrelationError {
    pub key: String,
    pub message: String,
}

/// Reads the `[correlation]` table of any TOML file (a tolerances file, a review, a file of
/// its own): `None` where the file has none; errors name the file and the key.
pub fn read_correlation(path: &std::path::Path) -> Result<Option<Correlation>, String> {
    let shown = path.display();
    let text = crate::files::read_text(path, crate::files::INPUT_LIMIT)
        .map_err(|e| format!("'{shown}': {e}"))?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| {
        let (where_, message) = crate::design::toml_error_parts(&text, &e);
        format!("'{shown}'{where_}: {message}")
    })?;
    let Some(value) = table.get("correlation") else {
        return Ok(None);
    };
    let t: CorrelationTable = value
        .clone()
        .try_into()
        .map_err(|e: toml::de::Error| format!("'{shown}': correlation: {}", e.message().trim()))?;
    Correlation::from_table(&t)
        .map(Some)
        .map_err(|e| format!("'{shown}': {e}"))
}

/// Two correlated orientation sources (indices into the 15) and their ρ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    pub a: usize,
    pub b: usize,
    pub rho: f64,
}

/// The correlation of the orientation sources (default: independent).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Correlation {
    /// ρ between the two sources of each shared kind (dld1–dld2, dg1–dg2, c1_r–c2_r,
    /// c1_t–c2_t).
    pub within_kind: f64,
    /// Any two sources; a pair of one kind's sources overrides `within_kind` for it.
    pub pairs: Vec<Pair>,
}

/// The pairs of sources that share a kind (indices into the 15).
pub fn shared_pairs() -> Vec<(usize, usize)> {
    KIND_MEMBERS
        .iter()
        .filter(|m| m.len() == 2)
        .map(|m| (m[0], m[1]))
        .collect()
}

/// The kind of orientation source `i` (`None` for `c1_z`, `c2_z`).
pub fn kind_of(i: usize) -> Option<usize> {
    KIND_MEMBERS.iter().position(|m| m.contains(&i))
}

fn source(name: &str) -> Option<usize> {
    ORIENTATION_SOURCES.iter().position(|n| *n == name)
}

impl Correlation {
    /// The table read and checked: `within_kind` and every `rho` in [−1, 1], sources named
    /// among the 15 orientation sources, no pair of a source with itself or given twice, and
    /// `R` positive semidefinite (else the message names its smallest eigenvalue). Each
    /// message names the key (`correlation.pairs[1].b`, …).
    pub fn from_table(t: &CorrelationTable) -> Result<Self, CorrelationError> {
        Self::check_table(t).map_err(|(key, message)| CorrelationError { key, message })
    }

    fn check_table(t: &CorrelationTable) -> Result<Self, (String, String)> {
        let rho_ok = |r: f64| r.is_finite() && (-1.0..=1.0).contains(&r);
        let within_kind = t.within_kind.unwrap_or(0.0);
        if !rho_ok(within_kind) {
            return Err((
                "correlation.within_kind".into(),
                format!("{within_kind}: a correlation in [-1, 1]"),
            ));
        }
        let mut pairs: Vec<Pair> = Vec::new();
        for (n, p) in t.pairs.iter().flatten().enumerate() {
            let key = |f: &str| format!("correlation.pairs[{n}].{f}");
            let named = |f: &str, s: &str| {
                let i = source(s).ok_or_else(|| {
                    (
                        key(f),
                        format!(
                            "'{s}': not an orientation source ({})",
                            ORIENTATION_SOURCES.join(", ")
                        ),
                    )
                })?;
                // c1_z and c2_z change no number (docs/model.md §14): a pair of them would
                // only enter the semidefiniteness check.
                match kind_of(i) {
                    Some(_) => Ok(i),
                    None => Err((
                        key(f),
                        format!(
                            "'{s}' belongs to no kind: it is a rotation about the joint line, \
                             which changes no pose error"
                        ),
                    )),
                }
            };
            let (a, b) = (named("a", &p.a)?, named("b", &p.b)?);
            if a == b {
                return Err((key("b"), format!("'{}': a source with itself", p.b)));
            }
            if !rho_ok(p.rho) {
                return Err((key("rho"), format!("{}: a correlation in [-1, 1]", p.rho)));
            }
            if pairs
                .iter()
                .any(|q| (q.a, q.b) == (a, b) || (q.a, q.b) == (b, a))
            {
                return Err((key("b"), format!("the pair {}–{} is given twice", p.a, p.b)));
            }
            pairs.push(Pair { a, b, rho: p.rho });
        }
        let c = Self { within_kind, pairs };
        let min = c.min_eigenvalue();
        if min < -1e-10 {
            return Err((
                "correlation".into(),
                format!(
                    "the matrix of the 15 orientation sources is not positive semidefinite \
                     (smallest eigenvalue {min:.6})"
                ),
            ));
        }
        Ok(c)
    }

    /// The table that reads back as this correlation.
    pub fn to_table(&self) -> CorrelationTable {
        CorrelationTable {
            within_kind: Some(self.within_kind),
            pairs: (!self.pairs.is_empty()).then(|| {
                (self.pairs.iter())
                    .map(|p| PairTable {
                        a: ORIENTATION_SOURCES[p.a].to_string(),
                        b: ORIENTATION_SOURCES[p.b].to_string(),
                        rho: p.rho,
                    })
                    .collect()
            }),
        }
    }

    /// The same matrix without the pairs of ρ = 0 (what a document keeps).
    pub fn normalized(&self) -> Self {
        Self {
            within_kind: self.within_kind,
            pairs: self
                .pairs
                .iter()
                .copied()
                .filter(|p| p.rho != 0.0)
                .collect(),
        }
    }

    /// Whether `R = I` (every ρ 0).
    pub fn is_independent(&self) -> bool {
        self.within_kind == 0.0 && self.pairs.iter().all(|p| p.rho == 0.0)
    }

    /// `R` (15 × 15, unit diagonal).
    pub fn matrix(&self) -> [[f64; N_ORIENTATION]; N_ORIENTATION] {
        let mut r = [[0.0; N_ORIENTATION]; N_ORIENTATION];
        for (i, row) in r.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        for (a, b) in shared_pairs() {
            r[a][b] = self.within_kind;
            r[b][a] = self.within_kind;
        }
        for p in &self.pairs {
            r[p.a][p.b] = p.rho;
            r[p.b][p.a] = p.rho;
        }
        r
    }

    /// The smallest eigenvalue of `R`.
    pub fn min_eigenvalue(&self) -> f64 {
        let r = self.matrix();
        let m = nalgebra::DMatrix::from_fn(N_ORIENTATION, N_ORIENTATION, |i, j| r[i][j]);
        (m.symmetric_eigen().eigenvalues.iter()).fold(f64::INFINITY, |a, b| a.min(*b))
    }

    /// Whether a ρ joins sources of two different kinds (then the kind matrices are not
    /// diagonal and the allocation is a genuine cone programme).
    pub fn across_kinds(&self) -> bool {
        self.pairs.iter().any(|p| {
            p.rho != 0.0 && matches!((kind_of(p.a), kind_of(p.b)), (Some(x), Some(y)) if x != y)
        })
    }

    /// The kind matrices at a node from its orientation maps.
    pub fn kind_quads(&self, maps: &OrientationMaps) -> KindQuads {
        let r = self.matrix();
        let o = |i: usize| maps.orientation.column(i);
        let p = |i: usize| maps.position.column(i);
        let mut out = KindQuads::default();
        for (k, mk) in KIND_MEMBERS.iter().enumerate() {
            for (l, ml) in KIND_MEMBERS.iter().enumerate().skip(k) {
                let (mut a, mut f, mut d) = (0.0, 0.0, 0.0);
                for &i in *mk {
                    for &j in *ml {
                        let rho = r[i][j];
                        if rho == 0.0 {
                            continue;
                        }
                        let (oi, oj) = (o(i), o(j));
                        a += rho * (oi[0] * oj[0] + oi[1] * oj[1]);
                        f += rho * oi[2] * oj[2];
                        d += rho * p(i).dot(&p(j));
                    }
                }
                let at = quad_index(k, l);
                out.alpha[at] = a;
                out.phi[at] = f;
                out.r[at] = d;
            }
        }
        out
    }

    /// The JSON every output that uses a correlation echoes:
    /// `{"within_kind", "pairs": [{"a", "b", "rho"}], "min_eigenvalue"}`.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "within_kind": self.within_kind,
            "pairs": self.pairs.iter().map(|p| serde_json::json!({
                "a": ORIENTATION_SOURCES[p.a],
                "b": ORIENTATION_SOURCES[p.b],
                "rho": p.rho,
            })).collect::<Vec<_>>(),
            "min_eigenvalue": self.min_eigenvalue(),
        })
    }

    /// A line for people: "within kinds ρ = 0.6; dld1–dld3 ρ = 0.3".
    pub fn describe(&self) -> String {
        let mut parts = vec![format!("within kinds ρ = {}", self.within_kind)];
        for p in &self.pairs {
            parts.push(format!(
                "{}–{} ρ = {}",
                ORIENTATION_SOURCES[p.a], ORIENTATION_SOURCES[p.b], p.rho
            ));
        }
        parts.join("; ")
    }
}

/// The kind matrices of one node: tilt, spin, position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KindQuads {
    pub alpha: Quad,
    pub phi: Quad,
    pub r: Quad,
}

impl Default for KindQuads {
    fn default() -> Self {
        Self {
            alpha: [0.0; N_QUAD],
            phi: [0.0; N_QUAD],
            r: [0.0; N_QUAD],
        }
    }
}

impl KindQuads {
    /// The diagonals, as the independent rows are held (what a correlation within kinds
    /// alone changes).
    pub fn diagonal(&self) -> crate::analysis::sensitivity::KindRows {
        let d = |q: &Quad| std::array::from_fn(|k| q[quad_index(k, k)]);
        crate::analysis::sensitivity::KindRows {
            alpha: d(&self.alpha),
            phi: d(&self.phi),
            r: d(&self.r),
        }
    }
}

/// The kind names of a [`Quad`] entry, for people.
pub fn quad_entry_name(at: usize) -> String {
    for (k, a) in KINDS.iter().enumerate() {
        for (l, b) in KINDS.iter().enumerate().skip(k) {
            if quad_index(k, l) == at {
                return format!("{a}·{b}");
            }
        }
    }
    String::new()
}
