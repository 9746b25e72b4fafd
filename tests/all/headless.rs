//! The renderer on real pixels: golden images of the headless snapshot, and structural
//! checks (platform colour at its projected centre, map vs mechanism pixels, a motor
//! moving its link, the legend, the hover pick against the drawn parts), plus bad input
//! writing no file.
//!
//! Golden threshold: a pixel differs when any channel differs by more than 32 (of 255);
//! an image matches when at most 1.5 % of its pixels differ and the mean absolute channel
//! difference is below 2.5. That absorbs the edge and MSAA differences between Mesa's
//! llvmpipe (GL) and lavapipe (Vulkan), measured at up to about 0.6 % of pixels here,
//! while a moved link, another map or a missing legend changes far more.
//! On a mismatch `NAME.new.png` and `NAME.diff.png` are written next to the reference;
//! `UPDATE_SNAPSHOTS=1` rewrites the references.

use fullcircle::analysis::sensitivity::{KindGrid, PoseField};
use fullcircle::design::Design;
use fullcircle::kinematics::{self, Configuration, MotorAngles, Pose};
use fullcircle::render::camera::{OrbitCamera, ViewPreset};
use fullcircle::render::mesh::id_color_srgb8;
use fullcircle::render::overlay::legend_rect;
use fullcircle::render::{self, Gpu, Offscreen, RenderOptions, Renderer};
use fullcircle::scene::{FieldKind, RingField, Role, Scene};
use image::{Rgba, RgbaImage};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, OnceLock};

pub(crate) const SIZE: (u32, u32) = (640, 400);

pub(crate) fn gpu() -> &'static Mutex<(Gpu, Offscreen)> {
    static GPU: OnceLock<Mutex<(Gpu, Offscreen)>> = OnceLock::new();
    GPU.get_or_init(|| {
        let gpu = Gpu::headless()
            .expect("a GPU adapter (Mesa lavapipe or llvmpipe) is needed for the renderer tests");
        eprintln!("renderer tests on {}", gpu.describe());
        let r = Offscreen::new(&gpu.device, gpu.samples);
        Mutex::new((gpu, r))
    })
}

pub(crate) fn config(phi_deg: [f64; 3]) -> Configuration {
    kinematics::forward(
        &Design::default(),
        MotorAngles(phi_deg.map(f64::to_radians)),
    )
    .unwrap()
}

pub(crate) fn mid_config() -> Configuration {
    kinematics::inverse(
        &Design::default(),
        Pose {
            theta0: 30f64.to_radians(),
            rho: 475.0,
            z: 100.0,
        },
    )
    .unwrap()
}

pub(crate) fn scene(config: &Configuration, field: FieldKind) -> Scene {
    let d = Design::default();
    let kinds = KindGrid::compute(
        &d,
        fullcircle::analysis::workspace::GridSize::new(24, 14).unwrap(),
    );
    let ring = RingField::compute(
        &d,
        &kinds,
        field,
        &[2.0, 4.0, 5.0, 5.0, 1.5, 6.0, 4.0, 6.0, 4.0],
    );
    Scene::new(&d, config, Some(ring))
}

pub(crate) fn render(scene: &Scene, camera: &OrbitCamera, options: RenderOptions) -> RgbaImage {
    let mut g = gpu().lock().unwrap_or_else(|e| e.into_inner());
    let (gpu, renderer) = &mut *g;
    render::snapshot(
        gpu,
        renderer,
        scene,
        camera,
        SIZE,
        &options,
        vec!["test".into()],
    )
    .unwrap()
}

pub(crate) fn camera(scene: &Scene) -> OrbitCamera {
    OrbitCamera::preset(
        ViewPreset::Iso,
        scene.center,
        scene.radius,
        SIZE.0 as f32 / SIZE.1 as f32,
    )
}

pub(crate) fn flat() -> RenderOptions {
    RenderOptions {
        flat_ids: true,
        ..Default::default()
    }
}

