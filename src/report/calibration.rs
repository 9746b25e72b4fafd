//! Section 9 of the report: the calibration of the built machine from the review's
//! `[calibration]` measurements (docs/model.md §12), with the figures `fullcircle calibrate
//! --measurements FILE --json` prints for them.

use super::ReportError;
use super::charts;
use super::html::{Html, Sci, fx, html, num};
use crate::calibration::{self, param_names};
use crate::review::Review;
use std::fmt::Write as _;

/// Bins of the residual histograms.
const BINS: usize = 16;

/// Writes the section when the review holds measurements; its sheet when it did.
pub(super) fn section(
    page: &mut Html,
    review: &Review,
    design: &crate::design::Design,
) -> Result<Option<super::workbook::Sheet>, ReportError> {
    use super::workbook::{Cell, Sheet};
    let Some(c) = &review.calibration else {
        return Ok(None);
    };
    let study = calibration::study(design, c.rows(), c.settings, c.held_rows(), &|_, _| true)
        .map_err(|e| match e {
            calibration::CalibrationError::HeldOut { .. } => {
                ReportError::Input(format!("calibration.validate: {e}"))
            }
            e => ReportError::Input(format!("calibration.measurements: {e}")),
        })?;
    let cal = study.cal();
    let names = param_names();
    let name_of = |p: &std::path::Path| {
        p.file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let file = name_of(&c.measurements);
    // The command that gives the same figures.
    let mut flags = String::new();
    if c.settings.register {
        flags.push_str(" --register");
    }
    if !c.layout.columns.is_empty() {
        let _ = write!(flags, " --columns '{}'", c.layout.columns_arg());
    }
    if c.layout.length_unit != Default::default() {
        let _ = write!(flags, " --length-unit {}", c.layout.length_unit.name());
    }
    if c.layout.angle_unit != Default::default() {
        let _ = write!(flags, " --angle-unit {}", c.layout.angle_unit.name());
    }
    if !c.settings.robust {
        flags.push_str(" --robust off");
    }
    if c.settings.prior != calibration::Prior::None {
        let _ = write!(flags, " --prior {}", c.settings.prior.arg());
    }
    if let Some(v) = &c.validate {
        let _ = write!(flags, " --validate {}", name_of(v));
    }
    html!(
        page,
        "<section id=\"calibration\"><h2>9. Calibration of the built machine</h2><p class=\"how\">\
         The measured poses of <code>",
        file,
        "</code> (commanded motor angles, measured P) identify the \
         60 body-fixed primitives as far as they can be told apart: the column-scaled regressor's \
         rank by QR with column pivoting, then Levenberg–Marquardt on the exact model over the \
         identified base parameters (docs/model.md §12); poses whose residual is an outlier \
         by the rule of §12.4 are set aside and the fit redone. The same figures as \
         <code>fullcircle calibrate --measurements ",
        file,
        flags,
        " --json</code>.</p><table id=\"calibration-figures\"><tr><th>figure</th><th>value</th></tr>"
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
        html!(page, "<tr><td>", a, "</td>", num(v, digits), "</tr>");
    }
    if let Some(r) = &cal.register {
        let (t, w) = calibration::io::register_parts(r);
        html!(
            page,
            "<tr><td>measuring frame</td><td>translation [",
            fx(t[0], 4),
            ", ",
            fx(t[1], 4),
            ", ",
            fx(t[2], 4),
            "] mm, rotation [",
            fx(w[0], 5),
            ", ",
            fx(w[1], 5),
            ", ",
            fx(w[2], 5),
            "]°</td></tr>"
        );
    }
    let text_row = |page: &mut Html, a: &str, b: &str| {
        html!(page, "<tr><td>", a, "</td><td>", b, "</td></tr>");
    };
    let l = &c.layout;
    let mut read = format!(
        "x, y, z in {}, angles in {}",
        l.length_unit.name(),
        l.angle_unit.name()
    );
    if !l.columns.is_empty() {
        let _ = write!(
            read,
            "; columns {}",
            (l.columns.iter())
                .map(|(r, n)| format!("{} = {n}", r.key()))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if !c.data.ignored_columns.is_empty() {
        let _ = write!(read, "; ignored {}", c.data.ignored_columns.join(", "));
    }
    text_row(page, "file read as", &read);
    text_row(
        page,
        "weights",
        &match cal.chi2_per_dof {
            Some(x) if x.is_finite() => format!("by the stated uncertainties, χ²/dof {x:.4}"),
            Some(_) => "by the stated uncertainties".into(),
            None => "equal (no uncertainty stated)".into(),
        },
    );
    text_row(
        page,
        "prior",
        &match study.prior {
            Some([um, urad]) => format!(
                "{um} µm, {urad} µrad ({})",
                if study.prior_chosen {
                    "chosen by 5-fold cross-validation"
                } else {
                    "given"
                }
            ),
            None => "none".into(),
        },
    );
    text_row(
        page,
        "poses set aside as outliers",
        &format!(
            "{} of {}{}",
            study.fit.rejected.len(),
            study.fit.kept.len() + study.fit.rejected.len(),
            if c.settings.robust {
                ""
            } else {
                " (the rule is off)"
            }
        ),
    );
    page.markup("</table>");
    if let Some(v) = &study.validation {
        html!(
            page,
            "<h3>Held-out validation</h3><p class=\"how\">Poses of <code>",
            c.validate.as_deref().map(name_of).unwrap_or_default(),
            "</code>, not used in the fit: measured P against the nominal and the calibrated \
             machine's exact forward kinematics at the commanded angles.</p><table \
             id=\"calibration-validation\"><tr><th>figure</th><th>value</th></tr>"
        );
        for (a, x, digits) in [
            ("held-out poses", v.poses as f64, 0),
            ("nominal machine, rms µm", v.nominal.rms_um, 4),
            ("nominal machine, max µm", v.nominal.max_um, 4),
            ("calibrated machine, rms µm", v.calibrated.rms_um, 4),
            ("calibrated machine, max µm", v.calibrated.max_um, 4),
            (
                "improvement (1 − calibrated / nominal rms)",
                v.improvement,
                4,
            ),
        ] {
            html!(page, "<tr><td>", a, "</td>", num(x, digits), "</tr>");
        }
        page.markup("</table>");
    }
    // Each on its own scale: after is usually orders of magnitude below before.
    let bins: Vec<(f64, f64, f64)> = calibration::residual_bins(&cal.residuals_before, BINS)
        .into_iter()
        .map(|(centre, w, c)| (centre, w, c as f64))
        .collect();
    page.push(&charts::histogram_of(
        "Residual per pose before calibration",
        ("|measured − model| (µm)", "poses", "poses"),
        &bins,
        &[],
        &[],
    ));
    let rejected: Vec<f64> = study.fit.rejected.iter().map(|x| x.residual_um).collect();
    let marked = calibration::residual_bins_marked(&cal.residuals, &rejected, BINS);
    let mut bins: Vec<(f64, f64, f64)> = (marked.bins.iter())
        .map(|(centre, w, k, _)| (*centre, *w, *k as f64))
        .collect();
    let mut counts: Vec<f64> = marked.bins.iter().map(|b| b.3 as f64).collect();
    // Gross errors beyond the fitted poses' range: one bar past the axis' end.
    let x_label = if marked.beyond > 0
        && let Some(last) = marked.bins.last()
    {
        bins.push((last.0 + 2.0 * last.1, last.1, 0.0));
        counts.push(marked.beyond as f64);
        let (lo, hi) = marked.beyond_range;
        format!(
            "|measured − model| (µm); the last bar: {} set aside of {lo:.1}–{hi:.1} µm",
            marked.beyond
        )
    } else {
        "|measured − model| (µm)".to_string()
    };
    page.push(&charts::histogram_marked(
        "Residual per pose after calibration",
        (&x_label, "poses", "poses fitted"),
        &bins,
        &counts,
        "set aside as outliers",
    ));
    if !study.fit.rejected.is_empty() {
        page.markup(
            "<h3>Poses set aside as outliers</h3><table id=\"calibration-rejected\"><tr>\
             <th>row</th><th>id</th><th>residual (µm), against the fit without it</th></tr>",
        );
        for x in &study.fit.rejected {
            html!(
                page,
                "<tr><td>",
                x.row,
                "</td><td>",
                c.id(x.row),
                "</td>",
                num(x.residual_um, 3),
                "</tr>"
            );
        }
        page.markup("</table>");
    }
    page.markup(
        "<h3>Identified base parameters</h3><table id=\"calibration-identified\"><tr><th>parameter</th><th>value \
         (µm, µrad)</th><th>std</th></tr>",
    );
    for (k, v, sd) in &cal.identified {
        let mut sd_text = Html::new();
        if sd.is_finite() {
            sd_text.push(&Sci(*sd, 3));
        } else {
            sd_text.markup("— (no spare row)");
        }
        html!(
            page,
            "<tr><td><code>",
            names[*k],
            "</code></td>",
            num(*v, 4),
            "<td>",
            sd_text,
            "</td></tr>"
        );
    }
    page.markup(
        "</table><h3>Unidentifiable parameters</h3><p class=\"how\">Held at 0 (the \
         rank leaves them out); each acts on P \
         as the combination of identified ones shown (to first order), so the identified values \
         carry it.</p><table><tr><th>parameter</th><th>confounded with</th></tr>",
    );
    for (k, combo) in &cal.unidentifiable {
        html!(
            page,
            "<tr><td><code>",
            names[*k],
            "</code></td><td>",
            calibration::combination(combo),
            "</td></tr>"
        );
    }
    page.markup("</table>");
    if !study.correlated.is_empty() {
        html!(
            page,
            "<h3>Correlated pairs</h3><p class=\"how\">Identified values the poses tell apart \
             poorly: |ρ| &gt; ",
            calibration::study::CORRELATED,
            " in the estimate's covariance.</p><table \
             id=\"calibration-correlated\"><tr><th>a</th><th>b</th><th>ρ</th></tr>"
        );
        for (a, b, rho) in &study.correlated {
            html!(
                page,
                "<tr><td><code>",
                names[*a],
                "</code></td><td><code>",
                names[*b],
                "</code></td>",
                num(*rho, 4),
                "</tr>"
            );
        }
        page.markup("</table>");
    }
    page.markup("</section>\n");
    // The sheet: the figures of `calibrate --json`, then each identified value.
    let mut sheet = Sheet::new("calibration", &["item", "name", "value", "std"]);
    let e = || Cell::Empty;
    let fig =
        |s: &mut Sheet, n: &str, v: f64| s.row(vec!["figure".into(), n.into(), v.into(), e()]);
    fig(&mut sheet, "poses", cal.poses as f64);
    fig(&mut sheet, "rank", cal.rank as f64);
    fig(&mut sheet, "condition", cal.condition);
    for (i, o) in cal.o.iter().enumerate() {
        fig(&mut sheet, ["o1", "o2", "o3", "o4"][i], *o);
    }
    fig(&mut sheet, "residual_rms_um", cal.residual_rms);
    fig(&mut sheet, "residual_max_um", cal.residual_max);
    fig(&mut sheet, "iterations", cal.iterations as f64);
    if let Some(x) = cal.chi2_per_dof.filter(|x| x.is_finite()) {
        fig(&mut sheet, "chi2_per_dof", x);
    }
    if let Some(v) = &study.validation {
        fig(&mut sheet, "validation_nominal_rms_um", v.nominal.rms_um);
        fig(
            &mut sheet,
            "validation_calibrated_rms_um",
            v.calibrated.rms_um,
        );
        fig(&mut sheet, "validation_improvement", v.improvement);
    }
    for x in &study.fit.rejected {
        sheet.row(vec![
            "rejected".into(),
            format!("row {} {}", x.row, c.id(x.row))
                .trim()
                .to_string()
                .into(),
            x.residual_um.into(),
            e(),
        ]);
    }
    for (k, v, sd) in &cal.identified {
        sheet.row(vec![
            "identified".into(),
            names[*k].as_str().into(),
            (*v).into(),
            (*sd).into(),
        ]);
    }
    Ok(Some(sheet))
}
