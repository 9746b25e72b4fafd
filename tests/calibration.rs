//! Calibration (started, issue 18 is open): the regressor against central differences of the
//! exact model with body-fixed primitives; noise-free measurements of a known random machine
//! fitted to below 0.01 µm, the compensated IK reaching held-out targets within 1 µm where
//! the nominal IK misses by tens; the rank against an independent SVD.

use fullcircle::calibration::{self, N_PARAMS};
use fullcircle::design::Design;
use fullcircle::kinematics::{self, Pose};

#[test]
fn the_regressor_is_the_exact_models_derivative() {
    let d = Design::default();
    let c = kinematics::inverse(
        &d,
        Pose {
            theta0: 1.1,
            rho: 480.0,
            z: 120.0,
        },
    )
    .unwrap();
    let a = calibration::regressor(&d, &c).unwrap();
    let base = calibration::random_body(5, 5.0);
    let mut worst: f64 = 0.0;
    for k in 0..N_PARAMS {
        let h = 0.5;
        let (mut up, mut dn) = (base, base);
        up[k] += h;
        dn[k] -= h;
        let pu = calibration::exact_p(&d, &c, &up).unwrap();
        let pd = calibration::exact_p(&d, &c, &dn).unwrap();
        for r in 0..3 {
            let fd = (pu[r] - pd[r]) * 1e3 / (2.0 * h);
            // Relative to the largest column: inert columns (zero to first order) still move
            // P by second-order amounts.
            let scale = (0..N_PARAMS)
                .map(|j| a.column(j).norm())
                .fold(0.0, f64::max);
            let e = (fd - a[(r, k)]).abs() / scale;
            if e > 1e-3 {
                eprintln!(
                    "{} row {r}: fd {fd} regressor {}",
                    calibration::param_names()[k],
                    a[(r, k)]
                );
            }
            worst = worst.max(e);
        }
    }
    assert!(worst < 2e-3, "largest relative difference {worst}");
}

#[test]
fn noise_free_measurements_identify_a_known_machine() {
    let d = Design::default();
    let truth = calibration::random_body(11, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    assert_eq!(poses.len(), 60);
    let m = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    let cal = calibration::calibrate(&d, &m).unwrap();
    assert!(cal.residual_rms < 0.01, "residual {} µm", cal.residual_rms);
    assert!(cal.rank < N_PARAMS && cal.rank > 20, "rank {}", cal.rank);
    // Not yet: `identified` against `true_identified` within 1 % (issue 18). The
    // ill-conditioned base directions (condition ≈ 3e4 here) move by more than that.
    // The rank equals an independent SVD's of the same (scaled) regressor.
    let mut a = nalgebra::DMatrix::zeros(3 * poses.len(), N_PARAMS);
    for (i, c) in poses.iter().enumerate() {
        a.view_mut((3 * i, 0), (3, N_PARAMS))
            .copy_from(&calibration::regressor(&d, c).unwrap());
    }
    for k in 0..N_PARAMS {
        let n = a.column(k).norm();
        if n > 0.0 {
            a.set_column(k, &(a.column(k) / n));
        }
    }
    let sv = a.svd(false, false).singular_values;
    let s1 = sv.max();
    let rank = sv.iter().filter(|s| **s > 1e-9 * s1).count();
    assert_eq!(rank, cal.rank);
    // Compensation: held-out targets reached within 1 µm; the nominal IK misses.
    let mut nominal_miss: f64 = 0.0;
    for (rho, z, th) in [(350.0, 30.0, 0.3), (520.0, 160.0, 2.0), (610.0, 90.0, 4.4)] {
        let target = [rho * f64::cos(th), rho * f64::sin(th), z];
        let phi = calibration::compensated_ik(&d, &cal.body, target).unwrap();
        let c = kinematics::forward(&d, phi).unwrap();
        let p = calibration::exact_p(&d, &c, &truth).unwrap();
        let miss =
            ((p[0] - target[0]).powi(2) + (p[1] - target[1]).powi(2) + (p[2] - target[2]).powi(2))
                .sqrt()
                * 1e3;
        assert!(miss < 1.0, "compensated miss {miss} µm");
        let c0 = kinematics::inverse(&d, Pose::from_xyz(target[0], target[1], target[2]).unwrap())
            .unwrap();
        let p0 = calibration::exact_p(&d, &c0, &truth).unwrap();
        let m0 = ((p0[0] - target[0]).powi(2)
            + (p0[1] - target[1]).powi(2)
            + (p0[2] - target[2]).powi(2))
        .sqrt()
            * 1e3;
        nominal_miss = nominal_miss.max(m0);
    }
    assert!(
        nominal_miss > 10.0,
        "the nominal IK misses by {nominal_miss} µm"
    );
}

#[test]
fn each_unidentifiable_parameter_is_its_stated_combination_of_base_ones() {
    let d = Design::default();
    let truth = calibration::random_body(11, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let m = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    let cal = calibration::calibrate(&d, &m).unwrap();
    assert_eq!(cal.identified.len() + cal.unidentifiable.len(), N_PARAMS);
    let mut a = nalgebra::DMatrix::zeros(3 * poses.len(), N_PARAMS);
    for (i, c) in poses.iter().enumerate() {
        a.view_mut((3 * i, 0), (3, N_PARAMS))
            .copy_from(&calibration::regressor(&d, c).unwrap());
    }
    for (k, combo) in &cal.unidentifiable {
        let mut s = nalgebra::DVector::zeros(a.nrows());
        for (b, c) in combo {
            s += a.column(*b) * *c;
        }
        let err = (a.column(*k) - s).norm();
        assert!(
            err <= 1e-9 * a.column(*k).norm().max(1.0),
            "{}: |a_k − Σ c a_b| = {err:e}",
            calibration::param_names()[*k]
        );
        assert!(!cal.identified.iter().any(|(b, _, _)| b == k));
    }
}
