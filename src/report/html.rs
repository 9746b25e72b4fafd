//! The report's HTML pieces: escaping, number cells with their exact values, the date, the
//! drawing names of the kinds, and the stylesheet (screen and A4 print).

/// Text escaped for HTML.
pub(super) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A table cell of a number: shown to `digits` decimals, the exact value in `data-value`.
pub(super) fn num(v: f64, digits: usize) -> String {
    format!("<td class=\"n\" data-value=\"{v:?}\">{v:.digits$}</td>")
}

/// Today's date (UTC) as YYYY-MM-DD (civil from days, Howard Hinnant's algorithm).
pub(super) fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let z = (secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// What a kind is on the drawing (docs/model.md §7.1, §8's realisation on primitives).
pub fn kind_part(k: usize) -> &'static str {
    [
        "struts of chains 1 and 2: length difference within each strut pair",
        "link-side joint pair of chains 1 and 2: joint spacing e",
        "link-side joint-pair axis of chains 1 and 2: radial direction",
        "link-side joint-pair axis of chains 1 and 2: tangential direction",
        "struts of chain 3: length difference within the strut pair",
        "link-side joint pair of chain 3: joint spacing e",
        "link-side joint-pair axis of chain 3: radial direction",
        "link-side joint-pair axis of chain 3: tangential direction",
        "link-side joint-pair axis of chain 3: axial direction",
    ][k]
}

pub(super) const STYLE: &str = r#"
body { font-family: "DejaVu Sans", "Helvetica", "Arial", sans-serif; color: #1e2026;
       max-width: 1000px; margin: 2em auto; padding: 0 1em; line-height: 1.4; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { border-bottom: 2px solid #3c6ec8; padding-bottom: 0.2em; margin-top: 1.8em; }
h3 { margin-bottom: 0.3em; }
p.how { color: #445; font-style: italic; }
table { border-collapse: collapse; margin: 0.6em 0; }
th, td { border: 1px solid #bbc; padding: 0.2em 0.6em; text-align: left; }
td.n { text-align: right; font-family: "DejaVu Sans Mono", monospace; }
tr.inert td { color: #888; }
figure { margin: 1em 0; }
figure img, figure svg { max-width: 100%; height: auto; border: 1px solid #ccd; }
figcaption { font-size: 0.9em; color: #445; }
.ok { color: #1e8c3c; } .bad { color: #c82828; }
code { background: #eef; padding: 0 0.2em; }
@media print {
  @page { size: A4; margin: 15mm; }
  body { max-width: none; margin: 0; font-size: 10pt; }
  section, figure, table { break-inside: avoid; page-break-inside: avoid; }
  h2 { break-after: avoid; page-break-after: avoid; }
}
"#;

/// A table row's opening and its kind cell: the kind's contract name, marked (and the row
/// greyed) when it is inert.
pub(super) fn kind_row(kind: &str, inert: bool) -> String {
    format!(
        "<tr{}><td><code>{kind}</code>{}</td>",
        if inert { " class=\"inert\"" } else { "" },
        if inert { " (inert)" } else { "" }
    )
}
