//! `sensitivity`, `allocate`, `montecarlo`.

use super::Report;
use super::table::Table;
use anyhow::{Context, Result, anyhow, bail};
use fullcircle::analysis::allocation::{
    self, Evaluation, Problem,
    ga::{self, GaSettings},
    optimum::{self, Constraint},
};
use fullcircle::analysis::contributions::Contributions;
use fullcircle::analysis::correlation::Correlation;
use fullcircle::analysis::distributions::Distribution;
use fullcircle::analysis::montecarlo::{self, MonteCarloSettings};
use fullcircle::analysis::sensitivity::{GlobalIndices, N_KINDS};
use fullcircle::analysis::workspace::GridSize;
use fullcircle::design::Design;
use fullcircle::error_model::sources::{self, KINDS, N_SOURCES, kind_unit};
use fullcircle::json::{evaluation as evaluation_json, optimum as optimum_json};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{Value, json};
use std::path::Path;
use std::time::Instant;

/// Allocation method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    Ga,
    Optimum,
    Both,
}

pub(super) fn progress_bar(len: u64, what: &str, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_prefix(what.to_string());
    bar
}

pub fn sensitivity(design: &Design, grid: &str, csv: bool) -> Result<Report> {
    let size = GridSize::parse(grid).map_err(|e| anyhow!("--grid {e}"))?;
    let g = GlobalIndices::compute(design, size);
    if g.reachable() == 0 {
        bail!("--grid {size}: no node of the task section is reachable");
    }
    let json = fullcircle::json::sensitivity(size, &g);
    let text = if csv {
        g.to_csv()
    } else {
        let mut t = Table::new(&[
            "source",
            "unit",
            "μ_α (µrad/u)",
            "μ_φ (µrad/u)",
            "μ_r (µm/u)",
            "",
        ]);
        for k in 0..N_SOURCES {
            t.row(vec![
                sources::source_name(k).into(),
                sources::source_unit(k).into(),
                format!("{:.4}", g.mu_alpha[k]),
                format!("{:.4}", g.mu_phi[k]),
                format!("{:.4}", g.mu_r[k]),
                if g.inert[k] {
                    "inert".into()
                } else {
                    String::new()
                },
            ]);
        }
        format!(
            "global sensitivity indices over the task section, grid {size} ({} unreachable nodes); u = the source's unit\n\n{}",
            g.unreachable,
            t.render()
        )
    };
    Ok(Report { json, text })
}

/// Builds the allocation problem over a grid.
fn problem(design: &Design, size: GridSize, correlation: &Correlation) -> Result<Problem> {
    if size.nodes() > allocation::MAX_ALLOCATION_NODES {
        bail!(
            "--grid {size}: {} nodes is more than the {} an allocation accepts (memory)",
            size.nodes(),
            allocation::MAX_ALLOCATION_NODES
        );
    }
    if correlation.across_kinds() && size.nodes() > allocation::MAX_CORRELATED_NODES {
        bail!(
            "--grid {size}: {} nodes is more than the {} an allocation under a correlation across kinds accepts (memory)",
            size.nodes(),
            allocation::MAX_CORRELATED_NODES
        );
    }
    let problem = Problem::compute_with(design, size, correlation);
    if problem.alpha.is_empty() {
        bail!("--grid {size}: no node of the task section is reachable");
    }
    Ok(problem)
}

