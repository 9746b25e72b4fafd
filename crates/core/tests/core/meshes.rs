//! CAD meshes (docs/model.md §15) against independent truths: tessellated capsules against
//! the primitives they approximate, a bracket against a direct segment–box check, a mesh
//! inside another, each part's frame against the table of §14, and every refusal.

use fullcircle_core::analysis::workspace::{GridSize, TaskGrid};
use fullcircle_core::clearance::{self, Parts, Shape, Solid};
use fullcircle_core::design::Design;
use fullcircle_core::kinematics::{self, Configuration, MotorAngles, Pose, Vec3};
use std::path::Path;

// The meshes are made by the core's own generator (closed capsules and boxes, a binary
// STL writer of its own: not the reader's crate).
use fullcircle_core::mesh::synthetic::{Tri, capsule, cuboid, stl_binary};

/// The same triangles as OBJ text.
fn obj_text(tris: &[Tri]) -> String {
    let mut s = String::from("# test\no part\n");
    for t in tris {
        for v in t {
            s.push_str(&format!("v {:?} {:?} {:?}\n", v[0], v[1], v[2]));
        }
    }
    for k in 0..tris.len() {
        s.push_str(&format!("f {} {} {}\n", 3 * k + 1, 3 * k + 2, 3 * k + 3));
    }
    s
}

/// A design file in `dir` with `extra` appended (a `[meshes]` table), read back.
fn design_in(dir: &Path, extra: &str) -> Result<Design, String> {
    let path = dir.join("design.toml");
    std::fs::write(
        &path,
        format!("{}\n{extra}", Design::default().to_toml_string()),
    )
    .unwrap();
    Design::from_file(&path).map_err(|e| e.to_string())
}

fn configs(d: &Design) -> Vec<Configuration> {
    let mut out = vec![];
    for a in (0..360).step_by(40) {
        for b in (0..360).step_by(40) {
            for c in [60, 120, 200, 300] {
                let m = [a, b, c].map(|x| (x as f64).to_radians());
                if let Ok(cfg) = kinematics::forward(d, MotorAngles(m)) {
                    out.push(cfg);
                }
            }
        }
    }
    out
}

#[test]
fn tessellated_capsules_report_the_primitives_distance_within_the_tessellation_error() {
    let dir = tempfile::tempdir().unwrap();
    let plain = Design::default();
    let r = clearance::Radii::of(&plain);
    let (n, m) = (48, 12);
    let link = capsule(plain.l1(), r.link_radius_mm, n, m);
    let strut = capsule(plain.l23(), r.strut_radius_mm, n, m);
    std::fs::write(dir.path().join("link.stl"), stl_binary(&link)).unwrap();
    std::fs::write(dir.path().join("strut.obj"), obj_text(&strut)).unwrap();
    // The link along the frame's x (Ry(90°) turns z into x), the strut along its z.
    let meshes = design_in(
        dir.path(),
        "[meshes]\n\"chain1.active_link\" = { file = \"link.stl\", rotate_deg = [0, 90, 0] }\n\"chain3.strut_1\" = \"strut.obj\"\n",
    )
    .unwrap();
    let loaded = meshes.meshes.loaded.as_ref().unwrap();
    assert!(loaded.parts.values().all(|p| p.closed), "{loaded:?}");
    // Inscribed facets: the mesh lies inside its capsule by at most r (1 − cos(π/n)) around
    // and r (1 − cos(π/4m)) along a cap's meridian.
    let sag = |r: f64| {
        r * (1.0 - (std::f64::consts::PI / n as f64).cos())
            + r * (1.0 - (std::f64::consts::PI / (4 * m) as f64).cos())
    };
    let tol = |s: Solid| match s {
        Solid::ActiveLink(0) => sag(r.link_radius_mm),
        Solid::Strut(2, 0) => sag(r.strut_radius_mm),
        _ => 0.0,
    };
    let mut checked = 0;
    let mut near = 0;
    for cfg in configs(&plain) {
        let (a, b) = (
            Parts::new(&plain, &cfg).distances(),
            Parts::new(&meshes, &cfg).distances(),
        );
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(&b) {
            assert_eq!((p.a, p.b), (q.a, q.b));
            let t = tol(p.a) + tol(p.b);
            if t == 0.0 {
                assert_eq!(p.distance_mm, q.distance_mm);
                continue;
            }
            let pair = (p.a, p.b);
            let (p, q) = (p.distance_mm, q.distance_mm);
            // The files hold f32 coordinates: 1e-4 mm of rounding either way.
            assert!(
                q >= p - 1e-4 && q <= p + t + 1e-4,
                "{pair:?}: primitive {p} mm, mesh {q} mm (tolerance {t})"
            );
            checked += 1;
            near += usize::from(p < 30.0);
        }
    }
    assert!(checked > 500 && near > 10, "{checked} pairs, {near} near");
    let tol = tol(Solid::ActiveLink(0)) + tol(Solid::Strut(2, 0));
    // And the closest approach over the task section.
    let grid = GridSize::new(12, 6).unwrap();
    let (a, b) = (
        clearance::closest(&plain, grid).unwrap(),
        clearance::closest(&meshes, grid).unwrap(),
    );
    assert!(
        b.distance_mm >= a.distance_mm - 1e-4 && b.distance_mm <= a.distance_mm + tol + 1e-4,
        "{a:?} / {b:?}"
    );
}

