//! `allocate`, `contributions` and `montecarlo --csv` (docs/cli.md): one header row, the
//! numbers of the same command's `--json` exactly (as f64).

use serde_json::Value;

fn out(args: &[&str]) -> String {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args(args)
        .output()
        .expect("binary runs");
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// The CSV as rows of fields (no field here holds a comma).
fn rows(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    (
        header,
        lines
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect(),
    )
}

fn num(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|_| panic!("'{s}' is not a number"))
}

#[test]
fn csv_tables_hold_the_json_numbers_exactly() {
    let g = ["--grid", "36x21"];
    // allocate: the GA's and the optimum's kinds.
    let args = ["allocate", g[0], g[1], "--generations", "20"];
    let j: Value = serde_json::from_str(&out(&[&args[..], &["--json"]].concat())).unwrap();
    let (h, r) = rows(&out(&[&args[..], &["--csv"]].concat()));
    assert_eq!(
        h[..5],
        [
            "method",
            "kind",
            "unit",
            "sigma_um_or_urad",
            "tolerance_um_or_urad"
        ]
    );
    assert_eq!(r.len(), 18);
    for (i, row) in r.iter().enumerate() {
        let src = if i < 9 { &j } else { &j["optimum"] };
        let k = &src["kinds"][i % 9];
        assert_eq!(row[0], src["method"].as_str().unwrap());
        assert_eq!(row[1], k["name"].as_str().unwrap());
        assert_eq!(num(&row[3]), k["sigma"].as_f64().unwrap());
        assert_eq!(num(&row[4]), k["tolerance"].as_f64().unwrap());
        assert_eq!(num(&row[6]), src["cost"].as_f64().unwrap());
    }
    // contributions: each error's shares.
    let j: Value = serde_json::from_str(&out(&["contributions", g[0], g[1], "--json"])).unwrap();
    let (h, r) = rows(&out(&["contributions", g[0], g[1], "--csv"]));
    assert_eq!(h[..4], ["error", "kind", "share_at_worst", "mean_share"]);
    assert_eq!(r.len(), 18);
    for row in &r {
        let f = &j[row[0].as_str()];
        let s = f["shares"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["name"] == row[1].as_str())
            .unwrap();
        assert_eq!(num(&row[2]), s["share"].as_f64().unwrap());
        assert_eq!(
            num(&row[7]),
            j["worst_case"][row[0].as_str()].as_f64().unwrap()
        );
    }
    // montecarlo: its figures.
    let args = ["montecarlo", "--samples", "200", "--grid", "9x5"];
    let j: Value = serde_json::from_str(&out(&[&args[..], &["--json"]].concat())).unwrap();
    let (h, r) = rows(&out(&[&args[..], &["--csv"]].concat()));
    assert_eq!(
        h,
        ["quantity", "unit", "first_order", "monte_carlo", "bound"]
    );
    let find = |q: &str| r.iter().find(|row| row[0] == q).unwrap().clone();
    let a = find("max_sigma_alpha");
    assert_eq!(
        num(&a[2]),
        j["predicted"]["max_sigma_alpha"].as_f64().unwrap()
    );
    assert_eq!(
        num(&a[3]),
        j["empirical"]["max_sigma_alpha"].as_f64().unwrap()
    );
    assert_eq!(num(&a[4]), j["bounds"]["sigma_alpha"].as_f64().unwrap());
    assert_eq!(
        num(&find("yield_worst")[3]),
        j["yield"]["worst"].as_f64().unwrap()
    );
    assert_eq!(
        num(&find("ppm_out")[3]),
        j["yield"]["ppm_out"].as_f64().unwrap()
    );
    assert_eq!(
        num(&find("yield_worst_ci95_high")[3]),
        j["yield"]["worst_ci95"][1].as_f64().unwrap()
    );
}
