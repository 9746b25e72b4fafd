//! The scene as glTF (`--headless --gltf OUT.glb`): the file read back by the `gltf` crate's
//! reader — part nodes and names, vertex positions against the scene's solids in metres,
//! the ring's `COLOR_0` against its field, the root's Y-up rotation and extras, design B as
//! a translucent node — and checked by the Khronos glTF validator (npm `gltf-validator`,
//! installed into tests/node by .ci/run): no error. Bad paths write nothing.

use fullcircle::analysis::sensitivity::KindGrid;
use fullcircle::review::{Overrides, Review};
use fullcircle::scene::ring::RING_GRID;
use fullcircle::scene::{RingField, Scene, Shape};
use glam::Vec3;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fullcircle"))
}

/// Writes a .glb with the extra arguments; returns its `--json` line.
fn export(out: &Path, extra: &[&str]) -> Value {
    let o = bin()
        .args(["--headless", "--json", "--gltf"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The default review's scene, built here as the snapshot builds it.
fn default_scene() -> Scene {
    let view = Review::default().resolve(&Overrides::default()).unwrap();
    let kinds = KindGrid::compute_with(&view.design, RING_GRID, &view.correlation);
    let ring = RingField::compute(&view.design, &kinds, view.field, &view.sigma);
    Scene::new(&view.design, &view.config, Some(ring))
}

/// Every node's world positions (the root's rotation left out: the world frame, metres).
fn positions(doc: &gltf::Gltf, node: &gltf::Node) -> Vec<Vec3> {
    let blob = doc.blob.as_deref().unwrap();
    let mesh = node.mesh().unwrap();
    let mut out = Vec::new();
    for prim in mesh.primitives() {
        let r = prim.reader(|_| Some(blob));
        out.extend(r.read_positions().unwrap().map(Vec3::from));
    }
    out
}

fn node_named<'a>(doc: &'a gltf::Gltf, name: &str) -> gltf::Node<'a> {
    doc.nodes()
        .find(|n| n.name() == Some(name))
        .unwrap_or_else(|| panic!("no node {name}"))
}

/// Distance of `p` from the segment a–b.
fn to_segment(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let d = b - a;
    let t = ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
    p.distance(a + t * d)
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn the_glb_holds_every_part_in_metres_and_the_ring_coloured_by_its_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("scene.glb");
    let json = export(&out, &[]);
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(json["bytes"], bytes.len());
    let doc = gltf::Gltf::from_slice(&bytes).unwrap();
    assert_eq!(json["nodes"], doc.nodes().count());
    assert_eq!(json["meshes"], doc.meshes().count());

    // The root: named, Z-up turned to Y-up, the field and the pose in its extras.
    let scene = default_scene();
    let root = doc.default_scene().unwrap().nodes().next().unwrap();
    assert_eq!(root.name(), Some("fullcircle"));
    let (_, rot, _) = root.transform().decomposed();
    let q = glam::Quat::from_array(rot);
    assert!((q * Vec3::Z).distance(Vec3::Y) < 1e-6, "Z-up → Y-up");
    let extras: Value = serde_json::from_str(root.extras().as_ref().unwrap().get()).unwrap();
    let field = scene.ring.as_ref().unwrap();
    assert_eq!(extras["field"], field.kind.label());
    assert_eq!(extras["unit"], field.kind.unit());
    assert!((extras["min"].as_f64().unwrap() - field.min as f64).abs() < 1e-9);
    assert!((extras["max"].as_f64().unwrap() - field.max as f64).abs() < 1e-9);
    assert_eq!(extras["design"], "default");
    assert_eq!(extras["angles_deg"].as_array().unwrap().len(), 3);

    // One node per part, named as documented, each at its solid in metres.
    let names: Vec<&str> = root.children().filter_map(|n| n.name()).collect();
    for expected in [
        "base",
        "chain1.active_link",
        "chain2.active_link",
        "chain3.strut_2",
        "chain1.strut_1",
        "platform",
        "spindle",
        "ring",
    ] {
        assert!(names.contains(&expected), "{expected} missing in {names:?}");
    }
    let parts: Vec<_> = root
        .children()
        .filter(|n| n.name() != Some("ring"))
        .collect();
    assert_eq!(parts.len(), scene.parts.len());
    let mut unique = names.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), names.len(), "node names are unique");
    for (node, part) in parts.iter().zip(&scene.parts) {
        let label: Value = serde_json::from_str(node.extras().as_ref().unwrap().get()).unwrap();
        assert_eq!(label["label"], part.name.as_str());
        let ps = positions(&doc, node);
        assert!(!ps.is_empty());
        let m = |v: Vec3| v * 1e-3;
        match part.shape {
            Shape::Cylinder { a, b, radius } => {
                for p in &ps {
                    let d = to_segment(*p, m(a), m(b));
                    assert!(
                        d <= m(Vec3::splat(radius)).x * 1.0001 + 1e-7,
                        "{}",
                        part.name
                    );
                }
                // The side's vertices lie on the radius; the end caps reach both ends.
                let on = ps
                    .iter()
                    .filter(|p| (to_segment(**p, m(a), m(b)) - radius * 1e-3).abs() < 1e-6);
                assert!(on.count() >= ps.len() / 2, "{}", part.name);
                let near = |q: Vec3| ps.iter().any(|p| p.distance(q) < 1e-6);
                assert!(near(m(a)) && near(m(b)), "{} ends", part.name);
            }
            Shape::Sphere { center, radius } => {
                for p in &ps {
                    assert!(
                        (p.distance(m(center)) - radius * 1e-3).abs() < 1e-6,
                        "{}",
                        part.name
                    );
                }
            }
            Shape::Cuboid {
                center,
                half,
                rotation,
            } => {
                for p in &ps {
                    let local = rotation.inverse() * (*p * 1e3 - center);
                    let err = (local.abs() - half).abs().min_element();
                    assert!(err < 1e-3, "{}: a corner on a face", part.name);
                    assert!(local.abs().cmple(half * 1.0001).all(), "{}", part.name);
                }
            }
        }
    }

    // The ring's section plane at θ0: each grid node's vertex carries the node's colour on
    // the legend's scale (viridis over [min, max], linear RGB), grey where unreachable.
    let ring = node_named(&doc, "ring");
    let blob = doc.blob.as_deref().unwrap();
    let prim = ring.mesh().unwrap().primitives().next().unwrap();
    let r = prim.reader(|_| Some(blob));
    let pos: Vec<Vec3> = r.read_positions().unwrap().map(Vec3::from).collect();
    let colors: Vec<[f32; 4]> = r.read_colors(0).unwrap().into_rgba_f32().collect();
    assert_eq!(pos.len(), colors.len());
    let (nr, nz) = (field.size.nr, field.size.nz);
    let [r0, r1, z0, z1] = scene.task;
    let (st, ct) = scene.theta0.sin_cos();
    let mut seen = 0;
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for i in 0..nr {
        for j in 0..nz {
            let rho = r0 + (r1 - r0) * i as f32 / (nr - 1) as f32;
            let z = z0 + (z1 - z0) * j as f32 / (nz - 1) as f32;
            let at = Vec3::new(rho * ct, rho * st, z) * 1e-3;
            let k = pos
                .iter()
                .rposition(|p| p.distance(at) < 1e-7)
                .unwrap_or_else(|| panic!("no section vertex at node ({i}, {j})"));
            let c = colors[k];
            match field.values[i * nz + j] {
                Some(v) => {
                    let t = (v - field.min) / (field.max - field.min);
                    let want = fullcircle::scene::colormap::viridis(t).map(srgb_to_linear);
                    for ch in 0..3 {
                        assert!(
                            (c[ch] - want[ch]).abs() < 2e-3,
                            "node ({i}, {j}): {c:?} vs {want:?}"
                        );
                    }
                    lo = lo.min(v);
                    hi = hi.max(v);
                    seen += 1;
                }
                None => assert!((c[0] - c[1]).abs() < 1e-6 && (c[1] - c[2]).abs() < 1e-6),
            }
        }
    }
    assert!(seen > nr * nz / 2, "most nodes reachable");
    assert_eq!(
        (lo, hi),
        (field.min, field.max),
        "the colours span the field's range"
    );
    assert!(json["triangles"].as_u64().unwrap() > 1000);
}

