//! Kinematics: round trips (proptest), a hand-worked configuration, θ0 independence of
//! local-frame quantities, unreachable poses.

use fullcircle_core::design::Design;
use fullcircle_core::error_model::{ErrorMaps, PrimitiveErrors, exact};
use fullcircle_core::kinematics::{self, Chain, KinematicsError, MotorAngles, Pose, wrap_2pi};
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};

fn angle_close(a: f64, b: f64, tol: f64) -> bool {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d) <= tol
}

fn default_pose() -> impl Strategy<Value = Pose> {
    let d = Design::default();
    (
        0.0..TAU,
        d.task.rho_min..=d.task.rho_max,
        d.task.z_min..=d.task.z_max,
    )
        .prop_map(|(theta0, rho, z)| Pose { theta0, rho, z })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// FK(IK(p)) = p to 1e-9 mm.
    #[test]
    fn fk_of_ik_is_identity(pose in default_pose()) {
        let d = Design::default();
        let config = kinematics::inverse(&d, pose).unwrap();
        let back = kinematics::forward(&d, config.motors()).unwrap();
        let (p, q) = (pose.xyz(), back.pose.xyz());
        prop_assert!((p - q).norm() < 1e-9, "{p} vs {q}");
        prop_assert!(angle_close(back.pose.theta0, pose.theta0, 1e-9));
    }

    /// IK(FK(φ)) = φ to 1e-9 rad, for motor angles given with any wrapping.
    #[test]
    fn ik_of_fk_is_identity(pose in default_pose(), k1 in -3i32..3, k2 in -3i32..3, k3 in -3i32..3) {
        let d = Design::default();
        let phi = kinematics::inverse(&d, pose).unwrap().motors().0;
        let wrapped = MotorAngles([
            phi[0] + TAU * k1 as f64,
            phi[1] + TAU * k2 as f64,
            phi[2] + TAU * k3 as f64,
        ]);
        let config = kinematics::forward(&d, wrapped).unwrap();
        let again = kinematics::inverse(&d, config.pose).unwrap().motors().0;
        for i in 0..3 {
            prop_assert!(angle_close(again[i], phi[i], 1e-9), "φ{}: {} vs {}", i + 1, again[i], phi[i]);
            prop_assert!((0.0..TAU).contains(&again[i]));
        }
    }

    /// The world joint points, rotated back by θ0, are the local geometry; and the exact
    /// solver (which works in world coordinates) gives the same local-frame pose error at
    /// every θ0.
    #[test]
    fn local_frame_quantities_do_not_depend_on_theta0(
        pose in default_pose(), theta0b in 0.0..TAU, e in prop::array::uniform3(-2.0..2.0f64)
    ) {
        let d = Design::default();
        let a = kinematics::inverse(&d, pose).unwrap();
        let b = kinematics::inverse(&d, Pose { theta0: theta0b, ..pose }).unwrap();
        let (wa, wb) = (a.world(), b.world());
        for i in 0..3 {
            for (va, vb) in [(wa.c[i], wb.c[i]), (wa.a[i], wb.a[i]), (wa.w[i], wb.w[i]), (wa.n[i], wb.n[i])] {
                let la = a.frame.to_local(&va);
                let lb = b.frame.to_local(&vb);
                prop_assert!((la - lb).norm() < 1e-9);
            }
        }
        prop_assert_eq!(a.betas().map(|x| (x * 1e9).round()), b.betas().map(|x| (x * 1e9).round()));
        let ma = ErrorMaps::new(&d, &a).unwrap();
        let mb = ErrorMaps::new(&d, &b).unwrap();
        prop_assert!((ma.position - mb.position).amax() < 1e-9);
        let mut errs = PrimitiveErrors::default();
        errs.chain1.db_r = e[0];
        errs.chain2.uc_r = 5.0 * e[1];
        errs.chain2.uc_t = -3.0 * e[1];
        errs.chain3.da_t = e[2];
        errs.chain3.dl2_1 = e[1];
        let xa = exact::solve(&d, &a, &errs).unwrap();
        let xb = exact::solve(&d, &b, &errs).unwrap();
        prop_assert!((xa.dr_um - xb.dr_um).norm() < 1e-6, "{} vs {}", xa.dr_um, xb.dr_um);
        prop_assert!((xa.theta_urad - xb.theta_urad).norm() < 1e-6);
    }
}

