//! `--mechanism FILE` on `ik`, `fk` and `errmap`, and `mechanism export` (docs/cli.md
//! "Mechanism files"): the same JSON shapes and values as the closed-form commands, the
//! usage error with `--design`, one-line refusals of bad files.

use super::cli::{fails, json, run};
use serde_json::Value;

const MECHANISM: &str = "assets/mechanisms/fullcircle.toml";

/// Every number of `a` equals `b`'s to `tol` of the largest magnitude in `a`; every key of
/// `a` is in `b` with the same shape (strings and booleans equal).
fn same_shape_and_values(a: &Value, b: &Value, tol: f64, scale: f64, at: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in x {
                let w = y.get(k).unwrap_or_else(|| panic!("{at}.{k} missing"));
                same_shape_and_values(v, w, tol, scale, &format!("{at}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            let scale = x
                .iter()
                .flat_map(numbers)
                .fold(0.0f64, |m, v| m.max(v.abs()));
            for (k, (v, w)) in x.iter().zip(y).enumerate() {
                same_shape_and_values(v, w, tol, scale, &format!("{at}[{k}]"));
            }
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let s = scale.max(x.abs()).max(1e-300);
            assert!((x - y).abs() <= tol * s, "{at}: {x} vs {y}");
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().unwrap()],
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        _ => Vec::new(),
    }
}

#[test]
fn ik_fk_and_errmap_give_the_closed_forms_json_from_the_numeric_engine() {
    for pose in ["400,200,80", "-300,500,10", "600,-100,190"] {
        for cmd in ["ik", "errmap"] {
            let closed = json(&[cmd, "--pose", pose, "--json"]);
            let numeric = json(&[cmd, "--pose", pose, "--json", "--mechanism", MECHANISM]);
            same_shape_and_values(&closed, &numeric, 1e-9, 0.0, cmd);
            assert_eq!(numeric["mechanism"], "default");
        }
    }
    let closed = json(&["fk", "--angles", "60,280,70", "--json"]);
    let numeric = json(&[
        "fk",
        "--angles",
        "60,280,70",
        "--json",
        "--mechanism",
        MECHANISM,
    ]);
    same_shape_and_values(&closed, &numeric, 1e-9, 0.0, "fk");
    // With a tolerance set: the same covariance and ellipsoid.
    let args = [
        "errmap",
        "--pose",
        "400,200,80",
        "--tolerances",
        "assets/article-table4.toml",
        "--json",
    ];
    let closed = json(&args);
    let mut with = args.to_vec();
    with.extend(["--mechanism", MECHANISM]);
    let numeric = json(&with);
    for key in ["covariance_um2", "covariance_local_um2"] {
        same_shape_and_values(&closed[key], &numeric[key], 1e-9, 0.0, key);
    }
    let (a, b) = (
        numbers(&closed["ellipsoid"]["axes_um"]),
        numbers(&numeric["ellipsoid"]["axes_um"]),
    );
    assert!(
        a.iter()
            .zip(&b)
            .all(|(x, y)| (x - y).abs() < 1e-9 * x.abs())
    );
    // The axes' directions, each up to its sign.
    for k in 0..3 {
        let (u, v) = (
            numbers(&closed["ellipsoid"]["directions"][k]),
            numbers(&numeric["ellipsoid"]["directions"][k]),
        );
        let dot: f64 = u.iter().zip(&v).map(|(x, y)| x * y).sum();
        assert!(
            (dot.abs() - 1.0).abs() < 1e-9,
            "direction {k}: {u:?} vs {v:?}"
        );
    }
}

#[test]
fn mechanism_export_writes_the_designs_file() {
    let o = run(&["mechanism", "export"]);
    assert!(o.status.success());
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        std::fs::read_to_string(MECHANISM).unwrap()
    );
    // Another design's file, written atomically, read back by --mechanism: its IK is the
    // closed form's for that design.
    let dir = tempfile::tempdir().unwrap();
    let design = dir.path().join("d.toml");
    let text = std::fs::read_to_string("assets/default-design.toml").unwrap();
    let text = text.replace("active_length = 325.0", "active_length = 340.0");
    assert!(text.contains("active_length = 340.0"));
    std::fs::write(&design, &text).unwrap();
    let out = dir.path().join("m.toml");
    let d = design.to_str().unwrap();
    let o = run(&[
        "--design",
        d,
        "mechanism",
        "export",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("60 primitives, 48 sources"));
    let closed = json(&["--design", d, "ik", "--pose", "450,100,120", "--json"]);
    let numeric = json(&[
        "ik",
        "--pose",
        "450,100,120",
        "--json",
        "--mechanism",
        out.to_str().unwrap(),
    ]);
    same_shape_and_values(&closed, &numeric, 1e-9, 0.0, "ik");
    let default = json(&["ik", "--pose", "450,100,120", "--json"]);
    assert_ne!(
        default["phi_deg"], closed["phi_deg"],
        "the design changed the answer"
    );
}

#[test]
fn design_with_mechanism_is_a_usage_error() {
    for args in [
        vec![
            "--design",
            "assets/default-design.toml",
            "ik",
            "--pose",
            "400,0,100",
            "--mechanism",
            MECHANISM,
        ],
        vec![
            "fk",
            "--angles",
            "60,280,70",
            "--mechanism",
            MECHANISM,
            "--design",
            "assets/default-design.toml",
        ],
        vec![
            "errmap",
            "--pose",
            "400,0,100",
            "--design",
            "assets/default-design.toml",
            "--mechanism",
            MECHANISM,
        ],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("--mechanism"), "{err}");
    }
}

