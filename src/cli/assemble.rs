//! `fullcircle assemble` (docs/cli.md "assemble", docs/model.md §16): measured
//! struts paired into machines (`--struts`), or how loose matching lets the struts be
//! (`--plan`).

use super::Report;
use super::table::Table;
use anyhow::{Result, anyhow, bail};
use fullcircle::analysis::allocation::ToleranceSet;
use fullcircle::analysis::distributions::Distribution;
use fullcircle::analysis::montecarlo::MonteCarloSettings;
use fullcircle::analysis::sensitivity::N_KINDS;
use fullcircle::analysis::workspace::GridSize;
use fullcircle::assembly::{
    self, AssembleSettings, AssemblyError, Objective, PlanSettings, ReviewAssembly, StrutsFile,
};
use fullcircle::design::Design;
use std::path::{Path, PathBuf};

/// What `assemble` was given (flags; `None` where the review's `[assembly]` or the default
/// applies).
pub struct AssembleArgs {
    pub struts: Option<PathBuf>,
    pub plan: bool,
    pub machines: Option<i64>,
    pub objective: Option<String>,
    pub samples: Option<u64>,
    pub seed: u64,
    pub grid: String,
    pub out: Option<PathBuf>,
    pub batch: Option<i64>,
    pub spares: Option<String>,
    pub u_um: Option<f64>,
    pub batches: Option<i64>,
    pub set: ToleranceSet,
    /// Kinds drawn from measured parts in the machines' Monte Carlo (the tolerance set's).
    pub parts: [Option<fullcircle::analysis::distributions::PartsSample>; N_KINDS],
    /// Where the tolerance set came from, for the text.
    pub source: String,
    pub quiet: bool,
}

/// A share given as a number or a fraction `a/b`.
fn parse_share(text: &str) -> Option<f64> {
    let t = text.trim();
    match t.split_once('/') {
        Some((a, b)) => {
            let (a, b): (f64, f64) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
            (b != 0.0).then(|| a / b)
        }
        None => t.parse().ok(),
    }
    .filter(|v: &f64| v.is_finite())
}

/// An assembly's error as the command line says it: a setting named by its flag.
fn error(e: AssemblyError) -> anyhow::Error {
    match e {
        AssemblyError::Cancelled => super::Interrupted.into(),
        AssemblyError::Setting { key, message } => {
            anyhow!("--{} {message}", key.replace('_', "-"))
        }
        e => anyhow!("{e}"),
    }
}

