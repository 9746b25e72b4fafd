//! Correlated orientation sources (docs/model.md §14): the kind matrices against the maps
//! they come from, a hand-derived value at `within_kind = 1`, `R = I` against the
//! independent formulas, Euler shares, the certified optimum under correlation against a
//! dense solve of every row and its KKT conditions (within kinds, and across kinds where it
//! is a genuine cone programme), correlated Monte Carlo draws against the first-order σ and
//! ρ, the positive-semidefinite check, and the Wilson interval's coverage.

use fullcircle_core::analysis::allocation::{Problem, ga, optimum};
use fullcircle_core::analysis::contributions::ContributionGrid;
use fullcircle_core::analysis::correlation::{
    self, Correlation, CorrelationTable, Pair, PairTable, quad_index, quad_value,
};
use fullcircle_core::analysis::distributions::{Distribution, wilson_95};
use fullcircle_core::analysis::montecarlo;
use fullcircle_core::analysis::sensitivity::{KindGrid, KindRows, N_KINDS, PoseField};
use fullcircle_core::analysis::workspace::{DEFAULT_GRID, GridSize, TaskGrid};
use fullcircle_core::design::Design;
use fullcircle_core::error_model::exact;
use fullcircle_core::error_model::sources::KINDS;

fn within(rho: f64) -> Correlation {
    Correlation {
        within_kind: rho,
        pairs: Vec::new(),
    }
}

/// A correlation across kinds: dld1–dld3 and c1_r–c3_r, with matched pairs within kinds.
fn across() -> Correlation {
    Correlation {
        within_kind: 0.5,
        pairs: vec![
            Pair {
                a: 0,
                b: 10,
                rho: 0.4,
            },
            Pair {
                a: 2,
                b: 12,
                rho: -0.3,
            },
        ],
    }
}

#[test]
fn at_rho_one_a_kinds_two_sources_add_the_hand_derived_term() {
    let d = Design::default();
    // A node of the 3×3 grid below (ρ 300…650, z 0…200), so the map is checked there too.
    let (rho, z) = (475.0, 100.0);
    let maps = TaskGrid::orientation_maps(&d, rho, z).unwrap();
    let j = &maps.orientation;
    let sigma = [0.7, 1.1, 1.3, 0.9, 0.4, 2.0, 0.8, 1.7, 1.2];
    let q = within(1.0).kind_quads(&maps);
    // By hand: the independent terms of every kind, and for each shared kind k with
    // sources 1, 2 the term s_k² ((J[r,1] + J[r,2])² + (J[t,1] + J[t,2])²) instead of
    // s_k² (J[r,1]² + J[t,1]² + J[r,2]² + J[t,2]²).
    let mut by_hand = 0.0;
    for (k, members) in fullcircle_core::error_model::sources::KIND_MEMBERS
        .iter()
        .enumerate()
    {
        let s2 = sigma[k] * sigma[k];
        match members {
            [a, b] => {
                let r = j[(0, *a)] + j[(0, *b)];
                let t = j[(1, *a)] + j[(1, *b)];
                by_hand += s2 * (r * r + t * t);
            }
            [a] => by_hand += s2 * (j[(0, *a)].powi(2) + j[(1, *a)].powi(2)),
            _ => unreachable!(),
        }
    }
    let v = quad_value(&q.alpha, &sigma);
    assert!((v - by_hand).abs() <= 1e-12 * by_hand, "{v} vs {by_hand}");
    // And the map through the grid's field at that node.
    let grid = KindGrid::compute_with(&d, GridSize { nr: 3, nz: 3 }, &within(1.0));
    let f = grid.field(PoseField::Alpha, &sigma);
    let node = (0..9)
        .find(|k| {
            let (r, zz) = grid.grid.point(*k);
            (r - rho).abs() < 1e-9 && (zz - z).abs() < 1e-9
        })
        .map(|k| f[k]);
    let s = node
        .flatten()
        .expect("the node is on the grid and reachable");
    assert!((s * s - by_hand).abs() <= 1e-12 * by_hand);
}

