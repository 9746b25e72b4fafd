//! Compensation (docs/model.md §12): the motor angles at which a machine with known body
//! errors puts P at a target, and the position error over the task section when commanding
//! the nominal IK against the compensated one.

use super::{N_PARAMS, exact_dp_um};
use crate::analysis::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use crate::kinematics::{self, Configuration, MotorAngles, Pose, Vec3};
use nalgebra::Matrix3;
use rayon::prelude::*;

/// Newton stops when P is this close to the target, µm.
pub const TOLERANCE_UM: f64 = 1e-6;
/// … or after this many steps.
pub const MAX_STEPS: usize = 12;
/// A compensation that ends further than this from the target (µm) is refused.
pub const ACCEPT_UM: f64 = 1e-3;

/// `∂P/∂φ` (mm per rad, world) of the nominal kinematics at a configuration, by central
/// differences of the forward kinematics.
fn motor_jacobian(design: &Design, phi: [f64; 3]) -> Result<Matrix3<f64>, String> {
    let h = 1e-7;
    let mut jac = Matrix3::zeros();
    for k in 0..3 {
        let (mut up, mut dn) = (phi, phi);
        up[k] += h;
        dn[k] -= h;
        let cu = kinematics::forward(design, MotorAngles(up)).map_err(|e| e.to_string())?;
        let cd = kinematics::forward(design, MotorAngles(dn)).map_err(|e| e.to_string())?;
        let d = (cu.frame.to_world(&cu.local.p) - cd.frame.to_world(&cd.local.p)) / (2.0 * h);
        jac.set_column(k, &d);
    }
    Ok(jac)
}

/// The motor angles (rad) at which the machine with body errors `body` puts P at `target`
/// (mm, world) by the exact model: Newton from the nominal IK, with the nominal kinematics'
/// Jacobian at the start (the errors change it by parts in 10⁴, so each step gains about
/// four digits).
pub fn compensated_ik(
    design: &Design,
    body: &[f64],
    target: [f64; 3],
) -> Result<MotorAngles, String> {
    let pose = Pose::from_xyz(target[0], target[1], target[2]).map_err(|e| e.to_string())?;
    let start = kinematics::inverse(design, pose).map_err(|e| e.to_string())?;
    compensate_from(design, body, &start, Vec3::from(target)).map(|(m, _)| m)
}

/// [`compensated_ik`] with the final miss (µm) of the calibrated model at the angles.
pub fn compensated_ik_miss(
    design: &Design,
    body: &[f64],
    target: [f64; 3],
) -> Result<(MotorAngles, f64), String> {
    let pose = Pose::from_xyz(target[0], target[1], target[2]).map_err(|e| e.to_string())?;
    let start = kinematics::inverse(design, pose).map_err(|e| e.to_string())?;
    compensate_from(design, body, &start, Vec3::from(target))
}

/// Newton from a nominal configuration; the motor angles and the final miss (µm).
fn compensate_from(
    design: &Design,
    body: &[f64],
    start: &Configuration,
    target: Vec3,
) -> Result<(MotorAngles, f64), String> {
    let mut phi = start.motors().0;
    let lu = motor_jacobian(design, phi)?.lu();
    let mut miss = f64::INFINITY;
    for _ in 0..MAX_STEPS {
        let c = kinematics::forward(design, MotorAngles(phi)).map_err(|e| e.to_string())?;
        let dp = exact_dp_um(design, &c, body).map_err(|e| e.to_string())?;
        // The miss in µm, kept apart from the ~500 mm of P.
        let err = (target - c.frame.to_world(&c.local.p)) * 1e3 - dp;
        miss = err.norm();
        if miss < TOLERANCE_UM {
            break;
        }
        let step = lu
            .solve(&(err * 1e-3))
            .ok_or("singular kinematics at the target")?;
        for k in 0..3 {
            phi[k] += step[k];
        }
    }
    if !miss.is_finite() || miss > ACCEPT_UM {
        return Err(format!("Newton did not converge (miss {miss:.3e} µm)"));
    }
    Ok((MotorAngles(phi), miss))
}

/// `{rms, max}` of a position error, µm.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ErrorSummary {
    pub rms_um: f64,
    pub max_um: f64,
}

