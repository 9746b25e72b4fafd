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
    /// Draw the primitives even where the design gives meshes (`--primitives`).
    pub primitives: bool,
    /// Pin the review's notes (`--notes on`, the default).
    pub notes: bool,
}

/// Renders the resolved review's scene (its design, configuration, field, tolerance set
/// and view) off-screen to a PNG.
pub fn snapshot(view: &Resolved, args: SnapshotArgs) -> Result<()> {
    let t0 = Instant::now();
    // Everything that can be wrong with the input is checked before the GPU is touched
    // and before any file is written.
    let size = render::parse_size(args.size)?;
    if let Some(parent) = args.out.parent().filter(|p| !p.as_os_str().is_empty())
        && !parent.is_dir()
    {
        bail!(
            "--snapshot '{}': folder '{}' does not exist",
            args.out.display(),
            parent.display()
        );
    }
    let (mut scene, caption) = scene_of(view, args.ellipsoid, args.primitives)?;
    if args.notes {
        scene = scene.with_notes(&view.design, &view.config, &view.notes, None);
    }
    let camera = fullcircle::render::camera::OrbitCamera::of_view(
        &view.view,
        scene.center,
        scene.radius,
        size.0 as f32 / size.1 as f32,
    );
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
        &RenderOptions {
            section: view.section.map(render::section_plane),
            ..Default::default()
        },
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

/// The scene a snapshot (and the glTF export) shows for the resolved review: its design at
/// its configuration with the ring of its map; with a comparison, B's ghost and the ratio
/// ring; with `ellipsoid`, the error glyphs. Also the overlay's caption lines.
///
/// The parts that interfere at the configuration are drawn in the warning colour; with
/// `primitives`, every part as its primitive even where the design gives a mesh.
pub fn scene_of(
    view: &Resolved,
    ellipsoid: Option<(f64, f64)>,
    primitives: bool,
) -> Result<(Scene, Vec<String>)> {
    let design = &view.design;
    let config = view.config;
    let kinds = KindGrid::compute_with(design, RING_GRID, &view.correlation);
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
            let kinds_b = c
                .ratio
                .then(|| KindGrid::compute_on_with(&b, kinds.grid, &view.correlation));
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
    let scene = match ellipsoid {
        Some((position_sigma, magnification)) => {
            let error = fullcircle::analysis::contributions::ErrorAt::of_correlated(
                design,
                &config,
                &view.sigma,
                position_sigma,
                &view.correlation,
            )
            .map_err(|e| anyhow::anyhow!("--ellipsoid: the error maps at this pose: {e}"))?;
            scene.with_error_glyphs(&error, magnification)
        }
        None => scene,
    };
    let scene = scene.with_interference(design, &config);
    let scene = if primitives {
        scene.without_meshes()
    } else {
        scene
    };
    Ok((scene, caption))
}

/// `--headless --gltf OUT.glb`: the scene a snapshot would show, minus the overlay, as
/// binary glTF 2.0 (docs/cli.md "glTF"), written atomically; `--json` prints what it holds.
pub fn gltf(
    view: &Resolved,
    out: &Path,
    ellipsoid: Option<(f64, f64)>,
    primitives: bool,
    notes: bool,
    json: bool,
) -> Result<()> {
    check_folder("--gltf", out)?;
    let (mut scene, _) = scene_of(view, ellipsoid, primitives)?;
    if notes {
        scene = scene.with_notes(&view.design, &view.config, &view.notes, None);
    }
    let glb = fullcircle::gltf::to_glb(
        &scene,
        &fullcircle::gltf::Meta::of(&view.design, &view.config),
    )
    .map_err(|e| anyhow::anyhow!("--gltf: {e}"))?;
    super::check_interrupted()?;
    fullcircle::files::write_atomic(out, &glb.bytes)
        .with_context(|| format!("--gltf '{}'", out.display()))?;
    if json {
        println!(
            "{}",
            serde_json::json!({
                "out": out.display().to_string(),
                "bytes": glb.bytes.len(),
                "nodes": glb.nodes,
                "meshes": glb.meshes,
                "triangles": glb.triangles,
            })
        );
    } else {
        eprintln!(
            "wrote {} ({} bytes, {} nodes, {} meshes, {} triangles)",
            out.display(),
            glb.bytes.len(),
            glb.nodes,
            glb.meshes,
            glb.triangles
        );
    }
    Ok(())
}

/// Checks that the folder of an output file exists (before anything is computed).
pub fn check_folder(flag: &str, out: &Path) -> Result<()> {
    if out.is_dir() {
        bail!("{flag} '{}': is a folder; give a file name", out.display());
    }
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty())
        && !parent.is_dir()
    {
        bail!(
            "{flag} '{}': folder '{}' does not exist",
            out.display(),
            parent.display()
        );
    }
    Ok(())
}