/// Runs `assemble`.
pub fn assemble(
    design: &Design,
    review: Option<&ReviewAssembly>,
    a: AssembleArgs,
) -> Result<Report> {
    let from = review.cloned().unwrap_or_default();
    let grid = GridSize::parse(&a.grid).map_err(|e| anyhow!("--grid {e}"))?;
    if a.plan {
        for (given, flag) in [
            (a.machines.is_some(), "--machines"),
            (a.objective.is_some(), "--objective"),
            (a.samples.is_some(), "--samples"),
            (a.out.is_some(), "--out"),
        ] {
            if given {
                bail!("{flag} is a setting of an assembly of measured struts: leave out --plan");
            }
        }
        let d = from.plan_settings();
        let batch = match a.batch {
            Some(b) if !(2..=10_000).contains(&b) => {
                bail!("--batch {b}: a batch holds 2 to 10,000 struts")
            }
            Some(b) => b as usize,
            None => d.batch,
        };
        let spares = match a.spares.as_deref() {
            Some(t) => parse_share(t).ok_or_else(|| {
                anyhow!("--spares '{t}': give the spare share as a number or a fraction, e.g. 1/6")
            })?,
            None => d.spares,
        };
        let batches = a.batches.unwrap_or(d.batches as i64);
        if batches < 1 {
            bail!("--batches {batches}: simulate at least one batch");
        }
        let settings = PlanSettings {
            batch,
            spares,
            u_um: a.u_um.unwrap_or(d.u_um),
            batches: batches as usize,
            seed: a.seed,
        };
        settings
            .check()
            .map_err(|(key, message)| error(AssemblyError::Setting { key, message }))?;
        return plan(design, &settings, grid, &a);
    }
    for (given, flag) in [
        (a.batch.is_some(), "--batch"),
        (a.spares.is_some(), "--spares"),
        (a.u_um.is_some(), "--u-um"),
        (a.batches.is_some(), "--batches"),
    ] {
        if given {
            bail!("{flag} is a setting of the plan: give --plan");
        }
    }
    let file = match (&a.struts, &from.struts) {
        (Some(p), _) => StrutsFile::read(p).map_err(|e| anyhow!("--struts {e}"))?,
        (None, Some(f)) => f.clone(),
        (None, None) => bail!(
            "assemble: give --struts FILE.csv (the measured struts) or --plan (a review's [assembly] struts are the default)"
        ),
    };
    let objective = match a.objective.as_deref() {
        Some(o) => {
            Objective::parse(o).ok_or_else(|| anyhow!("--objective '{o}': expected max or rss"))?
        }
        None => from.objective.unwrap_or_default(),
    };
    let machines = match a.machines {
        Some(m) if m < 1 => bail!("--machines {m}: build at least one machine"),
        Some(m) => Some(m as usize),
        None => from.machines,
    };
    let samples = a.samples.unwrap_or(2000);
    if samples == 1 {
        bail!("--samples 1: give 0 (no Monte Carlo) or 2 to 10,000,000");
    }
    let struts = &file.struts[..];
    let settings = AssembleSettings {
        objective,
        machines,
        grid,
        monte_carlo: MonteCarloSettings {
            samples: samples as usize,
            seed: a.seed,
            distribution: std::array::from_fn(|k| {
                a.set.distribution[k].unwrap_or(Distribution::Normal)
            }),
            shift: a.set.shift,
            parts: a.parts.clone(),
            ..MonteCarloSettings::default()
        },
    };
    let count = assembly::machines::machines_to_build(struts, machines).map_err(|e| match e {
        AssemblyError::Setting {
            key: "struts",
            message,
        } => {
            anyhow!("--struts '{}': {message}", file.path.display())
        }
        // The count came from the review's [assembly], not a flag.
        AssemblyError::Setting {
            key: "machines",
            message,
        } if a.machines.is_none() => anyhow!("--review: assembly.machines {message}"),
        e => error(e),
    })?;
    let bar = super::analysis::progress_bar(
        if samples > 0 { 2 * count as u64 } else { 0 },
        "machines' Monte Carlo",
        a.quiet || samples == 0,
    );
    let r = assembly::assemble(
        design,
        struts,
        &a.set.sigma,
        &settings,
        &|d| bar.set_position(d as u64),
        &super::INTERRUPTED,
    )
    .map_err(|e| match e {
        AssemblyError::Input(m) if m.starts_with("line ") => {
            anyhow!("--struts '{}': {m}", file.path.display())
        }
        e => error(e),
    })?;
    bar.finish_and_clear();
    let mut json = fullcircle::json::assemble(&r, struts);
    json["struts_file"] = serde_json::json!(file.path.display().to_string());
    json["tolerances"] = serde_json::json!(a.source);
    if let Some(out) = a.out.as_deref() {
        write_pairs(out, &r.matched, struts)?;
    }
    Ok(Report {
        text: text(&r, struts, &a.source, a.out.as_deref()),
        json,
    })
}

/// The `--out` file: a row per pair of every machine, written atomically.
fn write_pairs(out: &Path, a: &assembly::Assembly, struts: &[assembly::Strut]) -> Result<()> {
    let bytes = assembly::machines::pairs_csv(a, struts);
    fullcircle::files::write_atomic(out, &bytes)
        .map_err(|e| anyhow!("--out '{}': {e}", out.display()))
}