impl ErrorSummary {
    /// The rms and the largest of `v` (0 for none).
    pub fn of(v: &[f64]) -> Self {
        let n = v.len().max(1) as f64;
        Self {
            rms_um: (v.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
            max_um: v.iter().cloned().fold(0.0, f64::max),
        }
    }
}

/// The error of P over a task grid, each node at `azimuths` θ0 = k·360°/azimuths, when the
/// machine `truth` is commanded by the nominal IK (`before`) and by the compensated IK of
/// the calibrated machine `calibrated` (`after`), with the per-node worst over the azimuths
/// (node order of [`TaskGrid`], NaN where unreachable) for a ring field.
#[derive(Debug, Clone, PartialEq)]
pub struct BeforeAfter {
    pub before: ErrorSummary,
    pub after: ErrorSummary,
    pub nodes_before: Vec<f64>,
    pub nodes_after: Vec<f64>,
    /// Poses evaluated (reachable nodes × azimuths).
    pub poses: usize,
    /// Reachable nodes left out because the exact model or the compensation failed at one
    /// of their azimuths.
    pub failed_nodes: usize,
}

/// One node's errors at each azimuth: before and after (µm).
type NodeErrors = (Vec<f64>, Vec<f64>);

/// See [`BeforeAfter`].
pub fn before_after(
    design: &Design,
    truth: &[f64; N_PARAMS],
    calibrated: &[f64; N_PARAMS],
    grid: GridSize,
    azimuths: usize,
) -> BeforeAfter {
    before_after_observed(design, truth, Some(calibrated), grid, azimuths, &|_| true)
        .expect("not cancelled")
}

/// [`before_after`], telling `observe` the share of nodes done (about every 2 %); `None`
/// when it returned false (cancelled). Without `calibrated`, only `before` is evaluated
/// (`after` is then all zero and its nodes NaN).
pub fn before_after_observed(
    design: &Design,
    truth: &[f64; N_PARAMS],
    calibrated: Option<&[f64; N_PARAMS]>,
    grid: GridSize,
    azimuths: usize,
    observe: &(dyn Fn(f64) -> bool + Sync),
) -> Option<BeforeAfter> {
    let task = TaskGrid::new(design, grid);
    let nodes = grid.nodes();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let step = (nodes / 50).max(1);
    // Per node: None where unreachable, Some(Err(())) where an azimuth failed.
    let per_node: Vec<Option<Result<NodeErrors, ()>>> = (0..nodes)
        .into_par_iter()
        .map(|k| {
            use std::sync::atomic::Ordering::Relaxed;
            if stop.load(Relaxed) {
                return None;
            }
            let n = done.fetch_add(1, Relaxed) + 1;
            if n.is_multiple_of(step) && !observe(n as f64 / nodes as f64) {
                stop.store(true, Relaxed);
            }
            let (rho, z) = task.point(k);
            let mut before = Vec::with_capacity(azimuths);
            let mut after = Vec::with_capacity(azimuths);
            for a in 0..azimuths {
                let theta0 = std::f64::consts::TAU * a as f64 / azimuths as f64;
                let c = kinematics::inverse(design, Pose { theta0, rho, z }).ok()?;
                let target = c.frame.to_world(&c.local.p);
                let Ok(dp) = exact_dp_um(design, &c, truth) else {
                    return Some(Err(()));
                };
                before.push(dp.norm());
                let Some(calibrated) = calibrated else {
                    continue;
                };
                let miss = compensate_from(design, calibrated, &c, target)
                    .ok()
                    .and_then(|(phi, _)| {
                        let cc = kinematics::forward(design, phi).ok()?;
                        let d = exact_dp_um(design, &cc, truth).ok()?;
                        Some(((target - cc.frame.to_world(&cc.local.p)) * 1e3 - d).norm())
                    });
                match miss {
                    Some(m) => after.push(m),
                    None => return Some(Err(())),
                }
            }
            Some(Ok((before, after)))
        })
        .collect();
    if stop.load(std::sync::atomic::Ordering::Relaxed) {
        return None;
    }
    let mut all_before = Vec::new();
    let mut all_after = Vec::new();
    let mut nodes_before = Vec::with_capacity(per_node.len());
    let mut nodes_after = Vec::with_capacity(per_node.len());
    let mut failed_nodes = 0;
    for n in &per_node {
        match n {
            Some(Ok((b, a))) => {
                nodes_before.push(b.iter().cloned().fold(0.0, f64::max));
                nodes_after.push(if a.is_empty() {
                    f64::NAN
                } else {
                    a.iter().cloned().fold(0.0, f64::max)
                });
                all_before.extend_from_slice(b);
                all_after.extend_from_slice(a);
            }
            other => {
                failed_nodes += usize::from(matches!(other, Some(Err(()))));
                nodes_before.push(f64::NAN);
                nodes_after.push(f64::NAN);
            }
        }
    }
    Some(BeforeAfter {
        before: ErrorSummary::of(&all_before),
        after: ErrorSummary::of(&all_after),
        nodes_before,
        nodes_after,
        poses: all_before.len(),
        failed_nodes,
    })
}