/// The distance from the segment `p → q` to the box `[lo, hi]`, minimised over the
/// segment by golden-section search (the distance to a convex set is convex along a line).
fn segment_box(p: Vec3, q: Vec3, lo: Vec3, hi: Vec3) -> f64 {
    let f = |t: f64| {
        let x = p + (q - p) * t;
        let d = Vec3::new(
            (lo.x - x.x).max(x.x - hi.x).max(0.0),
            (lo.y - x.y).max(x.y - hi.y).max(0.0),
            (lo.z - x.z).max(x.z - hi.z).max(0.0),
        );
        d.norm()
    };
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (0.0, 1.0);
    for _ in 0..200 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) <= f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    f(0.5 * (a + b)).min(f(0.0)).min(f(1.0))
}

#[test]
fn a_bracket_on_the_platform_is_found_at_exactly_the_nodes_a_direct_check_finds() {
    let dir = tempfile::tempdir().unwrap();
    // Reaching from P towards the Z axis, 20 mm wide and 10 mm high.
    let (lo, hi) = (Vec3::new(-320.0, -10.0, -5.0), Vec3::new(-20.0, 10.0, 5.0));
    std::fs::write(
        dir.path().join("bracket.stl"),
        stl_binary(&cuboid([lo.x, lo.y, lo.z], [hi.x, hi.y, hi.z])),
    )
    .unwrap();
    let d = design_in(
        dir.path(),
        "[meshes]\n\"platform.bracket\" = \"bracket.stl\"\n",
    )
    .unwrap();
    let r = clearance::Radii::of(&d);
    let size = GridSize::new(36, 21).unwrap();
    let grid = TaskGrid::new(&d, size);
    let hits = clearance::sweep(&d, size, 0.0);
    let mut found = std::collections::BTreeSet::new();
    for h in &hits {
        for (a, b) in &h.pairs {
            if a == "platform bracket" || b == "platform bracket" {
                let other = if a == "platform bracket" { b } else { a };
                assert!(!other.starts_with("strut"), "a strut was checked: {h:?}");
                found.insert((h.rho.to_bits(), h.z.to_bits(), other.clone()));
            }
        }
    }
    let mut expected = std::collections::BTreeSet::new();
    let mut axis = 0;
    let mut link3 = 0;
    for k in 0..size.nodes() {
        let (rho, z) = grid.point(k);
        let Ok(cfg) = TaskGrid::configuration(&d, rho, z) else {
            continue;
        };
        let g = cfg.world();
        // Into the platform frame (origin P, axes r̂ t̂ ẑ), where the box is axis-aligned.
        let f = &cfg.frame;
        let local = |w: &Vec3| {
            let v = w - g.p;
            Vec3::new(v.dot(&f.r), v.dot(&f.t), v.dot(&f.z))
        };
        let column = r.column_radius_mm;
        let top = d.task.z_max.max(d.h()) + 0.4 * column;
        let mut segments = vec![(
            "Z axis".to_string(),
            Vec3::new(0.0, 0.0, -0.1 * column),
            Vec3::new(0.0, 0.0, top),
            r.axis_radius_mm(),
        )];
        for i in 0..3 {
            segments.push((
                format!("active link {}", i + 1),
                g.b[i],
                g.c[i],
                r.link_radius_mm,
            ));
        }
        for (name, p, q, radius) in segments {
            let dist = segment_box(local(&p), local(&q), lo, hi) - radius;
            if dist.abs() < 1e-6 {
                continue;
            }
            let key = (rho.to_bits(), z.to_bits(), name.clone());
            if dist < 0.0 {
                axis += usize::from(name == "Z axis");
                link3 += usize::from(name == "active link 3");
                expected.insert(key);
            } else {
                found.remove(&key);
            }
        }
    }
    assert_eq!(found, expected);
    assert!(axis > 0 && link3 > 0, "axis {axis}, link 3 {link3}");
}

#[test]
fn a_part_inside_a_closed_mesh_interferes_and_inside_an_open_one_does_not() {
    let dir = tempfile::tempdir().unwrap();
    let drum = cuboid([-3000.0; 3], [3000.0; 3]);
    std::fs::write(dir.path().join("drum.stl"), stl_binary(&drum)).unwrap();
    std::fs::write(dir.path().join("open.stl"), stl_binary(&drum[2..])).unwrap();
    std::fs::write(
        dir.path().join("spindle.obj"),
        obj_text(&cuboid([-5.0; 3], [5.0; 3])),
    )
    .unwrap();
    let cfg = |d: &Design| kinematics::inverse(d, Pose::default_for(d)).unwrap();
    let closed = design_in(
        dir.path(),
        "[meshes]\nbase = \"drum.stl\"\nspindle = \"spindle.obj\"\n",
    )
    .unwrap();
    let c = Parts::new(&closed, &cfg(&closed)).collisions(0.0);
    let has = |c: &[clearance::Collision], a: Solid, b: Solid| {
        c.iter()
            .any(|x| (x.a, x.b) == (a, b) && x.distance_mm == 0.0)
    };
    assert!(has(&c, Solid::Base, Solid::Spindle), "{c:?}");
    // A strut (a capsule) inside the drum too; the links are joined to the ground.
    assert!(has(&c, Solid::Base, Solid::Strut(0, 0)), "{c:?}");
    assert!(
        !c.iter()
            .any(|x| matches!(x.b, Solid::ActiveLink(_)) && x.a == Solid::Base)
    );
    let open = design_in(
        dir.path(),
        "[meshes]\nbase = \"open.stl\"\nspindle = \"spindle.obj\"\n",
    )
    .unwrap();
    assert!(!open.meshes.loaded.as_ref().unwrap().parts[&Solid::Base].closed);
    let parts = Parts::new(&open, &cfg(&open));
    assert!(!has(&parts.collisions(0.0), Solid::Base, Solid::Spindle));
    let d = (parts.distances().into_iter())
        .find(|x| (x.a, x.b) == (Solid::Base, Solid::Spindle))
        .unwrap();
    assert!(d.distance_mm > 1000.0, "{d:?}");
}

