//! The review report: it parses as HTML (scraper, an HTML5 parser), refers to nothing
//! outside itself, every embedded image decodes, its allocation table equals `allocate
//! --json` number for number, it renders in a real browser (Debian's
//! chromium-headless-shell) to a page taller than one screen; the animation has the frames
//! asked for, each a real render; bad output paths leave nothing behind.

use base64::Engine;
use scraper::{Html, Selector};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fullcircle"))
}

const GRID: &str = "24x14";

/// The report of the default design on a small grid, made once for the tests.
pub fn report() -> &'static (tempfile::TempDir, PathBuf, Value) {
    static R: OnceLock<(tempfile::TempDir, PathBuf, Value)> = OnceLock::new();
    R.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("review.html");
        let o = bin()
            .args(["report", "--out"])
            .arg(&out)
            .args([
                "--grid",
                GRID,
                "--samples",
                "300",
                "--frames",
                "6",
                "--json",
            ])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "report: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let json: Value = serde_json::from_slice(&o.stdout).unwrap();
        (dir, out, json)
    })
}

fn sel(s: &str) -> Selector {
    Selector::parse(s).unwrap()
}

#[test]
fn the_report_is_self_contained_html_with_decodable_images() {
    let (_, out, json) = report();
    let text = std::fs::read_to_string(out).unwrap();
    assert_eq!(json["bytes"].as_u64().unwrap() as usize, text.len());
    assert_eq!(
        json["sections"],
        serde_json::json!([
            "header",
            "design",
            "views",
            "sensitivity",
            "allocation",
            "tolerance-set",
            "tolerance-table"
        ])
    );
    let doc = Html::parse_document(&text);
    assert!(doc.errors.len() < 5, "parse errors: {:?}", doc.errors);
    // The sections, in order, each with a sentence on how to read it.
    let ids: Vec<String> = doc
        .select(&sel("section"))
        .map(|s| s.value().attr("id").unwrap_or("").to_string())
        .collect();
    assert_eq!(ids.len(), 7);
    for s in doc.select(&sel("section")) {
        assert!(
            s.select(&sel("p.how")).next().is_some(),
            "{:?}",
            s.value().attr("id")
        );
    }
    // Nothing external: no stylesheets or frames, every src a data: URI, and the only
    // scripts inline: the vendored 3D viewer exactly as vendored, and the line showing it.
    assert!(
        doc.select(&sel("link, iframe, object, embed"))
            .next()
            .is_none()
    );
    let scripts: Vec<_> = doc.select(&sel("script")).collect();
    assert_eq!(scripts.len(), 2, "the viewer and the line that shows it");
    assert!(scripts.iter().all(|s| s.value().attr("src").is_none()));
    assert!(
        scripts[0].text().collect::<String>() == fullcircle::report::viewer::MODEL_VIEWER_JS,
        "the first script is the vendored model-viewer, byte for byte"
    );
    assert_eq!(
        scripts[1].text().collect::<String>(),
        "document.getElementById(\"viewer\").hidden = false;"
    );
    for el in doc.select(&sel("[src]")) {
        let src = el.value().attr("src").unwrap();
        assert!(src.starts_with("data:"), "external src {src:.60}");
    }
    let links: Vec<_> = doc
        .select(&sel("[href]"))
        .filter_map(|e| e.value().attr("href"))
        .collect();
    assert!(links.is_empty(), "links: {links:?}");
    assert!(!text.contains("url(http") && !text.contains("@import"));
    // Every embedded image decodes: at least the three views, and the animation's frames.
    let mut pngs = 0;
    let mut gifs = 0;
    for img in doc.select(&sel("img")) {
        let src = img.value().attr("src").unwrap();
        let (mime, data) = src
            .strip_prefix("data:")
            .and_then(|s| s.split_once(";base64,"))
            .unwrap();
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(data)
            .unwrap();
        match mime {
            "image/png" => {
                let i = image::load_from_memory(&bytes).unwrap();
                assert_eq!((i.width(), i.height()), (960, 600));
                pngs += 1;
            }
            "image/gif" => {
                use image::AnimationDecoder;
                let frames = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(bytes))
                    .unwrap()
                    .into_frames()
                    .collect_frames()
                    .unwrap();
                assert_eq!(frames.len(), 6);
                gifs += 1;
            }
            other => panic!("an image of type {other}"),
        }
    }
    assert!(pngs >= 3, "{pngs} views");
    assert_eq!(gifs, 1);
    // Charts are inline SVG with labelled axes.
    let svgs = doc.select(&sel("svg")).count();
    assert!(svgs >= 8, "{svgs} charts");
    assert!(text.contains("µrad per µm or µrad") && text.contains("generation"));
}

