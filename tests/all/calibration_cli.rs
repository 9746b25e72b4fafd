//! The calibrate subcommand end to end (docs/cli.md "calibrate"): simulate, measure,
//! register, plan, and bad input.

use fullcircle::calibration::{self, io};
use fullcircle::design::Design;
use fullcircle::kinematics::{self, Vec3};

// The command line (docs/cli.md "calibrate").

fn run(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn fails(args: &[&str], needle: &str) {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(out.stdout.is_empty());
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: '{needle}' not in {err}");
}

#[test]
fn simulate_calibrates_and_compensates_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cal.toml");
    let j = json(&[
        "calibrate",
        "--simulate",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(j["poses"], 60);
    assert_eq!(j["parameters"], 60);
    let rank = j["rank"].as_u64().unwrap() as usize;
    assert_eq!(j["identified"].as_array().unwrap().len(), rank);
    assert_eq!(j["unidentifiable"].as_array().unwrap().len(), 60 - rank);
    assert_eq!(j["true"].as_array().unwrap().len(), 60);
    assert!(j["residual_um"]["rms"].as_f64().unwrap() < 0.01);
    for k in ["o1", "o2", "o3", "o4"] {
        assert!(j["observability"][k].as_f64().unwrap() > 0.0);
    }
    for (id, t) in j["identified"]
        .as_array()
        .unwrap()
        .iter()
        .zip(j["true_identified"].as_array().unwrap())
    {
        assert_eq!(id["name"], t["name"]);
        let (a, b) = (id["value"].as_f64().unwrap(), t["value"].as_f64().unwrap());
        assert!(
            (a - b).abs() <= 0.01 * b.abs(),
            "{}: {a} vs {b}",
            id["name"]
        );
    }
    let before = j["before"]["rms_um"].as_f64().unwrap();
    let after = j["after"]["max_um"].as_f64().unwrap();
    assert!(
        before > 10.0 && after < 0.1,
        "before {before} after {after}"
    );
    // The true machine is seed 0's: the compensated angles put its P at the target.
    let truth = calibration::random_body(0, 20.0);
    let d = Design::default();
    let ik = json(&[
        "ik",
        "--pose",
        "400,250,110",
        "--calibration",
        out.to_str().unwrap(),
        "--json",
    ]);
    let phi: Vec<f64> = ik["phi_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap().to_radians())
        .collect();
    let c = kinematics::forward(&d, kinematics::MotorAngles([phi[0], phi[1], phi[2]])).unwrap();
    let p = calibration::exact_p(&d, &c, &truth).unwrap();
    let miss = (p - Vec3::new(400.0, 250.0, 110.0)).norm() * 1e3;
    assert!(miss < 1.0, "miss {miss} µm");
    assert_ne!(ik["phi_deg"], ik["nominal_phi_deg"]);
    assert!(ik["miss_um"].as_f64().unwrap() < 1e-3);
    assert_eq!(j["true"][0].as_f64().unwrap(), truth[0]);
    // exact with the calibrated machine: its error at the pose when commanded nominally.
    let ex = json(&[
        "exact",
        "--pose",
        "400,250,110",
        "--calibration",
        out.to_str().unwrap(),
        "--json",
    ]);
    let dr: Vec<f64> = ex["dr_um"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let n = (dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2]).sqrt();
    assert!(n > 5.0, "the calibrated machine's error {n} µm");
}

#[test]
fn measurements_register_and_plan_through_the_cli() {
    let d = Design::default();
    let dir = tempfile::tempdir().unwrap();
    let truth = calibration::random_body(9, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let m = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    let csv = dir.path().join("m.csv");
    std::fs::write(&csv, io::write_csv(&m)).unwrap();
    let j = json(&[
        "calibrate",
        "--measurements",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert!(j["residual_um"]["rms"].as_f64().unwrap() < 0.01);
    assert!(j.get("register").is_none());
    // The same points in a shifted, turned instrument frame.
    let frame = nalgebra::Rotation3::from_euler_angles(0.0, 0.0, 0.5);
    let moved: Vec<calibration::Measurement> = m
        .iter()
        .map(|r| {
            let q = frame * Vec3::from(r.p_mm) + Vec3::new(10.0, 20.0, -30.0);
            calibration::Measurement {
                motors: r.motors,
                p_mm: [q.x, q.y, q.z],
                u_um: r.u_um,
            }
        })
        .collect();
    let csv2 = dir.path().join("moved.csv");
    std::fs::write(&csv2, io::write_csv(&moved)).unwrap();
    let j = json(&[
        "calibrate",
        "--measurements",
        csv2.to_str().unwrap(),
        "--register",
        "--json",
    ]);
    let rot_z = j["register"]["rotation_deg"][2].as_f64().unwrap();
    assert!((rot_z - 0.5f64.to_degrees()).abs() < 0.01, "{rot_z}");
    assert!((j["register"]["translation_mm"][1].as_f64().unwrap() - 20.0).abs() < 0.2);
    assert!(j["residual_um"]["rms"].as_f64().unwrap() < 0.01);
    // A plan's template.
    let t = dir.path().join("plan.csv");
    let p = json(&[
        "calibrate",
        "--plan",
        "12",
        "--grid",
        "8x5",
        "--out",
        t.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(p["poses"], 12);
    assert!(p["o1"].as_f64().unwrap() > p["o1_random"].as_f64().unwrap());
    let text = std::fs::read_to_string(&t).unwrap();
    assert_eq!(text.lines().count(), 13);
    assert!(text.lines().nth(1).unwrap().ends_with(",,,"));
    // A review's [calibration] table feeds calibrate.
    let review = dir.path().join("r.toml");
    std::fs::write(&review, "[calibration]\nmeasurements = \"m.csv\"\n").unwrap();
    let j = json(&["calibrate", "--review", review.to_str().unwrap(), "--json"]);
    assert_eq!(j["poses"], 60);
}

#[test]
fn bad_calibration_input_gives_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(
        &bad,
        format!("{}\n90,270,45,500,0,100\n10,20,x,1,2,3\n", io::HEADER),
    )
    .unwrap();
    let b = bad.to_str().unwrap();
    fails(&["calibrate"], "exactly one of");
    fails(
        &["calibrate", "--simulate", "--plan", "5"],
        "exactly one of",
    );
    fails(
        &["calibrate", "--measurements", b],
        "line 3 (row 2): phi3_deg 'x'",
    );
    fails(&["calibrate", "--poses", "5", "--plan", "5"], "--poses");
    fails(&["calibrate", "--simulate", "--noise", "-1"], "--noise");
    fails(&["calibrate", "--plan", "1"], "--plan 1");
    fails(&["calibrate", "--plan", "2001"], "between 2 and 2000");
    fails(
        &["calibrate", "--plan", "10", "--grid", "400x300"],
        "is more than the 120000 a plan accepts",
    );
    fails(&["calibrate", "--simulate", "--register"], "--register");
    let far = dir.path().join("far.csv");
    std::fs::write(
        &far,
        format!("{}\n90,270,45,500,0,100\n0,0,0,1,2,3\n", io::HEADER),
    )
    .unwrap();
    fails(
        &["calibrate", "--measurements", far.to_str().unwrap()],
        "row 2: the motor angles are unreachable",
    );
    fails(
        &["ik", "--pose", "400,0,100", "--calibration", b],
        "--calibration",
    );
    let review = dir.path().join("r.toml");
    std::fs::write(&review, "[calibration]\nmeasurements = \"bad.csv\"\n").unwrap();
    fails(
        &["calibrate", "--review", review.to_str().unwrap()],
        "calibration.measurements",
    );
}

#[test]
fn an_instrument_export_calibrates_as_its_plain_file_with_columns_and_units() {
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    let poses = calibration::default_poses(&d, 6, 4);
    let m = calibration::measure(&d, &poses, &calibration::random_body(3, 20.0), 0.5, 1).unwrap();
    let plain = dir.path().join("plain.csv");
    std::fs::write(&plain, io::write_csv(&m)).unwrap();
    // Semicolons, decimal commas, metres, comments, extra columns, its own names.
    let mut text = String::from("# tracker export\nPt;J1;J2;J3;X;Y;Z;Temp\n");
    for (i, r) in m.iter().enumerate() {
        let a = r.motors.map(f64::to_degrees);
        let c = |v: f64| format!("{v:e}").replace('.', ",");
        text.push_str(&format!(
            "p{i};{};{};{};{};{};{};20,5\n",
            c(a[0]),
            c(a[1]),
            c(a[2]),
            c(r.p_mm[0] / 1e3),
            c(r.p_mm[1] / 1e3),
            c(r.p_mm[2] / 1e3)
        ));
    }
    let export = dir.path().join("export.csv");
    std::fs::write(&export, text).unwrap();
    let a = json(&[
        "calibrate",
        "--measurements",
        plain.to_str().unwrap(),
        "--json",
    ]);
    let b = json(&[
        "calibrate",
        "--measurements",
        export.to_str().unwrap(),
        "--columns",
        "phi1=J1,phi2=J2,phi3=J3,x=X,y=Y,z=Z,id=Pt",
        "--length-unit",
        "m",
        "--json",
    ]);
    assert_eq!(a["ignored_columns"], serde_json::json!([]));
    assert_eq!(b["ignored_columns"], serde_json::json!(["Temp"]));
    assert_eq!(a["rank"], b["rank"]);
    assert!(b.get("chi2_per_dof").is_none(), "no uncertainties stated");
    let (ra, rb) = (
        a["residual_um"]["rms"].as_f64().unwrap(),
        b["residual_um"]["rms"].as_f64().unwrap(),
    );
    assert!((ra - rb).abs() < 1e-6, "{ra} {rb}");
    for (x, y) in a["identified"]
        .as_array()
        .unwrap()
        .iter()
        .zip(b["identified"].as_array().unwrap())
    {
        assert_eq!(x["name"], y["name"]);
        let (vx, vy, s) = (
            x["value"].as_f64().unwrap(),
            y["value"].as_f64().unwrap(),
            x["std"].as_f64().unwrap(),
        );
        assert!((vx - vy).abs() < 1e-3 * s, "{x} {y}");
    }
    // With an uncertainty column: weighted, χ²/dof reported.
    let mut with_u = String::from("phi1_deg,phi2_deg,phi3_deg,x_mm,y_mm,z_mm,u_um\n");
    for r in &m {
        let a = r.motors.map(f64::to_degrees);
        with_u.push_str(&format!(
            "{},{},{},{},{},{},0.5\n",
            a[0], a[1], a[2], r.p_mm[0], r.p_mm[1], r.p_mm[2]
        ));
    }
    let weighted = dir.path().join("weighted.csv");
    std::fs::write(&weighted, with_u).unwrap();
    let w = json(&[
        "calibrate",
        "--measurements",
        weighted.to_str().unwrap(),
        "--json",
    ]);
    let chi2 = w["chi2_per_dof"].as_f64().unwrap();
    assert!((0.4..1.8).contains(&chi2), "χ²/dof {chi2}");
    // Bad flags name themselves; the file's own column is named on a bad value.
    let e = export.to_str().unwrap();
    fails(
        &["calibrate", "--measurements", e, "--length-unit", "km"],
        "--length-unit km",
    );
    fails(
        &["calibrate", "--measurements", e, "--angle-unit", "grad"],
        "--angle-unit grad",
    );
    fails(
        &["calibrate", "--measurements", e, "--columns", "phi1"],
        "--columns",
    );
    fails(&["calibrate", "--measurements", e], "no column 'phi1_deg'");
    // One column, one role.
    fails(
        &[
            "calibrate",
            "--measurements",
            e,
            "--columns",
            "phi1=J1,phi2=J2,phi3=J3,x=X,y=X,z=Z",
            "--length-unit",
            "m",
        ],
        "the column 'X' is given to both x and y",
    );
    fails(
        &["calibrate", "--simulate", "--length-unit", "m"],
        "go with --measurements",
    );
}

#[test]
fn gross_errors_are_set_aside_named_and_the_fit_redone() {
    let j = json(&[
        "calibrate",
        "--simulate",
        "--noise",
        "1",
        "--outliers",
        "3",
        "--seed",
        "4",
        "--json",
    ]);
    let truth: Vec<u64> = (j["outlier_rows"].as_array().unwrap())
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    let mut rejected: Vec<u64> = (j["rejected"].as_array().unwrap())
        .iter()
        .map(|r| r["row"].as_u64().unwrap())
        .collect();
    rejected.sort();
    assert_eq!(truth.len(), 3);
    assert_eq!(rejected, truth);
    assert_eq!(j["poses"], 57);
    assert_eq!(j["robust"], true);
    for r in j["rejected"].as_array().unwrap() {
        let res = r["residual_um"].as_f64().unwrap();
        assert!((900.0..1100.0).contains(&res), "{r}");
    }
    let after = j["after"]["rms_um"].as_f64().unwrap();
    // Off: nothing is set aside, and the compensation is spoilt.
    let off = json(&[
        "calibrate",
        "--simulate",
        "--noise",
        "1",
        "--outliers",
        "3",
        "--seed",
        "4",
        "--robust",
        "off",
        "--json",
    ]);
    assert_eq!(off["rejected"], serde_json::json!([]));
    assert!(off["after"]["rms_um"].as_f64().unwrap() > 5.0 * after);
    // Measured data: the rejected rows carry the file's ids.
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    let poses = calibration::default_poses(&d, 10, 6);
    let mut m =
        calibration::measure(&d, &poses, &calibration::random_body(2, 20.0), 1.0, 2).unwrap();
    let rows = calibration::add_gross_errors(&mut m, 2, 1.0, 9);
    let mut text = String::from("id,phi1_deg,phi2_deg,phi3_deg,x_mm,y_mm,z_mm\n");
    for (i, r) in m.iter().enumerate() {
        let a = r.motors.map(f64::to_degrees);
        text.push_str(&format!(
            "pt{},{},{},{},{},{},{}\n",
            i + 1,
            a[0],
            a[1],
            a[2],
            r.p_mm[0],
            r.p_mm[1],
            r.p_mm[2]
        ));
    }
    let f = dir.path().join("m.csv");
    std::fs::write(&f, text).unwrap();
    let j = json(&["calibrate", "--measurements", f.to_str().unwrap(), "--json"]);
    let mut ids: Vec<String> = (j["rejected"].as_array().unwrap())
        .iter()
        .map(|r| r["id"].as_str().unwrap().to_string())
        .collect();
    ids.sort();
    let mut want: Vec<String> = rows.iter().map(|i| format!("pt{}", i + 1)).collect();
    want.sort();
    assert_eq!(ids, want);
    assert_eq!(j["measured_poses"], 60);
    fails(
        &["calibrate", "--simulate", "--robust", "maybe"],
        "--robust maybe",
    );
    fails(
        &[
            "calibrate",
            "--measurements",
            f.to_str().unwrap(),
            "--outliers",
            "2",
        ],
        "--outliers goes with --simulate",
    );
}

#[test]
fn held_out_measurements_validate_the_calibration() {
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    let truth = calibration::random_body(6, 20.0);
    let fit_poses = calibration::default_poses(&d, 10, 6);
    let held = calibration::plan::random_poses(
        &d,
        fullcircle::analysis::workspace::GridSize { nr: 36, nz: 21 },
        30,
        3,
    );
    let (a, b) = (dir.path().join("fit.csv"), dir.path().join("held.csv"));
    let m = calibration::measure(&d, &fit_poses, &truth, 0.5, 1).unwrap();
    std::fs::write(&a, io::write_csv(&m)).unwrap();
    let h = calibration::measure(&d, &held, &truth, 0.5, 2).unwrap();
    std::fs::write(&b, io::write_csv(&h)).unwrap();
    let j = json(&[
        "calibrate",
        "--measurements",
        a.to_str().unwrap(),
        "--validate",
        b.to_str().unwrap(),
        "--json",
    ]);
    let v = &j["validation"];
    assert_eq!(v["poses"], 30);
    assert!(v["improvement"].as_f64().unwrap() > 0.9, "{v}");
    assert!(v["calibrated"]["rms_um"].as_f64().unwrap() < v["nominal"]["rms_um"].as_f64().unwrap());
    for p in j["correlated"].as_array().unwrap() {
        assert!(p["rho"].as_f64().unwrap().abs() > 0.8);
    }
    // Simulated: the held-out poses are drawn too.
    let s = json(&[
        "calibrate",
        "--simulate",
        "--noise",
        "1",
        "--validate-poses",
        "20",
        "--json",
    ]);
    assert_eq!(s["validation"]["poses"], 20);
    assert!(s["validation"]["improvement"].as_f64().unwrap() > 0.9);
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "phi1_deg,phi2_deg,phi3_deg,x_mm,y_mm,z_mm\n1,2,3\n").unwrap();
    fails(
        &[
            "calibrate",
            "--measurements",
            a.to_str().unwrap(),
            "--validate",
            bad.to_str().unwrap(),
        ],
        "--validate",
    );
    fails(
        &["calibrate", "--simulate", "--validate", b.to_str().unwrap()],
        "--validate goes with",
    );
    fails(
        &[
            "calibrate",
            "--measurements",
            a.to_str().unwrap(),
            "--validate-poses",
            "3",
        ],
        "--validate-poses goes with --simulate",
    );
}

#[test]
fn a_prior_given_or_chosen_bounds_the_std_and_is_reported() {
    let j = json(&[
        "calibrate",
        "--simulate",
        "--noise",
        "1",
        "--prior",
        "5,8",
        "--json",
    ]);
    assert_eq!(j["prior"]["um"], 5.0);
    assert_eq!(j["prior"]["urad"], 8.0);
    assert_eq!(j["prior"]["chosen_by"], "given");
    let ids = j["identified"].as_array().unwrap();
    assert_eq!(ids.len(), 60, "the MAP fit estimates all 60");
    let names = calibration::param_names();
    for x in ids {
        let s = x["std"].as_f64().unwrap();
        let k = names
            .iter()
            .position(|n| n == x["name"].as_str().unwrap())
            .unwrap();
        // The posterior std never exceeds the prior's.
        let tau = if calibration::is_angle(k) { 8.0 } else { 5.0 };
        assert!(s <= tau * (1.0 + 1e-9), "{x}");
    }
    let auto = json(&[
        "calibrate",
        "--simulate",
        "--noise",
        "1",
        "--prior",
        "auto",
        "--json",
    ]);
    assert_eq!(auto["prior"]["chosen_by"], "cross_validation");
    let tau = auto["prior"]["um"].as_f64().unwrap();
    assert!(calibration::identify::PRIOR_GRID.contains(&tau));
    let none = json(&["calibrate", "--simulate", "--json"]);
    assert_eq!(none["prior"], "none");
    for bad in ["0,1", "x", "1,2,3", "-1,2"] {
        fails(&["calibrate", "--simulate", "--prior", bad], "--prior");
    }
}

#[test]
fn a_review_keeps_the_calibration_choices_and_calibrate_uses_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    let truth = calibration::random_body(8, 20.0);
    // An instrument's export: its own names, metres, semicolons with decimal commas.
    let export = |poses: &[kinematics::Configuration], seed: u64| {
        let m = calibration::measure(&d, poses, &truth, 0.5, seed).unwrap();
        let mut text = String::from("Pt;J1;J2;J3;X;Y;Z\n");
        for (i, r) in m.iter().enumerate() {
            let a = r.motors.map(f64::to_degrees);
            let c = |v: f64| format!("{v:e}").replace('.', ",");
            text.push_str(&format!(
                "p{i};{};{};{};{};{};{}\n",
                c(a[0]),
                c(a[1]),
                c(a[2]),
                c(r.p_mm[0] / 1e3),
                c(r.p_mm[1] / 1e3),
                c(r.p_mm[2] / 1e3)
            ));
        }
        text
    };
    std::fs::create_dir(dir.path().join("data")).unwrap();
    let measured = dir.path().join("data/run 1.csv");
    std::fs::write(&measured, export(&calibration::default_poses(&d, 6, 4), 1)).unwrap();
    let held = dir.path().join("data/held.csv");
    std::fs::write(&held, export(&calibration::default_poses(&d, 4, 3), 2)).unwrap();
    let review = dir.path().join("r.toml");
    let table = "[calibration]\nmeasurements = \"data/run 1.csv\"\nvalidate = \"data/held.csv\"\n\
         columns = { phi1 = \"J1\", phi2 = \"J2\", phi3 = \"J3\", x = \"X\", y = \"Y\", z = \"Z\", id = \"Pt\" }\n\
         length_unit = \"m\"\nrobust = false\nprior = [5.0, 5.0]\n";
    std::fs::write(&review, table).unwrap();
    let r = review.to_str().unwrap();
    let from_review = json(&["calibrate", "--review", r, "--json"]);
    let by_flags = json(&[
        "calibrate",
        "--measurements",
        measured.to_str().unwrap(),
        "--columns",
        "phi1=J1,phi2=J2,phi3=J3,x=X,y=Y,z=Z,id=Pt",
        "--length-unit",
        "m",
        "--robust",
        "off",
        "--prior",
        "5,5",
        "--validate",
        held.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(from_review, by_flags);
    assert_eq!(from_review["robust"], false);
    assert_eq!(from_review["prior"]["um"], 5.0);
    assert_eq!(from_review["validation"]["poses"], 12);
    // A flag given wins over the review's choice.
    let robust = json(&["calibrate", "--review", r, "--robust", "on", "--json"]);
    assert_eq!(robust["robust"], true);
    // Each bad choice is refused naming its key.
    for (bad, key) in [
        ("prior = [5.0, 5.0]", "prior = \"sometimes\""),
        ("length_unit = \"m\"", "length_unit = \"km\""),
        ("phi1 = \"J1\"", "phi9 = \"J1\""),
        (
            "validate = \"data/held.csv\"",
            "validate = \"data/none.csv\"",
        ),
    ] {
        std::fs::write(&review, table.replace(bad, key)).unwrap();
        let name = key.split(' ').next().unwrap();
        let expect = if name == "phi9" {
            "calibration.columns.phi9".to_string()
        } else {
            format!("calibration.{name}")
        };
        fails(&["calibrate", "--review", r, "--json"], &expect);
    }
}

#[test]
fn without_a_spare_row_the_std_is_null_and_the_command_succeeds() {
    // Two poses: six residual rows, fewer than the unknowns — no noise estimate. The
    // contract's "std": null (docs/cli.md), exit 0; on 7656c81 the command refused its own
    // JSON ("internal error: a result is not a finite number").
    let j = json(&["calibrate", "--simulate", "--poses", "2", "--json"]);
    let identified = j["identified"].as_array().unwrap();
    assert!(!identified.is_empty());
    assert!(
        identified.iter().all(|p| p["std"].is_null()),
        "{identified:?}"
    );
    assert!(identified.iter().all(|p| p["value"].is_f64()));
    // The text table says so too, and exits 0.
    let out = run(&["calibrate", "--simulate", "--poses", "2"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
