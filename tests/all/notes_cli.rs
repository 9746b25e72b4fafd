//! Review notes headless (docs/cli.md "Review mark-up"): each note pinned in the snapshot
//! where it is anchored — a pin on strut 3.1 follows it across three configurations —,
//! `--notes off` draws none; the glTF holds a node per note under `notes` with its id, text
//! and status, and validates; bad flags are one line.

use super::cli::{fails, run};
use fullcircle::design::Design;
use fullcircle::kinematics::{self, MotorAngles};
use fullcircle::render::camera::OrbitCamera;
use fullcircle::review::Review;
use fullcircle::scene::Scene;
use std::path::Path;

const REVIEW: &str = "[review]\nname = \"notes\"\n\n\
    [[note]]\nid = \"n1\"\ntext = \"bracket 3 mm from strut 3.1 here <b>&</b>\"\nauthor = \"M. Reviewer\"\n\
    status = \"open\"\ncreated = \"2026-12-23T15:04:05Z\"\npart = \"chain3.strut_1\"\nat_mm = [0.0, 0.0, 160.0]\n\n\
    [[note]]\nid = \"n2\"\ntext = \"resolved: radius raised\"\nstatus = \"resolved\"\npoint_mm = [400.0, 20.0, 90.0]\n";

const SIZE: (u32, u32) = (640, 400);