/// Pixels exactly of part `i`'s flat id colour.
fn pixels_of(img: &RgbaImage, i: usize) -> Vec<(u32, u32)> {
    let c = id_color_srgb8(i);
    img.enumerate_pixels()
        .filter(|(_, _, p)| p.0[..3] == c)
        .map(|(x, y, _)| (x, y))
        .collect()
}

#[test]
fn platform_centre_has_the_platform_colour() {
    let c = mid_config();
    let s = scene(&c, FieldKind::Pose(PoseField::Alpha));
    let cam = camera(&s);
    let p = c.world().p;
    let (x, y) = cam
        .project(
            glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32),
            SIZE.0,
            SIZE.1,
        )
        .unwrap();
    let ids = render(&s, &cam, flat());
    let here = &ids.get_pixel(x as u32, y as u32).0[..3];
    let part = (0..s.parts.len()).find(|&i| id_color_srgb8(i) == here);
    assert!(
        part.is_some_and(|i| s.parts[i].role == Role::Platform),
        "at ({x}, {y}): {:?}",
        part.map(|i| &s.parts[i].name)
    );
    // In the shaded render the same pixel is the platform's yellow: red and green well
    // above blue.
    let shaded = render(&s, &cam, RenderOptions::default());
    let px = shaded.get_pixel(x as u32, y as u32).0;
    assert!(
        px[0] > 120 && px[1] > 100 && (px[2] as i32) < px[1] as i32 - 50,
        "{px:?}"
    );
}

#[test]
fn map_changes_ring_pixels_but_not_the_mechanism() {
    let c = mid_config();
    let a = scene(&c, FieldKind::Pose(PoseField::Alpha));
    let b = scene(&c, FieldKind::parse("source:dld3").unwrap());
    let cam = camera(&a);
    let img_a = render(&a, &cam, RenderOptions::default());
    let img_b = render(&b, &cam, RenderOptions::default());
    // Mechanism pixels: where the mechanism-only render differs from the empty one.
    let no_ring = RenderOptions {
        ring: false,
        overlay: false,
        ..Default::default()
    };
    let with_mech = render(&a, &cam, no_ring);
    let empty = render(
        &a,
        &cam,
        RenderOptions {
            mechanism: false,
            ..no_ring
        },
    );
    let legend = legend_rect(egui::vec2(SIZE.0 as f32, SIZE.1 as f32));
    let mut ring_changed = 0;
    let mut mech = 0;
    let mut mech_changed = Vec::new();
    for (x, y, pa) in img_a.enumerate_pixels() {
        let in_legend = legend.expand(2.0).contains(egui::pos2(x as f32, y as f32));
        let is_mech = interior(&with_mech, &empty, x, y);
        let changed = pa != img_b.get_pixel(x, y);
        if is_mech && !in_legend {
            mech += 1;
            // The mechanism may sit behind the translucent ring but is drawn over it, so
            // its pixels are the same whatever the map (only anti-aliased edges blend).
            // Seams between two parts can leave one MSAA sample uncovered, so allow a
            // handful of pixels (≤ 1 %) to blend.
            let d =
                pa.0.iter()
                    .zip(img_b.get_pixel(x, y).0)
                    .map(|(p, q)| (*p as i32 - q as i32).abs())
                    .max()
                    .unwrap();
            if d > 2 {
                mech_changed.push((x, y, d));
            }
        } else if changed && !in_legend {
            ring_changed += 1;
        }
    }
    assert!(mech > 500, "mechanism pixels {mech}");
    assert!(
        mech_changed.len() * 100 <= mech,
        "{} of {mech} mechanism pixels changed: {:?}",
        mech_changed.len(),
        &mech_changed[..mech_changed.len().min(10)]
    );
    assert!(ring_changed > 5000, "ring pixels changed {ring_changed}");
}

