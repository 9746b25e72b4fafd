//! `--mechanism FILE` on `ik`, `fk` and `errmap` (the numeric engine, docs/mechanisms.md) and
//! `mechanism export`: the same JSON shapes as the closed-form commands.

use super::poses::{ChainRow, pose_text};
use super::table::Table;
use super::{Report, parse_triple};
use anyhow::{Context, Result, anyhow, bail};
use fullcircle::analysis::allocation;
use fullcircle::analysis::correlation::Correlation;
use fullcircle::design::Design;
use fullcircle::generic::{self, Mechanism, Solution, SourceGroup, degrees};
use fullcircle::json::wrapped_deg;
use serde_json::{Value, json};
use std::path::Path;

/// Reads and checks a mechanism file (bounded like every input file).
pub(super) fn load(path: &Path) -> Result<Mechanism> {
    let text = fullcircle::files::read_text(path, fullcircle::files::INPUT_LIMIT)
        .with_context(|| format!("--mechanism '{}'", path.display()))?;
    Mechanism::from_toml(&text).map_err(|e| anyhow!("--mechanism '{}': {e}", path.display()))
}

fn solve_pose(m: &Mechanism, text: &str) -> Result<Solution> {
    let [x, y, z] = parse_triple("--pose", text)?;
    m.ik(fullcircle::kinematics::Vec3::new(x, y, z), None)
        .map_err(|e| anyhow!("--pose {text}: {e}"))
}

/// The pose and chains of a solution, as `ik --json` writes a configuration.
fn configuration_json(m: &Mechanism, sol: &Solution) -> Value {
    let c = m.configuration(sol);
    let r = m.report(sol);
    let p = sol.position;
    json!({
        "theta0_deg": wrapped_deg(c.pose.theta0),
        "rho_mm": c.pose.rho,
        "z_mm": p.z,
        "x_mm": p.x,
        "y_mm": p.y,
        "phi_deg": sol.motors.map(wrapped_deg),
        "theta_deg": r.theta.map(wrapped_deg),
        "beta_deg": r.beta.map(f64::to_degrees),
        "beta_ok": r.beta_ok,
        "mechanism": m.name(),
    })
}

fn configuration_text(m: &Mechanism, sol: &Solution) -> String {
    let c = m.configuration(sol);
    let r = m.report(sol);
    let rows: Vec<ChainRow> = m
        .chain_names()
        .iter()
        .zip(m.beta_limits())
        .enumerate()
        .map(|(i, (name, (lo, hi)))| ChainRow {
            chain: name.to_string(),
            theta_deg: wrapped_deg(r.theta[i]),
            phi_deg: wrapped_deg(sol.motors[i]),
            beta_deg: r.beta[i].to_degrees(),
            limit: match (lo, hi) {
                (Some(lo), Some(hi)) => format!("{} to {}", degrees(lo), degrees(hi)),
                (Some(lo), None) => format!("≥ {}", degrees(lo)),
                (None, Some(hi)) => format!("≤ {}", degrees(hi)),
                (None, None) => "none".into(),
            },
            ok: r.beta_ok[i],
        })
        .collect();
    let note = format!("   (mechanism '{}', numeric engine)", m.name());
    pose_text(&sol.position, c.pose.theta0, c.pose.rho, &note, &rows)
}

/// `ik --mechanism FILE --pose x,y,z`.
pub(super) fn ik(m: &Mechanism, pose: &str) -> Result<Report> {
    let sol = solve_pose(m, pose)?;
    Ok(Report {
        json: configuration_json(m, &sol),
        text: configuration_text(m, &sol),
    })
}

/// `fk --mechanism FILE --angles φ1,φ2,φ3`.
pub(super) fn fk(m: &Mechanism, angles: &str) -> Result<Report> {
    let deg = parse_triple("--angles", angles)?;
    if deg.iter().any(|d| d.abs() > 1e9) {
        bail!("--angles '{angles}': angles beyond ±1e9 degrees are not meaningful");
    }
    let sol = m
        .fk(deg.map(f64::to_radians))
        .map_err(|e| anyhow!("--angles {angles}: {e}"))?;
    let c = configuration_json(m, &sol);
    let json = json!({
        "x_mm": c["x_mm"],
        "y_mm": c["y_mm"],
        "z_mm": c["z_mm"],
        "theta0_deg": c["theta0_deg"],
        "rho_mm": c["rho_mm"],
        "theta_deg": c["theta_deg"],
        "beta_deg": c["beta_deg"],
        "beta_ok": c["beta_ok"],
        "mechanism": m.name(),
    });
    Ok(Report {
        json,
        text: configuration_text(m, &sol),
    })
}