fn snapshot(review: &Path, angles: &str, notes: &str, out: &Path) -> image::RgbaImage {
    let o = run(&[
        "--review",
        review.to_str().unwrap(),
        "--snapshot",
        out.to_str().unwrap(),
        "--size",
        "640x400",
        "--angles",
        angles,
        "--notes",
        notes,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    image::open(out).unwrap().to_rgba8()
}

/// Pixels of `a` and `b` that differ by more than 60 in some channel, within `r` px of
/// `(x, y)` and outside it.
fn differing(a: &image::RgbaImage, b: &image::RgbaImage, x: f32, y: f32, r: f32) -> (usize, usize) {
    let (mut near, mut far) = (0, 0);
    for (px, py, p) in a.enumerate_pixels() {
        let q = b.get_pixel(px, py);
        if (0..3).any(|k| (p[k] as i32 - q[k] as i32).abs() > 60) {
            if (px as f32 - x).abs() <= r && (py as f32 - y).abs() <= r {
                near += 1;
            } else {
                far += 1;
            }
        }
    }
    (near, far)
}

#[test]
fn a_pin_on_strut_3_1_follows_it_across_three_configurations() {
    let dir = tempfile::tempdir().unwrap();
    let review = dir.path().join("r.toml");
    std::fs::write(&review, REVIEW).unwrap();
    let r = Review::read(&review).unwrap();
    let design = Design::default();
    let mut tips = Vec::new();
    for (k, deg) in [
        [95.0, 325.0, 65.0],
        [120.0, 300.0, 40.0],
        [60.0, 340.0, 80.0],
    ]
    .iter()
    .enumerate()
    {
        let angles = format!("{},{},{}", deg[0], deg[1], deg[2]);
        let on = snapshot(
            &review,
            &angles,
            "on",
            &dir.path().join(format!("on{k}.png")),
        );
        let off = snapshot(
            &review,
            &angles,
            "off",
            &dir.path().join(format!("off{k}.png")),
        );
        // Where the pin's point falls: the strut's point 160 mm from its joint, projected by
        // the snapshot's camera (the scene's bounds, the iso view).
        let config = kinematics::forward(&design, MotorAngles(deg.map(f64::to_radians))).unwrap();
        let p = r.notes[0].world_point(&design, &config);
        let scene = Scene::new(&design, &config, None);
        let camera = OrbitCamera::of_view(
            &Default::default(),
            scene.center,
            scene.radius,
            SIZE.0 as f32 / SIZE.1 as f32,
        );
        let (x, y) = camera
            .project(
                glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32),
                SIZE.0,
                SIZE.1,
            )
            .unwrap();
        // The pin's disc stands above its point; the second note's pin is elsewhere.
        let (near, _) = differing(&on, &off, x, y - 18.0, 14.0);
        assert!(
            near > 150,
            "configuration {k}: the pin at ({x:.0}, {y:.0}): {near} pixels"
        );
        tips.push((x, y));
        // Without notes nothing is pinned: the two notes' pins are all that differ.
        let q = r.notes[1].world_point(&design, &config);
        let (x2, y2) = camera
            .project(
                glam::Vec3::new(q.x as f32, q.y as f32, q.z as f32),
                SIZE.0,
                SIZE.1,
            )
            .unwrap();
        let (_, far1) = differing(&on, &off, x, y - 18.0, 16.0);
        let (near2, _) = differing(&on, &off, x2, y2 - 18.0, 16.0);
        assert!(near2 > 150, "the resolved note's pin: {near2}");
        assert!(far1 <= near2 + 20, "nothing but the pins differs: {far1}");
    }
    // The strut moved, and its pin with it.
    for w in tips.windows(2) {
        let d = ((w[0].0 - w[1].0).powi(2) + (w[0].1 - w[1].1).powi(2)).sqrt();
        assert!(d > 10.0, "{tips:?}");
    }
}

#[test]
fn the_gltf_has_a_node_per_note_with_its_id_text_and_status_and_validates() {
    let dir = tempfile::tempdir().unwrap();
    let review = dir.path().join("r.toml");
    std::fs::write(&review, REVIEW).unwrap();
    let out = dir.path().join("notes.glb");
    let o = run(&[
        "--review",
        review.to_str().unwrap(),
        "--gltf",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let doc = gltf::Gltf::open(&out).unwrap();
    let notes = doc
        .nodes()
        .find(|n| n.name() == Some("notes"))
        .expect("a notes node");
    let children: Vec<_> = notes.children().collect();
    assert_eq!(children.len(), 2);
    let extras: serde_json::Value =
        serde_json::from_str(children[0].extras().as_ref().unwrap().get()).unwrap();
    assert_eq!(extras["id"], "n1");
    assert_eq!(extras["text"], "bracket 3 mm from strut 3.1 here <b>&</b>");
    assert_eq!(extras["status"], "open");
    let extras: serde_json::Value =
        serde_json::from_str(children[1].extras().as_ref().unwrap().get()).unwrap();
    assert_eq!(extras["status"], "resolved");
    // At the note's point, in metres (the root turns Z up into glTF's Y up).
    let (t, _, _) = children[1].transform().decomposed();
    assert!((t[0] - 0.4).abs() < 1e-6 && (t[1] - 0.02).abs() < 1e-6 && (t[2] - 0.09).abs() < 1e-6);
    super::gltf::validate(&out);
    // Off: no notes node.
    let off = dir.path().join("off.glb");
    let o = run(&[
        "--review",
        review.to_str().unwrap(),
        "--gltf",
        off.to_str().unwrap(),
        "--notes",
        "off",
    ]);
    assert!(o.status.success());
    let doc = gltf::Gltf::open(&off).unwrap();
    assert!(doc.nodes().all(|n| n.name() != Some("notes")));
}

#[test]
fn bad_notes_flags_are_one_line() {
    fails(
        &["--headless", "--snapshot", "x.png", "--notes", "maybe"],
        "--notes 'maybe': expected on or off",
    );
    fails(
        &["--notes", "off", "fk", "--angles", "1,2,3"],
        "--notes pins the review's notes in the --snapshot or the --gltf",
    );
}

#[test]
fn the_workbook_has_a_notes_sheet_of_every_note() {
    use calamine::{Data, Reader, Xlsx};
    let dir = tempfile::tempdir().unwrap();
    let review = dir.path().join("r.toml");
    std::fs::write(&review, REVIEW).unwrap();
    let x = dir.path().join("r.xlsx");
    let o = run(&[
        "--review",
        review.to_str().unwrap(),
        "report",
        "--xlsx",
        x.to_str().unwrap(),
        "--grid",
        "24x14",
        "--samples",
        "200",
        "--frames",
        "3",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut book: Xlsx<_> = calamine::open_workbook(&x).unwrap();
    let rows: Vec<Vec<Data>> = book
        .worksheet_range("notes")
        .unwrap()
        .rows()
        .map(|r| r.to_vec())
        .collect();
    assert_eq!(rows.len(), 3, "a header and two notes");
    assert_eq!(rows[1][1], Data::String("n1".into()));
    assert_eq!(rows[1][2], Data::String("open".into()));
    assert_eq!(
        rows[1][5],
        Data::String("bracket 3 mm from strut 3.1 here <b>&</b>".into())
    );
    assert_eq!(rows[1][7], Data::String("chain3.strut_1".into()));
    assert_eq!(rows[2][2], Data::String("resolved".into()));
    assert_eq!(rows[2][12], Data::Float(400.0));
}
