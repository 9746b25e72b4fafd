//! The parts as solids (docs/model.md §13) against an independent truth: the capsules'
//! axes are rebuilt here from the kinematics' joint points, the closest distance between
//! two capsules is the closest distance between their axis segments less both radii
//! (computed here with the classic clamped segment–segment solution), and the pairing rule
//! is restated from the module's documentation.

use fullcircle_core::analysis::design_opt;
use fullcircle_core::analysis::workspace::{GridSize, TaskGrid};
use fullcircle_core::clearance::{self, Collision, Parts, Radii, Solid};
use fullcircle_core::design::{ClearanceTable, Design};
use fullcircle_core::kinematics::{self, Configuration, MotorAngles, Pose};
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
fn paired(a: Solid, b: Solid) -> bool {
    let chain = |r: Solid| match r {
        Solid::ActiveLink(i) | Solid::Strut(i, _) => Some(i),
        _ => None,
    };
    match (a, b) {
        (Solid::Axis, Solid::Strut(..)) | (Solid::Strut(..), Solid::Axis) => true,
        (Solid::ActiveLink(x), Solid::ActiveLink(y)) if x.min(y) == 0 && x.max(y) == 1 => false,
        _ => matches!((chain(a), chain(b)), (Some(i), Some(j)) if i != j),
    }
}

/// The solids' axes and radii rebuilt from the joint points (docs/model.md §1, §13).
fn solids(d: &Design, cfg: &Configuration) -> Vec<(Solid, V, V, f64)> {
    let g = cfg.world();
    let r = Radii::of(d);
    let v = |p: &kinematics::Vec3| [p.x, p.y, p.z];
    let top = d.task.z_max.max(d.chain3.pivot_height) + 0.4 * r.column_radius_mm;
    let mut out = vec![(
        Solid::Axis,
        [0.0, 0.0, -0.1 * r.column_radius_mm],
        [0.0, 0.0, top],
        0.25 * r.link_radius_mm.max(4.0),
    )];
    for i in 0..3 {
        out.push((
            Solid::ActiveLink(i),
            v(&g.b[i]),
            v(&g.c[i]),
            r.link_radius_mm,
        ));
        let half = 0.5 * d.platform.joint_spacing * g.n[i];
        for (j, s) in [1.0, -1.0].into_iter().enumerate() {
            out.push((
                Solid::Strut(i, j),
                v(&(g.c[i] + s * half)),
                v(&(g.a[i] + s * half)),
                r.strut_radius_mm,
            ));
        }
    }
    out
}

/// Every paired couple with its surface distance (≥ 0).
fn truth(d: &Design, cfg: &Configuration) -> Vec<(Solid, Solid, f64)> {
    let caps = solids(d, cfg);
    let mut out = Vec::new();
    for (n, &(si, pi, qi, ri)) in caps.iter().enumerate() {
        for &(sj, pj, qj, rj) in &caps[n + 1..] {
            if paired(si, sj) {
                out.push((
                    si,
                    sj,
                    (segment_distance(pi, qi, pj, qj) - ri - rj).max(0.0),
                ));
            }
        }
    }
    out
}

