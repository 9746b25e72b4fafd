//! Section 3 of the report: the views — the interactive 3D view, the mechanism rendered
//! iso and top, the section face-on at the worst node, one view per named configuration,
//! the compare view, and the play path's animation.

use super::html::{Html, html};
use super::media::{self, Renderer};
use super::{ReportError, Settings, viewer};
use crate::analysis::compare;
use crate::analysis::contributions::Contributions;
use crate::analysis::sensitivity::{KindGrid, PoseField};
use crate::kinematics::{self, Configuration, Pose};
use crate::render::camera::{OrbitCamera, ViewPreset};
use crate::review::{Resolved, Review};
use crate::scene::ring::RING_GRID;
use crate::scene::{FieldKind, RingField, Scene};
use std::sync::atomic::{AtomicBool, Ordering};

/// What the views show: the review as resolved, the report's settings, and the
/// contributions (for the worst node of σ(δα)).
pub(super) struct Inputs<'a> {
    pub review: &'a Review,
    pub resolved: &'a Resolved,
    pub settings: &'a Settings,
    pub contrib: &'a Contributions,
}

/// Writes the section's figures after its heading; the section's end closes it.
pub(super) fn section(
    page: &mut Html,
    renderer: &mut Renderer,
    inputs: &Inputs,
    progress: super::Progress,
    cancel: &AtomicBool,
) -> Result<(), ReportError> {
    let check = || {
        if cancel.load(Ordering::Relaxed) {
            Err(ReportError::Cancelled)
        } else {
            Ok(())
        }
    };
    let Inputs {
        review,
        resolved,
        settings,
        contrib,
    } = *inputs;
    let design = &resolved.design;
    let sigma = resolved.sigma;
    let corr = &review.correlation;
    let kinds = KindGrid::compute_with(design, RING_GRID, corr);
    let config = resolved.config;
    let aspect = settings.view_size.0 as f32 / settings.view_size.1 as f32;
    let view_of = |preset: ViewPreset, scene: &Scene| {
        OrbitCamera::preset(preset, scene.center, scene.radius, aspect)
    };
    let figure = |page: &mut Html,
                  renderer: &mut Renderer,
                  scene: &Scene,
                  camera: &OrbitCamera,
                  caption_lines: Vec<String>,
                  text: &str|
     -> Result<(), ReportError> {
        let img = renderer
            .render(scene, camera, settings.view_size, caption_lines)
            .map_err(|e| ReportError::Render(e.to_string()))?;
        html!(
            page,
            "<figure><img alt=\"",
            text,
            "\" src=\"",
            media::data_uri("image/png", &media::png(&img)),
            "\"><figcaption>",
            text,
            "</figcaption></figure>"
        );
        Ok(())
    };
    let ring_of = |field: FieldKind| RingField::compute(design, &kinds, field, &sigma);
    let caption = |c: &Configuration| crate::render::overlay::caption_lines(design, c);
    // The interactive view: the review's configuration and map (with design B's ghost when
    // the review compares), as the glTF export writes it.
    {
        let mut scene = Scene::new(design, &config, Some(ring_of(resolved.field.plain())))
            .with_notes(design, &config, &review.notes, None);
        if let Some(cmp) = review.compare.as_ref().filter(|c| c.ghost) {
            let b = cmp.design.design();
            if let Ok(cb) = compare::same_pose(&b, &config) {
                scene = scene.with_ghost(&b, &cb);
            }
        }
        let glb = crate::gltf::to_glb(&scene, &crate::gltf::Meta::of(design, &config))
            .map_err(|e| ReportError::Render(e.to_string()))?;
        let what = format!(
            "The mechanism in 3D at the review's configuration, the ring coloured by {} ({}){}.",
            resolved.field.plain().label(),
            resolved.field.plain().unit(),
            if scene.ghost.is_empty() {
                ""
            } else {
                ", design B as the magenta ghost"
            }
        );
        viewer::figure(
            page,
            &glb.bytes,
            &what,
            &viewer::Hotspot::of_pins(&scene.pins),
        );
    }
    // Iso with σ(δα), top with σ(δφ).
    let scene = Scene::new(
        design,
        &config,
        Some(ring_of(FieldKind::Pose(PoseField::Alpha))),
    );
    figure(
        page,
        renderer,
        &scene,
        &view_of(ViewPreset::Iso, &scene),
        caption(&config),
        "Iso view, the ring coloured by σ(δα) (tilt) under the tolerance set under review",
    )?;
    check()?;
    let scene = Scene::new(
        design,
        &config,
        Some(ring_of(FieldKind::Pose(PoseField::Phi))),
    );
    figure(
        page,
        renderer,
        &scene,
        &view_of(ViewPreset::Top, &scene),
        caption(&config),
        "Top view, the ring coloured by σ(δφ) (spin)",
    )?;
    // The section at the worst node of σ(δα), seen face-on, the node marked.
    check()?;
    let w = &contrib.alpha;
    let worst = kinematics::inverse(
        design,
        Pose {
            theta0: config.pose.theta0,
            rho: w.worst_rho_mm,
            z: w.worst_z_mm,
        },
    )
    .unwrap_or(config);
    let scene = Scene::new(
        design,
        &worst,
        Some(ring_of(FieldKind::Pose(PoseField::Alpha))),
    )
    .with_marker(
        w.worst_rho_mm,
        w.worst_z_mm,
        format!(
            "worst σ(δα) node: ρ {:.0}, z {:.0} mm",
            w.worst_rho_mm, w.worst_z_mm
        ),
    );
    // Looking along the section plane's normal t̂ at the middle of the task section.
    let task = &design.task;
    let (rho_mid, z_mid) = (
        0.5 * (task.rho_min + task.rho_max) as f32,
        0.5 * (task.z_min + task.z_max) as f32,
    );
    let th = worst.pose.theta0 as f32;
    let mut cam = view_of(ViewPreset::Front, &scene);
    cam.yaw = th - std::f32::consts::FRAC_PI_2;
    cam.pitch = 6f32.to_radians();
    let half = 0.5 * ((task.rho_max - task.rho_min).hypot(task.z_max - task.z_min)) as f32;
    cam.frame(
        glam::Vec3::new(rho_mid * th.cos(), rho_mid * th.sin(), z_mid),
        1.25 * half,
        aspect,
    );
    figure(
        page,
        renderer,
        &scene,
        &cam,
        caption(&worst),
        &format!(
            "The section plane face-on with the platform at the worst node of σ(δα) (ρ = {:.1} mm, z = {:.1} mm, σ = {:.3} µrad)",
            w.worst_rho_mm, w.worst_z_mm, w.worst_sigma
        ),
    )?;
    // One per named configuration.
    let field = resolved.field;
    let view = resolved.view;
    // The review's own view (its preset or camera) of a scene.
    let review_view =
        |scene: &Scene| OrbitCamera::of_view(&view, scene.center, scene.radius, aspect);
    for named in &review.configurations {
        check()?;
        let Ok(c) = named.solve(design) else {
            html!(
                page,
                "<p class=\"bad\">Configuration '",
                named.name,
                "' is unreachable for this design.</p>"
            );
            continue;
        };
        let scene = Scene::new(design, &c, Some(ring_of(field.plain())));
        let cam = review_view(&scene);
        figure(
            page,
            renderer,
            &scene,
            &cam,
            caption(&c),
            &format!("Configuration '{}', the review's map and view", named.name),
        )?;
    }
    // The compare view.
    if let Some(cmp) = &review.compare {
        check()?;
        let b = cmp.design.design();
        let kinds_b = cmp
            .ratio
            .then(|| KindGrid::compute_on_with(&b, kinds.grid, corr));
        let ring = RingField::for_view(design, &kinds, kinds_b.as_ref(), field, &sigma);
        let mut scene = Scene::new(design, &config, Some(ring));
        let at = compare::same_pose(&b, &config);
        let mut lines = caption(&config);
        lines.push(crate::render::overlay::compare_caption(&b, &at));
        if let (Ok(cb), true) = (&at, cmp.ghost) {
            scene = scene.with_ghost(&b, cb);
        }
        let cam = review_view(&scene);
        figure(
            page,
            renderer,
            &scene,
            &cam,
            lines,
            &format!(
                "Comparison with design B '{}'{}{}",
                b.name,
                if cmp.ghost {
                    ": B as the magenta ghost at the same pose"
                } else {
                    ""
                },
                if cmp.ratio && field.ratio().is_some() {
                    "; the ring as σ_B/σ_A (blue: B better, red: B worse)"
                } else {
                    "; the ring as design A's map"
                }
            ),
        )?;
    }
    // The animation of the play path.
    check()?;
    progress(0.3, "animation");
    let gif = media::animate(
        renderer,
        &media::Animation {
            design,
            field: resolved.field.plain(),
            sigma,
            view: resolved.view,
            frames: settings.frames,
            size: settings.animation_size,
        },
        &|i| {
            progress(
                0.3 + 0.3 * i as f32 / settings.frames.max(1) as f32,
                "animation",
            )
        },
        cancel,
    )?;
    html!(
        page,
        "<figure><img alt=\"the play path\" src=\"",
        media::data_uri("image/gif", &gif),
        "\"><figcaption>The play path: a full turn in \
         θ0 while ρ and z trace a loop across the task section (",
        settings.frames,
        " frames; a printed page shows the first).</figcaption></figure></section>"
    );

    Ok(())
}
