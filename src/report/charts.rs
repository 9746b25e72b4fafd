//! The report's charts as inline SVG, drawn with plotters' SVG backend (its text is left
//! to the browser's fonts): horizontal bar charts of named categories, each bar labelled at its end, a line chart (GA
//! convergence), and histograms with a density curve and bound lines. Every axis is labelled
//! with its unit.

use super::html::Html;
use plotters::prelude::*;

/// What made the charts' markup: plotters' SVG backend escapes the text it writes.
const PLOTTERS: &str = "plotters' SVG backend (escapes its text)";

/// Sizes of the charts' text, px at 100 % zoom: titles, axis labels, tick labels and legends
/// (at least 11 px, to be read on screen and in print).
const TITLE: f64 = 16.0;
const AXIS: f64 = 13.0;
const TICK: f64 = 12.0;

/// Width and height of a chart, px.
pub const WIDTH: u32 = 760;

/// One bar: its label, value, and whether it is drawn as inert (grey).
pub struct BarItem {
    pub label: String,
    pub value: f64,
    pub muted: bool,
}

const BLUE: RGBColor = RGBColor(60, 110, 200);
const GREY: RGBColor = RGBColor(170, 170, 170);
const RED: RGBColor = RGBColor(200, 60, 40);
const GREEN: RGBColor = RGBColor(30, 140, 60);

/// Text `px` pixels high on the page at 100 % zoom (a chart is drawn at its own width, at
/// most the page's): plotters' SVG backend writes `font-size` as the style's size / 1.24.
fn font(px: f64) -> TextStyle<'static> {
    ("sans-serif", px * 1.24).into_font().color(&BLACK)
}

/// A horizontal bar chart of shares (%), largest first, each bar labelled at its end.
pub fn shares(title: &str, items: &[BarItem]) -> Html {
    hbars(
        title,
        "share of the variance at the worst node (%)",
        items,
        Some(100.0),
        |v| format!("{v:.1} %"),
    )
}

/// A horizontal bar chart, the items top down, each bar labelled at its end with its name
/// and `value` (the x axis at least up to `x_max`).
pub fn hbars(
    title: &str,
    x_label: &str,
    items: &[BarItem],
    x_max: Option<f64>,
    value: fn(f64) -> String,
) -> Html {
    let mut out = String::new();
    {
        let height = 72 + 24 * items.len() as u32;
        let root = SVGBackend::with_string(&mut out, (WIDTH, height)).into_drawing_area();
        let _ = draw_hbars(&root, title, x_label, items, x_max, value);
        let _ = root.present();
    }
    Html::vetted(PLOTTERS, out)
}

fn draw_hbars(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    items: &[BarItem],
    x_max: Option<f64>,
    value: fn(f64) -> String,
) -> Result<(), Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let n = items.len().max(1);
    let max = items
        .iter()
        .map(|i| i.value)
        .fold(x_max.unwrap_or(0.0), f64::max)
        .max(1e-12);
    let mut chart = ChartBuilder::on(root)
        .caption(title, font(TITLE))
        .margin(8)
        .x_label_area_size(50)
        .y_label_area_size(16)
        // Room at the right for the labels.
        .build_cartesian_2d(0f64..1.3 * max, 0f64..n as f64)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(0)
        .x_desc(x_label)
        .label_style(font(TICK))
        .axis_desc_style(font(AXIS))
        .draw()?;
    for (i, item) in items.iter().enumerate() {
        let y = (n - 1 - i) as f64;
        let color = if item.muted { GREY } else { BLUE };
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, y + 0.15), (item.value, y + 0.85)],
            color.filled(),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("{} {}", item.label, value(item.value)),
            (item.value + 0.01 * max, y + 0.75),
            font(TICK),
        )))?;
    }
    Ok(())
}

/// A line chart of `(x, y)` points with a horizontal reference line at `reference`.
pub fn line(
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    reference: Option<(f64, &str)>,
) -> Html {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (WIDTH, 320)).into_drawing_area();
        let _ = draw_line(&root, title, x_label, y_label, points, reference);
        let _ = root.present();
    }
    Html::vetted(PLOTTERS, out)
}

