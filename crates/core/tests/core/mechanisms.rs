//! The numeric engine on mechanism files (docs/mechanisms.md) against the closed forms and
//! the hand-derived maps: every column of J_θ and J_r at every reachable node of a 36 × 21
//! section at θ0 ∈ {0, 2 rad}, for the default design and others; IK/FK round trips; the
//! numeric exact solution against today's exact solver; the file's one-line refusals.

use fullcircle_core::design::Design;
use fullcircle_core::error_model::exact::{self, ChainPrimitives};
use fullcircle_core::error_model::{ErrorMaps, PrimitiveErrors};
use fullcircle_core::generic::{self, Mechanism, MechanismError, MechanismFile, Solution};
use fullcircle_core::kinematics::{self, Pose, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use std::path::PathBuf;

fn asset(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/mechanisms")
        .join(name)
}

/// A design's mechanism, through the file's text (so the reader is on the path).
fn mechanism_of(design: &Design) -> Mechanism {
    let text = generic::export(design).unwrap().to_toml();
    Mechanism::from_toml(&text).unwrap()
}

/// Designs other than the default: every geometric field moved, each still mostly
/// reachable over its task section.
fn other_designs() -> Vec<Design> {
    let mut a = Design {
        name: "longer links, wider platform".into(),
        ..Default::default()
    };
    a.chain12.active_length = 350.0;
    a.chain12.strut_length = 440.0;
    a.platform.half_length = 75.0;
    a.platform.joint_spacing = 60.0;
    let mut b = Design {
        name: "raised chain 3".into(),
        ..Default::default()
    };
    b.chain3.pivot_height = 90.0;
    b.chain3.active_length = 320.0;
    b.chain3.strut_length = 340.0;
    b.platform.attach_height = 55.0;
    b.platform.attach_setback = 60.0;
    vec![a, b]
}

#[test]
fn the_shipped_file_is_the_default_designs_export() {
    let text = generic::export(&Design::default()).unwrap().to_toml();
    let path = asset("fullcircle.toml");
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &text).unwrap();
    }
    let shipped = std::fs::read_to_string(&path).expect("assets/mechanisms/fullcircle.toml");
    assert_eq!(shipped, text, "regenerate with UPDATE_SNAPSHOTS=1");
    let file = MechanismFile::parse(&shipped).unwrap();
    assert_eq!(file.primitive.len(), 60);
    assert_eq!(file.source.len(), 48);
    let m = file.build().unwrap();
    assert!(m.has_model_sources());
    // The file round-trips through its own writer.
    assert_eq!(MechanismFile::parse(&file.to_toml()).unwrap(), file);
}

/// Compares the numeric maps with the hand-derived ones: every entry relative to its map's
/// largest entry (the measure), the worst returned; and every column that is not
/// inert relative to its own largest entry, to 1e-9.
fn compare(num: &ErrorMaps, hand: &ErrorMaps) -> f64 {
    let t = (num.orientation - hand.orientation).amax() / hand.orientation.amax();
    let r = (num.position - hand.position).amax() / hand.position.amax();
    for k in 0..hand.orientation.ncols() {
        let h = hand.orientation.column(k);
        if h.amax() > 1e-6 * hand.orientation.amax() {
            assert!(
                (num.orientation.column(k) - h).amax() <= 1e-9 * h.amax(),
                "J_θ column {k}"
            );
        }
    }
    for k in 0..hand.position.ncols() {
        let h = hand.position.column(k);
        if h.amax() > 1e-6 * hand.position.amax() {
            assert!(
                (num.position.column(k) - h).amax() <= 1e-9 * h.amax(),
                "J_r column {k}"
            );
        }
    }
    t.max(r)
}