/// A pixel inside the mechanism: it and its 5×5 neighbourhood differ from the empty scene.
fn interior(a: &RgbaImage, b: &RgbaImage, x: u32, y: u32) -> bool {
    let (w, h) = a.dimensions();
    for dy in -2i32..=2 {
        for dx in -2i32..=2 {
            let (nx, ny) = (x as i32 + dx, y as i32 + dy);
            if nx < 0 || ny < 0 || nx >= w as i32 || ny >= h as i32 {
                return false;
            }
            if a.get_pixel(nx as u32, ny as u32) == b.get_pixel(nx as u32, ny as u32) {
                return false;
            }
        }
    }
    true
}

#[test]
fn moving_a_motor_moves_its_link() {
    let c0 = mid_config();
    let phi = c0.motors().0.map(f64::to_degrees);
    let s0 = scene(&c0, FieldKind::Pose(PoseField::Alpha));
    let cam = camera(&s0);
    for (motor, role) in [(0usize, Role::ActiveLink(0)), (2, Role::ActiveLink(2))] {
        let mut moved = phi;
        moved[motor] += if motor == 2 { -8.0 } else { 16.0 };
        let c1 = config(moved);
        let s1 = scene(&c1, FieldKind::Pose(PoseField::Alpha));
        let link = s0.parts.iter().position(|p| p.role == role).unwrap();
        let a = pixels_of(&render(&s0, &cam, flat()), link);
        let b = pixels_of(&render(&s1, &cam, flat()), link);
        assert!(
            a.len() > 60 && b.len() > 60,
            "link {motor}: {} / {} pixels",
            a.len(),
            b.len()
        );
        let centroid = |v: &[(u32, u32)]| {
            let n = v.len() as f64;
            (
                v.iter().map(|p| p.0 as f64).sum::<f64>() / n,
                v.iter().map(|p| p.1 as f64).sum::<f64>() / n,
            )
        };
        let (ca, cb) = (centroid(&a), centroid(&b));
        let shift = ((ca.0 - cb.0).powi(2) + (ca.1 - cb.1).powi(2)).sqrt();
        let sa: std::collections::HashSet<_> = a.iter().collect();
        let common = b.iter().filter(|p| sa.contains(p)).count();
        let overlap = common as f64 / a.len().max(b.len()) as f64;
        assert!(
            shift > 3.0 && overlap < 0.6,
            "link of motor {} moved {shift} px, overlap {overlap}",
            motor + 1
        );
    }
}

#[test]
fn legend_is_present() {
    let c = mid_config();
    let s = scene(&c, FieldKind::Pose(PoseField::Phi));
    let cam = camera(&s);
    let with = render(&s, &cam, RenderOptions::default());
    let without = render(
        &s,
        &cam,
        RenderOptions {
            overlay: false,
            ..Default::default()
        },
    );
    let r = legend_rect(egui::vec2(SIZE.0 as f32, SIZE.1 as f32));
    // The colour bar: along its middle row, the pixels run through viridis from dark
    // purple to yellow.
    let y = (r.min.y + 32.0) as u32;
    let left = with.get_pixel((r.min.x + 14.0) as u32, y).0;
    let right = with.get_pixel((r.max.x - 14.0) as u32, y).0;
    assert!(left[2] > left[1] && left[0] < 110, "left end {left:?}");
    assert!(
        right[0] > 180 && right[1] > 180 && right[2] < 90,
        "right end {right:?}"
    );
    // Text: dark pixels in the title line that are not there without the overlay.
    let mut dark = 0;
    for yy in (r.min.y as u32 + 4)..(r.min.y as u32 + 20) {
        for xx in (r.min.x as u32 + 8)..(r.min.x as u32 + 150) {
            let p = with.get_pixel(xx, yy).0;
            if p[0] < 90
                && p[1] < 90
                && p[2] < 90
                && without.get_pixel(xx, yy) != with.get_pixel(xx, yy)
            {
                dark += 1;
            }
        }
    }
    assert!(dark > 40, "legend title pixels {dark}");
}

