//! Sensitivity indices, the allocation (GA against the certified optimum, KKT), and the
//! Monte Carlo check.

// Kinds index several parallel arrays (σ, weights, names); a range loop reads best.
#![allow(clippy::needless_range_loop)]

use fullcircle_core::analysis::allocation::{self, Problem, ga, optimum};
use fullcircle_core::analysis::montecarlo::{self, MonteCarloSettings};
use fullcircle_core::analysis::sensitivity::{GlobalIndices, KindGrid, N_KINDS, PoseField};
use fullcircle_core::analysis::workspace::{DEFAULT_GRID, GridSize};
use fullcircle_core::design::Design;
use fullcircle_core::error_model::ErrorMaps;
use fullcircle_core::error_model::sources::{self, KINDS, N_POSITION};
use fullcircle_core::kinematics::{self, Pose};
use std::sync::atomic::{AtomicBool, Ordering};

fn default_problem() -> Problem {
    let d = Design::default();
    Problem::new(&d, &KindGrid::compute(&d, DEFAULT_GRID))
}

/// The slow, obvious recomputation: loop over the grid, build the maps, take norms by hand.
#[test]
fn global_indices_equal_a_direct_recomputation() {
    let d = Design::default();
    let size = GridSize::new(13, 7).unwrap();
    let g = GlobalIndices::compute(&d, size);
    let mut sum_a = [0.0; 48];
    let mut sum_p = [0.0; 48];
    let mut sum_r = [0.0; 48];
    let mut count = 0;
    for i in 0..13 {
        for j in 0..7 {
            let rho = d.task.rho_min + (d.task.rho_max - d.task.rho_min) * i as f64 / 12.0;
            let z = d.task.z_min + (d.task.z_max - d.task.z_min) * j as f64 / 6.0;
            let c = kinematics::inverse(
                &d,
                Pose {
                    theta0: 1.0,
                    rho,
                    z,
                },
            )
            .unwrap();
            let m = ErrorMaps::new(&d, &c).unwrap();
            count += 1;
            for k in 0..48 {
                let col = m.position.column(k);
                sum_r[k] += (col[0].powi(2) + col[1].powi(2) + col[2].powi(2)).sqrt();
                if k >= N_POSITION {
                    let o = m.orientation.column(k - N_POSITION);
                    sum_a[k] += (o[0].powi(2) + o[1].powi(2)).sqrt();
                    sum_p[k] += o[2].abs();
                }
            }
        }
    }
    assert_eq!(g.unreachable, 0);
    for k in 0..48 {
        let n = count as f64;
        assert!(
            (g.mu_alpha[k] - sum_a[k] / n).abs() <= 1e-12 * (1.0 + sum_a[k] / n),
            "{}",
            sources::source_name(k)
        );
        assert!((g.mu_phi[k] - sum_p[k] / n).abs() <= 1e-12 * (1.0 + sum_p[k] / n));
        assert!((g.mu_r[k] - sum_r[k] / n).abs() <= 1e-12 * (1.0 + sum_r[k] / n));
    }
    for name in [
        "c1_z", "c2_z", "c3_t", "dg3", "db3_t", "da3_t", "uB3_r", "uB3_z",
    ] {
        assert!(g.inert[sources::source_index(name).unwrap()], "{name}");
    }
    assert_eq!(g.inert.iter().filter(|x| **x).count(), 8);
    // Position-only sources have no orientation index.
    for k in 0..N_POSITION {
        assert_eq!(g.mu_alpha[k], 0.0);
        assert_eq!(g.mu_phi[k], 0.0);
    }
}

