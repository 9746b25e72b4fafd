//! CAD meshes drawn (docs/cli.md "CAD meshes"): a design whose meshes are its own
//! primitives tessellated draws as the primitives do; picking on meshes agrees with the
//! drawn pixels; the sample design's goldens; `--primitives`; design B's ghost with its own
//! meshes; interfering parts in the warning colour.
//!
//! Tessellated-primitive threshold: a pixel differs when a channel differs by more than 32
//! of 255 (the goldens' rule); at most 1 % of the pixels may differ. The meshes are the
//! primitives' 32-facet tessellations placed in each part's frame at one configuration
//! and drawn at another, so the frames, the placement and the normals all take part; the
//! renderer draws small primitives with its 10-facet units, whose silhouettes differ by a
//! pixel at most.

use super::headless::{
    camera, check_pick, compare_golden, config, flat, mid_config, render, scene, snapshot_cli,
};
use fullcircle::design::Design;
use fullcircle::render::mesh::{self as rmesh, Mesh, Vertex};
use fullcircle::scene::{FieldKind, Part, Scene, linear_rgba, palette};
use glam::{Mat4, Vec3};
use image::RgbaImage;
use std::fmt::Write as _;
use std::path::Path;

/// The OBJ of a part's primitive (as the renderer tessellates it, 32 facets) in the part's
/// frame at `config`.
fn primitive_obj(
    design: &Design,
    config: &fullcircle::kinematics::Configuration,
    part: &Part,
) -> String {
    let (solid, inst) = rmesh::instance(&part.shape, [1.0; 4]);
    let unit: Mesh<Vertex> = match solid {
        rmesh::Solid::Cylinder => rmesh::unit_cylinder(32),
        rmesh::Solid::Sphere => rmesh::unit_sphere(32, 16),
        rmesh::Solid::Cube => rmesh::unit_cube(),
    };
    let model = Mat4::from_cols_array_2d(&inst.model);
    let nm = glam::Mat3::from_cols(
        Vec3::from_slice(&inst.normal[0][..3]),
        Vec3::from_slice(&inst.normal[1][..3]),
        Vec3::from_slice(&inst.normal[2][..3]),
    );
    let f = fullcircle::mesh::frames::frame(design, config, part.solid);
    let c = |v: &fullcircle::kinematics::Vec3| Vec3::new(v.x as f32, v.y as f32, v.z as f32);
    let frame = Mat4::from_cols(
        c(&f.x).extend(0.0),
        c(&f.y).extend(0.0),
        c(&f.z).extend(0.0),
        c(&f.origin).extend(1.0),
    );
    let to_part = frame.inverse();
    let mut s = String::new();
    for v in &unit.vertices {
        let p = to_part.transform_point3(model.transform_point3(Vec3::from(v.position)));
        let n = to_part
            .transform_vector3(nm * Vec3::from(v.normal))
            .normalize_or_zero();
        let _ = writeln!(s, "v {} {} {}\nvn {} {} {}", p.x, p.y, p.z, n.x, n.y, n.z);
    }
    for t in unit.indices.chunks_exact(3) {
        let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
        let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}");
    }
    s
}

/// The default design with every part's mesh its primitive tessellated (written into
/// `dir`), read back.
fn tessellated(dir: &Path) -> Design {
    let d = Design::default();
    let at = mid_config();
    let s = Scene::new(&d, &at, None);
    let mut table = String::from("[meshes]\n");
    for p in &s.parts {
        let name = format!("{}.obj", p.id());
        std::fs::write(dir.join(&name), primitive_obj(&d, &at, p)).unwrap();
        let _ = writeln!(table, "\"{}\" = \"{name}\"", p.id());
    }
    let path = dir.join("design.toml");
    std::fs::write(&path, format!("{}\n{table}", d.to_toml_string())).unwrap();
    Design::from_file(&path).unwrap()
}

/// The share of pixels differing by more than 32 in a channel.
fn differing(a: &RgbaImage, b: &RgbaImage) -> f64 {
    let n = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 32))
        .count();
    n as f64 / (a.width() * a.height()) as f64
}

#[test]
fn meshes_that_are_the_primitives_tessellated_draw_as_the_primitives() {
    let dir = tempfile::tempdir().unwrap();
    let d = tessellated(dir.path());
    assert_eq!(
        d.meshes.loaded.as_ref().unwrap().parts.len(),
        fullcircle::clearance::N_PARTS
    );
    // Drawn at another configuration than the one they were made at.
    let c = config([100.0, 310.0, 70.0]);
    let field = FieldKind::Pose(fullcircle::analysis::sensitivity::PoseField::Alpha);
    let primitives = scene(&c, field);
    let mut meshes = Scene::new(&d, &c, primitives.ring.clone());
    assert!(meshes.parts.iter().all(|p| p.mesh.is_some()));
    let cam = camera(&primitives);
    let (a, b) = (
        render(&primitives, &cam, Default::default()),
        render(&meshes, &cam, Default::default()),
    );
    let shaded = differing(&a, &b);
    let (fa, fb) = (
        render(&primitives, &cam, flat()),
        render(&meshes, &cam, flat()),
    );
    let ids = differing(&fa, &fb);
    eprintln!(
        "tessellated primitives: {:.3} % of pixels differ shaded, {:.3} % in the ids",
        100.0 * shaded,
        100.0 * ids
    );
    assert!(shaded <= 0.01, "{:.3} % differ", 100.0 * shaded);
    assert!(ids <= 0.01, "{:.3} % differ", 100.0 * ids);
    // The same pixels again with the primitives asked for, and something else without.
    let prim = render(
        &meshes,
        &cam,
        fullcircle::render::RenderOptions {
            primitives: true,
            ..Default::default()
        },
    );
    assert!(differing(&a, &prim) < 1e-4);
    // A part moved in its file moves on screen: the platform's mesh 40 mm along its y.
    let p = meshes
        .parts
        .iter_mut()
        .find(|p| p.id() == "platform")
        .unwrap();
    let m = p.mesh.as_mut().unwrap();
    m.model *= Mat4::from_translation(Vec3::new(0.0, 40.0, 0.0));
    let moved = render(&meshes, &cam, flat());
    assert!(differing(&fb, &moved) > 2e-4);
}

