//! Correlated errors through the command line (docs/cli.md "Correlated errors"): the
//! identity gives today's JSON exactly, a correlation is echoed and changes the optimum,
//! contributions are Euler shares that sum to 1, Monte Carlo says how it drew and gives the
//! yield's interval, a review's `[correlation]` is used, a matrix that is not positive
//! semidefinite is refused with its smallest eigenvalue.

use serde_json::Value;

fn run(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Drops what differs between two runs of the same computation (timings).
fn timeless(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("seconds");
        for (_, x) in o.iter_mut() {
            *x = timeless(x.take());
        }
    }
    v
}

#[test]
fn correlation_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let identity = file("identity.toml", "[correlation]\nwithin_kind = 0.0\n");
    let within = file("within.toml", "[correlation]\nwithin_kind = 0.6\n");
    let across = file(
        "across.toml",
        "[correlation]\nwithin_kind = 0.6\npairs = [ { a = \"dld1\", b = \"dld3\", rho = 0.3 } ]\n",
    );
    let g = ["--grid", "36x21"];
    // R = I: today's JSON, to the last digit.
    let plain = json(&["allocate", "--method", "optimum", g[0], g[1], "--json"]);
    let same = json(&[
        "allocate",
        "--method",
        "optimum",
        g[0],
        g[1],
        "--correlation",
        &identity,
        "--json",
    ]);
    assert_eq!(timeless(plain.clone()), timeless(same));
    for (f, min) in [(&within, 0.4), (&across, 0.0)] {
        let a = json(&[
            "allocate",
            "--method",
            "optimum",
            g[0],
            g[1],
            "--correlation",
            f,
            "--json",
        ]);
        let c = &a["correlation"];
        assert_eq!(c["within_kind"], 0.6);
        assert!(c["min_eigenvalue"].as_f64().unwrap() > min - 1e-9);
        assert!(a["duality_gap"].as_f64().unwrap() <= 1e-6 * a["cost"].as_f64().unwrap());
        assert_ne!(a["cost"], plain["cost"]);
    }
    // Contributions: Euler shares, summing to 1, with the correlation echoed.
    let sigma = "[sigma]\ndld12 = 0.3\ndg12 = 0.6\nc12_r = 1.0\nc12_t = 1.0\ndld3 = 0.25\n\
                 dg3 = 6.0\nc3_r = 0.9\nc3_t = 6.0\nc3_z = 1.4\n";
    let tol = file(
        "tol.toml",
        &format!("{sigma}\n[correlation]\nwithin_kind = 0.6\n"),
    );
    let c = json(&["contributions", "--tolerances", &tol, g[0], g[1], "--json"]);
    assert_eq!(c["shares_are"], "euler");
    assert_eq!(c["correlation"]["within_kind"], 0.6);
    let total: f64 = c["alpha"]["shares"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["share"].as_f64().unwrap())
        .sum();
    assert!((total - 1.0).abs() < 1e-12, "{total}");
    // --correlation wins over the tolerances file's.
    let w = json(&[
        "contributions",
        "--tolerances",
        &tol,
        "--correlation",
        &across,
        g[0],
        g[1],
        "--json",
    ]);
    assert_eq!(w["correlation"]["pairs"][0]["b"], "dld3");
    // Monte Carlo: how it drew, and the worst node's yield with its interval.
    let m = json(&[
        "montecarlo",
        "--tolerances",
        &tol,
        "--samples",
        "300",
        "--grid",
        "9x5",
        "--json",
    ]);
    assert_eq!(m["correlated_draws"], "exact");
    let ci = m["yield"]["worst_ci95"].as_array().unwrap();
    let worst = m["yield"]["worst"].as_f64().unwrap();
    assert!(ci[0].as_f64().unwrap() <= worst && worst <= ci[1].as_f64().unwrap());
    let u = json(&[
        "montecarlo",
        "--tolerances",
        &tol,
        "--samples",
        "300",
        "--grid",
        "9x5",
        "--distribution",
        "uniform",
        "--json",
    ]);
    assert_eq!(u["correlated_draws"], "gaussian_copula");
    // Without a correlation the keys are today's, with the interval added.
    let i = json(&["montecarlo", "--samples", "300", "--grid", "9x5", "--json"]);
    assert!(i.get("correlation").is_none() && i["yield"]["worst_ci95"].is_array());
    // A review's [correlation] is the default.
    let review = file(
        "r.toml",
        &format!("[review]\nname = \"matched\"\n\n{sigma}\n[correlation]\nwithin_kind = 0.6\n"),
    );
    let r = json(&[
        "allocate", "--method", "optimum", "--review", &review, g[0], g[1], "--json",
    ]);
    let f = json(&[
        "allocate",
        "--method",
        "optimum",
        "--correlation",
        &within,
        g[0],
        g[1],
        "--json",
    ]);
    assert_eq!(r["cost"], f["cost"]);
    // Refused: not positive semidefinite (its smallest eigenvalue named), a bad key, a
    // file without the table.
    let bad = file(
        "bad.toml",
        "[correlation]\nwithin_kind = 0.9\npairs = [ { a = \"dld1\", b = \"dg1\", rho = 0.9 }, { a = \"dld2\", b = \"dg1\", rho = -0.9 } ]\n",
    );
    for (f, needle) in [
        (bad.as_str(), "smallest eigenvalue -0.95"),
        (
            &file("key.toml", "[correlation]\nwithin_kind = 2.0\n"),
            "correlation.within_kind",
        ),
        (&file("none.toml", "[sigma]\n"), "no [correlation] table"),
    ] {
        let out = run(&["allocate", "--correlation", f, "--json"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success());
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "'{needle}' not in {err}");
    }
    // Measured parts: drawn with replacement, named with their mean and σ; from a
    // tolerances file and from a review, relative to the file that names them.
    file(
        "parts.csv",
        "deviation\n0.31\n-0.12\n0.05\n0.22\n-0.3\n0.1\n",
    );
    let with_parts = file(
        "parts-tol.toml",
        &format!("{sigma}\n[distribution]\ndld3 = {{ file = \"parts.csv\" }}\n"),
    );
    let m = json(&[
        "montecarlo",
        "--tolerances",
        &with_parts,
        "--samples",
        "200",
        "--grid",
        "9x5",
        "--json",
    ]);
    let p = &m["parts"]["dld3"];
    assert_eq!(p["n"], 6);
    let v = [0.31, -0.12, 0.05, 0.22, -0.3, 0.1];
    let mean = v.iter().sum::<f64>() / 6.0;
    assert!((p["mean"].as_f64().unwrap() - mean).abs() < 1e-15);
    assert_eq!(m["distributions"]["dld3"], "parts");
    assert_eq!(m["sigma"]["dld3"], p["sigma"]);
    let review = file(
        "parts-review.toml",
        &format!(
            "[review]\nname = \"batch\"\n\n{sigma}\n[distribution]\ndld3 = {{ file = \"parts.csv\" }}\n"
        ),
    );
    let r = json(&[
        "montecarlo",
        "--review",
        &review,
        "--samples",
        "200",
        "--grid",
        "9x5",
        "--json",
    ]);
    assert_eq!(r["parts"], m["parts"]);
    file("bad-parts.csv", "deviation\n0.3\nabc\n");
    let bad = file(
        "bad-parts.toml",
        &format!("{sigma}\n[distribution]\ndld3 = {{ file = \"bad-parts.csv\" }}\n"),
    );
    let out = run(&["montecarlo", "--tolerances", &bad, "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("line 3") && err.contains("dld3"), "{err}");
}