#[test]
fn tolerance_maps_match_per_source_sums() {
    let d = Design::default();
    let size = GridSize::new(9, 5).unwrap();
    let kg = KindGrid::compute(&d, size);
    let sigma = [1.0, 2.0, 3.0, 4.0, 0.5, 1.5, 2.5, 3.5, 4.5];
    let alpha = kg.field(PoseField::Alpha, &sigma);
    let phi = kg.field(PoseField::Phi, &sigma);
    for (n, (a, p)) in alpha.iter().zip(&phi).enumerate() {
        let (rho, z) = kg.grid.point(n);
        let c = kinematics::inverse(
            &d,
            Pose {
                theta0: 0.0,
                rho,
                z,
            },
        )
        .unwrap();
        let m = ErrorMaps::new(&d, &c).unwrap();
        let (mut sa, mut sp) = (0.0, 0.0);
        for (kind, members) in sources::KIND_MEMBERS.iter().enumerate() {
            for &s in *members {
                let col = m.orientation.column(s);
                sa += (col[0].powi(2) + col[1].powi(2)) * sigma[kind].powi(2);
                sp += col[2].powi(2) * sigma[kind].powi(2);
            }
        }
        assert!((a.unwrap() - sa.sqrt()).abs() < 1e-9 * sa.sqrt().max(1.0));
        assert!((p.unwrap() - sp.sqrt()).abs() < 1e-9 * sp.sqrt().max(1.0));
    }
}

#[test]
fn certified_optimum_satisfies_kkt() {
    let p = default_problem();
    let o = optimum::solve(&p).unwrap();
    let e = &o.evaluation;
    assert!(e.feasible, "{e:?}");
    assert!(o.duality_gap <= 1e-6 * e.cost, "gap {}", o.duality_gap);
    let x = e.sigma.map(|s| s * s);
    // Stationarity: −s_k/x_k² + Σ λ_p M_pk + ν_k = 0, with the multipliers returned.
    let mut grad = std::array::from_fn::<f64, N_KINDS, _>(|k| -p.cost_weights[k] / (x[k] * x[k]));
    let mut scale = grad.map(f64::abs);
    for (c, lambda, slack) in &o.multipliers {
        assert!(*lambda >= 0.0);
        // Complementary slackness (relative).
        assert!(
            lambda * slack <= 1e-5 * e.cost,
            "{c:?}: λ {lambda}, slack {slack}"
        );
        let row = match c {
            optimum::Constraint::Alpha(i) => p.alpha_rows()[*i],
            optimum::Constraint::Phi(i) => p.phi_rows()[*i],
            optimum::Constraint::Upper(k) => {
                let mut r = [0.0; N_KINDS];
                r[*k] = 1.0;
                r
            }
        };
        for k in 0..N_KINDS {
            grad[k] += lambda * row[k];
            scale[k] += (lambda * row[k]).abs();
        }
    }
    // Interior-point residuals are relative to the problem's scale: the largest term.
    let overall = scale.iter().fold(0.0f64, |m, v| m.max(*v));
    for k in 0..N_KINDS {
        assert!(
            grad[k].abs() <= 1e-5 * overall,
            "stationarity of {}: {} (scale {})",
            KINDS[k],
            grad[k],
            scale[k]
        );
    }
    // At least one orientation bound is active.
    let active = o.active();
    assert!(
        active.iter().any(|c| matches!(
            c,
            optimum::Constraint::Alpha(_) | optimum::Constraint::Phi(_)
        )),
        "{active:?}"
    );
    // Inert kinds (dg3, c3_t) end at their upper bound.
    for name in ["dg3", "c3_t"] {
        let k = sources::kind_index(name).unwrap();
        assert!(p.inert[k], "{name} inert");
        assert!(
            (e.sigma[k] - p.sigma_upper).abs() < 1e-6,
            "{name}: {}",
            e.sigma[k]
        );
    }
    // No feasible point nearby is cheaper: scale each σ up a little and check infeasible or dearer.
    for k in 0..N_KINDS {
        let mut s = e.sigma;
        s[k] *= 1.01;
        let v = p.evaluate(s);
        assert!(
            !v.feasible || v.cost >= e.cost * (1.0 - 1e-9),
            "{} could grow",
            KINDS[k]
        );
    }
}