/// Sweeps a 36 × 21 section at θ0: the closed form and the numeric engine must agree on
/// which nodes are reachable, and their maps at every reachable one. Returns the count.
fn sweep(design: &Design, m: &Mechanism, theta0: f64) -> usize {
    let t = &design.task;
    let mut warm: Option<Solution> = None;
    let mut reached = 0;
    let mut worst = 0.0f64;
    for a in 0..36 {
        for b in 0..21 {
            // A serpentine order, so each node warm-starts from its neighbour.
            let b = if a % 2 == 0 { b } else { 20 - b };
            let rho = t.rho_min + (t.rho_max - t.rho_min) * a as f64 / 35.0;
            let z = t.z_min + (t.z_max - t.z_min) * b as f64 / 20.0;
            let pose = Pose { theta0, rho, z };
            let closed = kinematics::inverse(design, pose)
                .ok()
                .and_then(|c| ErrorMaps::new(design, &c).ok().map(|maps| (c, maps)));
            let numeric = m.ik(pose.xyz(), warm.as_ref());
            let (Some((config, hand)), Ok(sol)) = (&closed, &numeric) else {
                assert_eq!(
                    closed.is_some(),
                    numeric.is_ok(),
                    "{}: reachability differs at ρ = {rho}, z = {z}, θ0 = {theta0}: {:?}",
                    design.name,
                    numeric.as_ref().err()
                );
                continue;
            };
            warm = Some(*sol);
            // The numeric IK gives the closed form's motor angles.
            for k in 0..3 {
                let d = (sol.motors[k] - config.motors().0[k]).rem_euclid(TAU);
                assert!(d.min(TAU - d) < 1e-9, "motor {k} at ρ = {rho}, z = {z}");
            }
            // And its joint points on the task frame are §1's.
            let (g, h) = (m.configuration(sol).local, &config.local);
            assert!((g.p - h.p).amax() < 1e-9);
            for k in 0..3 {
                for (x, y) in [
                    (g.b, h.b),
                    (g.c, h.c),
                    (g.a, h.a),
                    (g.u, h.u),
                    (g.n, h.n),
                    (g.w, h.w),
                ] {
                    assert!(
                        (x[k] - y[k]).amax() < 1e-9,
                        "chain {k} at ρ = {rho}, z = {z}"
                    );
                }
            }
            let maps = m.maps(sol).unwrap();
            assert!(
                maps.lumping_residual < 1e-12,
                "lumping {}",
                maps.lumping_residual
            );
            let num = maps.to_error_maps(m).unwrap();
            let rel = compare(&num, hand);
            assert!(
                rel <= 1e-9,
                "{}: maps differ by {rel:e} of the largest entry at ρ = {rho}, z = {z}, θ0 = {theta0}",
                design.name
            );
            // The same inert columns (docs/model.md §5) where the hand maps have them.
            assert_eq!(num.zero_columns(), hand.zero_columns());
            worst = worst.max(rel);
            reached += 1;
        }
    }
    eprintln!(
        "{}: θ0 = {theta0}: {reached} nodes, worst {worst:.2e}",
        design.name
    );
    reached
}

#[test]
fn numeric_maps_equal_the_hand_derived_columns_of_the_default_design() {
    let design = Design::default();
    let m =
        Mechanism::from_toml(&std::fs::read_to_string(asset("fullcircle.toml")).unwrap()).unwrap();
    for theta0 in [0.0, 2.0] {
        // The default's task section is wholly reachable.
        assert_eq!(sweep(&design, &m, theta0), 36 * 21);
    }
}

#[test]
fn numeric_maps_equal_the_hand_derived_columns_of_other_designs() {
    for design in other_designs() {
        design.validate().unwrap();
        let m = mechanism_of(&design);
        for theta0 in [0.0, 2.0] {
            assert!(sweep(&design, &m, theta0) > 36 * 21 / 2, "{}", design.name);
        }
    }
}

#[test]
fn reachability_agrees_beyond_the_task_section() {
    // A section twice as large as the task's: nodes out of reach of either chain, or past
    // a joint range, are unreachable for both engines.
    let mut design = Design::default();
    let m = mechanism_of(&design);
    let t = design.task;
    design.task.rho_min = 0.5 * t.rho_min;
    design.task.rho_max = t.rho_max + 0.8 * (t.rho_max - t.rho_min);
    design.task.z_min = t.z_min - 250.0;
    design.task.z_max = t.z_max + 250.0;
    let n = sweep(&design, &m, 1.0);
    assert!(n > 100 && n < 36 * 21, "{n} reachable");
}

