//! `errmap`: the first-order maps at one pose, with the position error's covariance and 3σ
//! ellipsoid for a tolerance set.

use super::poses::wrapped_deg;
use super::table::Table;
use super::{Report, maps_at, pose_config};
use anyhow::{Result, bail};
use fullcircle::analysis::allocation;
use fullcircle::analysis::correlation::Correlation;
use fullcircle::design::Design;
use fullcircle::error_model::ErrorMaps;
use fullcircle::error_model::sources::{self, N_ORIENTATION, N_POSITION, N_SOURCES};
use fullcircle::kinematics::Configuration;
use serde_json::json;

/// `--position-sigma`: a finite number ≥ 0.
pub(super) fn check_position_sigma(position_sigma: f64) -> Result<()> {
    if !(position_sigma.is_finite() && position_sigma >= 0.0) {
        bail!("--position-sigma {position_sigma}: must be a finite number ≥ 0");
    }
    Ok(())
}

pub(super) fn errmap(
    design: &Design,
    pose: &str,
    set: Option<&allocation::ToleranceSet>,
    position_sigma: f64,
    correlation: &Correlation,
) -> Result<Report> {
    check_position_sigma(position_sigma)?;
    let config = pose_config(design, pose)?;
    let maps = maps_at(design, &config, &format!("--pose {pose}"))?;
    Ok(report(&config, &maps, set, position_sigma, correlation))
}

/// The `errmap` report of maps at a configuration: `J_θ`, `J_r`, the inert sources, and with
/// a tolerance set the position error's covariance and 3σ ellipsoid.
pub(super) fn report(
    config: &Configuration,
    maps: &ErrorMaps,
    set: Option<&allocation::ToleranceSet>,
    position_sigma: f64,
    correlation: &Correlation,
) -> Report {
    let zero = maps.zero_columns();
    let json = fullcircle::json::error_maps(config, maps);
    let ellipsoid = set.map(|s| {
        fullcircle::analysis::contributions::PositionEllipsoid::of_correlated(
            maps,
            &config.frame,
            &s.sigma,
            position_sigma,
            correlation,
        )
    });
    let mut json = json;
    if set.is_some() && !correlation.is_independent() {
        json["correlation"] = correlation.json();
    }
    if let Some(e) = &ellipsoid {
        let m = |c: &nalgebra::Matrix3<f64>| -> Vec<Vec<f64>> {
            (0..3)
                .map(|r| (0..3).map(|k| c[(r, k)]).collect())
                .collect()
        };
        json["covariance_um2"] = json!(m(&e.covariance_um2));
        json["covariance_local_um2"] = json!(m(&e.covariance_local_um2));
        json["position_sigma"] = json!(position_sigma);
        json["ellipsoid"] = json!({
            "axes_um": e.axes_um,
            "directions": e.directions.iter().map(|d| [d.x, d.y, d.z]).collect::<Vec<_>>(),
        });
    }
    let mut text = format!(
        "first-order error maps at θ0 = {:.4}°, ρ = {:.4} mm, z = {:.4} mm (local frame r, t, z)\n\n",
        wrapped_deg(config.pose.theta0),
        config.pose.rho,
        config.pose.z
    );
    text.push_str("orientation J_θ (µrad per source unit)\n");
    let mut t = Table::new(&["source", "unit", "θ_r", "θ_t", "θ_z", ""]);
    for k in 0..N_ORIENTATION {
        let s = N_POSITION + k;
        t.row(vec![
            sources::ORIENTATION_SOURCES[k].to_string(),
            sources::source_unit(s).to_string(),
            format!("{:.6}", maps.orientation[(0, k)]),
            format!("{:.6}", maps.orientation[(1, k)]),
            format!("{:.6}", maps.orientation[(2, k)]),
            if zero[s] {
                "inert".into()
            } else {
                String::new()
            },
        ]);
    }
    text.push_str(&t.render());
    text.push_str("\nposition J_r (µm per source unit)\n");
    let mut t = Table::new(&["source", "unit", "Δr_r", "Δr_t", "Δr_z", ""]);
    for k in 0..N_SOURCES {
        t.row(vec![
            sources::source_name(k).to_string(),
            sources::source_unit(k).to_string(),
            format!("{:.6}", maps.position[(0, k)]),
            format!("{:.6}", maps.position[(1, k)]),
            format!("{:.6}", maps.position[(2, k)]),
            if zero[k] {
                "inert".into()
            } else {
                String::new()
            },
        ]);
    }
    text.push_str(&t.render());
    if let Some(e) = &ellipsoid {
        text.push_str(&format!(
            "\nposition error, 3σ ellipsoid (world frame; position-only sources at σ = {position_sigma}):\n"
        ));
        for (a, d) in e.axes_um.iter().zip(&e.directions) {
            text.push_str(&format!(
                "  semi-axis {a:.4} µm along ({:.4}, {:.4}, {:.4})\n",
                d.x, d.y, d.z
            ));
        }
    }
    Report { json, text }
}
