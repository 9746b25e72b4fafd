//! Sections of the report written on their own: the design (2), the drawing table (7) and
//! the design optimisation (8).

use super::html::{esc, kind_part, num};
use crate::analysis::allocation::Problem;
use crate::analysis::sensitivity::N_KINDS;
use crate::analysis::workspace::{GridSize, Reachability, TaskGrid};
use crate::design::FIELDS;
use crate::error_model::sources::{KINDS, kind_unit};
use crate::review::Review;
use crate::scene::ring::RING_GRID;
use std::fmt::Write as _;

/// Section 8: the design search behind the comparison's design B (the review's
/// `[optimisation]`), when there is one; whether it was written.
pub(super) fn optimisation(
    html: &mut String,
    review: &Review,
    design: &crate::design::Design,
) -> bool {
    let (Some(o), Some(cmp)) = (&review.optimisation, &review.compare) else {
        return false;
    };
    let b = cmp.design.design();
    let _ = write!(
        html,
        "<section id=\"optimisation\"><h2>8. Design optimisation</h2><p class=\"how\">The \
             search for the nominal dimensions with the cheapest certified tolerance cost \
             (docs/model.md §11), every node reachable, β within the limits and no interference \
             at {} mm: its result is design B of the comparison above.</p><p>±{} % around the \
             start, {} evaluations on {}, seed {}: cost {:.4} → <b>{:.4}</b> (× {:.3}), checked on 71×41.</p>\
             <table><tr><th>dimension</th><th>start</th><th>B</th><th>change</th></tr>",
        o.clearance_mm,
        o.range_pct,
        o.evaluations,
        esc(&o.grid),
        o.seed,
        o.start_cost,
        o.best_cost,
        o.best_cost / o.start_cost
    );
    for name in crate::analysis::design_opt::DIMENSIONS {
        let a = crate::analysis::design_opt::get(design, name).unwrap_or(0.0);
        let v = crate::analysis::design_opt::get(&b, name).unwrap_or(0.0);
        let _ = write!(
            html,
            "<tr><td><code>{name}</code></td>{}{}{}</tr>",
            num(a, 3),
            num(v, 3),
            num(100.0 * (v / a - 1.0), 2)
        );
    }
    html.push_str("</table></section>\n");
    true
}

/// Section 2: the design's dimensions, reachability, β ranges and closest clearance.
pub(super) fn design_section(html: &mut String, design: &crate::design::Design, grid: GridSize) {
    let reach = Reachability::of(design, &TaskGrid::new(design, grid));
    html.push_str(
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
        let _ = write!(
            html,
            "<tr><td><code>{}</code></td>{}<td>{unit}</td></tr>",
            f.name,
            num((f.get)(design), 4),
        );
    }
    html.push_str("</table>");
    let _ = write!(
        html,
        "<p>Reachable: {} of {} nodes of the task section ({:.1} %) on {grid}. \
         β1, β2 ∈ [{:.2}°, {:.2}°] against the limit ≤ {}°; β3 ∈ [{:.2}°, {:.2}°] against ≥ {}°{}.</p>",
        reach.reachable,
        reach.nodes,
        100.0 * reach.share(),
        reach.beta12_range_deg.0,
        reach.beta12_range_deg.1,
        design.limits.beta12_max_deg,
        reach.beta3_range_deg.0,
        reach.beta3_range_deg.1,
        design.limits.beta3_min_deg,
        if reach.beta_warnings > 0 {
            format!(
                " — <span class=\"bad\">{} nodes beyond a limit</span>",
                reach.beta_warnings
            )
        } else {
            String::new()
        }
    );
    match crate::scene::interference::closest(design, RING_GRID) {
        Some(c) => {
            let _ = write!(
                html,
                "<p>Interference sweep ({} over the section): the smallest clearance is \
                 <b>{:.2} mm</b>, between {} and {}, at ρ = {:.1} mm, z = {:.1} mm{}.</p>",
                RING_GRID,
                c.distance_mm,
                esc(&c.names.0),
                esc(&c.names.1),
                c.rho,
                c.z,
                if c.distance_mm <= 0.0 {
                    " — <span class=\"bad\">the parts touch or overlap</span>"
                } else {
                    ""
                }
            );
        }
        None => html.push_str("<p>Interference sweep: no node is reachable.</p>"),
    }
    html.push_str("</section>\n");
}

/// Section 7: ±T = 3·Cp·σ per kind with the part it belongs to, for the drawings.
pub(super) fn drawing_table(
    html: &mut String,
    problem: &Problem,
    sigma: &[f64; N_KINDS],
    cp: f64,
    source: &str,
) {
    let _ = write!(
        html,
        "<section id=\"tolerance-table\"><h2>7. Tolerances for the drawings</h2><p class=\"how\">\
         What to write on each part's drawing: ±T = 3·Cp·σ of {source} at Cp = {cp:.2}, by kind \
         (the contract's names).</p><table id=\"drawing-table\"><tr><th>part</th><th>kind</th>\
         <th>±T</th><th>unit</th></tr>"
    );
    for k in 0..N_KINDS {
        let _ = write!(
            html,
            "<tr{}><td>{}{}</td><td><code>{}</code></td>{}<td>{}</td></tr>",
            if problem.inert[k] {
                " class=\"inert\""
            } else {
                ""
            },
            kind_part(k),
            if problem.inert[k] {
                " (inert: no first-order effect; the upper limit)"
            } else {
                ""
            },
            KINDS[k],
            num(3.0 * cp * sigma[k], 3),
            kind_unit(k)
        );
    }
    html.push_str("</table></section>\n");
}
