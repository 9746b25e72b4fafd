//! Calibration (docs/model.md §12) against independent truths: the regressor against central
//! differences of the exact model with body-fixed primitives; noise-free measurements of a
//! known random machine fitted to below 0.01 µm, the identified values against the truth's
//! base combinations, the compensated IK reaching held-out targets within 1 µm where the
//! nominal IK misses by tens; the rank against an independent SVD; o1–o4 of a hand-built
//! regressor; the stated standard deviations over 20 noisy seeds; the plan against random
//! poses; a known measuring frame recovered; bad measurement files.

use fullcircle_core::analysis::workspace::GridSize;
use fullcircle_core::calibration::{self, N_PARAMS, Options, identify, io, plan};
use fullcircle_core::design::Design;
use fullcircle_core::kinematics::{self, Pose, Vec3};
use nalgebra::{DMatrix, DVector};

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
    // `identified` against the truth's base values within 1 %: the base values that, with
    // the parameters held at 0, best reproduce the true machine's exact P. Computed here
    // independently of the fit: undamped Gauss–Newton with central differences of the exact
    // model (the fit uses Levenberg–Marquardt with forward differences), started from the
    // first-order combination of the truth (`true_identified`). That first-order value
    // itself is off by the second-order effects of the 21 parameters held at 0 (≈ 0.7 nm in
    // P, (20 µm)²/2·300 mm), which weak base directions amplify by the condition ≈ 3e4.
    let linear = calibration::true_identified(&cal, &truth);
    let projected = gauss_newton_projection(&d, &poses, &cal, &truth, &linear);
    for (i, (k, v, _)) in cal.identified.iter().enumerate() {
        let rel = (v - projected[i]).abs() / projected[i].abs();
        assert!(
            rel < 0.01,
            "{}: identified {v} vs true {} ({:.2} %)",
            calibration::param_names()[*k],
            projected[i],
            rel * 100.0
        );
    }
    // The library's own projection (what --simulate prints as true_identified) agrees.
    let lib = identify::true_identified_exact(&d, &cal, &m, &truth).unwrap();
    for (a, b) in lib.iter().zip(&projected) {
        assert!((a - b).abs() <= 1e-3 * b.abs().max(1.0), "{a} vs {b}");
    }
    // Where the held-at-0 parameters are 0, the projection is the truth itself.
    let mut base_only = [0.0; N_PARAMS];
    for (k, _, _) in &cal.identified {
        base_only[*k] = truth[*k];
    }
    let m2 = calibration::measure(&d, &poses, &base_only, 0.0, 0).unwrap();
    let cal2 = calibration::calibrate(&d, &m2).unwrap();
    for (k, v, _) in &cal2.identified {
        let rel = (v - base_only[*k]).abs() / base_only[*k].abs();
        assert!(
            rel < 1e-3,
            "{}: {v} vs {}",
            calibration::param_names()[*k],
            base_only[*k]
        );
    }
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

/// The stacked first-order regressor of a pose set.
fn stacked(d: &Design, poses: &[kinematics::Configuration]) -> DMatrix<f64> {
    let mut a = DMatrix::zeros(3 * poses.len(), N_PARAMS);
    for (i, c) in poses.iter().enumerate() {
        a.view_mut((3 * i, 0), (3, N_PARAMS))
            .copy_from(&calibration::regressor(d, c).unwrap());
    }
    a
}

/// The base values that, with the other parameters at 0, reproduce the true machine's exact
/// P best: undamped Gauss–Newton with a central-difference Jacobian of the exact model.
fn gauss_newton_projection(
    d: &Design,
    poses: &[kinematics::Configuration],
    cal: &calibration::Calibration,
    truth: &[f64; N_PARAMS],
    start: &[f64],
) -> Vec<f64> {
    let base: Vec<usize> = cal.identified.iter().map(|(k, _, _)| *k).collect();
    let rows = 3 * poses.len();
    let target: Vec<Vec3> = poses
        .iter()
        .map(|c| calibration::exact_dp_um(d, c, truth).unwrap())
        .collect();
    let body_of = |x: &DVector<f64>| {
        let mut body = [0.0; N_PARAMS];
        for (b, k) in base.iter().enumerate() {
            body[*k] = x[b];
        }
        body
    };
    let model = |body: &[f64; N_PARAMS]| -> DVector<f64> {
        let mut out = DVector::zeros(rows);
        for (i, c) in poses.iter().enumerate() {
            let dp = calibration::exact_dp_um(d, c, body).unwrap();
            for k in 0..3 {
                out[3 * i + k] = dp[k];
            }
        }
        out
    };
    let t = DVector::from_iterator(rows, target.iter().flat_map(|v| [v.x, v.y, v.z]));
    let mut x = DVector::from_column_slice(start);
    for _ in 0..30 {
        let body = body_of(&x);
        let r = &t - model(&body);
        let mut j = DMatrix::zeros(rows, base.len());
        let h = 0.05;
        for (b, k) in base.iter().enumerate() {
            let (mut up, mut dn) = (body, body);
            up[*k] += h;
            dn[*k] -= h;
            j.set_column(b, &((model(&up) - model(&dn)) / (2.0 * h)));
        }
        let step = j.svd(true, true).solve(&r, 1e-14).unwrap();
        x += &step;
        if step.norm() < 1e-10 * x.norm() {
            break;
        }
    }
    x.iter().copied().collect()
}