#[test]
fn ga_reaches_the_certified_optimum_within_five_percent() {
    let p = default_problem();
    let opt = optimum::solve(&p).unwrap().evaluation.cost;
    for seed in 0..5 {
        let s = ga::GaSettings {
            seed,
            ..Default::default()
        };
        let r = ga::run(&p, &s, &mut |_| {}, &AtomicBool::new(false)).unwrap();
        assert!(r.best.feasible, "seed {seed}");
        assert!(
            r.best.cost <= 1.05 * opt,
            "seed {seed}: {} vs optimum {opt}",
            r.best.cost
        );
        assert!(
            r.best.cost >= opt * (1.0 - 1e-6),
            "seed {seed}: GA beat the certified optimum"
        );
        assert_eq!(r.convergence.len(), 400);
        // Convergence is monotone.
        let c: Vec<f64> = r.convergence.iter().flatten().copied().collect();
        assert!(c.windows(2).all(|w| w[1] <= w[0]));
    }
}

#[test]
fn ga_is_deterministic_and_cancellable() {
    let p = default_problem();
    let s = ga::GaSettings {
        seed: 42,
        generations: 60,
        ..Default::default()
    };
    let a = ga::run(&p, &s, &mut |_| {}, &AtomicBool::new(false)).unwrap();
    let b = ga::run(&p, &s, &mut |_| {}, &AtomicBool::new(false)).unwrap();
    assert_eq!(a, b);
    let c = ga::run(
        &p,
        &ga::GaSettings { seed: 43, ..s },
        &mut |_| {},
        &AtomicBool::new(false),
    )
    .unwrap();
    assert_ne!(a.best.sigma, c.best.sigma);
    // Cancel from the progress callback after generation 10: it stops before the next one.
    let cancel = AtomicBool::new(false);
    let mut seen = 0;
    let r = ga::run(
        &p,
        &s,
        &mut |g| {
            seen = g.generation;
            if g.generation == 10 {
                cancel.store(true, Ordering::Relaxed);
            }
        },
        &cancel,
    );
    assert_eq!(r, Err(ga::GaError::Cancelled { generation: 10 }));
    assert_eq!(seen, 10);
}

#[test]
fn article_table4_is_evaluated_and_exceeds_sigma_phi() {
    let p = default_problem();
    let sigma = allocation::parse_tolerances(allocation::ARTICLE_TABLE4_TOML, "table4").unwrap();
    let e = p.evaluate(sigma);
    // docs/model.md §9: the article's allocation exceeds its [σ_φ].
    assert!(e.max_sigma_phi > p.sigma_phi_max, "{e:?}");
    assert!(!e.feasible);
}

#[test]
fn monte_carlo_reproduces_first_order_and_is_thread_independent() {
    let d = Design::default();
    let p = default_problem();
    let sigma = optimum::solve(&p).unwrap().evaluation.sigma;
    let settings = MonteCarloSettings::default();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                montecarlo::run(&d, &sigma, &settings, &|_| {}, &AtomicBool::new(false)).unwrap()
            })
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one, two);
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    assert!(
        rel(one.empirical_max_sigma_alpha, one.predicted_max_sigma_alpha) < 0.05,
        "{one:?}"
    );
    assert!(
        rel(one.empirical_max_sigma_phi, one.predicted_max_sigma_phi) < 0.05,
        "{one:?}"
    );
    assert!(one.nonlinearity < 1e-3, "{}", one.nonlinearity);
    assert!(one.ok);
}

#[test]
fn monte_carlo_shows_the_nonlinearity_of_large_errors() {
    let d = Design::default();
    let settings = MonteCarloSettings {
        samples: 300,
        grid: GridSize::new(5, 3).unwrap(),
        ..Default::default()
    };
    let small = montecarlo::run(
        &d,
        &[0.3; N_KINDS],
        &settings,
        &|_| {},
        &AtomicBool::new(false),
    )
    .unwrap();
    let large = montecarlo::run(
        &d,
        &[30.0; N_KINDS],
        &settings,
        &|_| {},
        &AtomicBool::new(false),
    )
    .unwrap();
    // Same draws scaled by 100: a linear model would give exactly 100× the σ.
    let lin_ratio = large.empirical_max_sigma_phi / small.empirical_max_sigma_phi;
    assert!((lin_ratio - 100.0).abs() > 1e-3, "ratio {lin_ratio}");
    assert!(
        large.nonlinearity > 30.0 * small.nonlinearity,
        "{} vs {}",
        large.nonlinearity,
        small.nonlinearity
    );
    assert!(large.nonlinearity > 1e-4, "{}", large.nonlinearity);
}

