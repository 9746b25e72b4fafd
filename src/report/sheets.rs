//! The workbook's sheets (docs/cli.md "The workbook"), one function a table, from what the
//! report computed: each row the same f64 the matching subcommand's `--json` prints.

use super::Settings;
use super::html::today;
use super::workbook::{Cell, Sheet};
use crate::analysis::allocation::{Evaluation, Problem, optimum::Optimum};
use crate::analysis::contributions::Contributions;
use crate::analysis::montecarlo::MonteCarloResult;
use crate::analysis::sensitivity::{GlobalIndices, N_KINDS};
use crate::analysis::workspace::GridSize;
use crate::design::Design;
use crate::error_model::sources::{self, KINDS, N_SOURCES, kind_unit};
use crate::review::{Optimisation, Review};

/// `about`: the review, the design, the date, the version, the grid, the command, the
/// samples and seed, and each input file `(name, bytes, SHA-256)`.
pub fn about(
    review: &Review,
    design: &Design,
    grid: GridSize,
    settings: &Settings,
    command: &str,
    files: &[(&str, usize, String)],
) -> Sheet {
    let mut about = Sheet::new("about", &["item", "value", "bytes", "sha256"]);
    for (k, v) in [
        ("review", review.name.clone()),
        ("design", design.name.clone()),
        ("date", today()),
        ("fullcircle", env!("CARGO_PKG_VERSION").to_string()),
        ("grid", grid.to_string()),
        ("command", command.to_string()),
    ] {
        about.row(vec![k.into(), v.into(), Cell::Empty, Cell::Empty]);
    }
    for (k, v) in [
        ("samples", settings.samples as f64),
        ("seed", settings.seed as f64),
    ] {
        about.row(vec![k.into(), v.into(), Cell::Empty, Cell::Empty]);
    }
    for (name, bytes, hex) in files {
        about.row(vec![
            "input file".into(),
            (*name).into(),
            (*bytes).into(),
            hex.as_str().into(),
        ]);
    }
    about
}

/// A design value as a cell: numbers as numbers.
fn toml_cell(v: &toml::Value) -> Cell {
    match v {
        toml::Value::Float(f) => Cell::from(*f),
        toml::Value::Integer(i) => Cell::Num(*i as f64),
        toml::Value::Boolean(b) => Cell::Bool(*b),
        toml::Value::String(t) => Cell::Text(t.clone()),
        other => Cell::Text(other.to_string()),
    }
}

/// `design`: every key of the design, by section.
pub fn design(design: &Design) -> Sheet {
    let mut d = Sheet::new("design", &["section", "key", "value"]);
    if let Ok(toml::Value::Table(t)) = toml::Value::try_from(design) {
        for (section, v) in &t {
            match v {
                toml::Value::Table(keys) => {
                    for (key, x) in keys {
                        d.row(vec![
                            section.as_str().into(),
                            key.as_str().into(),
                            toml_cell(x),
                        ]);
                    }
                }
                x => d.row(vec!["".into(), section.as_str().into(), toml_cell(x)]),
            }
        }
    }
    d
}

/// `sensitivity`: the 48 global indices.
pub fn sensitivity(indices: &GlobalIndices) -> Sheet {
    let mut sens = Sheet::new(
        "sensitivity",
        &["source", "unit", "mu_alpha", "mu_phi", "mu_r", "inert"],
    );
    for k in 0..N_SOURCES {
        sens.row(vec![
            sources::source_name(k).into(),
            sources::source_unit(k).into(),
            indices.mu_alpha[k].into(),
            indices.mu_phi[k].into(),
            indices.mu_r[k].into(),
            indices.inert[k].into(),
        ]);
    }
    sens
}

/// `allocation`: each method's nine kinds (σ, ±T = 3·Cp·σ, its cost and maxima).
pub fn allocation(problem: &Problem, methods: &[(&str, &Evaluation)], cp: f64) -> Sheet {
    let mut alloc = Sheet::new(
        "allocation",
        &[
            "method",
            "kind",
            "unit",
            "sigma_um_or_urad",
            "tolerance_um_or_urad",
            "inert",
            "cost",
            "max_sigma_alpha_urad",
            "max_sigma_phi_urad",
        ],
    );
    for (method, e) in methods {
        for (k, kind) in KINDS.iter().enumerate() {
            alloc.row(vec![
                (*method).into(),
                (*kind).into(),
                kind_unit(k).into(),
                e.sigma[k].into(),
                (3.0 * cp * e.sigma[k]).into(),
                problem.inert[k].into(),
                e.cost.into(),
                e.max_sigma_alpha.into(),
                e.max_sigma_phi.into(),
            ]);
        }
    }
    alloc
}

