//! The mechanism file of a design (`fullcircle mechanism export`): docs/model.md §1's
//! geometry, §4's 60 primitives and §5's 48 sources, written as format 0.

use super::file::{
    ActuatorSpec, ChainSpec, FollowSpec, HomeSpec, LinkSpec, MechanismFile, ParallelogramSpec,
    PoseSpec, PrimitiveSpec, SourceSpec,
};
use crate::design::Design;
use crate::error_model::sources::{ORIENTATION_SOURCES, POSITION_SOURCES};
use crate::kinematics::{self, Pose};
use std::collections::BTreeMap;

const R: [f64; 3] = [1.0, 0.0, 0.0];
const T: [f64; 3] = [0.0, 1.0, 0.0];
const Z: [f64; 3] = [0.0, 0.0, 1.0];
const AXES: [(&str, [f64; 3]); 3] = [("r", R), ("t", T), ("z", Z)];

/// The home pose of a design's file: the middle of its task section at θ0 = 0, else the
/// reachable node of a 21 × 11 grid nearest to it.
fn home(design: &Design) -> Result<kinematics::Configuration, String> {
    let t = &design.task;
    let (rm, zm) = (0.5 * (t.rho_min + t.rho_max), 0.5 * (t.z_min + t.z_max));
    let mut nodes: Vec<(f64, f64)> = vec![(rm, zm)];
    for a in 0..21 {
        for b in 0..11 {
            nodes.push((
                t.rho_min + (t.rho_max - t.rho_min) * a as f64 / 20.0,
                t.z_min + (t.z_max - t.z_min) * b as f64 / 10.0,
            ));
        }
    }
    let dist = |(r, z): &(f64, f64)| {
        ((r - rm) / (t.rho_max - t.rho_min)).powi(2) + ((z - zm) / (t.z_max - t.z_min)).powi(2)
    };
    nodes[1..].sort_by(|a, b| dist(a).total_cmp(&dist(b)));
    nodes
        .iter()
        .find_map(|&(rho, z)| {
            kinematics::inverse(
                design,
                Pose {
                    theta0: 0.0,
                    rho,
                    z,
                },
            )
            .ok()
        })
        .ok_or_else(|| "no node of the design's task section is reachable: no home pose".into())
}

#[allow(clippy::too_many_arguments)]
fn chain(
    name: &str,
    mount: &str,
    pivot: [f64; 3],
    axis: [f64; 3],
    range: [f64; 2],
    lengths: (f64, f64, f64),
    attach: [f64; 3],
    line: [f64; 3],
) -> ChainSpec {
    let (l1, l2, e) = lengths;
    ChainSpec {
        name: name.into(),
        mount: mount.into(),
        actuator: ActuatorSpec {
            kind: "revolute".into(),
            pivot_mm: pivot,
            axis,
            zero: R,
            range_deg: range,
        },
        link: LinkSpec {
            length_mm: l1,
            joint_line: line,
        },
        parallelogram: ParallelogramSpec {
            joint: "spherical".into(),
            spacing_mm: e,
            strut_mm: l2,
            attach_mm: attach,
            joint_line: line,
        },
        beta_max_deg: None,
        beta_min_deg: None,
    }
}

/// The 20 primitives of one chain (docs/model.md §4), named as `exact --errors` names them.
fn primitives(chain: &str) -> Vec<PrimitiveSpec> {
    let mut out = Vec::new();
    let mut push = |name: String, kind: &str, axis: Option<[f64; 3]>, strut: Option<u8>| {
        out.push(PrimitiveSpec {
            name: format!("{chain}.{name}"),
            chain: chain.into(),
            kind: kind.into(),
            axis,
            strut,
        })
    };
    for (prefix, kind) in [("db", "pivot.offset"), ("uB", "pivot.rotation")] {
        for (a, dir) in AXES {
            push(format!("{prefix}_{a}"), kind, Some(dir), None);
        }
    }
    push("dl1".into(), "link.length", None, None);
    for (a, dir) in AXES {
        push(format!("uC_{a}"), "link_joints.rotation", Some(dir), None);
    }
    push("deC".into(), "link_joints.spacing", None, None);
    for (prefix, kind) in [
        ("da", "platform_joints.offset"),
        ("uA", "platform_joints.rotation"),
    ] {
        for (a, dir) in AXES {
            push(format!("{prefix}_{a}"), kind, Some(dir), None);
        }
    }
    push("deA".into(), "platform_joints.spacing", None, None);
    push("dl2_1".into(), "strut.length", None, Some(1));
    push("dl2_2".into(), "strut.length", None, Some(2));
    out
}