#[test]
fn beta_beyond_its_limit_is_drawn_in_the_warning_colour() {
    let d = Design {
        limits: fullcircle::design::Limits {
            beta12_max_deg: 60.0,
            beta3_min_deg: 40.0,
        },
        ..Design::default()
    };
    let c = kinematics::inverse(
        &d,
        Pose {
            theta0: 0.5,
            rho: 475.0,
            z: 100.0,
        },
    )
    .unwrap();
    assert_eq!(c.beta_ok(&d), [false, false, true]);
    let s = Scene::new(&d, &c, None);
    let warn = s
        .parts
        .iter()
        .filter(|p| matches!(p.role, Role::Joint(0 | 1)) && p.color[0] > 0.7 && p.color[1] < 0.05)
        .count();
    assert!(warn >= 10, "{warn}");
    assert!(
        s.parts
            .iter()
            .filter(|p| p.role == Role::Joint(2))
            .all(|p| p.color[0] < 0.5)
    );
}

// --- golden images through the binary ---------------------------------------------------

pub(crate) fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

pub(crate) fn compare_golden(name: &str, img: &RgbaImage) {
    let reference = golden_dir().join(format!("{name}.png"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(golden_dir()).unwrap();
        img.save(&reference).unwrap();
        return;
    }
    let want = image::open(&reference)
        .unwrap_or_else(|e| {
            panic!(
                "reference {} missing ({e}); run with UPDATE_SNAPSHOTS=1",
                reference.display()
            )
        })
        .to_rgba8();
    assert_eq!(want.dimensions(), img.dimensions(), "{name}: size");
    let mut differing = 0usize;
    let mut total = 0u64;
    let mut diff = RgbaImage::new(img.width(), img.height());
    for (x, y, p) in img.enumerate_pixels() {
        let q = want.get_pixel(x, y);
        let d =
            p.0.iter()
                .zip(q.0)
                .map(|(a, b)| (*a as i32 - b as i32).unsigned_abs())
                .max()
                .unwrap();
        total +=
            p.0.iter()
                .zip(q.0)
                .map(|(a, b)| (*a as i32 - b as i32).unsigned_abs() as u64)
                .sum::<u64>();
        if d > 32 {
            differing += 1;
            diff.put_pixel(x, y, Rgba([255, 0, 0, 255]));
        } else {
            let g = (p.0[0] as u32 + p.0[1] as u32 + p.0[2] as u32) / 12 + 170;
            diff.put_pixel(x, y, Rgba([g as u8, g as u8, g as u8, 255]));
        }
    }
    let n = (img.width() * img.height()) as f64;
    let share = differing as f64 / n;
    let mean = total as f64 / (4.0 * n);
    if share > 0.015 || mean > 2.5 {
        img.save(golden_dir().join(format!("{name}.new.png")))
            .unwrap();
        diff.save(golden_dir().join(format!("{name}.diff.png")))
            .unwrap();
        panic!(
            "{name}: {:.2} % of pixels differ (mean {mean:.2}); see {name}.new.png and {name}.diff.png",
            100.0 * share
        );
    }
}

pub(crate) fn snapshot_cli(name: &str, args: &[&str]) -> RgbaImage {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join(format!("{name}.png"));
    let status = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args([
            "--headless",
            "--snapshot",
            out.to_str().unwrap(),
            "--size",
            "640x400",
        ])
        .args(args)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    image::open(&out).unwrap().to_rgba8()
}

#[test]
fn golden_default_iso_alpha() {
    compare_golden("iso-alpha", &snapshot_cli("iso-alpha", &[]));
}

#[test]
fn golden_angles_top_phi() {
    compare_golden(
        "top-phi",
        &snapshot_cli(
            "top-phi",
            &["--angles", "100,310,70", "--map", "phi", "--view", "top"],
        ),
    );
}

#[test]
fn golden_pose_front_source() {
    compare_golden(
        "front-dld3",
        &snapshot_cli(
            "front-dld3",
            &[
                "--pose",
                "300,400,150",
                "--map",
                "source:dld3",
                "--view",
                "front",
            ],
        ),
    );
}

#[test]
fn golden_side_position_table4() {
    compare_golden(
        "side-position",
        &snapshot_cli(
            "side-position",
            &[
                "--map",
                "position",
                "--view",
                "side",
                "--tolerances",
                "assets/article-table4.toml",
            ],
        ),
    );
}

#[test]
fn bad_snapshot_input_writes_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    for args in [
        vec!["--pose", "2000,0,0"],
        vec!["--angles", "90,90,60"],
        vec!["--angles", "90,270,200"],
        vec!["--map", "source:nope"],
        vec!["--map", "beta"],
        vec!["--view", "under"],
        vec!["--size", "0x10"],
        vec!["--size", "big"],
        vec!["--size", "8192x8192"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
            .args(["--headless", "--snapshot", out.to_str().unwrap()])
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote a file");
        // No temporary file either.
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "{args:?}"
        );
    }
}

