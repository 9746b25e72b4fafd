//! Kinematic calibration of the compensatable errors (docs/model.md §10), maths only:
//! the 60 primitives of a built machine, each fixed in its own body; their world-frame
//! regressor over measured poses; identifiability by QR with column pivoting; identification
//! by Levenberg–Marquardt on the exact model; compensation (the motor angles that put P at a
//! target through the calibrated model); synthetic measurements of a known machine.
//!
//! *Started in this round: `--register`, `--plan`, the app's panel and the review's
//! `[calibration]` table are not here yet.*

use crate::design::Design;
use crate::error_model::ErrorMaps;
use crate::error_model::exact::{self, ChainPrimitives, ExactError, PrimitiveErrors};
use crate::error_model::sources::N_SOURCES;
use crate::kinematics::{self, Configuration, MotorAngles, Pose, Vec3};
use nalgebra::{DMatrix, DVector};

/// The number of body-fixed primitives (20 a chain).
pub const N_PARAMS: usize = 60;

/// The names of the 60 parameters (docs/model.md §10): per chain
/// `db_*, uB_*` (axes `x, y, z` for chains 1, 2 on the base; `r, t, z` for chain 3 on the
/// carrier), `dl1`, `uC_u, uC_v, uC_w` (the link's axes), `deC`, `da_r, da_t, da_z`,
/// `uA_r, uA_t, uA_z` (the platform), `deA`, `dl2_1`, `dl2_2`.
pub fn param_names() -> Vec<String> {
    let mut out = Vec::with_capacity(N_PARAMS);
    for i in 0..3 {
        let base = if i < 2 {
            ["x", "y", "z"]
        } else {
            ["r", "t", "z"]
        };
        let c = format!("chain{}", i + 1);
        for a in base {
            out.push(format!("{c}.db_{a}"));
        }
        for a in base {
            out.push(format!("{c}.uB_{a}"));
        }
        out.push(format!("{c}.dl1"));
        for a in ["u", "v", "w"] {
            out.push(format!("{c}.uC_{a}"));
        }
        out.push(format!("{c}.deC"));
        for a in ["r", "t", "z"] {
            out.push(format!("{c}.da_{a}"));
        }
        for a in ["r", "t", "z"] {
            out.push(format!("{c}.uA_{a}"));
        }
        out.push(format!("{c}.deA"));
        out.push(format!("{c}.dl2_1"));
        out.push(format!("{c}.dl2_2"));
    }
    out
}

/// The body-fixed primitives' values at a configuration, in its local frame (what the exact
/// model and the first-order maps take): base vectors turned by θ0 into `(r̂, t̂, ẑ)`, a
/// link's `(u, v, w)` into `a û + b v̂ + c ŵ`, the carrier's and the platform's as they are.
pub fn local_primitives(body: &[f64], config: &Configuration) -> PrimitiveErrors {
    let (s, c) = config.pose.theta0.sin_cos();
    let world_to_local = |x: f64, y: f64, z: f64| Vec3::new(x * c + y * s, -x * s + y * c, z);
    let mut e = PrimitiveErrors::default();
    for i in 0..3 {
        let p = &body[20 * i..20 * i + 20];
        let (db, ub) = if i < 2 {
            (
                world_to_local(p[0], p[1], p[2]),
                world_to_local(p[3], p[4], p[5]),
            )
        } else {
            (Vec3::new(p[0], p[1], p[2]), Vec3::new(p[3], p[4], p[5]))
        };
        let u = config.local.u[i];
        let w = if i < 2 {
            Vec3::new(0.0, 0.0, 1.0)
        } else {
            Vec3::new(0.0, -1.0, 0.0)
        };
        let v = w.cross(&u);
        let uc = u * p[7] + v * p[8] + w * p[9];
        let ch: &mut ChainPrimitives = e.chain_mut(i);
        *ch = ChainPrimitives {
            db_r: db.x,
            db_t: db.y,
            db_z: db.z,
            ub_r: ub.x,
            ub_t: ub.y,
            ub_z: ub.z,
            dl1: p[6],
            uc_r: uc.x,
            uc_t: uc.y,
            uc_z: uc.z,
            de_c: p[10],
            da_r: p[11],
            da_t: p[12],
            da_z: p[13],
            ua_r: p[14],
            ua_t: p[15],
            ua_z: p[16],
            de_a: p[17],
            dl2_1: p[18],
            dl2_2: p[19],
        };
    }
    e
}

/// The world position of P (mm) of the machine with body errors `body` at the motor angles
/// of `config` (nominal FK), by the exact model.
pub fn exact_p(design: &Design, config: &Configuration, body: &[f64]) -> Result<Vec3, ExactError> {
    let sol = exact::solve(design, config, &local_primitives(body, config))?;
    let p = config.frame.to_world(&config.local.p);
    Ok(p + config.frame.to_world(&sol.dr_um) * 1e-3)
}

