//! `fullcircle --headless --snapshot out.png …`: the app's scene rendered off-screen.

use anyhow::{Context, Result, bail};
use fullcircle::analysis::compare;
use fullcircle::analysis::sensitivity::KindGrid;
use fullcircle::render::{self, Gpu, Offscreen, RenderOptions};
use fullcircle::review::Resolved;
use fullcircle::scene::{RingField, Scene};
use std::path::Path;
use std::time::Instant;

use fullcircle::scene::ring::RING_GRID;

/// Arguments of a snapshot beside the resolved review.
pub struct SnapshotArgs<'a> {
    pub out: &'a Path,
    pub size: &'a str,
    pub verbose: bool,
    /// Draw the error ellipsoid and tilt cone: the position-only σ and the magnification.
    pub ellipsoid: Option<(f64, f64)>,
}

/// Renders the resolved review's scene (its design, configuration, field, tolerance set
/// and view) off-screen to a PNG.
pub fn snapshot(view: &Resolved, args: SnapshotArgs) -> Result<()> {
    let t0 = Instant::now();
    // Everything that can be wrong with the input is checked before the GPU is touched
    // and before any file is written.
    let size = render::parse_size(args.size)?;
    let design = &view.design;
    let config = view.config;
    if let Some(parent) = args.out.parent().filter(|p| !p.as_os_str().is_empty())
        && !parent.is_dir()
    {
        bail!(
            "--snapshot '{}': folder '{}' does not exist",
            args.out.display(),
            parent.display()
        );
    }
    let kinds = KindGrid::compute(design, RING_GRID);
    let mut caption = fullcircle::render::overlay::caption_lines(design, &config);
    let scene = match &view.compare {
        None => Scene::new(
            design,
            &config,
            Some(RingField::compute(design, &kinds, view.field, &view.sigma)),
        ),
        Some(c) => {
            // Design B on A's ring nodes; the ring shows σ_B/σ_A of the map's pose field.
            let b = c.design.design();
            let kinds_b = c.ratio.then(|| KindGrid::compute_on(&b, kinds.grid));
            let field =
                RingField::for_view(design, &kinds, kinds_b.as_ref(), view.field, &view.sigma);
            let scene = Scene::new(design, &config, Some(field));
            let at_pose = compare::same_pose(&b, &config);
            caption.push(fullcircle::render::overlay::compare_caption(&b, &at_pose));
            match at_pose {
                Ok(cb) if c.ghost => scene.with_ghost(&b, &cb),
                _ => scene,
            }
        }
    };
    let scene = match args.ellipsoid {
        Some((position_sigma, magnification)) => {
            let error = fullcircle::analysis::contributions::ErrorAt::of(
                design,
                &config,
                &view.sigma,
                position_sigma,
            )
            .map_err(|e| anyhow::anyhow!("--ellipsoid: the error maps at this pose: {e}"))?;
            scene.with_error_glyphs(&error, magnification)
        }
        None => scene,
    };
    let camera = view
        .view
        .camera(scene.center, scene.radius, size.0 as f32 / size.1 as f32);
    let t_scene = t0.elapsed();

    let gpu = Gpu::headless()?;
    if args.verbose {
        eprintln!("adapter: {}, MSAA ×{}", gpu.describe(), gpu.samples);
    }
    let mut renderer = Offscreen::new(&gpu.device, gpu.samples);
    let image = render::snapshot(
        &gpu,
        &mut renderer,
        &scene,
        &camera,
        size,
        &RenderOptions::default(),
        caption,
    )?;
    let t_render = t0.elapsed();
    // Written atomically: a failure never leaves a partial file.
    super::check_interrupted()?;
    fullcircle::files::write_png(args.out, &image)
        .with_context(|| format!("--snapshot '{}'", args.out.display()))?;
    if args.verbose {
        eprintln!(
            "scene {:.0} ms, GPU + render {:.0} ms, total {:.0} ms; wrote {}",
            t_scene.as_secs_f64() * 1e3,
            (t_render - t_scene).as_secs_f64() * 1e3,
            t0.elapsed().as_secs_f64() * 1e3,
            args.out.display()
        );
    }
    Ok(())
}
