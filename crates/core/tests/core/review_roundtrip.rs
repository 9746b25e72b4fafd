//! Reviews round-trip (docs/cli.md "Reading files"): a review read from its file, saved
//! with `Review::save_to` — beside it, or into another folder — and read back is the same
//! document, for generated reviews that use every table: names with quotes, newlines and
//! non-ASCII, bookmarks of both kinds, the view, `[tolerance]` with `cp` or `[sigma]`,
//! distributions with a parts file, shifts, correlation, compare with its optimisation
//! record, calibration with columns, units and held-out measurements, `[meshes]` in
//! designs A and B (files and inline) with units and placements, `[assembly]` with its
//! struts file, and `[[note]]`s of every anchor kind with hostile text.

use fullcircle_core::analysis::distributions::Distribution;
use fullcircle_core::calibration;
use fullcircle_core::design::Design;
use fullcircle_core::error_model::sources::KINDS;
use fullcircle_core::review::{
    CalibrationFile, CameraSpec, CompareFile, ConfigurationFile, Header, Optimisation, Review,
    ReviewFile,
};
use proptest::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// How the generated review's measurements are written.
#[derive(Debug, Clone, Copy)]
enum Measurements {
    None,
    /// The contract's header, `u_um` or `u_mm`.
    Standard {
        u_mm: bool,
    },
    /// An instrument's export in metres, `;` and decimal commas, a mapped σ column in mm.
    Foreign,
}

#[derive(Debug, Clone)]
struct Spec {
    name: String,
    design_file: bool,
    /// `[tolerance]` with this cp, else `[sigma]`.
    tolerance_cp: Option<f64>,
    sigma: [f64; 9],
    distribution: Vec<(usize, usize)>,
    parts_kind: Option<usize>,
    shift: Vec<(usize, f64)>,
    bookmarks: Vec<(bool, f64, f64, f64)>,
    camera: Option<(f64, f64, f64)>,
    within_kind: f64,
    compare: Option<bool>,
    optimisation: bool,
    measurements: Measurements,
    validate: bool,
    prior: u8,
    /// `[meshes]` in designs A and B: the table's unit, a part's unit and rotation.
    meshes: Option<(u8, u8, [f64; 3])>,
    /// `[assembly]`: a struts file (in a folder of its own), machines, objective (max?),
    /// batch, spares, u_um — each key present or not.
    assembly: Option<Assembly>,
    /// `[[note]]`s: text, anchor kind (0 part, 1 point, 2 node), resolved?, a view preset?,
    /// about the first bookmark?
    notes: Vec<(String, u8, bool, bool, bool)>,
}

type Assembly = (
    bool,
    Option<u64>,
    Option<bool>,
    Option<u64>,
    Option<f64>,
    Option<f64>,
);

fn spec() -> impl Strategy<Value = Spec> {
    (
        (
            "[a-zA-Z0-9 \"'\\\\\n\té中😀#=\\[\\]-]{1,24}",
            any::<bool>(),
            prop::option::of(0.5f64..2.0),
            prop::array::uniform9(0.01f64..6.0),
            prop::collection::vec((0usize..9, 0usize..4), 0..3),
            prop::option::of(0usize..9),
            prop::collection::vec((0usize..9, -1.0f64..1.0), 0..3),
        ),
        (
            prop::collection::vec(
                (
                    any::<bool>(),
                    0.0f64..360.0,
                    420.0f64..540.0,
                    60.0f64..140.0,
                ),
                0..4,
            ),
            prop::option::of((-180.0f64..180.0, -80.0f64..80.0, 500.0f64..3000.0)),
            -0.3f64..0.9,
            prop::option::of(any::<bool>()),
            any::<bool>(),
            prop_oneof![
                Just(Measurements::None),
                any::<bool>().prop_map(|u_mm| Measurements::Standard { u_mm }),
                Just(Measurements::Foreign),
            ],
            any::<bool>(),
            0u8..3,
            prop::option::of((0u8..4, 0u8..4, prop::array::uniform3(-180.0f64..180.0))),
        ),
        prop::collection::vec(
            (
                "[a-zA-Z0-9 \"'<>&\\\n\té中😀#=\\[\\]-]{0,40}",
                0u8..3,
                any::<bool>(),
                any::<bool>(),
                any::<bool>(),
            ),
            0..4,
        ),
        prop::option::of((
            any::<bool>(),
            prop::option::of(1u64..3),
            prop::option::of(any::<bool>()),
            prop::option::of(6u64..100),
            prop::option::of(0.0f64..0.5),
            prop::option::of(0.0f64..5.0),
        )),
    )
        .prop_map(
            |(
                (name, design_file, tolerance_cp, sigma, distribution, parts_kind, shift),
                (
                    bookmarks,
                    camera,
                    within_kind,
                    compare,
                    optimisation,
                    measurements,
                    validate,
                    prior,
                    meshes,
                ),
                notes,
                assembly,
            )| Spec {
                name,
                design_file,
                tolerance_cp,
                sigma,
                distribution,
                parts_kind,
                shift,
                bookmarks,
                camera,
                within_kind,
                compare,
                optimisation,
                measurements,
                validate,
                prior,
                meshes,
                assembly,
                notes,
            },
        )
}

