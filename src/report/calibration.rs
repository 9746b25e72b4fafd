//! Section 9 of the report: the calibration of the built machine from the review's
//! `[calibration]` measurements (docs/model.md §12), with the figures `fullcircle calibrate
//! --measurements FILE --json` prints for them.

use super::ReportError;
use super::charts;
use super::html::{esc, num};
use crate::calibration::{self, Options, param_names};
use crate::review::Review;
use std::fmt::Write as _;

/// Bins of the residual histograms.
const BINS: usize = 16;

/// Writes the section when the review holds measurements; whether it did.
pub(super) fn section(
    html: &mut String,
    review: &Review,
    design: &crate::design::Design,
) -> Result<bool, ReportError> {
    let Some(c) = &review.calibration else {
        return Ok(false);
    };
    let cal = calibration::calibrate_with(
        design,
        &c.rows,
        Options {
            register: c.register,
            ..Default::default()
        },
    )
    .map_err(|e| ReportError::Input(format!("calibration.measurements: {e}")))?;
    let names = param_names();
    let file = c
        .measurements
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let _ = write!(
        html,
        "<section id=\"calibration\"><h2>9. Calibration of the built machine</h2><p class=\"how\">\
         The measured poses of <code>{}</code> (commanded motor angles, measured P) identify the \
         60 body-fixed primitives as far as they can be told apart: the column-scaled regressor's \
         rank by QR with column pivoting, then Levenberg–Marquardt on the exact model over the \
         identified base parameters (docs/model.md §12). The same figures as \
         <code>fullcircle calibrate --measurements {}{} --json</code>.</p>\
         <table id=\"calibration-figures\"><tr><th>figure</th><th>value</th></tr>",
        esc(&file),
        esc(&file),
        if c.register { " --register" } else { "" }
    );
    let rms = |v: &[f64]| calibration::ErrorSummary::of(v).rms_um;
    let figures: [(&str, f64, usize); 11] = [
        ("poses", cal.poses as f64, 0),
        ("rank (of 60)", cal.rank as f64, 0),
        ("condition", cal.condition, 1),
        ("o1", cal.o[0], 6),
        ("o2", cal.o[1], 8),
        ("o3", cal.o[2], 8),
        ("o4", cal.o[3], 10),
        (
            "residual rms before (nominal machine), µm",
            rms(&cal.residuals_before),
            4,
        ),
        ("residual rms after, µm", cal.residual_rms, 4),
        ("residual max after, µm", cal.residual_max, 4),
        ("Levenberg–Marquardt iterations", cal.iterations as f64, 0),
    ];
    for (a, v, digits) in figures {
        let _ = write!(html, "<tr><td>{a}</td>{}</tr>", num(v, digits));
    }
    if let Some(r) = &cal.register {
        let (t, w) = calibration::io::register_parts(r);
        let _ = write!(
            html,
            "<tr><td>measuring frame</td><td>translation [{:.4}, {:.4}, {:.4}] mm, rotation \
             [{:.5}, {:.5}, {:.5}]°</td></tr>",
            t[0], t[1], t[2], w[0], w[1], w[2]
        );
    }
    html.push_str("</table>");
    for (title, v) in [
        (
            "Residual per pose before calibration",
            &cal.residuals_before,
        ),
        ("Residual per pose after calibration", &cal.residuals),
    ] {
        // Each on its own scale: after is usually orders of magnitude below before.
        let bins: Vec<(f64, f64, f64)> = calibration::residual_bins(v, BINS)
            .into_iter()
            .map(|(centre, w, c)| (centre, w, c as f64))
            .collect();
        html.push_str(&charts::histogram_of(
            title,
            ("|measured − model| (µm)", "poses", "poses"),
            &bins,
            &[],
            &[],
        ));
    }
    html.push_str(
        "<h3>Identified base parameters</h3><table id=\"calibration-identified\"><tr><th>parameter</th><th>value \
         (µm, µrad)</th><th>std</th></tr>",
    );
    for (k, v, sd) in &cal.identified {
        let sd = if sd.is_finite() {
            format!("{sd:.3e}")
        } else {
            "— (no spare row)".into()
        };
        let _ = write!(
            html,
            "<tr><td><code>{}</code></td>{}<td>{sd}</td></tr>",
            names[*k],
            num(*v, 4),
        );
    }
    html.push_str(
        "</table><h3>Unidentifiable parameters</h3><p class=\"how\">Held at 0 (the \
         rank leaves them out); each acts on P \
         as the combination of identified ones shown (to first order), so the identified values \
         carry it.</p><table><tr><th>parameter</th><th>confounded with</th></tr>",
    );
    for (k, combo) in &cal.unidentifiable {
        let _ = write!(
            html,
            "<tr><td><code>{}</code></td><td>{}</td></tr>",
            names[*k],
            esc(&calibration::combination(combo))
        );
    }
    html.push_str("</table></section>\n");
    Ok(true)
}