fn text(
    r: &assembly::AssemblyResult,
    struts: &[assembly::Strut],
    source: &str,
    out: Option<&Path>,
) -> String {
    let id = |i: usize| struts[i].id.as_str();
    let unit = match r.objective {
        Objective::Max => "µm",
        Objective::Rss => "µm²",
    };
    let mut s = format!(
        "selective assembly ({} of Δld), {}, judged at {source}

",
        r.objective.name(),
        assembly::struts::machines_text(r.matched.machines.len())
    );
    let mut t = Table::new(&[
        "machine",
        "chain 1 (a,b)",
        "chain 2 (a,b)",
        "chain 3 (a,b)",
        "Δld 1,2,3 (µm)",
        "RMS δα worst (µrad)",
        "RMS δφ worst (µrad)",
        "yield",
        "file order: RMS δα",
        "yield",
    ]);
    let yield_of = |m: &assembly::Machine| {
        m.monte_carlo
            .as_ref()
            .map_or("—".to_string(), |mc| format!("{:.4}", mc.yield_worst))
    };
    for (k, (m, f)) in r
        .matched
        .machines
        .iter()
        .zip(&r.file_order.machines)
        .enumerate()
    {
        let pair = |c: usize| format!("{},{}", id(m.pairs[c].struts[0]), id(m.pairs[c].struts[1]));
        t.row(vec![
            (k + 1).to_string(),
            pair(0),
            pair(1),
            pair(2),
            format!(
                "{:.3}, {:.3}, {:.3}",
                m.pairs[0].dld_um, m.pairs[1].dld_um, m.pairs[2].dld_um
            ),
            format!("{:.3}", m.rms_alpha_worst_urad),
            format!("{:.3}", m.rms_phi_worst_urad),
            yield_of(m),
            format!("{:.3}", f.rms_alpha_worst_urad),
            yield_of(f),
        ]);
    }
    s.push_str(&t.render());
    s.push_str(&format!(
        "\nobjective ({unit}): chain 12 {:.6}, chain 3 {:.6}; in file order {:.6}, {:.6}\n",
        r.matched.objective_value[0],
        r.matched.objective_value[1],
        r.file_order.objective_value[0],
        r.file_order.objective_value[1]
    ));
    if !r.matched.unused.is_empty() {
        let ids: Vec<&str> = r.matched.unused.iter().map(|&i| id(i)).collect();
        s.push_str(&format!("unused: {}\n", ids.join(", ")));
    }
    if let Some(out) = out {
        s.push_str(&format!("pairs written to {}\n", out.display()));
    }
    s
}

fn plan(
    design: &Design,
    settings: &PlanSettings,
    grid: GridSize,
    a: &AssembleArgs,
) -> Result<Report> {
    let steps = 2 + assembly::plan::TABLE_BATCHES.len() * assembly::plan::TABLE_SPARES.len();
    let bar = super::analysis::progress_bar(steps as u64, "plan", a.quiet);
    let p = assembly::plan(
        design,
        &a.set.sigma,
        settings,
        grid,
        true,
        &|d| bar.set_position(d as u64),
        &super::INTERRUPTED,
    )
    .map_err(error)?;
    bar.finish_and_clear();
    let mut json = fullcircle::json::plan(&p);
    json["tolerances"] = serde_json::json!(a.source);
    let mut s = format!(
        "matched struts: batches of {} with {:.3} spare ({} pairs), u = {} µm, {} batches simulated; σ* from {}\n\n",
        settings.batch,
        settings.spares,
        settings.pairs(),
        settings.u_um,
        settings.batches,
        a.source
    );
    let mut t = Table::new(&[
        "type",
        "σ*(Δld) µm",
        "strut σ random µm",
        "strut σ matched µm",
        "loosening",
        "σ(Δla) random",
        "σ(Δla) matched",
    ]);
    for (name, k) in [("chain 12", &p.dld12), ("chain 3", &p.dld3)] {
        t.row(vec![
            name.into(),
            format!("{:.4}", k.sigma_star_um),
            format!("{:.4}", k.strut_sigma_random_um),
            format!("{:.4}", k.strut_sigma_matched_um),
            format!("{:.2}×", k.loosening),
            format!("{:.4}", k.dla_sigma_random_um),
            format!("{:.4}", k.dla_sigma_matched_um),
        ]);
    }
    s.push_str(&t.render());
    s.push_str(&format!(
        "\nposition error of Δla at the worst node (compensatable by calibration): σ(Δr) {:.4} µm random, {:.4} µm matched\n\nloosening (chain 12 / chain 3) by batch and spare share:\n",
        p.rms_r_worst_um_random, p.rms_r_worst_um_matched
    ));
    let mut header = vec!["batch".to_string()];
    header.extend(
        assembly::plan::TABLE_SPARES
            .iter()
            .map(|f| format!("spares {}", share_text(*f))),
    );
    let refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut table = Table::new(&refs);
    for (b, row) in p
        .table
        .chunks(assembly::plan::TABLE_SPARES.len())
        .enumerate()
    {
        let mut cells = vec![assembly::plan::TABLE_BATCHES[b].to_string()];
        cells.extend(
            row.iter()
                .map(|c| format!("{:.2} / {:.2}", c.loosening12, c.loosening3)),
        );
        table.row(cells);
    }
    s.push_str(&table.render());
    Ok(Report { json, text: s })
}

/// 0, 1/6, 1/3 as people write them.
pub fn share_text(f: f64) -> String {
    for d in [2u32, 3, 4, 5, 6, 8, 10, 12] {
        let n = f * d as f64;
        if (n - n.round()).abs() < 1e-9 && n.round() > 0.0 {
            return format!("{}/{d}", n.round() as u32);
        }
    }
    format!("{f}")
}