#[test]
fn every_part_frame_is_placed_as_model_section_15_states_at_three_configurations() {
    let dir = tempfile::tempdir().unwrap();
    let s = 10.0;
    // One triangle with a vertex on each axis of the frame.
    let probe = [[[s, 0.0, 0.0], [0.0, s, 0.0], [0.0, 0.0, s]]];
    std::fs::write(dir.path().join("probe.stl"), stl_binary(&probe)).unwrap();
    let mut table = String::from("[meshes]\n");
    for solid in Solid::ALL {
        if solid == Solid::Bracket {
            table.push_str("\"platform.bracket\" = { file = \"probe.stl\", unit = \"in\", rotate_deg = [90, 0, 30], translate_mm = [1, 2, 3] }\n");
        } else {
            table.push_str(&format!("\"{}\" = \"probe.stl\"\n", solid.id()));
        }
    }
    let d = design_in(dir.path(), &table).unwrap();
    assert_eq!(
        d.meshes.loaded.as_ref().unwrap().triangles,
        Solid::ALL.len()
    );
    let poses = [(0.3, 420.0, 40.0), (2.5, 600.0, 180.0), (5.0, 330.0, 120.0)];
    for (theta0, rho, z) in poses {
        let cfg = kinematics::inverse(&d, Pose { theta0, rho, z }).unwrap();
        let g = cfg.world();
        let f = &cfg.frame;
        let unit = |v: Vec3| v.normalize();
        for ps in Parts::new(&d, &cfg).solids {
            let Shape::Mesh { mesh, pose } = &ps.shape else {
                panic!("{:?} has no mesh", ps.solid)
            };
            let world = |k: usize| {
                let p = pose.transform_point(mesh.vertices[k]);
                Vec3::new(p.x, p.y, p.z)
            };
            // The truth: origin and x, z axes of §14's table.
            let link_w = |i: usize| if i < 2 { f.z } else { -f.t };
            let e = d.e();
            let cj = |i: usize, j: usize| g.c[i] + [0.5, -0.5][j] * e * g.n[i];
            let aj = |i: usize, j: usize| g.a[i] + [0.5, -0.5][j] * e * g.n[i];
            let (o, x, zz) = match ps.solid {
                Solid::Base | Solid::Axis => (Vec3::zeros(), Vec3::x(), Vec3::z()),
                Solid::Carrier => (Vec3::zeros(), f.r, f.z),
                Solid::Pivot(i) | Solid::ActiveLink(i) | Solid::JointPair(i) => {
                    (g.b[i], g.u[i], link_w(i))
                }
                Solid::JointC(i, j) => (cj(i, j), g.u[i], link_w(i)),
                Solid::JointA(i, j) => (aj(i, j), f.r, f.z),
                Solid::Strut(i, j) => (
                    cj(i, j),
                    unit(g.n[i] - g.n[i].dot(&g.w[i]) * g.w[i]),
                    g.w[i],
                ),
                Solid::Platform | Solid::Spindle | Solid::Bracket => (g.p, f.r, f.z),
            };
            let y = zz.cross(&x);
            if ps.solid == Solid::Bracket {
                // p = O + R (R_off (25.4 q) + t): R_off = Rz(30°) Rx(90°).
                let (c, sn) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
                let q = 25.4 * s;
                // Rx(90°) (q, 0, 0) = (q, 0, 0); Rz(30°) → (q c, q s, 0).
                let local = Vec3::new(q * c + 1.0, q * sn + 2.0, 3.0);
                let want = o + x * local.x + y * local.y + zz * local.z;
                assert!(
                    (world(0) - want).norm() < 1e-9,
                    "bracket: {} vs {want}",
                    world(0)
                );
                continue;
            }
            for (k, axis) in [(0, x), (1, y), (2, zz)] {
                let want = o + s * axis;
                assert!(
                    (world(k) - want).norm() < 1e-9,
                    "{} vertex {k} at θ0 = {theta0}: {} vs {want}",
                    ps.solid.id(),
                    world(k)
                );
            }
            // A link's frame: û, v̂ = ŵ × û, ŵ orthonormal (the truth's own check).
            assert!((x.norm() - 1.0).abs() < 1e-12 && x.dot(&zz).abs() < 1e-12);
        }
    }
}

