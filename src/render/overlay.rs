//! The 2D overlay drawn over the 3D view with egui's painter: the colour-map legend (bar,
//! min, max, units, field name), a caption and the axis-triad labels. The headless
//! snapshot and the app's viewport paint it with this same code.

use crate::scene::colormap;
use egui::{Align2, Color32, FontId, Pos2, Rect, Stroke, StrokeKind, Vec2, pos2, vec2};

/// What the legend shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Legend {
    pub label: String,
    pub unit: String,
    pub min: f32,
    pub max: f32,
    /// A ratio on the diverging scale: the bar runs from `1/span` to `span` with 1 in the
    /// middle (`min`/`max` are the data's extremes, printed beside the label).
    pub ratio_span: Option<f32>,
    /// Swatches under the bar: a colour and what it marks.
    pub notes: Vec<(Color32, String)>,
}

/// Everything the overlay paints.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Overlay {
    pub legend: Option<Legend>,
    /// Caption lines, top left.
    pub caption: Vec<String>,
    /// Screen-space labels (pixels, y down).
    pub labels: Vec<(Pos2, String, Color32)>,
    /// The notes' pins (pixels, y down).
    pub pins: Vec<OverlayPin>,
}

/// A note's pin where it falls on the screen.
#[derive(Debug, Clone, PartialEq)]
pub struct OverlayPin {
    pub at: Pos2,
    pub number: usize,
    pub open: bool,
    pub highlighted: bool,
    /// Shown beside a highlighted pin.
    pub text: String,
}

/// The colour of an open note's pin, and of a resolved one's.
pub const PIN_OPEN: Color32 = Color32::from_rgb(226, 96, 20);
pub const PIN_RESOLVED: Color32 = Color32::from_rgb(110, 120, 130);

/// A pin's radius on screen, px (a highlighted one's is larger).
pub fn pin_radius(highlighted: bool) -> f32 {
    if highlighted { 13.0 } else { 10.0 }
}

/// Paints the pins: a disc in the note's colour with its number, a stem to the point it is
/// anchored at; a highlighted one larger, ringed, with its text beside it.
fn paint_pins(painter: &egui::Painter, origin: Vec2, pins: &[OverlayPin]) {
    // The highlighted one last, on top.
    let mut order: Vec<&OverlayPin> = pins.iter().collect();
    order.sort_by_key(|p| p.highlighted);
    for p in order {
        let r = pin_radius(p.highlighted);
        let tip = p.at + origin;
        let centre = tip - vec2(0.0, r + 8.0);
        let fill = if p.open { PIN_OPEN } else { PIN_RESOLVED };
        painter.line_segment([tip, centre], Stroke::new(2.0, fill));
        painter.circle_filled(tip, 2.5, fill);
        painter.circle(centre, r, fill, Stroke::new(2.0, Color32::WHITE));
        if p.highlighted {
            painter.circle_stroke(
                centre,
                r + 3.0,
                Stroke::new(2.0, Color32::from_rgb(20, 20, 20)),
            );
        }
        painter.text(
            centre,
            Align2::CENTER_CENTER,
            p.number.to_string(),
            FontId::proportional(if p.highlighted { 14.0 } else { 12.0 }),
            Color32::WHITE,
        );
        if p.highlighted && !p.text.is_empty() {
            let font = FontId::proportional(13.0);
            let galley = painter.layout(p.text.clone(), font, Color32::from_rgb(30, 32, 38), 320.0);
            let at = centre + vec2(r + 10.0, -galley.size().y / 2.0);
            let frame = Rect::from_min_size(at, galley.size()).expand(6.0);
            painter.rect_filled(
                frame,
                4.0,
                Color32::from_rgba_unmultiplied(255, 255, 255, 235),
            );
            painter.rect_stroke(frame, 4.0, Stroke::new(1.0, fill), StrokeKind::Inside);
            painter.galley(at, galley, Color32::from_rgb(30, 32, 38));
        }
    }
}

/// The legend's rectangle in a viewport of `size` points (bottom right).
pub fn legend_rect(size: Vec2) -> Rect {
    let w = (0.30 * size.x)
        .clamp(200.0, 380.0)
        .max(280.0f32.min(0.6 * size.x));
    let h = 64.0;
    legend_rect_with(size, w, h)
}

/// The legend's rectangle for `notes` swatch lines below the bar.
/// The legend's rectangle with `notes` swatch lines below the bar, wide enough for the
/// widest of them (`widest`, points) within the viewport.
fn legend_rect_notes(size: Vec2, notes: usize, widest: f32) -> Rect {
    let r = legend_rect(size);
    let h = r.height() + 18.0 * notes as f32;
    let w = r.width().max(widest + 50.0).min(size.x - 32.0);
    legend_rect_with(size, w, h)
}

fn legend_rect_with(size: Vec2, w: f32, h: f32) -> Rect {
    Rect::from_min_size(pos2(size.x - w - 16.0, size.y - h - 16.0), vec2(w, h))
}

/// Formats a legend value with 4 significant digits.
pub fn format_value(v: f32) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.3e}")
    } else {
        let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    }
}

