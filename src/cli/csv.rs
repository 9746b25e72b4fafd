//! `--csv` of `allocate`, `contributions` and `montecarlo` (docs/cli.md): the table each
//! prints, built from the command's own JSON, so every number is the `--json` one.

use serde_json::{Value, json};

/// One CSV field: a number as JSON writes it (the shortest text that reads back as the same
/// f64), a string quoted where it must be, `true`/`false`, empty for null.
fn csv_field(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(t) if t.contains([',', '"', '\n']) => {
            format!("\"{}\"", t.replace('"', "\"\""))
        }
        Value::String(t) => t.clone(),
        other => other.to_string(),
    }
}

/// A CSV table: the header row, then each row.
fn csv_table(header: &[&str], rows: &[Vec<Value>]) -> String {
    let mut out = header.join(",");
    out.push('\n');
    for r in rows {
        out.push_str(&r.iter().map(csv_field).collect::<Vec<_>>().join(","));
        out.push('\n');
    }
    out
}

/// `allocate --csv`: a row per kind of each allocation printed (the GA, the optimum, or the
/// given set), the numbers of its JSON.
pub fn allocate_csv(json: &Value) -> String {
    let mut rows = Vec::new();
    let mut add = |j: &Value| {
        for k in j["kinds"].as_array().into_iter().flatten() {
            rows.push(vec![
                j["method"].clone(),
                k["name"].clone(),
                k["unit"].clone(),
                k["sigma"].clone(),
                k["tolerance"].clone(),
                k["inert"].clone(),
                j["cost"].clone(),
                j["cp"].clone(),
            ]);
        }
    };
    add(json);
    if let Some(o) = json.get("optimum") {
        add(o);
    }
    csv_table(
        &[
            "method",
            "kind",
            "unit",
            "sigma_um_or_urad",
            "tolerance_um_or_urad",
            "inert",
            "cost",
            "cp",
        ],
        &rows,
    )
}

/// `contributions --csv`: per error and kind the share at the worst node and the mean
/// share, and the stacks.
pub fn contributions_csv(json: &Value) -> String {
    let mut rows = Vec::new();
    for e in ["alpha", "phi"] {
        let f = &json[e];
        let mean = |name: &Value| {
            f["mean_shares"]
                .as_array()
                .into_iter()
                .flatten()
                .find(|m| m["name"] == *name)
                .map_or(Value::Null, |m| m["share"].clone())
        };
        for s in f["shares"].as_array().into_iter().flatten() {
            rows.push(vec![
                json!(e),
                s["name"].clone(),
                s["share"].clone(),
                mean(&s["name"]),
                f["worst"]["rho_mm"].clone(),
                f["worst"]["z_mm"].clone(),
                f["worst"]["sigma"].clone(),
                json["worst_case"][e].clone(),
                json["rss3"][e].clone(),
            ]);
        }
    }
    csv_table(
        &[
            "error",
            "kind",
            "share_at_worst",
            "mean_share",
            "worst_rho_mm",
            "worst_z_mm",
            "worst_sigma_urad",
            "worst_case_stack_urad",
            "rss3_urad",
        ],
        &rows,
    )
}

/// `montecarlo --csv`: its table — each figure with the first-order value and the bound
/// where it has them.
pub fn montecarlo_csv(json: &Value) -> String {
    let (p, e, b, y) = (
        &json["predicted"],
        &json["empirical"],
        &json["bounds"],
        &json["yield"],
    );
    let rows = vec![
        vec![
            json!("max_sigma_alpha"),
            json!("µrad"),
            p["max_sigma_alpha"].clone(),
            e["max_sigma_alpha"].clone(),
            b["sigma_alpha"].clone(),
        ],
        vec![
            json!("max_sigma_phi"),
            json!("µrad"),
            p["max_sigma_phi"].clone(),
            e["max_sigma_phi"].clone(),
            b["sigma_phi"].clone(),
        ],
        vec![
            json!("q9973_alpha"),
            json!("µrad"),
            Value::Null,
            e["q9973_alpha"].clone(),
            Value::Null,
        ],
        vec![
            json!("q9973_phi"),
            json!("µrad"),
            Value::Null,
            e["q9973_phi"].clone(),
            Value::Null,
        ],
        vec![
            json!("nonlinearity"),
            json!(""),
            Value::Null,
            json["nonlinearity"].clone(),
            Value::Null,
        ],
        vec![
            json!("yield_worst"),
            json!(""),
            Value::Null,
            y["worst"].clone(),
            Value::Null,
        ],
        vec![
            json!("yield_worst_ci95_low"),
            json!(""),
            Value::Null,
            y["worst_ci95"][0].clone(),
            Value::Null,
        ],
        vec![
            json!("yield_worst_ci95_high"),
            json!(""),
            Value::Null,
            y["worst_ci95"][1].clone(),
            Value::Null,
        ],
        vec![
            json!("yield_mean"),
            json!(""),
            Value::Null,
            y["mean"].clone(),
            Value::Null,
        ],
        vec![
            json!("ppm_out"),
            json!(""),
            Value::Null,
            y["ppm_out"].clone(),
            Value::Null,
        ],
    ];
    csv_table(
        &["quantity", "unit", "first_order", "monte_carlo", "bound"],
        &rows,
    )
}
