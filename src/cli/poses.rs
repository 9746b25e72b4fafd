//! `ik` and `fk` (poses): a configuration's report (pose, joint angles, motor angles, β against
//! its limits), shared with the compensated `ik --calibration`.

use super::table::Table;
use super::{Report, angles_config, pose_config};
use anyhow::Result;
use fullcircle::design::Design;
use fullcircle::kinematics::{Configuration, Vec3};
use serde_json::json;

fn deg3(a: [f64; 3]) -> [f64; 3] {
    a.map(f64::to_degrees)
}

pub(super) use fullcircle::json::wrapped_deg;

pub(crate) fn ik(design: &Design, pose: &str) -> Result<Report> {
    let config = pose_config(design, pose)?;
    Ok(config_report(design, &config))
}

/// One row of the `ik`/`fk` table.
pub(crate) struct ChainRow {
    pub chain: String,
    pub theta_deg: f64,
    pub phi_deg: f64,
    pub beta_deg: f64,
    pub limit: String,
    pub ok: bool,
}

/// The `ik`/`fk` text: the pose line (with `note` after it), then a row per chain.
pub(crate) fn pose_text(p: &Vec3, theta0: f64, rho: f64, note: &str, rows: &[ChainRow]) -> String {
    let mut text = format!(
        "pose   x = {:.4} mm   y = {:.4} mm   z = {:.4} mm   θ0 = {:.4}°   ρ = {:.4} mm{note}\n\n",
        p.x,
        p.y,
        p.z,
        wrapped_deg(theta0),
        rho
    );
    let mut t = Table::new(&["chain", "θ (°)", "φ motor (°)", "β (°)", "β limit"]);
    for r in rows {
        t.row(vec![
            r.chain.clone(),
            format!("{:.6}", r.theta_deg),
            format!("{:.6}", r.phi_deg),
            format!("{:.4}", r.beta_deg),
            if r.ok {
                r.limit.clone()
            } else {
                format!("{}  VIOLATED", r.limit)
            },
        ]);
    }
    text.push_str(&t.render());
    text
}

/// The `ik` report of a configuration.
pub(crate) fn config_report(design: &Design, config: &Configuration) -> Report {
    let phi = config.motors().0.map(wrapped_deg);
    let theta = config.theta.map(wrapped_deg);
    let beta = deg3(config.betas());
    let ok = config.beta_ok(design);
    let json = fullcircle::json::configuration(design, config);
    let rows: Vec<ChainRow> = (0..3)
        .map(|i| ChainRow {
            chain: format!("{}", i + 1),
            theta_deg: theta[i],
            phi_deg: phi[i],
            beta_deg: beta[i],
            limit: if i < 2 {
                format!("≤ {}", design.limits.beta12_max_deg)
            } else {
                format!("≥ {}", design.limits.beta3_min_deg)
            },
            ok: ok[i],
        })
        .collect();
    let text = pose_text(
        &config.pose.xyz(),
        config.pose.theta0,
        config.pose.rho,
        "",
        &rows,
    );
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
