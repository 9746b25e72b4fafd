//! Tolerance analysis (contributions, worst case, Cp, distributions, shifts, yield, the
//! position ellipsoid) against direct recomputations and analytic values.

use fullcircle_core::analysis::allocation::{self, optimum};
use fullcircle_core::analysis::contributions::{Contributions, PositionEllipsoid};
use fullcircle_core::analysis::distributions::Distribution;
use fullcircle_core::analysis::montecarlo::{self, MonteCarloSettings};
use fullcircle_core::analysis::sensitivity::N_KINDS;
use fullcircle_core::analysis::workspace::{GridSize, TaskGrid};
use fullcircle_core::design::Design;
use fullcircle_core::error_model::sources::{KIND_MEMBERS, KINDS};
use fullcircle_core::error_model::{ErrorMaps, exact};
use fullcircle_core::kinematics::{self, Pose};
use proptest::prelude::*;
use std::sync::atomic::AtomicBool;

fn maps_at(d: &Design, rho: f64, z: f64) -> Option<(kinematics::Configuration, ErrorMaps)> {
    let c = kinematics::inverse(
        d,
        Pose {
            theta0: 0.0,
            rho,
            z,
        },
    )
    .ok()?;
    let m = ErrorMaps::new(d, &c).ok()?;
    Some((c, m))
}

