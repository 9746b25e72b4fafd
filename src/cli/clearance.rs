//! `fullcircle clearance`: at one configuration, every checked couple of parts with its
//! distance and two closest points, or the one couple named (docs/cli.md "clearance").

use super::Report;
use anyhow::{Result, anyhow, bail};
use fullcircle::clearance::{Parts, Solid};
use fullcircle::design::Design;
use fullcircle::kinematics::Configuration;
use serde_json::json;

/// The couples of `design` at `config`: all (closest first), or the two parts `parts`
/// names (`A,B`, stable ids).
pub fn clearance(design: &Design, config: &Configuration, parts: Option<&str>) -> Result<Report> {
    let solids = Parts::new(design, config);
    let rows = match parts {
        None => solids.clearances(),
        Some(text) => {
            let ids: Vec<&str> = text.split(',').map(str::trim).collect();
            let [a, b] = ids[..] else {
                bail!("--parts '{text}': give two part ids, A,B");
            };
            let solid = |id: &str| {
                Solid::from_id(id).ok_or_else(|| {
                    let all: Vec<String> = Solid::ALL.iter().map(Solid::id).collect();
                    anyhow!(
                        "--parts '{text}': unknown part id '{id}'; the ids are {}",
                        all.join(", ")
                    )
                })
            };
            let (a, b) = (solid(a)?, solid(b)?);
            vec![
                solids
                    .between(a, b)
                    .map_err(|e| anyhow!("--parts '{text}': {e}"))?,
            ]
        }
    };
    let kind = |c: &fullcircle::clearance::Collision| {
        if solids.is_mesh(c.a) || solids.is_mesh(c.b) {
            "mesh"
        } else {
            "primitive"
        }
    };
    let pairs: Vec<_> = rows
        .iter()
        .map(|(c, [p, q])| {
            json!({
                "a": c.a.id(),
                "b": c.b.id(),
                "distance_mm": c.distance_mm,
                "points_mm": [[p.x, p.y, p.z], [q.x, q.y, q.z]],
                "solids": kind(c),
            })
        })
        .collect();
    let p = config.world().p;
    let phi = config.motors().0.map(f64::to_degrees);
    let mut text = format!(
        "clearance at φ = ({:.3}, {:.3}, {:.3})°, P = ({:.3}, {:.3}, {:.3}) mm: {} couples\n",
        phi[0],
        phi[1],
        phi[2],
        p.x,
        p.y,
        p.z,
        rows.len()
    );
    for (c, [p, q]) in &rows {
        text.push_str(&format!(
            "{:>10.3} mm  {} – {}  ({}; ({:.3}, {:.3}, {:.3}) to ({:.3}, {:.3}, {:.3}))\n",
            c.distance_mm,
            c.a.name(),
            c.b.name(),
            kind(c),
            p.x,
            p.y,
            p.z,
            q.x,
            q.y,
            q.z
        ));
    }
    Ok(Report {
        json: json!({
            "angles_deg": phi,
            "pose_mm": [p.x, p.y, p.z],
            "pairs": pairs,
        }),
        text,
    })
}