/// `--headless --animate out.gif`: the play path across the task section, rendered frame by
/// frame with the review's (or the flags') map, view and tolerance set.
pub fn animate(
    view: &Resolved,
    out: &Path,
    size: &str,
    frames: usize,
    verbose: bool,
) -> Result<()> {
    let t0 = Instant::now();
    let size = render::parse_size(size)?;
    check_folder("--animate", out)?;
    let mut renderer = fullcircle::report::media::Renderer::headless()?;
    if verbose {
        eprintln!(
            "adapter: {}, MSAA ×{}",
            renderer.gpu.describe(),
            renderer.gpu.samples
        );
    }
    let gif = fullcircle::report::media::animate(
        &mut renderer,
        &fullcircle::report::media::Animation {
            design: &view.design,
            field: view.field,
            sigma: view.sigma,
            view: view.view,
            frames,
            size,
        },
        &|_| {},
        &super::INTERRUPTED,
    )
    .map_err(|e| match e {
        fullcircle::report::ReportError::Cancelled => anyhow::Error::from(super::Interrupted),
        e => anyhow::anyhow!("--animate: {e}"),
    })?;
    super::check_interrupted()?;
    fullcircle::files::write_atomic(out, &gif)
        .with_context(|| format!("--animate '{}'", out.display()))?;
    if verbose {
        eprintln!(
            "{frames} frames in {:.0} ms; wrote {}",
            t0.elapsed().as_secs_f64() * 1e3,
            out.display()
        );
    }
    Ok(())
}

/// Arguments of `report`.
pub struct ReportArgs<'a> {
    pub out: Option<&'a Path>,
    pub xlsx: Option<&'a Path>,
    pub grid: &'a str,
    pub samples: usize,
    pub seed: u64,
    pub frames: usize,
    pub design: Option<&'a Path>,
    pub review: Option<&'a Path>,
    pub cp: Option<f64>,
    /// `--json`: no progress bar on stderr.
    pub quiet: bool,
    /// `--correlation FILE`'s, which wins over the review's, and the file.
    pub correlation: Option<fullcircle::analysis::correlation::Correlation>,
    pub correlation_file: Option<&'a Path>,
}