#[test]
fn ik_and_fk_round_trip() {
    let design = Design::default();
    let m = mechanism_of(&design);
    let mut rng = ChaCha8Rng::seed_from_u64(47);
    let t = &design.task;
    for _ in 0..60 {
        let pose = Pose {
            theta0: rng.random_range(0.0..TAU),
            rho: rng.random_range(t.rho_min..=t.rho_max),
            z: rng.random_range(t.z_min..=t.z_max),
        };
        let sol = m.ik(pose.xyz(), None).unwrap();
        // FK(IK(p)) = p, from the home configuration (not from the answer).
        let back = m.fk(sol.motors).unwrap();
        assert!((back.position - pose.xyz()).amax() < 1e-9, "{pose:?}");
        // The platform turns with θ0 only (docs/model.md §1).
        let rz = nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), pose.theta0);
        assert!((back.orientation - rz.matrix()).amax() < 1e-9);
        // IK(FK(φ)) = φ, against the closed form too.
        let closed = kinematics::forward(
            &design,
            kinematics::MotorAngles(sol.motors.map(|a| a.rem_euclid(TAU))),
        )
        .unwrap();
        assert!((closed.pose.xyz() - back.position).amax() < 1e-9);
        // From home, not from the answer: the warm start and the branch check at work.
        let again = m.ik(back.position, None).unwrap();
        for k in 0..3 {
            let d = (again.motors[k] - sol.motors[k]).rem_euclid(TAU);
            assert!(d.min(TAU - d) < 1e-9);
        }
        let r = m.report(&back);
        let c = closed.betas();
        #[allow(clippy::needless_range_loop)]
        for k in 0..3 {
            assert!((r.beta[k] - c[k]).abs() < 1e-9);
            let d = (r.theta[k] - closed.theta[k]).rem_euclid(TAU);
            assert!(d.min(TAU - d) < 1e-9);
        }
    }
}

fn random_primitives(rng: &mut ChaCha8Rng) -> PrimitiveErrors {
    let mut e = PrimitiveErrors::default();
    for i in 0..3 {
        let mut c = ChainPrimitives::default();
        let values = c.values();
        let mut set = |name: &str, v: f64| match name {
            "db_r" => c.db_r = v,
            "db_t" => c.db_t = v,
            "db_z" => c.db_z = v,
            "uB_r" => c.ub_r = v,
            "uB_t" => c.ub_t = v,
            "uB_z" => c.ub_z = v,
            "dl1" => c.dl1 = v,
            "uC_r" => c.uc_r = v,
            "uC_t" => c.uc_t = v,
            "uC_z" => c.uc_z = v,
            "deC" => c.de_c = v,
            "da_r" => c.da_r = v,
            "da_t" => c.da_t = v,
            "da_z" => c.da_z = v,
            "uA_r" => c.ua_r = v,
            "uA_t" => c.ua_t = v,
            "uA_z" => c.ua_z = v,
            "deA" => c.de_a = v,
            "dl2_1" => c.dl2_1 = v,
            "dl2_2" => c.dl2_2 = v,
            other => panic!("{other}"),
        };
        for (name, _) in values {
            // Lengths ±50 µm, angles ±200 µrad.
            let v = if name.starts_with('u') { 200.0 } else { 50.0 };
            set(name, rng.random_range(-v..=v));
        }
        *e.chain_mut(i) = c;
    }
    e
}

#[test]
fn the_numeric_exact_solution_is_the_exact_solvers() {
    let design = Design::default();
    let m = mechanism_of(&design);
    let names = m.primitive_names();
    let mut rng = ChaCha8Rng::seed_from_u64(4747);
    let t = &design.task;
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..20 {
        let errors = random_primitives(&mut rng);
        let pose = Pose {
            theta0: rng.random_range(0.0..TAU),
            rho: rng.random_range(t.rho_min..=t.rho_max),
            z: rng.random_range(t.z_min..=t.z_max),
        };
        let config = kinematics::inverse(&design, pose).unwrap();
        let truth = exact::solve(&design, &config, &errors).unwrap();
        let mut values = vec![0.0; names.len()];
        for (i, chain) in errors.chains().iter().enumerate() {
            for (name, v) in chain.values() {
                values[m
                    .primitive_index(&format!("chain{}.{name}", i + 1))
                    .unwrap()] = v;
            }
        }
        let sol = m.ik(pose.xyz(), None).unwrap();
        let num = m.exact(&sol, &values).unwrap();
        // 1e-12 mm = 1e-9 µm; the rotation likewise where it acts, at the platform's joints
        // (≤ 100 mm from P): 1e-12 mm there is 1e-8 µrad.
        let dr = (num.dr_um - truth.dr_um).amax();
        let th = (num.theta_urad - truth.theta_urad).amax();
        assert!(dr <= 1e-9, "Δr differs by {dr:e} µm");
        assert!(th <= 1e-8, "θ differs by {th:e} µrad");
        worst = (worst.0.max(dr), worst.1.max(th));
    }
    eprintln!(
        "worst differences: Δr {:.2e} µm, θ {:.2e} µrad",
        worst.0, worst.1
    );
}