#[test]
fn monte_carlo_cancel_and_bad_samples() {
    let d = Design::default();
    let cancel = AtomicBool::new(true);
    let r = montecarlo::run(
        &d,
        &[1.0; N_KINDS],
        &MonteCarloSettings::default(),
        &|_| {},
        &cancel,
    );
    assert_eq!(r, Err(montecarlo::MonteCarloError::Cancelled));
    let s = MonteCarloSettings {
        samples: 1,
        ..Default::default()
    };
    assert!(montecarlo::run(&d, &[1.0; N_KINDS], &s, &|_| {}, &AtomicBool::new(false)).is_err());
}

/// The certified optimum by cutting planes against one solve on every row (the full-row
/// solve is the truth: the same convex programme with nothing left out).
#[test]
fn cutting_planes_agree_with_a_full_row_solve() {
    let d = Design::default();
    for size in [GridSize { nr: 71, nz: 41 }, GridSize { nr: 141, nz: 81 }] {
        let p = Problem::compute(&d, size);
        let all_a: Vec<usize> = (0..p.alpha_rows().len()).collect();
        let all_p: Vec<usize> = (0..p.phi_rows().len()).collect();
        let full = optimum::solve_from(&p, &all_a, &all_p).unwrap();
        assert_eq!(full.rounds, 1);
        let cut = optimum::solve(&p).unwrap();
        assert!(cut.working_rows < 100, "{size}: {} rows", cut.working_rows);
        let rel = (cut.evaluation.cost / full.evaluation.cost - 1.0).abs();
        assert!(
            rel <= 1e-9,
            "{size}: cost {} vs {}",
            cut.evaluation.cost,
            full.evaluation.cost
        );
        assert!(cut.evaluation.feasible && cut.max_violation <= 1e-9);
        assert!(cut.duality_gap <= 1e-8 * cut.evaluation.cost);
        // The same active constraints (nodes and bounds).
        let mut a = cut.active();
        let mut b = full.active();
        let key = |c: &optimum::Constraint| format!("{c:?}");
        a.sort_by_key(key);
        b.sort_by_key(key);
        assert_eq!(a, b, "{size}");
        // Whatever rows it starts from: none, the last rows, every tenth row.
        let last_a = [p.alpha_rows().len() - 1];
        let tenth: Vec<usize> = (0..p.alpha_rows().len()).step_by(10).collect();
        for (sa, sp) in [
            (&[][..], &[][..]),
            (&last_a[..], &[0][..]),
            (&tenth[..], &tenth[..]),
        ] {
            let o = optimum::solve_from(&p, sa, sp).unwrap();
            let rel = (o.evaluation.cost / full.evaluation.cost - 1.0).abs();
            assert!(rel <= 1e-9, "{size}, start {}: {rel:e}", sa.len());
            let mut c = o.active();
            c.sort_by_key(key);
            assert_eq!(c, b);
        }
    }
}