/// `d` with the spec's `[meshes]` (the file named as `file`, relative to where the design
/// is written).
fn with_meshes(mut d: Design, s: &Spec, file: &str) -> Design {
    use fullcircle_core::clearance::Solid;
    use fullcircle_core::mesh::spec::{MeshEntry, Unit};
    let Some((table_unit, unit, rotate_deg)) = s.meshes else {
        return d;
    };
    let unit_of = |k: u8| [None, Some(Unit::Mm), Some(Unit::M), Some(Unit::In)][k as usize];
    d.meshes.unit = unit_of(table_unit);
    d.meshes.parts.insert(
        Solid::Strut(0, 0),
        MeshEntry {
            file: file.into(),
            ..MeshEntry::default()
        },
    );
    d.meshes.parts.insert(
        Solid::Bracket,
        MeshEntry {
            file: file.into(),
            unit: unit_of(unit),
            rotate_deg,
            translate_mm: [1.5, -2.0, 0.25],
        },
    );
    d
}

fn other_design() -> Design {
    let mut d = Design {
        name: "longer \"links\"".into(),
        ..Design::default()
    };
    d.chain12.active_length = 330.0;
    d
}

/// Measurements of the nominal machine, as `kind` writes them.
fn measurements_text(d: &Design, kind: Measurements, seed: u64) -> String {
    let poses = calibration::default_poses(d, 3, 2);
    let m = calibration::measure(d, &poses, &[0.0; calibration::N_PARAMS], 0.0, seed).unwrap();
    let mut out = String::new();
    match kind {
        Measurements::Standard { u_mm } => {
            out.push_str(&format!(
                "\u{feff}# exported\n{},{},note\n",
                calibration::io::HEADER,
                if u_mm { "u_mm" } else { "u_um" }
            ));
            for (i, r) in m.iter().enumerate() {
                let d = r.motors.map(f64::to_degrees);
                let u = if u_mm { "0.0015" } else { "1.5" };
                out.push_str(&format!(
                    "{:?},{:?},{:?},{:?},{:?},{:?},{u},\"pose {i}, checked\"\n",
                    d[0], d[1], d[2], r.p_mm[0], r.p_mm[1], r.p_mm[2]
                ));
            }
        }
        Measurements::Foreign => {
            out.push_str("Point;J1;J2;J3;X [m];Y [m];Z [m];sigma\r\n");
            for (i, r) in m.iter().enumerate() {
                let d = r.motors.map(f64::to_degrees);
                let c = |v: f64| format!("{v:?}").replace('.', ",");
                out.push_str(&format!(
                    "P{i};{};{};{};{};{};{};0,002\r\n",
                    c(d[0]),
                    c(d[1]),
                    c(d[2]),
                    c(r.p_mm[0] / 1000.0),
                    c(r.p_mm[1] / 1000.0),
                    c(r.p_mm[2] / 1000.0)
                ));
            }
            out.push_str(";;;;;;;\r\n");
        }
        Measurements::None => {}
    }
    out
}