#[test]
fn every_bad_mesh_input_gives_one_line_naming_the_key_and_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let tri = [[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]];
    std::fs::write(p.join("ok.stl"), stl_binary(&tri)).unwrap();
    let mut truncated = stl_binary(&[tri[0]; 3]);
    truncated[80..84].copy_from_slice(&10u32.to_le_bytes());
    std::fs::write(p.join("short.stl"), &truncated).unwrap();
    std::fs::write(
        p.join("bad.stl"),
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 2\n",
    )
    .unwrap();
    std::fs::write(
        p.join("nan.stl"),
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex nan 1 0\nendloop\nendfacet\nendsolid x\n",
    )
    .unwrap();
    std::fs::write(p.join("inf.obj"), "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n").unwrap();
    std::fs::write(p.join("bad.obj"), "v 0 0 zero\nf 1 2 3\n").unwrap();
    std::fs::write(p.join("empty.obj"), "v 0 0 0\nv 1 0 0\n").unwrap();
    std::fs::write(p.join("empty.stl"), stl_binary(&[])).unwrap();
    std::fs::write(p.join("bad.glb"), b"glTF\x02\x00\x00\x00garbage").unwrap();
    std::fs::create_dir(p.join("folder.stl")).unwrap();
    std::fs::write(p.join("part.step"), "ISO-10303-21;").unwrap();
    let big = std::fs::File::create(p.join("big.stl")).unwrap();
    big.set_len((64 << 20) + 1).unwrap();
    // 2,000,001 faces in one file; 1,000,001 in another, named twice.
    let faces = |n: usize| {
        let mut s = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
        s.push_str(&"f 1 2 3\n".repeat(n));
        s
    };
    std::fs::write(p.join("huge.obj"), faces(2_000_001)).unwrap();
    std::fs::write(p.join("half.obj"), faces(1_000_001)).unwrap();
    let cases: &[(&str, &[&str])] = &[
        (
            "\"chain1.strut_1\" = \"missing.stl\"",
            &["chain1.strut_1", "missing.stl", "No such file"],
        ),
        (
            "platform = \"folder.stl\"",
            &["platform", "folder.stl", "folder"],
        ),
        (
            "platform = \"part.step\"",
            &["platform", "part.step", "unknown mesh format"],
        ),
        (
            "\"chain4.strut_1\" = \"ok.stl\"",
            &[
                "chain4.strut_1",
                "ok.stl",
                "unknown part id",
                "chain3.joint_A2",
                "platform.bracket",
            ],
        ),
        (
            "unit = \"ft\"\nplatform = \"ok.stl\"",
            &["meshes.unit", "'ft'", "unknown unit"],
        ),
        (
            "platform = { file = \"ok.stl\", unit = \"cm\" }",
            &["platform", "ok.stl", "unknown unit"],
        ),
        (
            "spindle = \"short.stl\"",
            &["spindle", "short.stl", "truncated"],
        ),
        (
            "spindle = \"bad.stl\"",
            &["spindle", "bad.stl", "malformed"],
        ),
        (
            "spindle = \"bad.obj\"",
            &["spindle", "bad.obj", "malformed OBJ"],
        ),
        (
            "spindle = \"bad.glb\"",
            &["spindle", "bad.glb", "malformed glTF"],
        ),
        (
            "base = \"nan.stl\"",
            &["base", "nan.stl", "vertex 2 is not finite"],
        ),
        (
            "base = \"inf.obj\"",
            &["base", "inf.obj", "vertex 2 is not finite"],
        ),
        (
            "base = \"empty.obj\"",
            &["base", "empty.obj", "no triangles"],
        ),
        (
            "base = \"empty.stl\"",
            &["base", "empty.stl", "no triangles"],
        ),
        (
            "base = \"big.stl\"",
            &["base", "big.stl", "more than 64 MiB"],
        ),
        (
            "base = \"huge.obj\"",
            &["base", "huge.obj", "more than 2,000,000 triangles"],
        ),
        (
            "base = \"half.obj\"\nplatform = \"half.obj\"",
            &["platform", "half.obj", "more than 2,000,000 triangles"],
        ),
    ];
    for (table, needles) in cases {
        let e = design_in(p, &format!("[meshes]\n{table}\n")).unwrap_err();
        assert!(!e.contains('\n'), "{table}: two lines: {e}");
        assert!(
            e.contains("design.toml"),
            "{table}: the design file is not named: {e}"
        );
        for n in *needles {
            assert!(e.contains(n), "{table}: '{n}' missing from: {e}");
        }
    }
    // The good file reads.
    assert!(design_in(p, "[meshes]\nplatform = \"ok.stl\"\n").is_ok());
}