/// `∂P_world/∂body` (µm per µm or µrad), 3 × 60, at a configuration: the first-order
/// position map `J_r` (docs/model.md §5.3) times the linear map from the body primitives
/// to the 48 sources at that configuration, turned into world axes.
pub fn regressor(design: &Design, config: &Configuration) -> Option<DMatrix<f64>> {
    let maps = ErrorMaps::new(design, config).ok()?;
    let mut out = DMatrix::zeros(3, N_PARAMS);
    let mut unit = [0.0; N_PARAMS];
    for k in 0..N_PARAMS {
        unit[k] = 1.0;
        let s = local_primitives(&unit, config).sources();
        unit[k] = 0.0;
        let sv = nalgebra::SVector::<f64, N_SOURCES>::from_column_slice(&s);
        let dr = maps.position * sv;
        let w = config.frame.to_world(&dr);
        out[(0, k)] = w.x;
        out[(1, k)] = w.y;
        out[(2, k)] = w.z;
    }
    Some(out)
}

/// One measured pose: the commanded motor angles (rad) and the measured P (mm, world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    pub motors: [f64; 3],
    pub p_mm: [f64; 3],
}

/// Why a calibration failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    #[error("measurements: {0}")]
    Input(String),
    #[error("row {row}: {message}")]
    Row { row: usize, message: String },
}

/// What identifiability and identification found.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    pub poses: usize,
    pub rank: usize,
    /// The identified base parameters (indices into the 60), their values and standard
    /// deviations (µm / µrad).
    pub identified: Vec<(usize, f64, f64)>,
    /// The parameters that cannot be identified, each with the base combination it is
    /// confounded with (`(base index, coefficient)`: its effect equals Σ coefficient ×
    /// the base parameter's).
    pub unidentifiable: Vec<(usize, Vec<(usize, f64)>)>,
    /// Observability indices o1–o4 of the scaled regressor and its condition.
    pub o: [f64; 4],
    pub condition: f64,
    /// Residual after identification, µm.
    pub residual_rms: f64,
    pub residual_max: f64,
    pub iterations: usize,
    /// The calibrated machine: all 60 (the unidentifiable at 0).
    pub body: [f64; N_PARAMS],
}

/// Configurations of the measured poses (nominal FK of the commanded angles).
fn configurations(
    design: &Design,
    m: &[Measurement],
) -> Result<Vec<Configuration>, CalibrationError> {
    m.iter()
        .enumerate()
        .map(|(i, r)| {
            kinematics::forward(design, MotorAngles(r.motors)).map_err(|e| CalibrationError::Row {
                row: i + 1,
                message: format!("the motor angles are unreachable: {e}"),
            })
        })
        .collect()
}