fn allocation_table(
    cp: f64,
    title: &str,
    problem: &Problem,
    e: &Evaluation,
    opt_cost: f64,
) -> String {
    let head = if cp == 1.0 {
        "T = ±3σ".to_string()
    } else {
        format!("T = ±3·{cp}·σ")
    };
    let mut t = Table::new(&["kind", "unit", "σ", &head, ""]);
    for k in 0..N_KINDS {
        t.row(vec![
            KINDS[k].into(),
            kind_unit(k).into(),
            format!("{:.4}", e.sigma[k]),
            format!("±{:.3}", 3.0 * cp * e.sigma[k]),
            if problem.inert[k] {
                "inert".into()
            } else {
                String::new()
            },
        ]);
    }
    format!(
        "{title}\n{}cost {:.6}   (optimum {:.6}, ratio {:.4})   {}\nmax σ(δα) = {:.4} µrad (bound {:.4})   max σ(δφ) = {:.4} µrad (bound {:.4})\n",
        t.render(),
        e.cost,
        opt_cost,
        e.cost / opt_cost,
        if e.feasible { "feasible" } else { "INFEASIBLE" },
        e.max_sigma_alpha,
        problem.sigma_alpha_max,
        e.max_sigma_phi,
        problem.sigma_phi_max,
    )
}

pub struct AllocateArgs<'a> {
    /// `--cp` (the tolerance file's own cp otherwise, else 1).
    pub cp: Option<f64>,
    pub method: Method,
    pub seed: u64,
    pub grid: &'a str,
    pub tolerances: Option<&'a Path>,
    pub population: usize,
    pub generations: usize,
    pub quiet: bool,
    /// The correlation of the orientation sources (the GA, the optimum and its gradient).
    pub correlation: Correlation,
}

/// `allocate`: under a correlation, every JSON object of the output (the optimum's too)
/// echoes it.
pub fn allocate(design: &Design, args: AllocateArgs) -> Result<Report> {
    let correlation = args.correlation.clone();
    let mut r = allocate_with(design, args)?;
    if !correlation.is_independent() {
        let c = correlation.json();
        r.json["correlation"] = c.clone();
        if let Some(o) = r.json.get_mut("optimum") {
            o["correlation"] = c;
        }
        r.text.push_str(&format!(
            "
under the correlation of the orientation sources: {}
",
            correlation.describe()
        ));
    }
    Ok(r)
}

fn allocate_with(design: &Design, args: AllocateArgs) -> Result<Report> {
    let size = GridSize::parse(args.grid).map_err(|e| anyhow!("--grid {e}"))?;
    let problem = problem(design, size, &args.correlation)?;
    let t0 = Instant::now();
    let opt = optimum::solve(&problem).map_err(|e| anyhow!("certified optimum: {e}"))?;
    let opt_seconds = t0.elapsed().as_secs_f64();
    let opt_cost = opt.evaluation.cost;
    let given = match args.tolerances {
        Some(p) => Some((
            p,
            allocation::read_tolerance_set(p, args.cp).map_err(|e| anyhow!("--tolerances: {e}"))?,
        )),
        None => None,
    };
    let cp = given.as_ref().map(|(_, s)| s.cp).or(args.cp).unwrap_or(1.0);
    let opt_json = optimum_json(cp, design, &problem, &opt, opt_seconds);
    let mut text = String::new();
    if let Some(path) = args.tolerances {
        let sigma = given.as_ref().map(|(_, s)| s.sigma).unwrap_or_default();
        let e = problem.evaluate(sigma);
        let mut json = evaluation_json(cp, "given", &problem, &e, opt_cost, 0.0, &[]);
        json["optimum"] = opt_json;
        text.push_str(&allocation_table(
            cp,
            &format!("given tolerances ({})", path.display()),
            &problem,
            &e,
            opt_cost,
        ));
        return Ok(Report { json, text });
    }
    let mut opt_text = format!(
        "{}duality gap {:.3e}, {} interior-point iterations in {} cutting-plane rounds on {} of {} grid rows; largest violation over every row {:.1e}\nactive:",
        allocation_table(
            cp,
            "certified optimum (convex SOCP, Clarabel)",
            &problem,
            &opt.evaluation,
            opt_cost
        ),
        opt.duality_gap,
        opt.iterations,
        opt.rounds,
        opt.working_rows,
        problem.rows_before_pruning,
        opt.max_violation.max(0.0),
    );
    for c in opt.active() {
        opt_text.push_str(&match c {
            Constraint::Alpha(r) | Constraint::Phi(r) => {
                let (rho, z) = problem.row_point(r);
                let which = if matches!(c, Constraint::Alpha(_)) {
                    "σ(δα)"
                } else {
                    "σ(δφ)"
                };
                format!("  {which} at ρ = {rho:.2} mm, z = {z:.2} mm;")
            }
            Constraint::Upper(k) => format!("  {} = sup;", KINDS[k]),
        });
    }
    opt_text.push('\n');
    if args.method == Method::Optimum {
        return Ok(Report {
            json: opt_json,
            text: opt_text,
        });
    }
    let settings = GaSettings {
        seed: args.seed,
        population: args.population,
        generations: args.generations,
        ..GaSettings::default()
    };
    let bar = progress_bar(settings.generations as u64, "GA", args.quiet);
    let t0 = Instant::now();
    let result = ga::run(
        &problem,
        &settings,
        &mut |p| {
            bar.set_position(p.generation as u64);
            if let Some(c) = p.best_cost {
                bar.set_message(format!("best cost {c:.4}"));
            }
        },
        &super::INTERRUPTED,
    )
    .map_err(|e| match e {
        ga::GaError::Cancelled { .. } => super::Interrupted.into(),
        e => anyhow!("GA: {e}"),
    })?;
    bar.finish_and_clear();
    let seconds = t0.elapsed().as_secs_f64();
    let mut json = evaluation_json(
        cp,
        "ga",
        &problem,
        &result.best,
        opt_cost,
        seconds,
        &result.convergence,
    );
    json["seed"] = json!(args.seed);
    text.push_str(&allocation_table(
        cp,
        &format!(
            "genetic algorithm (population {}, {} generations, seed {}, {:.3} s)",
            settings.population, settings.generations, args.seed, seconds
        ),
        &problem,
        &result.best,
        opt_cost,
    ));
    if args.method == Method::Both {
        json["optimum"] = opt_json;
        text.push('\n');
        text.push_str(&opt_text);
    }
    Ok(Report { json, text })
}