/// The `data-value`s of column `col` of a table's rows (skipping the header).
fn column(doc: &Html, table: &str, col: usize) -> Vec<f64> {
    let rows = sel(&format!("#{table} tr"));
    doc.select(&rows)
        .skip(1)
        .filter_map(|tr| {
            let td = tr.select(&sel("td")).nth(col)?;
            td.value().attr("data-value")?.parse().ok()
        })
        .collect()
}

#[test]
fn the_allocation_table_equals_allocate_json() {
    let (_, out, _) = report();
    let doc = Html::parse_document(&std::fs::read_to_string(out).unwrap());
    let o = bin()
        .args(["allocate", "--grid", GRID, "--json"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let a: Value = serde_json::from_slice(&o.stdout).unwrap();
    let sigmas = |v: &Value| -> Vec<f64> {
        v["kinds"]
            .as_array()
            .unwrap()
            .iter()
            .map(|k| k["sigma"].as_f64().unwrap())
            .collect()
    };
    let (ga, opt) = (sigmas(&a), sigmas(&a["optimum"]));
    assert_eq!(ga.len(), 9);
    // Columns: kind, unit, σ GA, ±T GA, σ optimum, ±T optimum, ratio; the cost row last.
    let ga_col = column(&doc, "allocation-table", 2);
    let opt_col = column(&doc, "allocation-table", 4);
    assert_eq!(ga_col[..9], ga[..]);
    assert_eq!(opt_col[..9], opt[..]);
    let tol_ga = column(&doc, "allocation-table", 3);
    for k in 0..9 {
        assert_eq!(tol_ga[k], a["kinds"][k]["tolerance"].as_f64().unwrap());
    }
    // The cost row: GA cost, optimum cost, their ratio.
    let cost_row: Vec<f64> = doc
        .select(&sel("#allocation-table tr"))
        .next_back()
        .unwrap()
        .select(&sel("td[data-value]"))
        .map(|td| td.value().attr("data-value").unwrap().parse().unwrap())
        .collect();
    assert_eq!(cost_row[0], a["cost"].as_f64().unwrap());
    assert_eq!(cost_row[1], a["optimum"]["cost"].as_f64().unwrap());
    assert_eq!(cost_row[2], a["cost_ratio"].as_f64().unwrap());
    // The drawing table: ±T of the set under review — without one in the review, the
    // certified optimum on 71×41, as `contributions` and `montecarlo` take it — at Cp 1.
    let o = bin()
        .args(["allocate", "--method", "optimum", "--json"])
        .output()
        .unwrap();
    let full: Value = serde_json::from_slice(&o.stdout).unwrap();
    let drawing = column(&doc, "drawing-table", 2);
    for k in 0..9 {
        assert_eq!(drawing[k], full["kinds"][k]["tolerance"].as_f64().unwrap());
    }
}

#[test]
fn the_report_renders_in_a_real_browser_taller_than_one_screen() {
    let browser = super::common::browser();
    let (dir, out, _) = report();
    let shot = dir.path().join("shot.png");
    let profile = tempfile::tempdir().unwrap();
    let o = Command::new(&browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--hide-scrollbars",
            "--window-size=1280,9000",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!("file://{}", out.display()))
        .output()
        .unwrap();
    assert!(
        shot.exists(),
        "{browser} wrote no screenshot: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let img = image::open(&shot).unwrap().to_rgba8();
    // Keep a copy for people to look at.
    let _ = std::fs::copy(
        &shot,
        std::env::temp_dir().join("fullcircle-report-shot.png"),
    );
    let ink = |y0: u32, y1: u32| {
        (y0..y1.min(img.height()))
            .step_by(2)
            .flat_map(|y| (0..img.width()).step_by(4).map(move |x| (x, y)))
            .filter(|(x, y)| img.get_pixel(*x, *y).0[..3].iter().any(|c| *c < 200))
            .count()
    };
    assert!(ink(0, 800) > 500, "the first screen is blank");
    // Content goes on well past one screen (800 px).
    assert!(
        ink(2400, 9000) > 2000,
        "the page is no taller than a screen"
    );
}

#[test]
fn the_animation_has_the_frames_asked_for_each_a_real_render() {
    use image::AnimationDecoder;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("path.gif");
    let o = bin()
        .args(["--headless", "--animate"])
        .arg(&out)
        .args(["--frames", "8", "--size", "320x200", "--map", "phi"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let frames = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
        std::fs::File::open(&out).unwrap(),
    ))
    .unwrap()
    .into_frames()
    .collect_frames()
    .unwrap();
    assert_eq!(frames.len(), 8);
    let mut prev: Option<image::RgbaImage> = None;
    for (i, f) in frames.iter().enumerate() {
        let img = f.buffer();
        assert_eq!(img.dimensions(), (320, 200));
        // A real render: many colours (the ring, the mechanism, the legend), not a fill.
        let distinct: std::collections::HashSet<[u8; 3]> =
            img.pixels().map(|p| [p.0[0], p.0[1], p.0[2]]).collect();
        assert!(distinct.len() > 50, "frame {i}: {} colours", distinct.len());
        // The mechanism moves along the path: each frame differs from the one before.
        if let Some(p) = &prev {
            let changed = img.pixels().zip(p.pixels()).filter(|(a, b)| a != b).count();
            assert!(changed > 200, "frame {i} repeats the previous one");
        }
        prev = Some(img.clone());
    }
}

fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn bad_output_paths_give_one_line_and_leave_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-folder/review.html");
    let a_folder = dir.path().join("folder");
    std::fs::create_dir(&a_folder).unwrap();
    for args in [
        vec![
            "report".to_string(),
            "--out".into(),
            missing.display().to_string(),
        ],
        vec![
            "report".into(),
            "--out".into(),
            a_folder.display().to_string(),
            "--grid".into(),
            "6x4".into(),
            "--samples".into(),
            "20".into(),
            "--frames".into(),
            "2".into(),
        ],
        vec![
            "--headless".into(),
            "--animate".into(),
            dir.path().join("nope/a.gif").display().to_string(),
        ],
    ] {
        let o = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("--out") || err.contains("--animate"), "{err}");
    }
    let mut left = leftovers(dir.path());
    left.sort();
    assert_eq!(left, ["folder"]);
    assert!(leftovers(&a_folder).is_empty());
}

#[test]
fn the_app_exports_the_report_on_a_worker_while_the_ui_stays_live() {
    use fullcircle::app::task::Status;
    let dir = tempfile::tempdir().unwrap();
    let mut h = super::common::app_in(dir.path());
    // The save dialog offers review.html in the review's folder.
    super::common::export_from_menu(&mut h, "Review report…");
    assert!(
        matches!(h.state().state.tasks.report.status, Status::Running(_)),
        "{:?}",
        h.state().state.tasks.report.status
    );
    // Frames go on while it builds (a slider can move meanwhile).
    let t0 = std::time::Instant::now();
    let mut frames = 0;
    while h.state().state.tasks.report.running() {
        assert!(
            t0.elapsed() < std::time::Duration::from_secs(300),
            "the report never finished"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.state_mut().state.tick(0.0);
        h.step();
        frames += 1;
    }
    assert!(frames > 3, "the UI drew {frames} frames meanwhile");
    let out = dir.path().join("review.html");
    assert_eq!(h.state().state.tasks.report.status, Status::Done);
    assert_eq!(
        h.state().state.tasks.report.latest().unwrap().1,
        fullcircle::app::report::Written {
            path: out.display().to_string(),
            bytes: std::fs::metadata(&out).unwrap().len() as usize
        }
    );
    let doc = Html::parse_document(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(doc.select(&sel("section")).count(), 7);
    // File ▸ Export ▸ Workbook…: the same tables as a workbook, on the same worker.
    super::common::export_from_menu(&mut h, "Workbook…");
    let t0 = std::time::Instant::now();
    while h.state().state.tasks.report.running() {
        assert!(t0.elapsed() < std::time::Duration::from_secs(300));
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.state_mut().state.tick(0.0);
        h.step();
    }
    let x = dir.path().join("review.xlsx");
    assert!(
        h.state().state.tasks.report.status == Status::Done
            && h.state().state.tasks.report.latest().unwrap().1.path == x.display().to_string(),
        "{:?}",
        h.state().state.tasks.report.status
    );
    use calamine::Reader;
    let mut book: calamine::Xlsx<_> = calamine::open_workbook(&x).unwrap();
    assert!(book.sheet_names().iter().any(|n| n == "allocation"));
    let rows = book.worksheet_range("allocation").unwrap();
    let optimum = h.state().state.analysis.optimum.clone().unwrap().evaluation;
    for k in 0..9 {
        assert_eq!(rows[(k + 10, 0)].to_string(), "optimum");
        // The report's grid is the default 71×41, as the app's analysis.
        assert_eq!(rows[(k + 10, 3)], calamine::Data::Float(optimum.sigma[k]));
    }
}

#[test]
fn a_review_reports_its_own_set_cp_configurations_and_comparison_as_the_subcommands_do() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/variant-b.toml"),
        dir.path().join("b.toml"),
    )
    .unwrap();
    let review = dir.path().join("r.toml");
    std::fs::write(
        &review,
        "[review]\nname = \"minutes\"\ncp = 1.33\nmap = \"phi\"\n\n[tolerance]\n\
         dld12 = 1.2\ndg12 = 2.4\nc12_r = 4.5\nc12_t = 4.5\ndld3 = 1.2\ndg3 = 9.0\n\
         c3_r = 4.5\nc3_t = 9.0\nc3_z = 3.9\n\n[compare]\ndesign = \"b.toml\"\n\n\
         [correlation]\nwithin_kind = 0.6\n\n\
         [calibration]\nmeasurements = \"m.csv\"\nvalidate = \"h.csv\"\nprior = [10.0, 10.0]\n\n\
         [[configuration]]\nname = \"far\"\npose_mm = [560.0, 120.0, 150.0]\n",
    )
    .unwrap();
    // The built machine's measurements (a simulated machine with 0.3 µm of noise).
    let d = fullcircle::design::Design::default();
    let poses = fullcircle::calibration::default_poses(&d, 10, 6);
    let truth = fullcircle::calibration::random_body(5, 20.0);
    let mut m = fullcircle::calibration::measure(&d, &poses, &truth, 0.3, 1).unwrap();
    // Two mis-measured poses (1 mm), and held-out poses of the same machine.
    let planted = fullcircle::calibration::add_gross_errors(&mut m, 2, 1.0, 4);
    std::fs::write(
        dir.path().join("m.csv"),
        fullcircle::calibration::io::write_csv(&m),
    )
    .unwrap();
    let held = fullcircle::calibration::default_poses(&d, 5, 3);
    let h = fullcircle::calibration::measure(&d, &held, &truth, 0.3, 2).unwrap();
    std::fs::write(
        dir.path().join("h.csv"),
        fullcircle::calibration::io::write_csv(&h),
    )
    .unwrap();
    let out = dir.path().join("r.html");
    let r = review.to_str().unwrap();
    let o = bin()
        .args(["report", "--review", r, "--out"])
        .arg(&out)
        .args(["--grid", GRID, "--samples", "300", "--frames", "3"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let doc = Html::parse_document(&text);
    // Three views, the named configuration, the comparison; the inputs hashed.
    let pngs = doc
        .select(&sel("img"))
        .filter(|i| i.value().attr("src").unwrap().starts_with("data:image/png"))
        .count();
    assert_eq!(pngs, 5);
    assert!(text.contains("Configuration 'far'") && text.contains("design B 'variant B'"));
    assert!(text.contains("r.toml") && text.contains("b.toml") && text.contains("m.csv"));
    // Section 6 equals `contributions` and `montecarlo` for the same review.
    let json = |args: &[&str]| -> Value {
        let o = bin().args(args).output().unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let c = json(&["contributions", "--review", r, "--grid", GRID, "--json"]);
    let stacks = column(&doc, "stacks-table", 1);
    let rss = column(&doc, "stacks-table", 2);
    assert_eq!(
        stacks,
        [
            c["worst_case"]["alpha"].as_f64().unwrap(),
            c["worst_case"]["phi"].as_f64().unwrap()
        ]
    );
    assert_eq!(
        rss,
        [
            c["rss3"]["alpha"].as_f64().unwrap(),
            c["rss3"]["phi"].as_f64().unwrap()
        ]
    );
    let m = json(&["montecarlo", "--review", r, "--samples", "300", "--json"]);
    let mc = column(&doc, "montecarlo-table", 1);
    assert_eq!(mc[2], m["yield"]["worst"].as_f64().unwrap());
    // Under the review's correlation, stated, with the worst node's interval.
    assert_eq!(m["correlation"]["within_kind"], 0.6);
    assert_eq!(c["correlation"]["within_kind"], 0.6);
    assert!(text.contains("Correlation of the orientation sources: within kinds ρ = 0.6"));
    assert_eq!(mc[5], m["yield"]["worst_ci95"][0].as_f64().unwrap());
    assert_eq!(mc[6], m["yield"]["worst_ci95"][1].as_f64().unwrap());
    assert_eq!(mc[3], m["yield"]["mean"].as_f64().unwrap());
    assert_eq!(mc[4], m["yield"]["ppm_out"].as_f64().unwrap());
    // The drawing table: the review's ±T at its Cp, as `allocate --tolerances` reads it.
    let drawing = column(&doc, "drawing-table", 2);
    let t = [1.2, 2.4, 4.5, 4.5, 1.2, 9.0, 4.5, 9.0, 3.9];
    for k in 0..9 {
        assert!(
            (drawing[k] - t[k]).abs() < 1e-12,
            "{k}: {} vs {}",
            drawing[k],
            t[k]
        );
    }
    // Section 9 equals `calibrate --review` (the review's measurements).
    let cal = json(&["calibrate", "--review", r, "--json"]);
    let fig = column(&doc, "calibration-figures", 1);
    // The poses the outlier rule kept: the two gross errors set aside, listed as the
    // command lists them.
    assert_eq!(fig[0], 58.0);
    let rejected = cal["rejected"].as_array().unwrap();
    let mut rows: Vec<usize> = rejected
        .iter()
        .map(|r| r["row"].as_u64().unwrap() as usize - 1)
        .collect();
    rows.sort();
    assert_eq!(rows, planted);
    let residuals: Vec<f64> = rejected
        .iter()
        .map(|r| r["residual_um"].as_f64().unwrap())
        .collect();
    assert_eq!(column(&doc, "calibration-rejected", 2), residuals);
    // The review's prior and held-out poses, as the command applies them.
    assert_eq!(cal["prior"]["chosen_by"], "given");
    assert!(text.contains("10 µm, 10 µrad (given)"));
    let v = &cal["validation"];
    assert_eq!(
        column(&doc, "calibration-validation", 1),
        [
            v["poses"].as_f64().unwrap(),
            v["nominal"]["rms_um"].as_f64().unwrap(),
            v["nominal"]["max_um"].as_f64().unwrap(),
            v["calibrated"]["rms_um"].as_f64().unwrap(),
            v["calibrated"]["max_um"].as_f64().unwrap(),
            v["improvement"].as_f64().unwrap(),
        ]
    );
    assert!(v["improvement"].as_f64().unwrap() > 0.9, "{v}");
    assert_eq!(fig[1], cal["rank"].as_f64().unwrap());
    assert_eq!(fig[2], cal["condition"].as_f64().unwrap());
    assert_eq!(fig[3], cal["observability"]["o1"].as_f64().unwrap());
    assert_eq!(fig[8], cal["residual_um"]["rms"].as_f64().unwrap());
    let ids = column(&doc, "calibration-identified", 1);
    let values: Vec<f64> = cal["identified"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["value"].as_f64().unwrap())
        .collect();
    assert_eq!(ids, values);
    assert!(text.contains("<h2>9. Calibration of the built machine</h2>"));
    // The allocation table at the review's Cp, as `allocate --review` prints it.
    let a = json(&["allocate", "--review", r, "--grid", GRID, "--json"]);
    let tol_ga = column(&doc, "allocation-table", 3);
    for k in 0..9 {
        assert_eq!(tol_ga[k], a["kinds"][k]["tolerance"].as_f64().unwrap());
    }
}

#[test]
fn the_workbook_holds_every_table_with_the_subcommands_numbers() {
    use calamine::{Data, Reader, Xlsx};
    let dir = tempfile::tempdir().unwrap();
    // A review with a tolerance set and the built machine's measurements.
    let d = fullcircle::design::Design::default();
    let poses = fullcircle::calibration::default_poses(&d, 10, 6);
    let truth = fullcircle::calibration::random_body(5, 20.0);
    let m = fullcircle::calibration::measure(&d, &poses, &truth, 0.3, 1).unwrap();
    std::fs::write(
        dir.path().join("m.csv"),
        fullcircle::calibration::io::write_csv(&m),
    )
    .unwrap();
    let review = dir.path().join("r.toml");
    std::fs::write(
        &review,
        "[review]\nname = \"workbook\"\ncp = 1.33\n\n[tolerance]\n\
         dld12 = 1.2\ndg12 = 2.4\nc12_r = 4.5\nc12_t = 4.5\ndld3 = 1.2\ndg3 = 9.0\n\
         c3_r = 4.5\nc3_t = 9.0\nc3_z = 3.9\n\n[calibration]\nmeasurements = \"m.csv\"\n\n\
         [compare]\ndesign = \"b.toml\"\n\n[optimisation]\nvary = [\"chain12.active_length\"]\n\
         range_pct = 10.0\ngrid = \"36x21\"\nclearance_mm = 0.0\nseed = 3\nevaluations = 100\n\
         start_cost = 54.7\nbest_cost = 50.25\n",
    )
    .unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/variant-b.toml"),
        dir.path().join("b.toml"),
    )
    .unwrap();
    let r = review.to_str().unwrap();
    let x = dir.path().join("w.xlsx");
    // The workbook alone (no --out).
    let o = bin()
        .args(["report", "--review", r, "--xlsx"])
        .arg(&x)
        .args([
            "--grid",
            GRID,
            "--samples",
            "300",
            "--frames",
            "3",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(j.get("out").is_none());
    assert!(!dir.path().join("r.html").exists());
    let mut book: Xlsx<_> = calamine::open_workbook(&x).unwrap();
    let names = book.sheet_names().to_vec();
    assert_eq!(
        names,
        [
            "about",
            "design",
            "sensitivity",
            "allocation",
            "table4",
            "contributions",
            "montecarlo",
            "compare",
            "optimisation",
            "calibration"
        ]
    );
    assert_eq!(j["xlsx"]["sheets"], serde_json::json!(names));
    let sheet = |book: &mut Xlsx<std::io::BufReader<std::fs::File>>, name: &str| {
        book.worksheet_range(name).unwrap()
    };
    let f = |c: &Data| match c {
        Data::Float(v) => *v,
        Data::Int(v) => *v as f64,
        other => panic!("{other:?} is not a number"),
    };
    let s = |c: &Data| c.to_string();
    let json = |args: &[&str]| -> Value {
        let o = bin().args(args).output().unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        serde_json::from_slice(&o.stdout).unwrap()
    };
    // sensitivity: the 48 indices of `sensitivity --json` on the report's grid.
    let sens = json(&["sensitivity", "--grid", GRID, "--json"]);
    let rows = sheet(&mut book, "sensitivity");
    assert_eq!(s(&rows[(0, 0)]), "source");
    assert_eq!(rows.height(), 49);
    for (i, src) in sens["sources"].as_array().unwrap().iter().enumerate() {
        assert_eq!(s(&rows[(i + 1, 0)]), src["name"].as_str().unwrap());
        assert_eq!(f(&rows[(i + 1, 2)]), src["mu_alpha"].as_f64().unwrap());
        assert_eq!(f(&rows[(i + 1, 4)]), src["mu_r"].as_f64().unwrap());
    }
    // allocation: the GA's and the optimum's kinds of `allocate --review`.
    let a = json(&["allocate", "--review", r, "--grid", GRID, "--json"]);
    let rows = sheet(&mut book, "allocation");
    for i in 0..18 {
        let src = if i < 9 { &a } else { &a["optimum"] };
        let k = &src["kinds"][i % 9];
        assert_eq!(s(&rows[(i + 1, 1)]), k["name"].as_str().unwrap());
        assert_eq!(f(&rows[(i + 1, 3)]), k["sigma"].as_f64().unwrap());
        assert_eq!(f(&rows[(i + 1, 4)]), k["tolerance"].as_f64().unwrap());
        assert_eq!(f(&rows[(i + 1, 6)]), src["cost"].as_f64().unwrap());
    }
    // table4: `allocate --tolerances` of the article's set.
    let t4 = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/article-table4.toml");
    let t = json(&[
        "allocate",
        "--tolerances",
        t4.to_str().unwrap(),
        "--grid",
        GRID,
        "--json",
    ]);
    let rows = sheet(&mut book, "table4");
    for k in 0..9 {
        assert_eq!(
            f(&rows[(k + 1, 2)]),
            t["kinds"][k]["sigma"].as_f64().unwrap()
        );
        assert_eq!(f(&rows[(k + 1, 5)]), t["cost"].as_f64().unwrap());
    }
    // contributions and montecarlo of the review's set.
    let c = json(&["contributions", "--review", r, "--grid", GRID, "--json"]);
    let rows = sheet(&mut book, "contributions");
    for i in 1..rows.height() {
        let e = s(&rows[(i, 0)]);
        let kind = s(&rows[(i, 1)]);
        let share = c[&e]["shares"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == kind.as_str())
            .unwrap()["share"]
            .as_f64()
            .unwrap();
        assert_eq!(f(&rows[(i, 2)]), share, "{e} {kind}");
        assert_eq!(f(&rows[(i, 8)]), c["rss3"][&e].as_f64().unwrap());
    }
    let mc = json(&["montecarlo", "--review", r, "--samples", "300", "--json"]);
    let rows = sheet(&mut book, "montecarlo");
    let at = |q: &str| (1..rows.height()).find(|i| s(&rows[(*i, 0)]) == q).unwrap();
    assert_eq!(
        f(&rows[(at("max_sigma_alpha"), 3)]),
        mc["empirical"]["max_sigma_alpha"].as_f64().unwrap()
    );
    assert_eq!(
        f(&rows[(at("yield_worst"), 3)]),
        mc["yield"]["worst"].as_f64().unwrap()
    );
    assert_eq!(
        f(&rows[(at("ppm_out"), 3)]),
        mc["yield"]["ppm_out"].as_f64().unwrap()
    );
    // calibration: `calibrate --review`.
    let cal = json(&["calibrate", "--review", r, "--json"]);
    let rows = sheet(&mut book, "calibration");
    let find = |item: &str, name: &str| {
        (1..rows.height())
            .find(|i| s(&rows[(*i, 0)]) == item && s(&rows[(*i, 1)]) == name)
            .unwrap_or_else(|| panic!("{item} {name}"))
    };
    assert_eq!(
        f(&rows[(find("figure", "rank"), 2)]),
        cal["rank"].as_f64().unwrap()
    );
    assert_eq!(
        f(&rows[(find("figure", "residual_rms_um"), 2)]),
        cal["residual_um"]["rms"].as_f64().unwrap()
    );
    for id in cal["identified"].as_array().unwrap() {
        let i = find("identified", id["name"].as_str().unwrap());
        assert_eq!(f(&rows[(i, 2)]), id["value"].as_f64().unwrap());
    }
    // compare: each design's certified optimum, as `allocate --method optimum` prints it.
    let b = dir.path().join("b.toml");
    let ob = json(&[
        "allocate",
        "--method",
        "optimum",
        "--design",
        b.to_str().unwrap(),
        "--grid",
        GRID,
        "--json",
    ]);
    let rows = sheet(&mut book, "compare");
    for k in 0..9 {
        assert_eq!(s(&rows[(k + 1, 0)]), "A");
        assert_eq!(
            f(&rows[(k + 1, 4)]),
            a["optimum"]["kinds"][k]["sigma"].as_f64().unwrap()
        );
        assert_eq!(s(&rows[(k + 10, 0)]), "B");
        assert_eq!(
            f(&rows[(k + 10, 4)]),
            ob["kinds"][k]["sigma"].as_f64().unwrap()
        );
        assert_eq!(f(&rows[(k + 10, 5)]), ob["cost"].as_f64().unwrap());
    }
    // optimisation: the review's table.
    let rows = sheet(&mut book, "optimisation");
    let item = |q: &str| (1..rows.height()).find(|i| s(&rows[(*i, 0)]) == q).unwrap();
    assert_eq!(f(&rows[(item("best_cost"), 1)]), 50.25);
    assert_eq!(f(&rows[(item("seed"), 1)]), 3.0);
    // design: every dimension of the design file.
    let rows = sheet(&mut book, "design");
    let i = (1..rows.height())
        .find(|i| s(&rows[(*i, 0)]) == "chain12" && s(&rows[(*i, 1)]) == "strut_length")
        .unwrap();
    assert_eq!(f(&rows[(i, 2)]), d.chain12.strut_length);
    // A folder that does not exist, or a read-only one: one line, exit 1, no file left.
    let missing = dir.path().join("nope/w.xlsx");
    let o = bin()
        .args(["report", "--review", r, "--xlsx"])
        .arg(&missing)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("--xlsx") && err.contains("does not exist"),
        "{err}"
    );
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    let mut perm = std::fs::metadata(&ro).unwrap().permissions();
    use std::os::unix::fs::PermissionsExt;
    perm.set_mode(0o555);
    std::fs::set_permissions(&ro, perm).unwrap();
    // (root writes anywhere: only where the folder really is read-only.)
    if std::fs::write(ro.join("probe"), b"").is_err() {
        let o = bin()
            .args([
                "report",
                "--review",
                r,
                "--grid",
                GRID,
                "--samples",
                "300",
                "--frames",
                "3",
                "--xlsx",
            ])
            .arg(ro.join("w.xlsx"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1));
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert_eq!(std::fs::read_dir(&ro).unwrap().count(), 0);
    }
    // A folder no one may write into, whoever runs the test (/proc refuses new files even
    // to root): the write fails after the report was built, in one line, nothing left.
    let o = bin()
        .args([
            "report",
            "--review",
            r,
            "--grid",
            GRID,
            "--samples",
            "300",
            "--frames",
            "3",
        ])
        .args(["--xlsx", "/proc/fullcircle-workbook.xlsx"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("--xlsx '/proc/fullcircle-workbook.xlsx'"),
        "{err}"
    );
    assert!(!Path::new("/proc/fullcircle-workbook.xlsx").exists());
    let o = bin().args(["report", "--review", r]).output().unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("--xlsx"));
}

#[test]
fn a_report_of_the_sample_cad_design_names_and_hashes_every_mesh_file() {
    use sha2::Digest as _;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/sample-cad");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.html");
    let o = bin()
        .args(["report", "--design"])
        .arg(root.join("design.toml"))
        .arg("--out")
        .arg(&out)
        .args(["--grid", "12x8", "--samples", "100", "--frames", "2"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let doc = Html::parse_document(&std::fs::read_to_string(&out).unwrap());
    let rows: Vec<Vec<String>> = doc
        .select(&sel("table tr"))
        .map(|r| r.select(&sel("td")).map(|c| c.text().collect()).collect())
        .collect();
    for file in [
        "base.obj",
        "link1.obj",
        "strut12.obj",
        "platform.obj",
        "bracket.stl",
    ] {
        let bytes = std::fs::read(root.join(file)).unwrap();
        let hex: String = sha2::Sha256::digest(&bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        let row = rows
            .iter()
            .find(|r| r.first().is_some_and(|n| n.ends_with(file)))
            .unwrap_or_else(|| panic!("no inputs row for {file}"));
        assert_eq!(row[1], bytes.len().to_string(), "{file}");
        assert_eq!(row[2], hex, "{file}");
    }
}
