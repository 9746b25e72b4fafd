//! The mechanism file of a design (`fullcircle mechanism export`): docs/model.md §1's
//! geometry, §4's 60 primitives and §5's 48 sources, written as format 0.

use super::file::{
    ActuatorSpec, ChainSpec, FollowSpec, HomeSpec, LinkSpec, MechanismFile, ParallelogramSpec,
    PoseSpec, PrimitiveSpec, SourceSpec,
};
use crate::design::Design;
use crate::error_model::exact::{ChainPrimitives, PrimitiveErrors};
use crate::error_model::sources::{N_POSITION, N_SOURCES, all_sources};
use crate::kinematics::{self, Pose};
use nalgebra::DMatrix;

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

/// What the primitive of `exact --errors` named `name` (`db_r`, …, `dl2_2`) moves.
fn primitive(chain: &str, name: &str) -> PrimitiveSpec {
    let axis = |a: &str| AXES.iter().find(|(n, _)| *n == a).map(|(_, d)| *d);
    let (kind, axis, strut) = match name.split_once('_') {
        Some(("db", a)) => ("pivot.offset", axis(a), None),
        Some(("uB", a)) => ("pivot.rotation", axis(a), None),
        Some(("uC", a)) => ("link_joints.rotation", axis(a), None),
        Some(("da", a)) => ("platform_joints.offset", axis(a), None),
        Some(("uA", a)) => ("platform_joints.rotation", axis(a), None),
        Some(("dl2", j)) => ("strut.length", None, j.parse().ok()),
        _ => match name {
            "dl1" => ("link.length", None, None),
            "deC" => ("link_joints.spacing", None, None),
            "deA" => ("platform_joints.spacing", None, None),
            other => unreachable!("a primitive of docs/model.md §4: {other}"),
        },
    };
    PrimitiveSpec {
        name: format!("{chain}.{name}"),
        chain: chain.into(),
        kind: kind.into(),
        axis,
        strut,
    }
}

/// The primitives of docs/model.md §4 by name (`chain1.db_r`, …, in `exact --errors`'
/// order) and the coefficients of §5's sources on them (sources × primitives, in the maps'
/// order): `PrimitiveErrors::sources` of each primitive alone.
pub(crate) fn model_combination() -> (Vec<String>, DMatrix<f64>) {
    let per_chain = ChainPrimitives::default().values().len();
    let mut names = Vec::new();
    let mut s = DMatrix::zeros(N_SOURCES, 3 * per_chain);
    for i in 0..3 {
        for k in 0..per_chain {
            let mut e = PrimitiveErrors::default();
            let values = e.chain_mut(i).values_mut();
            *values[k].1 = 1.0;
            let name = values[k].0;
            let col = names.len();
            names.push(format!("chain{}.{name}", i + 1));
            for (r, v) in e.sources().iter().enumerate() {
                s[(r, col)] = *v;
            }
        }
    }
    (names, s)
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
    let (names, combination) = model_combination();
    let primitive: Vec<PrimitiveSpec> = names
        .iter()
        .map(|n| {
            let (chain, name) = n.split_once('.').expect("chainN.name");
            primitive(chain, name)
        })
        .collect();
    let source: Vec<SourceSpec> = all_sources()
        .enumerate()
        .map(|(r, name)| SourceSpec {
            name: name.into(),
            group: if r < N_POSITION {
                "position"
            } else {
                "orientation"
            }
            .into(),
            of: names
                .iter()
                .enumerate()
                .filter(|(c, _)| combination[(r, *c)] != 0.0)
                .map(|(c, n)| (n.clone(), combination[(r, c)]))
                .collect(),
        })
        .collect();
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
        source,
    })
}