#[test]
fn a_design_with_meshes_round_trips_and_names_its_files_relative_to_where_it_is_written() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("cad")).unwrap();
    let tri = [[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]];
    std::fs::write(dir.path().join("cad/a.stl"), stl_binary(&tri)).unwrap();
    let d = design_in(
        dir.path(),
        "[meshes]\nunit = \"m\"\n\"chain1.active_link\" = \"cad/a.stl\"\n\"chain2.active_link\" = \"cad/a.stl\"\n\"chain3.active_link\" = { file = \"cad/a.stl\", unit = \"mm\", rotate_deg = [0, 0, 90], translate_mm = [0, 0, 5] }\n",
    )
    .unwrap();
    let l = d.meshes.loaded.as_ref().unwrap();
    // Read once, placed alike for chains 1 and 2: one mesh.
    assert!(std::sync::Arc::ptr_eq(
        &l.parts[&Solid::ActiveLink(0)],
        &l.parts[&Solid::ActiveLink(1)]
    ));
    assert!(!std::sync::Arc::ptr_eq(
        &l.parts[&Solid::ActiveLink(0)],
        &l.parts[&Solid::ActiveLink(2)]
    ));
    // Written into another folder: relative to it, and read back the same design.
    let other = dir.path().join("out/deep");
    std::fs::create_dir_all(&other).unwrap();
    let text = d.to_toml_in(&other);
    assert!(text.contains("../../cad/a.stl"), "{text}");
    std::fs::write(other.join("b.toml"), &text).unwrap();
    let back = Design::from_file(&other.join("b.toml")).unwrap();
    assert_eq!(back, d);
    // The plain TOML round trip of the table itself.
    assert_eq!(
        Design::from_toml_str(&d.to_toml_string())
            .unwrap()
            .meshes
            .parts,
        d.meshes.parts
    );
}

#[test]
fn a_ground_mesh_is_checked_at_every_azimuth_the_mechanism_turns_to() {
    let dir = tempfile::tempdir().unwrap();
    // A post standing on the base at azimuth 90°, 480 mm out, up to 150 mm high.
    std::fs::write(
        dir.path().join("post.stl"),
        stl_binary(&cuboid([-20.0, 460.0, -50.0], [20.0, 500.0, 150.0])),
    )
    .unwrap();
    let d = design_in(dir.path(), "[meshes]\nbase = \"post.stl\"\n").unwrap();
    let size = GridSize::new(12, 6).unwrap();
    let s = clearance::survey(&d, size, 0.0);
    let with_base: Vec<_> = (s.hits.iter())
        .filter(|h| h.pairs.iter().any(|(a, b)| a == "base" || b == "base"))
        .collect();
    assert!(!with_base.is_empty(), "{s:?}");
    // None of them at θ0 = 0, where the post is a quarter turn away.
    for h in &with_base {
        let cfg = TaskGrid::configuration(&d, h.rho, h.z).unwrap();
        let c = Parts::new(&d, &cfg).collisions(0.0);
        assert!(!c.iter().any(|x| x.a == Solid::Base), "{c:?}");
    }
    let c = s.closest.unwrap();
    assert_eq!(c.distance_mm, 0.0);
    assert!(c.names.0 == "base" || c.names.1 == "base", "{c:?}");
    assert!((60.0..=120.0).contains(&c.theta0_deg), "{c:?}");
}

/// A glTF document with one triangle under a translated parent and a scaled child node;
/// `uri` the buffer's (None: the GLB's binary chunk).
fn gltf_json(uri: Option<&str>) -> String {
    let buffer = match uri {
        Some(u) => format!("{{\"byteLength\": 36, \"uri\": \"{u}\"}}"),
        None => "{\"byteLength\": 36}".to_string(),
    };
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
"nodes": [{{"translation": [10, 0, 0], "children": [1]}}, {{"mesh": 0, "scale": [2, 2, 2]}}],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}],
"buffers": [{buffer}], "bufferViews": [{{"buffer": 0, "byteLength": 36}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}}]}}"#
    )
}