/// Checks the model's collisions against the truth at a clearance. Returns the number of
/// colliding couples.
fn check(d: &Design, cfg: &Configuration, clearance: f64) -> usize {
    let parts = Parts::new(d, cfg);
    let got: Vec<Collision> = parts.collisions(clearance);
    let got_set: BTreeSet<(Solid, Solid)> = got.iter().map(|c| (c.a, c.b)).collect();
    let pairs = truth(d, cfg);
    let mut n = 0;
    for &(a, b, dist) in &pairs {
        // f64 throughout: only a couple within a micrometre of the clearance is left out.
        if (dist - clearance).abs() < 1e-6 {
            continue;
        }
        let expect = dist <= clearance;
        assert_eq!(
            got_set.contains(&(a, b)),
            expect,
            "{} / {}: distance {dist:.6} mm, clearance {clearance} mm",
            a.name(),
            b.name()
        );
        if expect {
            n += 1;
            let c = got.iter().find(|c| (c.a, c.b) == (a, b)).unwrap();
            assert!(
                (c.distance_mm - dist).abs() < 1e-9,
                "{} / {}: reported {} mm, truth {dist:.9} mm",
                a.name(),
                b.name(),
                c.distance_mm
            );
        }
    }
    let paired_set: BTreeSet<(Solid, Solid)> = pairs.iter().map(|&(a, b, _)| (a, b)).collect();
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
                for (k, clearance) in [0.0, 10.0, 40.0, 120.0].into_iter().enumerate() {
                    colliding[k] += check(&d, &cfg, clearance);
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
fn the_default_radii_are_the_design_formulas_and_the_table_overrides_them() {
    let mut d = Design::default();
    let e = d.platform.joint_spacing;
    let r = Radii::of(&d);
    assert_eq!(r.link_radius_mm, (0.12 * e).clamp(2.0, 14.0));
    assert_eq!(r.strut_radius_mm, (0.05 * e).clamp(1.0, 6.0));
    assert_eq!(r.platform_radius_mm, (0.11 * e).clamp(2.0, 11.0));
    assert_eq!(
        r.column_radius_mm,
        (0.12 * d.task.rho_max).clamp(20.0, 80.0)
    );
    // The formulas follow the dimensions (what a design search varies).
    d.platform.joint_spacing = 40.0;
    assert_eq!(Radii::of(&d).link_radius_mm, 0.12 * 40.0);
    d.clearance.strut_radius_mm = Some(7.25);
    assert_eq!(Radii::of(&d).strut_radius_mm, 7.25);
    assert_eq!(Radii::of(&d).link_radius_mm, 0.12 * 40.0);
    // The table is read and written with the design, and checked.
    let text = d.to_toml_string();
    assert!(
        text.contains("[clearance]") && text.contains("strut_radius_mm = 7.25"),
        "{text}"
    );
    assert_eq!(Design::from_toml_str(&text).unwrap(), d);
    assert!(!Design::default().to_toml_string().contains("clearance"));
    let bad = Design::from_toml_str("[clearance]\nlink_radius_mm = -1.0\n").unwrap_err();
    assert!(
        bad.to_string().contains("clearance.link_radius_mm"),
        "{bad}"
    );
    let unknown = Design::from_toml_str("[clearance]\nlink_radius = 3.0\n").unwrap_err();
    assert!(unknown.to_string().contains("link_radius"), "{unknown}");
}

/// The smallest axis distance between a link and a strut of another chain at `cfg`, with
/// the couple, and the smallest surface distance of every other couple at radii `r`.
fn link_strut_contact(d: &Design, cfg: &Configuration) -> (f64, Solid, Solid) {
    let caps = solids(d, cfg);
    let mut best = (f64::INFINITY, Solid::Axis, Solid::Axis);
    for (n, &(si, pi, qi, _)) in caps.iter().enumerate() {
        for &(sj, pj, qj, _) in &caps[n + 1..] {
            let ls = matches!(
                (si, sj),
                (Solid::ActiveLink(_), Solid::Strut(..)) | (Solid::Strut(..), Solid::ActiveLink(_))
            );
            if ls && paired(si, sj) {
                let axes = segment_distance(pi, qi, pj, qj);
                if axes < best.0 {
                    best = (axes, si, sj);
                }
            }
        }
    }
    best
}

/// A design whose task section is one pose, ρ = 50 mm, z = 192 mm, where link 3 passes
/// 7.6 mm from the axis of a strut of chain 2 (every node of its grid lands within 1 µm of
/// it), with a link radius of 6.5 mm and a strut radius that makes that link–strut couple
/// overlap by `delta` mm (negative: a gap). Every other couple stays more than 5 mm apart.
pub fn touching(delta: f64) -> (Design, Solid, Solid) {
    let mut d = Design::default();
    let (rho, z) = (50.0, 192.0);
    d.task.rho_min = rho;
    d.task.rho_max = rho + 1e-3;
    d.task.z_min = z;
    d.task.z_max = z + 1e-3;
    let cfg = kinematics::inverse(
        &d,
        Pose {
            theta0: 0.0,
            rho,
            z,
        },
    )
    .unwrap();
    let (axes, a, b) = link_strut_contact(&d, &cfg);
    d.clearance = ClearanceTable {
        link_radius_mm: Some(6.5),
        strut_radius_mm: Some(axes - 6.5 + delta),
        ..ClearanceTable::default()
    };
    (d, a, b)
}

#[test]
fn a_link_and_a_strut_that_touch_collide_and_a_tenth_of_a_millimetre_less_does_not() {
    let grid = GridSize { nr: 2, nz: 2 };
    let (over, a, b) = touching(0.05);
    let (under, ..) = touching(-0.05);
    let cfg = |d: &Design| {
        kinematics::inverse(
            d,
            Pose {
                theta0: 0.0,
                rho: d.task.rho_min,
                z: d.task.z_min,
            },
        )
        .unwrap()
    };
    // At the pose: exactly the one couple collides when the radius is 0.05 mm past the
    // contact, nothing 0.05 mm short of it.
    let hits = Parts::new(&over, &cfg(&over)).collisions(0.0);
    assert!(
        hits.iter()
            .any(|c| (c.a, c.b) == (a, b) || (c.b, c.a) == (a, b)),
        "{hits:?}"
    );
    // Only link–strut couples touch (the couple, and its mirror image in chains 1 and 2).
    assert!(hits.len() <= 2, "{hits:?}");
    for c in &hits {
        let link_strut = matches!(
            (c.a, c.b),
            (Solid::ActiveLink(_), Solid::Strut(..)) | (Solid::Strut(..), Solid::ActiveLink(_))
        );
        assert!(link_strut, "{hits:?}");
    }
    assert!(Parts::new(&under, &cfg(&under)).collisions(0.0).is_empty());
    check(&over, &cfg(&over), 0.0);
    check(&under, &cfg(&under), 0.0);
    // The sweep and the closest approach over the (one-pose) task section see the same.
    assert_eq!(clearance::sweep(&over, grid, 0.0).len(), 4);
    assert!(clearance::sweep(&under, grid, 0.0).is_empty());
    let closest = clearance::closest(&under, grid).unwrap();
    assert!((closest.distance_mm - 0.05).abs() < 1e-3, "{closest:?}");
    // The design search's check counts the colliding nodes with the same model.
    assert_eq!(design_opt::evaluate(&over, grid, 0.0).check.collisions, 4);
    assert_eq!(design_opt::evaluate(&under, grid, 0.0).check.collisions, 0);
}

#[test]
fn the_sweep_reports_exactly_the_colliding_nodes() {
    let d = Design::default();
    let size = GridSize { nr: 15, nz: 9 };
    let grid = TaskGrid::new(&d, size);
    for clearance in [0.0, 40.0] {
        let hits = clearance::sweep(&d, size, clearance);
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
            let pairs: BTreeSet<(String, String)> = truth(&d, &cfg)
                .into_iter()
                .filter(|&(_, _, dist)| dist <= clearance)
                .map(|(a, b, _)| (a.name(), b.name()))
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

#[test]
fn the_folded_summary_of_a_sweep_equals_the_sweep() {
    // The check-design figures come from a fold of bounded memory: the same count, first
    // colliding node and closest couple as the full survey, on a grid with interference.
    let d = Design::default();
    let size = GridSize { nr: 23, nz: 13 };
    for clearance_mm in [0.0, 20.0, 60.0] {
        let full = clearance::survey(&d, size, clearance_mm);
        let s = clearance::survey_summary(&d, size, clearance_mm);
        assert_eq!(s.colliding, full.hits.len(), "{clearance_mm}");
        assert_eq!(s.first.as_ref(), full.hits.first(), "{clearance_mm}");
        assert_eq!(s.closest, full.closest, "{clearance_mm}");
        if clearance_mm >= 60.0 {
            assert!(s.colliding > 0, "the test needs colliding nodes");
        }
    }
}
