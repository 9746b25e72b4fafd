//! Section 11 of the report: the review's notes (docs/cli.md "Review mark-up") — each one
//! rendered at its configuration and view with its pin highlighted, with its text, author,
//! status, time and anchor — and the workbook's `notes` sheet.

use super::html::{Html, fx, html};
use super::media::{self, Renderer};
use super::workbook::{Cell, Sheet};
use super::{ReportError, Settings};
use crate::analysis::sensitivity::KindGrid;
use crate::notes::{Anchor, NoteStatus};
use crate::render::camera::OrbitCamera;
use crate::review::{Resolved, Review};
use crate::scene::ring::RING_GRID;
use crate::scene::{RingField, Scene};
use std::sync::atomic::{AtomicBool, Ordering};

/// Writes the section when the review has notes; its sheet when it did.
pub(super) fn section(
    page: &mut Html,
    renderer: &mut Renderer,
    review: &Review,
    resolved: &Resolved,
    settings: &Settings,
    cancel: &AtomicBool,
) -> Result<Option<Sheet>, ReportError> {
    if review.notes.is_empty() {
        return Ok(None);
    }
    let design = &resolved.design;
    let kinds = KindGrid::compute_with(design, RING_GRID, &review.correlation);
    // The review's map, as the views show it.
    let ring = RingField::compute(design, &kinds, resolved.field.plain(), &resolved.sigma);
    let aspect = settings.view_size.0 as f32 / settings.view_size.1 as f32;
    let open = review
        .notes
        .iter()
        .filter(|n| n.status == NoteStatus::Open)
        .count();
    html!(
        page,
        "<section id=\"notes\"><h2>11. Notes</h2><p class=\"how\">The review's remarks, each pinned \
         to what it is about (a part — the pin moves with it —, a point or a task node) and \
         seen at its configuration and view, its pin highlighted; ",
        open,
        " open, ",
        review.notes.len() - open,
        " resolved. In the 3D view above each note is a hotspot.</p>"
    );
    let mut sheet = Sheet::new(
        "notes",
        &[
            "number",
            "id",
            "status",
            "author",
            "created",
            "text",
            "anchor",
            "part",
            "anchor_x_mm",
            "anchor_y_mm",
            "anchor_z_mm",
            "configuration",
            "world_x_mm",
            "world_y_mm",
            "world_z_mm",
        ],
    );
    for (i, note) in review.notes.iter().enumerate() {
        if cancel.load(Ordering::Relaxed) {
            return Err(ReportError::Cancelled);
        }
        let config = crate::notes::note_configuration(
            note,
            design,
            &review.configurations,
            &resolved.config,
        );
        let scene = Scene::new(design, &config, Some(ring.clone())).with_notes(
            design,
            &config,
            &review.notes,
            Some(i),
        );
        let view = note.view.unwrap_or(resolved.view);
        let camera = OrbitCamera::of_view(&view, scene.center, scene.radius, aspect);
        let img = renderer
            .render(
                &scene,
                &camera,
                settings.view_size,
                crate::render::overlay::caption_lines(design, &config),
            )
            .map_err(|e| ReportError::Render(e.to_string()))?;
        let world = note.world_point(design, &config);
        let (kind, part, at) = match note.anchor {
            Anchor::Part { solid, at_mm } => ("part", Some(solid), at_mm),
            Anchor::Point { point_mm } => ("point", None, point_mm),
            Anchor::Node { rho_mm, z_mm } => ("node", None, [rho_mm, 0.0, z_mm]),
        };
        let anchor_text = match note.anchor {
            Anchor::Part { solid, at_mm } => format!(
                "{} ({}), at ({}, {}, {}) mm in its frame",
                solid.name(),
                solid.id(),
                at_mm[0],
                at_mm[1],
                at_mm[2]
            ),
            Anchor::Point { point_mm } => format!(
                "the point ({}, {}, {}) mm",
                point_mm[0], point_mm[1], point_mm[2]
            ),
            Anchor::Node { rho_mm, z_mm } => {
                format!("the task node ρ = {rho_mm} mm, z = {z_mm} mm")
            }
        };
        let status = note.status.name();
        html!(
            page,
            "<article class=\"note\" id=\"note-",
            note.id,
            "\"><h3>",
            i + 1,
            ". <span class=\"note-",
            status,
            "\">",
            status,
            "</span> — ",
            note.id,
            "</h3><p class=\"note-text\">",
            note.text,
            "</p><p class=\"how\">",
            if note.author.is_empty() {
                "no author".to_string()
            } else {
                note.author.clone()
            },
            if note.created.is_empty() {
                String::new()
            } else {
                format!(", {}", note.created)
            },
            "; pinned to ",
            anchor_text,
            match &note.configuration {
                Some(c) => format!("; seen at the configuration '{c}'"),
                None => "; seen at the review's configuration".to_string(),
            },
            " (world point (",
            fx(world.x, 1),
            ", ",
            fx(world.y, 1),
            ", ",
            fx(world.z, 1),
            ") mm).</p><figure><img alt=\"",
            format!("note {}: ", i + 1),
            note.text,
            "\" src=\"",
            media::data_uri("image/png", &media::png(&img)),
            "\"><figcaption>Note ",
            i + 1,
            " highlighted at its configuration and view.</figcaption></figure></article>"
        );
        sheet.row(vec![
            (i + 1).into(),
            note.id.as_str().into(),
            status.into(),
            note.author.as_str().into(),
            note.created.as_str().into(),
            note.text.as_str().into(),
            kind.into(),
            part.map_or(Cell::Empty, |s| s.id().into()),
            at[0].into(),
            if kind == "node" {
                Cell::Empty
            } else {
                at[1].into()
            },
            at[2].into(),
            note.configuration
                .as_deref()
                .map_or(Cell::Empty, |c| c.into()),
            world.x.into(),
            world.y.into(),
            world.z.into(),
        ]);
    }
    page.markup("</section>\n");
    Ok(Some(sheet))
}
