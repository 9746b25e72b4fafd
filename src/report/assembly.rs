//! Section 10 of the report: the selective assembly of the review's `[assembly]`
//! (docs/model.md §16) — the machines its struts build, each pair's Δld against ±3σ*, each
//! machine's accuracy beside pairing in file order, and the plan's loosening table and
//! curve — with the figures `fullcircle assemble` prints for them; the `assembly` sheet.

use super::charts::{self, SERIES_COLORS, Series};
use super::html::{Html, fx, html, num};
use super::workbook::{Cell, Sheet};
use super::{ReportError, Settings};
use crate::analysis::montecarlo::MonteCarloSettings;
use crate::analysis::sensitivity::N_KINDS;
use crate::assembly::plan::{TABLE_BATCHES, TABLE_SPARES};
use crate::assembly::{self, AssemblyResult, Plan, Strut};
use crate::error_model::sources::kind_index;
use crate::review::Review;
use std::sync::atomic::AtomicBool;

/// Writes the section when the review has an `[assembly]`; its sheet when it did.
pub(super) fn section(
    page: &mut Html,
    review: &Review,
    design: &crate::design::Design,
    sigma: &[f64; N_KINDS],
    settings: &Settings,
    cancel: &AtomicBool,
) -> Result<Option<Sheet>, ReportError> {
    let Some(a) = &review.assembly else {
        return Ok(None);
    };
    let fail = |e: assembly::AssemblyError| match e {
        assembly::AssemblyError::Cancelled => ReportError::Cancelled,
        assembly::AssemblyError::Setting { key, message } => {
            ReportError::Input(format!("assembly.{key}: {message}"))
        }
        e => ReportError::Input(format!("assembly.struts: {e}")),
    };
    let grid = assembly::machines::DEFAULT_GRID;
    let plan = assembly::plan(
        design,
        sigma,
        &a.plan_settings(),
        grid,
        true,
        &|_| {},
        cancel,
    )
    .map_err(fail)?;
    let machines = match &a.struts {
        Some(file) => {
            let s = assembly::AssembleSettings {
                grid,
                monte_carlo: MonteCarloSettings {
                    samples: settings.samples,
                    seed: settings.seed,
                    distribution: review
                        .distribution
                        .map(|d| d.unwrap_or(crate::analysis::distributions::Distribution::Normal)),
                    shift: review.shift,
                    parts: review.parts.clone(),
                    ..MonteCarloSettings::default()
                },
                ..a.assemble_settings()
            };
            Some((
                file,
                assembly::assemble(design, &file.struts, sigma, &s, &|_| {}, cancel)
                    .map_err(fail)?,
            ))
        }
        None => None,
    };
    html!(
        page,
        "<section id=\"assembly\"><h2>10. Selective assembly of the struts</h2><p class=\"how\">\
         The parallelograms' relative length errors Δld cannot be compensated; matching measured \
         struts into pairs keeps them small (docs/model.md §16). Pairs are chosen exactly \
         (neighbours in sorted order minimise both objectives), dealt to machines in sorted \
         order and oriented for the least worst-node tilt; each machine's root-mean-square \
         error has its Δld fixed and every other source at the tolerance set.</p>"
    );
    let mut sheet = Sheet::new(
        "assembly",
        &[
            "item", "machine", "chain", "strut_a", "strut_b", "dld_um", "dla_um", "value",
        ],
    );
    if let Some((file, r)) = &machines {
        machines_html(page, review, file, r, sigma, settings, &mut sheet);
    }
    plan_html(page, &plan, &mut sheet);
    page.markup("</section>\n");
    Ok(Some(sheet))
}

/// A row of the sheet holding one figure: its item, its machine (if it is a machine's) and
/// its value; the pair's columns empty.
fn figure_row(sheet: &mut Sheet, item: String, machine: Option<usize>, value: f64) {
    let mut row = vec![item.into(), machine.map_or(Cell::Empty, Cell::from)];
    row.extend(std::iter::repeat_n(Cell::Empty, 5));
    row.push(value.into());
    sheet.row(row);
}