#[test]
fn the_turned_regressor_is_the_regressor_at_that_azimuth() {
    let d = Design::default();
    let at = |theta0| {
        kinematics::inverse(
            &d,
            Pose {
                theta0,
                rho: 450.0,
                z: 80.0,
            },
        )
        .unwrap()
    };
    let a0 = calibration::regressor(&d, &at(0.0)).unwrap();
    for th in [0.7, 2.9, 5.5] {
        let direct = calibration::regressor(&d, &at(th)).unwrap();
        let turned = calibration::regressor_turned(&a0, th);
        assert!((direct - turned).norm() < 1e-9 * a0.norm());
    }
}

#[test]
fn observability_indices_of_a_hand_built_regressor() {
    // Three unit columns with pairwise cosine c: Gram G = (1 − c) I + c 11ᵀ, whose
    // eigenvalues are 1 + 2c, 1 − c, 1 − c, so the singular values are their roots. A = Q Lᵀ
    // (G = L Lᵀ, Q orthonormal 6 × 3: two poses) has exactly that Gram matrix; its columns
    // then get arbitrary scales, which the column scaling must take out again.
    let c = 0.3;
    let g = DMatrix::from_fn(3, 3, |r, k| if r == k { 1.0 } else { c });
    let l = g.cholesky().unwrap().l();
    let q = DMatrix::from_fn(6, 6, |r, k| {
        ((r * 7 + k * 3) as f64).sin() + if r == k { 3.0 } else { 0.0 }
    })
    .qr()
    .q();
    let mut a = q.columns(0, 3) * l.transpose();
    for (j, scale) in [7.0, 0.01, 300.0].iter().enumerate() {
        let col = a.column(j) * *scale;
        a.set_column(j, &col);
    }
    let sv = [(1.0 + 2.0 * c).sqrt(), (1.0 - c).sqrt(), (1.0 - c).sqrt()];
    let id = identify::identifiability(&a, 2);
    assert_eq!(id.rank, 3);
    let expect = [
        (sv[0] * sv[1] * sv[2]).powf(1.0 / 3.0) / 2f64.sqrt(),
        sv[2] / sv[0],
        sv[2],
        sv[2] * sv[2] / sv[0],
    ];
    for (o, e) in id.o.iter().zip(expect) {
        assert!((o - e).abs() < 1e-12, "{o} vs {e}");
    }
    assert!((id.condition - sv[0] / sv[2]).abs() < 1e-12);
    // The formulas themselves on given singular values.
    let s = [5.0, 2.0, 0.5];
    let (o, cond) = identify::observability(&s, 3, 4);
    let geo = (5.0f64 * 2.0 * 0.5).powf(1.0 / 3.0);
    assert!((o[0] - geo / 2.0).abs() < 1e-12);
    assert_eq!([o[1], o[2], o[3], cond], [0.1, 0.5, 0.05, 10.0]);
    // Rank deficiency: a zero column and a repeated one.
    let mut b = DMatrix::zeros(6, 4);
    b.set_column(0, &q.column(0));
    b.set_column(1, &(q.column(1) * 3.0));
    b.set_column(3, &(q.column(0) * 2.0 - q.column(1) * 6.0));
    let id = identify::identifiability(&b, 2);
    assert_eq!(id.rank, 2);
    assert_eq!(id.unidentifiable.len(), 2);
    let (k, combo) = id.unidentifiable.iter().find(|u| !u.1.is_empty()).unwrap();
    assert!(!id.base.contains(k));
    // Its column is Σ c · base column.
    let mut sum = DVector::zeros(6);
    for (j, c) in combo {
        sum += b.column(*j) * *c;
    }
    assert!((b.column(*k) - sum).norm() < 1e-12);
    assert!(
        id.unidentifiable
            .iter()
            .any(|(k, c)| *k == 2 && c.is_empty())
    );
}