/// ρ = 500 mm, z = 100 mm, default design, worked by hand from docs/model.md §2:
///
/// chains 1/2: d = √(500² + 60²) = √253600 = 503.587132 mm, α = atan2(60, 500) =
/// 0.1194289 rad; acos argument (500² + 60² + 100² + 325² − 425²)/(2·325·d) =
/// 188600 / 327331.64 = 0.5761741, acos = 0.9569018 rad, so θ1 = 1.0763307 rad =
/// 61.660879°, θ2 = 298.339121°.
///
/// chain 3: X = 500 − 80 = 420, Y = 100 + 40 − 50 = 90, D3 = √184500 = 429.534632 mm;
/// argument (300² + 184500 − 325²)/(2·300·D3) = 168875/257720.78 = 0.6552634;
/// θ3 = atan2(90, 420) + acos(0.6552634) = 0.2110933 + 0.8562982 = 61.155130°.
///
/// β by the law of cosines: cos β1 = (325² + 425² − |A1|²)/(2·325·425) with |A1|² =
/// 500² + 60² + 100² = 263600, so cos β1 = 22650/276250 = 0.0819910, β1 = 85.29699°;
/// cos β3 = (300² + 325² − D3²)/(2·300·325) = 11125/195000 = 0.0570513, β3 = 86.72943°.
#[test]
fn hand_worked_configuration() {
    let d = Design::default();
    let c = kinematics::inverse(
        &d,
        Pose {
            theta0: 0.0,
            rho: 500.0,
            z: 100.0,
        },
    )
    .unwrap();
    let deg = c.theta.map(f64::to_degrees);
    assert!((deg[0] - 61.660879).abs() < 1e-5, "{deg:?}");
    assert!((deg[1] - 298.339121).abs() < 1e-5);
    assert!((deg[2] - 61.155130).abs() < 1e-5);
    let beta = c.betas().map(f64::to_degrees);
    assert!((beta[0] - 85.29699).abs() < 1e-4, "{beta:?}");
    assert!((beta[1] - 85.29699).abs() < 1e-4);
    assert!((beta[2] - 86.72943).abs() < 1e-4);
    // Motor angles at θ0 = 30°: φ1 = 91.660879°, φ2 = 328.339121°, φ3 = θ3.
    let c30 = kinematics::inverse(
        &d,
        Pose {
            theta0: 30f64.to_radians(),
            rho: 500.0,
            z: 100.0,
        },
    )
    .unwrap();
    let phi = c30.motors().0.map(f64::to_degrees);
    assert!((phi[0] - 91.660879).abs() < 1e-5, "{phi:?}");
    assert!((phi[1] - 328.339121).abs() < 1e-5);
    assert!((phi[2] - 61.155130).abs() < 1e-5);
    // Every strut has its length.
    let w = c30.world();
    for i in 0..3 {
        let s = w.struts(i, d.e());
        for j in 0..2 {
            assert!(((s.a[j] - s.c[j]).norm() - d.strut_length(i)).abs() < 1e-10);
        }
    }
}