/// The viewport's hover pick (a parry3d ray cast through the pixel) names the part the
/// renderer drew there: checked on the flat-id render at every pixel inside a part (its
/// 3×3 neighbourhood one id) and on the background.
#[test]
fn hover_pick_agrees_with_the_rendered_parts() {
    let c = mid_config();
    let s = scene(&c, FieldKind::Pose(PoseField::Alpha));
    for (preset, zoom) in [(ViewPreset::Iso, 0.45), (ViewPreset::Front, 0.6)] {
        let mut cam =
            OrbitCamera::preset(preset, s.center, s.radius, SIZE.0 as f32 / SIZE.1 as f32);
        cam.zoom(zoom);
        check_pick(&s, &cam);
    }
}

pub(crate) fn check_pick(s: &Scene, cam: &OrbitCamera) -> f64 {
    let ids = render(s, cam, flat());
    let id_at = |x: u32, y: u32| {
        let p = &ids.get_pixel(x, y).0[..3];
        (0..s.parts.len()).find(|&i| id_color_srgb8(i) == p)
    };
    let bg = ids.get_pixel(0, 0).0;
    let (mut part_px, mut part_ok, mut bg_px, mut bg_ok) = (0u32, 0u32, 0u32, 0u32);
    let mut misses: std::collections::BTreeMap<String, u32> = Default::default();
    for y in 1..SIZE.1 - 1 {
        for x in 1..SIZE.0 - 1 {
            let here = ids.get_pixel(x, y).0;
            let uniform = (-1i32..=1).all(|dy| {
                (-1i32..=1).all(|dx| {
                    ids.get_pixel((x as i32 + dx) as u32, (y as i32 + dy) as u32)
                        .0
                        == here
                })
            });
            if !uniform {
                continue;
            }
            let (o, dir) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, SIZE.0, SIZE.1);
            let picked = fullcircle::app::viewport::pick(s, o, dir, false, None);
            if here == bg {
                bg_px += 1;
                bg_ok += picked.is_none() as u32;
            } else if let Some(i) = id_at(x, y) {
                part_px += 1;
                if picked == Some(i) {
                    part_ok += 1;
                } else {
                    *misses
                        .entry(format!(
                            "{} picked as {:?}",
                            s.parts[i].name,
                            picked.map(|k| &s.parts[k].name)
                        ))
                        .or_default() += 1;
                }
            }
        }
    }
    eprintln!("parts {part_ok}/{part_px}, background {bg_ok}/{bg_px}; misses {misses:?}");
    // Curved surfaces are drawn as polygons, so a few interior pixels may differ.
    assert!(part_px > 1500, "only {part_px} part pixels");
    assert!(part_ok as f64 >= 0.99 * part_px as f64, "{misses:?}");
    assert!(bg_ok as f64 >= 0.999 * bg_px as f64, "{bg_ok}/{bg_px}");
    part_ok as f64 / part_px as f64
}