/// `errmap --mechanism FILE --pose x,y,z`: the numeric maps; for a file with the 48 sources
/// of docs/model.md §5 exactly `errmap`'s report (and its ellipsoid with `--tolerances`).
pub(super) fn errmap(
    m: &Mechanism,
    pose: &str,
    set: Option<&allocation::ToleranceSet>,
    position_sigma: f64,
    correlation: &Correlation,
) -> Result<Report> {
    super::errmap::check_position_sigma(position_sigma)?;
    let sol = solve_pose(m, pose)?;
    let maps = m.maps(&sol).map_err(|e| anyhow!("--pose {pose}: {e}"))?;
    let config = m.configuration(&sol);
    let mut report = match maps.to_error_maps(m) {
        Some(model) => {
            let mut r = super::errmap::report(&config, &model, set, position_sigma, correlation);
            r.text = format!("mechanism '{}' (numeric engine)\n{}", m.name(), r.text);
            r
        }
        None if set.is_some() => bail!(
            "--tolerances: mechanism '{}' does not have the 48 sources of docs/model.md §5, which a tolerance set is given for",
            m.name()
        ),
        None => general_report(m, &config, &maps),
    };
    report.json["mechanism"] = json!(m.name());
    report.json["lumping_residual"] = json!(maps.lumping_residual);
    if maps.lumping_residual > 1e-9 {
        report.text.push_str(&format!(
            "\nwarning: the file's sources carry the primitives' first-order effect only to {:.3e} of the largest entry: its source columns are a least-squares fit\n",
            maps.lumping_residual
        ));
    }
    Ok(report)
}

/// The maps of a file whose sources are its own: the same shapes, its names.
fn general_report(
    m: &Mechanism,
    config: &fullcircle::kinematics::Configuration,
    maps: &generic::NumericMaps,
) -> Report {
    let (orientation, position) = maps.split(m);
    let names: Vec<&str> = m.sources().iter().map(|s| s.name.as_str()).collect();
    let orient_names: Vec<&str> = m
        .sources()
        .iter()
        .filter(|s| s.group == SourceGroup::Orientation)
        .map(|s| s.name.as_str())
        .collect();
    let (tol_r, tol_t) = (1e-12 * position.amax(), 1e-12 * orientation.amax());
    let mut k_or = 0;
    let mut inert = Vec::new();
    for (k, s) in m.sources().iter().enumerate() {
        let pos_zero = position.column(k).amax() <= tol_r;
        let zero = if s.group == SourceGroup::Orientation {
            k_or += 1;
            pos_zero && orientation.column(k_or - 1).amax() <= tol_t
        } else {
            pos_zero
        };
        if zero {
            inert.push(s.name.as_str());
        }
    }
    let rows = |j: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..3)
            .map(|r| (0..j.ncols()).map(|c| j[(r, c)]).collect())
            .collect()
    };
    // The task frame's axes: the local radial frame, or the world's for a platform that
    // never turns.
    let axes = match m.kind() {
        generic::PoseKind::Cylindrical => ["r", "t", "z"],
        generic::PoseKind::Cartesian => ["x", "y", "z"],
    };
    let json = json!({
        "pose": {"theta0_deg": wrapped_deg(config.pose.theta0), "rho_mm": config.pose.rho, "z_mm": config.pose.z},
        "orientation": {"rows": axes.map(|a| format!("theta_{a}")), "sources": orient_names, "J": rows(&orientation)},
        "position": {"rows": axes.map(|a| format!("dr_{a}")), "sources": names, "J": rows(&position)},
        "inert_here": inert,
    });
    let mut text = format!(
        "first-order error maps of mechanism '{}' (numeric engine) at θ0 = {:.4}°, ρ = {:.4} mm, z = {:.4} mm (task frame {})\n\n",
        m.name(),
        wrapped_deg(config.pose.theta0),
        config.pose.rho,
        config.pose.z,
        axes.join(", ")
    );
    for (title, j, names) in [
        (
            "orientation J_θ (µrad per source unit)",
            &orientation,
            &orient_names,
        ),
        ("position J_r (µm per source unit)", &position, &names),
    ] {
        text.push_str(title);
        text.push('\n');
        let mut t = Table::new(&["source", axes[0], axes[1], axes[2]]);
        for (c, name) in names.iter().enumerate() {
            t.row(vec![
                name.to_string(),
                format!("{:.6}", j[(0, c)]),
                format!("{:.6}", j[(1, c)]),
                format!("{:.6}", j[(2, c)]),
            ]);
        }
        text.push_str(&t.render());
        text.push('\n');
    }
    Report { json, text }
}

/// `mechanism export [--out FILE.toml]`: the design's mechanism file.
pub(super) fn export(design: &Design, out: Option<&Path>) -> Result<Report> {
    let file = generic::export(design).map_err(|e| anyhow!("mechanism export: {e}"))?;
    let text = file.to_toml();
    // What is written must read back (the file's own checks, its home closed).
    let m = Mechanism::from_toml(&text).map_err(|e| anyhow!("mechanism export: {e}"))?;
    let mut json = json!({
        "mechanism": m.name(),
        "format": generic::FORMAT,
        "primitives": m.primitive_names().len(),
        "sources": m.sources().len(),
    });
    match out {
        Some(path) => {
            fullcircle::files::write_atomic(path, text.as_bytes())
                .with_context(|| format!("--out '{}'", path.display()))?;
            json["out"] = json!(path.display().to_string());
            Ok(Report {
                text: format!(
                    "wrote the mechanism file of '{}' to {} ({} primitives, {} sources)\n",
                    m.name(),
                    path.display(),
                    m.primitive_names().len(),
                    m.sources().len()
                ),
                json,
            })
        }
        None => {
            json["toml"] = json!(text);
            Ok(Report { json, text })
        }
    }
}
