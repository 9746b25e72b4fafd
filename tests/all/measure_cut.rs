//! Measure and cut (docs/cli.md "Review mark-up"): `fullcircle clearance` against an
//! independent capsule distance (the joint points of docs/model.md §1, the radii of §13)
//! and, with meshes, against `check-design`'s closest; the app's measuring mode against
//! `clearance --json`; the section cut's pixels (only the removed side changes, the caps
//! closed) and its undo; every bad input.

use super::cli::{fails, json};
use super::headless::{camera, flat, mid_config, render};
use fullcircle::app::measure::{Measure, Measurement};
use fullcircle::clearance::{Radii, Solid};
use fullcircle::design::Design;
use fullcircle::kinematics::{self, Vec3 as DVec3};
use fullcircle::render::RenderOptions;
use fullcircle::render::mesh::id_color_srgb8;
use fullcircle::review::Section;
use fullcircle::scene::{Scene, Shape};
use glam::Vec3;
use serde_json::Value;

/// The distance of two segments, by golden-section search of the distance from a point of
/// the first to the second (a convex function of the point's parameter).
fn segment_distance(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> f64 {
    let to_second = |x: DVec3| {
        let d = q2 - p2;
        let t = ((x - p2).dot(&d) / d.dot(&d)).clamp(0.0, 1.0);
        (x - (p2 + d * t)).norm()
    };
    let f = |s: f64| to_second(p1 + (q1 - p1) * s);
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    f(0.5 * (a + b)).min(f(0.0)).min(f(1.0))
}

const ANGLES: &str = "100,310,70";

#[test]
fn clearance_equals_an_independent_capsule_distance_for_links_and_struts_of_other_chains() {
    let d = Design::default();
    let c = kinematics::forward(
        &d,
        kinematics::MotorAngles([100.0f64, 310.0, 70.0].map(f64::to_radians)),
    )
    .unwrap();
    let g = c.world();
    let r = Radii::of(&d);
    let half = 0.5 * d.e();
    let segment = |s: Solid| -> (DVec3, DVec3, f64) {
        match s {
            Solid::ActiveLink(i) => (g.b[i], g.c[i], r.link_radius_mm),
            Solid::Strut(i, j) => {
                let h = [1.0, -1.0][j] * half * g.n[i];
                (g.c[i] + h, g.a[i] + h, r.strut_radius_mm)
            }
            _ => unreachable!(),
        }
    };
    let all = json(&["clearance", "--angles", ANGLES, "--json"]);
    let pairs = all["pairs"].as_array().unwrap();
    // Sorted, closest first.
    let ds: Vec<f64> = pairs
        .iter()
        .map(|p| p["distance_mm"].as_f64().unwrap())
        .collect();
    assert!(ds.windows(2).all(|w| w[0] <= w[1]), "{ds:?}");
    let movers = [
        Solid::ActiveLink(0),
        Solid::ActiveLink(1),
        Solid::ActiveLink(2),
        Solid::Strut(0, 0),
        Solid::Strut(1, 1),
        Solid::Strut(2, 0),
    ];
    let mut checked = 0;
    for (k, a) in movers.iter().enumerate() {
        for b in &movers[k + 1..] {
            let chain = |s: &Solid| match s {
                Solid::ActiveLink(i) | Solid::Strut(i, _) => *i,
                _ => 9,
            };
            // (Links 1 and 2 turn about one axis: joined, never checked.)
            if chain(a) == chain(b) || !fullcircle::clearance::paired(*a, *b) {
                continue;
            }
            let (p1, q1, r1) = segment(*a);
            let (p2, q2, r2) = segment(*b);
            let want = (segment_distance(p1, q1, p2, q2) - r1 - r2).max(0.0);
            let one = json(&[
                "clearance",
                "--angles",
                ANGLES,
                "--parts",
                &format!("{},{}", a.id(), b.id()),
                "--json",
            ]);
            let got = one["pairs"][0]["distance_mm"].as_f64().unwrap();
            assert!((got - want).abs() < 1e-9, "{a:?}–{b:?}: {got} vs {want}");
            assert_eq!(one["pairs"][0]["solids"], "primitive");
            // And the same figure in the full list.
            let listed = pairs
                .iter()
                .find(|p| {
                    (p["a"] == a.id() && p["b"] == b.id()) || (p["a"] == b.id() && p["b"] == a.id())
                })
                .unwrap();
            assert!((listed["distance_mm"].as_f64().unwrap() - want).abs() < 1e-9);
            // The closest points lie on the two surfaces, `got` apart.
            let pts = &one["pairs"][0]["points_mm"];
            let p = |i: usize| {
                DVec3::new(
                    pts[i][0].as_f64().unwrap(),
                    pts[i][1].as_f64().unwrap(),
                    pts[i][2].as_f64().unwrap(),
                )
            };
            assert!(((p(0) - p(1)).norm() - got).abs() < 1e-6);
            checked += 1;
        }
    }
    assert!(checked >= 8, "{checked}");
}

#[test]
fn with_meshes_clearance_agrees_with_check_designs_closest_at_its_node() {
    let design = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/sample-cad/design.toml");
    let check = json(&["check-design", design, "--grid", "24x14", "--json"]);
    let closest = &check["interference"]["closest"];
    let id = |name: &Value| {
        Solid::ALL
            .into_iter()
            .find(|s| s.name() == name.as_str().unwrap())
            .unwrap()
            .id()
    };
    let (rho, z, th) = (
        closest["rho_mm"].as_f64().unwrap(),
        closest["z_mm"].as_f64().unwrap(),
        closest["theta0_deg"].as_f64().unwrap().to_radians(),
    );
    let pose = format!("{},{},{}", rho * th.cos(), rho * th.sin(), z);
    let parts = format!("{},{}", id(&closest["parts"][0]), id(&closest["parts"][1]));
    let one = json(&[
        "--design",
        design,
        "clearance",
        "--pose",
        &pose,
        "--parts",
        &parts,
        "--json",
    ]);
    let got = one["pairs"][0]["distance_mm"].as_f64().unwrap();
    let want = closest["distance_mm"].as_f64().unwrap();
    assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    assert_eq!(one["pairs"][0]["solids"], "mesh");
}

#[test]
fn bad_clearance_and_section_input_is_one_line_each() {
    fails(
        &["clearance", "--parts", "chain1.active_link,chain9.strut_1"],
        "unknown part id 'chain9.strut_1'",
    );
    fails(
        &["clearance", "--parts", "chain1.active_link,chain1.strut_1"],
        "joined by design",
    );
    fails(
        &["clearance", "--parts", "platform,chain1.strut_1"],
        "joined by design",
    );
    fails(
        &["clearance", "--parts", "chain1.active_link"],
        "give two part ids",
    );
    fails(
        &["clearance", "--parts", "chain1.pivot,chain3.active_link"],
        "no solid to measure",
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.png");
    let out = out.to_str().unwrap();
    for (arg, needle) in [
        ("nan", "not a finite number"),
        ("30,1000", "beyond the ring"),
        ("abc", "not a number"),
        ("30,1,2", "two numbers at most"),
    ] {
        fails(&["--headless", "--snapshot", out, "--section", arg], needle);
    }
    assert!(!std::path::Path::new(out).exists());
}

/// The section at the platform's azimuth (θ0 = 30°), offset 0.
fn cut() -> Section {
    Section {
        psi_deg: 30.0,
        offset_mm: 0.0,
    }
}

/// Whether a primitive lies wholly on the kept side of the plane `(n, d)`.
fn kept(shape: &Shape, n: Vec3, d: f32) -> bool {
    match *shape {
        Shape::Cylinder { a, b, radius } => n.dot(a).max(n.dot(b)) + radius < d,
        Shape::Sphere { center, radius } => n.dot(center) + radius < d,
        Shape::Cuboid {
            center,
            half,
            rotation,
        } => {
            let reach: f32 = [Vec3::X, Vec3::Y, Vec3::Z]
                .iter()
                .map(|e| n.dot(rotation * (*e * half)).abs())
                .sum();
            n.dot(center) + reach < d
        }
    }
}

#[test]
fn the_section_changes_only_the_cut_side_and_its_caps_are_closed() {
    let c = mid_config();
    let s = Scene::new(&Design::default(), &c, None);
    let plane = fullcircle::render::section_plane(cut());
    let (n, d) = (Vec3::new(plane[0], plane[1], plane[2]), plane[3]);
    let with_cut = |o: RenderOptions| RenderOptions {
        section: Some(plane),
        ..o
    };
    // Seen from the kept side: a part wholly on it keeps every pixel.
    let mut cam = camera(&s);
    cam.target = s.center;
    let from_kept = {
        let mut k = cam;
        k.yaw = (30.0f32 - 90.0).to_radians();
        k.pitch = 0.35;
        k.target = Vec3::new(200.0, 120.0, 80.0);
        k.distance *= 0.4;
        k
    };
    assert!(n.dot(from_kept.eye()) < d, "the camera is on the kept side");
    let (whole, sectioned) = (
        render(&s, &from_kept, flat()),
        render(&s, &from_kept, with_cut(flat())),
    );
    let id = |p: &image::Rgba<u8>| (0..s.parts.len()).find(|&i| id_color_srgb8(i) == p.0[..3]);
    let (mut kept_px, mut changed_kept, mut removed_gone) = (0, 0, 0);
    let (w, h) = whole.dimensions();
    for (x, y, p) in whole.enumerate_pixels() {
        // Interior pixels only (an edge pixel blends its neighbours' samples).
        if x == 0 || y == 0 || x + 1 >= w || y + 1 >= h {
            continue;
        }
        let uniform = [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
            .iter()
            .all(|&(u, v)| whole.get_pixel(u, v) == p);
        if !uniform {
            continue;
        }
        let q = sectioned.get_pixel(x, y);
        if let Some(i) = id(p) {
            if kept(&s.parts[i].shape, n, d) {
                kept_px += 1;
                changed_kept += usize::from(p != q);
            } else if id(q) != Some(i) {
                removed_gone += 1;
            }
        }
    }
    assert!(kept_px > 200, "{kept_px}");
    assert_eq!(
        changed_kept, 0,
        "pixels of parts wholly on the kept side changed"
    );
    assert!(
        removed_gone > 200,
        "the cut side lost only {removed_gone} pixels"
    );

    // Seen from the removed side, straight at the platform's cut: its cross-section (the
    // plate's r̂–z rectangle through P) is capped, nothing seen through it.
    let p = s.parts.iter().find(|p| p.id() == "platform").unwrap();
    let Shape::Cuboid { center, half, .. } = p.shape else {
        panic!()
    };
    let mut at = cam;
    at.target = center;
    at.yaw = 30f32.to_radians() + std::f32::consts::FRAC_PI_2;
    at.pitch = 0.0;
    at.distance = 260.0;
    assert!(n.dot(at.eye()) > d, "the camera is on the removed side");
    let img = render(&s, &at, with_cut(flat()));
    let r_hat = Vec3::new(30f32.to_radians().cos(), 30f32.to_radians().sin(), 0.0);
    let bg = img.get_pixel(0, 0).0;
    let (mut inside, mut holes) = (0, 0);
    for u in 1..20 {
        for w in 1..10 {
            let (fu, fw) = (u as f32 / 20.0 * 2.0 - 1.0, w as f32 / 10.0 * 2.0 - 1.0);
            let q = center + r_hat * (0.9 * half.x * fu) + Vec3::Z * (0.9 * half.z * fw);
            let Some((x, y)) = at.project(q, super::headless::SIZE.0, super::headless::SIZE.1)
            else {
                continue;
            };
            inside += 1;
            holes += usize::from(img.get_pixel(x as u32, y as u32).0 == bg);
        }
    }
    assert!(inside > 100, "{inside}");
    assert_eq!(
        holes, 0,
        "{holes} of {inside} points of the cut face show the background"
    );
    // Without the caps' back faces (culled) the same points would show through: the
    // shaded render with the cut has the cap's darker platform colour there.
    let shaded = render(&s, &at, with_cut(Default::default()));
    // (Beside the spindle, whose own cap stands at P.)
    let beside = center + r_hat * (0.8 * half.x) + Vec3::Z * (0.5 * half.z);
    let (x, y) = at
        .project(beside, super::headless::SIZE.0, super::headless::SIZE.1)
        .unwrap();
    let px = shaded.get_pixel(x as u32, y as u32).0;
    assert!(
        px[0] > px[2] + 40,
        "the platform's cap is its yellow: {px:?}"
    );
}

#[test]
fn a_section_change_undoes_and_the_review_keeps_it() {
    use fullcircle::app::commands::Command;
    let mut app = fullcircle::app::FullCircleApp::new(Design::default(), None);
    app.apply(Command::SetSection(Some(cut())));
    assert_eq!(app.state.doc.section, Some(cut()));
    app.apply(Command::SetSection(Some(Section {
        psi_deg: 75.0,
        offset_mm: 20.0,
    })));
    app.undo();
    assert_eq!(app.state.doc.section, Some(cut()));
    app.undo();
    assert_eq!(app.state.doc.section, None);
    app.redo();
    // Saved and read back.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.toml");
    let review = app.state.to_review();
    std::fs::write(&path, review.to_toml_at(&path).unwrap()).unwrap();
    let back = fullcircle::review::Review::read(&path).unwrap();
    assert_eq!(back.section, Some(cut()));
    // A review's section beyond the ring is refused, naming the key.
    std::fs::write(
        &path,
        "[review]\nsection = { psi_deg = 10.0, offset_mm = 900.0 }\n",
    )
    .unwrap();
    let e = fullcircle::review::Review::read(&path)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("review.section") && e.contains("beyond the ring"),
        "{e}"
    );
}

#[test]
fn the_measuring_mode_measures_points_and_the_clearance_clearance_prints() {
    let d = Design::default();
    let c = kinematics::forward(
        &d,
        kinematics::MotorAngles([100.0f64, 310.0, 70.0].map(f64::to_radians)),
    )
    .unwrap();
    let s = Scene::new(&d, &c, None);
    // Rays straight down onto the middles of active links 1 and 3.
    let middle = |id: &str| {
        let p = s.parts.iter().find(|p| p.id() == id).unwrap();
        let Shape::Cylinder { a, b, .. } = p.shape else {
            panic!()
        };
        0.5 * (a + b)
    };
    let down = -Vec3::Z;
    let above = |p: Vec3| p + Vec3::Z * 2000.0;
    let mut m = Measure {
        on: true,
        ..Default::default()
    };
    let (l1, l3) = (middle("chain1.active_link"), middle("chain3.active_link"));
    m.click(&s, above(l1), down, true, false, None, &d, &c);
    assert_eq!(m.first_part, Some(Solid::ActiveLink(0)));
    m.click(&s, above(l3), down, true, false, None, &d, &c);
    let Some(Measurement::Clearance {
        a, b, distance_mm, ..
    }) = m.last.clone()
    else {
        panic!("{:?}", m.last)
    };
    assert_eq!((a, b), (Solid::ActiveLink(0), Solid::ActiveLink(2)));
    let cli = json(&[
        "clearance",
        "--angles",
        ANGLES,
        "--parts",
        "chain1.active_link,chain3.active_link",
        "--json",
    ]);
    let want = cli["pairs"][0]["distance_mm"].as_f64().unwrap();
    assert!((distance_mm - want).abs() < 1e-9, "{distance_mm} vs {want}");
    assert!(
        m.last
            .as_ref()
            .unwrap()
            .text()
            .contains(&format!("{want:.3} mm"))
    );
    // Two plain clicks: the points where the rays meet the links' tops, and their distance.
    m.click(&s, above(l1), down, false, false, None, &d, &c);
    m.click(&s, above(l3), down, false, false, None, &d, &c);
    let Some(Measurement::Points { a, b, distance_mm }) = m.last.clone() else {
        panic!("{:?}", m.last)
    };
    assert!((a.truncate() - l1.truncate()).length() < 1e-3);
    assert!((b.truncate() - l3.truncate()).length() < 1e-3);
    // The picked points lie on the links' upper surfaces above their middles: about the
    // middles' distance apart (within the links' radii).
    let r = Radii::of(&d).link_radius_mm;
    assert!(
        (distance_mm - l1.as_dvec3().distance(l3.as_dvec3())).abs() < 2.0 * r,
        "{distance_mm}"
    );
    // Joined parts are refused as clearance refuses them; Esc leaves the mode.
    let strut = middle("chain1.strut_1");
    m.click(&s, above(l1), down, true, false, None, &d, &c);
    m.click(&s, above(strut), down, true, false, None, &d, &c);
    assert!(
        matches!(&m.last, Some(Measurement::Refused(e)) if e.contains("joined")),
        "{:?}",
        m.last
    );
    m.leave();
    assert!(!m.on && m.last.is_none());
}

#[test]
fn a_part_cut_open_is_picked_on_its_cap_and_the_removed_side_is_not() {
    let c = mid_config();
    let s = Scene::new(&Design::default(), &c, None);
    let plane = fullcircle::render::section_plane(cut());
    let n = Vec3::new(plane[0], plane[1], plane[2]);
    let p = s.parts.iter().position(|p| p.id() == "platform").unwrap();
    let Shape::Cuboid { center, half, .. } = s.parts[p].shape else {
        panic!()
    };
    let r_hat = Vec3::new(30f32.to_radians().cos(), 30f32.to_radians().sin(), 0.0);
    // From the removed side straight at the plate's cut face, beside the spindle.
    let target = center + r_hat * (0.8 * half.x) + Vec3::Z * (0.5 * half.z);
    let origin = target + n * 400.0;
    let pick = |cut| fullcircle::app::viewport::pick_at(&s, origin, -n, false, cut);
    // Whole, the ray meets the plate's far half's face first; cut, the cap on the plane.
    let (i, t) = pick(None).unwrap();
    assert_eq!(i, p);
    assert!(t < 400.0 - 1.0, "{t}");
    let (i, t) = pick(Some(plane)).unwrap();
    assert_eq!(s.parts[i].id(), "platform");
    assert!((t - 400.0).abs() < 1e-2, "the cap is on the plane: {t}");
    // A part wholly on the removed side is not met at all.
    let gone = s
        .parts
        .iter()
        .position(|q| kept(&q.shape, -n, 0.0) && matches!(q.shape, Shape::Sphere { .. }))
        .unwrap();
    let Shape::Sphere { center, .. } = s.parts[gone].shape else {
        panic!()
    };
    let hit = fullcircle::app::viewport::pick_at(
        &s,
        center + Vec3::Z * 500.0,
        -Vec3::Z,
        false,
        Some(plane),
    );
    assert!(hit.is_none_or(|(i, _)| i != gone), "{hit:?}");
}

#[test]
fn the_section_flag_and_a_reviews_section_cut_the_snapshot_alike() {
    use super::headless::snapshot_cli;
    let whole = snapshot_cli("whole", &[]);
    let flag = snapshot_cli("flag", &["--section", "30,0"]);
    let dir = tempfile::tempdir().unwrap();
    let review = dir.path().join("r.toml");
    std::fs::write(
        &review,
        "[review]\nsection = { psi_deg = 30.0, offset_mm = 0.0 }\n",
    )
    .unwrap();
    let from_review = snapshot_cli("review", &["--review", review.to_str().unwrap()]);
    let differ = |a: &image::RgbaImage, b: &image::RgbaImage| {
        a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
    };
    assert!(differ(&whole, &flag) > 2000, "the cut changes the picture");
    assert_eq!(
        differ(&flag, &from_review),
        0,
        "the review's section is the flag's"
    );
    // Without a snapshot the flag is refused.
    fails(
        &["--section", "30", "ik", "--pose", "400,100,100"],
        "--section cuts the --snapshot",
    );
    fails(
        &[
            "--angles",
            "100,310,70",
            "clearance",
            "--pose",
            "400,100,100",
        ],
        "give the configuration once",
    );
}
