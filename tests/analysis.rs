//! Sensitivity indices, the allocation (GA against the certified optimum, KKT), and the
//! Monte Carlo check.

use fullcircle::analysis::allocation::{self, Problem, ga, optimum};
use fullcircle::analysis::montecarlo::{self, MonteCarloSettings};
use fullcircle::analysis::sensitivity::{GlobalIndices, KindGrid, N_KINDS, PoseField};
use fullcircle::analysis::workspace::{DEFAULT_GRID, GridSize};
use fullcircle::design::Design;
use fullcircle::error_model::ErrorMaps;
use fullcircle::error_model::sources::{self, KINDS, N_POSITION};
use fullcircle::kinematics::{self, Pose};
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
