//! Sections of the report written on their own: the design (2), the drawing table (7) and
//! the design optimisation (8).

use super::html::{Html, frag, fx, html, kind_part, num};
use crate::analysis::allocation::Problem;
use crate::analysis::sensitivity::N_KINDS;
use crate::analysis::workspace::{GridSize, Reachability, TaskGrid};
use crate::design::FIELDS;
use crate::error_model::sources::{KINDS, kind_unit};
use crate::review::Review;
use crate::scene::ring::RING_GRID;

/// Section 8: the design search behind the comparison's design B (the review's
/// `[optimisation]`), when there is one; whether it was written.
pub(super) fn optimisation(
    page: &mut Html,
    review: &Review,
    design: &crate::design::Design,
) -> bool {
    let (Some(o), Some(cmp)) = (&review.optimisation, &review.compare) else {
        return false;
    };
    let b = cmp.design.design();
    html!(
        page,
        "<section id=\"optimisation\"><h2>8. Design optimisation</h2><p class=\"how\">The \
         search for the nominal dimensions with the cheapest certified tolerance cost \
         (docs/model.md §11), every node reachable, β within the limits and no interference \
         at ",
        o.clearance_mm,
        " mm: its result is design B of the comparison above.</p><p>±",
        o.range_pct,
        " % around the start, ",
        o.evaluations,
        " evaluations on ",
        o.grid,
        ", seed ",
        o.seed,
        ": cost ",
        fx(o.start_cost, 4),
        " → <b>",
        fx(o.best_cost, 4),
        "</b> (× ",
        fx(o.best_cost / o.start_cost, 3),
        "), checked on 71×41.</p><table><tr><th>dimension</th><th>start</th><th>B</th><th>change</th></tr>"
    );
    for name in crate::analysis::design_opt::DIMENSIONS {
        let a = crate::analysis::design_opt::get(design, name).unwrap_or(0.0);
        let v = crate::analysis::design_opt::get(&b, name).unwrap_or(0.0);
        html!(
            page,
            "<tr><td><code>",
            name,
            "</code></td>",
            num(a, 3),
            num(v, 3),
            num(100.0 * (v / a - 1.0), 2),
            "</tr>"
        );
    }
    page.markup("</table></section>\n");
    true
}

/// Section 2: the design's dimensions, reachability, β ranges and closest clearance.
pub(super) fn design_section(page: &mut Html, design: &crate::design::Design, grid: GridSize) {
    let reach = Reachability::of(design, &TaskGrid::new(design, grid));
    page.markup(
        "<section id=\"design\"><h2>2. The design</h2><p class=\"how\">Every dimension of the \
         design with its unit; how much of the task section it reaches, its joint angles β \
         against their limits, and the closest approach of any two parts over the section.</p>\
         <table><tr><th>dimension</th><th>value</th><th>unit</th></tr>",
    );
    for f in FIELDS.iter() {
        let unit = f
            .unit
            .replace("urad", "µrad")
            .replace("um", "µm")
            .replace('|', " or ");
        html!(
            page,
            "<tr><td><code>",
            f.name,
            "</code></td>",
            num((f.get)(design), 4),
            "<td>",
            unit,
            "</td></tr>"
        );
    }
    page.markup("</table>");
    html!(
        page,
        "<p>Reachable: ",
        reach.reachable,
        " of ",
        reach.nodes,
        " nodes of the task section (",
        fx(100.0 * reach.share(), 1),
        " %) on ",
        grid.to_string(),
        ". β1, β2 ∈ [",
        fx(reach.beta12_range_deg.0, 2),
        "°, ",
        fx(reach.beta12_range_deg.1, 2),
        "°] against the limit ≤ ",
        design.limits.beta12_max_deg,
        "°; β3 ∈ [",
        fx(reach.beta3_range_deg.0, 2),
        "°, ",
        fx(reach.beta3_range_deg.1, 2),
        "°] against ≥ ",
        design.limits.beta3_min_deg,
        "°",
        if reach.beta_warnings > 0 {
            frag!(
                " — <span class=\"bad\">",
                reach.beta_warnings,
                " nodes beyond a limit</span>"
            )
        } else {
            Html::new()
        },
        ".</p>"
    );
    match crate::scene::interference::closest(design, RING_GRID) {
        Some(c) => {
            html!(
                page,
                "<p>Interference sweep (",
                RING_GRID.to_string(),
                " over the section): the smallest clearance is <b>",
                fx(c.distance_mm, 2),
                " mm</b>, between ",
                c.names.0,
                " and ",
                c.names.1,
                ", at ρ = ",
                fx(c.rho, 1),
                " mm, z = ",
                fx(c.z, 1),
                " mm",
                if c.distance_mm <= 0.0 {
                    frag!(" — <span class=\"bad\">the parts touch or overlap</span>")
                } else {
                    Html::new()
                },
                ".</p>"
            );
        }
        None => page.markup("<p>Interference sweep: no node is reachable.</p>"),
    }
    let (meshes, _) = crate::clearance::solids_of(design);
    if !meshes.is_empty() {
        html!(
            page,
            "<p>Parts checked as their CAD meshes: ",
            meshes.join(", "),
            "; the others as primitives of the [clearance] radii.</p>"
        );
    }
    page.markup("</section>\n");
}

/// Section 7: ±T = 3·Cp·σ per kind with the part it belongs to, for the drawings.
pub(super) fn drawing_table(
    page: &mut Html,
    problem: &Problem,
    sigma: &[f64; N_KINDS],
    cp: f64,
    source: &str,
) {
    html!(
        page,
        "<section id=\"tolerance-table\"><h2>7. Tolerances for the drawings</h2><p class=\"how\">\
         What to write on each part's drawing: ±T = 3·Cp·σ of ",
        source,
        " at Cp = ",
        fx(cp, 2),
        ", by kind (the contract's names).</p><table id=\"drawing-table\"><tr><th>part</th><th>kind</th>\
         <th>±T</th><th>unit</th></tr>"
    );
    for k in 0..N_KINDS {
        let row = if problem.inert[k] {
            frag!(
                "<tr class=\"inert\"><td>",
                kind_part(k),
                " (inert: no first-order effect; the upper limit)</td>"
            )
        } else {
            frag!("<tr><td>", kind_part(k), "</td>")
        };
        html!(
            page,
            row,
            "<td><code>",
            KINDS[k],
            "</code></td>",
            num(3.0 * cp * sigma[k], 3),
            "<td>",
            kind_unit(k),
            "</td></tr>"
        );
    }
    page.markup("</table></section>\n");
}