fn machines_html(
    page: &mut Html,
    review: &Review,
    file: &assembly::StrutsFile,
    r: &AssemblyResult,
    sigma: &[f64; N_KINDS],
    settings: &Settings,
    sheet: &mut Sheet,
) {
    let struts: &[Strut] = &file.struts;
    let id = |i: usize| struts[i].id.as_str();
    let name = file
        .path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let objective = r.objective.name();
    let machines_flag = review
        .assembly
        .as_ref()
        .and_then(|a| a.machines)
        .map(|m| format!(" --machines {m}"))
        .unwrap_or_default();
    html!(
        page,
        "<h3>The machines of <code>",
        name,
        "</code></h3><p class=\"how\">",
        struts.len(),
        " struts, ",
        crate::assembly::struts::machines_text(r.matched.machines.len()),
        ", ",
        r.matched.unused.len(),
        " struts left over. The same figures as <code>fullcircle assemble --struts ",
        name,
        " --objective ",
        objective,
        machines_flag,
        " --samples ",
        settings.samples,
        " --seed ",
        settings.seed,
        " --json</code>.</p><table id=\"assembly-pairs\"><tr><th>machine</th><th>chain</th>\
         <th>strut at position 1</th><th>strut at position 2</th><th>Δld (µm)</th>\
         <th>Δla (µm)</th></tr>"
    );
    for (k, m) in r.matched.machines.iter().enumerate() {
        for p in &m.pairs {
            html!(
                page,
                "<tr><td>",
                k + 1,
                "</td><td>",
                p.chain,
                "</td><td>",
                id(p.struts[0]),
                "</td><td>",
                id(p.struts[1]),
                "</td>",
                num(p.dld_um, 4),
                num(p.dla_um, 4),
                "</tr>"
            );
            sheet.row(vec![
                "pair".into(),
                (k + 1).into(),
                p.chain.into(),
                id(p.struts[0]).into(),
                id(p.struts[1]).into(),
                p.dld_um.into(),
                p.dla_um.into(),
                Cell::Empty,
            ]);
        }
    }
    page.markup(
        "</table><table id=\"assembly-machines\"><tr><th>machine</th>\
         <th>RMS δα worst (µrad)</th><th>RMS δφ worst (µrad)</th><th>yield</th>\
         <th>in file order: RMS δα</th><th>RMS δφ</th><th>yield</th></tr>",
    );
    let yield_of =
        |m: &assembly::Machine| m.monte_carlo.as_ref().map_or(f64::NAN, |mc| mc.yield_worst);
    for (k, (m, f)) in r
        .matched
        .machines
        .iter()
        .zip(&r.file_order.machines)
        .enumerate()
    {
        html!(
            page,
            "<tr><td>",
            k + 1,
            "</td>",
            num(m.rms_alpha_worst_urad, 3),
            num(m.rms_phi_worst_urad, 3),
            num(yield_of(m), 4),
            num(f.rms_alpha_worst_urad, 3),
            num(f.rms_phi_worst_urad, 3),
            num(yield_of(f), 4),
            "</tr>"
        );
        for (what, v) in [
            ("rms_alpha_worst_urad", m.rms_alpha_worst_urad),
            ("rms_phi_worst_urad", m.rms_phi_worst_urad),
            ("yield", yield_of(m)),
            ("file_order_rms_alpha_worst_urad", f.rms_alpha_worst_urad),
            ("file_order_rms_phi_worst_urad", f.rms_phi_worst_urad),
            ("file_order_yield", yield_of(f)),
        ] {
            figure_row(sheet, what.into(), Some(k + 1), v);
        }
    }
    let unit = if r.objective == assembly::Objective::Max {
        "µm"
    } else {
        "µm²"
    };
    html!(
        page,
        "</table><p>The objective (",
        objective,
        ", ",
        unit,
        "): chains 1, 2 ",
        fx(r.matched.objective_value[0], 4),
        ", chain 3 ",
        fx(r.matched.objective_value[1], 4),
        "; in file order ",
        fx(r.file_order.objective_value[0], 4),
        ", ",
        fx(r.file_order.objective_value[1], 4),
        ".</p>"
    );
    for (t, v) in ["chain12", "chain3"].iter().zip(r.matched.objective_value) {
        figure_row(sheet, format!("objective_{objective}_{t}"), None, v);
    }
    // Each pair's Δld against ±3σ* of its kind.
    let star = |kind: &str| 3.0 * sigma[kind_index(kind).expect("a kind")];
    let mut s12 = Vec::new();
    let mut s3 = Vec::new();
    for (k, m) in r.matched.machines.iter().enumerate() {
        for p in &m.pairs {
            let x = (3 * k + p.chain) as f64;
            if p.chain == 3 { &mut s3 } else { &mut s12 }.push((x, p.dld_um));
        }
    }
    let (a, b) = (star("dld12"), star("dld3"));
    let chart = charts::series(
        "Δld of each matched pair",
        "pair (machine 1: chains 1, 2, 3; machine 2 …)",
        "Δld (µm)",
        &[
            Series {
                name: "chains 1, 2".into(),
                points: s12,
                joined: false,
                color: SERIES_COLORS[1],
            },
            Series {
                name: "chain 3".into(),
                points: s3,
                joined: false,
                color: SERIES_COLORS[2],
            },
        ],
        &[
            (a, "±3σ*(dld12)"),
            (-a, "±3σ*(dld12)"),
            (b, "±3σ*(dld3)"),
            (-b, "±3σ*(dld3)"),
        ],
        false,
    );
    html!(
        page,
        "<figure>",
        chart,
        "<figcaption>Each pair's Δld, with ±3σ* of its kind in the tolerance set.</figcaption></figure>"
    );
}