#[test]
fn design_b_is_a_translucent_node_of_its_own() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("compare.glb");
    let b = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/variant-b.toml");
    export(&out, &["--compare", b.to_str().unwrap()]);
    let doc = gltf::Gltf::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    let node = node_named(&doc, "B");
    let children: Vec<_> = node.children().collect();
    assert!(!children.is_empty(), "B has parts");
    for c in children {
        assert!(c.name().unwrap().starts_with("B."), "{:?}", c.name());
        let prim = c.mesh().unwrap().primitives().next().unwrap();
        let mat = prim.material();
        assert_eq!(mat.alpha_mode(), gltf::material::AlphaMode::Blend);
        assert!(mat.pbr_metallic_roughness().base_color_factor()[3] < 1.0);
    }
    validate(&out);
}

/// Runs the Khronos validator on a file and asserts no error.
pub fn validate(file: &Path) {
    let tools = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/node");
    assert!(
        tools.join("node_modules/gltf-validator").is_dir(),
        "the Khronos glTF validator is not installed: run `npm ci --prefix tests/node` (.ci/run does)"
    );
    let o = Command::new("node")
        .arg(tools.join("validate.mjs"))
        .arg(file)
        .output()
        .expect("node (Node.js) runs the glTF validator");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(report["errors"], 0, "validator: {report}");
    assert_eq!(
        report["generator"],
        format!("fullcircle {}", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn the_khronos_validator_finds_no_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("scene.glb");
    export(&out, &["--ellipsoid", "--map", "phi"]);
    validate(&out);
}

#[test]
fn a_bad_gltf_path_fails_in_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for (path, says) in [
        (dir.path().join("missing/scene.glb"), "does not exist"),
        (dir.path().to_path_buf(), "is a folder"),
    ] {
        let o = bin()
            .args(["--headless", "--gltf"])
            .arg(&path)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("--gltf") && err.contains(says), "{err}");
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn the_app_exports_the_scene_on_screen_as_the_cli_writes_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = super::common::app_in(dir.path());
    // The save dialog offers fullcircle.glb in the review's folder.
    super::common::export_from_menu(&mut h, "Scene as glTF…");
    super::common::files_done(&mut h);
    let from_app = std::fs::read(dir.path().join("fullcircle.glb")).unwrap();
    let doc = gltf::Gltf::from_slice(&from_app).unwrap();
    let scene = h.state().state.scene();
    let root = doc.default_scene().unwrap().nodes().next().unwrap();
    assert_eq!(
        root.children().count(),
        scene.parts.len() + 1 + scene.glyphs.len(),
        "the parts, the ring and the glyphs on screen"
    );
    // The app's default view is the CLI's default: the same parts at the same places and
    // the same ring, node for node (the app marks the worst node too).
    let cli = dir.path().join("cli.glb");
    export(&cli, &[]);
    let cli = std::fs::read(&cli).unwrap();
    let cli = gltf::Gltf::from_slice(&cli).unwrap();
    let cli_root = cli.default_scene().unwrap().nodes().next().unwrap();
    for (a, b) in cli_root.children().zip(root.children()) {
        assert_eq!(a.name(), b.name());
        let (pa, pb) = (positions(&cli, &a), positions(&doc, &b));
        assert_eq!(pa, pb, "{:?}", a.name());
    }
    let extras = |r: &gltf::Node| -> Value {
        serde_json::from_str(r.extras().as_ref().unwrap().get()).unwrap()
    };
    assert_eq!(extras(&cli_root), extras(&root));
}

#[test]
fn the_sample_cad_designs_glb_holds_every_mesh_in_metres_and_validates() {
    let design = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/sample-cad/design.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sample.glb");
    let json = export(&out, &["--design", design.to_str().unwrap()]);
    validate(&out);
    let doc = gltf::Gltf::open(&out).unwrap();
    // Each mesh part's node holds its mesh's triangles, placed as the scene places it.
    let d = fullcircle::design::Design::from_file(&design).unwrap();
    let view = Review::default().resolve(&Overrides::default()).unwrap();
    let scene = Scene::new(&d, &view.config, None);
    let mut meshes = 0;
    for part in &scene.parts {
        let node = node_named(&doc, &part.id());
        let Some(m) = &part.mesh else {
            assert!(
                node.extras().is_none()
                    || !node.extras().as_ref().unwrap().get().contains("\"mesh\"")
            );
            continue;
        };
        meshes += 1;
        let d = m.mesh.drawable();
        let prim = node.mesh().unwrap().primitives().next().unwrap();
        assert_eq!(
            prim.indices().unwrap().count(),
            d.indices.len(),
            "{}",
            part.id()
        );
        let got = positions(&doc, &node);
        assert_eq!(got.len(), d.positions.len());
        for (g, p) in got.iter().zip(&d.positions) {
            let want = m.model.transform_point3(Vec3::from(*p)) * 1e-3;
            assert!((*g - want).length() < 1e-6, "{}: {g} vs {want}", part.id());
        }
        assert!(
            node.extras()
                .as_ref()
                .unwrap()
                .get()
                .contains(&m.mesh.file.replace('\\', "\\\\"))
        );
    }
    assert_eq!(meshes, 12);
    assert!(json["triangles"].as_u64().unwrap() > 13_000, "{json}");
}