fn refusal(text: &str) -> String {
    let msg = match Mechanism::from_toml(text) {
        Ok(_) => panic!("the file was accepted"),
        Err(e) => e.to_string(),
    };
    assert!(!msg.contains('\n'), "one line: {msg}");
    msg
}

/// The refusal of a file (a `Mechanism` has no short Debug form to unwrap through).
fn build_err(f: &MechanismFile) -> String {
    let msg = match f.build() {
        Ok(_) => panic!("the file was accepted"),
        Err(e) => e.to_string(),
    };
    assert!(
        !msg.contains('\n') && !msg.contains("NaN"),
        "one line: {msg}"
    );
    msg
}

fn shipped() -> String {
    std::fs::read_to_string(asset("fullcircle.toml")).unwrap()
}

#[test]
fn bad_files_are_refused_in_one_line_naming_the_field() {
    let base = shipped();
    // An unknown joint type.
    let t = base.replacen("type = \"revolute\"", "type = \"prismatic\"", 1);
    let msg = refusal(&t);
    assert!(
        msg.contains("chain[0] (chain1).actuator.type")
            && msg.contains("prismatic")
            && msg.contains("unknown joint type"),
        "{msg}"
    );
    let t = base.replacen("joint = \"spherical\"", "joint = \"universal\"", 1);
    assert!(refusal(&t).contains("parallelogram.joint"));
    // A source naming an unknown primitive.
    let t = base.replacen("\"chain1.dl2_1\" = 0.5", "\"chain1.dl2_3\" = 0.5", 1);
    let msg = refusal(&t);
    assert!(
        msg.contains("source 'dla1'") && msg.contains("unknown primitive 'chain1.dl2_3'"),
        "{msg}"
    );
    // A closure that does not close at home: its residual.
    let file = MechanismFile::parse(&base).unwrap();
    let mut f = file.clone();
    f.chain[1].parallelogram.strut_mm += 0.25;
    let msg = build_err(&f);
    assert!(
        msg.contains("does not close at the home pose")
            && msg.contains("chain2")
            && msg.contains("2.500e-1 mm"),
        "{msg}"
    );
    // Another version.
    let msg = refusal(&base.replacen("format = 0", "format = 1", 1));
    assert!(msg.contains("format") && msg.contains("format 0"), "{msg}");
    // An unknown primitive kind.
    let msg = refusal(&base.replacen("kind = \"pivot.offset\"", "kind = \"pivot.wobble\"", 1));
    assert!(msg.contains("primitive[0] (chain1.db_r).kind"), "{msg}");
    // Not three chains.
    let mut f = file.clone();
    f.chain.pop();
    assert!(build_err(&f).contains("three parallelogram chains"));
    // Joint lines that do not make a parallelogram.
    let mut f = file.clone();
    f.chain[0].parallelogram.joint_line = [0.0, 0.3, 1.0];
    let msg = build_err(&f);
    assert!(msg.contains("chain1") && msg.contains("home pose"), "{msg}");
    // Dependent sources.
    let mut f = file.clone();
    f.source[1].of = f.source[0].of.clone();
    assert!(build_err(&f).contains("not independent"));
}

#[test]
fn a_singular_configuration_is_refused() {
    // Every joint line along Z: no parallelogram resists a turn of the platform about Z, so
    // the closure's Jacobian is singular. Chain 3's link-side line is given at motor angle
    // 0 and turns with the link about −t̂: at home it is Z when it starts as
    // (sin θ3, 0, cos θ3).
    let mut f = MechanismFile::parse(&shipped()).unwrap();
    let t3 = f.home.motors_deg[2].to_radians();
    f.chain[2].link.joint_line = [t3.sin(), 0.0, t3.cos()];
    f.chain[2].parallelogram.joint_line = [0.0, 0.0, 1.0];
    let msg = build_err(&f);
    assert!(
        msg.starts_with("singular configuration at the file's home pose"),
        "{msg}"
    );
    assert!(!msg.contains('\n'));
    // On the axis, where θ0 is undefined: a typed error, never NaN.
    let m = mechanism_of(&Design::default());
    let e = m.ik(Vec3::new(0.0, 0.0, 100.0), None).unwrap_err();
    assert!(matches!(e, MechanismError::OnAxis { .. }), "{e}");
}