#[test]
fn picking_on_meshes_agrees_with_their_pixels() {
    let dir = tempfile::tempdir().unwrap();
    let d = tessellated(dir.path());
    let c = mid_config();
    let s = Scene::new(&d, &c, None);
    let mut cam = camera(&s);
    cam.zoom(0.45);
    let share = check_pick(&s, &cam);
    eprintln!("mesh pick: {:.2} % of part pixels", 100.0 * share);
}

#[test]
fn golden_sample_cad_iso_and_top() {
    let design = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/sample-cad/design.toml");
    let design = design.to_str().unwrap();
    compare_golden(
        "sample-cad-iso",
        &snapshot_cli("sample-cad-iso", &["--design", design]),
    );
    compare_golden(
        "sample-cad-top",
        &snapshot_cli("sample-cad-top", &["--design", design, "--view", "top"]),
    );
    // With --primitives the sample is the default design (its name in the caption aside).
    compare_golden(
        "iso-alpha",
        &snapshot_cli(
            "sample-cad-primitives",
            &["--design", design, "--primitives"],
        ),
    );
}

#[test]
fn design_bs_ghost_carries_its_own_meshes_and_leaves_out_the_same_ones() {
    let dir = tempfile::tempdir().unwrap();
    let d = tessellated(dir.path());
    let c = mid_config();
    // B with the same meshes: no ghost; B with a platform mesh of its own: that one.
    let same = Scene::new(&d, &c, None).with_ghost(&d, &c);
    let ids: Vec<String> = same.ghost.iter().map(Part::id).collect();
    assert!(same.ghost.is_empty(), "{ids:?}");
    let mut b = d.clone();
    let entry = b
        .meshes
        .parts
        .get_mut(&fullcircle::clearance::Solid::Platform)
        .unwrap();
    entry.translate_mm = [0.0, 0.0, 5.0];
    b.load_meshes(dir.path()).unwrap();
    let s = Scene::new(&d, &c, None).with_ghost(&b, &c);
    assert_eq!(
        s.ghost.len(),
        1,
        "{:?}",
        s.ghost.iter().map(Part::id).collect::<Vec<_>>()
    );
    let g = &s.ghost[0];
    assert_eq!(g.id(), "platform");
    assert!(
        g.mesh
            .as_ref()
            .is_some_and(|m| m.mesh.file.ends_with("platform.obj"))
    );
    // And it is drawn: the ghost changes pixels.
    let cam = camera(&s);
    let plain = Scene::new(&d, &c, None);
    assert!(
        differing(
            &render(&plain, &cam, Default::default()),
            &render(&s, &cam, Default::default())
        ) > 1e-4
    );
}

#[test]
fn a_mesh_that_interferes_is_drawn_in_the_warning_colour() {
    let dir = tempfile::tempdir().unwrap();
    let d = Design::default();
    // A platform plate reaching 520 mm inwards along −r̂: through the Z axis.
    std::fs::write(
        dir.path().join("plate.stl"),
        fullcircle::mesh::synthetic::stl_binary(&fullcircle::mesh::synthetic::cuboid(
            [-520.0, -20.0, -4.0],
            [20.0, 20.0, 4.0],
        )),
    )
    .unwrap();
    let path = dir.path().join("d.toml");
    std::fs::write(
        &path,
        format!(
            "{}\n[meshes]\nplatform = \"plate.stl\"\n",
            d.to_toml_string()
        ),
    )
    .unwrap();
    let d = Design::from_file(&path).unwrap();
    let c = mid_config();
    let s = Scene::new(&d, &c, None).with_interference(&d, &c);
    let warn = linear_rgba(palette::WARNING);
    let plate = s.parts.iter().find(|p| p.id() == "platform").unwrap();
    assert_eq!(plate.color, warn);
    assert_eq!(
        s.parts.iter().find(|p| p.id() == "z_axis").unwrap().color,
        warn
    );
    // Parts far from it keep their colours.
    for id in ["base", "chain3.strut_1", "chain2.pivot"] {
        assert_ne!(
            s.parts.iter().find(|p| p.id() == id).unwrap().color,
            warn,
            "{id}"
        );
    }
}
