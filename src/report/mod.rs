//! The review report (docs/cli.md "report"): one self-contained HTML file for a review's
//! minutes — the inputs with their hashes, the design, renders of the views and the play
//! path, the sensitivity indices, the allocation (GA and certified optimum), the tolerance
//! set under review with its contributions and Monte Carlo check, and a drawing-ready
//! tolerance table. Charts are inline SVG (plotters), images `data:` URIs; nothing external
//! is referred to. Every figure comes from the same library calls the subcommands make for
//! the same inputs.
//!
//! It sits above the analyses and the renderer and below the command line and the app.

mod assembly;
mod calibration;
pub mod charts;
pub mod html;
pub mod media;
mod notes;
mod sections;
mod sheets;
pub mod viewer;
mod views;
pub mod workbook;

use crate::analysis::allocation::{self, Problem, ga, optimum};
use crate::analysis::compare;
use crate::analysis::contributions::ContributionGrid;
use crate::analysis::distributions::Distribution;
use crate::analysis::montecarlo::{self, MonteCarloSettings};
use crate::analysis::sensitivity::{GlobalIndices, N_KINDS};
use crate::analysis::workspace::GridSize;

use crate::error_model::sources::{self, KINDS, N_POSITION, N_SOURCES, kind_unit};
use crate::review::{Overrides, Resolved, Review};
use charts::BarItem;
pub use html::kind_part;
use html::{Html, STYLE, Sci, frag, fx, html, kind_row, num, today};

use media::Renderer;
use sections::{design_section, drawing_table, optimisation};
use sha2::Digest;
use std::sync::atomic::{AtomicBool, Ordering};

/// The report's settings (docs/cli.md "report").
#[derive(Debug, Clone)]
pub struct Settings {
    /// The grid of the analyses (sensitivity, allocation, contributions).
    pub grid: GridSize,
    /// Monte Carlo samples and seed (the GA's seed too).
    pub samples: usize,
    pub seed: u64,
    /// Frames of the animation.
    pub frames: usize,
    /// Size of the views and of the animation, px.
    pub view_size: (u32, u32),
    pub animation_size: (u32, u32),
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            grid: crate::analysis::workspace::DEFAULT_GRID,
            samples: montecarlo::DEFAULT_SAMPLES,
            seed: 0,
            frames: 60,
            view_size: (960, 600),
            animation_size: (640, 400),
        }
    }
}

/// What the report is of.
pub struct Inputs {
    pub review: Review,
    /// The input files, as named on the command line, with their contents (hashed).
    pub files: Vec<(String, Vec<u8>)>,
    /// The command that regenerates the report.
    pub command: String,
    /// The review was never saved (the app's new document): there is no review file, and
    /// the inputs table says so.
    pub unsaved: bool,
}

/// A finished report.
#[derive(Debug, Clone)]
pub struct Report {
    pub html: String,
    /// Section ids, in order.
    pub sections: Vec<&'static str>,
    /// The report's tables, one sheet each (the workbook, [`workbook::to_xlsx`]).
    pub sheets: Vec<workbook::Sheet>,
}

/// Why a report failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    #[error("{0}")]
    Input(String),
    #[error("rendering: {0}")]
    Render(String),
    #[error("the report was cancelled")]
    Cancelled,
}

/// Progress: a fraction in [0, 1] and what is being done.
pub type Progress<'a> = &'a (dyn Fn(f32, &str) + Sync);