/// Identifies the body errors from measurements (the contract of issue 18; docs to come).
pub fn calibrate(design: &Design, m: &[Measurement]) -> Result<Calibration, CalibrationError> {
    if m.len() < 2 {
        return Err(CalibrationError::Input(format!(
            "{} rows: at least 2 are needed",
            m.len()
        )));
    }
    for (i, r) in m.iter().enumerate() {
        if r.motors.iter().chain(&r.p_mm).any(|v| !v.is_finite()) {
            return Err(CalibrationError::Row {
                row: i + 1,
                message: "a number is not finite".into(),
            });
        }
    }
    let configs = configurations(design, m)?;
    let rows = 3 * m.len();
    let mut a = DMatrix::zeros(rows, N_PARAMS);
    for (i, c) in configs.iter().enumerate() {
        let r = regressor(design, c).ok_or_else(|| CalibrationError::Row {
            row: i + 1,
            message: "singular configuration (no error maps)".into(),
        })?;
        a.view_mut((3 * i, 0), (3, N_PARAMS)).copy_from(&r);
    }
    // Zero columns are unidentifiable; the others are scaled to unit norm.
    let norms: Vec<f64> = (0..N_PARAMS).map(|k| a.column(k).norm()).collect();
    let max = norms.iter().cloned().fold(0.0, f64::max);
    let live: Vec<usize> = (0..N_PARAMS).filter(|k| norms[*k] > 1e-12 * max).collect();
    let mut scaled = DMatrix::zeros(rows, live.len());
    for (j, k) in live.iter().enumerate() {
        scaled.set_column(j, &(a.column(*k) / norms[*k]));
    }
    let qr = scaled.clone().col_piv_qr();
    let r = qr.r();
    // The pivot order: column j of A·P is column perm[j] of A.
    let perm: Vec<usize> = {
        let mut idx = DMatrix::from_fn(1, live.len(), |_, j| j as f64);
        qr.p().permute_columns(&mut idx);
        idx.iter().map(|v| *v as usize).collect()
    };
    let diag = r.diagonal();
    let r11 = diag[0].abs();
    let rank = diag.iter().take_while(|d| d.abs() > 1e-9 * r11).count();
    let base: Vec<usize> = perm[..rank].iter().map(|j| live[*j]).collect();
    // Confounding: an unidentifiable column's scaled vector = R11⁻¹ R12 of the base's.
    let mut unidentifiable: Vec<(usize, Vec<(usize, f64)>)> = (0..N_PARAMS)
        .filter(|k| !live.contains(k))
        .map(|k| (k, Vec::new()))
        .collect();
    let r11m = r.view((0, 0), (rank, rank)).into_owned();
    let lu = r11m.clone().lu();
    for (jj, j) in perm[rank..].iter().enumerate() {
        let col = r.view((0, rank + jj), (rank, 1)).into_owned();
        let coef = lu.solve(&col).unwrap_or_else(|| DMatrix::zeros(rank, 1));
        let k = live[*j];
        let combo: Vec<(usize, f64)> = (0..rank)
            .filter(|b| coef[(*b, 0)].abs() > 1e-9)
            // Unscaled: a_k = Σ c_b (norm_k / norm_b) a_b.
            .map(|b| (base[b], coef[(b, 0)] * norms[k] / norms[base[b]]))
            .collect();
        unidentifiable.push((k, combo));
    }
    unidentifiable.sort_by_key(|u| u.0);
    // Observability from the scaled regressor's singular values.
    let sv = scaled.clone().svd(false, false).singular_values;
    let mut s: Vec<f64> = sv.iter().copied().collect();
    s.sort_by(|x, y| y.total_cmp(x));
    let l = rank.max(1);
    let s1 = s[0];
    let sl = s[l - 1];
    let geo = (s[..l].iter().map(|v| v.ln()).sum::<f64>() / l as f64).exp();
    let o = [geo / (m.len() as f64).sqrt(), sl / s1, sl, sl * sl / s1];
    // Levenberg–Marquardt over the base parameters on the exact model.
    let j = DMatrix::from_fn(rows, rank, |r, c| a[(r, base[c])]);
    let jtj = j.transpose() * &j;
    let mut x = DVector::zeros(rank);
    let residual = |x: &DVector<f64>| -> Result<DVector<f64>, CalibrationError> {
        let mut body = [0.0; N_PARAMS];
        for (b, k) in base.iter().enumerate() {
            body[*k] = x[b];
        }
        let mut out = DVector::zeros(rows);
        for (i, c) in configs.iter().enumerate() {
            let p = exact_p(design, c, &body).map_err(|e| CalibrationError::Row {
                row: i + 1,
                message: format!("the exact model: {e}"),
            })?;
            for d in 0..3 {
                out[3 * i + d] = (m[i].p_mm[d] - p[d]) * 1e3;
            }
        }
        Ok(out)
    };
    let mut res = residual(&x)?;
    let mut cost = res.norm_squared();
    let mut mu = 1e-3;
    let mut iterations = 0;
    while iterations < 100 {
        iterations += 1;
        let g = j.transpose() * &res;
        let mut h = jtj.clone();
        for d in 0..rank {
            h[(d, d)] += mu * jtj[(d, d)].max(1e-12);
        }
        let Some(step) = h.clone().cholesky().map(|ch| ch.solve(&g)) else {
            mu *= 10.0;
            continue;
        };
        let trial = &x + &step;
        let r2 = residual(&trial)?;
        let c2 = r2.norm_squared();
        if c2 < cost {
            let change = (cost - c2) / cost.max(1e-300);
            x = trial;
            res = r2;
            cost = c2;
            mu = (mu * 0.3).max(1e-12);
            if change < 1e-15 || cost < 1e-24 {
                break;
            }
        } else {
            mu *= 10.0;
            if mu > 1e12 {
                break;
            }
        }
    }
    let dof = (rows as f64 - rank as f64).max(1.0);
    let sigma2 = cost / dof;
    let cov = jtj
        .clone()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::zeros(rank, rank));
    let mut body = [0.0; N_PARAMS];
    for (b, k) in base.iter().enumerate() {
        body[*k] = x[b];
    }
    let identified = base
        .iter()
        .enumerate()
        .map(|(b, k)| (*k, x[b], (sigma2 * cov[(b, b)]).max(0.0).sqrt()))
        .collect();
    let resid3: Vec<f64> = (0..m.len())
        .map(|i| (res[3 * i].powi(2) + res[3 * i + 1].powi(2) + res[3 * i + 2].powi(2)).sqrt())
        .collect();
    Ok(Calibration {
        poses: m.len(),
        rank,
        identified,
        unidentifiable,
        o,
        condition: s1 / sl,
        residual_rms: (resid3.iter().map(|v| v * v).sum::<f64>() / m.len() as f64).sqrt(),
        residual_max: resid3.iter().cloned().fold(0.0, f64::max),
        iterations,
        body,
    })
}

