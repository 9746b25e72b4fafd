//! Constraint rows under a tree of envelopes, for exact maxima in sub-linear time.
//!
//! The allocation's constraints are `max_p M_p · x ≤ b²` over every grid node `p`
//! (docs/model.md §7). Rows of neighbouring nodes are alike, so the rows (kept in grid order)
//! are grouped 16 at a time, each group under its componentwise maximum (its *envelope*),
//! the envelopes again 16 at a time, and so on up to at most 16 at the top. For `x ≥ 0` an
//! envelope's value bounds every row below it, so a best-first descent that skips every
//! subtree whose bound cannot beat the best row found so far is exact, and on smooth fields
//! visits a few hundred rows of a million. (IEEE rounding is monotone, so the bound holds in
//! floating point too.)

use crate::analysis::sensitivity::N_KINDS;

/// Children per tree node.
const FAN: usize = 16;

/// One row of squared sensitivities per kind.
pub type Row = [f64; N_KINDS];

/// Rows with their envelope tree: rows of `N` entries (the nine kinds' squared
/// sensitivities, or under a correlation the 45 entries of a kind matrix against the
/// products `σ_k σ_l`); the bounds hold for `x ≥ 0` whatever the rows' signs, as the
/// envelope starts from 0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RowSet<const N: usize = N_KINDS> {
    rows: Vec<[f64; N]>,
    /// `levels[0]` envelopes chunks of `FAN` rows, `levels[l + 1]` chunks of `levels[l]`;
    /// the last level has at most `FAN` entries.
    levels: Vec<Vec<[f64; N]>>,
}

fn dot<const N: usize>(r: &[f64; N], x: &[f64; N]) -> f64 {
    r.iter().zip(x).map(|(a, b)| a * b).sum()
}

fn envelope<const N: usize>(rows: &[[f64; N]]) -> [f64; N] {
    let mut e = [0.0f64; N];
    for r in rows {
        for (a, b) in e.iter_mut().zip(r) {
            *a = a.max(*b);
        }
    }
    e
}

impl<const N: usize> RowSet<N> {
    /// Builds the tree over `rows` (in grid order).
    pub fn new(rows: Vec<[f64; N]>) -> Self {
        let mut levels: Vec<Vec<[f64; N]>> = Vec::new();
        let mut len = rows.len();
        while len > FAN {
            let below: &[[f64; N]] = levels.last().map_or(&rows, |l| l);
            let next: Vec<[f64; N]> = below.chunks(FAN).map(envelope).collect();
            len = next.len();
            levels.push(next);
        }
        Self { rows, levels }
    }

    /// The rows, in grid order.
    pub fn rows(&self) -> &[[f64; N]] {
        &self.rows
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The componentwise maximum of every row and 0 (zeros when empty).
    pub fn envelope(&self) -> [f64; N] {
        envelope(self.levels.last().map_or(&self.rows, |l| l))
    }

    /// Bytes held (rows and envelopes).
    pub fn memory_bytes(&self) -> usize {
        let n: usize = self.rows.len() + self.levels.iter().map(Vec::len).sum::<usize>();
        n * std::mem::size_of::<[f64; N]>()
    }

    /// Entries at depth `d` (0: the rows).
    fn depth(&self, d: usize) -> &[[f64; N]] {
        if d == 0 {
            &self.rows
        } else {
            &self.levels[d - 1]
        }
    }

    /// Best-first descent below the entries `range` at depth `d`: every row whose value
    /// may exceed `floor()` is visited (`visit(index, value)`); subtrees whose bound is at
    /// most `floor()` are skipped.
    fn descend(
        &self,
        d: usize,
        range: std::ops::Range<usize>,
        x: &[f64; N],
        floor: &mut dyn FnMut() -> f64,
        visit: &mut dyn FnMut(usize, f64),
    ) {
        let items = self.depth(d);
        if d == 0 {
            for i in range {
                let v = dot(&items[i], x);
                if v > floor() {
                    visit(i, v);
                }
            }
            return;
        }
        let mut bounds = [(0.0f64, 0usize); FAN];
        let n = range.len();
        for (slot, i) in bounds.iter_mut().zip(range) {
            *slot = (dot(&items[i], x), i);
        }
        let bounds = &mut bounds[..n];
        bounds.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
        let below = self.depth(d - 1).len();
        for &(ub, i) in bounds.iter() {
            if ub <= floor() {
                break;
            }
            let start = i * FAN;
            self.descend(d - 1, start..(start + FAN).min(below), x, floor, visit);
        }
    }

    fn top(&self) -> (usize, std::ops::Range<usize>) {
        let d = self.levels.len();
        (d, 0..self.depth(d).len())
    }

    /// `max_p M_p · x` and its row (`None` for no rows), exactly, for `x ≥ 0`.
    pub fn argmax(&self, x: &[f64; N]) -> Option<(usize, f64)> {
        let best = std::cell::Cell::new((usize::MAX, f64::NEG_INFINITY));
        let (d, range) = self.top();
        self.descend(d, range, x, &mut || best.get().1, &mut |i, v| {
            best.set((i, v))
        });
        let (i, v) = best.get();
        (i != usize::MAX).then_some((i, v))
    }

    /// `max_p M_p · x` (0 for no rows).
    pub fn max_dot(&self, x: &[f64; N]) -> f64 {
        self.argmax(x).map_or(0.0, |(_, v)| v.max(0.0))
    }

    /// Every row with `M_p · x > threshold`, as `(index, value)` in grid order.
    pub fn above(&self, x: &[f64; N], threshold: f64) -> Vec<(usize, f64)> {
        let mut out = Vec::new();
        let (d, range) = self.top();
        self.descend(d, range, x, &mut || threshold, &mut |i, v| out.push((i, v)));
        out.sort_unstable_by_key(|(i, _)| *i);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn maxima_and_thresholds_agree_with_a_full_scan() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for n in [0usize, 1, 5, 16, 17, 255, 256, 257, 5000] {
            // A smooth field with noise, as grid rows are.
            let rows: Vec<Row> = (0..n)
                .map(|p| {
                    std::array::from_fn(|k| {
                        let t = p as f64 / 97.0 + k as f64;
                        (t.sin() + 1.2) * (1.0 + 0.1 * rng.random::<f64>())
                    })
                })
                .collect();
            let set: RowSet = RowSet::new(rows.clone());
            for _ in 0..20 {
                let x: Row = std::array::from_fn(|_| rng.random::<f64>());
                let full = rows
                    .iter()
                    .enumerate()
                    .map(|(i, r)| (i, dot(r, &x)))
                    .max_by(|a, b| a.1.total_cmp(&b.1));
                assert_eq!(set.argmax(&x), full, "n = {n}");
                let t = full.map_or(0.0, |(_, v)| 0.97 * v);
                let want: Vec<(usize, f64)> = rows
                    .iter()
                    .enumerate()
                    .map(|(i, r)| (i, dot(r, &x)))
                    .filter(|(_, v)| *v > t)
                    .collect();
                assert_eq!(set.above(&x, t), want, "n = {n}");
            }
            let env = set.envelope();
            for k in 0..N_KINDS {
                let m = rows.iter().map(|r| r[k]).fold(0.0f64, f64::max);
                assert_eq!(env[k], m);
            }
        }
    }
}