fn triangle_bytes() -> Vec<u8> {
    [0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect()
}

#[test]
fn gltf_and_glb_meshes_are_read_with_their_node_transforms_and_unit() {
    use base64::Engine as _;
    let dir = tempfile::tempdir().unwrap();
    let data = base64::engine::general_purpose::STANDARD.encode(triangle_bytes());
    std::fs::write(
        dir.path().join("t.gltf"),
        gltf_json(Some(&format!(
            "data:application/octet-stream;base64,{data}"
        ))),
    )
    .unwrap();
    std::fs::write(dir.path().join("t.bin"), triangle_bytes()).unwrap();
    std::fs::write(dir.path().join("u.gltf"), gltf_json(Some("t.bin"))).unwrap();
    // The GLB: header, JSON chunk (padded with spaces), BIN chunk.
    let mut json = gltf_json(None).into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let bin = triangle_bytes();
    let mut glb = Vec::new();
    glb.extend(b"glTF");
    glb.extend(2u32.to_le_bytes());
    glb.extend(((12 + 8 + json.len() + 8 + bin.len()) as u32).to_le_bytes());
    glb.extend((json.len() as u32).to_le_bytes());
    glb.extend(0x4E4F_534Au32.to_le_bytes());
    glb.extend(&json);
    glb.extend((bin.len() as u32).to_le_bytes());
    glb.extend(0x004E_4942u32.to_le_bytes());
    glb.extend(&bin);
    std::fs::write(dir.path().join("t.glb"), &glb).unwrap();
    // Truncated: the binary chunk cut short.
    std::fs::write(dir.path().join("short.glb"), &glb[..glb.len() - 8]).unwrap();
    for (file, unit, scale) in [
        ("t.gltf", "m", 1000.0),
        ("u.gltf", "mm", 1.0),
        ("t.glb", "in", 25.4),
    ] {
        let d = design_in(
            dir.path(),
            &format!("[meshes]\nplatform = {{ file = \"{file}\", unit = \"{unit}\" }}\n"),
        )
        .unwrap_or_else(|e| panic!("{file}: {e}"));
        let m = &d.meshes.loaded.as_ref().unwrap().parts[&Solid::Platform];
        // (0,0,0), (1,0,0), (0,1,0) scaled by 2, then moved by 10 along x.
        let want = [[10.0, 0.0, 0.0], [12.0, 0.0, 0.0], [10.0, 2.0, 0.0]];
        assert_eq!(m.vertices.len(), 3, "{file}");
        for (v, w) in m.vertices.iter().zip(want) {
            let w = Vec3::from(w) * scale;
            assert!(
                (Vec3::new(v.x, v.y, v.z) - w).norm() < 1e-9,
                "{file}: {v:?} vs {w}"
            );
        }
        assert!(!m.closed);
    }
    let e = design_in(dir.path(), "[meshes]\nplatform = \"short.glb\"\n").unwrap_err();
    assert!(
        e.contains("short.glb") && (e.contains("malformed") || e.contains("truncated")),
        "{e}"
    );
}

#[test]
fn a_round_part_wholly_inside_near_a_face_interferes_whatever_its_turn() {
    use fullcircle_core::mesh::query::{self, Shape as S};
    use parry3d_f64::math::{Pose, Rot3, Vector};
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("block.stl"),
        stl_binary(&cuboid([-100.0; 3], [100.0; 3])),
    )
    .unwrap();
    // A ball of radius 10 (a capsule of no length).
    std::fs::write(
        dir.path().join("ball.stl"),
        stl_binary(&capsule(0.0, 10.0, 32, 8)),
    )
    .unwrap();
    let table = fullcircle_core::mesh::spec::MeshTable::from_value(
        &toml::from_str("platform = \"block.stl\"\nspindle = \"ball.stl\"\n").unwrap(),
    )
    .unwrap();
    let l = fullcircle_core::mesh::load(&table, dir.path()).unwrap();
    let (block, ball) = (&l.parts[&Solid::Platform], &l.parts[&Solid::Spindle]);
    assert!(block.closed && ball.closed);
    let outer = S::Mesh {
        mesh: block.clone(),
        pose: Pose::IDENTITY,
    };
    for turn in [0.0f64, 45.0] {
        // 12 mm inside the face x = 100: its surface 2 mm from the face; turned by 45° its
        // frame's box reaches past the face, the ball does not.
        let pose = Pose::from_parts(
            Vector::new(88.0, 0.0, 0.0),
            Rot3::from_rotation_z(turn.to_radians()),
        );
        let inner = S::Mesh {
            mesh: ball.clone(),
            pose,
        };
        assert_eq!(
            query::distance(&outer, &inner, f64::INFINITY),
            Some(0.0),
            "turned {turn}°"
        );
        assert_eq!(
            query::distance(&inner, &outer, 0.0),
            Some(0.0),
            "turned {turn}°"
        );
        // Just outside: 1 mm beyond the face (its surface), not held.
        let out = S::Mesh {
            mesh: ball.clone(),
            pose: Pose::from_parts(
                Vector::new(111.0, 0.0, 0.0),
                Rot3::from_rotation_z(turn.to_radians()),
            ),
        };
        let d = query::distance(&outer, &out, f64::INFINITY).unwrap();
        assert!((d - 1.0).abs() < 0.05, "turned {turn}°: {d}");
    }
}