/// Writes the files the spec refers to under `dir` and the review file; its path.
fn write_review(dir: &Path, s: &Spec) -> std::path::PathBuf {
    let design = Design::default();
    std::fs::create_dir_all(dir.join("designs")).unwrap();
    std::fs::create_dir_all(dir.join("data/raw")).unwrap();
    let mut header = Header {
        name: Some(s.name.clone()),
        cp: s.tolerance_cp,
        ..Header::default()
    };
    std::fs::create_dir_all(dir.join("cad")).unwrap();
    std::fs::write(
        dir.join("cad/part.stl"),
        "solid p\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid p\n",
    )
    .unwrap();
    if s.design_file {
        let a = with_meshes(design.clone(), s, "../cad/part.stl");
        std::fs::write(dir.join("designs/a.toml"), a.to_toml_string()).unwrap();
        header.design = Some("designs/a.toml".into());
    }
    let kinds = |f: &dyn Fn(usize) -> f64| -> BTreeMap<String, f64> {
        (0..9).map(|k| (KINDS[k].to_string(), f(k))).collect()
    };
    let mut file = ReviewFile {
        design: (!s.design_file).then(|| with_meshes(design.clone(), s, "cad/part.stl")),
        ..ReviewFile::default()
    };
    match s.tolerance_cp {
        Some(_) => file.tolerance = Some(kinds(&|k| 3.0 * s.sigma[k])),
        None => file.sigma = Some(kinds(&|k| s.sigma[k])),
    }
    use fullcircle_core::analysis::distributions::DistributionEntry;
    let mut dist: BTreeMap<String, DistributionEntry> = s
        .distribution
        .iter()
        .map(|(k, d)| {
            (
                KINDS[*k].to_string(),
                DistributionEntry::Name(Distribution::ALL[*d].name().to_string()),
            )
        })
        .collect();
    if let Some(k) = s.parts_kind {
        std::fs::write(
            dir.join("data/parts.csv"),
            "# batch\r\nid;deviation\r\nA;-0,5\r\nB;1,25\r\nC;0,75\r\n",
        )
        .unwrap();
        dist.insert(
            KINDS[k].to_string(),
            DistributionEntry::File {
                file: "data/parts.csv".into(),
            },
        );
    }
    file.distribution = (!dist.is_empty()).then_some(dist);
    // A kind drawn from measured parts carries its own mean: no shift there.
    let shift: BTreeMap<String, f64> = (s.shift.iter())
        .filter(|(k, _)| Some(*k) != s.parts_kind)
        .map(|(k, v)| (KINDS[*k].to_string(), *v))
        .collect();
    file.shift = (!shift.is_empty()).then_some(shift);
    for (i, (angles, theta, rho, z)) in s.bookmarks.iter().enumerate() {
        let (x, y) = (
            rho * theta.to_radians().cos(),
            rho * theta.to_radians().sin(),
        );
        let place = fullcircle_core::review::Place::Pose([x, y, *z]);
        let c = fullcircle_core::review::NamedConfiguration {
            name: format!("bookmark \"{i}\" ✓"),
            place,
        };
        let config = c.solve(&design).unwrap();
        file.configuration.push(ConfigurationFile {
            name: c.name.clone(),
            angles_deg: angles.then(|| config.motors().0.map(f64::to_degrees)),
            pose_mm: (!angles).then_some([x, y, *z]),
        });
    }
    header.current = file.configuration.first().map(|c| c.name.clone());
    if let Some((yaw, pitch, distance)) = s.camera {
        file.camera = Some(CameraSpec {
            yaw_deg: yaw,
            pitch_deg: pitch,
            distance_mm: distance,
            target_mm: [0.0, 0.0, 100.0],
        });
    } else {
        header.view = Some("top".into());
    }
    header.map = Some("phi".into());
    // A section cut when the view is a camera, its numbers drawn from the camera's.
    header.section = s
        .camera
        .map(|(yaw, pitch, _)| fullcircle_core::review::Section {
            psi_deg: 1.7 * yaw,
            offset_mm: pitch / 3.0,
        });
    file.correlation = Some(fullcircle_core::analysis::correlation::CorrelationTable {
        within_kind: Some(s.within_kind),
        pairs: Some(vec![fullcircle_core::analysis::correlation::PairTable {
            a: "c1_t".into(),
            b: "dld2".into(),
            rho: 0.1,
        }]),
    });
    if let Some(b_file) = s.compare {
        let design = if b_file {
            let b = with_meshes(other_design(), s, "../cad/part.stl");
            std::fs::write(dir.join("designs/b.toml"), b.to_toml_string()).unwrap();
            toml::Value::String("designs/b.toml".into())
        } else {
            toml::Value::try_from(with_meshes(other_design(), s, "cad/part.stl")).unwrap()
        };
        file.compare = Some(CompareFile {
            design: Some(design),
            ghost: Some(true),
            ratio: Some(false),
        });
        if s.optimisation {
            file.optimisation = Some(Optimisation {
                vary: vec!["chain12.active_length".into()],
                range_pct: 5.0,
                grid: "36x21".into(),
                clearance_mm: 0.0,
                seed: 7,
                evaluations: 120,
                start_cost: 10.5,
                best_cost: 9.25,
            });
        }
    }
    if !matches!(s.measurements, Measurements::None) {
        std::fs::write(
            dir.join("data/raw/m.csv"),
            measurements_text(&design, s.measurements, 1),
        )
        .unwrap();
        if s.validate {
            std::fs::write(
                dir.join("data/held.csv"),
                measurements_text(&design, Measurements::Standard { u_mm: false }, 2),
            )
            .unwrap();
        }
        let foreign = matches!(s.measurements, Measurements::Foreign);
        file.calibration = Some(CalibrationFile {
            measurements: "data/raw/m.csv".into(),
            register: Some(true),
            columns: foreign.then(|| {
                [
                    ("phi1", "J1"),
                    ("phi2", "J2"),
                    ("phi3", "J3"),
                    ("x", "X [m]"),
                    ("y", "Y [m]"),
                    ("z", "Z [m]"),
                    ("u", "sigma"),
                    ("id", "Point"),
                ]
                .iter()
                .map(|(a, b)| (a.to_string(), b.to_string()))
                .collect()
            }),
            length_unit: foreign.then(|| "m".into()),
            angle_unit: None,
            u_unit: foreign.then(|| "mm".into()),
            robust: Some(false),
            prior: match s.prior {
                0 => None,
                1 => Some(toml::Value::String("auto".into())),
                _ => Some(toml::Value::Array(vec![
                    toml::Value::Float(12.5),
                    toml::Value::Float(7.0),
                ])),
            },
            validate: s.validate.then(|| "data/held.csv".into()),
        });
    }
    if let Some((struts, machines, objective, batch, spares, u_um)) = s.assembly {
        if struts {
            std::fs::create_dir_all(dir.join("data/struts")).unwrap();
            let mut text = "id,chain,deviation_um\n".to_string();
            for i in 0..8 {
                text.push_str(&format!("\"s, {i}\",12,{}\n", 0.25 * i as f64 - 1.0));
            }
            for i in 0..4 {
                text.push_str(&format!("t{i},3,{}\n", 0.5 * i as f64));
            }
            std::fs::write(dir.join("data/struts/batch 1.csv"), text).unwrap();
        }
        file.assembly = Some(fullcircle_core::assembly::AssemblyFile {
            struts: struts.then(|| "data/struts/batch 1.csv".into()),
            machines,
            objective: objective.map(|m| if m { "max" } else { "rss" }.into()),
            batch,
            spares,
            u_um,
        });
    }
    for (i, (text, anchor, resolved, preset, about)) in s.notes.iter().enumerate() {
        let parts = fullcircle_core::clearance::Solid::ALL;
        file.note.push(fullcircle_core::notes::NoteFile {
            id: format!("n-{i}.{}", text.len()),
            text: text.clone(),
            author: format!("reviewer {i}"),
            status: if *resolved { "resolved" } else { "open" }.into(),
            created: format!("2026-12-{:02}T15:04:05Z", 10 + i),
            part: (*anchor == 0).then(|| parts[i * 7 % parts.len()].id()),
            at_mm: (*anchor == 0).then_some([0.5 * i as f64, -1.25, 160.0]),
            point_mm: (*anchor == 1).then_some([400.0, 20.0 + i as f64, 90.0]),
            node: (*anchor == 2).then_some([650.0, 200.0 - 10.0 * i as f64]),
            configuration: about
                .then(|| file.configuration.first().map(|c| c.name.clone()))
                .flatten(),
            view: preset.then(|| toml::Value::String("side".into())),
        });
    }
    file.review = Some(header);
    let path = dir.join("review.toml");
    std::fs::write(&path, file.to_toml().unwrap()).unwrap();
    path
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn a_saved_review_reads_back_as_the_same_document_wherever_it_is_saved(s in spec()) {
        let root = tempfile::tempdir().unwrap();
        let a = root.path().join("project");
        let path = write_review(&a, &s);
        let first = Review::read(&path).unwrap_or_else(|e| panic!("{e}\n{}", std::fs::read_to_string(&path).unwrap()));
        if let Some(cp) = s.tolerance_cp {
            // [tolerance] with cp keeps its meaning: σ = T/(3·cp), and another Cp reads anew.
            prop_assert!(first.tolerance.is_some());
            // T = 3·σ₁ was written: σ = T/(3·cp) at the review's cp, σ₁ at Cp 1.
            let at1 = first.sigma_at_cp(1.0).unwrap();
            prop_assert!((at1[0] - s.sigma[0]).abs() <= 1e-12 * s.sigma[0]);
            let sigma = first.sigma.unwrap();
            prop_assert!((sigma[0] - s.sigma[0] / cp).abs() <= 1e-12 * sigma[0]);
        }
        prop_assert_eq!(first.notes.len(), s.notes.len());
        if let Some((struts, ..)) = s.assembly {
            // The struts were read, with their quoted ids.
            let a = first.assembly.as_ref().unwrap();
            prop_assert_eq!(a.struts.as_ref().map(|f| f.struts.len()), struts.then_some(12));
            if struts {
                prop_assert_eq!(&a.struts.as_ref().unwrap().struts[1].id, "s, 1");
            }
        }
        if s.meshes.is_some() {
            // The meshes were read (designs A and B, files and inline).
            prop_assert!(first.design.as_design().meshes.loaded.is_some());
            if let Some(c) = &first.compare {
                prop_assert!(c.design.as_design().meshes.loaded.is_some());
            }
        }
        // Beside it, in a folder below, and in another folder altogether.
        for target in [
            a.join("copy.toml"),
            a.join("minutes/2026/r.toml"),
            root.path().join("elsewhere/deep/r.toml"),
        ] {
            std::fs::create_dir_all(target.parent().unwrap()).unwrap();
            first.save_to(&target).unwrap();
            let text = std::fs::read_to_string(&target).unwrap();
            let back = Review::read(&target).unwrap_or_else(|e| panic!("{e}\n{text}"));
            prop_assert_eq!(&back, &first, "{}", text);
            // Written relative to where it is (the tree can move as a whole).
            prop_assert!(!text.contains(&root.path().display().to_string()), "{}", text);
        }
    }
}

#[test]
fn an_unknown_key_is_refused_in_a_distribution_entry() {
    // On 7656c81 `{ file = …, mean = 1 }` read as the file alone, the key dropped.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("p.csv"), "deviation\n1\n2\n").unwrap();
    let sigma = (0..9)
        .map(|k| format!("{} = 1.0\n", KINDS[k]))
        .collect::<String>();
    let text = format!(
        "[review]\nname = \"x\"\n\n[sigma]\n{sigma}\n[distribution]\ndld3 = {{ file = \"p.csv\", mean = 1.0 }}\n"
    );
    let e = Review::parse(&text, "r.toml", dir.path())
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown key 'mean'"), "{e}");
    let ok = text.replace(", mean = 1.0", "");
    assert!(Review::parse(&ok, "r.toml", dir.path()).is_ok());
}