/// The KKT conditions of the cutting-plane optimum over every row of the problem, not only
/// the working set: primal feasibility everywhere, and stationarity with the returned
/// multipliers (zero on the rows left out).
#[test]
fn cutting_plane_optimum_is_kkt_over_every_row() {
    let d = Design::default();
    let p = Problem::compute(&d, GridSize { nr: 351, nz: 201 });
    let o = optimum::solve(&p).unwrap();
    let x = o.evaluation.sigma.map(|s| s * s);
    let b_a = p.sigma_alpha_max.powi(2);
    let b_p = p.sigma_phi_max.powi(2);
    let dot = |r: &[f64; N_KINDS]| r.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>();
    let worst_a = p.alpha_rows().iter().map(dot).fold(0.0, f64::max) / b_a;
    let worst_p = p.phi_rows().iter().map(dot).fold(0.0, f64::max) / b_p;
    assert!(
        worst_a <= 1.0 + 1e-9 && worst_p <= 1.0 + 1e-9,
        "{worst_a} {worst_p}"
    );
    // Both bounds are reached.
    assert!(worst_a >= 1.0 - 1e-6 && worst_p >= 1.0 - 1e-6);
    let mut grad: [f64; N_KINDS] = std::array::from_fn(|k| -p.cost_weights[k] / (x[k] * x[k]));
    let scale = grad.map(f64::abs).iter().fold(0.0f64, |m, v| m.max(*v));
    for (c, lambda, _) in &o.multipliers {
        let row = match c {
            optimum::Constraint::Alpha(i) => p.alpha_rows()[*i],
            optimum::Constraint::Phi(i) => p.phi_rows()[*i],
            optimum::Constraint::Upper(k) => {
                std::array::from_fn(|j| if j == *k { 1.0 } else { 0.0 })
            }
        };
        for k in 0..N_KINDS {
            grad[k] += lambda * row[k];
        }
    }
    for k in 0..N_KINDS {
        assert!(grad[k].abs() <= 1e-5 * scale, "{}: {}", KINDS[k], grad[k]);
    }
    // The same cost on every grid: only boundary nodes are active.
    let small = optimum::solve(&Problem::compute(&d, DEFAULT_GRID)).unwrap();
    assert!((small.evaluation.cost / o.evaluation.cost - 1.0).abs() < 1e-9);
}

/// Bounds a billion times tighter: the constraints are homogeneous in σ, so the optimal σ of
/// the kinds that are not at `sup` scale by exactly that factor and the cost by its inverse
/// square (the solver works on scaled variables, so it does not break down).
#[test]
fn optimum_scales_with_tiny_bounds() {
    let mut d = Design::default();
    let base = optimum::solve(&Problem::compute(&d, DEFAULT_GRID)).unwrap();
    let f = 1e-9;
    d.allocation.sigma_alpha_max_urad *= f;
    d.allocation.sigma_phi_max_urad *= f;
    let p = Problem::compute(&d, DEFAULT_GRID);
    let tight = optimum::solve(&p).unwrap();
    assert!(tight.evaluation.feasible);
    let mut free_cost = (0.0, 0.0);
    for k in 0..N_KINDS {
        if p.inert[k] {
            assert!((tight.evaluation.sigma[k] - p.sigma_upper).abs() < 1e-9);
            continue;
        }
        let ratio = tight.evaluation.sigma[k] / (f * base.evaluation.sigma[k]);
        // σ is determined to about the square root of the cost's accuracy.
        assert!((ratio - 1.0).abs() < 1e-4, "{}: {ratio}", KINDS[k]);
        free_cost.0 += p.cost_weights[k] / base.evaluation.sigma[k].powi(2);
        free_cost.1 += p.cost_weights[k] / tight.evaluation.sigma[k].powi(2);
    }
    let rel = (free_cost.1 * f * f / free_cost.0 - 1.0).abs();
    assert!(rel < 1e-8, "{rel:e}");
}