#[test]
fn gltf_files_with_bad_accessors_or_nodes_are_refused_not_read() {
    use base64::Engine as _;
    let dir = tempfile::tempdir().unwrap();
    let data = base64::engine::general_purpose::STANDARD.encode(triangle_bytes());
    let uri = format!("data:application/octet-stream;base64,{data}");
    let good = gltf_json(Some(&uri));
    let cases = [
        // Float indices (the crate's reader would reach unreachable!()).
        (
            good.replace(
                r#""attributes": {"POSITION": 0}"#,
                r#""attributes": {"POSITION": 0}, "indices": 1"#,
            )
            .replace(
                r#""min": [0, 0, 0], "max": [1, 1, 0]}]"#,
                r#""min": [0, 0, 0], "max": [1, 1, 0]}, {"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR"}]"#,
            ),
            "indices must be",
        ),
        // A stride shorter than the element.
        (
            good.replace(r#"{"buffer": 0, "byteLength": 36}"#, r#"{"buffer": 0, "byteLength": 36, "byteStride": 4}"#),
            "stride",
        ),
        // No positions at all.
        (good.replace(r#""count": 3"#, r#""count": 0"#), "glTF"),
        // A node that is its own child.
        (good.replace(r#""scale": [2, 2, 2]}"#, r#""scale": [2, 2, 2], "children": [1]}"#), "glTF"),
        // Positions as two numbers.
        (good.replace(r#""type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]"#, r#""type": "VEC2", "min": [0, 0], "max": [1, 1]"#), "glTF"),
    ];
    for (k, (text, needle)) in cases.iter().enumerate() {
        let name = format!("bad{k}.gltf");
        std::fs::write(dir.path().join(&name), text).unwrap();
        let e = design_in(dir.path(), &format!("[meshes]\nplatform = \"{name}\"\n")).unwrap_err();
        assert!(e.contains(&name) && e.contains(needle), "case {k}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
}

#[test]
fn slivers_signed_zeros_bare_solid_headers_and_linked_folders_read_as_meant() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::create_dir_all(p.join("real/designs")).unwrap();
    std::fs::create_dir_all(p.join("real/cad")).unwrap();
    // A closed box with one degenerate triangle (two corners the same point) is still closed.
    let mut b = cuboid([0.0; 3], [10.0; 3]);
    b.push([[0.0; 3], [0.0; 3], [10.0, 0.0, 0.0]]);
    std::fs::write(p.join("real/cad/box.stl"), stl_binary(&b)).unwrap();
    // An ASCII STL whose first line is a bare "solid".
    std::fs::write(
        p.join("real/cad/bare.stl"),
        "solid\r\nfacet normal 0 0 1\r\nouter loop\r\nvertex 0 0 0\r\nvertex 1 0 0\r\nvertex 0 1 0\r\nendloop\r\nendfacet\r\nendsolid\r\n",
    )
    .unwrap();
    let text = format!(
        "{}\n[meshes]\nplatform = {{ file = \"../cad/box.stl\", rotate_deg = [-0.0, 0, 0] }}\nspindle = \"../cad/bare.stl\"\n",
        Design::default().to_toml_string()
    );
    std::fs::write(p.join("real/designs/d.toml"), &text).unwrap();
    // Read through a link to the designs folder: "../cad" is the real folder's sibling.
    #[cfg(unix)]
    std::os::unix::fs::symlink(p.join("real/designs"), p.join("link")).unwrap();
    #[cfg(unix)]
    let path = p.join("link/d.toml");
    #[cfg(not(unix))]
    let path = p.join("real/designs/d.toml");
    let d = Design::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let l = d.meshes.loaded.as_ref().unwrap();
    assert!(l.parts[&Solid::Platform].closed);
    assert_eq!(l.parts[&Solid::Spindle].triangles.len(), 1);
    // −0.0 is written as a plain path and reads back as the same design.
    let again = p.join("real/again.toml");
    std::fs::write(&again, d.to_toml_in(&p.join("real"))).unwrap();
    assert_eq!(Design::from_file(&again).unwrap(), d);
}

#[test]
fn what_is_drawn_keeps_a_files_normals_and_gives_flat_ones_where_it_has_none() {
    let dir = tempfile::tempdir().unwrap();
    // A quad of two triangles in z = 0 whose OBJ normals lean (not the plane's), one of
    // them given against the winding; and the same quad as STL (no normals read).
    let s = 0.6f32.sqrt();
    std::fs::write(
        dir.path().join("q.obj"),
        format!(
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn {s} 0 {s}\nvn 0 0 -1\n\
             f 1//1 2//2 3//1\nf 1//3 3//1 4//1\n"
        ),
    )
    .unwrap();
    let quad = [
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]],
        [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
    ];
    std::fs::write(dir.path().join("q.stl"), stl_binary(&quad)).unwrap();
    let d = design_in(
        dir.path(),
        "[meshes]\nplatform = \"q.obj\"\nspindle = { file = \"q.stl\", rotate_deg = [90, 0, 0] }\n",
    )
    .unwrap();
    let loaded = d.meshes.loaded.as_ref().unwrap();
    let obj = loaded.parts[&Solid::Platform].drawable();
    assert_eq!(obj.triangles(), 2);
    // Corner 2 of the first triangle keeps its leaning normal (normalised); the one given
    // against the winding is turned round (to (0, 0, 1), its neighbours' normal); corners
    // with the same point and normal are one vertex (four: the quad's corners).
    let n_at = |i: usize| obj.normals[obj.indices[i] as usize];
    let close = |a: [f32; 3], b: [f32; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-6);
    let lean = [s / (2.0 * 0.6f32).sqrt(), 0.0, s / (2.0 * 0.6f32).sqrt()];
    assert!(close(n_at(1), lean), "{:?}", n_at(1));
    assert!(close(n_at(3), [0.0, 0.0, 1.0]), "{:?}", n_at(3));
    assert_eq!(obj.positions.len(), 4, "{obj:?}");
    // The STL, turned 90° about x: flat, the plane's normal turned (0, 0, 1) → (0, −1, 0).
    let stl = loaded.parts[&Solid::Spindle].drawable();
    assert_eq!(stl.triangles(), 2);
    for n in &stl.normals {
        assert!(close(*n, [0.0, -1.0, 0.0]), "{n:?}");
    }
    assert_eq!(stl.positions.len(), 4);
}

#[test]
fn a_ray_meets_a_mesh_where_it_meets_the_box_it_tessellates() {
    use fullcircle_core::mesh::query;
    use parry3d_f64::math::{Pose, Rot3, Vector};
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("box.stl"),
        stl_binary(&cuboid([-10.0, -20.0, -5.0], [10.0, 20.0, 5.0])),
    )
    .unwrap();
    let d = design_in(dir.path(), "[meshes]\nplatform = \"box.stl\"\n").unwrap();
    let m = &d.meshes.loaded.as_ref().unwrap().parts[&Solid::Platform];
    // Turned 90° about z and moved: its x half-extent (10) now lies along y.
    let pose = Pose::from_parts(
        Vector::new(100.0, 0.0, 0.0),
        Rot3::from_axis_angle(Vector::Z, std::f64::consts::FRAC_PI_2),
    );
    let hit = |o: [f64; 3], d: [f64; 3]| {
        query::ray(m, &pose, Vector::from_array(o), Vector::from_array(d))
    };
    let s = hit([100.0, -50.0, 1.0], [0.0, 1.0, 0.0]).unwrap();
    assert!((s - 40.0).abs() < 1e-9, "{s}");
    // Along x the box is 40 wide: from x = 0 it meets x = 80 (s = 80 for a unit ray, 40
    // for one twice as long).
    let s = hit([0.0, 3.0, -2.0], [2.0, 0.0, 0.0]).unwrap();
    assert!((s - 40.0).abs() < 1e-9, "{s}");
    // From inside it meets the far wall; beside it, nothing.
    let s = hit([100.0, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap();
    assert!((s - 5.0).abs() < 1e-9, "{s}");
    assert_eq!(hit([100.0, 50.0, 6.0], [1.0, 0.0, 0.0]), None);
    assert_eq!(hit([100.0, -50.0, 0.0], [0.0, -1.0, 0.0]), None);
}

#[test]
fn the_sample_cad_parts_are_what_their_generator_makes_closed_and_apart() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/sample-cad");
    let (files, table) = fullcircle_core::mesh::sample::files(&Design::embedded()).unwrap();
    for (name, bytes) in &files {
        let committed = std::fs::read(root.join(name)).unwrap();
        assert!(
            committed == *bytes,
            "assets/sample-cad/{name} is not what mesh::sample makes: run `cargo run -p fullcircle-core --example sample_cad -- assets/sample-cad`"
        );
    }
    let d = Design::from_file(&root.join("design.toml")).unwrap();
    let loaded = d.meshes.loaded.as_ref().unwrap();
    assert_eq!(loaded.parts.len(), table.len());
    for (solid, file) in &table {
        let m = &loaded.parts[solid];
        assert!(m.closed, "{file} is not closed");
        assert!(m.file.ends_with(file.as_str()), "{} vs {file}", m.file);
        assert_eq!(m.drawable().triangles(), m.triangles.len(), "{file}");
    }
    // Every part a mesh where the sample gives one, and no two bodies meet at the nodes of
    // a coarse grid.
    let survey = clearance::survey(&d, GridSize { nr: 8, nz: 5 }, 0.0);
    assert!(survey.hits.is_empty(), "{:?}", survey.hits.first());
    assert!(survey.closest.unwrap().distance_mm > 5.0);
}

#[test]
fn a_mirroring_gltf_node_keeps_its_triangles_facing_out() {
    use base64::Engine as _;
    let dir = tempfile::tempdir().unwrap();
    let data = base64::engine::general_purpose::STANDARD.encode(triangle_bytes());
    // The triangle (0,0,0), (1,0,0), (0,1,0) faces +z; a node scaled by −1 along x
    // mirrors it, and glTF then turns its winding round, so it still faces +z.
    let text = gltf_json(Some(&format!(
        "data:application/octet-stream;base64,{data}"
    )))
    .replace("\"scale\": [2, 2, 2]", "\"scale\": [-1, 1, 1]");
    std::fs::write(dir.path().join("m.gltf"), text).unwrap();
    let d = design_in(
        dir.path(),
        "[meshes]\nplatform = { file = \"m.gltf\", unit = \"m\" }\n",
    )
    .unwrap();
    let m = &d.meshes.loaded.as_ref().unwrap().parts[&Solid::Platform];
    let n = m.drawable().normals[0];
    assert!(n[2] > 0.999, "{n:?}");
}

#[test]
fn a_ground_couples_check_below_a_bound_finds_what_the_full_check_finds_under_it() {
    let dir = tempfile::tempdir().unwrap();
    // The base drum as a mesh, wide enough to come near the links.
    std::fs::write(
        dir.path().join("drum.stl"),
        stl_binary(&cuboid([-160.0, -160.0, -40.0], [160.0, 160.0, -12.0])),
    )
    .unwrap();
    let d = design_in(dir.path(), "[meshes]\nbase = \"drum.stl\"\n").unwrap();
    let ground = |a: Solid, b: Solid| {
        a.body() == clearance::Body::Ground || b.body() == clearance::Body::Ground
    };
    for c in configs(&d) {
        let parts = Parts::new(&d, &c);
        let (hits, closest) = parts.survey_of(0.0, &ground);
        let (best, _) = closest.unwrap();
        // (Just above the closest: a distance found again under another cutoff may differ
        // in its last bits, and one equal to the bound would not replace it anyway.)
        for bound in [
            f64::INFINITY,
            best.distance_mm + 1.0,
            best.distance_mm + 1e-9,
            0.5 * best.distance_mm,
        ] {
            let (h2, c2) = parts.survey_below(0.0, &ground, bound);
            assert_eq!(h2, hits);
            if bound >= best.distance_mm {
                assert_eq!(c2.unwrap().0, best, "bound {bound}");
            } else {
                assert!(c2.is_none(), "bound {bound}: {c2:?}");
            }
        }
    }
}