/// `--review r.toml --headless --snapshot` renders the same pixels as the equivalent
/// flags, and explicit flags win over the review.
#[test]
fn a_review_snapshot_equals_the_equivalent_flags() {
    let dir = tempfile::tempdir().unwrap();
    let mut d = Design::default();
    d.chain12.active_length = 332.0;
    std::fs::write(dir.path().join("v2.toml"), d.to_toml_string()).unwrap();
    std::fs::write(
        dir.path().join("r.toml"),
        format!(
            "[review]\nname = \"pixels\"\ndesign = \"v2.toml\"\nmap = \"phi\"\nview = \"top\"\ncurrent = \"corner\"\n\n{}\n[[configuration]]\nname = \"corner\"\nangles_deg = [95.0, 325.0, 65.0]\n",
            fullcircle::analysis::allocation::ARTICLE_TABLE4_TOML
        ),
    )
    .unwrap();
    let snap = |name: &str, args: &[&str]| -> Vec<u8> {
        let out = dir.path().join(name);
        let o = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
            .args([
                "--headless",
                "--snapshot",
                out.to_str().unwrap(),
                "--size",
                "320x200",
            ])
            .args(args)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::read(out).unwrap()
    };
    let review = dir.path().join("r.toml");
    let by_review = snap("a.png", &["--review", review.to_str().unwrap()]);
    let design = dir.path().join("v2.toml");
    let by_flags = snap(
        "b.png",
        &[
            "--design",
            design.to_str().unwrap(),
            "--angles",
            "95,325,65",
            "--map",
            "phi",
            "--view",
            "top",
            "--tolerances",
            "assets/article-table4.toml",
        ],
    );
    assert_eq!(by_review, by_flags, "the same pixels");
    // A flag given explicitly wins: another view is another picture, equal to its flags.
    let iso = snap(
        "c.png",
        &["--review", review.to_str().unwrap(), "--view", "iso"],
    );
    assert_ne!(iso, by_review);
}

fn variant_b() -> Design {
    Design::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/variant-b.toml"))
        .unwrap()
}

#[test]
fn golden_compare_ghost_and_ratio_map() {
    let b = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/variant-b.toml");
    compare_golden(
        "compare-iso-alpha",
        &snapshot_cli("compare-iso-alpha", &["--compare", b.to_str().unwrap()]),
    );
}