/// The 16 sources of chain `i` (0-based) as combinations of its primitives (docs/model.md
/// §5): position sources first, then orientation sources, by the model's names.
fn sources(i: usize) -> (Vec<SourceSpec>, Vec<SourceSpec>) {
    let c = format!("chain{}", i + 1);
    let of = |terms: &[(&str, f64)]| -> BTreeMap<String, f64> {
        terms
            .iter()
            .map(|(n, k)| (format!("{c}.{n}"), *k))
            .collect()
    };
    let src = |name: &str, group: &str, of| SourceSpec {
        name: name.into(),
        group: group.into(),
        of,
    };
    let p = &POSITION_SOURCES[11 * i..11 * i + 11];
    let mut position = vec![src(p[0], "position", of(&[("dl2_1", 0.5), ("dl2_2", 0.5)]))];
    for (k, a) in ["r", "t", "z"].iter().enumerate() {
        position.push(src(p[1 + k], "position", of(&[(&format!("db_{a}"), 1.0)])));
    }
    for (k, a) in ["r", "t", "z"].iter().enumerate() {
        position.push(src(p[4 + k], "position", of(&[(&format!("da_{a}"), 1.0)])));
    }
    position.push(src(p[7], "position", of(&[("dl1", 1.0)])));
    for (k, a) in ["r", "t", "z"].iter().enumerate() {
        position.push(src(p[8 + k], "position", of(&[(&format!("uB_{a}"), 1.0)])));
    }
    let o = &ORIENTATION_SOURCES[5 * i..5 * i + 5];
    let mut orientation = vec![
        src(o[0], "orientation", of(&[("dl2_1", 1.0), ("dl2_2", -1.0)])),
        src(o[1], "orientation", of(&[("deC", 1.0), ("deA", -1.0)])),
    ];
    for (k, a) in ["r", "t", "z"].iter().enumerate() {
        let terms = [
            (format!("uB_{a}"), 1.0),
            (format!("uC_{a}"), 1.0),
            (format!("uA_{a}"), -1.0),
        ];
        let terms: Vec<(&str, f64)> = terms.iter().map(|(n, k)| (n.as_str(), *k)).collect();
        orientation.push(src(o[2 + k], "orientation", of(&terms)));
    }
    (position, orientation)
}

/// The mechanism file of a design: the home pose at θ0 = 0 in the middle of its task
/// section (or the reachable node nearest to it).
pub fn export(design: &Design) -> Result<MechanismFile, String> {
    let home = home(design)?;
    let p = home.pose.xyz();
    let e = design.e();
    let mut chains = vec![
        chain(
            "chain1",
            "base",
            [0.0; 3],
            Z,
            [0.0, 180.0],
            (design.l1(), design.l2(), e),
            [0.0, design.l0(), 0.0],
            Z,
        ),
        chain(
            "chain2",
            "base",
            [0.0; 3],
            Z,
            [180.0, 360.0],
            (design.l1(), design.l2(), e),
            [0.0, -design.l0(), 0.0],
            Z,
        ),
        chain(
            "chain3",
            "carrier",
            [0.0, 0.0, design.h()],
            [0.0, -1.0, 0.0],
            [0.0, 180.0],
            (design.l13(), design.l23(), e),
            [-design.s(), 0.0, design.b0()],
            T,
        ),
    ];
    chains[0].beta_max_deg = Some(design.limits.beta12_max_deg);
    chains[1].beta_max_deg = Some(design.limits.beta12_max_deg);
    chains[2].beta_min_deg = Some(design.limits.beta3_min_deg);
    let mut primitive = Vec::new();
    let (mut position, mut orientation) = (Vec::new(), Vec::new());
    for i in 0..3 {
        primitive.extend(primitives(&format!("chain{}", i + 1)));
        let (p, o) = sources(i);
        position.extend(p);
        orientation.extend(o);
    }
    position.extend(orientation);
    Ok(MechanismFile {
        format: super::FORMAT,
        name: design.name.clone(),
        description: "exported by fullcircle mechanism export: docs/model.md §1's geometry, §4's primitives, §5's sources".into(),
        pose: PoseSpec {
            kind: "cylindrical".into(),
        },
        home: HomeSpec {
            position_mm: [p.x, p.y, p.z],
            motors_deg: home.motors().0.map(f64::to_degrees).to_vec(),
        },
        follow: vec![FollowSpec {
            name: "carrier".into(),
            kind: "azimuth".into(),
        }],
        chain: chains,
        primitive,
        source: position,
    })
}