fn draw_line(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    reference: Option<(f64, &str)>,
) -> Result<(), Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let x_max = points.iter().map(|p| p.0).fold(1.0, f64::max);
    let ys = points.iter().map(|p| p.1).chain(reference.map(|r| r.0));
    let (y_min, y_max) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    let (y_min, y_max) = if y_min.is_finite() && y_max > y_min {
        (y_min * 0.9, y_max * 1.1)
    } else {
        (1.0, 10.0)
    };
    // A log axis: the first generations' costs are orders of magnitude above the end.
    let (y_min, y_max) = if y_min > 0.0 {
        (y_min.max(1e-12), y_max)
    } else {
        (1e-3, y_max.max(1.0))
    };
    let mut chart = ChartBuilder::on(root)
        .caption(title, font(TITLE))
        .margin(8)
        .x_label_area_size(56)
        .y_label_area_size(84)
        .build_cartesian_2d(0f64..x_max, (y_min..y_max).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(font(TICK))
        .axis_desc_style(font(AXIS))
        .draw()?;
    chart
        .draw_series(LineSeries::new(
            points.iter().copied(),
            BLUE.stroke_width(2),
        ))?
        .label(y_label)
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLUE.stroke_width(2)));
    if let Some((r, name)) = reference {
        chart
            .draw_series(LineSeries::new(
                [(0.0, r), (x_max, r)],
                GREEN.stroke_width(2),
            ))?
            .label(name)
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], GREEN.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(font(TICK))
        .draw()?;
    Ok(())
}

/// A histogram as densities (bars of `(centre, width, density)`), a density curve and
/// vertical bound lines.
pub fn histogram(
    title: &str,
    x_label: &str,
    bins: &[(f64, f64, f64)],
    curve: &[(f64, f64)],
    bounds: &[f64],
) -> Html {
    histogram_of(
        title,
        (x_label, "density (1/µrad)", "Monte Carlo samples"),
        bins,
        curve,
        bounds,
    )
}

/// [`histogram`] with its own labels: `(x axis, y axis, the bars' legend)`.
pub fn histogram_of(
    title: &str,
    labels: (&str, &str, &str),
    bins: &[(f64, f64, f64)],
    curve: &[(f64, f64)],
    bounds: &[f64],
) -> Html {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (WIDTH, 300)).into_drawing_area();
        let _ = draw_histogram(&root, title, labels, bins, curve, bounds, None);
        let _ = root.present();
    }
    Html::vetted(PLOTTERS, out)
}

/// [`histogram_of`] with a second count per bin stacked on the first in red and named in
/// the legend (the poses set aside as outliers among the kept ones).
pub fn histogram_marked(
    title: &str,
    labels: (&str, &str, &str),
    bins: &[(f64, f64, f64)],
    marked: &[f64],
    marked_label: &str,
) -> Html {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (WIDTH, 300)).into_drawing_area();
        let _ = draw_histogram(
            &root,
            title,
            labels,
            bins,
            &[],
            &[],
            Some((marked, marked_label)),
        );
        let _ = root.present();
    }
    Html::vetted(PLOTTERS, out)
}

fn draw_histogram(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    (x_label, y_label, bars_label): (&str, &str, &str),
    bins: &[(f64, f64, f64)],
    curve: &[(f64, f64)],
    bounds: &[f64],
    marked: Option<(&[f64], &str)>,
) -> Result<(), Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let on_top = |i: usize| marked.and_then(|m| m.0.get(i).copied()).unwrap_or(0.0);
    let lo = bins
        .iter()
        .map(|b| b.0 - 0.5 * b.1)
        .chain(bounds.iter().copied())
        .fold(f64::INFINITY, f64::min);
    let hi = bins
        .iter()
        .map(|b| b.0 + 0.5 * b.1)
        .chain(bounds.iter().copied())
        .fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    let top = bins
        .iter()
        .enumerate()
        .map(|(i, b)| b.2 + on_top(i))
        .chain(curve.iter().map(|c| c.1))
        .fold(0.0, f64::max)
        .max(1e-12)
        * 1.1;
    let mut chart = ChartBuilder::on(root)
        .caption(title, font(TITLE))
        .margin(8)
        .x_label_area_size(56)
        .y_label_area_size(90)
        .build_cartesian_2d(lo..hi, 0f64..top)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(font(TICK))
        .axis_desc_style(font(AXIS))
        .draw()?;
    chart
        .draw_series(bins.iter().map(|(c, w, d)| {
            Rectangle::new(
                [(c - 0.5 * w, 0.0), (c + 0.5 * w, *d)],
                RGBColor(120, 150, 210).filled(),
            )
        }))?
        .label(bars_label)
        .legend(|(x, y)| {
            Rectangle::new(
                [(x, y - 5), (x + 14, y + 5)],
                RGBColor(120, 150, 210).filled(),
            )
        });
    if let Some((counts, label)) = marked.filter(|m| m.0.iter().any(|c| *c > 0.0)) {
        chart
            .draw_series(bins.iter().zip(counts).filter(|(_, m)| **m > 0.0).map(
                |((c, w, d), m)| {
                    Rectangle::new(
                        [(c - 0.5 * w, *d), (c + 0.5 * w, d + m)],
                        RGBColor(200, 40, 40).filled(),
                    )
                },
            ))?
            .label(label)
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 5), (x + 14, y + 5)],
                    RGBColor(200, 40, 40).filled(),
                )
            });
    }
    if !curve.is_empty() {
        chart
            .draw_series(LineSeries::new(curve.iter().copied(), RED.stroke_width(2)))?
            .label("first-order density")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RED.stroke_width(2)));
    }
    for b in bounds {
        chart.draw_series(LineSeries::new(
            [(*b, 0.0), (*b, top)],
            GREEN.stroke_width(2),
        ))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(font(TICK))
        .draw()?;
    Ok(())
}