#[test]
fn the_ghost_is_drawn_where_design_b_differs() {
    let a = mid_config();
    let plain = scene(&a, FieldKind::Pose(PoseField::Alpha));
    let b = variant_b();
    let config_b = fullcircle::analysis::compare::same_pose(&b, &a).unwrap();
    let ghosted = plain.clone().with_ghost(&b, &config_b);
    // B's parts that coincide with A's (the fixed base) are left out.
    assert!(!ghosted.ghost.is_empty() && ghosted.ghost.len() < plain.parts.len());
    assert!(!ghosted.ghost.iter().any(|p| p.role == Role::Base));
    let cam = camera(&plain);
    let with = render(&ghosted, &cam, RenderOptions::default());
    let without = render(&plain, &cam, RenderOptions::default());
    // Where a part of B lies clear of A's parts (A's flat-id render shows no part there),
    // the pixel turns towards the ghost colour (magenta: red and blue up against green).
    let ids = render(&plain, &cam, flat());
    let is_part = |x: u32, y: u32| {
        let p = ids.get_pixel(x, y).0;
        (0..plain.parts.len()).any(|i| p[..3] == id_color_srgb8(i))
    };
    let tint = |p: &Rgba<u8>| (p.0[0] as i32 + p.0[2] as i32) / 2 - p.0[1] as i32;
    let mut checked = 0;
    for part in &ghosted.ghost {
        let centre = match part.shape {
            fullcircle::scene::Shape::Cylinder { a, b, .. } => 0.5 * (a + b),
            fullcircle::scene::Shape::Sphere { center, .. } => center,
            fullcircle::scene::Shape::Cuboid { center, .. } => center,
        };
        let Some((x, y)) = cam.project(centre, SIZE.0, SIZE.1) else {
            continue;
        };
        let (x, y) = (x.round() as u32, y.round() as u32);
        if x >= SIZE.0
            || y >= SIZE.1
            || (x.saturating_sub(1)..=x + 1).any(|x| {
                (y.saturating_sub(1)..=y + 1).any(|y| x >= SIZE.0 || y >= SIZE.1 || is_part(x, y))
            })
        {
            continue;
        }
        checked += 1;
        assert!(
            tint(with.get_pixel(x, y)) > tint(without.get_pixel(x, y)) + 12,
            "{} at ({x}, {y}): {:?} vs {:?}",
            part.name,
            with.get_pixel(x, y),
            without.get_pixel(x, y)
        );
    }
    assert!(checked >= 3, "only {checked} ghost parts clear of A's");
    // The fixed base, identical in both designs, is not ghosted: most of its pixels (all
    // but where a part of B passes in front) are exactly as without the ghost.
    let base = plain
        .parts
        .iter()
        .position(|p| p.role == Role::Base)
        .unwrap();
    let base_px = pixels_of(&ids, base);
    let same = base_px
        .iter()
        .filter(|(x, y)| with.get_pixel(*x, *y) == without.get_pixel(*x, *y))
        .count();
    assert!(same as f64 > 0.5 * base_px.len() as f64);
}

#[test]
fn a_compare_snapshot_of_an_unusable_file_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c.png");
    let tol = dir.path().join("t.toml");
    std::fs::write(&tol, "[sigma]\ndld12 = 1\n").unwrap();
    for (file, says) in [
        (dir.path().join("missing.toml"), "--compare"),
        (tol, "a tolerance set, not a design"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
            .args([
                "--headless",
                "--snapshot",
                out.to_str().unwrap(),
                "--compare",
            ])
            .arg(&file)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success());
        assert!(err.contains(says), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(!out.exists());
    }
}

/// The error ellipsoid at the middle configuration for the test σ (position-only σ 10 µm).
fn error_at_mid() -> fullcircle::analysis::contributions::ErrorAt {
    fullcircle::analysis::contributions::ErrorAt::of(
        &Design::default(),
        &mid_config(),
        &[2.0, 4.0, 5.0, 5.0, 1.5, 6.0, 4.0, 6.0, 4.0],
        10.0,
    )
    .unwrap()
}