/// `fullcircle report --out FILE`: the review report (docs/cli.md "report").
pub fn report(
    review: Option<fullcircle::review::Review>,
    args: ReportArgs,
) -> Result<super::Report> {
    use fullcircle::review::DesignSource;
    let t0 = Instant::now();
    if args.out.is_none() && args.xlsx.is_none() {
        bail!("report: give --out FILE.html, --xlsx FILE.xlsx or both");
    }
    if let Some(out) = args.out {
        check_folder("--out", out)?;
    }
    if let Some(x) = args.xlsx {
        check_folder("--xlsx", x)?;
    }
    let grid = fullcircle::analysis::workspace::GridSize::parse(args.grid)
        .map_err(|e| anyhow::anyhow!("--grid {e}"))?;
    if grid.nodes() > fullcircle::analysis::allocation::MAX_ALLOCATION_NODES {
        bail!(
            "--grid {grid}: {} nodes is more than the {} an allocation accepts (memory)",
            grid.nodes(),
            fullcircle::analysis::allocation::MAX_ALLOCATION_NODES
        );
    }
    let mut review = review.unwrap_or_default();
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut read_up_to = |p: &Path, limit: u64| -> Result<()> {
        let bytes = fullcircle::files::read_bytes(p, limit)
            .with_context(|| format!("'{}'", p.display()))?;
        files.push((p.display().to_string(), bytes));
        Ok(())
    };
    if let Some(p) = args.review {
        read_up_to(p, fullcircle::files::MEASUREMENTS_LIMIT)?;
    }
    let base = args
        .review
        .and_then(Path::parent)
        .unwrap_or(Path::new("."))
        .to_path_buf();
    match args.design {
        Some(p) => {
            let d = super::load_design(Some(p))?;
            read_up_to(p, fullcircle::files::MEASUREMENTS_LIMIT)?;
            review.design = DesignSource::File {
                path: p.display().to_string(),
                design: d,
            };
        }
        None => {
            if let DesignSource::File { path, .. } = &review.design {
                read_up_to(&base.join(path), fullcircle::files::MEASUREMENTS_LIMIT)?;
            }
        }
    }
    if let Some(c) = &review.compare
        && let DesignSource::File { path, .. } = &c.design
    {
        read_up_to(&base.join(path), fullcircle::files::MEASUREMENTS_LIMIT)?;
    }
    if let Some(c) = &review.calibration {
        // Resolved against the review's folder when it was read.
        read_up_to(&c.measurements, fullcircle::files::MEASUREMENTS_LIMIT)?;
        if let Some(v) = &c.validate {
            read_up_to(v, fullcircle::files::MEASUREMENTS_LIMIT)?;
        }
    }
    for p in review.parts.iter().flatten() {
        read_up_to(&base.join(&p.file), fullcircle::files::MEASUREMENTS_LIMIT)?;
    }
    // The CAD meshes of the designs shown (their paths absolute once read).
    let mut meshes = review.design.design().meshes.files();
    if let Some(c) = &review.compare {
        meshes.extend(c.design.design().meshes.files());
    }
    for (k, f) in meshes.iter().enumerate() {
        if !meshes[..k].contains(f) {
            read_up_to(Path::new(f), fullcircle::mesh::load::FILE_LIMIT)?;
        }
    }
    if let Some(f) = args.correlation_file {
        read_up_to(f, fullcircle::files::MEASUREMENTS_LIMIT)?;
    }
    if let Some(c) = &args.correlation {
        review.correlation = c.clone();
    }
    let limit = fullcircle::analysis::allocation::MAX_CORRELATED_NODES;
    if !review.correlation.is_independent() && grid.nodes() > limit {
        bail!(
            "--grid {grid}: {} nodes is more than the {limit} a report under a correlation accepts (memory)",
            grid.nodes()
        );
    }
    if let Some(cp) = args.cp {
        fullcircle::analysis::allocation::check_cp(cp).map_err(|m| anyhow::anyhow!("--cp: {m}"))?;
        review.sigma = review.sigma_at_cp(cp);
        review.cp = Some(cp);
    }
    let command = std::env::args()
        .map(|a| {
            if a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=:,".contains(c))
            {
                a
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ");
    let settings = fullcircle::report::Settings {
        grid,
        samples: args.samples,
        seed: args.seed,
        frames: args.frames,
        ..Default::default()
    };
    let mut renderer = fullcircle::report::media::Renderer::headless()?;
    let bar = (!args.quiet).then(|| {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent:>3} % {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let progress = |f: f32, what: &str| {
        if let Some(b) = &bar {
            b.set_position((1000.0 * f) as u64);
            b.set_message(what.to_string());
        }
    };
    let report = fullcircle::report::build(
        &fullcircle::report::Inputs {
            review,
            files,
            command,
            unsaved: false,
        },
        &settings,
        &mut renderer,
        &progress,
        &super::INTERRUPTED,
    )
    .map_err(|e| match e {
        fullcircle::report::ReportError::Cancelled => anyhow::Error::from(super::Interrupted),
        e => anyhow::anyhow!("report: {e}"),
    })?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    super::check_interrupted()?;
    // The workbook first: a failure leaves neither file new.
    let workbook = match args.xlsx {
        Some(x) => {
            let bytes = fullcircle::report::workbook::to_xlsx(&report.sheets)
                .map_err(|e| anyhow::anyhow!("--xlsx '{}': {e}", x.display()))?;
            Some((x, bytes))
        }
        None => None,
    };
    if let Some((x, bytes)) = &workbook {
        fullcircle::files::write_atomic(x, bytes)
            .with_context(|| format!("--xlsx '{}'", x.display()))?;
    }
    if let Some(out) = args.out
        && let Err(e) = fullcircle::files::write_atomic(out, report.html.as_bytes())
    {
        // Both files or neither: the workbook just written goes again.
        if let Some((x, _)) = &workbook {
            let _ = std::fs::remove_file(x);
        }
        return Err(anyhow::Error::from(e).context(format!("--out '{}'", out.display())));
    }
    let seconds = t0.elapsed().as_secs_f64();
    let bytes = report.html.len();
    let mut json = serde_json::json!({
        "seconds": seconds,
        "sections": report.sections,
    });
    let mut text = String::new();
    if let Some(out) = args.out {
        json["out"] = serde_json::json!(out.display().to_string());
        json["bytes"] = serde_json::json!(bytes);
        text.push_str(&format!(
            "wrote {} ({} bytes, {} sections) in {:.1} s\n",
            out.display(),
            bytes,
            report.sections.len(),
            seconds
        ));
    }
    if let Some((x, b)) = &workbook {
        let names: Vec<&str> = report.sheets.iter().map(|s| s.name).collect();
        json["xlsx"] = serde_json::json!({
            "path": x.display().to_string(),
            "bytes": b.len(),
            "sheets": names,
        });
        text.push_str(&format!(
            "wrote the workbook {} ({} bytes, sheets {})\n",
            x.display(),
            b.len(),
            names.join(", ")
        ));
    }
    Ok(super::Report { json, text })
}