#[test]
fn bad_mechanism_files_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(MECHANISM).unwrap();
    let cases = [
        (
            good.replacen("type = \"revolute\"", "type = \"prismatic\"", 1),
            "unknown joint type",
        ),
        (
            good.replacen("\"chain3.deA\" = -1.0", "\"chain3.deB\" = -1.0", 1),
            "unknown primitive 'chain3.deB'",
        ),
        (
            good.replacen("strut_mm = 325.0", "strut_mm = 325.5", 1),
            "does not close at the home pose",
        ),
        (good.replacen("format = 0", "format = 7", 1), "format 0"),
        ("format = 0\nname = [".to_string(), "mechanism file, line"),
    ];
    for (k, (text, needle)) in cases.iter().enumerate() {
        assert_ne!(text, &good, "case {k} changed nothing");
        let p = dir.path().join(format!("bad{k}.toml"));
        std::fs::write(&p, text).unwrap();
        fails(
            &[
                "ik",
                "--pose",
                "400,0,100",
                "--mechanism",
                p.to_str().unwrap(),
            ],
            needle,
        );
    }
    // Unreachable and on-axis poses, and bad angles: one line each, never NaN.
    fails(
        &["ik", "--pose", "5000,0,0", "--mechanism", MECHANISM],
        "unreachable: chain1",
    );
    fails(
        &["errmap", "--pose", "0,0,50", "--mechanism", MECHANISM],
        "Z axis",
    );
    fails(
        &["fk", "--angles", "90,270,170", "--mechanism", MECHANISM],
        "unreachable",
    );
    fails(
        &["fk", "--angles", "10,nan,30", "--mechanism", MECHANISM],
        "not a finite number",
    );
}

#[test]
fn a_delta_robots_file_runs_through_the_same_commands() {
    let delta = "assets/mechanisms/delta.toml";
    let ik = json(&[
        "ik",
        "--pose",
        "60,-40,-450",
        "--json",
        "--mechanism",
        delta,
    ]);
    let phi = numbers(&ik["phi_deg"]);
    let angles = format!("{},{},{}", phi[0], phi[1], phi[2]);
    let fk = json(&["fk", "--angles", &angles, "--json", "--mechanism", delta]);
    for (k, want) in [("x_mm", 60.0), ("y_mm", -40.0), ("z_mm", -450.0)] {
        assert!(
            (fk[k].as_f64().unwrap() - want).abs() < 1e-9,
            "{k}: {}",
            fk[k]
        );
    }
    let e = json(&[
        "errmap",
        "--pose",
        "60,-40,-450",
        "--json",
        "--mechanism",
        delta,
    ]);
    assert_eq!(
        e["position"]["rows"],
        serde_json::json!(["dr_x", "dr_y", "dr_z"])
    );
    assert_eq!(e["position"]["sources"].as_array().unwrap().len(), 48);
    assert_eq!(e["orientation"]["J"][0].as_array().unwrap().len(), 15);
    // The joint-line rotations are inert, as for fullcircle.
    let inert: Vec<&str> = e["inert_here"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(inert.contains(&"c1_x"), "{inert:?}");
    // A tolerance set is given for the 48 sources of docs/model.md, not the Delta's.
    fails(
        &[
            "errmap",
            "--pose",
            "60,-40,-450",
            "--mechanism",
            delta,
            "--tolerances",
            "assets/article-table4.toml",
        ],
        "does not have the 48 sources",
    );
}

#[test]
fn sources_that_miss_a_primitive_are_reported() {
    // c1_r without its −uA_r term: the platform-side joint pair's rotation is then carried by
    // no source, and errmap says so (the maps stay a least-squares fit).
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(MECHANISM).unwrap();
    let term = "\"chain1.uA_r\" = -1.0\n";
    let at = text.find("name = \"c1_r\"").unwrap();
    let cut = text[at..].find(term).unwrap() + at;
    let text = format!("{}{}", &text[..cut], &text[cut + term.len()..]);
    let p = dir.path().join("m.toml");
    std::fs::write(&p, text).unwrap();
    let file = p.to_str().unwrap();
    let o = run(&["errmap", "--pose", "400,200,80", "--mechanism", file]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains(
            "warning: the file's sources carry the primitives' first-order effect only to"
        ),
        "{out}"
    );
    let e = json(&[
        "errmap",
        "--pose",
        "400,200,80",
        "--json",
        "--mechanism",
        file,
    ]);
    assert!(e["lumping_residual"].as_f64().unwrap() > 1e-3);
}