#[test]
fn the_drawn_ellipsoid_has_the_covariance_axes() {
    let e = error_at_mid();
    let mag = 1000.0;
    let mut s = scene(&mid_config(), FieldKind::Pose(PoseField::Alpha)).with_error_glyphs(&e, mag);
    // The ellipsoid alone (no cone, mechanism, ring or grid), nearly orthographic: a far
    // camera with a narrow field of view, looking at it from the iso direction.
    s.glyphs
        .retain(|g| matches!(g.shape, fullcircle::scene::GlyphShape::Ellipsoid { .. }));
    s.glyphs[0].color = [0.0, 0.0, 0.0, 1.0];
    let fullcircle::scene::GlyphShape::Ellipsoid { center, .. } = s.glyphs[0].shape else {
        unreachable!()
    };
    let largest = (e.ellipsoid.axes_um[0] * 1e-3 * mag) as f32;
    let mut cam = OrbitCamera::preset(ViewPreset::Iso, center, largest, 1.6);
    cam.fov_y = 10f32.to_radians();
    cam.frame(center, 1.15 * largest, SIZE.0 as f32 / SIZE.1 as f32);
    let options = RenderOptions {
        mechanism: false,
        ring: false,
        grid: false,
        overlay: false,
        ..Default::default()
    };
    let img = render(&s, &cam, options);
    let dark = |x: i32, y: i32| {
        x >= 0
            && y >= 0
            && (x as u32) < SIZE.0
            && (y as u32) < SIZE.1
            && img.get_pixel(x as u32, y as u32).0[..3]
                .iter()
                .all(|c| *c < 60)
    };
    // The covariance (independent of the eigen-solve's axes): the shape matrix
    // S = (3 · 1e-3 · mag)² C, and the silhouette's extreme point in a direction u ⟂ the
    // view is c + S u / √(uᵀ S u).
    let k = 3.0 * 1e-3 * mag;
    let c = e.ellipsoid.covariance_um2 * (k * k);
    let view = (cam.eye() - center).normalize();
    let v = nalgebra::Vector3::new(view.x as f64, view.y as f64, view.z as f64);
    let a = v.cross(&nalgebra::Vector3::z()).normalize();
    let b = v.cross(&a);
    let (cx, cy) = cam.project(center, SIZE.0, SIZE.1).unwrap();
    for i in 0..24 {
        let t = std::f64::consts::TAU * i as f64 / 24.0;
        let u = a * t.cos() + b * t.sin();
        let q = c * u / (u.dot(&(c * u))).sqrt();
        let p = center + glam::Vec3::new(q.x as f32, q.y as f32, q.z as f32);
        let (px, py) = cam.project(p, SIZE.0, SIZE.1).unwrap();
        // Just inside the projected extreme point: the ellipsoid; just outside: not.
        let (dx, dy) = (px - cx, py - cy);
        let len = dx.hypot(dy);
        let at = |f: f32| {
            let s = (len + f) / len;
            ((cx + dx * s).round() as i32, (cy + dy * s).round() as i32)
        };
        let (ix, iy) = at(-3.0);
        let (ox, oy) = at(3.0);
        assert!(dark(ix, iy), "direction {i}: ({ix}, {iy}) should be inside");
        assert!(
            !dark(ox, oy),
            "direction {i}: ({ox}, {oy}) should be outside"
        );
    }
}

#[test]
fn golden_ellipsoid_view() {
    compare_golden(
        "ellipsoid-iso",
        &snapshot_cli("ellipsoid-iso", &["--ellipsoid", "--pose", "450,250,120"]),
    );
}

/// The ring's depth test is skipped where nothing drawn before it (the ground grid) can hide
/// it: seen from above the ground, every preset gives exactly the pixels of the tested
/// ring; seen from below the ground, where the grid is in front of the ring, the test is
/// kept (the same pixels as the tested ring, which the grid's lines cut).
#[test]
fn the_ring_without_its_depth_test_draws_the_same_pixels() {
    let s = scene(&mid_config(), FieldKind::Pose(PoseField::Alpha));
    let tested = RenderOptions {
        ring_depth_test: true,
        ..RenderOptions::default()
    };
    let aspect = SIZE.0 as f32 / SIZE.1 as f32;
    for preset in [
        ViewPreset::Iso,
        ViewPreset::Top,
        ViewPreset::Front,
        ViewPreset::Side,
    ] {
        let cam = OrbitCamera::preset(preset, s.center, s.radius, aspect);
        let fast = render(&s, &cam, RenderOptions::default());
        let slow = render(&s, &cam, tested);
        assert!(fast == slow, "{preset:?}: the pixels differ");
    }
    let mut below = camera(&s);
    below.pitch = -25f32.to_radians();
    assert!(
        below.eye().z < Renderer::ground_z(&s),
        "the camera is below the ground"
    );
    let fast = render(&s, &below, RenderOptions::default());
    let slow = render(&s, &below, tested);
    assert!(fast == slow, "from below the ground: the pixels differ");
}
