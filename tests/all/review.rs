//! Review files: round trips, relative paths, every malformed case named, and the command
//! line taking its defaults from a review.

use fullcircle::analysis::allocation::{self, ARTICLE_TABLE4_TOML};
use fullcircle::design::Design;
use fullcircle::render::camera::ViewPreset;
use fullcircle::review::{CameraSpec, DesignSource, NamedConfiguration, Place, Review, View};
use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fullcircle"))
}

fn json(args: &[&str]) -> Value {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn table4() -> [f64; 9] {
    allocation::parse_tolerances(ARTICLE_TABLE4_TOML, "table 4").unwrap()
}

fn other_design() -> Design {
    let mut d = Design {
        name: "longer links".into(),
        ..Design::default()
    };
    d.chain12.active_length = 335.0;
    d
}

#[test]
fn a_review_round_trips_through_its_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("designs")).unwrap();
    std::fs::write(
        dir.path().join("designs/v3.toml"),
        other_design().to_toml_string(),
    )
    .unwrap();
    // The built machine's measurements ([calibration]): a CSV beside the review.
    let d = fullcircle::design::Design::default();
    let poses = fullcircle::calibration::default_poses(&d, 3, 2);
    let m = fullcircle::calibration::measure(&d, &poses, &[1.0; 60], 0.0, 0).unwrap();
    let csv = dir.path().join("machine 7.csv");
    std::fs::write(&csv, fullcircle::calibration::io::write_csv(&m)).unwrap();
    let calibration = fullcircle::review::ReviewCalibration::read(
        &csv,
        Default::default(),
        fullcircle::calibration::Settings {
            register: true,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    // A read review holds its paths absolute; it writes them relative to its file.
    let v3 = dir.path().join("designs/v3.toml").display().to_string();
    let reviews = [
        Review {
            name: "bracket review".into(),
            design: DesignSource::File {
                path: v3.clone(),
                design: other_design(),
            },
            sigma: Some(table4()),
            map: Some(fullcircle::field::FieldKind::parse("source:dld3").unwrap()),
            view: Some(View::Preset(ViewPreset::Top)),
            section: Some(fullcircle::review::Section {
                psi_deg: -12.5,
                offset_mm: 35.25,
            }),
            configurations: vec![
                NamedConfiguration {
                    name: "far corner".into(),
                    place: Place::Angles([95.0, 325.0, 65.0]),
                },
                NamedConfiguration {
                    name: "inner \"low\" node".into(),
                    place: Place::Pose([300.0, 20.0, 10.0]),
                },
            ],
            current: Some("far corner".into()),
            cp: Some(1.33),
            distribution: {
                let mut d = [None; 9];
                d[0] = Some(fullcircle::analysis::distributions::Distribution::Uniform);
                d
            },
            shift: {
                let mut s = [0.0; 9];
                s[4] = 0.25;
                s
            },
            parts: Default::default(),
            tolerance: None,
            compare: Some(fullcircle::review::Compare {
                design: DesignSource::File {
                    path: v3.clone(),
                    design: other_design(),
                },
                ghost: false,
                ratio: false,
            }),
            optimisation: Some(fullcircle::review::Optimisation {
                vary: vec![
                    "chain12.active_length".into(),
                    "platform.joint_spacing".into(),
                ],
                range_pct: 12.5,
                grid: "36x21".into(),
                clearance_mm: 1.5,
                seed: 7,
                evaluations: 640,
                start_cost: 54.7,
                best_cost: 20.25,
            }),
            calibration: Some(calibration),
            correlation: fullcircle::analysis::correlation::Correlation {
                within_kind: 0.6,
                pairs: vec![fullcircle::analysis::correlation::Pair {
                    a: 0,
                    b: 10,
                    rho: 0.3,
                }],
            },
            assembly: Some(fullcircle::assembly::ReviewAssembly {
                struts: None,
                machines: Some(3),
                objective: Some(fullcircle::assembly::Objective::Max),
                batch: Some(48),
                spares: Some(0.25),
                u_um: Some(0.05),
            }),
            notes: Vec::new(),
        },
        Review {
            name: "inline".into(),
            design: DesignSource::Inline(other_design()),
            sigma: None,
            map: None,
            view: Some(View::Camera(CameraSpec {
                yaw_deg: -33.25,
                pitch_deg: 41.0,
                distance_mm: 2345.5,
                target_mm: [1.0, -2.5, 100.125],
            })),
            configurations: Vec::new(),
            current: None,
            ..Review::default()
        },
        Review::default(),
    ];
    for r in reviews {
        let path = dir.path().join("r.toml");
        r.write(&path).unwrap();
        let back = Review::read(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(back, r, "{text}");
        assert!(!text.contains(&dir.path().display().to_string()), "{text}");
    }
}

#[test]
fn relative_paths_are_taken_from_the_review_folder() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("reviews/2026");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(dir.path().join("d.toml"), other_design().to_toml_string()).unwrap();
    std::fs::write(sub.join("r.toml"), "[review]\ndesign = \"../../d.toml\"\n").unwrap();
    // Read from elsewhere: the working directory plays no part.
    let r = Review::read(&sub.join("r.toml")).unwrap();
    assert_eq!(r.design.design(), other_design());
    // The command line likewise, run from another folder.
    let v = {
        let out = bin()
            .current_dir(std::env::temp_dir())
            .args([
                "allocate",
                "--method",
                "optimum",
                "--grid",
                "21x11",
                "--json",
                "--review",
                sub.join("r.toml").to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<Value>(&out.stdout).unwrap()
    };
    let d = dir.path().join("d.toml");
    let w = json(&[
        "allocate",
        "--method",
        "optimum",
        "--grid",
        "21x11",
        "--json",
        "--design",
        d.to_str().unwrap(),
    ]);
    assert_eq!(v["cost"], w["cost"]);
}

#[test]
fn every_malformed_review_is_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("d.toml"), "").unwrap();
    let cases: &[(&str, &[&str])] = &[
        ("[review]\nfoo = 1\n", &["foo"]),
        ("[bogus]\nx = 1\n", &["bogus"]),
        (
            "[review]\ndesign = \"d.toml\"\n[design]\nname = \"x\"\n",
            &["review.design", "not both"],
        ),
        (
            "[review]\ndesign = \"missing.toml\"\n",
            &["review.design", "missing.toml"],
        ),
        (
            "[design.chain12]\nactive_length = -3.0\n",
            &["design", "chain12.active_length"],
        ),
        ("[design]\nwidth = 3.0\n", &["width"]),
        (
            "[review]\nview = \"iso\"\n[camera]\nyaw_deg = 0.0\npitch_deg = 0.0\ndistance_mm = 1.0\ntarget_mm = [0.0, 0.0, 0.0]\n",
            &["review.view", "not both"],
        ),
        ("[review]\nview = \"under\"\n", &["review.view", "under"]),
        (
            "[camera]\nyaw_deg = 0.0\npitch_deg = 0.0\ndistance_mm = -1.0\ntarget_mm = [0.0, 0.0, 0.0]\n",
            &["camera"],
        ),
        ("[review]\nmap = \"beta\"\n", &["review.map", "beta"]),
        (
            "[[configuration]]\nname = \"a\"\nangles_deg = [95.0, 325.0, 65.0]\npose_mm = [500.0, 0.0, 100.0]\n",
            &["configuration[1] 'a'", "not both"],
        ),
        (
            "[[configuration]]\nname = \"a\"\n",
            &["configuration[1] 'a'", "angles_deg or pose_mm"],
        ),
        (
            "[[configuration]]\nname = \"far\"\npose_mm = [2000.0, 0.0, 100.0]\n",
            &["configuration[1] 'far'", "unreachable"],
        ),
        (
            "[[configuration]]\nname = \"a\"\nangles_deg = [95.0, 325.0, 65.0]\n[[configuration]]\nname = \"a\"\npose_mm = [500.0, 0.0, 100.0]\n",
            &["configuration[2] 'a'"],
        ),
        (
            "[review]\ncurrent = \"nowhere\"\n",
            &["review.current", "nowhere"],
        ),
        ("[sigma]\ndld12 = 1.0\n", &["tolerance set", "dg12"]),
        ("[sigma]\n[tolerance]\n", &["tolerance set", "not both"]),
        ("[review\n", &["line 1"]),
    ];
    for (text, needles) in cases {
        let e = Review::parse(text, "r.toml", dir.path())
            .unwrap_err()
            .to_string();
        assert_eq!(e.lines().count(), 1, "{e}");
        for n in *needles {
            assert!(e.contains(n), "{text:?}: '{n}' not in: {e}");
        }
        // The command line says the same on one line and exits 1.
        let p = dir.path().join("bad.toml");
        std::fs::write(&p, text).unwrap();
        let out = bin()
            .args(["ik", "--pose", "500,0,100", "--review", p.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{text:?}");
        assert!(out.stdout.is_empty());
        assert!(
            err.starts_with("error: --review: ") && err.contains(needles[0]),
            "{err}"
        );
    }
}

fn write_review(dir: &Path, text: &str) -> String {
    let p = dir.join("review.toml");
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn montecarlo_uses_the_reviews_tolerance_set() {
    let dir = tempfile::tempdir().unwrap();
    let r = write_review(dir.path(), ARTICLE_TABLE4_TOML);
    let args = ["montecarlo", "--samples", "50", "--grid", "5x3", "--json"];
    let v = json(&[&args[..], &["--review", &r]].concat());
    assert_eq!(v["tolerances"], "the review's tolerance set");
    let t = table4();
    for (k, name) in fullcircle::error_model::sources::KINDS.iter().enumerate() {
        assert_eq!(v["sigma"][name].as_f64().unwrap(), t[k]);
    }
    // The same numbers as the set given by flag; an explicit flag wins over the review.
    let w = json(&[&args[..], &["--tolerances", "assets/article-table4.toml"]].concat());
    assert_eq!(v["empirical"], w["empirical"]);
    let opt = json(&args);
    let x = json(
        &[
            &args[..],
            &["--review", &r, "--tolerances", "assets/article-table4.toml"],
        ]
        .concat(),
    );
    assert_eq!(x["tolerances"], "assets/article-table4.toml");
    assert_ne!(v["empirical"], opt["empirical"]);
}

#[test]
fn allocate_uses_the_reviews_design() {
    let dir = tempfile::tempdir().unwrap();
    let d = other_design();
    let text = format!(
        "[design]\n{}",
        d.to_toml_string()
            .lines()
            .map(|l| if l.starts_with('[') {
                l.replacen('[', "[design.", 1)
            } else {
                l.to_string()
            })
            .collect::<Vec<_>>()
            .join("\n")
    );
    let r = write_review(dir.path(), &text);
    let dp = dir.path().join("d.toml");
    std::fs::write(&dp, d.to_toml_string()).unwrap();
    let args = [
        "allocate", "--method", "optimum", "--grid", "21x11", "--json",
    ];
    let by_review = json(&[&args[..], &["--review", &r]].concat());
    let by_design = json(&[&args[..], &["--design", dp.to_str().unwrap()]].concat());
    let default = json(&args);
    assert_eq!(by_review["cost"], by_design["cost"]);
    assert_ne!(by_review["cost"], default["cost"]);
    // allocate evaluates a set only when --tolerances is given: the review's set is ignored.
    let with_set = write_review(dir.path(), &format!("{text}\n{ARTICLE_TABLE4_TOML}"));
    let v = json(&[&args[..], &["--review", &with_set]].concat());
    assert_eq!(v["method"], "optimum");
    // An explicit --design wins.
    let w = json(
        &[
            &args[..],
            &["--review", &r, "--design", "assets/default-design.toml"],
        ]
        .concat(),
    );
    assert_eq!(w["cost"], default["cost"]);
}