/// One named series of a [`series`] chart, in its colour.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    /// Joined by a line (else points alone).
    pub joined: bool,
    pub color: RGBColor,
}

/// The colours of [`series`] charts, in order.
pub const SERIES_COLORS: [RGBColor; 4] = [GREY, BLUE, RED, GREEN];

/// Several series of `(x, y)` points (log axes with `log`), each marked, with horizontal
/// reference lines (`(y, name)`, green) and a legend.
pub fn series(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    references: &[(f64, &str)],
    log: bool,
) -> Html {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (WIDTH, 340)).into_drawing_area();
        let _ = draw_series(&root, title, x_label, y_label, series, references, log);
        let _ = root.present();
    }
    Html::vetted(PLOTTERS, out)
}

fn draw_series(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    references: &[(f64, &str)],
    log: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let points = series.iter().flat_map(|s| s.points.iter().copied());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in points.chain(references.iter().map(|r| (f64::NAN, r.0))) {
        if x.is_finite() {
            (x0, x1) = (x0.min(x), x1.max(x));
        }
        (y0, y1) = (y0.min(y), y1.max(y));
    }
    if !(x0.is_finite() && y0.is_finite()) {
        (x0, x1, y0, y1) = (1.0, 10.0, 1.0, 10.0);
    }
    let mut chart = ChartBuilder::on(root);
    chart
        .caption(title, font(TITLE))
        .margin(8)
        .x_label_area_size(56)
        .y_label_area_size(84);
    macro_rules! mesh {
        ($chart:ident) => {
            $chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(y_label)
                .label_style(font(TICK))
                .axis_desc_style(font(AXIS))
                .draw()?;
        };
    }
    macro_rules! plot {
        ($chart:ident, $xr:expr) => {{
            for s in series {
                let c = s.color;
                let pts = s.points.clone();
                if s.joined {
                    $chart.draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))?;
                }
                $chart
                    .draw_series(pts.iter().map(|p| Circle::new(*p, 4, c.filled())))?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| Circle::new((x + 9, y), 4, c.filled()));
            }
            for (i, (r, name)) in references.iter().enumerate() {
                let series = $chart.draw_series(LineSeries::new(
                    [($xr.start, *r), ($xr.end, *r)],
                    GREEN.stroke_width(2),
                ))?;
                // One legend entry for a ± pair.
                if i == 0 || references[i - 1].1 != *name {
                    series.label(*name).legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], GREEN.stroke_width(2))
                    });
                }
            }
            $chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(font(TICK))
                .position(SeriesLabelPosition::UpperLeft)
                .draw()?;
        }};
    }
    if log {
        let (xr, yr) = (x0 / 1.2..x1 * 1.2, (y0 / 1.3).max(1e-12)..y1 * 1.3);
        let mut c = chart.build_cartesian_2d(xr.clone().log_scale(), yr.log_scale())?;
        mesh!(c);
        plot!(c, xr);
    } else {
        let pad = 0.1 * (y1 - y0).abs().max(1e-9);
        let (xr, yr) = (x0 - 1.0..x1 + 1.0, y0 - pad..y1 + pad);
        let mut c = chart.build_cartesian_2d(xr.clone(), yr)?;
        mesh!(c);
        plot!(c, xr);
    }
    Ok(())
}
