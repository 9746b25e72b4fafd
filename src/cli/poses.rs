//! `ik` and `fk` (poses): a configuration's report (pose, joint angles, motor angles, β against
//! its limits), shared with the compensated `ik --calibration`.

use super::table::Table;
use super::{Report, angles_config, pose_config};
use anyhow::Result;
use fullcircle::design::Design;
use fullcircle::kinematics::Configuration;
use serde_json::json;

fn deg3(a: [f64; 3]) -> [f64; 3] {
    a.map(f64::to_degrees)
}

pub(super) use fullcircle::json::wrapped_deg;

pub(crate) fn ik(design: &Design, pose: &str) -> Result<Report> {
    let config = pose_config(design, pose)?;
    Ok(config_report(design, &config))
}

/// The `ik` report of a configuration.
pub(crate) fn config_report(design: &Design, config: &Configuration) -> Report {
    let phi = config.motors().0.map(wrapped_deg);
    let theta = config.theta.map(wrapped_deg);
    let beta = deg3(config.betas());
    let ok = config.beta_ok(design);
    let p = config.pose.xyz();
    let json = fullcircle::json::configuration(design, config);
    let mut text = format!(
        "pose   x = {:.4} mm   y = {:.4} mm   z = {:.4} mm   θ0 = {:.4}°   ρ = {:.4} mm\n\n",
        p.x,
        p.y,
        p.z,
        wrapped_deg(config.pose.theta0),
        config.pose.rho
    );
    let mut t = Table::new(&["chain", "θ (°)", "φ motor (°)", "β (°)", "β limit"]);
    for i in 0..3 {
        let limit = if i < 2 {
            format!("≤ {}", design.limits.beta12_max_deg)
        } else {
            format!("≥ {}", design.limits.beta3_min_deg)
        };
        let limit = if ok[i] {
            limit
        } else {
            format!("{limit}  VIOLATED")
        };
        t.row(vec![
            format!("{}", i + 1),
            format!("{:.6}", theta[i]),
            format!("{:.6}", phi[i]),
            format!("{:.4}", beta[i]),
            limit,
        ]);
    }
    text.push_str(&t.render());
    Report { json, text }
}

pub(crate) fn fk(design: &Design, angles: &str) -> Result<Report> {
    let config = angles_config(design, angles)?;
    let p = config.pose.xyz();
    let json = json!({
        "x_mm": p.x,
        "y_mm": p.y,
        "z_mm": p.z,
        "theta0_deg": wrapped_deg(config.pose.theta0),
        "rho_mm": config.pose.rho,
        "theta_deg": config.theta.map(wrapped_deg),
        "beta_deg": deg3(config.betas()),
        "beta_ok": config.beta_ok(design),
    });
    let text = config_report(design, &config).text;
    Ok(Report { json, text })
}