#[test]
fn forward_kinematics_reaches_what_the_closed_form_reaches() {
    // Random motor angles, each anywhere on its circle: the numeric FK
    // (continued from home) finds an assembly exactly where the closed form does, the same.
    let design = Design::default();
    let m = mechanism_of(&design);
    let mut rng = ChaCha8Rng::seed_from_u64(470);
    let (mut both, mut neither, mut second) = (0, 0, 0);
    for _ in 0..400 {
        let motors: [f64; 3] = std::array::from_fn(|_| rng.random_range(0.0..TAU));
        let closed = kinematics::forward(&design, kinematics::MotorAngles(motors));
        let numeric = m.fk(motors);
        match (&closed, &numeric) {
            (Ok(c), Ok(n)) if (c.pose.xyz() - n.position).amax() < 1e-9 => both += 1,
            (Ok(c), Ok(n)) => {
                // The closure has a second assembly on the same chain branches (the two
                // circles of docs/model.md §3 both give the motors back): the closed form
                // takes the first intersection, the numeric engine the one connected to its
                // home. Both must be true configurations, and away from the task ring.
                let other = m.ik(c.pose.xyz(), Some(n)).unwrap();
                for k in 0..3 {
                    let d = (other.motors[k] - motors[k]).rem_euclid(TAU);
                    assert!(d.min(TAU - d) < 1e-9, "{motors:?}");
                }
                let p =
                    kinematics::Pose::from_xyz(n.position.x, n.position.y, n.position.z).unwrap();
                let back = kinematics::inverse(&design, p).unwrap().motors().0;
                for k in 0..3 {
                    let d = (back[k] - motors[k]).rem_euclid(TAU);
                    assert!(d.min(TAU - d) < 1e-9, "{motors:?}");
                }
                assert!(c.pose.rho.min(p.rho) < design.task.rho_min, "{motors:?}");
                second += 1;
            }
            (Err(_), Err(_)) => neither += 1,
            _ => panic!(
                "{motors:?}: closed form {:?}, numeric {:?}",
                closed.map(|c| c.pose),
                numeric.map(|n| n.position)
            ),
        }
    }
    eprintln!("{both} reached alike, {second} in two assemblies, {neither} by neither");
    assert!(
        both > 50 && neither > 50 && second < both / 10,
        "{both}, {second}, {neither}"
    );
}

/// The Delta robot of `assets/mechanisms/delta.toml` (the stretch of docs/mechanisms.md).
fn delta() -> Mechanism {
    Mechanism::from_toml(&std::fs::read_to_string(asset("delta.toml")).unwrap()).unwrap()
}

#[test]
fn the_delta_robot_round_trips_ik_and_fk() {
    let m = delta();
    assert_eq!(m.kind(), generic::PoseKind::Cartesian);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut n = 0;
    for _ in 0..80 {
        let p = Vec3::new(
            rng.random_range(-120.0..120.0),
            rng.random_range(-120.0..120.0),
            rng.random_range(-520.0..-300.0),
        );
        let Ok(sol) = m.ik(p, None) else { continue };
        n += 1;
        let back = m.fk(sol.motors).unwrap();
        assert!((back.position - p).amax() < 1e-9, "{p}");
        // The parallelograms keep the platform level.
        assert!((back.orientation - nalgebra::Matrix3::identity()).amax() < 1e-9);
        let again = m.ik(back.position, Some(&back)).unwrap();
        for k in 0..3 {
            let d = (again.motors[k] - sol.motors[k]).rem_euclid(TAU);
            assert!(d.min(TAU - d) < 1e-9);
        }
    }
    assert!(n > 40, "{n} of 80 reachable");
}