/// The true values of the identified base combinations of a known machine: each base
/// parameter plus the unidentifiable ones confounded with it (what identification can
/// recover).
pub fn true_identified(cal: &Calibration, truth: &[f64]) -> Vec<f64> {
    cal.identified
        .iter()
        .map(|(k, _, _)| {
            truth[*k]
                + cal
                    .unidentifiable
                    .iter()
                    .flat_map(|(u, combo)| combo.iter().map(move |(b, c)| (*u, *b, *c)))
                    .filter(|(_, b, _)| b == k)
                    .map(|(u, _, c)| c * truth[u])
                    .sum::<f64>()
        })
        .collect()
}

/// The motor angles (rad) at which the machine with body errors `body` puts P at `target`
/// (mm, world): Newton from the nominal IK with the nominal kinematics' Jacobian.
pub fn compensated_ik(
    design: &Design,
    body: &[f64],
    target: [f64; 3],
) -> Result<MotorAngles, String> {
    let pose = Pose::from_xyz(target[0], target[1], target[2]).map_err(|e| e.to_string())?;
    let mut phi = kinematics::inverse(design, pose)
        .map_err(|e| e.to_string())?
        .motors()
        .0;
    let t = Vec3::new(target[0], target[1], target[2]);
    let p_at = |phi: [f64; 3]| -> Result<Vec3, String> {
        let c = kinematics::forward(design, MotorAngles(phi)).map_err(|e| e.to_string())?;
        exact_p(design, &c, body).map_err(|e| e.to_string())
    };
    for _ in 0..8 {
        let p = p_at(phi)?;
        let err = t - p;
        if err.norm() < 1e-9 {
            break;
        }
        // dP/dφ of the nominal kinematics, by central differences.
        let h = 1e-7;
        let mut jac = nalgebra::Matrix3::zeros();
        for k in 0..3 {
            let (mut up, mut dn) = (phi, phi);
            up[k] += h;
            dn[k] -= h;
            let cu = kinematics::forward(design, MotorAngles(up)).map_err(|e| e.to_string())?;
            let cd = kinematics::forward(design, MotorAngles(dn)).map_err(|e| e.to_string())?;
            let d = (cu.frame.to_world(&cu.local.p) - cd.frame.to_world(&cd.local.p)) / (2.0 * h);
            jac.set_column(k, &d);
        }
        let step = jac
            .lu()
            .solve(&err)
            .ok_or("singular kinematics at the target")?;
        for k in 0..3 {
            phi[k] += step[k];
        }
    }
    Ok(MotorAngles(phi))
}

/// Synthetic measurements of a machine with body errors `truth` at the poses of `configs`
/// (each measured P with Gaussian noise of `noise_um` per coordinate, seeded).
pub fn measure(
    design: &Design,
    configs: &[Configuration],
    truth: &[f64],
    noise_um: f64,
    seed: u64,
) -> Result<Vec<Measurement>, ExactError> {
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9);
    let normal = Normal::new(0.0, noise_um.max(0.0)).unwrap_or(Normal::new(0.0, 0.0).expect("σ 0"));
    configs
        .iter()
        .map(|c| {
            let p = exact_p(design, c, truth)?;
            let n: [f64; 3] = std::array::from_fn(|_| {
                if noise_um > 0.0 {
                    normal.sample(&mut rng) * 1e-3
                } else {
                    0.0
                }
            });
            Ok(Measurement {
                motors: c.motors().0,
                p_mm: [p.x + n[0], p.y + n[1], p.z + n[2]],
            })
        })
        .collect()
}

/// The default pose set of `calibrate --simulate`: an `nr × nz` grid of ρ × z over the
/// task section, edges included, pose `k` at θ0 = k·360°/N.
pub fn default_poses(design: &Design, nr: usize, nz: usize) -> Vec<Configuration> {
    let t = &design.task;
    let n = nr * nz;
    (0..n)
        .filter_map(|k| {
            let (i, j) = (k / nz, k % nz);
            let rho = t.rho_min + (t.rho_max - t.rho_min) * i as f64 / (nr - 1).max(1) as f64;
            let z = t.z_min + (t.z_max - t.z_min) * j as f64 / (nz - 1).max(1) as f64;
            kinematics::inverse(
                design,
                Pose {
                    theta0: std::f64::consts::TAU * k as f64 / n as f64,
                    rho,
                    z,
                },
            )
            .ok()
        })
        .collect()
}

/// A random body-error set, each primitive uniform in ±`amplitude` (µm / µrad), seeded.
pub fn random_body(seed: u64, amplitude: f64) -> [f64; N_PARAMS] {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    std::array::from_fn(|_| rng.random_range(-amplitude..=amplitude))
}