/// Monte Carlo's streamed statistics against the same samples stored whole: every sample
/// solved at every node here, σ from the stored values, the quantile by sorting.
#[test]
fn streamed_monte_carlo_equals_stored_samples() {
    use fullcircle_core::analysis::workspace::TaskGrid;
    use fullcircle_core::error_model::exact;
    let d = Design::default();
    let sigma = optimum::solve(&default_problem()).unwrap().evaluation.sigma;
    // More samples than one block, so block boundaries are crossed.
    let settings = MonteCarloSettings {
        samples: 5000,
        seed: 3,
        grid: GridSize { nr: 4, nz: 3 },
        ..Default::default()
    };
    let r = montecarlo::run(&d, &sigma, &settings, &|_| {}, &AtomicBool::new(false)).unwrap();
    let grid = TaskGrid::new(&d, settings.grid);
    let errors: Vec<_> = (0..settings.samples)
        .map(|s| montecarlo::sample_errors(&sigma, settings.seed, s))
        .collect();
    let (mut sa, mut sp, mut qa, mut qp) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..settings.grid.nodes() {
        let (rho, z) = grid.point(k);
        let config = kinematics::inverse(
            &d,
            Pose {
                theta0: 0.0,
                rho,
                z,
            },
        )
        .unwrap();
        let mut alpha = Vec::new();
        let mut phi = Vec::new();
        for e in &errors {
            let t = exact::solve(&d, &config, e).unwrap().theta_urad;
            alpha.push((t.x * t.x + t.y * t.y).sqrt());
            phi.push(t.z.abs());
        }
        let n = alpha.len() as f64;
        sa = sa.max((alpha.iter().map(|v| v * v).sum::<f64>() / n).sqrt());
        sp = sp.max((phi.iter().map(|v| v * v).sum::<f64>() / n).sqrt());
        alpha.sort_by(f64::total_cmp);
        phi.sort_by(f64::total_cmp);
        qa = qa.max(montecarlo::quantile(&alpha, montecarlo::QUANTILE));
        qp = qp.max(montecarlo::quantile(&phi, montecarlo::QUANTILE));
    }
    assert!(
        (r.empirical_max_sigma_alpha / sa - 1.0).abs() <= 1e-12,
        "{} {sa}",
        r.empirical_max_sigma_alpha
    );
    assert!((r.empirical_max_sigma_phi / sp - 1.0).abs() <= 1e-12);
    // The top-k store holds exactly the values the nearest-rank quantile needs: no error.
    assert_eq!(r.q9973_alpha, qa);
    assert_eq!(r.q9973_phi, qp);
    assert_eq!(montecarlo::top_count(5000, 0.9973), 14);
    assert!(
        r.memory_bytes > 12 << 20 && r.memory_bytes < 20 << 20,
        "{}",
        r.memory_bytes
    );
}

#[test]
fn monte_carlo_memory_limit_is_refused_up_front() {
    let d = Design::default();
    let s = MonteCarloSettings {
        samples: 10_000_000,
        seed: 0,
        grid: GridSize { nr: 71, nz: 41 },
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let e = montecarlo::run(&d, &[1.0; N_KINDS], &s, &|_| {}, &AtomicBool::new(false)).unwrap_err();
    assert!(
        matches!(e, montecarlo::MonteCarloError::Memory { .. }),
        "{e}"
    );
    let text = e.to_string();
    assert!(
        text.contains("10000000 samples") && text.contains("256 MiB") && !text.contains("--"),
        "{text}"
    );
    assert!(t0.elapsed().as_secs_f64() < 1.0);
    assert!(montecarlo::memory_estimate(10_000_000, 15 * 9) < montecarlo::MEMORY_LIMIT_BYTES);
}

/// The allocation's per-node rows from the orientation map's factors equal the rows of the
/// formed maps (`KindRows::of`) bit for bit on the same geometry, and the inverse
/// kinematics' maps to rounding, at every node of the default grid.
#[test]
fn the_factored_tilt_and_spin_rows_equal_the_formed_maps_rows() {
    use fullcircle_core::analysis::sensitivity::KindRows;
    use fullcircle_core::error_model::first_order::{OrientationFactors, OrientationMaps};
    let d = Design::default();
    let grid = fullcircle_core::analysis::workspace::TaskGrid::new(&d, DEFAULT_GRID);
    let mut n = 0;
    for k in 0..DEFAULT_GRID.nodes() {
        let (rho, z) = grid.point(k);
        let c = kinematics::inverse(
            &d,
            Pose {
                theta0: 0.0,
                rho,
                z,
            },
        )
        .unwrap();
        let formed = KindRows::of(&OrientationMaps::new(&d, &c).unwrap());
        let f =
            OrientationFactors::of_local(&d, &kinematics::local_at(&d, rho, z).unwrap()).unwrap();
        let (a, p) = KindRows::tilt_spin(&f);
        for q in 0..N_KINDS {
            assert!(
                (a[q] - formed.alpha[q]).abs() <= 1e-12 * (1.0 + formed.alpha[q]),
                "{q}"
            );
            assert!(
                (p[q] - formed.phi[q]).abs() <= 1e-12 * (1.0 + formed.phi[q]),
                "{q}"
            );
        }
        n += 1;
    }
    assert_eq!(n, DEFAULT_GRID.nodes());
}