fn plan_html(page: &mut Html, p: &Plan, sheet: &mut Sheet) {
    let s = &p.settings;
    html!(
        page,
        "<h3>How loose may matched struts be</h3><p class=\"how\">Batches of ",
        s.batch,
        " struts of which a share ",
        fx(s.spares, 4),
        " may be spared (",
        s.pairs(),
        " pairs a batch), measured with u = ",
        fx(s.u_um, 4),
        " µm, ",
        s.batches,
        " batches simulated: the largest strut σ for which matched pairs keep the 99.73 % \
         quantile of |Δld| within ±3σ*, against σ*/√2 for pairs made at random. The same \
         figures as <code>fullcircle assemble --plan --json</code> with these settings.</p>\
         <table id=\"assembly-plan\"><tr><th>type</th><th>σ*(Δld) (µm)</th>\
         <th>strut σ, random (µm)</th><th>strut σ, matched (µm)</th><th>loosening</th>\
         <th>σ(Δla) matched (µm)</th></tr>"
    );
    for (name, k) in [("chains 1, 2", &p.dld12), ("chain 3", &p.dld3)] {
        html!(
            page,
            "<tr><td>",
            name,
            "</td>",
            num(k.sigma_star_um, 4),
            num(k.strut_sigma_random_um, 4),
            num(k.strut_sigma_matched_um, 4),
            num(k.loosening, 2),
            num(k.dla_sigma_matched_um, 4),
            "</tr>"
        );
    }
    html!(
        page,
        "</table><p>The position error of Δla at the worst node (compensatable: calibration \
         takes it): σ(Δr) ",
        fx(p.rms_r_worst_um_random, 4),
        " µm with random struts, ",
        fx(p.rms_r_worst_um_matched, 4),
        " µm with matched ones.</p><table id=\"assembly-loosening\"><tr><th>batch</th>"
    );
    for f in TABLE_SPARES {
        html!(
            page,
            "<th>spares ",
            fx(100.0 * f, 1),
            " %: chains 1, 2 / 3</th>"
        );
    }
    page.markup("</tr>");
    let mut curves: Vec<Series> = TABLE_SPARES
        .iter()
        .enumerate()
        .map(|(i, f)| Series {
            name: format!("spares {:.0} %", 100.0 * f),
            points: Vec::new(),
            joined: true,
            color: SERIES_COLORS[i],
        })
        .collect();
    for (b, row) in p.table.chunks(TABLE_SPARES.len()).enumerate() {
        html!(page, "<tr><td>", TABLE_BATCHES[b], "</td>");
        for (i, c) in row.iter().enumerate() {
            html!(
                page,
                "<td class=\"n\">",
                fx(c.loosening12, 2),
                " / ",
                fx(c.loosening3, 2),
                "</td>"
            );
            curves[i].points.push((c.batch as f64, c.loosening12));
            sheet.row(vec![
                "loosening".into(),
                Cell::Empty,
                Cell::Empty,
                format!("batch {}", c.batch).into(),
                format!("spares {}", c.spares).into(),
                c.loosening12.into(),
                c.loosening3.into(),
                Cell::Empty,
            ]);
        }
        page.markup("</tr>");
    }
    for (what, v) in [
        ("loosening12", p.dld12.loosening),
        ("loosening3", p.dld3.loosening),
        ("strut_sigma_matched12_um", p.dld12.strut_sigma_matched_um),
        ("strut_sigma_matched3_um", p.dld3.strut_sigma_matched_um),
        ("rms_r_worst_um_random", p.rms_r_worst_um_random),
        ("rms_r_worst_um_matched", p.rms_r_worst_um_matched),
    ] {
        figure_row(sheet, what.into(), None, v);
    }
    let chart = charts::series(
        "Loosening of the strut tolerance by matching (chains 1, 2)",
        "batch (struts measured)",
        "loosening (matched σ / random σ)",
        &curves,
        &[(1.0, "no loosening")],
        true,
    );
    html!(
        page,
        "</table><figure>",
        chart,
        "<figcaption>The loosening over the batch size for each spare share (log axes).</figcaption></figure>"
    );
}