/// `table4`: the article's set `t4`, its evaluation `e`, against the optimum's σ.
pub fn table4(t4: &[f64; N_KINDS], e: &Evaluation, optimum: &[f64; N_KINDS]) -> Sheet {
    let mut t = Sheet::new(
        "table4",
        &[
            "kind",
            "unit",
            "sigma_um_or_urad",
            "tolerance_3sigma_um_or_urad",
            "sigma_over_optimum",
            "cost",
            "max_sigma_alpha_urad",
            "max_sigma_phi_urad",
            "feasible",
        ],
    );
    for (k, kind) in KINDS.iter().enumerate() {
        t.row(vec![
            (*kind).into(),
            kind_unit(k).into(),
            t4[k].into(),
            (3.0 * t4[k]).into(),
            (t4[k] / optimum[k]).into(),
            e.cost.into(),
            e.max_sigma_alpha.into(),
            e.max_sigma_phi.into(),
            e.feasible.into(),
        ]);
    }
    t
}

/// `contributions`: per error and kind the shares, the worst node and the stacks.
pub fn contributions(contrib: &Contributions) -> Sheet {
    let mut c = Sheet::new(
        "contributions",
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
    );
    for (e, sh, stack, rss) in [
        (
            "alpha",
            &contrib.alpha,
            contrib.worst_case_alpha,
            contrib.rss3_alpha,
        ),
        (
            "phi",
            &contrib.phi,
            contrib.worst_case_phi,
            contrib.rss3_phi,
        ),
    ] {
        for (k, kind) in KINDS.iter().enumerate() {
            c.row(vec![
                e.into(),
                (*kind).into(),
                sh.at_worst[k].into(),
                sh.mean[k].into(),
                sh.worst_rho_mm.into(),
                sh.worst_z_mm.into(),
                sh.worst_sigma.into(),
                stack.into(),
                rss.into(),
            ]);
        }
    }
    c
}

/// `montecarlo`: each figure with the first-order value and the bound where it has them.
pub fn montecarlo(mc: &MonteCarloResult) -> Sheet {
    let mut m = Sheet::new(
        "montecarlo",
        &["quantity", "unit", "first_order", "monte_carlo", "bound"],
    );
    let e = || Cell::Empty;
    let rows: [(&str, &str, Cell, f64, Cell); 11] = [
        (
            "max_sigma_alpha",
            "µrad",
            mc.predicted_max_sigma_alpha.into(),
            mc.empirical_max_sigma_alpha,
            mc.bound_alpha.into(),
        ),
        (
            "max_sigma_phi",
            "µrad",
            mc.predicted_max_sigma_phi.into(),
            mc.empirical_max_sigma_phi,
            mc.bound_phi.into(),
        ),
        ("q9973_alpha", "µrad", e(), mc.q9973_alpha, e()),
        ("q9973_phi", "µrad", e(), mc.q9973_phi, e()),
        ("nonlinearity", "", e(), mc.nonlinearity, e()),
        ("yield_worst", "", e(), mc.yield_worst, e()),
        ("yield_worst_ci95_low", "", e(), mc.yield_worst_ci95[0], e()),
        (
            "yield_worst_ci95_high",
            "",
            e(),
            mc.yield_worst_ci95[1],
            e(),
        ),
        ("yield_mean", "", e(), mc.yield_mean, e()),
        ("ppm_out", "", e(), mc.ppm_out, e()),
        ("samples", "", e(), mc.samples as f64, e()),
    ];
    for (q, u, f, v, b) in rows {
        m.row(vec![q.into(), u.into(), f, v.into(), b]);
    }
    m
}

/// `compare`: design A's and B's certified optimum, and the review's set's maxima under
/// each.
pub fn compare(designs: &[(&Design, &Problem, &Optimum); 2], sigma: &[f64; N_KINDS]) -> Sheet {
    let mut sheet = Sheet::new(
        "compare",
        &[
            "design",
            "name",
            "kind",
            "unit",
            "optimum_sigma_um_or_urad",
            "optimum_cost",
            "review_set_max_sigma_alpha_urad",
            "review_set_max_sigma_phi_urad",
        ],
    );
    for (which, (d, p, o)) in ["A", "B"].iter().zip(designs) {
        let (ma, mp) = p.max_sigmas(sigma);
        for (k, kind) in KINDS.iter().enumerate() {
            sheet.row(vec![
                (*which).into(),
                d.name.as_str().into(),
                (*kind).into(),
                kind_unit(k).into(),
                o.evaluation.sigma[k].into(),
                o.evaluation.cost.into(),
                ma.into(),
                mp.into(),
            ]);
        }
    }
    sheet
}

/// `optimisation`: the review's `[optimisation]` table.
pub fn optimisation(o: &Optimisation) -> Sheet {
    let mut sheet = Sheet::new("optimisation", &["item", "value"]);
    let rows: [(&str, Cell); 9] = [
        ("vary", o.vary.join(", ").into()),
        ("range_pct", o.range_pct.into()),
        ("grid", o.grid.as_str().into()),
        ("clearance_mm", o.clearance_mm.into()),
        ("seed", (o.seed as f64).into()),
        ("evaluations", o.evaluations.into()),
        ("start_cost", o.start_cost.into()),
        ("best_cost", o.best_cost.into()),
        ("ratio", (o.best_cost / o.start_cost).into()),
    ];
    for (k, v) in rows {
        sheet.row(vec![k.into(), v]);
    }
    sheet
}