#[test]
fn unreachable_names_the_chain() {
    let d = Design::default();
    // Too far out for chains 1/2 (l1 + l2 = 750 mm).
    let e = kinematics::inverse(
        &d,
        Pose {
            theta0: 0.0,
            rho: 900.0,
            z: 0.0,
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::OutOfReach {
                chain: Chain::Chains12,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("chains 1 and 2"));
    // High above chain 3's reach while chains 1/2 still reach.
    let e = kinematics::inverse(
        &d,
        Pose {
            theta0: 0.0,
            rho: 420.0,
            z: 500.0,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("chain"), "{e}");
    // On the axis.
    assert!(matches!(
        Pose::from_xyz(0.0, 0.0, 10.0),
        Err(KinematicsError::OnAxis { .. })
    ));
    // NaN never passes.
    assert!(Pose::from_xyz(f64::NAN, 1.0, 1.0).is_err());
    assert!(
        kinematics::inverse(
            &d,
            Pose {
                theta0: 0.0,
                rho: f64::NAN,
                z: 0.0
            }
        )
        .is_err()
    );
}

#[test]
fn motor_angles_out_of_range_are_refused() {
    let d = Design::default();
    // φ1 = φ2: θ1 = 0.
    assert!(kinematics::forward(&d, MotorAngles([1.0, 1.0, 1.0])).is_err());
    // θ3 outside (0, π).
    assert!(kinematics::forward(&d, MotorAngles([2.0, 4.0, -0.5])).is_err());
    assert!(kinematics::forward(&d, MotorAngles([2.0, 4.0, PI + 0.1])).is_err());
    assert!(kinematics::forward(&d, MotorAngles([f64::INFINITY, 4.0, 1.0])).is_err());
    // −0.0 == 0.0 holds, so compare the sign and the printed text: "-0.0000°" must not be.
    for a in [-0.0, 0.0, -TAU, TAU, -1e-300] {
        let w = wrap_2pi(a);
        assert!(
            w.is_sign_positive() && (0.0..TAU).contains(&w),
            "wrap_2pi({a}) = {w}"
        );
    }
    assert_eq!(format!("{:.4}", wrap_2pi(-0.0).to_degrees()), "0.0000");
}

#[test]
fn default_task_section_matches_model_beta_ranges() {
    // docs/model.md §1: over the task section β1 ∈ [45.8°, 130.6°], β3 ∈ [41.0°, 148.0°].
    use fullcircle_core::analysis::workspace::{GridSize, Reachability, TaskGrid};
    let d = Design::default();
    let r = Reachability::of(&d, &TaskGrid::new(&d, GridSize::new(71, 41).unwrap()));
    assert_eq!(r.reachable, r.nodes);
    assert!(
        (r.beta12_range_deg.0 - 45.8).abs() < 0.05,
        "{:?}",
        r.beta12_range_deg
    );
    assert!((r.beta12_range_deg.1 - 130.6).abs() < 0.05);
    assert!(
        (r.beta3_range_deg.0 - 41.0).abs() < 0.05,
        "{:?}",
        r.beta3_range_deg
    );
    assert!((r.beta3_range_deg.1 - 148.0).abs() < 0.05);
}

/// The grid analyses' transcendental-free geometry (`local_at`) is the inverse kinematics'
/// (`inverse(…).local`) to rounding, and reaches exactly the same nodes — over a grid
/// reaching past the task section on every side, for the default design and variant B.
#[test]
fn local_at_is_the_inverse_kinematics_geometry_and_reaches_the_same_nodes() {
    let b = fullcircle_core::design::Design::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/variant-b.toml"),
    )
    .unwrap();
    for d in [Design::default(), b] {
        let (mut reached, mut refused) = (0, 0);
        for i in 0..=60 {
            for j in 0..=40 {
                let rho = -50.0 + 900.0 * i as f64 / 60.0;
                let z = -300.0 + 800.0 * j as f64 / 40.0;
                let exact = kinematics::inverse(
                    &d,
                    Pose {
                        theta0: 0.0,
                        rho,
                        z,
                    },
                );
                match (exact, kinematics::local_at(&d, rho, z)) {
                    (Ok(c), Ok(g)) => {
                        reached += 1;
                        let (x, y) = (&c.local, &g);
                        for (p, q) in [(x.p, y.p)]
                            .into_iter()
                            .chain(x.a.iter().copied().zip(y.a))
                            .chain(x.c.iter().copied().zip(y.c))
                            .chain(x.u.iter().copied().zip(y.u))
                            .chain(x.w.iter().copied().zip(y.w))
                        {
                            assert!(
                                (p - q).norm() <= 1e-9 * (1.0 + p.norm()),
                                "({rho}, {z}): {p} vs {q}"
                            );
                        }
                    }
                    (Err(e), Err(f)) => {
                        refused += 1;
                        assert_eq!(
                            std::mem::discriminant(&e),
                            std::mem::discriminant(&f),
                            "({rho}, {z})"
                        );
                    }
                    (a, b) => panic!(
                        "({rho}, {z}): inverse {:?} but local_at {:?}",
                        a.is_ok(),
                        b.is_ok()
                    ),
                }
            }
        }
        assert!(
            reached > 500 && refused > 100,
            "{reached} reached, {refused} refused"
        );
    }
}