#[test]
fn stated_standard_deviations_hold_over_20_noisy_seeds() {
    let d = Design::default();
    let poses = calibration::default_poses(&d, 10, 6);
    let mut z = Vec::new();
    for seed in 0..20u64 {
        let truth = calibration::random_body(100 + seed, 20.0);
        let m = calibration::measure(&d, &poses, &truth, 0.1, seed).unwrap();
        let cal = calibration::calibrate(&d, &m).unwrap();
        // The truth's base values through the exact model (checked against an independent
        // projection in the noise-free test above).
        let t = identify::true_identified_exact(&d, &cal, &m, &truth).unwrap();
        for (i, (_, v, s)) in cal.identified.iter().enumerate() {
            z.push((v - t[i]) / s);
        }
    }
    let within = z.iter().filter(|v| v.abs() <= 3.0).count() as f64 / z.len() as f64;
    let rms = (z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64).sqrt();
    assert!(within >= 0.99, "{:.2} % within 3σ", within * 100.0);
    assert!(
        (0.8..=1.2).contains(&rms),
        "rms of the standardised errors {rms}"
    );
}

#[test]
fn the_plan_beats_random_poses() {
    let d = Design::default();
    let p = plan::plan(&d, GridSize { nr: 12, nz: 7 }, 30, 3).unwrap();
    assert_eq!(p.poses.len(), 30);
    // o1 recomputed here from the chosen poses, and from independent random poses.
    let o1 = |poses: &[kinematics::Configuration]| {
        identify::identifiability(&stacked(&d, poses), poses.len()).o[0]
    };
    assert!((o1(&p.poses) - p.o1).abs() < 1e-12 * p.o1);
    for seed in 0..5 {
        let random = plan::random_poses(&d, GridSize { nr: 12, nz: 7 }, 30, seed);
        assert!(
            p.o1 > o1(&random),
            "seed {seed}: plan {} random {}",
            p.o1,
            o1(&random)
        );
    }
    assert!(p.o1 > p.o1_random);
    // The template is a measurements file once x, y, z are filled in.
    let t = io::write_template(&p.poses);
    assert!(t.starts_with(io::HEADER));
    assert_eq!(t.lines().count(), 31);
    assert!(io::parse_csv(&t).unwrap_err().contains("x_mm is empty"));
}