#[test]
fn the_delta_robots_maps_are_central_differences_of_its_exact_solution() {
    let m = delta();
    let np = m.primitive_names().len();
    let mut worst = 0.0f64;
    for p in [
        Vec3::new(0.0, 0.0, -400.0),
        Vec3::new(60.0, -40.0, -450.0),
        Vec3::new(-90.0, 30.0, -360.0),
    ] {
        let sol = m.ik(p, None).unwrap();
        let maps = m.maps(&sol).unwrap();
        // Its sources carry the primitives' first-order effect (the lumping of
        // docs/model.md §5 holds for every chain of this structure).
        assert!(maps.lumping_residual < 1e-12, "{}", maps.lumping_residual);
        let j = &maps.primitives;
        let (scale_r, scale_t) = (j.rows(0, 3).amax(), j.rows(3, 3).amax());
        let h = 1.0;
        for k in 0..np {
            let mut v = vec![0.0; np];
            v[k] = h;
            let plus = m.exact(&sol, &v).unwrap();
            v[k] = -h;
            let minus = m.exact(&sol, &v).unwrap();
            let dr = (plus.dr_um - minus.dr_um) / (2.0 * h);
            let th = (plus.theta_urad - minus.theta_urad) / (2.0 * h);
            for r in 0..3 {
                worst = worst.max((j[(r, k)] - dr[r]).abs() / scale_r);
                worst = worst.max((j[(3 + r, k)] - th[r]).abs() / scale_t);
                assert!(
                    (j[(r, k)] - dr[r]).abs() <= 1e-8 * scale_r,
                    "Δr row {r}, {}",
                    m.primitive_names()[k]
                );
                assert!(
                    (j[(3 + r, k)] - th[r]).abs() <= 1e-8 * scale_t,
                    "θ row {r}, {}",
                    m.primitive_names()[k]
                );
            }
        }
    }
    eprintln!("delta: maps against central differences, worst {worst:.2e} of the largest entry");
}

#[test]
fn under_specified_files_are_refused_too() {
    let base = shipped();
    let file = MechanismFile::parse(&base).unwrap();
    let check = |f: &MechanismFile, needle: &str| {
        let msg = build_err(f);
        assert!(msg.contains(needle), "'{needle}' not in: {msg}");
    };
    // No primitives or no sources (an empty list is valid TOML).
    let mut f = file.clone();
    f.source.clear();
    check(&f, "source is empty");
    let mut f = file.clone();
    f.primitive.clear();
    f.source.clear();
    check(&f, "primitive is empty");
    // A vector primitive without its axis, a scalar one with an axis, a strut elsewhere.
    let mut f = file.clone();
    f.primitive[0].axis = None;
    check(&f, "primitive[0] (chain1.db_r).axis missing");
    let mut f = file.clone();
    f.primitive[6].axis = Some([1.0, 0.0, 0.0]);
    check(&f, "primitive[6] (chain1.dl1).axis");
    let mut f = file.clone();
    f.primitive[6].strut = Some(1);
    check(&f, "primitive[6] (chain1.dl1).strut");
    // Zero and huge directions; zero not perpendicular to the axis.
    let mut f = file.clone();
    f.chain[0].actuator.axis = [0.0; 3];
    check(&f, "chain[0] (chain1).actuator.axis is a zero vector");
    let mut f = file.clone();
    f.chain[0].actuator.zero = [1e300, 0.0, 0.0];
    assert!(f.build().is_ok(), "a huge direction is still a direction");
    let mut f = file.clone();
    f.chain[0].actuator.zero = [1.0, 0.0, 0.5];
    check(&f, "not perpendicular");
    // Ranges: empty, or wider than a turn.
    let mut f = file.clone();
    f.chain[2].actuator.range_deg = [10.0, 10.0];
    check(&f, "chain[2] (chain3).actuator.range_deg");
    let mut f = file.clone();
    f.chain[2].actuator.range_deg = [0.0, 400.0];
    check(&f, "at most 360°");
    // β limits the wrong way round.
    let mut f = file.clone();
    f.chain[0].beta_min_deg = Some(150.0);
    check(&f, "beta_min_deg");
    // A source mixing µm and µrad; a position source that turns the platform.
    let mut f = file.clone();
    f.source[0].of.insert("chain1.uC_r".into(), 1.0);
    check(&f, "combines µm and µrad");
    let mut f = file.clone();
    let dld1 = f.source.iter().position(|s| s.name == "dld1").unwrap();
    f.source[dld1].group = "position".into();
    check(&f, "source[33] (dld1).group");
    // Names: empty, with a control character, twice.
    let mut f = file.clone();
    f.chain[1].name = "two\nlines".into();
    check(&f, "chain[1].name");
    let mut f = file.clone();
    f.follow.push(f.follow[0].clone());
    check(&f, "follow[1].name");
    // Non-finite numbers written as TOML's nan and inf.
    let msg = refusal(&base.replacen("strut_mm = 425.0", "strut_mm = nan", 1));
    assert!(
        msg.contains("strut_mm") && msg.contains("not a finite number"),
        "{msg}"
    );
    let msg = refusal(&base.replacen("length_mm = 325.0", "length_mm = inf", 1));
    assert!(msg.contains("length_mm"), "{msg}");
    // A home on the Z axis.
    let mut f = file.clone();
    f.home.position_mm = [0.0, 0.0, 100.0];
    check(&f, "home.position_mm");
}