/// Paints the overlay into `rect` (the viewport).
pub fn paint(painter: &egui::Painter, rect: Rect, overlay: &Overlay) {
    let text = Color32::from_rgb(30, 32, 38);
    let origin = rect.min.to_vec2();
    for (i, line) in overlay.caption.iter().enumerate() {
        painter.text(
            rect.min + vec2(14.0, 12.0 + 18.0 * i as f32),
            Align2::LEFT_TOP,
            line,
            FontId::proportional(if i == 0 { 15.0 } else { 13.0 }),
            text,
        );
    }
    for (p, label, color) in &overlay.labels {
        painter.text(
            *p + origin,
            Align2::CENTER_CENTER,
            label,
            FontId::proportional(14.0),
            *color,
        );
    }
    paint_pins(painter, origin, &overlay.pins);
    let Some(legend) = &overlay.legend else {
        return;
    };
    let note_font = FontId::proportional(12.0);
    let widest = legend
        .notes
        .iter()
        .map(|(_, t)| {
            painter
                .layout_no_wrap(t.clone(), note_font.clone(), text)
                .size()
                .x
        })
        .fold(0.0, f32::max);
    let r = legend_rect_notes(rect.size(), legend.notes.len(), widest).translate(origin);
    painter.rect_filled(r, 6.0, Color32::from_rgba_unmultiplied(255, 255, 255, 235));
    painter.rect_stroke(
        r,
        6.0,
        Stroke::new(1.0, Color32::from_gray(150)),
        StrokeKind::Inside,
    );
    painter.text(
        r.min + vec2(10.0, 6.0),
        Align2::LEFT_TOP,
        &legend.label,
        FontId::proportional(13.0),
        text,
    );
    let bar = Rect::from_min_max(
        r.min + vec2(10.0, 24.0),
        pos2(r.max.x - 10.0, r.min.y + 40.0),
    );
    // The colour bar as a mesh of vertical strips.
    let mut mesh = egui::Mesh::default();
    let n = 64;
    for i in 0..=n {
        let t = i as f32 / n as f32;
        let c = if legend.ratio_span.is_some() {
            colormap::diverging(t)
        } else {
            colormap::viridis(t)
        };
        let col = Color32::from_rgb(
            (c[0] * 255.0).round() as u8,
            (c[1] * 255.0).round() as u8,
            (c[2] * 255.0).round() as u8,
        );
        let x = bar.min.x + t * bar.width();
        mesh.colored_vertex(pos2(x, bar.min.y), col);
        mesh.colored_vertex(pos2(x, bar.max.y), col);
        if i > 0 {
            let k = 2 * i as u32;
            mesh.add_triangle(k - 2, k - 1, k);
            mesh.add_triangle(k - 1, k + 1, k);
        }
    }
    painter.add(egui::Shape::mesh(mesh));
    painter.rect_stroke(
        bar,
        0.0,
        Stroke::new(1.0, Color32::from_gray(90)),
        StrokeKind::Outside,
    );
    let font = FontId::proportional(12.0);
    let (left, right) = match legend.ratio_span {
        Some(m) => {
            painter.text(
                pos2(bar.center().x, bar.max.y + 3.0),
                Align2::CENTER_TOP,
                "1 (equal)",
                font.clone(),
                text,
            );
            painter.text(
                r.right_top() + vec2(-10.0, 6.0),
                Align2::RIGHT_TOP,
                format!(
                    "{} … {}",
                    format_value(legend.min),
                    format_value(legend.max)
                ),
                font.clone(),
                text,
            );
            // Beyond the scale's ends the colour saturates.
            let beyond = |v: bool| if v { "≤ " } else { "" };
            (
                format!(
                    "{}{} (B better)",
                    beyond(legend.min < 1.0 / m),
                    format_value(1.0 / m)
                ),
                format!(
                    "{}{} (B worse)",
                    if legend.max > m { "≥ " } else { "" },
                    format_value(m)
                ),
            )
        }
        None => (
            format!("min {} {}", format_value(legend.min), legend.unit),
            format!("max {} {}", format_value(legend.max), legend.unit),
        ),
    };
    painter.text(
        pos2(bar.min.x, bar.max.y + 3.0),
        Align2::LEFT_TOP,
        left,
        font.clone(),
        text,
    );
    painter.text(
        pos2(bar.max.x, bar.max.y + 3.0),
        Align2::RIGHT_TOP,
        right,
        font.clone(),
        text,
    );
    for (i, (color, note)) in legend.notes.iter().enumerate() {
        let y = bar.max.y + 22.0 + 18.0 * i as f32;
        let swatch = Rect::from_min_size(pos2(bar.min.x, y), vec2(14.0, 12.0));
        painter.rect_filled(swatch, 2.0, *color);
        painter.rect_stroke(
            swatch,
            2.0,
            Stroke::new(1.0, Color32::from_gray(90)),
            StrokeKind::Outside,
        );
        painter.text(
            pos2(swatch.max.x + 6.0, y - 1.0),
            Align2::LEFT_TOP,
            note,
            font.clone(),
            text,
        );
    }
}

/// The caption lines of a view.
pub fn caption_lines(
    design: &crate::design::Design,
    config: &crate::kinematics::Configuration,
) -> Vec<String> {
    let phi = config.motors().0.map(f64::to_degrees);
    let beta = config.betas().map(f64::to_degrees);
    let p = config.pose.xyz();
    vec![
        format!("fullcircle — design '{}'", design.name),
        format!(
            "φ = ({:.2}°, {:.2}°, {:.2}°)   P = ({:.1}, {:.1}, {:.1}) mm   θ0 = {:.2}°",
            phi[0],
            phi[1],
            phi[2],
            p.x,
            p.y,
            p.z,
            config.pose.theta0.to_degrees()
        ),
        format!("β = ({:.1}°, {:.1}°, {:.1}°)", beta[0], beta[1], beta[2]),
    ]
}

/// The caption line of a comparison: design B's name and whether it reaches the pose shown
/// (`b_at_pose`: B's configuration there, or why there is none).
pub fn compare_caption<E: std::fmt::Display>(
    design_b: &crate::design::Design,
    b_at_pose: &Result<crate::kinematics::Configuration, E>,
) -> String {
    match b_at_pose {
        Ok(_) => format!("compared with design B '{}'", design_b.name),
        Err(e) => format!("design B '{}' cannot reach this pose: {e}", design_b.name),
    }
}