#[test]
fn contributions_match_a_direct_recomputation_and_shares_sum_to_one() {
    let d = Design::default();
    let size = GridSize { nr: 21, nz: 11 };
    let sigma = optimum::default_sigma(&d).unwrap();
    let cp = 1.33;
    let c = Contributions::compute(&d, size, &sigma, cp).unwrap();
    // Direct: every node's J_θ, every source's μ, summed by kind here.
    let grid = TaskGrid::new(&d, size);
    let mut best = (f64::MIN, [0.0; N_KINDS], 0.0, 0.0);
    let mut mean = [0.0; N_KINDS];
    let mut count = 0;
    let (mut wc, mut rss) = (0.0f64, 0.0f64);
    for k in 0..size.nodes() {
        let (rho, z) = grid.point(k);
        let Some((_, m)) = maps_at(&d, rho, z) else {
            continue;
        };
        let mut var = [0.0; N_KINDS];
        let mut stack = 0.0;
        for (kind, members) in KIND_MEMBERS.iter().enumerate() {
            for &s in *members {
                let col = m.orientation.column(s);
                let mu = (col[0] * col[0] + col[1] * col[1]).sqrt();
                var[kind] += mu * mu * sigma[kind] * sigma[kind];
                stack += mu * 3.0 * cp * sigma[kind];
            }
        }
        let total: f64 = var.iter().sum();
        for kind in 0..N_KINDS {
            mean[kind] += var[kind] / total;
        }
        count += 1;
        wc = wc.max(stack);
        rss = rss.max(3.0 * total.sqrt());
        if total > best.0 {
            best = (total, var.map(|v| v / total), rho, z);
        }
    }
    let a = &c.alpha;
    assert!((a.worst_sigma - best.0.sqrt()).abs() < 1e-9);
    assert_eq!((a.worst_rho_mm, a.worst_z_mm), (best.2, best.3));
    for k in 0..N_KINDS {
        assert!((a.at_worst[k] - best.1[k]).abs() < 1e-12, "{}", KINDS[k]);
        assert!((a.mean[k] - mean[k] / count as f64).abs() < 1e-12);
    }
    assert!((a.at_worst.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!((c.phi.at_worst.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!((c.worst_case_alpha - wc).abs() < 1e-9 * wc);
    assert!((c.rss3_alpha - rss).abs() < 1e-9 * rss);
    assert!(c.worst_case_alpha >= c.rss3_alpha && c.worst_case_phi >= c.rss3_phi);
}

proptest! {
    /// The worst-case stack is never below the RSS: Σ|aᵢ| ≥ √Σaᵢ², for any tolerances
    /// (at Cp 1, both at 3σ).
    #[test]
    fn the_worst_case_stack_is_never_below_the_rss(raw in prop::array::uniform9(0.01f64..6.0)) {
        let d = Design::default();
        let c = Contributions::compute(&d, GridSize { nr: 6, nz: 4 }, &raw, 1.0).unwrap();
        prop_assert!(c.worst_case_alpha >= c.rss3_alpha * (1.0 - 1e-12));
        prop_assert!(c.worst_case_phi >= c.rss3_phi * (1.0 - 1e-12));
    }

    #[test]
    fn sum_of_magnitudes_bounds_the_root_sum_square(a in prop::collection::vec(-1e3f64..1e3, 1..40)) {
        let l1: f64 = a.iter().map(|x| x.abs()).sum();
        let l2 = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        prop_assert!(l1 >= l2 * (1.0 - 1e-12));
    }
}

#[test]
fn cp_scales_a_tolerance_table() {
    let text = format!("cp = 1.33\n{}", allocation::ARTICLE_TABLE4_TOML);
    let s = allocation::parse_tolerance_set(&text, "t", None).unwrap();
    assert_eq!(s.cp, 1.33);
    assert!((s.sigma[0] - 4.0 / (3.0 * 1.33)).abs() < 1e-15);
    // --cp wins over the file's.
    let s = allocation::parse_tolerance_set(&text, "t", Some(2.0)).unwrap();
    assert!((s.sigma[0] - 4.0 / 6.0).abs() < 1e-15);
    // A [sigma] table is σ itself, whatever Cp.
    let s = allocation::parse_tolerance_set("cp = 1.33\n[sigma]\ndld12 = 1\ndg12 = 1\nc12_r = 1\nc12_t = 1\ndld3 = 1\ndg3 = 1\nc3_r = 1\nc3_t = 1\nc3_z = 1\n", "t", None).unwrap();
    assert_eq!(s.sigma, [1.0; N_KINDS]);
    for bad in ["cp = 0\n", "cp = -1\n"] {
        let e = allocation::parse_tolerance_set(
            &format!("{bad}{}", allocation::ARTICLE_TABLE4_TOML),
            "t",
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("cp"), "{e}");
    }
    let e = allocation::parse_tolerance_set(
        &format!(
            "{}\n[distribution]\ndld12 = \"cauchy\"\n",
            allocation::ARTICLE_TABLE4_TOML
        ),
        "t",
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("dld12") && e.contains("cauchy"), "{e}");
}

/// One source (dld3: it moves only the spin) with [σ_φ] at its largest first-order σ:
/// at that node the yield is the probability that the draw stays within ±3σ.
fn one_source_case(dist: Distribution, shift: f64) -> (montecarlo::MonteCarloResult, f64) {
    let mut d = Design::default();
    let mut sigma = [0.0; N_KINDS];
    sigma[4] = 1.0;
    let size = GridSize { nr: 2, nz: 2 };
    let grid = TaskGrid::new(&d, size);
    let worst = (0..size.nodes())
        .filter_map(|k| {
            let (rho, z) = grid.point(k);
            maps_at(&d, rho, z).map(|(_, m)| m.orientation.column(KIND_MEMBERS[4][0])[2].abs())
        })
        .fold(0.0, f64::max);
    d.allocation.sigma_phi_max_urad = worst * sigma[4];
    let mut shifts = [0.0; N_KINDS];
    shifts[4] = shift;
    let s = MonteCarloSettings {
        samples: 20_000,
        seed: 5,
        grid: size,
        distribution: [dist; N_KINDS],
        shift: shifts,
        ..Default::default()
    };
    let r = montecarlo::run(&d, &sigma, &s, &|_| {}, &AtomicBool::new(false)).unwrap();
    (r, worst)
}

#[test]
fn monte_carlo_distributions_match_first_order_and_the_analytic_yield() {
    for dist in Distribution::ALL {
        let (r, _) = one_source_case(dist, 0.0);
        // σ from 20 000 samples within three standard errors of the first order.
        let se = 3.0 / (2.0 * 20_000f64).sqrt() * 2.0;
        assert!(
            (r.empirical_max_sigma_phi / r.predicted_max_sigma_phi - 1.0).abs() < se,
            "{dist:?}: {} vs {}",
            r.empirical_max_sigma_phi,
            r.predicted_max_sigma_phi
        );
        // The yield at the worst node: P(|x| ≤ 3σ); the tilt is untouched by chain 3.
        let p = dist.within(3.0);
        let tol = 4.0 * (p * (1.0 - p) / 20_000.0).sqrt() + 2e-4;
        assert!(
            (r.yield_worst - p).abs() <= tol,
            "{dist:?}: {} vs {p}",
            r.yield_worst
        );
        assert!(r.ppm_out >= 0.0 && r.yield_mean >= r.yield_worst);
    }
    assert!((Distribution::Normal.within(3.0) - 0.99730).abs() < 1e-5);
    // A mean shift lowers the yield.
    let (centred, _) = one_source_case(Distribution::Normal, 0.0);
    let (shifted, _) = one_source_case(Distribution::Normal, 1.0);
    assert!(
        shifted.yield_worst < centred.yield_worst - 0.01,
        "{} vs {}",
        shifted.yield_worst,
        centred.yield_worst
    );
    assert!(shifted.ppm_out > centred.ppm_out);
}

#[test]
fn the_ellipsoid_is_the_covariance_and_matches_monte_carlo() {
    let d = Design::default();
    let (config, maps) = maps_at(&d, 500.0, 100.0).unwrap();
    let sigma = optimum::default_sigma(&d).unwrap();
    let e = PositionEllipsoid::of(&maps, &config.frame, &sigma, 10.0);
    // Semi-axes are 3 √λ of the covariance, directions its eigenvectors.
    for (a, dir) in e.axes_um.iter().zip(&e.directions) {
        let cv = e.covariance_um2 * dir;
        let lambda = (a / 3.0).powi(2);
        assert!(
            (cv - dir * lambda).norm() <= 1e-9 * e.covariance_um2.norm(),
            "{a}"
        );
        assert!((dir.norm() - 1.0).abs() < 1e-12);
    }
    assert!(e.axes_um[0] >= e.axes_um[1] && e.axes_um[1] >= e.axes_um[2]);
    // Monte Carlo: the sources it draws (the allocated kinds, position-only at 0), Δr in
    // the local frame from the exact model, against the covariance restricted to them.
    let restricted = PositionEllipsoid::of(&maps, &config.frame, &sigma, 0.0).covariance_local_um2;
    let n = 20_000;
    let mut cov = nalgebra::Matrix3::zeros();
    for s in 0..n {
        let errs = montecarlo::sample_errors(&sigma, 9, s);
        let dr = exact::solve(&d, &config, &errs).unwrap().dr_um;
        cov += dr * dr.transpose();
    }
    cov /= n as f64;
    for i in 0..3 {
        let rel = (cov[(i, i)] / restricted[(i, i)] - 1.0).abs();
        assert!(
            rel < 0.05,
            "variance {i}: {} vs {}",
            cov[(i, i)],
            restricted[(i, i)]
        );
    }
    let scale = restricted.norm();
    assert!((cov - restricted).norm() < 0.05 * scale);
    // The position-only sources add their share: more with them than without.
    assert!(e.covariance_local_um2.trace() > restricted.trace());
}
