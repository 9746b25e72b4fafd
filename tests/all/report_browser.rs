//! The report in a real browser (Debian's chromium-headless-shell; its software WebGL,
//! SwiftShader, draws the 3D view): the vendored viewer draws the mechanism and a synthetic
//! drag turns it; without scripting the PNG views show and the viewer takes no room; every
//! chart text is at least 11 px at 100 % zoom; and a review, configuration and design named
//! to inject markup show as text, making no element or attribute. The viewer and the page
//! without scripting are driven over the DevTools protocol (tests/node/cdp.mjs: real mouse
//! events, screenshots); the text sizes by a script appended to a copy of the report
//! (tests/browser/text-probe.html) that writes JSON into `<pre id="probe">`, read back
//! from `--dump-dom`.

use super::report::{bin, report};
use base64::Engine;
use scraper::{Html, Selector};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sel(s: &str) -> Selector {
    Selector::parse(s).unwrap()
}

fn probe_file(name: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/browser")
        .join(name);
    std::fs::read_to_string(p).unwrap()
}

/// A copy of `report` with `extra` before `</body>`, in `dir`.
fn with_probe(report: &Path, extra: &str, dir: &Path, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(report).unwrap();
    let at = text.rfind("</body>").unwrap();
    let out = dir.join(name);
    std::fs::write(&out, format!("{}{extra}{}", &text[..at], &text[at..])).unwrap();
    out
}