#[test]
fn register_recovers_a_known_measuring_frame() {
    let d = Design::default();
    let poses = calibration::default_poses(&d, 10, 6);
    let frame = nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 1.1);
    let shift = Vec3::new(120.0, -45.0, 300.0);
    let into_frame = |m: Vec<calibration::Measurement>| -> Vec<calibration::Measurement> {
        m.into_iter()
            .map(|r| {
                let q = frame * Vec3::from(r.p_mm) + shift;
                calibration::Measurement {
                    motors: r.motors,
                    p_mm: [q.x, q.y, q.z],
                    u_um: r.u_um,
                }
            })
            .collect()
    };
    // The nominal machine: the frame comes back exactly.
    let m = into_frame(calibration::measure(&d, &poses, &[0.0; N_PARAMS], 0.0, 0).unwrap());
    let cal = calibration::calibrate_with(
        &d,
        &m,
        Options {
            register: true,
            ..Default::default()
        },
    )
    .unwrap();
    let r = cal.register.unwrap();
    assert!(
        (r.translation_mm - shift).norm() < 1e-6,
        "{:?}",
        r.translation_mm
    );
    assert!(r.rotation.angle_to(&frame) < 1e-9);
    assert!(cal.residual_rms < 1e-3);
    // A machine with errors: its rigid-motion part cannot be told from the frame's, so the
    // frame is right to the size of the errors, and P is fitted as without the frame.
    let truth = calibration::random_body(11, 20.0);
    let m = into_frame(calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap());
    let cal = calibration::calibrate_with(
        &d,
        &m,
        Options {
            register: true,
            ..Default::default()
        },
    )
    .unwrap();
    let r = cal.register.unwrap();
    assert!(
        (r.translation_mm - shift).norm() < 0.2,
        "{:?}",
        r.translation_mm
    );
    assert!(r.rotation.angle_to(&frame) < 2e-4);
    assert!(cal.residual_rms < 0.01, "residual {}", cal.residual_rms);
    assert!(cal.rank < calibration::calibrate(&d, &m).unwrap().rank + 1);
    // Without --register the same data cannot be fitted.
    assert!(calibration::calibrate(&d, &m).unwrap().residual_rms > 1000.0);
    // Two poses leave a rotation about their line unobservable: the frame's five independent
    // directions take all but one of the six rows, and no round-off column is "identified".
    let two = calibration::calibrate_with(
        &d,
        &m[..2],
        Options {
            register: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(two.rank <= 1, "rank {}", two.rank);
    assert!(
        two.identified
            .iter()
            .all(|(_, v, sd)| v.is_finite() && sd.is_nan())
    );
}

#[test]
fn bad_measurement_files_are_refused_with_the_row_named() {
    let d = Design::default();
    let h = io::HEADER;
    let row = "90,270,45,500,0,100";
    for (text, says) in [
        (String::new(), "empty file"),
        ("phi1,phi2,phi3,x,y,z\n1,2,3,4,5,6\n".to_string(), "header"),
        (format!("{h}\n{row}\n"), "1 data rows"),
        (format!("{h}\n{row}\n1,2,3\n"), "line 3 (row 2): 3 fields"),
        (
            format!("{h}\n{row}\n1,2,abc,4,5,6\n"),
            "line 3 (row 2): phi3_deg 'abc'",
        ),
        (
            format!("{h}\n{row}\n1,2,3,inf,5,6\n"),
            "x_mm 'inf' is not a finite",
        ),
        (format!("{h}\n{row}\n1,2,3,NaN,5,6\n"), "not a finite"),
    ] {
        let e = io::parse_csv(&text).unwrap_err();
        assert!(e.contains(says), "{text:?}: {e}");
        assert!(!e.contains('\n'));
    }
    // Unreachable motor angles: the row is named by calibrate.
    let poses = calibration::default_poses(&d, 3, 2);
    let mut m = calibration::measure(&d, &poses, &[0.0; N_PARAMS], 0.0, 0).unwrap();
    m[3].motors = [0.0, 0.0, 0.0];
    let e = calibration::calibrate(&d, &m).unwrap_err().to_string();
    assert!(e.starts_with("row 4:") && e.contains("unreachable"), "{e}");
    // A rank-deficient pose set (2 poses) is no error: what can be identified is.
    let cal = calibration::calibrate(&d, &m[..2]).unwrap();
    assert!(cal.rank <= 6 && cal.rank > 0);
    assert_eq!(cal.identified.len() + cal.unidentifiable.len(), N_PARAMS);
    assert!(cal.residual_rms < 1e-6);
}

#[test]
fn the_calibrated_machine_survives_its_toml() {
    let d = Design::default();
    let truth = calibration::random_body(4, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let m = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    let cal = calibration::calibrate(&d, &m).unwrap();
    let text = io::write_toml(&cal);
    assert_eq!(io::read_toml(&text).unwrap(), cal.body);
    assert!(
        io::read_toml("[chain1]\nbogus = 1\n")
            .unwrap_err()
            .contains("chain1.bogus")
    );
    assert!(io::read_toml("[chain4]\n").unwrap_err().contains("chain4"));
    // Measurements survive their CSV to the last digit.
    assert_eq!(io::parse_csv(&io::write_csv(&m)).unwrap().len(), m.len());
    let back = io::parse_csv(&io::write_csv(&m)).unwrap();
    for (a, b) in back.iter().zip(&m) {
        assert_eq!(a.p_mm, b.p_mm);
        for k in 0..3 {
            assert!((a.motors[k] - b.motors[k]).abs() < 1e-15);
        }
    }
}

#[test]
fn before_and_after_over_the_task_section() {
    let d = Design::default();
    let truth = calibration::random_body(11, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let m = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    let cal = calibration::calibrate(&d, &m).unwrap();
    let grid = GridSize { nr: 9, nz: 5 };
    let ba = calibration::before_after(&d, &truth, &cal.body, grid, 4);
    assert_eq!(ba.poses, 9 * 5 * 4);
    assert!(ba.before.rms_um > 10.0, "before {:?}", ba.before);
    assert!(ba.after.max_um < 0.1, "after {:?}", ba.after);
    // One node checked by hand: the nominal IK's error is the exact model's displacement.
    let c = kinematics::inverse(
        &d,
        Pose {
            theta0: 0.0,
            rho: d.task.rho_min,
            z: d.task.z_min,
        },
    )
    .unwrap();
    let e = calibration::exact_dp_um(&d, &c, &truth).unwrap().norm();
    assert!(ba.nodes_before[0] >= e - 1e-9);
}

#[test]
fn an_instrument_export_reads_to_the_same_fit_as_the_plain_file() {
    let d = Design::default();
    let truth = calibration::random_body(5, 20.0);
    let poses = calibration::default_poses(&d, 6, 4);
    let m = calibration::measure(&d, &poses, &truth, 0.5, 3).unwrap();
    let plain = io::parse_csv(&io::write_csv(&m)).unwrap();
    // As a laser tracker's software writes it: a comment block, `;` with decimal commas,
    // metres, the columns in another order under their own names, a point id, an
    // uncertainty, a temperature and a time stamp.
    let mut text = String::from("# AT960 export\n# job 17, operator ab\n");
    text.push_str("Point;X [m];J2;Y [m];J1;Z [m];J3;sigma;Temp C;Time\n");
    for (i, r) in m.iter().enumerate() {
        let deg = r.motors.map(f64::to_degrees);
        let comma = |v: f64| format!("{v:e}").replace('.', ",");
        text.push_str(&format!(
            "P{};{};{};{};{};{};{};1,5;20,1;12:00:{:02}\n",
            i + 1,
            comma(r.p_mm[0] / 1000.0),
            comma(deg[1]),
            comma(r.p_mm[1] / 1000.0),
            comma(deg[0]),
            comma(r.p_mm[2] / 1000.0),
            comma(deg[2]),
            i % 60
        ));
        if i == 5 {
            text.push_str("# beam re-acquired\n");
        }
    }
    let layout = io::Layout {
        columns: io::Layout::parse_columns(
            "phi1=J1,phi2=J2,phi3=J3,x=X [m],y=Y [m],z=Z [m],u=sigma,id=Point",
        )
        .unwrap(),
        length_unit: io::LengthUnit::M,
        angle_unit: io::AngleUnit::Deg,
        u_unit: io::UncertaintyUnit::Um,
    };
    let read = io::parse_measurements(&text, &layout).unwrap();
    assert_eq!(read.ignored_columns, ["Temp C", "Time"]);
    assert_eq!(read.ids[0], "P1");
    assert_eq!(read.rows.len(), plain.len());
    for (a, b) in read.rows.iter().zip(&plain) {
        assert_eq!(a.u_um, Some([1.5; 3]));
        for k in 0..3 {
            assert!((a.motors[k] - b.motors[k]).abs() < 1e-12);
            assert!((a.p_mm[k] - b.p_mm[k]).abs() < 1e-9, "{a:?} {b:?}");
        }
    }
    // The same fit (the instrument's rows carry one uncertainty for all: the same weights).
    let strip = |rows: &[calibration::Measurement]| -> Vec<calibration::Measurement> {
        rows.iter()
            .map(|r| calibration::Measurement { u_um: None, ..*r })
            .collect()
    };
    let a = calibration::calibrate(&d, &strip(&read.rows)).unwrap();
    let b = calibration::calibrate(&d, &plain).unwrap();
    assert_eq!(a.rank, b.rank);
    assert!((a.residual_rms - b.residual_rms).abs() < 1e-6);
    for (x, y) in a.identified.iter().zip(&b.identified) {
        assert_eq!(x.0, y.0);
        // Equal to a thousandth of the value's own standard deviation (the inputs differ by
        // the decimal round trip, ~1e-9 mm; the fit stops at its convergence tolerance).
        assert!((x.1 - y.1).abs() < 1e-3 * y.2, "{x:?} {y:?}");
    }
    // Tabs; per-axis uncertainties; the contract's names in any order. Units follow the
    // column (docs/cli.md "Reading files"): x_mm is in mm and phi1_deg in degrees whatever
    // --length-unit and --angle-unit say (they are for mapped columns).
    let mut tabbed =
        String::from("z_mm\tid\tphi3_deg\tux_um\tx_mm\tuy_um\tphi1_deg\tuz_um\ty_mm\tphi2_deg\n");
    for (i, r) in m.iter().enumerate() {
        let (p, a) = (r.p_mm, r.motors.map(f64::to_degrees));
        tabbed.push_str(&format!(
            "{:?}\tq{i}\t{:?}\t1\t{:?}\t2\t{:?}\t3\t{:?}\t{:?}\n",
            p[2], a[2], p[0], a[0], p[1], a[1]
        ));
    }
    let inches = io::Layout {
        length_unit: io::LengthUnit::In,
        angle_unit: io::AngleUnit::Rad,
        ..Default::default()
    };
    let read = io::parse_measurements(&tabbed, &inches).unwrap();
    assert!(read.ignored_columns.is_empty());
    assert_eq!(read.rows[0].u_um, Some([1.0, 2.0, 3.0]));
    for (a, b) in read.rows.iter().zip(&plain) {
        for k in 0..3 {
            assert!((a.motors[k] - b.motors[k]).abs() < 1e-12);
            assert!((a.p_mm[k] - b.p_mm[k]).abs() < 1e-9);
        }
    }
    // Errors name the line and the file's own column.
    let bad = text.replacen("P3;", "P3;abc", 1);
    let e = io::parse_measurements(&bad, &layout).unwrap_err();
    assert!(e.contains("line 6 (row 3): X [m]"), "{e}");
    let e = io::parse_measurements(&text, &io::Layout::default()).unwrap_err();
    assert!(e.contains("no column 'phi1_deg'"), "{e}");
    for (cols, says) in [
        ("phi1=J1,phi1=J2", "twice"),
        ("theta=J1", "not one of"),
        ("phi1", "ROLE=NAME"),
    ] {
        let e = io::Layout::parse_columns(cols).unwrap_err();
        assert!(e.contains(says), "{cols}: {e}");
    }
    let e = io::parse_measurements(&text.replace(";1,5;", ";-1;"), &layout).unwrap_err();
    assert!(e.contains("sigma -1 must be positive"), "{e}");
}

/// The rms (µm) over `poses` of the calibrated machine's P against the true machine's.
fn held_out_rms(
    d: &Design,
    poses: &[kinematics::Configuration],
    body: &[f64],
    truth: &[f64],
) -> f64 {
    let sq: f64 = poses
        .iter()
        .map(|c| {
            let a = calibration::exact_p(d, c, body).unwrap();
            let b = calibration::exact_p(d, c, truth).unwrap();
            ((a - b) * 1e3).norm_squared()
        })
        .sum();
    (sq / poses.len() as f64).sqrt()
}

#[test]
fn stated_uncertainties_weight_the_fit_and_chi2_says_they_hold() {
    let d = Design::default();
    let truth = calibration::random_body(7, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let held_out = calibration::default_poses(&d, 7, 5);
    let (mut better, mut n) = (0, 0);
    for seed in 0..4u64 {
        // A third of the poses measured ten times worse, and said so.
        let lo = calibration::measure(&d, &poses, &truth, 1.0, 2 * seed + 1).unwrap();
        let hi = calibration::measure(&d, &poses, &truth, 10.0, 2 * seed + 2).unwrap();
        let stated: Vec<calibration::Measurement> = (0..poses.len())
            .map(|i| {
                let (r, u) = if i % 3 == 0 {
                    (hi[i], 10.0)
                } else {
                    (lo[i], 1.0)
                };
                calibration::Measurement {
                    u_um: Some([u; 3]),
                    ..r
                }
            })
            .collect();
        let unstated: Vec<calibration::Measurement> = stated
            .iter()
            .map(|r| calibration::Measurement { u_um: None, ..*r })
            .collect();
        let weighted = calibration::calibrate(&d, &stated).unwrap();
        let plain = calibration::calibrate(&d, &unstated).unwrap();
        assert!(plain.chi2_per_dof.is_none());
        let chi2 = weighted.chi2_per_dof.unwrap();
        assert!((0.6..1.6).contains(&chi2), "χ²/dof {chi2}");
        let w = held_out_rms(&d, &held_out, &weighted.body, &truth);
        let p = held_out_rms(&d, &held_out, &plain.body, &truth);
        better += usize::from(w < p);
        n += 1;
    }
    assert_eq!(
        better, n,
        "the weighted fit predicts the held-out poses better every time"
    );
    // Stated for some rows only: the row without is named.
    let mut m = calibration::measure(&d, &poses[..10], &truth, 0.0, 0).unwrap();
    for r in &mut m[..4] {
        r.u_um = Some([1.0; 3]);
    }
    let e = calibration::calibrate(&d, &m).unwrap_err().to_string();
    assert!(e.starts_with("row 5:") && e.contains("uncertainty"), "{e}");
}

/// `m` with a gross error of `mm` in a random direction at each of `rows`.
fn with_gross_errors(
    m: &[calibration::Measurement],
    rows: &[usize],
    mm: f64,
    seed: u64,
) -> Vec<calibration::Measurement> {
    let mut out = m.to_vec();
    for (j, &i) in rows.iter().enumerate() {
        // A direction from the seed (golden-angle spiral, no RNG needed).
        let t = (seed as f64 + 1.0) * 2.399_963 * (j as f64 + 1.0);
        let z = ((j as f64 + 0.5) / rows.len() as f64) * 2.0 - 1.0;
        let r = (1.0 - z * z).sqrt();
        let dir = [r * t.cos(), r * t.sin(), z];
        for (p, d) in out[i].p_mm.iter_mut().zip(dir) {
            *p += mm * d;
        }
    }
    out
}

#[test]
fn three_gross_errors_among_sixty_poses_are_exactly_the_ones_rejected() {
    let d = Design::default();
    let truth = calibration::random_body(9, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let held_out = calibration::default_poses(&d, 7, 5);
    let never = |_: usize| true;
    for seed in 0..3u64 {
        let clean = calibration::measure(&d, &poses, &truth, 1.0, seed).unwrap();
        let bad_rows = [7 + seed as usize, 31, 52 - seed as usize];
        let m = with_gross_errors(&clean, &bad_rows, 1.0, seed);
        let fit = calibration::calibrate_robust(&d, &m, Options::default(), true, &never).unwrap();
        let mut rows: Vec<usize> = fit.rejected.iter().map(|r| r.row - 1).collect();
        rows.sort();
        assert_eq!(rows, bad_rows, "seed {seed}: {:?}", fit.rejected);
        for r in &fit.rejected {
            assert!((900.0..1100.0).contains(&r.residual_um), "{r:?}");
        }
        // As good on held-out poses as the fit to the 57 clean ones.
        let kept: Vec<calibration::Measurement> = (0..60)
            .filter(|i| !bad_rows.contains(i))
            .map(|i| clean[i])
            .collect();
        let reference = calibration::calibrate(&d, &kept).unwrap();
        let a = held_out_rms(&d, &held_out, &fit.cal.body, &truth);
        let b = held_out_rms(&d, &held_out, &reference.body, &truth);
        assert!(
            (a - b).abs() <= 0.1 * b,
            "seed {seed}: held-out {a} vs {b} µm"
        );
        // Without the rule the gross errors spoil it.
        let off = calibration::calibrate_robust(&d, &m, Options::default(), false, &never).unwrap();
        assert!(off.rejected.is_empty());
        assert!(held_out_rms(&d, &held_out, &off.cal.body, &truth) > 5.0 * b);
    }
}

#[test]
fn clean_data_of_its_stated_noise_and_noise_free_data_are_never_rejected() {
    let d = Design::default();
    let poses = calibration::default_poses(&d, 10, 6);
    let never = |_: usize| true;
    for seed in 0..20u64 {
        let truth = calibration::random_body(100 + seed, 20.0);
        let m: Vec<calibration::Measurement> = calibration::measure(&d, &poses, &truth, 0.5, seed)
            .unwrap()
            .into_iter()
            .map(|r| calibration::Measurement {
                u_um: Some([0.5; 3]),
                ..r
            })
            .collect();
        let fit = calibration::calibrate_robust(&d, &m, Options::default(), true, &never).unwrap();
        assert!(fit.rejected.is_empty(), "seed {seed}: {:?}", fit.rejected);
    }
    let m = calibration::measure(&d, &poses, &calibration::random_body(3, 20.0), 0.0, 0).unwrap();
    let fit = calibration::calibrate_robust(&d, &m, Options::default(), true, &never).unwrap();
    assert!(fit.rejected.is_empty(), "{:?}", fit.rejected);
}

#[test]
fn held_out_validation_and_the_correlated_pairs() {
    let d = Design::default();
    let truth = calibration::random_body(21, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let m = calibration::measure(&d, &poses, &truth, 1.0, 4).unwrap();
    let cal = calibration::calibrate(&d, &m).unwrap();
    let held = plan::random_poses(&d, GridSize { nr: 36, nz: 21 }, 40, 7);
    let hm = calibration::measure(&d, &held, &truth, 1.0, 8).unwrap();
    let v = calibration::validate(&d, &cal, &hm).unwrap();
    assert_eq!(v.poses, 40);
    assert!(v.improvement > 0.9, "{v:?}");
    // The nominal figures are the exact model's forward kinematics at the commanded angles,
    // computed here from the kinematics alone.
    let nominal: Vec<f64> = hm
        .iter()
        .map(|r| {
            let c = kinematics::forward(&d, kinematics::MotorAngles(r.motors)).unwrap();
            let p = c.frame.to_world(&c.local.p);
            (Vec3::from(r.p_mm) - p).norm() * 1e3
        })
        .collect();
    let rms = (nominal.iter().map(|x| x * x).sum::<f64>() / nominal.len() as f64).sqrt();
    let max = nominal.iter().copied().fold(0.0, f64::max);
    assert!(
        (v.nominal.rms_um - rms).abs() < 1e-9 * rms,
        "{} {rms}",
        v.nominal.rms_um
    );
    assert!((v.nominal.max_um - max).abs() < 1e-9 * max);
    assert_eq!(v.improvement, 1.0 - v.calibrated.rms_um / v.nominal.rms_um);
    // Correlated pairs: ρ from the covariance, beyond 0.8, largest first, and every such
    // pair listed.
    let pairs = calibration::correlated(&cal, 0.8);
    let n = cal.identified.len();
    let mut count = 0;
    for i in 0..n {
        for j in i + 1..n {
            let c = &cal.covariance;
            let rho = c[(i, j)] / (c[(i, i)] * c[(j, j)]).sqrt();
            if rho.abs() > 0.8 {
                count += 1;
                let (a, b) = (cal.identified[i].0, cal.identified[j].0);
                assert!(pairs.iter().any(|p| p.0 == a && p.1 == b && p.2 == rho));
            }
        }
    }
    assert_eq!(pairs.len(), count);
    assert!(count > 0, "the default poses leave some pairs correlated");
    assert!(pairs.windows(2).all(|w| w[0].2.abs() >= w[1].2.abs()));
}

#[test]
fn the_prior_bounds_every_std_and_costs_no_accuracy() {
    let d = Design::default();
    let truth = calibration::random_body(13, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let held = plan::random_poses(&d, GridSize { nr: 36, nz: 21 }, 40, 5);
    let never = |_: usize| true;
    let m = calibration::measure(&d, &poses, &truth, 1.0, 6).unwrap();
    let hm = calibration::measure(&d, &held, &truth, 1.0, 7).unwrap();
    let plain = calibration::calibrate(&d, &m).unwrap();
    // Without a prior the weakest directions are noise: thousands of µm/µrad.
    let worst = plain.identified.iter().map(|x| x.2).fold(0.0, f64::max);
    assert!(worst > 100.0, "{worst}");
    let (tau, cv_rms) = calibration::choose_prior(&d, &m, Options::default(), &never).unwrap();
    assert!(calibration::identify::PRIOR_GRID.contains(&tau[0]) && tau[0] == tau[1]);
    assert!(cv_rms.is_finite() && cv_rms > 0.0);
    let map = calibration::calibrate_with(
        &d,
        &m,
        Options {
            prior: Some(tau),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(
        map.identified.len(),
        N_PARAMS,
        "the MAP fit estimates all 60"
    );
    for (k, v, s) in &map.identified {
        assert!(
            s.is_finite() && *s < 100.0,
            "{}: {v} ± {s}",
            calibration::param_names()[*k]
        );
    }
    let a = calibration::validate(&d, &map, &hm)
        .unwrap()
        .calibrated
        .rms_um;
    let b = calibration::validate(&d, &plain, &hm)
        .unwrap()
        .calibrated
        .rms_um;
    assert!(
        a <= 1.05 * b,
        "held-out rms with the prior {a} µm, without {b} µm"
    );
    // Noise-free data: the prior `auto` chooses for it changes the held-out rms by under
    // 0.01 µm.
    let clean = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    let clean_held = calibration::measure(&d, &held, &truth, 0.0, 0).unwrap();
    let plain = calibration::calibrate(&d, &clean).unwrap();
    let (tau, _) = calibration::choose_prior(&d, &clean, Options::default(), &never).unwrap();
    let map = calibration::calibrate_with(
        &d,
        &clean,
        Options {
            prior: Some(tau),
            ..Default::default()
        },
    )
    .unwrap();
    let a = calibration::validate(&d, &map, &clean_held)
        .unwrap()
        .calibrated
        .rms_um;
    let b = calibration::validate(&d, &plain, &clean_held)
        .unwrap()
        .calibrated
        .rms_um;
    assert!((a - b).abs() < 0.01, "noise-free: {a} vs {b} µm");
}

#[test]
fn with_a_prior_and_no_stated_uncertainty_the_outlier_floor_is_in_micrometres() {
    // Noise-free measurements of a known machine, one pose off by 0.003 µm: far below the
    // rule's floor of 0.01 µm (× 5), so nothing is set aside. On 7656c81 the floor was
    // applied in units of the fit's σ̂ (here ~1e-4 µm), and the pose was rejected.
    let d = Design::default();
    let truth = calibration::random_body(21, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let mut m = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    m[17].p_mm[0] += 0.003e-3;
    let never = |_: usize| true;
    let options = Options {
        prior: Some([20.0, 20.0]),
        ..Options::default()
    };
    let fit = calibration::calibrate_robust(&d, &m, options, true, &never).unwrap();
    assert!(fit.rejected.is_empty(), "{:?}", fit.rejected);
    assert!(fit.cal.loo_unit_um > 0.0 && fit.cal.loo_unit_um < 0.01);
    // A gross error is still found with the prior.
    m[17].p_mm[0] += 1.0;
    let fit = calibration::calibrate_robust(&d, &m, options, true, &never).unwrap();
    assert_eq!(fit.rejected.iter().map(|r| r.row).collect::<Vec<_>>(), [18]);
}