pub struct MonteCarloArgs<'a> {
    pub samples: usize,
    pub seed: u64,
    pub grid: &'a str,
    /// The tolerance set (σ, and per kind a distribution and a shift) and where it came from.
    pub set: allocation::ToleranceSet,
    pub source: String,
    /// `--distribution`: every kind's, unless the set names one.
    pub distribution: &'a str,
    pub quiet: bool,
    /// The correlation of the orientation sources.
    pub correlation: Correlation,
    /// Kinds drawn from measured parts (the tolerance set's `[distribution]` files).
    pub parts: [Option<fullcircle::analysis::distributions::PartsSample>; N_KINDS],
}

pub fn montecarlo(design: &Design, args: MonteCarloArgs) -> Result<Report> {
    let size = GridSize::parse(args.grid).map_err(|e| anyhow!("--grid {e}"))?;
    let flag = Distribution::parse(args.distribution).ok_or_else(|| {
        anyhow!(
            "--distribution '{}': expected normal, uniform, triangular or truncnormal",
            args.distribution
        )
    })?;
    // A kind drawn from measured parts: its σ is the sample's (the first-order prediction),
    // not the table's.
    let mut sigma = args.set.sigma;
    for (k, p) in args.parts.iter().enumerate() {
        if let Some(p) = p {
            sigma[k] = p.sigma();
        }
    }
    let source = args.source.clone();
    let distribution: [Distribution; N_KINDS] =
        std::array::from_fn(|k| args.set.distribution[k].unwrap_or(flag));
    let distribution_name = if distribution.iter().all(|d| *d == flag) {
        flag.name()
    } else {
        "mixed"
    };
    let settings = MonteCarloSettings {
        samples: args.samples,
        seed: args.seed,
        grid: size,
        distribution,
        shift: args.set.shift,
        correlation: args.correlation.clone(),
        parts: args.parts.clone(),
    };
    let bar = progress_bar(args.samples as u64, "Monte Carlo", args.quiet);
    let t0 = Instant::now();
    let r = montecarlo::run(
        design,
        &sigma,
        &settings,
        &|d| bar.set_position(d as u64),
        &super::INTERRUPTED,
    )
    .map_err(|e| match e {
        montecarlo::MonteCarloError::Cancelled => super::Interrupted.into(),
        e @ montecarlo::MonteCarloError::Samples(_) => anyhow!("--samples: {e}"),
        e @ montecarlo::MonteCarloError::Memory { samples, grid, .. } => {
            anyhow!("--samples {samples} on --grid {grid}: {e}")
        }
        e => anyhow::Error::from(e),
    })?;
    bar.finish_and_clear();
    let seconds = t0.elapsed().as_secs_f64();
    let json = fullcircle::json::montecarlo(
        &r,
        &fullcircle::json::MonteCarloInputs {
            seed: args.seed,
            grid: size,
            source: &source,
            sigma: &sigma,
            distribution: &distribution,
            flag,
            shift: &args.set.shift,
            correlation: &args.correlation,
            parts: &args.parts,
            seconds,
        },
    );
    let mut t = Table::new(&["quantity (µrad)", "first order", "Monte Carlo", "bound"]);
    t.row(vec![
        "max σ(δα)".into(),
        format!("{:.4}", r.predicted_max_sigma_alpha),
        format!("{:.4}", r.empirical_max_sigma_alpha),
        format!("{:.4}", r.bound_alpha),
    ]);
    t.row(vec![
        "max σ(δφ)".into(),
        format!("{:.4}", r.predicted_max_sigma_phi),
        format!("{:.4}", r.empirical_max_sigma_phi),
        format!("{:.4}", r.bound_phi),
    ]);
    t.row(vec![
        "max q99.73 |δα|".into(),
        String::new(),
        format!("{:.4}", r.q9973_alpha),
        String::new(),
    ]);
    t.row(vec![
        "max q99.73 |δφ|".into(),
        String::new(),
        format!("{:.4}", r.q9973_phi),
        String::new(),
    ]);
    let yield_line = format!(
        "yield (|δα| ≤ 3[σ_α] and |θ_z| ≤ 3[σ_φ]): worst node {:.5}, mean {:.5}, {:.0} ppm out; distribution {distribution_name}\n",
        r.yield_worst, r.yield_mean, r.ppm_out
    );
    let text = format!(
        "Monte Carlo check of {source}: {} samples (seed {}) on grid {size} ({} nodes) through the exact solver, {:.2} s\n\n{}{yield_line}nonlinearity (RMS exact − first order, relative) {:.2e}\nallocation {}\n",
        r.samples,
        args.seed,
        r.nodes,
        seconds,
        t.render(),
        r.nonlinearity,
        if r.ok {
            "confirmed (ok)"
        } else {
            "NOT confirmed: an empirical σ exceeds its bound beyond sampling error"
        },
    );
    Ok(Report { json, text })
}

