//! Optimal pairing of measured struts of one type (docs/model.md §16): choose `P` disjoint
//! pairs minimising `max |Δld|` or `Σ Δld²`. Some optimum of either pairs only neighbours
//! in sorted order, so `max` is a threshold search over the neighbour gaps and `rss` a
//! dynamic programme over (strut, pairs made); both are exact.

/// What the pairing minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Objective {
    /// The largest `|Δld|` of the chosen pairs.
    Max,
    /// The sum of `Δld²` over the chosen pairs (the default).
    #[default]
    Rss,
}

impl Objective {
    pub fn name(self) -> &'static str {
        match self {
            Objective::Max => "max",
            Objective::Rss => "rss",
        }
    }

    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "max" => Some(Objective::Max),
            "rss" => Some(Objective::Rss),
            _ => None,
        }
    }

    /// The objective of a set of pair differences: the largest `|Δ|` (µm) or `Σ Δ²` (µm²).
    pub fn value(self, differences: impl Iterator<Item = f64>) -> f64 {
        match self {
            Objective::Max => differences.fold(0.0, |m, d| m.max(d.abs())),
            Objective::Rss => differences.map(|d| d * d).sum(),
        }
    }
}

/// A pairing of values: each pair `[i, j]` indexes the values given, `values[i] ≤
/// values[j]`, pairs in ascending order of their values; `value` is the objective.
#[derive(Debug, Clone, PartialEq)]
pub struct Pairing {
    pub pairs: Vec<[usize; 2]>,
    pub value: f64,
}

/// The order of `values` ascending, ties by index (so equal inputs give equal pairings).
pub fn sorted_order(values: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|a, b| values[*a].total_cmp(&values[*b]).then(a.cmp(b)));
    order
}

/// The `p` pairs of `values` that minimise `objective`, exactly; `None` when `p` pairs
/// cannot be made (`2p > n`). For `max`, the pairs also minimise `Σ Δld²` among those
/// reaching the smallest largest difference.
pub fn pair(values: &[f64], p: usize, objective: Objective) -> Option<Pairing> {
    if 2 * p > values.len() {
        return None;
    }
    let order = sorted_order(values);
    let s: Vec<f64> = order.iter().map(|&i| values[i]).collect();
    let limit = match objective {
        Objective::Rss => f64::INFINITY,
        Objective::Max => max_threshold(&s, p),
    };
    let chosen = neighbour_dp(&s, p, limit)?;
    let pairs: Vec<[usize; 2]> = chosen.iter().map(|&k| [order[k], order[k + 1]]).collect();
    let value = objective.value(chosen.iter().map(|&k| s[k + 1] - s[k]));
    Some(Pairing { pairs, value })
}

/// The smallest neighbour gap `t` of sorted `s` for which a left-to-right scan taking every
/// neighbour couple within `t` finds at least `p` pairs (binary search over the gaps; the
/// scan's count is monotone in `t`, and it is the most pairs any choice within `t` makes).
fn max_threshold(s: &[f64], p: usize) -> f64 {
    if p == 0 {
        return 0.0;
    }
    let count = |t: f64| {
        let (mut k, mut n) = (0, 0);
        while k + 1 < s.len() {
            if s[k + 1] - s[k] <= t {
                n += 1;
                k += 2;
            } else {
                k += 1;
            }
        }
        n
    };
    let mut gaps: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
    gaps.sort_by(f64::total_cmp);
    gaps.dedup();
    let (mut lo, mut hi) = (0, gaps.len() - 1);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if count(gaps[mid]) >= p {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    gaps[lo]
}

/// `f(k, m) = min(f(k−1, m), f(k−2, m−1) + (s_k − s_k−1)²)` over sorted `s` with couples
/// of gap above `limit` forbidden: the first strut of each chosen neighbour couple (in
/// sorted positions, ascending), or `None` when `p` couples within `limit` do not exist.
/// O(n·p) time on three rows of costs, and one bit per (strut, pairs) to read the choice
/// back.
fn neighbour_dp(s: &[f64], p: usize, limit: f64) -> Option<Vec<usize>> {
    let n = s.len();
    let width = p + 1;
    let inf = f64::INFINITY;
    // Rows k−2, k−1, k of f over m = 0..=p.
    let mut f2 = vec![inf; width];
    let mut f1 = vec![inf; width];
    f2[0] = 0.0;
    f1[0] = 0.0;
    let mut took = vec![0u64; (n * width).div_ceil(64)];
    let bit = |k: usize, m: usize| k * width + m;
    let mut cur = vec![inf; width];
    for k in 2..=n {
        let gap = s[k - 1] - s[k - 2];
        let cost = gap * gap;
        let allowed = gap <= limit;
        cur[0] = 0.0;
        for m in 1..width {
            let skip = f1[m];
            let take = if allowed { f2[m - 1] + cost } else { inf };
            if take < skip {
                cur[m] = take;
                let b = bit(k - 1, m);
                took[b / 64] |= 1 << (b % 64);
            } else {
                cur[m] = skip;
            }
        }
        std::mem::swap(&mut f2, &mut f1);
        std::mem::swap(&mut f1, &mut cur);
    }
    if p > 0 && (n < 2 || !f1[p].is_finite()) {
        return None;
    }
    let (mut k, mut m) = (n, p);
    let mut out = Vec::with_capacity(p);
    while m > 0 && k >= 2 {
        let b = bit(k - 1, m);
        if took[b / 64] >> (b % 64) & 1 == 1 {
            out.push(k - 2);
            k -= 2;
            m -= 1;
        } else {
            k -= 1;
        }
    }
    if m > 0 {
        return None;
    }
    out.reverse();
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbours_of_a_small_set() {
        let v = [0.0, 10.0, 1.0, 11.0, 5.0];
        let r = pair(&v, 2, Objective::Rss).unwrap();
        assert_eq!(r.pairs, vec![[0, 2], [1, 3]]);
        assert_eq!(r.value, 2.0);
        let m = pair(&v, 2, Objective::Max).unwrap();
        assert_eq!(m.value, 1.0);
        assert!(pair(&v, 3, Objective::Rss).is_none());
        assert!(pair(&v, 0, Objective::Max).unwrap().pairs.is_empty());
    }
}