/// Builds the report. `renderer` draws the views (the caller owns the GPU); `progress`
/// hears how far it is; `cancel` stops it between steps.
pub fn build(
    inputs: &Inputs,
    settings: &Settings,
    renderer: &mut Renderer,
    progress: Progress,
    cancel: &AtomicBool,
) -> Result<Report, ReportError> {
    let check = || {
        if cancel.load(Ordering::Relaxed) {
            Err(ReportError::Cancelled)
        } else {
            Ok(())
        }
    };
    let review = &inputs.review;
    let resolved: Resolved = review
        .resolve(&Overrides::default())
        .map_err(|e| ReportError::Input(e.to_string()))?;
    let design = &resolved.design;
    let grid = settings.grid;
    let mut page = Html::new();
    let mut sections = Vec::new();
    let title = format!("Review '{}' of design '{}'", review.name, design.name);
    html!(
        page,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>",
        title,
        "</title><style>",
        Html::vetted("the stylesheet, a constant", STYLE.to_string()),
        "</style></head><body>\n"
    );

    // 1. Header.
    progress(0.02, "header");
    sections.push("header");
    html!(
        page,
        "<section id=\"header\"><h1>",
        title,
        "</h1><p class=\"how\">The minutes of a design review: what was \
         looked at, from which files, and how to make this page again.</p><table>\
         <tr><th>review</th><td>",
        review.name,
        "</td></tr><tr><th>design</th><td>",
        design.name,
        "</td></tr><tr><th>date</th><td>",
        today(),
        "</td></tr><tr><th>fullcircle</th><td>",
        env!("CARGO_PKG_VERSION"),
        "</td></tr><tr><th>grid</th><td>",
        grid.to_string(),
        " (Monte Carlo ",
        settings.samples,
        " samples, seed ",
        settings.seed,
        ")</td></tr><tr><th>regenerate with</th><td><code>",
        inputs.command,
        "</code></td></tr></table>"
    );
    // Each input file's name, size and SHA-256, for the inputs table and the about sheet.
    let hashed: Vec<(&str, usize, String)> = (inputs.files.iter())
        .map(|(name, bytes)| {
            let hash = sha2::Sha256::digest(bytes);
            let hex = hash.iter().map(|b| format!("{b:02x}")).collect();
            (name.as_str(), bytes.len(), hex)
        })
        .collect();
    let mut sheets = vec![
        sheets::about(review, design, grid, settings, &inputs.command, &hashed),
        sheets::design(design),
    ];
    page.markup("<h2>1. Inputs</h2>");
    if inputs.files.is_empty() && !inputs.unsaved {
        page.markup("<p>none: the embedded default design and the certified optimum</p>");
    } else {
        page.markup("<table><tr><th>file</th><th>bytes</th><th>SHA-256</th></tr>");
        if inputs.unsaved {
            page.markup(
                "<tr><td>the review</td><td class=\"n\">—</td><td>unsaved (never saved: \
                 no file to hash; the report is of the review on screen)</td></tr>",
            );
        }
        for (name, bytes, hex) in &hashed {
            html!(
                page,
                "<tr><td>",
                name,
                "</td><td class=\"n\">",
                bytes,
                "</td><td><code>",
                hex,
                "</code></td></tr>"
            );
        }
        page.markup("</table>");
    }
    page.markup("</section>\n");

    // 2. The design.
    check()?;
    progress(0.05, "design");
    sections.push("design");
    design_section(&mut page, design, grid);
    // The analyses the later sections show.
    check()?;
    progress(0.1, "sensitivity");
    let indices = GlobalIndices::compute(design, grid);
    let corr = &review.correlation;
    let problem = Problem::compute_with(design, grid, corr);
    if problem.alpha.is_empty() {
        return Err(ReportError::Input(format!(
            "--grid {grid}: no node of the task section is reachable"
        )));
    }
    let opt = optimum::solve(&problem).map_err(|e| ReportError::Input(e.to_string()))?;
    progress(0.15, "genetic algorithm");
    let ga_settings = ga::GaSettings {
        seed: settings.seed,
        ..ga::GaSettings::default()
    };
    let ga = ga::run(&problem, &ga_settings, &mut |_| {}, cancel).map_err(|e| match e {
        ga::GaError::Cancelled { .. } => ReportError::Cancelled,
        e => ReportError::Input(e.to_string()),
    })?;
    sheets.push(sheets::sensitivity(&indices));
    sheets.push(sheets::allocation(
        &problem,
        &[("ga", &ga.best), ("optimum", &opt.evaluation)],
        review.cp.unwrap_or(1.0),
    ));
    let review_sigma = review.sigma;
    // The set under review as every subcommand takes it: the review's, else the certified
    // optimum on the default 71×41 grid (whatever --grid the report's analyses use).
    let sigma = resolved.sigma;
    let cp = review.cp.unwrap_or(1.0);

    // 3. Views.
    check()?;
    progress(0.2, "views");
    sections.push("views");
    page.markup(
        "<section id=\"views\"><h2>3. Views</h2><p class=\"how\">The mechanism at the review's \
         configurations with the task ring coloured by a field (legend bottom right): dark is \
         small, yellow large; grey nodes are unreachable. The section plane stands at the \
         platform's azimuth.</p>",
    );
    let contrib = ContributionGrid::compute_with(design, grid, corr)
        .evaluate(&sigma, cp)
        .ok_or_else(|| ReportError::Input("no node of the task section is reachable".into()))?;
    views::section(
        &mut page,
        renderer,
        &views::Inputs {
            review,
            resolved: &resolved,
            settings,
            contrib: &contrib,
        },
        progress,
        cancel,
    )?;

    // 4. Sensitivity.
    check()?;
    progress(0.62, "sensitivity charts");
    sections.push("sensitivity");
    page.markup(
        "<section id=\"sensitivity\"><h2>4. Sensitivity</h2><p class=\"how\">The global index of \
         each error source over the task section (the mean of its sensitivity coefficient, \
         docs/model.md §6): a tall bar is a part whose error moves the platform most. Grey bars \
         are inert sources (no first-order effect anywhere).</p>",
    );
    let items = |range: std::ops::Range<usize>, values: &[f64; N_SOURCES]| -> Vec<BarItem> {
        range
            .map(|k| BarItem {
                label: sources::listed(sources::source_name(k), indices.inert[k]),
                value: values[k],
                muted: indices.inert[k],
            })
            .collect()
    };
    for (title, unit, range, values) in [
        (
            "μ_α tilt of the orientation sources",
            "µrad per µm or µrad",
            N_POSITION..N_SOURCES,
            &indices.mu_alpha,
        ),
        (
            "μ_φ spin of the orientation sources",
            "µrad per µm or µrad",
            N_POSITION..N_SOURCES,
            &indices.mu_phi,
        ),
        (
            "μ_r position error of the orientation sources",
            "µm per µm or µrad",
            N_POSITION..N_SOURCES,
            &indices.mu_r,
        ),
        (
            "μ_r position error of the position-only sources",
            "µm per µm or µrad",
            0..N_POSITION,
            &indices.mu_r,
        ),
    ] {
        // Rows labelled at their ends: every source's name reads whole, however many.
        let chart = charts::hbars(title, unit, &items(range, values), None, |v| {
            format!("{v:.3}")
        });
        html!(
            page,
            "<figure>",
            chart,
            "<figcaption>",
            title,
            " (",
            unit,
            "), grid ",
            grid.to_string(),
            "</figcaption></figure>"
        );
    }
    page.markup("</section>\n");

    // 5. Allocation.
    check()?;
    progress(0.66, "allocation");
    sections.push("allocation");
    page.markup(
        "<section id=\"allocation\"><h2>5. Allocation</h2><p class=\"how\">The cheapest standard \
         deviations σ that keep σ(δα) and σ(δφ) within their bounds everywhere: the article's \
         genetic algorithm beside the certified optimum of the convex problem (docs/model.md §7). \
         ±T is the drawing tolerance 3·Cp·σ; the cost is Σ s_k/σ_k. A ratio near 1 says the GA \
         found the optimum.</p>",
    );
    page.markup(
        "<table id=\"allocation-table\"><tr><th>kind</th><th>unit</th><th>σ GA</th><th>±T GA</th>\
         <th>σ optimum</th><th>±T optimum</th><th>GA / optimum</th></tr>",
    );
    let (sg, so) = (ga.best.sigma, opt.evaluation.sigma);
    for k in 0..N_KINDS {
        html!(
            page,
            kind_row(KINDS[k], problem.inert[k]),
            "<td>",
            kind_unit(k),
            "</td>",
            num(sg[k], 4),
            num(3.0 * cp * sg[k], 3),
            num(so[k], 4),
            num(3.0 * cp * so[k], 3),
            num(sg[k] / so[k], 4),
            "</tr>"
        );
    }
    html!(
        page,
        "<tr><td><b>cost</b></td><td></td>",
        num(ga.best.cost, 6),
        "<td></td>",
        num(opt.evaluation.cost, 6),
        "<td></td>",
        num(ga.best.cost / opt.evaluation.cost, 6),
        "</tr></table>"
    );
    html!(
        page,
        "<p>Max σ(δα): GA ",
        fx(ga.best.max_sigma_alpha, 4),
        ", optimum ",
        fx(opt.evaluation.max_sigma_alpha, 4),
        " µrad (bound ",
        fx(problem.sigma_alpha_max, 4),
        "); max σ(δφ): GA ",
        fx(ga.best.max_sigma_phi, 4),
        ", optimum ",
        fx(opt.evaluation.max_sigma_phi, 4),
        " µrad (bound ",
        fx(problem.sigma_phi_max, 4),
        "). The optimum's duality gap is ",
        Sci(opt.duality_gap, 2),
        ".</p><p>Active constraints of the optimum: ",
        compare::active_bounds(&problem, &opt).join("; "),
        ".</p>"
    );
    let conv: Vec<(f64, f64)> = ga
        .convergence
        .iter()
        .enumerate()
        .filter_map(|(g, c)| c.map(|c| ((g + 1) as f64, c)))
        .collect();
    html!(
        page,
        "<figure>",
        charts::line(
            "GA convergence",
            "generation",
            "best feasible cost (log)",
            &conv,
            Some((opt.evaluation.cost, "certified optimum")),
        ),
        "<figcaption>The GA's best feasible cost per generation (population ",
        ga_settings.population,
        ", ",
        ga_settings.generations,
        " generations, seed ",
        settings.seed,
        "), with the certified optimum.</figcaption></figure>"
    );
    // The article's Table 4 under this model.
    if let Ok(t4) = allocation::parse_tolerances(allocation::ARTICLE_TABLE4_TOML, "table 4") {
        let e = problem.evaluate(t4);
        sheets.push(sheets::table4(&t4, &e, &so));
        page.markup(
            "<h3>The article's Table 4 under this model</h3><table><tr><th>kind</th><th>σ</th>\
             <th>±3σ</th><th>σ / optimum</th></tr>",
        );
        for k in 0..N_KINDS {
            html!(
                page,
                kind_row(KINDS[k], problem.inert[k]),
                num(t4[k], 4),
                num(3.0 * t4[k], 3),
                num(t4[k] / so[k], 3),
                "</tr>"
            );
        }
        html!(
            page,
            "</table><p>Cost ",
            fx(e.cost, 4),
            " (",
            fx(e.cost / opt.evaluation.cost, 3),
            " × the optimum); max σ(δα) ",
            fx(e.max_sigma_alpha, 3),
            ", max σ(δφ) ",
            fx(e.max_sigma_phi, 3),
            " µrad: ",
            verdict(e.feasible, "within the bounds", "beyond the bounds"),
            ".</p>"
        );
    }
    page.markup("</section>\n");

    // 6. The tolerance set under review.
    check()?;
    progress(0.7, "Monte Carlo");
    sections.push("tolerance-set");
    let source = if review_sigma.is_some() {
        "the review's tolerance set"
    } else {
        "the certified optimum (the review gives no tolerance set)"
    };
    let (ma, mp) = problem.max_sigmas(&sigma);
    html!(
        page,
        "<section id=\"tolerance-set\"><h2>6. The tolerance set under review</h2><p class=\"how\">\
         How ",
        source,
        " performs: its largest σ against the bounds, which kinds eat the error \
         budget at the worst node, the worst-case stack beside the statistical ±3σ, and a Monte \
         Carlo run through the exact model with its yield.</p><p>Max σ(δα) = ",
        fx(ma, 4),
        " µrad (bound ",
        fx(problem.sigma_alpha_max, 4),
        ") ",
        verdict(
            ma <= problem.sigma_alpha_max * (1.0 + 1e-9),
            "met",
            "exceeded"
        ),
        "; max σ(δφ) = ",
        fx(mp, 4),
        " µrad (bound ",
        fx(problem.sigma_phi_max, 4),
        ") ",
        verdict(
            mp <= problem.sigma_phi_max * (1.0 + 1e-9),
            "met",
            "exceeded"
        ),
        "; cost ",
        fx(problem.cost(&sigma), 4),
        ".</p>"
    );
    html!(
        page,
        "<p id=\"correlation\">Correlation of the orientation sources: ",
        if corr.is_independent() {
            frag!("none (the sources are independent)")
        } else {
            frag!(
                corr.describe(),
                " (smallest eigenvalue of R ",
                fx(corr.min_eigenvalue(), 4),
                "); the maps, the allocation, the shares \
                 (Euler shares σ_k (Bσ)_k / σᵀBσ) and Monte Carlo are under it"
            )
        },
        ".</p>"
    );
    for (what, s) in [("σ(δα) tilt", &contrib.alpha), ("σ(δφ) spin", &contrib.phi)] {
        let mut order: Vec<usize> = (0..N_KINDS).collect();
        order.sort_by(|a, b| s.at_worst[*b].total_cmp(&s.at_worst[*a]));
        let items: Vec<BarItem> = order
            .iter()
            .map(|k| BarItem {
                label: sources::listed(KINDS[*k], problem.inert[*k]),
                value: 100.0 * s.at_worst[*k],
                muted: problem.inert[*k],
            })
            .collect();
        html!(
            page,
            "<figure>",
            charts::shares(&format!("contributions to {what}"), &items),
            "<figcaption>Shares of the variance of ",
            what,
            " at its worst node (ρ = ",
            fx(s.worst_rho_mm, 1),
            " mm, z = ",
            fx(s.worst_z_mm, 1),
            " mm, σ = ",
            fx(s.worst_sigma, 3),
            " µrad).</figcaption></figure>"
        );
    }
    html!(
        page,
        "<table id=\"stacks-table\"><tr><th>max over the grid</th><th>worst case Σ μ T (µrad)</th><th>±3σ RSS (µrad)</th></tr>\
         <tr><td>δα tilt</td>",
        num(contrib.worst_case_alpha, 3),
        num(contrib.rss3_alpha, 3),
        "</tr><tr><td>δφ spin</td>",
        num(contrib.worst_case_phi, 3),
        num(contrib.rss3_phi, 3),
        "</tr></table><p>At Cp = ",
        fx(cp, 2),
        ": the stack puts every source at its limit in the worst direction; the RSS adds them in quadrature.</p>"
    );
    sheets.push(sheets::contributions(&contrib));
    let mc_settings = MonteCarloSettings {
        samples: settings.samples,
        seed: settings.seed,
        distribution: review
            .distribution
            .map(|d| d.unwrap_or(Distribution::Normal)),
        shift: review.shift,
        correlation: corr.clone(),
        parts: review.parts.clone(),
        ..MonteCarloSettings::default()
    };
    let samples = settings.samples;
    let mc = montecarlo::run(
        design,
        &sigma,
        &mc_settings,
        &|done| {
            progress(
                0.7 + 0.28 * done as f32 / samples.max(1) as f32,
                "Monte Carlo",
            )
        },
        cancel,
    )
    .map_err(|e| match e {
        montecarlo::MonteCarloError::Cancelled => ReportError::Cancelled,
        e => ReportError::Input(e.to_string()),
    })?;
    html!(
        page,
        "<h3>Monte Carlo</h3><p>",
        mc.samples,
        " samples on ",
        mc.grid.to_string(),
        " (",
        mc.nodes,
        " nodes) through the exact model: max σ(δα) ",
        fx(mc.empirical_max_sigma_alpha, 4),
        " (first order ",
        fx(mc.predicted_max_sigma_alpha, 4),
        "), max σ(δφ) ",
        fx(mc.empirical_max_sigma_phi, 4),
        " (first order ",
        fx(mc.predicted_max_sigma_phi, 4),
        ") µrad — ",
        verdict(mc.ok, "within the bounds", "beyond the bounds"),
        ". Yield (|δα| ≤ 3[σ_α] and |θ_z| ≤ 3[σ_φ]): worst node <b>",
        fx(100.0 * mc.yield_worst, 3),
        " %</b> (95 % Wilson interval ",
        fx(100.0 * mc.yield_worst_ci95[0], 3),
        "–",
        fx(100.0 * mc.yield_worst_ci95[1], 3),
        " %), mean <b>",
        fx(100.0 * mc.yield_mean, 3),
        " %</b>, <b>",
        fx(mc.ppm_out, 0),
        " PPM</b> out.</p>"
    );
    html!(
        page,
        "<table id=\"montecarlo-table\"><tr><th>Monte Carlo</th><th>value</th></tr>\
         <tr><td>max σ(δα), µrad</td>",
        num(mc.empirical_max_sigma_alpha, 4),
        "</tr><tr><td>max σ(δφ), µrad</td>",
        num(mc.empirical_max_sigma_phi, 4),
        "</tr><tr><td>yield at the worst node</td>",
        num(mc.yield_worst, 6),
        "</tr><tr><td>mean yield</td>",
        num(mc.yield_mean, 6),
        "</tr><tr><td>PPM out</td>",
        num(mc.ppm_out, 1),
        "</tr><tr><td>worst node's yield, 95 % Wilson low</td>",
        num(mc.yield_worst_ci95[0], 6),
        "</tr><tr><td>worst node's yield, 95 % Wilson high</td>",
        num(mc.yield_worst_ci95[1], 6),
        "</tr></table>"
    );
    sheets.push(sheets::montecarlo(&mc));
    for (h, what, bounds) in [
        (
            &mc.histogram_alpha,
            "|δα| (µrad)",
            vec![3.0 * mc.bound_alpha],
        ),
        (
            &mc.histogram_phi,
            "θ_z (µrad)",
            vec![-3.0 * mc.bound_phi, 3.0 * mc.bound_phi],
        ),
    ] {
        let n = mc.samples.max(1) as f64;
        let w = h.width();
        let bins: Vec<(f64, f64, f64)> = (0..h.counts.len())
            .map(|i| (h.centre(i), w, h.counts[i] as f64 / (n * w)))
            .collect();
        let curve: Vec<(f64, f64)> = (0..h.density.len())
            .map(|i| (h.centre(i), h.density[i]))
            .collect();
        html!(
            page,
            "<figure>",
            charts::histogram(
                &format!("{what} at the worst node"),
                what,
                &bins,
                &curve,
                &bounds
            ),
            "<figcaption>",
            what,
            " at ρ = ",
            fx(h.rho_mm, 1),
            " mm, z = ",
            fx(h.z_mm, 1),
            " mm: the samples' density, the first-order density and the bound 3[σ] (green).</figcaption></figure>"
        );
    }
    page.markup("</section>\n");

    // 7. The drawing-ready tolerance table.
    sections.push("tolerance-table");
    drawing_table(&mut page, &problem, &sigma, cp, source);

    // 8. The design optimisation behind design B, when the review holds one.
    if optimisation(&mut page, review, design) {
        sections.push("optimisation");
    }
    // 9. The calibration of the built machine, when the review holds measurements.
    check()?;
    progress(0.97, "calibration");
    // The comparison's and the design search's sheets, when the review has them (B's
    // optimum may not exist, its bounds unreachable: then no sheet, the report goes on).
    if let Some(c) = &review.compare {
        let b = c.design.design();
        let pb = Problem::compute_with(&b, grid, corr);
        if let Ok(ob) = optimum::solve(&pb) {
            sheets.push(sheets::compare(
                &[(design, &problem, &opt), (&b, &pb, &ob)],
                &sigma,
            ));
        }
    }
    if let Some(o) = &review.optimisation {
        sheets.push(sheets::optimisation(o));
    }
    if let Some(sheet) = calibration::section(&mut page, review, design)? {
        sections.push("calibration");
        sheets.push(sheet);
    }
    // 10. The selective assembly, when the review has an [assembly].
    check()?;
    progress(0.98, "assembly");
    if let Some(sheet) = assembly::section(&mut page, review, design, &sigma, settings, cancel)? {
        sections.push("assembly");
        sheets.push(sheet);
    }
    // 11. The review's notes, when it has some.
    check()?;
    progress(0.99, "notes");
    if let Some(sheet) = notes::section(&mut page, renderer, review, &resolved, settings, cancel)? {
        sections.push("notes");
        sheets.push(sheet);
    }
    viewer::script(&mut page);
    page.markup("</body></html>\n");
    progress(1.0, "done");
    Ok(Report {
        html: page.into_string(),
        sections,
        sheets,
    })
}

/// A verdict in its colour: `<span class="ok">yes</span>` when `ok`, else the `bad` one.
fn verdict(ok: bool, yes: &'static str, no: &'static str) -> Html {
    if ok {
        frag!("<span class=\"ok\">", yes, "</span>")
    } else {
        frag!("<span class=\"bad\">", no, "</span>")
    }
}
