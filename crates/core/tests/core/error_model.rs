//! The first-order maps (docs/model.md §5) against the exact perturbed solver (§4), which is the
//! independent truth; inert columns; singular and non-convergent cases.

use fullcircle_core::design::Design;
use fullcircle_core::error_model::exact::{self, ChainPrimitives, ExactError};
use fullcircle_core::error_model::sources::{self, N_POSITION};
use fullcircle_core::error_model::{ErrorMaps, PrimitiveErrors};
use fullcircle_core::kinematics::{self, Configuration, Pose, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn config(rho: f64, z: f64, theta0: f64) -> Configuration {
    kinematics::inverse(&Design::default(), Pose { theta0, rho, z }).unwrap()
}

/// Random primitives: lengths uniform in ±`len_um` µm, angles in ±`ang_urad` µrad.
fn random_primitives(rng: &mut ChaCha8Rng, len_um: f64, ang_urad: f64) -> PrimitiveErrors {
    let mut e = PrimitiveErrors::default();
    for i in 0..3 {
        let c = e.chain_mut(i);
        let mut l = || rng.random_range(-len_um..=len_um);
        *c = ChainPrimitives {
            db_r: l(),
            db_t: l(),
            db_z: l(),
            dl1: l(),
            de_c: l(),
            da_r: l(),
            da_t: l(),
            da_z: l(),
            de_a: l(),
            dl2_1: l(),
            dl2_2: l(),
            ..Default::default()
        };
        let mut a = || rng.random_range(-ang_urad..=ang_urad);
        c.ub_r = a();
        c.ub_t = a();
        c.ub_z = a();
        c.uc_r = a();
        c.uc_t = a();
        c.uc_z = a();
        c.ua_r = a();
        c.ua_t = a();
        c.ua_z = a();
    }
    e
}

fn scaled(e: &PrimitiveErrors, f: f64) -> PrimitiveErrors {
    let mut out = *e;
    for i in 0..3 {
        let c = out.chain_mut(i);
        for v in [
            &mut c.db_r,
            &mut c.db_t,
            &mut c.db_z,
            &mut c.ub_r,
            &mut c.ub_t,
            &mut c.ub_z,
            &mut c.dl1,
            &mut c.uc_r,
            &mut c.uc_t,
            &mut c.uc_z,
            &mut c.de_c,
            &mut c.da_r,
            &mut c.da_t,
            &mut c.da_z,
            &mut c.ua_r,
            &mut c.ua_t,
            &mut c.ua_z,
            &mut c.de_a,
            &mut c.dl2_1,
            &mut c.dl2_2,
        ] {
            *v *= f;
        }
    }
    out
}

/// Relative mismatch of the first-order prediction for (Δr, θ) separately.
fn mismatch(d: &Design, c: &Configuration, e: &PrimitiveErrors) -> (f64, f64) {
    let maps = ErrorMaps::new(d, c).unwrap();
    let x = exact::solve(d, c, e).unwrap();
    let (dr, th) = maps.apply(&e.sources());
    (
        (x.dr_um - dr).norm() / x.dr_um.norm(),
        (x.theta_urad - th).norm() / x.theta_urad.norm(),
    )
}

#[test]
fn first_order_agrees_with_exact_to_second_order() {
    let d = Design::default();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for trial in 0..40 {
        let rho = rng.random_range(d.task.rho_min..=d.task.rho_max);
        let z = rng.random_range(d.task.z_min..=d.task.z_max);
        let theta0 = rng.random_range(0.0..std::f64::consts::TAU);
        let c = config(rho, z, theta0);
        let e = random_primitives(&mut rng, 1.0, 10.0);
        let (mr, mt) = mismatch(&d, &c, &e);
        assert!(
            mr < 1e-3 && mt < 1e-3,
            "trial {trial}: mismatch {mr:e}, {mt:e}"
        );
        let (hr, ht) = mismatch(&d, &c, &scaled(&e, 0.5));
        // The absolute mismatch is second order: halving the errors quarters it, so the
        // relative mismatch halves. Compare absolute mismatches directly:
        let abs = |e: &PrimitiveErrors| {
            let maps = ErrorMaps::new(&d, &c).unwrap();
            let x = exact::solve(&d, &c, e).unwrap();
            let (dr, th) = maps.apply(&e.sources());
            ((x.dr_um - dr).norm(), (x.theta_urad - th).norm())
        };
        let (a1, b1) = abs(&e);
        let (a2, b2) = abs(&scaled(&e, 0.5));
        let (ra, rb) = (a2 / a1, b2 / b1);
        assert!(
            (0.2..0.3).contains(&ra),
            "trial {trial}: position ratio {ra} ({a1:e} -> {a2:e})"
        );
        assert!(
            (0.2..0.3).contains(&rb),
            "trial {trial}: orientation ratio {rb} ({b1:e} -> {b2:e})"
        );
        assert!(hr < mr && ht < mt);
    }
}

/// Realises a unit value of source `k` on primitives (docs/model.md §5): `Δld` as strut lengths
/// `±h/2`, `Δla` as both struts `+h`, `Δg` as `δe_C`, `c` as `u_C`, and `u_B` at fixed `c`
/// (u_B = h, u_C = −h).
fn realise(k: usize, h: f64) -> PrimitiveErrors {
    let mut e = PrimitiveErrors::default();
    let name = sources::source_name(k);
    let chain = if let Some(i) = name.strip_prefix("dl1_") {
        i.parse::<usize>().unwrap() - 1
    } else {
        name.chars().find(char::is_ascii_digit).unwrap() as usize - '1' as usize
    };
    let c = e.chain_mut(chain);
    let axis = name.rsplit('_').next().unwrap();
    let set3 = |v: f64, r: &mut f64, t: &mut f64, z: &mut f64| match axis {
        "r" => *r = v,
        "t" => *t = v,
        _ => *z = v,
    };
    if name.starts_with("dla") {
        c.dl2_1 = h;
        c.dl2_2 = h;
    } else if name.starts_with("dld") {
        c.dl2_1 = h / 2.0;
        c.dl2_2 = -h / 2.0;
    } else if name.starts_with("dg") {
        c.de_c = h;
    } else if name.starts_with("dl1_") {
        c.dl1 = h;
    } else if name.starts_with("db") {
        set3(h, &mut c.db_r, &mut c.db_t, &mut c.db_z);
    } else if name.starts_with("da") {
        set3(h, &mut c.da_r, &mut c.da_t, &mut c.da_z);
    } else if name.starts_with("uB") {
        set3(h, &mut c.ub_r, &mut c.ub_t, &mut c.ub_z);
        set3(-h, &mut c.uc_r, &mut c.uc_t, &mut c.uc_z);
    } else if name.starts_with('c') {
        set3(h, &mut c.uc_r, &mut c.uc_t, &mut c.uc_z);
    } else {
        panic!("unknown source {name}");
    }
    e
}

/// Every column of `J_θ` and `J_r`, one source at a time, equals the central difference of
/// the exact solver.
#[test]
fn every_column_matches_central_differences_of_exact() {
    let d = Design::default();
    for &(rho, z, th0) in &[
        (300.0, 0.0, 0.3),
        (475.0, 100.0, 2.0),
        (650.0, 200.0, 5.0),
        (400.0, 170.0, 4.1),
    ] {
        let c = config(rho, z, th0);
        let maps = ErrorMaps::new(&d, &c).unwrap();
        let scale_r = maps.position.amax();
        let scale_t = maps.orientation.amax();
        for k in 0..48 {
            let h = 0.5; // µm or µrad
            let p = exact::solve(&d, &c, &realise(k, h)).unwrap();
            let m = exact::solve(&d, &c, &realise(k, -h)).unwrap();
            let col_r: Vec3 = (p.dr_um - m.dr_um) / (2.0 * h);
            let col_t: Vec3 = (p.theta_urad - m.theta_urad) / (2.0 * h);
            let jr: Vec3 = maps.position.column(k).into_owned();
            assert!(
                (col_r - jr).amax() < 1e-6 * scale_r,
                "{} at ({rho},{z}): J_r {jr} vs {col_r}",
                sources::source_name(k)
            );
            let jt: Vec3 = if k >= N_POSITION {
                maps.orientation.column(k - N_POSITION).into_owned()
            } else {
                Vec3::zeros()
            };
            assert!(
                (col_t - jt).amax() < 1e-6 * scale_t,
                "{} at ({rho},{z}): J_θ {jt} vs {col_t}",
                sources::source_name(k)
            );
        }
    }
}

#[test]
fn inert_columns_are_exactly_zero() {
    let d = Design::default();
    let orient_inert = ["c1_z", "c2_z", "c3_t", "dg3"];
    let pos_inert = ["db3_t", "da3_t", "uB3_r", "uB3_z"];
    for i in 0..8 {
        for j in 0..5 {
            let rho = 300.0 + 50.0 * i as f64;
            let z = 50.0 * j as f64;
            let c = config(rho, z, 1.234 * (i + j) as f64);
            let m = ErrorMaps::new(&d, &c).unwrap();
            for name in orient_inert {
                let k = sources::source_index(name).unwrap();
                for r in 0..3 {
                    assert_eq!(m.orientation[(r, k - N_POSITION)], 0.0, "{name} θ row {r}");
                    assert_eq!(m.position[(r, k)], 0.0, "{name} Δr row {r}");
                }
            }
            for name in pos_inert {
                let k = sources::source_index(name).unwrap();
                for r in 0..3 {
                    assert_eq!(m.position[(r, k)], 0.0, "{name} Δr row {r}");
                }
            }
            // Chain-3 sources do not tilt the platform.
            for k in 10..15 {
                assert_eq!(m.orientation[(0, k)], 0.0);
                assert_eq!(m.orientation[(1, k)], 0.0);
            }
            let zero = m.zero_columns();
            for name in orient_inert.iter().chain(pos_inert.iter()) {
                assert!(zero[sources::source_index(name).unwrap()], "{name}");
            }
            // Δg of chains 1, 2 vanish only on z = 0.
            let dg1 = sources::source_index("dg1").unwrap();
            assert_eq!(zero[dg1], z == 0.0, "dg1 at z = {z}");
            // Sources that are not inert somewhere have a real effect here.
            for name in [
                "dld1", "dld3", "c3_r", "c3_z", "c1_r", "dla3", "db3_r", "uB3_t",
            ] {
                assert!(
                    !zero[sources::source_index(name).unwrap()],
                    "{name} at ({rho}, {z})"
                );
            }
        }
    }
}

#[test]
fn exact_solver_names_the_reason_it_stopped() {
    let d = Design::default();
    let c = config(500.0, 100.0, 0.0);
    // The iteration limit: errors that Newton needs more than one step for, allowed one.
    let mut e = PrimitiveErrors::default();
    e.chain1.dl2_1 = 50.0;
    e.chain3.uc_r = 200.0;
    e.chain2.db_z = -80.0;
    let full = exact::solve(&d, &c, &e).unwrap();
    assert!(full.iterations >= 2, "{}", full.iterations);
    let err = exact::solve_limited(&d, &c, &e, 1).unwrap_err();
    assert!(
        matches!(err, ExactError::NotConverged { iterations: 1, residual_mm }
            if residual_mm.is_finite() && residual_mm > exact::RESIDUAL_TOL_MM),
        "{err:?}"
    );
    assert!(
        err.to_string().contains("did not converge in 1 iterations"),
        "{err}"
    );
    // A non-finite residual: an error so large that the geometry overflows f64.
    let mut e = PrimitiveErrors::default();
    e.chain1.db_r = 1e306;
    let err = exact::solve(&d, &c, &e).unwrap_err();
    assert!(
        matches!(err, ExactError::NonFiniteResidual { iteration: 0 }),
        "{err:?}"
    );
    assert!(err.to_string().contains("not a finite number"), "{err}");
    // A singular Jacobian: with no joint spacing the two struts of every parallelogram
    // coincide, so their rows of the Jacobian are equal.
    let mut flat = d.clone();
    flat.platform.joint_spacing = 0.0;
    let cf = kinematics::inverse(
        &flat,
        Pose {
            theta0: 0.0,
            rho: 500.0,
            z: 100.0,
        },
    )
    .unwrap();
    let mut e = PrimitiveErrors::default();
    e.chain1.dl2_1 = 1.0;
    let err = exact::solve(&flat, &cf, &e).unwrap_err();
    assert!(
        matches!(err, ExactError::SingularJacobian { iteration: 0, .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("Jacobian is singular"), "{err}");
    // A strut 300 m longer than anything can reach: the solver stops with a reason, no NaN.
    let mut e = PrimitiveErrors::default();
    e.chain3.dl2_1 = 3e8;
    assert!(exact::solve(&d, &c, &e).is_err());
    let mut e = PrimitiveErrors::default();
    e.chain2.da_z = f64::NAN;
    let err = exact::solve(&d, &c, &e).unwrap_err();
    assert!(err.to_string().contains("chain2.da_z"), "{err}");
    // Zero errors: zero pose error, at once.
    let x = exact::solve(&d, &c, &PrimitiveErrors::default()).unwrap();
    assert_eq!(x.iterations, 0);
    assert!(x.dr_um.norm() < 1e-9 && x.theta_urad.norm() < 1e-9);
}

#[test]
fn sources_lump_primitives_as_model_says() {
    let mut e = PrimitiveErrors::default();
    e.chain1.dl2_1 = 3.0;
    e.chain1.dl2_2 = 1.0;
    e.chain1.de_c = 5.0;
    e.chain1.de_a = 2.0;
    e.chain1.ub_r = 1.0;
    e.chain1.uc_r = 2.0;
    e.chain1.ua_r = 0.5;
    let s = e.sources();
    let at = |n: &str| s[sources::source_index(n).unwrap()];
    assert_eq!(at("dla1"), 2.0);
    assert_eq!(at("dld1"), 2.0);
    assert_eq!(at("dg1"), 3.0);
    assert_eq!(at("c1_r"), 2.5);
    assert_eq!(at("uB1_r"), 1.0);
}