/// `contributions`: the kinds' shares at the worst node and over the ring, for δα and δφ; the
/// worst-case stack of the drawing tolerances beside 3σ RSS.
pub fn contributions(
    design: &Design,
    grid: &str,
    set: &allocation::ToleranceSet,
    source: &str,
    correlation: &Correlation,
) -> Result<Report> {
    let size = GridSize::parse(grid).map_err(|e| anyhow!("--grid {e}"))?;
    if size.nodes() > allocation::MAX_ALLOCATION_NODES {
        bail!(
            "--grid {size}: {} nodes is more than the {} contributions accept (memory)",
            size.nodes(),
            allocation::MAX_ALLOCATION_NODES
        );
    }
    if !correlation.is_independent() && size.nodes() > allocation::MAX_CORRELATED_NODES {
        bail!(
            "--grid {size}: {} nodes is more than the {} contributions under a correlation accept (memory)",
            size.nodes(),
            allocation::MAX_CORRELATED_NODES
        );
    }
    let c = Contributions::compute_with(design, size, &set.sigma, set.cp, correlation)
        .ok_or_else(|| anyhow!("--grid {size}: no node of the task section is reachable"))?;
    let sorted = |s: &[f64; N_KINDS]| -> Vec<(usize, f64)> {
        let mut v: Vec<(usize, f64)> = s.iter().copied().enumerate().collect();
        v.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        v
    };
    let list = |v: Vec<(usize, f64)>| -> Vec<Value> {
        v.into_iter()
            .map(|(k, s)| json!({"name": KINDS[k], "share": s}))
            .collect()
    };
    let family = |s: &fullcircle::analysis::contributions::Shares| {
        json!({
            "worst": {"rho_mm": s.worst_rho_mm, "z_mm": s.worst_z_mm, "sigma": s.worst_sigma},
            "shares": list(sorted(&s.at_worst)),
            "mean_shares": list((0..N_KINDS).map(|k| (k, s.mean[k])).collect()),
        })
    };
    let json = json!({
        "grid": [size.nr, size.nz],
        "tolerances": source,
        "cp": set.cp,
        "alpha": family(&c.alpha),
        "phi": family(&c.phi),
        "worst_case": {"alpha": c.worst_case_alpha, "phi": c.worst_case_phi},
        "rss3": {"alpha": c.rss3_alpha, "phi": c.rss3_phi},
    });
    let mut json = json;
    if !correlation.is_independent() {
        json["correlation"] = correlation.json();
        json["shares_are"] = json!("euler");
    }
    let mut text = format!(
        "contributions of {source} (drawing tolerances ±3·Cp·σ, Cp = {}) on grid {size}\n",
        set.cp
    );
    for (name, s) in [("tilt δα", &c.alpha), ("spin δφ", &c.phi)] {
        text.push_str(&format!(
            "\n{name}: worst node ρ = {:.2} mm, z = {:.2} mm, σ = {:.4} µrad\n",
            s.worst_rho_mm, s.worst_z_mm, s.worst_sigma
        ));
        let mut t = Table::new(&["kind", "share at worst", "mean share", ""]);
        for (k, share) in sorted(&s.at_worst) {
            let bar = "#".repeat((share * 40.0).round() as usize);
            t.row(vec![
                KINDS[k].into(),
                format!("{:.2} %", 100.0 * share),
                format!("{:.2} %", 100.0 * s.mean[k]),
                bar,
            ]);
        }
        text.push_str(&t.render());
    }
    text.push_str(&format!(
        "\nworst-case stack (every source at ±T): δα {:.4} µrad, δφ {:.4} µrad\n3σ RSS (the largest over the nodes): δα {:.4} µrad, δφ {:.4} µrad\n",
        c.worst_case_alpha, c.worst_case_phi, c.rss3_alpha, c.rss3_phi
    ));
    Ok(Report { json, text })
}

