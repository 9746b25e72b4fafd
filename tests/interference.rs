//! Interference checks against an independent truth: the closest distance between two
//! capsules is the closest distance between their axis segments less both radii
//! (computed here in f64 with the classic clamped segment–segment solution), and the
//! pairing rule is restated from the module's documentation.

use fullcircle::analysis::workspace::{GridSize, TaskGrid};
use fullcircle::design::Design;
use fullcircle::kinematics::{self, MotorAngles, Pose};
use fullcircle::scene::interference::{self, Collision};
use fullcircle::scene::{Role, Scene, Shape};
use std::collections::BTreeSet;

type V = [f64; 3];
/// A colliding node of a sweep: ρ, z and the pairs' names.
type Node = (f64, f64, BTreeSet<(String, String)>);

fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn at(p: V, d: V, t: f64) -> V {
    [p[0] + t * d[0], p[1] + t * d[1], p[2] + t * d[2]]
}

/// Closest distance between segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision
/// Detection, §5.1.9).
fn segment_distance(p1: V, q1: V, p2: V, q2: V) -> f64 {
    let (d1, d2, r) = (sub(q1, p1), sub(q2, p2), sub(p1, p2));
    let (a, e, f) = (dot(d1, d1), dot(d2, d2), dot(d2, r));
    let (s, t);
    if a <= 1e-12 && e <= 1e-12 {
        return dot(r, r).sqrt();
    }
    if a <= 1e-12 {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = dot(d1, r);
        if e <= 1e-12 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = dot(d1, d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 1e-12 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    let d = sub(at(p1, d1, s), at(p2, d2, t));
    dot(d, d).sqrt()
}

/// Links and struts of different chains; struts against the axis; never link 1 with
/// link 2, nor link 3 with the axis it is pinned on.
fn paired(a: Role, b: Role) -> bool {
    let chain = |r: Role| match r {
        Role::ActiveLink(i) | Role::Strut(i, _) => Some(i),
        _ => None,
    };
    match (a, b) {
        (Role::Axis, Role::Strut(..)) | (Role::Strut(..), Role::Axis) => true,
        (Role::ActiveLink(x), Role::ActiveLink(y)) if x.min(y) == 0 && x.max(y) == 1 => false,
        _ => matches!((chain(a), chain(b)), (Some(i), Some(j)) if i != j),
    }
}

/// Every paired capsule pair of a scene with its surface distance (≥ 0).
fn truth(scene: &Scene) -> Vec<(usize, usize, f64)> {
    let caps: Vec<(usize, Role, V, V, f64)> = scene
        .parts
        .iter()
        .enumerate()
        .filter_map(|(i, p)| match p.shape {
            Shape::Cylinder { a, b, radius }
                if matches!(p.role, Role::ActiveLink(_) | Role::Strut(..) | Role::Axis) =>
            {
                let v = |x: glam::Vec3| [x.x as f64, x.y as f64, x.z as f64];
                Some((i, p.role, v(a), v(b), radius as f64))
            }
            _ => None,
        })
        .collect();
    let mut out = Vec::new();
    for (n, &(i, ri, pi, qi, rad_i)) in caps.iter().enumerate() {
        for &(j, rj, pj, qj, rad_j) in &caps[n + 1..] {
            if paired(ri, rj) {
                let d = (segment_distance(pi, qi, pj, qj) - rad_i - rad_j).max(0.0);
                out.push((i, j, d));
            }
        }
    }
    out
}

/// Checks `collisions` against the truth at a clearance; pairs within 0.01 mm of the
/// clearance are left out (f32 geometry). Returns the number of colliding pairs.
fn check(scene: &Scene, clearance: f64) -> usize {
    let got: Vec<Collision> = interference::collisions(scene, clearance as f32);
    let got_set: BTreeSet<(usize, usize)> = got.iter().map(|c| (c.a, c.b)).collect();
    for c in &got {
        assert_eq!(c.names.0, scene.parts[c.a].name);
        assert_eq!(c.names.1, scene.parts[c.b].name);
    }
    let pairs = truth(scene);
    let mut n = 0;
    for &(i, j, d) in &pairs {
        if (d - clearance).abs() < 0.01 {
            continue;
        }
        let expect = d <= clearance;
        assert_eq!(
            got_set.contains(&(i, j)),
            expect,
            "{} / {}: distance {d:.3} mm, clearance {clearance} mm",
            scene.parts[i].name,
            scene.parts[j].name
        );
        if expect {
            n += 1;
            let c = got.iter().find(|c| (c.a, c.b) == (i, j)).unwrap();
            assert!(
                (c.distance_mm as f64 - d).abs() < 0.01,
                "{} / {}: reported {} mm, truth {d:.4} mm",
                c.names.0,
                c.names.1,
                c.distance_mm
            );
        }
    }
    // Nothing reported that the truth does not list as paired.
    let paired_set: BTreeSet<(usize, usize)> = pairs.iter().map(|&(i, j, _)| (i, j)).collect();
    assert!(
        got_set.is_subset(&paired_set),
        "an unpaired part was checked"
    );
    n
}

#[test]
fn collisions_match_the_capsule_distances_over_motor_space() {
    let d = Design::default();
    let mut colliding = [0usize; 4];
    let mut configs = 0;
    for a in (0..360).step_by(15) {
        for b in (0..360).step_by(15) {
            for c in (0..360).step_by(15) {
                let m = MotorAngles([a, b, c].map(|x: i32| (x as f64).to_radians()));
                let Ok(cfg) = kinematics::forward(&d, m) else {
                    continue;
                };
                configs += 1;
                let scene = Scene::new(&d, &cfg, None);
                for (k, clearance) in [0.0, 10.0, 40.0, 120.0].into_iter().enumerate() {
                    colliding[k] += check(&scene, clearance);
                }
            }
        }
    }
    assert!(configs > 1000, "only {configs} reachable configurations");
    // The wide clearances find pairs, so both sides of the comparison were exercised.
    assert!(
        colliding[2] > 0 && colliding[3] > colliding[2],
        "{colliding:?}"
    );
}

#[test]
fn overlapping_capsules_collide_at_zero_clearance() {
    let d = Design::default();
    let cfg = kinematics::inverse(
        &d,
        Pose {
            theta0: 0.3,
            rho: 450.0,
            z: 100.0,
        },
    )
    .unwrap();
    let mut scene = Scene::new(&d, &cfg, None);
    assert!(interference::collisions(&scene, 0.0).is_empty());
    // Lay strut 3.1 across active link 1's middle.
    let link1 = scene
        .parts
        .iter()
        .position(|p| p.role == Role::ActiveLink(0))
        .unwrap();
    let strut31 = scene
        .parts
        .iter()
        .position(|p| p.role == Role::Strut(2, 0))
        .unwrap();
    let Shape::Cylinder { a, b, .. } = scene.parts[link1].shape else {
        panic!("link 1 is a cylinder")
    };
    let mid = 0.5 * (a + b);
    let across = (b - a).cross(glam::Vec3::Z).normalize() * 100.0;
    if let Shape::Cylinder { a, b, .. } = &mut scene.parts[strut31].shape {
        *a = mid - across;
        *b = mid + across;
    }
    let hits = interference::collisions(&scene, 0.0);
    assert_eq!(hits.len(), 1, "{hits:?}");
    assert_eq!((hits[0].a, hits[0].b), (link1, strut31));
    assert_eq!(hits[0].distance_mm, 0.0);
    check(&scene, 0.0);
}

#[test]
fn the_sweep_reports_exactly_the_colliding_nodes() {
    let d = Design::default();
    let size = GridSize { nr: 15, nz: 9 };
    let grid = TaskGrid::new(&d, size);
    for clearance in [0.0f32, 40.0] {
        let hits = interference::sweep(&d, size, clearance);
        let mut expected: Vec<Node> = Vec::new();
        for k in 0..size.nodes() {
            let (rho, z) = grid.point(k);
            let Ok(cfg) = kinematics::inverse(
                &d,
                Pose {
                    theta0: 0.0,
                    rho,
                    z,
                },
            ) else {
                continue;
            };
            let scene = Scene::new(&d, &cfg, None);
            let pairs: BTreeSet<(String, String)> = truth(&scene)
                .into_iter()
                .filter(|&(_, _, dist)| dist <= clearance as f64)
                .map(|(i, j, _)| (scene.parts[i].name.clone(), scene.parts[j].name.clone()))
                .collect();
            if !pairs.is_empty() {
                expected.push((rho, z, pairs));
            }
        }
        let got: Vec<Node> = hits
            .into_iter()
            .map(|h| (h.rho, h.z, h.pairs.into_iter().collect()))
            .collect();
        expected.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        assert_eq!(got, expected, "clearance {clearance} mm");
        if clearance > 0.0 {
            assert!(
                !got.is_empty(),
                "40 mm of clearance finds the links' pivots"
            );
        } else {
            // The default design is free of interference on its task section.
            assert!(got.is_empty(), "{got:?}");
        }
    }
}