#[test]
fn random_edits_of_the_file_never_panic() {
    // Every number of the shipped file, one at a time, replaced by a hostile value: the
    // reader answers a mechanism or a one-line refusal, never a panic, and a mechanism it
    // accepts solves its home pose without NaN.
    let base = shipped();
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let numbers: Vec<(usize, usize)> = {
        let mut out = Vec::new();
        let bytes = base.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            let starts = (bytes[i].is_ascii_digit() || bytes[i] == b'-')
                && i > 0
                && matches!(bytes[i - 1], b' ' | b'[');
            if starts {
                let j = (i + 1..bytes.len())
                    .find(|&j| {
                        !(bytes[j].is_ascii_digit() || matches!(bytes[j], b'.' | b'e' | b'-'))
                    })
                    .unwrap_or(bytes.len());
                out.push((i, j));
                i = j;
            } else {
                i += 1;
            }
        }
        out
    };
    assert!(numbers.len() > 250, "{} numbers", numbers.len());
    let hostile = [
        "0", "-0.0", "1e308", "-1e308", "1e-300", "nan", "inf", "-inf", "3", "-1", "0.5", "2",
    ];
    for _ in 0..400 {
        let (i, j) = numbers[rng.random_range(0..numbers.len())];
        let v = hostile[rng.random_range(0..hostile.len())];
        let text = format!("{}{v}{}", &base[..i], &base[j..]);
        match Mechanism::from_toml(&text) {
            Ok(m) => {
                let h = *m.home();
                assert!(
                    h.position.iter().all(|x| x.is_finite())
                        && h.motors.iter().all(|x| x.is_finite())
                );
                if let Ok(maps) = m.maps(&h) {
                    assert!(maps.sources.iter().all(|x| x.is_finite()), "{v} at {i}");
                }
            }
            Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
        }
    }
}

#[test]
fn a_warm_start_on_the_other_branch_is_caught() {
    // Warm starts exactly at the elbow-in roots of chains 1 and 3 (θ = 2α − θ_out, with α
    // the direction to the platform point): Newton converges there at once, the branch
    // check refuses it, and the starts across the range find the home's branch. The links'
    // ranges are opened to a full turn, so that the branch check alone tells the two apart
    // (in (0°, 180°) these elbow-in roots lie outside the range).
    let design = Design::default();
    let mut file = generic::export(&design).unwrap();
    file.chain[0].actuator.range_deg = [-180.0, 180.0];
    file.chain[2].actuator.range_deg = [-180.0, 180.0];
    let m = file.build().unwrap();
    let pose = Pose {
        theta0: 0.7,
        rho: 500.0,
        z: 100.0,
    };
    let closed = kinematics::inverse(&design, pose).unwrap();
    let mut warm = m.ik(pose.xyz(), None).unwrap();
    let alpha1 = design.l0().atan2(pose.rho);
    warm.motors[0] = pose.theta0 + 2.0 * alpha1 - closed.theta[0];
    let (x, y) = (pose.rho - design.s(), pose.z + design.b0() - design.h());
    warm.motors[2] = 2.0 * y.atan2(x) - closed.theta[2];
    // Those are closures too (the other assembly), just not the home's.
    for i in [0, 2] {
        assert!((warm.motors[i] - closed.motors().0[i]).abs() > 0.1);
    }
    let sol = m.ik(pose.xyz(), Some(&warm)).unwrap();
    for k in 0..3 {
        let d = (sol.motors[k] - closed.motors().0[k]).rem_euclid(TAU);
        assert!(d.min(TAU - d) < 1e-9, "chain {}", k + 1);
    }
}
