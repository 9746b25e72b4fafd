//! The command-line contract of docs/cli.md: JSON shapes and bad input.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fullcircle"))
}

pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

/// Runs, expects success, parses stdout as one JSON object.
pub fn json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{args:?}: stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// Runs, expects failure with exactly one line on stderr containing `needle`, and nothing
/// on stdout.
pub fn fails(args: &[&str], needle: &str) {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(
        out.stdout.is_empty(),
        "{args:?} printed on stdout: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
    assert!(err.contains(needle), "{args:?}: '{needle}' not in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

fn temp_file(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    (dir, p)
}

fn arr(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn ik_json_shape_and_values() {
    let v = json(&["ik", "--pose", "433.0127018922193,250,100", "--json"]);
    assert!((v["theta0_deg"].as_f64().unwrap() - 30.0).abs() < 1e-9);
    assert!((v["rho_mm"].as_f64().unwrap() - 500.0).abs() < 1e-9);
    assert_eq!(v["z_mm"].as_f64().unwrap(), 100.0);
    let phi = arr(&v["phi_deg"]);
    assert!((phi[0] - 91.660879).abs() < 1e-5, "{phi:?}");
    assert_eq!(arr(&v["theta_deg"]).len(), 3);
    assert_eq!(arr(&v["beta_deg"]).len(), 3);
}

#[test]
fn fk_inverts_ik_through_the_cli() {
    let v = json(&["ik", "--pose", "-200,350,150", "--json"]);
    let phi = arr(&v["phi_deg"]);
    // Input angles may be any real number: add turns.
    let angles = format!("{},{},{}", phi[0] - 360.0, phi[1] + 720.0, phi[2]);
    let f = json(&["fk", "--angles", &angles, "--json"]);
    assert!((f["x_mm"].as_f64().unwrap() + 200.0).abs() < 1e-9);
    assert!((f["y_mm"].as_f64().unwrap() - 350.0).abs() < 1e-9);
    assert!((f["z_mm"].as_f64().unwrap() - 150.0).abs() < 1e-9);
    for k in ["theta0_deg", "rho_mm"] {
        assert!(f[k].is_number());
    }
}

#[test]
fn errmap_json_shape() {
    let v = json(&["errmap", "--pose", "500,0,100", "--json"]);
    let o = &v["orientation"];
    assert_eq!(
        o["rows"],
        serde_json::json!(["theta_r", "theta_t", "theta_z"])
    );
    assert_eq!(o["sources"].as_array().unwrap().len(), 15);
    assert_eq!(o["sources"][0], "dld1");
    assert_eq!(o["J"].as_array().unwrap().len(), 3);
    assert_eq!(o["J"][0].as_array().unwrap().len(), 15);
    let p = &v["position"];
    assert_eq!(p["rows"], serde_json::json!(["dr_r", "dr_t", "dr_z"]));
    assert_eq!(p["sources"].as_array().unwrap().len(), 48);
    assert_eq!(p["sources"][0], "dla1");
    assert_eq!(p["sources"][33], "dld1");
    assert_eq!(p["J"][2].as_array().unwrap().len(), 48);
    // c3_t is inert.
    assert_eq!(o["J"][2][13].as_f64().unwrap(), 0.0);
}

#[test]
fn exact_json_toml_and_json_errors() {
    let (_d, toml) = temp_file(
        "e.toml",
        "[chain1]\ndl2_1 = 1.0\nuC_r = 10.0\n[chain3]\ndb_r = -2.0\n",
    );
    let v = json(&[
        "exact",
        "--pose",
        "500,0,100",
        "--errors",
        toml.to_str().unwrap(),
        "--json",
    ]);
    let dr = arr(&v["dr_um"]);
    let fo = arr(&v["first_order"]["dr_um"]);
    for i in 0..3 {
        assert!((dr[i] - fo[i]).abs() < 1e-3 * dr.iter().map(|x| x.abs()).fold(0.0, f64::max));
    }
    assert_eq!(arr(&v["theta_urad"]).len(), 3);
    assert!(v["iterations"].as_u64().unwrap() >= 1);
    let (_d2, js) = temp_file(
        "e.json",
        r#"{"chain1": {"dl2_1": 1.0, "uC_r": 10.0}, "chain3": {"db_r": -2.0}}"#,
    );
    let w = json(&[
        "exact",
        "--pose",
        "500,0,100",
        "--errors",
        js.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["dr_um"], w["dr_um"]);
    let (_d3, bad) = temp_file("bad.toml", "[chain1]\ndl3 = 1.0\n");
    fails(
        &[
            "exact",
            "--pose",
            "500,0,100",
            "--errors",
            bad.to_str().unwrap(),
        ],
        "dl3",
    );
}

#[test]
fn check_design_reports_reachable_share() {
    let v = json(&["check-design", "assets/default-design.toml", "--json"]);
    assert_eq!(v["reachable"], v["nodes"]);
    assert_eq!(v["reachable_share"].as_f64().unwrap(), 1.0);
    let (_d, part) = temp_file("p.toml", "[task]\nrho_max = 800.0\n");
    let v = json(&["check-design", part.to_str().unwrap(), "--json"]);
    let share = v["reachable_share"].as_f64().unwrap();
    assert!(share > 0.0 && share < 1.0, "{share}");
    assert!(!v["warnings"].as_array().unwrap().is_empty());
    let (_d, none) = temp_file("n.toml", "[task]\nrho_min = 1000.0\nrho_max = 1100.0\n");
    fails(&["check-design", none.to_str().unwrap()], "no node");
}

#[test]
fn human_output_is_a_table_with_units() {
    let out = run(&["ik", "--pose", "500,0,100"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("mm") && text.contains("β"), "{text}");
    let out = run(&["errmap", "--pose", "500,0,100"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("µrad") && text.contains("inert"), "{text}");
}

#[test]
fn bad_input_gives_one_line_and_nonzero_exit() {
    let (_d, malformed) = temp_file("m.toml", "[chain12\nactive_length = 1\n");
    fails(
        &[
            "ik",
            "--pose",
            "500,0,100",
            "--design",
            malformed.to_str().unwrap(),
        ],
        "line",
    );
    let (_d, neg) = temp_file("neg.toml", "[chain12]\nactive_length = -325.0\n");
    fails(
        &[
            "ik",
            "--pose",
            "500,0,100",
            "--design",
            neg.to_str().unwrap(),
        ],
        "chain12.active_length",
    );
    let (_d, zero) = temp_file("zero.toml", "[platform]\njoint_spacing = 0\n");
    fails(
        &[
            "fk",
            "--angles",
            "90,270,60",
            "--design",
            zero.to_str().unwrap(),
        ],
        "platform.joint_spacing",
    );
    let (_d, unknown) = temp_file("u.toml", "[platform]\nwidth = 3.0\n");
    fails(&["check-design", unknown.to_str().unwrap()], "width");
    fails(
        &[
            "ik",
            "--pose",
            "500,0,100",
            "--design",
            "/nonexistent/d.toml",
        ],
        "/nonexistent/d.toml",
    );
    fails(
        &["check-design", "/nonexistent/d.toml"],
        "/nonexistent/d.toml",
    );
    fails(&["ik", "--pose", "nan,0,100"], "--pose");
    fails(&["ik", "--pose", "500,0"], "3 comma-separated");
    fails(&["ik", "--pose", "500,0,abc"], "abc");
    fails(&["ik", "--pose", "inf,0,1"], "finite");
    fails(&["ik", "--pose", "2000,0,100"], "unreachable");
    fails(&["errmap", "--pose", "0,0,100"], "axis");
    fails(&["fk", "--angles", "90,90,60"], "theta1");
    fails(&["fk", "--angles", "90,270,200"], "theta3");
    fails(&["fk", "--angles", "90,270"], "--angles");
    fails(&["fk", "--angles", "1e300,270,60"], "--angles");
    fails(
        &[
            "check-design",
            "assets/default-design.toml",
            "--grid",
            "1x5",
        ],
        "at least 2",
    );
    fails(
        &[
            "check-design",
            "assets/default-design.toml",
            "--grid",
            "100000x100000",
        ],
        "nodes",
    );
    fails(
        &[
            "check-design",
            "assets/default-design.toml",
            "--grid",
            "99999999999999999999x3",
        ],
        "--grid",
    );
    fails(
        &[
            "check-design",
            "assets/default-design.toml",
            "--grid",
            "7y3",
        ],
        "--grid",
    );
    fails(
        &[
            "exact",
            "--pose",
            "500,0,100",
            "--errors",
            "/nonexistent/e.toml",
        ],
        "/nonexistent/e.toml",
    );
    fails(&["nosuchcommand"], "nosuchcommand");
    fails(&["ik"], "--pose");
}

#[test]
fn sensitivity_json_shape_and_csv() {
    let v = json(&["sensitivity", "--grid", "15x9", "--json"]);
    assert_eq!(v["grid"], serde_json::json!([15, 9]));
    assert_eq!(v["unreachable"], 0);
    let s = v["sources"].as_array().unwrap();
    assert_eq!(s.len(), 48);
    assert_eq!(s[0]["name"], "dla1");
    assert_eq!(s[33]["name"], "dld1");
    for k in ["name", "mu_alpha", "mu_phi", "mu_r", "inert"] {
        assert!(!s[40][k].is_null(), "{k}");
    }
    assert_eq!(s[0]["mu_alpha"].as_f64().unwrap(), 0.0);
    let inert: Vec<&str> = s
        .iter()
        .filter(|x| x["inert"] == true)
        .map(|x| x["name"].as_str().unwrap())
        .collect();
    assert_eq!(inert.len(), 8, "{inert:?}");
    let out = run(&["sensitivity", "--grid", "15x9", "--csv"]);
    let csv = String::from_utf8(out.stdout).unwrap();
    assert_eq!(csv.lines().count(), 49);
    assert!(csv.starts_with("name,unit,mu_alpha,mu_phi,mu_r,inert"));
}

#[test]
fn allocate_json_shapes() {
    let o = json(&[
        "allocate", "--method", "optimum", "--grid", "21x11", "--json",
    ]);
    assert_eq!(o["method"], "optimum");
    assert_eq!(o["kinds"].as_array().unwrap().len(), 9);
    assert_eq!(o["convergence"].as_array().unwrap().len(), 0);
    // The costs and the ratio from the printed σ, independently of the program's own
    // arithmetic: f = Σ s_k / σ_k² with s = 1 for the four length kinds, 1.5 for angles.
    let cost_of = |v: &Value| -> f64 {
        v["kinds"]
            .as_array()
            .unwrap()
            .iter()
            .map(|k| {
                let s = k["sigma"].as_f64().unwrap();
                let w = if k["unit"] == "µm" { 1.0 } else { 1.5 };
                w / (s * s)
            })
            .sum()
    };
    let opt_cost = cost_of(&o);
    assert!((o["cost"].as_f64().unwrap() / opt_cost - 1.0).abs() < 1e-12);
    assert!((o["optimum_cost"].as_f64().unwrap() / opt_cost - 1.0).abs() < 1e-12);
    assert!((o["cost_ratio"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let k = &o["kinds"][0];
    assert_eq!(k["name"], "dld12");
    assert!((k["tolerance"].as_f64().unwrap() - 3.0 * k["sigma"].as_f64().unwrap()).abs() < 1e-12);
    let b = json(&[
        "allocate",
        "--method",
        "both",
        "--grid",
        "21x11",
        "--generations",
        "40",
        "--json",
    ]);
    assert_eq!(b["method"], "ga");
    assert_eq!(b["optimum"]["method"], "optimum");
    assert_eq!(b["convergence"].as_array().unwrap().len(), 40);
    for key in [
        "cost",
        "max_sigma_alpha",
        "max_sigma_phi",
        "optimum_cost",
        "cost_ratio",
        "seconds",
    ] {
        assert!(b[key].is_number(), "{key}");
    }
    assert!(b["cost_ratio"].as_f64().unwrap() >= 1.0 - 1e-9);
    // The GA's ratio is its own cost over the optimum's, both recomputed from σ; the
    // optimum in "both" is the same as with --method optimum.
    let ratio = cost_of(&b) / cost_of(&b["optimum"]);
    assert!((b["cost_ratio"].as_f64().unwrap() / ratio - 1.0).abs() < 1e-9);
    assert!((cost_of(&b["optimum"]) / opt_cost - 1.0).abs() < 1e-9);
    // The optimum is tight: 1 % looser everywhere is infeasible.
    let looser: String = o["kinds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| {
            format!(
                "{} = {}\n",
                k["name"].as_str().unwrap(),
                1.01 * k["sigma"].as_f64().unwrap()
            )
        })
        .collect();
    let (_l, looser) = temp_file("looser.toml", &format!("[sigma]\n{looser}"));
    let l = json(&[
        "allocate",
        "--tolerances",
        looser.to_str().unwrap(),
        "--grid",
        "21x11",
        "--json",
    ]);
    assert_eq!(l["feasible"], false);
    assert!(cost_of(&l) < opt_cost);
    let g = json(&[
        "allocate",
        "--tolerances",
        "assets/article-table4.toml",
        "--grid",
        "21x11",
        "--json",
    ]);
    assert_eq!(g["method"], "given");
    assert!((g["kinds"][0]["tolerance"].as_f64().unwrap() - 4.0).abs() < 1e-12);
    fails(&["allocate", "--method", "magic"], "magic");
    fails(&["allocate", "--grid", "0x3"], "--grid");
    let (_d, bad) = temp_file("t.toml", "[sigma]\ndld12 = 1\n");
    fails(&["allocate", "--tolerances", bad.to_str().unwrap()], "dg12");
}

#[test]
fn montecarlo_json_shape() {
    let v = json(&["montecarlo", "--samples", "200", "--grid", "5x3", "--json"]);
    assert_eq!(v["samples"], 200);
    assert_eq!(v["grid"], serde_json::json!([5, 3]));
    for k in ["max_sigma_alpha", "max_sigma_phi"] {
        assert!(v["predicted"][k].is_number());
        assert!(v["empirical"][k].is_number());
    }
    assert!(v["empirical"]["q9973_alpha"].is_number());
    assert!(v["empirical"]["q9973_phi"].is_number());
    assert!(v["bounds"]["sigma_alpha"].is_number());
    assert!(v["ok"].is_boolean());
    fails(&["montecarlo", "--samples", "1"], "--samples");
    fails(&["montecarlo", "--samples", "-5"], "--samples");
}

#[test]
fn a_closed_stdout_is_a_quiet_exit_not_a_panic() {
    use std::process::Stdio;
    let cases: [&[&str]; 7] = [
        &["completions", "bash"],
        &["man"],
        &["ik", "--pose", "500,0,100"],
        &["ik", "--pose", "500,0,100", "--json"],
        &["errmap", "--pose", "500,0,100"],
        &["sensitivity", "--grid", "15x9", "--csv"],
        &["check-design", "assets/default-design.toml", "--json"],
    ];
    for args in cases {
        let mut child = bin()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // The reader goes away before the command has printed anything (it computes
        // first), as `| head -c 0` or a closed pager would.
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe"),
            "{args:?}: {err}"
        );
        assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
        assert!(err.is_empty(), "{args:?}: {err}");
    }
}

#[test]
fn memory_limits_are_refused_up_front_naming_the_flag() {
    let t0 = std::time::Instant::now();
    fails(&["allocate", "--grid", "2000x1001"], "--grid 2000x1001");
    fails(&["sensitivity", "--grid", "2001x2000"], "--grid 2001x2000");
    fails(
        &["montecarlo", "--samples", "10000000", "--grid", "71x41"],
        "--samples 10000000",
    );
    fails(
        &["montecarlo", "--samples", "2", "--grid", "2000x2000"],
        "MiB",
    );
    assert!(t0.elapsed().as_secs_f64() < 5.0);
}

#[test]
fn without_a_display_the_app_names_the_headless_mode() {
    let out = bin()
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("no display") && err.contains("--headless --snapshot"),
        "{err}"
    );
    assert!(!err.contains(".cargo/registry"), "{err}");
}

/// Ctrl+C (SIGINT) during a long run: it stops within a block, prints nothing on stdout,
/// says so on stderr in one line and exits 130.
#[cfg(unix)]
#[test]
fn ctrl_c_stops_a_long_run_cleanly() {
    use std::process::Stdio;
    let child = bin()
        .args(["montecarlo", "--samples", "10000000", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let t0 = std::time::Instant::now();
    let out = child.wait_with_output().unwrap();
    assert!(t0.elapsed().as_secs_f64() < 30.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(out.stdout.is_empty());
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("interrupted"), "{err}");
}

#[test]
fn contributions_and_tolerance_analysis_json_shapes() {
    let c = json(&["contributions", "--grid", "21x11", "--json"]);
    for fam in ["alpha", "phi"] {
        let f = &c[fam];
        for k in ["rho_mm", "z_mm", "sigma"] {
            assert!(f["worst"][k].is_number(), "{fam}.worst.{k}");
        }
        let shares = f["shares"].as_array().unwrap();
        assert_eq!(shares.len(), 9);
        let sum: f64 = shares.iter().map(|s| s["share"].as_f64().unwrap()).sum();
        assert!((sum - 1.0).abs() < 1e-9);
        // Largest first.
        let v: Vec<f64> = shares
            .iter()
            .map(|s| s["share"].as_f64().unwrap())
            .collect();
        assert!(v.windows(2).all(|w| w[0] >= w[1]));
        assert_eq!(f["mean_shares"].as_array().unwrap().len(), 9);
    }
    for k in ["alpha", "phi"] {
        assert!(c["worst_case"][k].as_f64().unwrap() >= c["rss3"][k].as_f64().unwrap());
    }
    // Cp: a [tolerance] file read at --cp 1.33, and every printed tolerance is ±3·Cp·σ.
    let a = json(&[
        "allocate",
        "--tolerances",
        "assets/article-table4.toml",
        "--cp",
        "1.33",
        "--grid",
        "11x7",
        "--json",
    ]);
    let k0 = &a["kinds"][0];
    assert!((k0["sigma"].as_f64().unwrap() - 4.0 / (3.0 * 1.33)).abs() < 1e-12);
    assert!((k0["tolerance"].as_f64().unwrap() - 4.0).abs() < 1e-12);
    assert_eq!(a["cp"], 1.33);
    fails(&["allocate", "--cp", "0", "--grid", "11x7"], "--cp");
    fails(&["contributions", "--cp", "-1"], "--cp");
    // Monte Carlo with a distribution: its name, the yield block, memory.
    let m = json(&[
        "montecarlo",
        "--samples",
        "100",
        "--grid",
        "5x3",
        "--distribution",
        "triangular",
        "--json",
    ]);
    assert_eq!(m["distribution"], "triangular");
    for k in ["worst", "mean", "ppm_out"] {
        assert!(m["yield"][k].is_number(), "yield.{k}");
    }
    assert!(m["memory_bytes"].as_u64().unwrap() > 0);
    fails(
        &["montecarlo", "--distribution", "cauchy"],
        "--distribution",
    );
    // A [distribution] table that differs from the flag makes it "mixed".
    let (_d, mixed) = temp_file(
        "m.toml",
        "[sigma]\ndld12 = 0.2\ndg12 = 0.5\nc12_r = 1.0\nc12_t = 0.9\ndld3 = 0.2\ndg3 = 6.0\nc3_r = 0.9\nc3_t = 6.0\nc3_z = 1.3\n[distribution]\ndld12 = \"uniform\"\n[shift]\ndld3 = 0.1\n",
    );
    let m = json(&[
        "montecarlo",
        "--samples",
        "50",
        "--grid",
        "5x3",
        "--tolerances",
        mixed.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(m["distribution"], "mixed");
    assert_eq!(m["shift"]["dld3"], 0.1);
    // errmap with a tolerance set: the covariance and the ellipsoid.
    let e = json(&[
        "errmap",
        "--pose",
        "500,0,100",
        "--tolerances",
        "assets/article-table4.toml",
        "--position-sigma",
        "5",
        "--json",
    ]);
    assert_eq!(e["covariance_um2"].as_array().unwrap().len(), 3);
    let axes = arr(&e["ellipsoid"]["axes_um"]);
    assert_eq!(axes.len(), 3);
    assert!(axes[0] >= axes[1] && axes[1] >= axes[2] && axes[2] > 0.0);
    assert_eq!(e["ellipsoid"]["directions"].as_array().unwrap().len(), 3);
    fails(
        &[
            "errmap",
            "--pose",
            "500,0,100",
            "--tolerances",
            "assets/article-table4.toml",
            "--position-sigma",
            "-1",
        ],
        "--position-sigma",
    );
}

/// A design whose task section is one pose (ρ = 50 mm, z = 192 mm) where link 3 passes
/// close to a strut of chain 2, with a `[clearance]` table: link radius 6.5 mm and a strut
/// radius `delta` mm past the contact of that couple (negative: short of it). The contact
/// comes from the core's model at small radii (the core's own test checks the model
/// against independently computed capsule distances).
fn touching_design(delta: f64) -> String {
    use fullcircle::clearance::{Parts, Solid};
    let mut d = fullcircle::design::Design::default();
    let (rho, z) = (50.0, 192.0);
    d.task.rho_min = rho;
    d.task.rho_max = rho + 1e-3;
    d.task.z_min = z;
    d.task.z_max = z + 1e-3;
    d.clearance.link_radius_mm = Some(1.0);
    d.clearance.strut_radius_mm = Some(1.0);
    let cfg = fullcircle::kinematics::inverse(
        &d,
        fullcircle::kinematics::Pose {
            theta0: 0.0,
            rho,
            z,
        },
    )
    .unwrap();
    let axes = Parts::new(&d, &cfg)
        .distances()
        .into_iter()
        .filter(|c| {
            matches!(
                (c.a, c.b),
                (Solid::ActiveLink(_), Solid::Strut(..)) | (Solid::Strut(..), Solid::ActiveLink(_))
            )
        })
        .map(|c| c.distance_mm + 2.0)
        .fold(f64::INFINITY, f64::min);
    d.clearance.link_radius_mm = Some(6.5);
    d.clearance.strut_radius_mm = Some(axes - 6.5 + delta);
    d.to_toml_string()
}

#[test]
fn check_design_and_the_optimiser_see_parts_that_touch_and_a_tenth_of_a_millimetre_flips_it() {
    let (_a, over) = temp_file("over.toml", &touching_design(0.05));
    let (_b, under) = temp_file("under.toml", &touching_design(-0.05));
    let v = json(&[
        "check-design",
        over.to_str().unwrap(),
        "--grid",
        "2x2",
        "--json",
    ]);
    assert_eq!(v["clearance"]["link_radius_mm"], 6.5);
    assert_eq!(v["interference"]["colliding_nodes"], 4, "{v}");
    assert_eq!(v["interference"]["closest"]["distance_mm"], 0.0, "{v}");
    let parts = v["interference"]["closest"]["parts"].to_string();
    // Link 3 touches a strut of chain 2 and, by the mirror symmetry, one of chain 1.
    assert!(
        parts.contains("active link 3") && parts.contains("strut "),
        "{parts}"
    );
    let warnings = v["warnings"].to_string();
    assert!(warnings.contains("interfering parts"), "{warnings}");
    let v = json(&[
        "check-design",
        under.to_str().unwrap(),
        "--grid",
        "2x2",
        "--json",
    ]);
    assert_eq!(v["interference"]["colliding_nodes"], 0, "{v}");
    let gap = v["interference"]["closest"]["distance_mm"]
        .as_f64()
        .unwrap();
    assert!((gap - 0.05).abs() < 1e-3, "{gap}");
    // The design search counts the touching start's nodes as interfering, and none of the
    // other's (both starts break the β limits at ρ = 50 mm, so both are refused).
    let search = |file: &Path| {
        run(&[
            "optimize-design",
            "--design",
            file.to_str().unwrap(),
            "--vary",
            "platform.half_length",
            "--grid",
            "2x2",
            "--evaluations",
            "10",
            "--json",
        ])
    };
    let out = search(&over);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("4 with interference"), "{err}");
    let out = search(&under);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(", 0 with interference"), "{err}");
    // The default design's radii are echoed, and it is free of interference.
    let v = json(&["check-design", "assets/default-design.toml", "--json"]);
    assert_eq!(v["clearance"]["link_radius_mm"], 0.12 * 80.0);
    assert_eq!(v["interference"]["colliding_nodes"], 0);
}

#[test]
fn the_ui_benchmark_refuses_a_bad_duration_before_opening_a_window() {
    for s in ["0", "-1", "nan", "4000"] {
        let out = bin()
            .args(["--benchmark-ui", "--seconds", s])
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{s}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("--seconds"), "{err}");
        assert!(out.stdout.is_empty());
    }
    // --seconds belongs to the benchmark.
    let out = bin().args(["--seconds", "5"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn check_design_names_the_solids_and_the_closest_points_and_refuses_a_bad_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let d = fullcircle::design::Design::default();
    let table = fullcircle::mesh::synthetic::mechanism(&d, dir.path(), 24, 6).unwrap();
    let path = dir.path().join("meshes.toml");
    std::fs::write(&path, format!("{}\n{table}", d.to_toml_string())).unwrap();
    let v = json(&[
        "check-design",
        path.to_str().unwrap(),
        "--grid",
        "6x4",
        "--json",
    ]);
    let ids = |k: &str| -> Vec<String> {
        (v["solids"][k].as_array().unwrap().iter())
            .map(|x| x.as_str().unwrap().to_string())
            .collect()
    };
    let mesh = ids("mesh");
    assert_eq!(mesh.len(), 12, "{mesh:?}");
    assert!(
        mesh.contains(&"platform.bracket".to_string())
            && mesh.contains(&"chain3.strut_2".to_string())
    );
    assert_eq!(ids("primitive"), vec!["z_axis".to_string()]);
    let c = &v["interference"]["closest"];
    let p: Vec<Vec<f64>> = (c["points_mm"].as_array().unwrap().iter())
        .map(|p| {
            p.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect();
    assert_eq!((p.len(), p[0].len(), p[1].len()), (2, 3, 3), "{c}");
    let gap =
        ((p[0][0] - p[1][0]).powi(2) + (p[0][1] - p[1][1]).powi(2) + (p[0][2] - p[1][2]).powi(2))
            .sqrt();
    let dist = c["distance_mm"].as_f64().unwrap();
    assert!(
        (gap - dist).abs() < 1e-6,
        "points {gap} mm apart, distance {dist} mm: {c}"
    );
    // Without meshes: every primitive, no mesh.
    let (_p, plain) = temp_file("plain.toml", &d.to_toml_string());
    let v = json(&[
        "check-design",
        plain.to_str().unwrap(),
        "--grid",
        "6x4",
        "--json",
    ]);
    assert_eq!(v["solids"]["mesh"].as_array().unwrap().len(), 0);
    assert_eq!(
        v["solids"]["primitive"].as_array().unwrap().len(),
        10,
        "{v}"
    );
    // A bad mesh: one line naming the key and the file, no output.
    std::fs::write(
        dir.path().join("bad.toml"),
        format!(
            "{}\n[meshes]\nplatform = \"nowhere.stl\"\n",
            d.to_toml_string()
        ),
    )
    .unwrap();
    fails(
        &[
            "check-design",
            dir.path().join("bad.toml").to_str().unwrap(),
        ],
        "meshes.\"platform\" = ",
    );
}