/// Arguments of `optimize-design`.
pub struct OptimizeArgs<'a> {
    pub vary: Option<&'a str>,
    pub range: f64,
    pub grid: &'a str,
    pub clearance: f64,
    pub seed: u64,
    pub evaluations: usize,
    pub out: Option<&'a Path>,
    pub quiet: bool,
    /// The correlation of the orientation sources the optimal cost is under.
    pub correlation: Correlation,
}

/// The design's sections and keys as JSON (`{section: {key: value}}`).
fn design_json(d: &Design) -> Value {
    serde_json::to_value(d).unwrap_or(Value::Null)
}

/// `optimize-design` (docs/cli.md).
pub fn optimize_design(design: &Design, args: OptimizeArgs) -> Result<Report> {
    use fullcircle::analysis::design_opt::{self, DIMENSIONS, Settings};
    let t0 = Instant::now();
    let vary: Vec<usize> = match args.vary {
        None => (0..DIMENSIONS.len()).collect(),
        Some(list) => {
            let mut v = Vec::new();
            for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
                let i = DIMENSIONS.iter().position(|d| *d == name).ok_or_else(|| {
                    anyhow!(
                        "--vary '{name}': not a dimension (one of {})",
                        DIMENSIONS.join(", ")
                    )
                })?;
                if !v.contains(&i) {
                    v.push(i);
                }
            }
            if v.is_empty() {
                bail!("--vary: give at least one dimension");
            }
            v
        }
    };
    if !(args.range.is_finite() && args.range > 0.0 && args.range < 100.0) {
        bail!("--range {}: must be above 0 and below 100 (%)", args.range);
    }
    if !(args.clearance.is_finite() && args.clearance >= 0.0) {
        bail!("--clearance {}: must be a number ≥ 0 (mm)", args.clearance);
    }
    if let Some(out) = args.out
        && let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty())
        && !parent.is_dir()
    {
        bail!(
            "--out '{}': folder '{}' does not exist",
            out.display(),
            parent.display()
        );
    }
    let grid = GridSize::parse(args.grid).map_err(|e| anyhow!("--grid {e}"))?;
    if !args.correlation.is_independent() && grid.nodes() > allocation::MAX_CORRELATED_NODES {
        bail!(
            "--grid {grid}: {} nodes is more than the {} a search under a correlation accepts (memory)",
            grid.nodes(),
            allocation::MAX_CORRELATED_NODES
        );
    }
    let settings = Settings {
        vary,
        range: args.range / 100.0,
        grid,
        clearance_mm: args.clearance,
        seed: args.seed,
        evaluations: args.evaluations,
        correlation: args.correlation.clone(),
    };
    let bar = (!args.quiet).then(|| {
        let b = indicatif::ProgressBar::new_spinner();
        b.set_message("searching");
        b
    });
    let progress = |it: usize, best: f64| {
        if let Some(b) = &bar {
            b.set_message(format!("iteration {it}: best cost {best:.4}"));
            b.tick();
        }
    };
    let outcome = design_opt::optimise(design, &settings, &progress, &super::INTERRUPTED).map_err(
        |e| match e {
            design_opt::OptimiseError::Cancelled => anyhow::Error::from(super::Interrupted),
            e => anyhow!("optimize-design: {e}"),
        },
    )?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    super::check_interrupted()?;
    if let Some(out) = args.out {
        let folder =
            fullcircle::review::absolute(out.parent().unwrap_or(std::path::Path::new(".")));
        fullcircle::files::write_atomic(out, outcome.best.to_toml_in(&folder).as_bytes())
            .with_context(|| format!("--out '{}'", out.display()))?;
    }
    let seconds = t0.elapsed().as_secs_f64();
    let ratio = outcome.best_cost / outcome.start_cost;
    let json = json!({
        "start": {"cost": outcome.start_cost},
        "best": {"cost": outcome.best_cost, "design": design_json(&outcome.best)},
        "ratio": ratio,
        "evaluations": outcome.evaluations,
        "seconds": seconds,
        "seed": args.seed,
        "convergence": outcome.convergence,
    });
    let mut text = format!(
        "design '{}': certified optimal cost {:.4} → {:.4} (× {:.3}) in {} evaluations, {:.1} s\n",
        design.name, outcome.start_cost, outcome.best_cost, ratio, outcome.evaluations, seconds
    );
    let mut t = Table::new(&["dimension", "start", "best", "change"]);
    for name in DIMENSIONS {
        let (a, b) = (
            design_opt::get(design, name).unwrap_or(0.0),
            design_opt::get(&outcome.best, name).unwrap_or(0.0),
        );
        t.row(vec![
            name.to_string(),
            format!("{a:.3}"),
            format!("{b:.3}"),
            format!("{:+.2} %", 100.0 * (b / a - 1.0)),
        ]);
    }
    text.push_str(&t.render());
    if let Some(out) = args.out {
        text.push_str(&format!("wrote {}\n", out.display()));
    }
    let mut json = json;
    if !args.correlation.is_independent() {
        json["correlation"] = args.correlation.json();
    }
    Ok(Report { json, text })
}