/// Runs the browser on a page with `args` (software WebGL on, a private profile, no
/// network) and returns what it printed.
fn chromium(page: &Path, args: &[&str]) -> Output {
    let profile = tempfile::tempdir().unwrap();
    Command::new(super::common::browser())
        .args([
            "--headless",
            "--no-sandbox",
            "--enable-unsafe-swiftshader",
            "--use-angle=swiftshader",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--hide-scrollbars",
            // Nothing may be fetched: every name resolves to nowhere.
            "--host-resolver-rules=MAP * ~NOTFOUND",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(args)
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap()
}

/// The probe's JSON from a `--dump-dom` of `page`.
fn probe(page: &Path, args: &[&str]) -> Value {
    let mut all = vec!["--dump-dom"];
    all.extend_from_slice(args);
    let o = chromium(page, &all);
    let dom = String::from_utf8_lossy(&o.stdout);
    let doc = Html::parse_document(&dom);
    let text: String = doc
        .select(&sel("pre#probe"))
        .next()
        .unwrap_or_else(|| panic!("no probe output: {}", String::from_utf8_lossy(&o.stderr)))
        .text()
        .collect();
    serde_json::from_str(&text).unwrap_or_else(|_| panic!("probe said: {text}"))
}

/// Runs tests/node/cdp.mjs (Chromium over the DevTools protocol) on `page` in `mode`,
/// writing its screenshots into `out`; returns its JSON line.
fn cdp(page: &Path, out: &Path, mode: &str) -> Value {
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/node/cdp.mjs");
    let o = Command::new("node")
        .arg(script)
        .arg(super::common::browser())
        .arg(format!("file://{}", page.display()))
        .arg(out)
        .arg(mode)
        .output()
        .expect("node (Node.js) drives the browser");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|_| panic!("cdp.mjs said: {}", String::from_utf8_lossy(&o.stdout)));
    assert_eq!(v["ok"], true, "the browser run failed: {v}");
    v
}

fn png(path: &Path) -> image::RgbaImage {
    image::open(path).unwrap().to_rgba8()
}

#[test]
fn the_3d_view_holds_the_scene_as_gltf_draws_it_and_a_drag_turns_it() {
    let (dir, out, _) = report();
    // The viewer's model: the scene's binary glTF, inline.
    let doc = Html::parse_document(&std::fs::read_to_string(out).unwrap());
    let mv = doc
        .select(&sel("figure#viewer model-viewer"))
        .next()
        .unwrap();
    assert!(mv.value().attr("camera-controls").is_some());
    let src = mv.value().attr("src").unwrap();
    let data = src.strip_prefix("data:model/gltf-binary;base64,").unwrap();
    let glb = base64::engine::general_purpose::STANDARD
        .decode(data)
        .unwrap();
    let gltf = gltf::Gltf::from_slice(&glb).unwrap();
    let names: Vec<_> = gltf
        .nodes()
        .filter_map(|n| n.name().map(str::to_string))
        .collect();
    for n in ["fullcircle", "chain1.active_link", "platform", "ring"] {
        assert!(names.iter().any(|x| x == n), "{n} missing: {names:?}");
    }
    // In the browser: the viewer draws (ink on white), and a mouse drag through the
    // browser's input turns the camera and changes the picture.
    let shots = tempfile::tempdir().unwrap();
    let v = cdp(out, shots.path(), "viewer");
    assert_ne!(
        v["orbit_before"], v["orbit_after"],
        "the drag did not turn the camera: {v}"
    );
    let (a, b) = (
        png(&shots.path().join("viewer-before.png")),
        png(&shots.path().join("viewer-after.png")),
    );
    for (name, img) in [("before", &a), ("after", &b)] {
        let _ = img.save(std::env::temp_dir().join(format!("fullcircle-viewer-{name}.png")));
    }
    let n = (a.width() * a.height()) as f64;
    let ink = a
        .pixels()
        .filter(|p| p.0[..3].iter().any(|c| *c < 200))
        .count() as f64
        / n;
    assert!(
        ink > 0.05,
        "the viewer drew little: {:.3} of its pixels",
        ink
    );
    let changed = (a.pixels().zip(b.pixels()))
        .filter(|(p, q)| {
            (0..3)
                .map(|k| (p.0[k] as i32 - q.0[k] as i32).abs())
                .sum::<i32>()
                > 48
        })
        .count() as f64
        / n;
    assert!(
        changed > 0.02,
        "the drag did not change the picture: {changed:.3}"
    );
    let _ = dir;
}

/// The most common colour of an image (its background).
fn background(img: &image::RgbaImage) -> [u8; 3] {
    let mut counts = std::collections::HashMap::new();
    for p in img.pixels() {
        *counts.entry([p.0[0], p.0[1], p.0[2]]).or_insert(0usize) += 1;
    }
    counts.into_iter().max_by_key(|(_, n)| *n).unwrap().0
}

#[test]
fn without_scripting_the_png_views_show_and_the_viewer_takes_no_room() {
    let (dir, out, _) = report();
    let text = std::fs::read_to_string(out).unwrap();
    // The first view's PNG and its background colour.
    let doc = Html::parse_document(&text);
    let img = doc.select(&sel("#views figure img")).next().unwrap();
    let src = img.value().attr("src").unwrap();
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(src.strip_prefix("data:image/png;base64,").unwrap())
        .unwrap();
    let view = image::load_from_memory(&bytes).unwrap().to_rgba8();
    let bg = background(&view);
    let page = with_probe(
        out,
        "<style>section:not(#views) { display: none; }</style>",
        dir.path(),
        "views.html",
    );
    let shots = tempfile::tempdir().unwrap();
    cdp(&page, shots.path(), "noscript");
    let s = png(&shots.path().join("noscript.png"));
    let _ = s.save(std::env::temp_dir().join("fullcircle-noscript.png"));
    // The first screen is mostly the first view (its background), not an empty viewer.
    let near = |p: &image::Rgba<u8>| (0..3).all(|k| (p.0[k] as i32 - bg[k] as i32).abs() <= 3);
    let share = s.pixels().filter(|p| near(p)).count() as f64 / (s.width() * s.height()) as f64;
    assert!(
        share > 0.2,
        "the PNG view does not show without scripts ({share:.3})"
    );
}

#[test]
fn every_chart_text_is_at_least_11_px_at_100_percent() {
    let (dir, out, _) = report();
    let page = with_probe(out, &probe_file("text-probe.html"), dir.path(), "text.html");
    let p = probe(&page, &["--window-size=1280,900", "--disable-gpu"]);
    assert!(p["count"].as_u64().unwrap() > 100, "{p}");
    assert!(
        p["min_px"].as_f64().unwrap() >= 11.0,
        "chart text too small: {p}"
    );
}

#[test]
fn hostile_names_show_as_text_and_make_no_element_or_attribute() {
    let dir = tempfile::tempdir().unwrap();
    let (review, config, design) = (
        "<script>alert(1)</script>",
        "\"><img src=x onerror=alert(1)>",
        "&amp;",
    );
    let toml = format!(
        "[review]\nname = {}\ncurrent = {}\n\n[design]\nname = {}\n\n[[configuration]]\nname = {}\nangles_deg = [95.0, 325.0, 65.0]\n",
        toml::Value::from(review),
        toml::Value::from(config),
        toml::Value::from(design),
        toml::Value::from(config),
    );
    let file = dir.path().join("hostile.toml");
    std::fs::write(&file, toml).unwrap();
    let out = dir.path().join("hostile.html");
    let o = bin()
        .args([
            "report",
            "--grid",
            "12x8",
            "--samples",
            "100",
            "--frames",
            "2",
            "--review",
        ])
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let check = |dom: &str, what: &str| {
        let doc = Html::parse_document(dom);
        // The two scripts of the viewer, no other; no img but the report's renders.
        let scripts = doc.select(&sel("script")).count();
        assert_eq!(scripts, 2, "{what}: {scripts} scripts");
        for img in doc.select(&sel("img")) {
            let src = img.value().attr("src").unwrap_or("");
            assert!(
                src.starts_with("data:image/"),
                "{what}: an img of {src:.40}"
            );
        }
        for el in doc.select(&sel("*")) {
            for (name, _) in el.value().attrs() {
                assert!(
                    !name.starts_with("on"),
                    "{what}: an attribute {name} on <{}>",
                    el.value().name()
                );
            }
        }
        // The names as text, literally.
        let text: String = doc.root_element().text().collect();
        for name in [review, config, design] {
            assert!(text.contains(name), "{what}: {name} not shown as text");
        }
        let title: String = doc.select(&sel("title")).next().unwrap().text().collect();
        assert!(
            title.contains(review) && title.contains(design),
            "{what}: {title}"
        );
    };
    let html = std::fs::read_to_string(&out).unwrap();
    check(&html, "the file");
    // What the browser built of it (scripts run: the viewer's, and nothing else).
    let o = chromium(
        &out,
        &["--dump-dom", "--disable-gpu", "--virtual-time-budget=5000"],
    );
    check(&String::from_utf8_lossy(&o.stdout), "the browser's DOM");
}

#[test]
fn each_note_is_a_hotspot_of_the_3d_view_in_a_real_browser() {
    let dir = tempfile::tempdir().unwrap();
    let review = dir.path().join("r.toml");
    let hostile = "<img src=x onerror=alert(1)> \"quoted\" & more";
    std::fs::write(
        &review,
        format!(
            "[review]\nname = \"notes\"\n\n[[note]]\nid = \"n1\"\ntext = '{hostile}'\n\
             part = \"chain3.strut_1\"\nat_mm = [0.0, 0.0, 160.0]\n\n\
             [[note]]\nid = \"n2\"\ntext = \"resolved: radius raised\"\nstatus = \"resolved\"\n\
             point_mm = [400.0, 20.0, 90.0]\n"
        ),
    )
    .unwrap();
    let out = dir.path().join("r.html");
    let o = bin()
        .args(["--review", review.to_str().unwrap(), "report", "--out"])
        .arg(&out)
        .args(["--grid", "24x14", "--samples", "200", "--frames", "3"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // In the page: a static button per note inside the viewer, its text escaped.
    let text = std::fs::read_to_string(&out).unwrap();
    let doc = Html::parse_document(&text);
    let buttons: Vec<_> = doc
        .select(&sel("model-viewer#scene-3d button[slot^='hotspot-']"))
        .collect();
    assert_eq!(buttons.len(), 2);
    assert_eq!(buttons[0].value().attr("slot"), Some("hotspot-n1"));
    assert!(buttons[0].text().collect::<String>().ends_with(hostile));
    assert_eq!(doc.select(&sel("model-viewer img")).count(), 0);
    // The Notes section: each note's text, a render each.
    let notes = doc.select(&sel("section#notes")).next().unwrap();
    assert!(notes.text().collect::<String>().contains(hostile));
    assert_eq!(notes.select(&sel("article.note figure img")).count(), 2);
    assert_eq!(notes.select(&sel("img[onerror]")).count(), 0);
    // In the browser: the viewer shows both hotspots inside it, as text.
    let shots = tempfile::tempdir().unwrap();
    let v = cdp(&out, shots.path(), "hotspots");
    let spots = v["hotspots"].as_array().unwrap();
    assert_eq!(spots.len(), 2, "{v}");
    let (w, h) = (
        v["rect"]["width"].as_f64().unwrap(),
        v["rect"]["height"].as_f64().unwrap(),
    );
    for s in spots {
        assert_eq!(s["visible"], true, "model-viewer shows it: {s}");
        let (x, y) = (s["x"].as_f64().unwrap(), s["y"].as_f64().unwrap());
        assert!(
            x >= 0.0 && y >= 0.0 && x + s["width"].as_f64().unwrap() <= w + 1.0 && y <= h,
            "inside the viewer: {s}"
        );
        assert!(s["width"].as_f64().unwrap() > 10.0 && s["height"].as_f64().unwrap() > 5.0);
        assert_eq!(s["elements"], 1, "the number's span and nothing else: {s}");
    }
    assert!(spots[0]["text"].as_str().unwrap().ends_with(hostile));
    // The hotspot is drawn where it says: its border's orange shows in the screenshot.
    let img = png(&shots.path().join("hotspots.png"));
    let _ = img.save(std::env::temp_dir().join("fullcircle-hotspots.png"));
    let (x0, y0) = (
        spots[0]["x"].as_f64().unwrap() as u32,
        spots[0]["y"].as_f64().unwrap() as u32,
    );
    let (bw, bh) = (
        spots[0]["width"].as_f64().unwrap() as u32,
        spots[0]["height"].as_f64().unwrap() as u32,
    );
    let orange = (x0..(x0 + bw).min(img.width()))
        .flat_map(|x| (y0..(y0 + bh).min(img.height())).map(move |y| (x, y)))
        .filter(|&(x, y)| {
            let p = img.get_pixel(x, y).0;
            p[0] > 180 && (60..140).contains(&p[1]) && p[2] < 80
        })
        .count();
    assert!(
        orange > 20,
        "the open note's orange border: {orange} pixels"
    );
}