#[test]
fn the_identity_gives_the_independent_rows_and_shares() {
    let d = Design::default();
    // Every ρ zero, though a pair is named: R = I.
    let zero = Correlation {
        within_kind: 0.0,
        pairs: vec![Pair {
            a: 0,
            b: 10,
            rho: 0.0,
        }],
    };
    assert!(zero.is_independent());
    assert_eq!(zero.min_eigenvalue(), 1.0);
    let maps = TaskGrid::orientation_maps(&d, 500.0, 80.0).unwrap();
    let q = zero.kind_quads(&maps);
    let rows = KindRows::of(&maps);
    let diag = q.diagonal();
    for k in 0..N_KINDS {
        assert!((diag.alpha[k] - rows.alpha[k]).abs() <= 1e-15 * rows.alpha[k].max(1e-300));
        assert!((diag.phi[k] - rows.phi[k]).abs() <= 1e-15 * rows.phi[k].max(1e-300));
        for l in k + 1..N_KINDS {
            assert_eq!(q.alpha[quad_index(k, l)], 0.0);
        }
    }
    // Euler shares at R = I are the independent shares, and sum to 1 under any R.
    let sigma = optimum::default_sigma(&d).unwrap();
    let e = correlation::euler_shares(&q.alpha, &sigma);
    let total: f64 = (0..N_KINDS)
        .map(|k| rows.alpha[k] * sigma[k] * sigma[k])
        .sum();
    for k in 0..N_KINDS {
        let independent = rows.alpha[k] * sigma[k] * sigma[k] / total;
        assert!((e[k] - independent).abs() < 1e-14, "{}", KINDS[k]);
    }
    for c in [within(0.6), within(-0.4), across()] {
        let q = c.kind_quads(&maps);
        for b in [&q.alpha, &q.phi] {
            let s: f64 = correlation::euler_shares(b, &sigma).iter().sum();
            assert!((s - 1.0).abs() < 1e-12, "{s}");
        }
    }
    // The grid-wide contributions: the same numbers with the identity.
    let size = GridSize { nr: 15, nz: 9 };
    let a = ContributionGrid::compute(&d, size)
        .evaluate(&sigma, 1.0)
        .unwrap();
    let b = ContributionGrid::compute_with(&d, size, &zero)
        .evaluate(&sigma, 1.0)
        .unwrap();
    assert_eq!(a, b);
    let c = ContributionGrid::compute_with(&d, size, &across())
        .evaluate(&sigma, 1.0)
        .unwrap();
    assert!((c.alpha.at_worst.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!((c.alpha.mean.iter().sum::<f64>() - 1.0).abs() < 1e-12);
}

/// KKT of an optimum in `x = σ²`: `−s_k/x_k² + Σ_p μ_p (B_p σ)_k / σ_k + λ_k = 0`, with the
/// multipliers it reports, complementary slackness, feasibility; `B_p` from the problem's
/// rows (their kind matrices across kinds).
fn check_kkt(p: &Problem, o: &optimum::Optimum) {
    let e = &o.evaluation;
    assert!(e.feasible, "{e:?}");
    assert!(o.duality_gap <= 1e-6 * e.cost, "gap {}", o.duality_gap);
    let sigma = e.sigma;
    let mut grad: [f64; N_KINDS] = std::array::from_fn(|k| -p.cost_weights[k] / sigma[k].powi(4));
    let mut scale = grad.map(f64::abs);
    for (c, lambda, slack) in &o.multipliers {
        assert!(*lambda >= 0.0);
        assert!(
            lambda * slack <= 1e-5 * e.cost,
            "{c:?}: λ {lambda}, slack {slack}"
        );
        let d: [f64; N_KINDS] = match (c, &p.quads) {
            (optimum::Constraint::Upper(k), _) => {
                std::array::from_fn(|j| if j == *k { 1.0 } else { 0.0 })
            }
            (optimum::Constraint::Alpha(i), Some((qa, _))) => {
                let b = correlation::quad_times(&qa.rows()[*i], &sigma);
                std::array::from_fn(|k| b[k] / sigma[k])
            }
            (optimum::Constraint::Phi(i), Some((_, qp))) => {
                let b = correlation::quad_times(&qp.rows()[*i], &sigma);
                std::array::from_fn(|k| b[k] / sigma[k])
            }
            (optimum::Constraint::Alpha(i), None) => p.alpha_rows()[*i],
            (optimum::Constraint::Phi(i), None) => p.phi_rows()[*i],
        };
        for k in 0..N_KINDS {
            grad[k] += lambda * d[k];
            scale[k] += (lambda * d[k]).abs();
        }
    }
    let overall = scale.iter().fold(0.0f64, |m, v| m.max(*v));
    for k in 0..N_KINDS {
        assert!(
            grad[k].abs() <= 1e-5 * overall,
            "stationarity of {}: {} (scale {overall})",
            KINDS[k],
            grad[k]
        );
    }
    assert!(o.max_violation <= 1e-8, "{}", o.max_violation);
}

#[test]
fn the_certified_optimum_under_correlation_is_certified_and_equals_a_dense_solve() {
    let d = Design::default();
    let size = GridSize { nr: 36, nz: 21 };
    let independent = optimum::solve(&Problem::compute(&d, size)).unwrap();
    let cancelling = Correlation {
        within_kind: 0.0,
        pairs: vec![
            Pair {
                a: 0,
                b: 10,
                rho: -0.8,
            },
            Pair {
                a: 1,
                b: 11,
                rho: 0.7,
            },
        ],
    };
    for (name, c) in [
        ("within kinds", within(0.6)),
        ("across kinds", across()),
        ("cancelling across kinds", cancelling),
    ] {
        let p = Problem::compute_with(&d, size, &c);
        assert_eq!(p.quads.is_some(), c.across_kinds(), "{name}");
        let o = optimum::solve(&p).unwrap();
        check_kkt(&p, &o);
        // The same programme on every row at once.
        let all_a: Vec<usize> = (0..p.alpha_rows().len()).collect();
        let all_p: Vec<usize> = (0..p.phi_rows().len()).collect();
        let dense = optimum::solve_from(&p, &all_a, &all_p).unwrap();
        assert_eq!(dense.rounds, 1);
        let rel = (o.evaluation.cost - dense.evaluation.cost).abs() / dense.evaluation.cost;
        assert!(
            rel < 1e-6,
            "{name}: {} vs {}",
            o.evaluation.cost,
            dense.evaluation.cost
        );
        for (k, kind) in KINDS.iter().enumerate() {
            let (a, b) = (o.evaluation.sigma[k], dense.evaluation.sigma[k]);
            assert!((a - b).abs() <= 1e-4 * b, "{name} {kind}: {a} vs {b}");
        }
        // The correlation changes the optimum.
        assert!(
            (o.evaluation.cost - independent.evaluation.cost).abs()
                > 1e-3 * independent.evaluation.cost,
            "{name}"
        );
        // The maps' maximum at the optimum equals the bound it is held to (or less).
        let kinds = KindGrid::compute_with(&d, size, &c);
        let max_a = kinds.max(PoseField::Alpha, &o.evaluation.sigma);
        assert!(max_a <= p.sigma_alpha_max * (1.0 + 1e-8), "{max_a}");
        assert!((max_a - o.evaluation.max_sigma_alpha).abs() < 1e-9 * max_a);
        // The GA evaluates with the same constraints: never cheaper than the optimum.
        let r = ga::run(
            &p,
            &ga::GaSettings {
                generations: 60,
                ..Default::default()
            },
            &mut |_| {},
            &Default::default(),
        )
        .unwrap();
        if r.best.feasible {
            assert!(r.best.cost >= o.evaluation.cost * (1.0 - 1e-9), "{name}");
        }
    }
}

#[test]
fn the_design_gradient_under_correlation_matches_finite_differences() {
    use fullcircle_core::analysis::design_opt::{self, DIMENSIONS};
    let d = Design::default();
    let size = GridSize { nr: 36, nz: 21 };
    let c = across();
    let p = Problem::compute_with(&d, size, &c);
    let o = optimum::solve(&p).unwrap();
    let g = design_opt::design_gradient(&d, &p, &o);
    // One dimension by central differences of the re-solved optimum.
    let j = 1;
    let v = design_opt::get(&d, DIMENSIONS[j]).unwrap();
    let h = 1e-3 * v;
    let cost = |x: f64| {
        let mut e = d.clone();
        design_opt::set(&mut e, DIMENSIONS[j], x);
        optimum::solve(&Problem::compute_with(&e, size, &c))
            .unwrap()
            .evaluation
            .cost
    };
    let fd = (cost(v + h) - cost(v - h)) / (2.0 * h);
    assert!(
        (g[j] - fd).abs() <= 0.02 * fd.abs().max(1e-9),
        "{}: envelope {} vs differences {fd}",
        DIMENSIONS[j],
        g[j]
    );
}

#[test]
fn correlated_monte_carlo_matches_the_first_order_sigma_and_the_correlation() {
    let d = Design::default();
    let c = within(0.6);
    let sigma = optimum::default_sigma(&d).unwrap();
    let factor = montecarlo::correlation_factor(&c);
    let normal = [Distribution::Normal; N_KINDS];
    // The sample correlation of two drawn sources of one kind (dld1, dld2 as strut
    // lengths ±Δld/2) within 0.02 of ρ, over 20,000 draws.
    let n = 20_000;
    let (mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for s in 0..n {
        let e =
            montecarlo::sample_errors_correlated(&sigma, &normal, &[0.0; N_KINDS], &factor, 3, s);
        let o = e.orientation_sources();
        let (x, y) = (o[0], o[5]);
        sx += x;
        sy += y;
        sxx += x * x;
        syy += y * y;
        sxy += x * y;
    }
    let nf = n as f64;
    let cov = sxy / nf - sx * sy / (nf * nf);
    let r = cov / ((sxx / nf - (sx / nf).powi(2)) * (syy / nf - (sy / nf).powi(2))).sqrt();
    assert!((r - 0.6).abs() < 0.02, "sample ρ {r}");
    // The copula keeps a distribution's σ and (near enough) the correlation.
    let uniform = [Distribution::Uniform; N_KINDS];
    let (mut su, mut suu) = (0.0, 0.0);
    for s in 0..n {
        let e =
            montecarlo::sample_errors_correlated(&sigma, &uniform, &[0.0; N_KINDS], &factor, 4, s);
        let x = e.orientation_sources()[0];
        su += x;
        suu += x * x;
    }
    let sd = (suu / nf - (su / nf).powi(2)).sqrt();
    assert!(
        (sd - sigma[0]).abs() < 0.03 * sigma[0],
        "{sd} vs {}",
        sigma[0]
    );
    // The empirical σ(δα), σ(δφ) of the exact model at every node of a 15×9 grid within
    // the sampling error of the first-order correlated σ (3/√(2N) relative, and the
    // model's small nonlinearity).
    let size = GridSize { nr: 15, nz: 9 };
    let kinds = KindGrid::compute_with(&d, size, &c);
    let fa = kinds.field(PoseField::Alpha, &sigma);
    let fp = kinds.field(PoseField::Phi, &sigma);
    let samples = 1500;
    let draws: Vec<_> = (0..samples)
        .map(|s| {
            montecarlo::sample_errors_correlated(&sigma, &normal, &[0.0; N_KINDS], &factor, 0, s)
        })
        .collect();
    let tol = 3.0 / (2.0 * samples as f64).sqrt() + 0.01;
    let grid = TaskGrid::new(&d, size);
    let mut checked = 0;
    for k in 0..size.nodes() {
        let (Some(a), Some(p)) = (fa[k], fp[k]) else {
            continue;
        };
        let (rho, z) = grid.point(k);
        let config = TaskGrid::configuration(&d, rho, z).unwrap();
        let (mut sa, mut sp) = (0.0, 0.0);
        for e in &draws {
            let t = exact::solve(&d, &config, e).unwrap().theta_urad;
            sa += t.x * t.x + t.y * t.y;
            sp += t.z * t.z;
        }
        let (ea, ep) = ((sa / samples as f64).sqrt(), (sp / samples as f64).sqrt());
        assert!((ea / a - 1.0).abs() < tol, "node {k}: σ(δα) {ea} vs {a}");
        assert!((ep / p - 1.0).abs() < tol, "node {k}: σ(δφ) {ep} vs {p}");
        checked += 1;
    }
    assert!(checked > 100, "{checked} nodes");
    // And through the run: the worst node's yield with its interval.
    let settings = montecarlo::MonteCarloSettings {
        samples: 400,
        grid: GridSize { nr: 9, nz: 5 },
        correlation: c.clone(),
        ..Default::default()
    };
    let r = montecarlo::run(&d, &sigma, &settings, &|_| {}, &Default::default()).unwrap();
    let [lo, hi] = r.yield_worst_ci95;
    assert!(
        lo <= r.yield_worst && r.yield_worst <= hi,
        "{lo} {} {hi}",
        r.yield_worst
    );
    assert!(
        (r.predicted_max_sigma_alpha
            - KindGrid::compute_with(&d, settings.grid, &c).max(PoseField::Alpha, &sigma))
        .abs()
            < 1e-12
    );
}

#[test]
fn a_correlation_that_is_not_positive_semidefinite_is_refused_with_its_eigenvalue() {
    let t = CorrelationTable {
        within_kind: Some(0.9),
        pairs: Some(vec![
            PairTable {
                a: "dld1".into(),
                b: "dg1".into(),
                rho: 0.9,
            },
            PairTable {
                a: "dld2".into(),
                b: "dg1".into(),
                rho: -0.9,
            },
        ]),
    };
    let e = Correlation::from_table(&t).unwrap_err();
    assert_eq!(e.key, "correlation");
    let c = Correlation {
        within_kind: 0.9,
        pairs: vec![
            Pair {
                a: 0,
                b: 1,
                rho: 0.9,
            },
            Pair {
                a: 5,
                b: 1,
                rho: -0.9,
            },
        ],
    };
    let min = c.min_eigenvalue();
    assert!(min < 0.0);
    assert!(e.message.contains(&format!("{min:.6}")), "{e}");
    // Other bad tables name their key.
    let bad = |t: CorrelationTable| Correlation::from_table(&t).unwrap_err().key;
    assert_eq!(
        bad(CorrelationTable {
            within_kind: Some(1.5),
            pairs: None
        }),
        "correlation.within_kind"
    );
    let pair = |a: &str, b: &str, rho: f64| CorrelationTable {
        within_kind: None,
        pairs: Some(vec![PairTable {
            a: a.into(),
            b: b.into(),
            rho,
        }]),
    };
    assert_eq!(bad(pair("dld9", "dg1", 0.1)), "correlation.pairs[0].a");
    assert_eq!(bad(pair("dld1", "dld1", 0.1)), "correlation.pairs[0].b");
    assert_eq!(bad(pair("dld1", "dg1", -2.0)), "correlation.pairs[0].rho");
    // A good one reads back through its table.
    let good = Correlation::from_table(&across().to_table()).unwrap();
    assert_eq!(good, across());
}

#[test]
fn the_wilson_interval_covers_the_true_yield_about_95_percent_of_the_time() {
    use rand::{Rng, SeedableRng};
    // A constructed case: each sample is good with probability 0.996, 2000 samples.
    let (p, n) = (0.996, 2000);
    let mut covered = 0;
    for seed in 0..200 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let good = (0..n).filter(|_| rng.random::<f64>() < p).count();
        let [lo, hi] = wilson_95(good, n);
        if lo <= p && p <= hi {
            covered += 1;
        }
    }
    assert!((180..=199).contains(&covered), "{covered} of 200");
    assert_eq!(wilson_95(0, 0), [0.0, 1.0]);
    let [lo, hi] = wilson_95(1992, 2000);
    assert!(lo < 0.996 && hi > 0.996 && hi - lo < 0.01);
}

#[test]
fn the_default_tolerance_set_follows_a_review_correlation() {
    let d = Design::default();
    let p = Problem::compute_with(&d, DEFAULT_GRID, &within(0.6));
    let o = optimum::solve(&p).unwrap();
    let mut r = fullcircle_core::review::Review {
        correlation: within(0.6),
        ..Default::default()
    };
    let resolved = r
        .resolve(&fullcircle_core::review::Overrides::default())
        .unwrap();
    assert_eq!(resolved.sigma, o.evaluation.sigma);
    r.correlation = Correlation::default();
    let plain = r
        .resolve(&fullcircle_core::review::Overrides::default())
        .unwrap();
    assert_eq!(plain.sigma, optimum::default_sigma(&d).unwrap());
}

#[test]
fn measured_parts_are_drawn_with_replacement_and_bad_files_name_the_line() {
    use fullcircle_core::analysis::distributions::{PartsSample, parse_parts};
    // Bad files: text, one row, no header.
    let e = parse_parts("deviation\n0.5\nabc\n").unwrap_err();
    assert!(e.contains("line 3") && e.contains("'abc'"), "{e}");
    let e = parse_parts("deviation\n0.5\n").unwrap_err();
    assert!(e.contains("1 measured part"), "{e}");
    let e = parse_parts("0.5\n0.7\n").unwrap_err();
    assert!(e.contains("line 1") && e.contains("deviation"), "{e}");
    assert_eq!(
        parse_parts("# a batch\ndeviation\n1.5\n-0.5\n\n2.0\n").unwrap(),
        [1.5, -0.5, 2.0]
    );
    // Drawn with replacement: only the file's values, each of them, about equally often.
    let parts = PartsSample {
        file: "p.csv".into(),
        path: "p.csv".into(),
        values: std::sync::Arc::new(vec![1.0, 3.0]),
    };
    assert_eq!(parts.mean(), 2.0);
    assert!((parts.sigma() - 2f64.sqrt()).abs() < 1e-15);
    let mut by_kind: [Option<PartsSample>; N_KINDS] = Default::default();
    by_kind[4] = Some(parts.clone());
    let sigma = [1.0; N_KINDS];
    let normal = [Distribution::Normal; N_KINDS];
    let mut threes = 0;
    for s in 0..2000 {
        let e = montecarlo::sample_errors_parts(&sigma, &normal, &[0.0; N_KINDS], &by_kind, 1, s);
        // dld3 as strut lengths ±Δld/2.
        let dld3 = e.orientation_sources()[10];
        assert!(dld3 == 1.0 || dld3 == 3.0, "{dld3}");
        threes += (dld3 == 3.0) as usize;
    }
    assert!((900..1100).contains(&threes), "{threes}");
    // The other kinds draw exactly as without parts.
    for s in 0..50 {
        let a = montecarlo::sample_errors_parts(&sigma, &normal, &[0.0; N_KINDS], &by_kind, 1, s);
        let b = montecarlo::sample_errors_with(&sigma, &normal, &[0.0; N_KINDS], 1, s);
        let (a, b) = (a.orientation_sources(), b.orientation_sources());
        // Every source but dld3 (index 10), before it and after it.
        for i in (0..15).filter(|i| *i != 10) {
            assert_eq!(a[i], b[i], "sample {s}, source {i}");
        }
    }
    // Through the copula: still only the file's values.
    let mut sorted: [Option<Vec<f64>>; N_KINDS] = Default::default();
    sorted[4] = Some(vec![1.0, 3.0]);
    let f = montecarlo::correlation_factor(&within(0.5));
    for s in 0..200 {
        let e = montecarlo::sample_errors_correlated_parts(
            &sigma,
            &normal,
            &[0.0; N_KINDS],
            &sorted,
            &f,
            2,
            s,
        );
        let v = e.orientation_sources()[10];
        assert!(v == 1.0 || v == 3.0);
    }
}

#[test]
fn a_pair_naming_c1_z_or_c2_z_is_refused_as_belonging_to_no_kind() {
    for (a, b, field) in [("c1_z", "dld1", "a"), ("dg2", "c2_z", "b")] {
        let t = CorrelationTable {
            within_kind: None,
            pairs: Some(vec![PairTable {
                a: a.into(),
                b: b.into(),
                rho: 0.5,
            }]),
        };
        let e = Correlation::from_table(&t).unwrap_err();
        assert_eq!(e.key, format!("correlation.pairs[0].{field}"));
        assert!(e.message.contains("belongs to no kind"), "{}", e.message);
    }
    // The sources of a kind pair as before.
    let t = CorrelationTable {
        within_kind: None,
        pairs: Some(vec![PairTable {
            a: "c1_t".into(),
            b: "dld2".into(),
            rho: 0.5,
        }]),
    };
    assert!(Correlation::from_table(&t).is_ok());
}
