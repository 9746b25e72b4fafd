//! Identifiability and identification (docs/model.md §12): the stacked world-frame regressor
//! of the measured poses, its zero columns, column scaling, QR with column pivoting (rank,
//! base parameters, the combination each unidentifiable parameter is confounded with), the
//! observability indices; then Levenberg–Marquardt on the exact model over the base
//! parameters (and, with `--register`, the measuring frame's rigid transform).

use super::{CalibrationError, Measurement, N_PARAMS, exact_dp_um, regressor};
use crate::design::Design;
use crate::kinematics::{self, Configuration, MotorAngles, Vec3};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::storage::Owned;
use nalgebra::{DMatrix, DVector, Dyn, Matrix3, Rotation3};
use rayon::prelude::*;

/// A column whose norm is at most this share of the largest is zero (unidentifiable).
pub const ZERO_COLUMN: f64 = 1e-12;
/// `|R_ii| > RANK_TOL · |R_11|` counts towards the rank.
pub const RANK_TOL: f64 = 1e-9;
/// Levenberg–Marquardt stops when the cost changes by less than this share …
pub const COST_TOL: f64 = 1e-15;
/// … or after this many iterations (Jacobian evaluations).
pub const MAX_ITERATIONS: usize = 100;

/// What the measurements can tell: the rank of the scaled regressor, the base parameters,
/// the others with the base combination each is confounded with, and the observability.
#[derive(Debug, Clone, PartialEq)]
pub struct Identifiability {
    pub rank: usize,
    /// The identified base parameters (indices into the 60), in pivot order.
    pub base: Vec<usize>,
    /// Each unidentifiable parameter with `(base index, coefficient)` pairs: its regressor
    /// column is Σ coefficient × the base parameter's column (an empty list for a zero
    /// column, or one confounded with the measuring frame only).
    pub unidentifiable: Vec<(usize, Vec<(usize, f64)>)>,
    /// o1–o4 of the scaled regressor's singular values (docs/model.md §12.3).
    pub o: [f64; 4],
    pub condition: f64,
}

/// The observability indices of singular values `s` (any order) of rank `l` over `m` poses:
/// `o1 = (s_1 ⋯ s_L)^(1/L) / √m`, `o2 = s_L / s_1`, `o3 = s_L`, `o4 = s_L² / s_1`; and
/// the condition `s_1 / s_L`.
///
/// ```
/// let (o, cond) = fullcircle_core::calibration::identify::observability(&[4.0, 1.0], 2, 4);
/// assert_eq!(o, [1.0, 0.25, 1.0, 0.25]);
/// assert_eq!(cond, 4.0);
/// ```
pub fn observability(s: &[f64], l: usize, m: usize) -> ([f64; 4], f64) {
    let mut s: Vec<f64> = s.to_vec();
    s.sort_by(|x, y| y.total_cmp(x));
    let l = l.clamp(1, s.len().max(1));
    if s.is_empty() || s[0] <= 0.0 {
        return ([0.0; 4], f64::INFINITY);
    }
    let (s1, sl) = (s[0], s[l - 1]);
    let geo = (s[..l].iter().map(|v| v.ln()).sum::<f64>() / l as f64).exp();
    (
        [geo / (m.max(1) as f64).sqrt(), sl / s1, sl, sl * sl / s1],
        s1 / sl,
    )
}

/// Identifiability of a stacked regressor `a` (rows × 60) over `poses` poses.
pub fn identifiability(a: &DMatrix<f64>, poses: usize) -> Identifiability {
    identifiability_against(a, poses, None)
}

/// [`identifiability`] with the zero-column test against `reference` (the largest column
/// norm of the regressor before a projection, `--register`), else against `a`'s own.
pub fn identifiability_against(
    a: &DMatrix<f64>,
    poses: usize,
    reference: Option<f64>,
) -> Identifiability {
    let n = a.ncols();
    // Zero columns are unidentifiable; the others are scaled to unit norm.
    let norms: Vec<f64> = (0..n).map(|k| a.column(k).norm()).collect();
    let max = reference.unwrap_or_else(|| norms.iter().cloned().fold(0.0, f64::max));
    let live: Vec<usize> = (0..n)
        .filter(|k| max > 0.0 && norms[*k] > ZERO_COLUMN * max)
        .collect();
    let mut unidentifiable: Vec<(usize, Vec<(usize, f64)>)> = (0..n)
        .filter(|k| !live.contains(k))
        .map(|k| (k, Vec::new()))
        .collect();
    if live.is_empty() {
        return Identifiability {
            rank: 0,
            base: Vec::new(),
            unidentifiable,
            o: [0.0; 4],
            condition: f64::INFINITY,
        };
    }
    let mut scaled = DMatrix::zeros(a.nrows(), live.len());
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
    // R is min(rows, columns) × columns (fewer rows than parameters: few poses).
    let diag: Vec<f64> = (0..r.nrows().min(r.ncols())).map(|i| r[(i, i)]).collect();
    let r11 = diag[0].abs();
    let rank = diag.iter().take_while(|d| d.abs() > RANK_TOL * r11).count();
    let base: Vec<usize> = perm[..rank].iter().map(|j| live[*j]).collect();
    // Confounding: a pivoted-out column's scaled vector is R11⁻¹ R12 of the base's.
    let lu = r.view((0, 0), (rank, rank)).into_owned().lu();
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
    let sv = scaled.svd(false, false).singular_values;
    let s: Vec<f64> = sv.iter().copied().collect();
    let (o, condition) = observability(&s, rank, poses);
    Identifiability {
        rank,
        base,
        unidentifiable,
        o,
        condition,
    }
}

/// The measuring frame of `--register`: a measured point is `rotation · P + translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Register {
    pub rotation: Rotation3<f64>,
    pub translation_mm: Vec3,
}

impl Register {
    /// The frame's rotation as a rotation vector, degrees.
    pub fn rotation_deg(&self) -> Vec3 {
        self.rotation.scaled_axis().map(f64::to_degrees)
    }
}

/// How to calibrate.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Options {
    /// Identify the measuring frame's rigid transform too.
    pub register: bool,
    /// A zero-mean Gaussian prior of σ = `[µm, µrad]` on every length and angle primitive:
    /// the fit is then the MAP estimate of all 60 (docs/model.md §12.4 "Prior").
    pub prior: Option<[f64; 2]>,
}

/// Whether parameter `k` (of the 60) is an angle (µrad; else a length, µm).
pub fn is_angle(k: usize) -> bool {
    super::param_names()
        .get(k)
        .and_then(|n| n.split('.').nth(1).map(str::to_string))
        .is_some_and(|n| n.starts_with('u'))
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
    /// confounded with (`(base index, coefficient)`).
    pub unidentifiable: Vec<(usize, Vec<(usize, f64)>)>,
    /// Observability indices o1–o4 of the scaled regressor and its condition.
    pub o: [f64; 4],
    pub condition: f64,
    /// The residual after identification, µm: rms and largest of |measured − model| per pose.
    pub residual_rms: f64,
    pub residual_max: f64,
    /// Each pose's residual |measured − model| (µm), in row order.
    pub residuals: Vec<f64>,
    /// The residuals before identification (the nominal machine, the measuring frame
    /// registered as after).
    pub residuals_before: Vec<f64>,
    pub iterations: usize,
    /// The calibrated machine: all 60 (the unidentifiable at 0).
    pub body: [f64; N_PARAMS],
    /// The measuring frame (with `--register`).
    pub register: Option<Register>,
    /// The covariance of the identified values (µm², µrad²; in `identified`'s order), the
    /// noise estimate times `(JᵀJ)⁻¹`: what the prediction of P after calibration is
    /// uncertain by ([`Calibration::p_sigma`]).
    pub covariance: DMatrix<f64>,
    /// Where every pose states its uncertainty (the fit is weighted by them): the weighted
    /// residual's square over the degrees of freedom, 1 when the stated noise is the noise.
    pub chi2_per_dof: Option<f64>,
    /// Each pose's standardised residual, `|(I − H_kk)^(−½) r_k|`: µm, or in units of the
    /// pose's stated σ where the fit is weighted.
    pub loo: Vec<f64>,
    /// µm per unit of [`Self::loo`] where no pose states its uncertainty: 1, or the noise
    /// σ̂ of the unregularised fit where a prior weighs the data by it (with stated
    /// uncertainties the unit is each pose's own σ: NaN).
    pub loo_unit_um: f64,
}

impl Calibration {
    /// The standard deviation (µm, the root of the trace of the 3 × 3 covariance) of the
    /// calibrated machine's P at a configuration, from the identified values' covariance:
    /// how far the compensated machine may still be off where nothing was measured.
    pub fn p_sigma(&self, a: &DMatrix<f64>) -> f64 {
        let n = self.identified.len();
        let ab = DMatrix::from_fn(3, n, |r, c| a[(r, self.identified[c].0)]);
        let cov = &ab * self.covariance.view((0, 0), (n, n)) * ab.transpose();
        cov.trace().max(0.0).sqrt()
    }
}

/// The configurations of the measured poses and their nominal P (world, mm).
fn nominal_poses(
    design: &Design,
    m: &[Measurement],
) -> Result<(Vec<Configuration>, Vec<Vec3>), CalibrationError> {
    let configs = configurations(design, m)?;
    let nominal = configs
        .iter()
        .map(|c| c.frame.to_world(&c.local.p))
        .collect();
    Ok((configs, nominal))
}

/// The configurations of the measured poses (nominal FK of the commanded angles).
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

/// [`calibrate_with`] without `--register`.
pub fn calibrate(design: &Design, m: &[Measurement]) -> Result<Calibration, CalibrationError> {
    calibrate_with(design, m, Options::default())
}

/// The rigid transform that best maps `from` onto `to` (Kabsch): `to ≈ R from + t`.
pub fn kabsch(from: &[Vec3], to: &[Vec3]) -> (Rotation3<f64>, Vec3) {
    let n = from.len().max(1) as f64;
    let cf = from.iter().sum::<Vec3>() / n;
    let ct = to.iter().sum::<Vec3>() / n;
    let mut h = Matrix3::zeros();
    for (f, t) in from.iter().zip(to) {
        h += (f - cf) * (t - ct).transpose();
    }
    let svd = h.svd(true, true);
    let (u, vt) = (svd.u.unwrap_or_default(), svd.v_t.unwrap_or_default());
    let mut d = Matrix3::identity();
    if (vt.transpose() * u.transpose()).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = Rotation3::from_matrix_unchecked(vt.transpose() * d * u.transpose());
    (r, ct - r * cf)
}

/// Identifies the body errors from measurements (docs/model.md §12.3): the base
/// parameters by Levenberg–Marquardt on the exact model, the others held at 0.
pub fn calibrate_with(
    design: &Design,
    m: &[Measurement],
    options: Options,
) -> Result<Calibration, CalibrationError> {
    calibrate_observed(design, m, options, &|_| true)
}

/// [`calibrate_with`], telling `observe` each iteration's number; when it returns false the
/// fit stops and [`CalibrationError::Cancelled`] is returned.
pub fn calibrate_observed(
    design: &Design,
    m: &[Measurement],
    options: Options,
    observe: &dyn Fn(usize) -> bool,
) -> Result<Calibration, CalibrationError> {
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
    // The weights: 1/u per coordinate where every pose states its uncertainty.
    let weights: Option<Vec<f64>> = match m.iter().filter(|r| r.u_um.is_some()).count() {
        0 => None,
        n if n == m.len() => Some(
            m.iter()
                .flat_map(|r| r.u_um.unwrap_or([1.0; 3]).map(|u| 1.0 / u))
                .collect(),
        ),
        _ => {
            let row = m.iter().position(|r| r.u_um.is_none()).unwrap_or(0) + 1;
            return Err(CalibrationError::Row {
                row,
                message: "states no uncertainty where other rows do".into(),
            });
        }
    };
    if let Some(w) = &weights
        && let Some(i) = w.iter().position(|w| !(w.is_finite() && *w > 0.0))
    {
        return Err(CalibrationError::Row {
            row: i / 3 + 1,
            message: "an uncertainty is not a positive number".into(),
        });
    }
    // With a prior and no stated uncertainties the data are weighted by the noise of the
    // unregularised fit (W = I/σ̂²), so data and prior are in the same units.
    let mut loo_unit_um = if weights.is_some() { f64::NAN } else { 1.0 };
    let weights = match (options.prior, weights) {
        (Some(_), None) => {
            let plain = calibrate_observed(
                design,
                m,
                Options {
                    prior: None,
                    ..options
                },
                observe,
            )?;
            let frame = if options.register { 6 } else { 0 };
            let dof = (3 * m.len()).saturating_sub(plain.identified.len() + frame);
            let sq: f64 = plain.residuals.iter().map(|r| r * r).sum();
            let sigma = if dof > 0 {
                (sq / dof as f64).sqrt()
            } else {
                0.0
            };
            loo_unit_um = sigma.max(1e-4);
            Some(vec![1.0 / loo_unit_um; 3 * m.len()])
        }
        (_, w) => w,
    };
    let (configs, nominal) = nominal_poses(design, m)?;
    let measured: Vec<Vec3> = m
        .iter()
        .map(|r| Vec3::new(r.p_mm[0], r.p_mm[1], r.p_mm[2]))
        .collect();
    // With --register, a first estimate of the frame from the nominal machine (Kabsch); the
    // fit then works in that frame, with a small correction.
    let frame0 = options.register.then(|| kabsch(&nominal, &measured));
    let target: Vec<Vec3> = match frame0 {
        Some((r, t)) => measured.iter().map(|q| r.inverse() * (q - t)).collect(),
        None => measured.clone(),
    };
    let rows = 3 * m.len();
    let regressors: Vec<DMatrix<f64>> = configs
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            regressor(design, c).ok_or_else(|| CalibrationError::Row {
                row: i + 1,
                message: "singular configuration (no error maps)".into(),
            })
        })
        .collect::<Result<_, _>>()?;
    let mut a = DMatrix::zeros(rows, N_PARAMS);
    for (i, r) in regressors.iter().enumerate() {
        a.view_mut((3 * i, 0), (3, N_PARAMS)).copy_from(r);
    }
    // The measuring frame's columns (µm per µm of translation, per µrad of rotation); the
    // machine's columns are analysed in their orthogonal complement, so a machine error that
    // only moves the measured points rigidly is absorbed by the frame.
    let frame_cols = options.register.then(|| {
        let mut f = DMatrix::zeros(rows, 6);
        for (i, p) in nominal.iter().enumerate() {
            for d in 0..3 {
                f[(3 * i + d, d)] = 1.0;
            }
            // ω × p, ω in µrad, p in mm: µm = 1e-3 · (ω × p).
            let cross = Matrix3::new(0.0, p.z, -p.y, -p.z, 0.0, p.x, p.y, -p.x, 0.0) * 1e-3;
            f.view_mut((3 * i, 3), (3, 3)).copy_from(&cross);
        }
        f
    });
    let analysed = match &frame_cols {
        Some(f) => {
            // An orthonormal basis of the frame's columns as far as they are independent
            // (two poses, or poses on one line, leave a rotation unobservable).
            let svd = f.clone().svd(true, false);
            let u = svd.u.expect("U was asked for");
            let s1 = svd.singular_values.max();
            let keep: Vec<usize> = (0..svd.singular_values.len())
                .filter(|i| svd.singular_values[*i] > 1e-10 * s1)
                .collect();
            let q = DMatrix::from_fn(rows, keep.len(), |r, c| u[(r, keep[c])]);
            let proj = &q * (q.transpose() * &a);
            &a - proj
        }
        None => a.clone(),
    };
    let reference = (0..N_PARAMS)
        .map(|k| a.column(k).norm())
        .fold(0.0, f64::max);
    let id = identifiability_against(&analysed, m.len(), Some(reference));
    // With a prior every parameter is estimated (the prior fixes what the poses cannot).
    let base: Vec<usize> = match options.prior {
        Some(_) => (0..N_PARAMS).collect(),
        None => id.base.clone(),
    };
    let n_frame = if options.register { 6 } else { 0 };
    let mut problem = Problem::new(
        design,
        (&configs, &nominal, &target),
        &base,
        options.register,
        observe,
    );
    problem.weights = weights.as_deref();
    let prior_rows: Option<Vec<f64>> = options.prior.map(|[um, urad]| {
        base.iter()
            .map(|&k| 1.0 / if is_angle(k) { urad } else { um })
            .collect()
    });
    problem.prior = prior_rows.as_deref();
    let residual_before = problem.residual_vector(&DVector::zeros(base.len() + n_frame));
    let (problem, report) = if base.len() + n_frame == 0 {
        // Nothing to fit (no column of the regressor is live).
        (problem, None)
    } else {
        let (p, r) = LevenbergMarquardt::new()
            .with_ftol(COST_TOL)
            .with_xtol(0.0)
            .with_gtol(0.0)
            .with_patience(MAX_ITERATIONS.div_ceil(base.len() + n_frame + 1).max(4))
            .minimize(problem);
        (p, Some(r.termination))
    };
    if !(problem.observe)(problem.jacobians.get()) {
        return Err(CalibrationError::Cancelled);
    }
    let x = problem.x.clone();
    let res = problem.residual_vector(&x).ok_or_else(|| {
        CalibrationError::Input(format!(
            "the exact model failed during the fit ({:?})",
            report
        ))
    })?;
    if !res.iter().all(|v| v.is_finite()) {
        return Err(CalibrationError::Input(
            "the fit diverged (non-finite residuals)".into(),
        ));
    }
    let iterations = problem.jacobians.get().min(MAX_ITERATIONS);
    // Standard deviations: σ² = cost / (rows − unknowns), Cov = σ² (JᵀJ)⁻¹ at the solution.
    // Without a spare row the noise cannot be estimated: the std is NaN (null in JSON).
    // Weighted by stated uncertainties: Cov = (Jᵀ W J)⁻¹, and χ²/dof says how the residual
    // compares with them.
    let unknowns = base.len() + n_frame;
    let weighted_sq = |r: &DVector<f64>| -> f64 {
        match &weights {
            Some(w) => r.iter().zip(w).map(|(r, w)| (r * w).powi(2)).sum(),
            None => r.norm_squared(),
        }
    };
    let dof = rows.saturating_sub(unknowns);
    let stated = m.iter().all(|r| r.u_um.is_some());
    let chi2_per_dof = weights.as_ref().filter(|_| stated).map(|_| {
        if dof > 0 {
            weighted_sq(&res) / dof as f64
        } else {
            f64::NAN
        }
    });
    let sigma2 = if weights.is_some() {
        1.0
    } else if dof > 0 {
        res.norm_squared() / dof as f64
    } else {
        f64::NAN
    };
    let jw = problem.jacobian_at(&x).map(|j| problem.weigh(j));
    let cov = match &jw {
        Some(j) if unknowns > 0 => {
            let mut jtj = j.transpose() * j;
            // The posterior: (Jᵀ W J + T⁻²)⁻¹.
            if let Some(p) = &prior_rows {
                for (b, w) in p.iter().enumerate() {
                    jtj[(b, b)] += w * w;
                }
            }
            let top = jtj.diagonal().max().max(f64::MIN_POSITIVE);
            jtj.pseudo_inverse(1e-14 * top)
                .unwrap_or_else(|_| DMatrix::from_element(unknowns, unknowns, f64::NAN))
        }
        _ => DMatrix::from_element(unknowns, unknowns, f64::NAN),
    };
    let mut body = [0.0; N_PARAMS];
    for (b, k) in base.iter().enumerate() {
        body[*k] = x[b];
    }
    let identified = base
        .iter()
        .enumerate()
        .map(|(b, k)| (*k, x[b], (sigma2 * cov[(b, b)].max(0.0)).sqrt()))
        .collect();
    let covariance = cov.view((0, 0), (base.len(), base.len())) * sigma2;
    let per_pose = |r: &DVector<f64>| -> Vec<f64> {
        (0..m.len())
            .map(|i| r.fixed_rows::<3>(3 * i).norm())
            .collect()
    };
    let residuals = per_pose(&res);
    // Each pose's standardised residual at the solution: (I − H_kk)^(−½) r_k with
    // H = J (JᵀJ)⁺ Jᵀ (weighted: in units of the stated σ), of unit variance per coordinate
    // under the noise model whatever the pose's leverage (a pose that alone fixes a
    // direction is not tested along it); the outlier rule ranks poses by it.
    let rw: DVector<f64> = match &weights {
        Some(w) => res.component_mul(&DVector::from_column_slice(w)),
        None => res.clone(),
    };
    let loo: Vec<f64> = (0..m.len())
        .map(|i| {
            let r = rw.fixed_rows::<3>(3 * i).into_owned();
            let h = match &jw {
                Some(j) if unknowns > 0 && cov.iter().all(|v| v.is_finite()) => {
                    let jk = j.rows(3 * i, 3);
                    jk * &cov * jk.transpose()
                }
                _ => DMatrix::zeros(3, 3),
            };
            let i_h = Matrix3::identity() - Matrix3::from_iterator(h.iter().copied());
            let eig = nalgebra::SymmetricEigen::new(0.5 * (i_h + i_h.transpose()));
            let mut t = Vec3::zeros();
            for e in 0..3 {
                let lambda = eig.eigenvalues[e];
                if lambda > 1e-6 {
                    let v = eig.eigenvectors.column(e);
                    t[e] = v.dot(&r) / lambda.sqrt();
                }
            }
            t.norm()
        })
        .collect();
    let residuals_before = match residual_before {
        Some(before) if !options.register => per_pose(&before),
        // Registered: the nominal machine in the fitted frame.
        _ => {
            let mut x0 = x.clone();
            x0.rows_mut(0, base.len()).fill(0.0);
            problem
                .residual_vector(&x0)
                .map(|r| per_pose(&r))
                .unwrap_or_default()
        }
    };
    let register = frame0.map(|(r0, t0)| {
        let dt = Vec3::new(x[base.len()], x[base.len() + 1], x[base.len() + 2]) * 1e-3;
        let w = Vec3::new(x[base.len() + 3], x[base.len() + 4], x[base.len() + 5]) * 1e-6;
        // target = R0⁻¹(q − t0) ≈ exp(ω) P + δt, so q = R0 exp(ω) P + R0 δt + t0.
        Register {
            rotation: r0 * Rotation3::new(w),
            translation_mm: r0 * dt + t0,
        }
    });
    let summary = super::ErrorSummary::of(&residuals);
    Ok(Calibration {
        poses: m.len(),
        rank: id.rank,
        identified,
        unidentifiable: id.unidentifiable,
        o: id.o,
        condition: id.condition,
        residual_rms: summary.rms_um,
        residual_max: summary.max_um,
        residuals,
        residuals_before,
        iterations,
        body,
        register,
        covariance,
        chi2_per_dof,
        loo,
        loo_unit_um,
    })
}

/// The least-squares problem for `levenberg_marquardt` (a port of MINPACK's LMDER): the
/// unknowns are the base parameters (µm, µrad) and, with `--register`, a translation (µm)
/// and a rotation vector (µrad) of the measuring frame on top of the Kabsch estimate.
struct Problem<'a> {
    design: &'a Design,
    configs: &'a [Configuration],
    nominal: &'a [Vec3],
    target: &'a [Vec3],
    base: &'a [usize],
    x: DVector<f64>,
    register: bool,
    /// Jacobian evaluations so far (one an iteration; `jacobian` takes `&self`).
    jacobians: std::cell::Cell<usize>,
    /// Told each iteration; false stops the fit (cancel).
    observe: &'a dyn Fn(usize) -> bool,
    /// 1/u per residual row (µm⁻¹) where the poses state their uncertainty.
    weights: Option<&'a [f64]>,
    /// 1/τ per base unknown: the prior's rows `x_b / τ_b` after the data's.
    prior: Option<&'a [f64]>,
}

/// Forward-difference step of the exact model's Jacobian, µm or µrad.
const FD_STEP: f64 = 1e-2;

impl<'a> Problem<'a> {
    /// The problem over `base` (and the frame's six with `register`) for the poses'
    /// configurations, nominal P and targets, starting at 0.
    fn new(
        design: &'a Design,
        (configs, nominal, target): (&'a [Configuration], &'a [Vec3], &'a [Vec3]),
        base: &'a [usize],
        register: bool,
        observe: &'a dyn Fn(usize) -> bool,
    ) -> Self {
        Self {
            design,
            configs,
            nominal,
            target,
            base,
            x: DVector::zeros(base.len() + if register { 6 } else { 0 }),
            register,
            jacobians: std::cell::Cell::new(0),
            observe,
            weights: None,
            prior: None,
        }
    }

    /// Rows scaled by the weights (the residual or the Jacobian the fit minimises with).
    fn weigh(&self, mut a: DMatrix<f64>) -> DMatrix<f64> {
        if let Some(w) = self.weights {
            for (i, w) in w.iter().enumerate() {
                a.row_mut(i).scale_mut(*w);
            }
        }
        a
    }

    fn body(&self, x: &DVector<f64>) -> [f64; N_PARAMS] {
        let mut body = [0.0; N_PARAMS];
        for (b, k) in self.base.iter().enumerate() {
            body[*k] = x[b];
        }
        body
    }

    /// The frame correction `(ω, δt)` of `x`: rotation (rad) and translation (µm).
    fn frame(&self, x: &DVector<f64>) -> (Rotation3<f64>, Vec3) {
        if !self.register {
            return (Rotation3::identity(), Vec3::zeros());
        }
        let n = self.base.len();
        let w = Vec3::new(x[n + 3], x[n + 4], x[n + 5]) * 1e-6;
        (Rotation3::new(w), Vec3::new(x[n], x[n + 1], x[n + 2]))
    }

    /// The displacement of P per pose (µm, world) by the exact model.
    fn displacements(&self, body: &[f64]) -> Option<Vec<Vec3>> {
        self.configs
            .par_iter()
            .map(|c| exact_dp_um(self.design, c, body).ok())
            .collect()
    }

    /// measured − model (µm), 3 a pose.
    fn residual_vector(&self, x: &DVector<f64>) -> Option<DVector<f64>> {
        let dp = self.displacements(&self.body(x))?;
        let (rot, dt) = self.frame(x);
        let mut out = DVector::zeros(3 * self.configs.len());
        for (i, (p, d)) in self.nominal.iter().zip(&dp).enumerate() {
            // model − nominal = (R − I) P + R d + δt, in µm, without cancelling ~500 mm.
            let turned = (rot.matrix() - Matrix3::identity()) * p * 1e3 + rot * d + dt;
            let r = (self.target[i] - p) * 1e3 - turned;
            out.fixed_rows_mut::<3>(3 * i).copy_from(&r);
        }
        Some(out)
    }

    /// The residual's Jacobian: the exact model's by forward differences over the base
    /// parameters (the first-order regressor is off by the errors' second-order effects,
    /// which the fit must not stall on), the frame's analytically.
    fn jacobian_at(&self, x: &DVector<f64>) -> Option<DMatrix<f64>> {
        let body = self.body(x);
        let (rot, _) = self.frame(x);
        let d0 = self.displacements(&body)?;
        let rows = 3 * self.configs.len();
        let n = self.base.len();
        let cols: Vec<Option<Vec<Vec3>>> = (0..n)
            .into_par_iter()
            .map(|b| {
                let mut up = body;
                up[self.base[b]] += FD_STEP;
                self.configs
                    .iter()
                    .zip(&d0)
                    .map(|(c, d)| {
                        exact_dp_um(self.design, c, &up)
                            .ok()
                            .map(|u| rot * ((u - d) / FD_STEP))
                    })
                    .collect()
            })
            .collect();
        let mut j = DMatrix::zeros(rows, x.len());
        for (b, col) in cols.into_iter().enumerate() {
            for (i, v) in col?.into_iter().enumerate() {
                for d in 0..3 {
                    j[(3 * i + d, b)] = -v[d];
                }
            }
        }
        if self.register {
            for (i, (p, d)) in self.nominal.iter().zip(&d0).enumerate() {
                let q = rot * (p + d * 1e-3);
                for k in 0..3 {
                    j[(3 * i + k, n + k)] = -1.0;
                }
                // ∂(exp(ω) q)/∂ω = −[q]×, per µrad: µm = 1e-3 mm·µrad.
                let cross = Matrix3::new(0.0, q.z, -q.y, -q.z, 0.0, q.x, q.y, -q.x, 0.0) * 1e-3;
                j.view_mut((3 * i, n + 3), (3, 3)).copy_from(&(-cross));
            }
        }
        Some(j)
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.x.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.x.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        // The crate minimises ½‖r‖²; its sign convention is r = model − data. Where the
        // exact model has no solution (a trial step far too long), a huge residual makes the
        // step rejected and the trust region shrink, instead of ending the fit.
        let data = self
            .residual_vector(&self.x)
            .map(|r| -r)
            .map(|r| match self.weights {
                Some(w) => r.component_mul(&DVector::from_column_slice(w)),
                None => r,
            })
            .unwrap_or_else(|| DVector::from_element(3 * self.configs.len(), 1e12));
        Some(match self.prior {
            Some(p) => {
                let n = data.len();
                let mut all = DVector::zeros(n + p.len());
                all.rows_mut(0, n).copy_from(&data);
                for (b, w) in p.iter().enumerate() {
                    all[n + b] = self.x[b] * w;
                }
                all
            }
            None => data,
        })
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        // One Jacobian an iteration (MINPACK evaluates it at accepted points only): the
        // iteration limit is counted here. Past it the Jacobian is refused, which ends the
        // minimisation at the last accepted point.
        self.jacobians.set(self.jacobians.get() + 1);
        if self.jacobians.get() > MAX_ITERATIONS || !(self.observe)(self.jacobians.get()) {
            return None;
        }
        self.jacobian_at(&self.x).map(|j| {
            let data = -self.weigh(j);
            match self.prior {
                Some(p) => {
                    let (n, c) = data.shape();
                    let mut all = DMatrix::zeros(n + p.len(), c);
                    all.view_mut((0, 0), (n, c)).copy_from(&data);
                    for (b, w) in p.iter().enumerate() {
                        all[(n + b, b)] = *w;
                    }
                    all
                }
                None => data,
            }
        })
    }
}

/// The true values of the identified base combinations of a known machine: each base
/// parameter plus the unidentifiable ones confounded with it (what identification can
/// recover, to first order).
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

/// The true values of the identified base parameters through the exact model: the base
/// values that, with the unidentifiable parameters at 0, best reproduce the true machine's
/// noise-free P at the measured poses (Gauss–Newton from [`true_identified`]). They differ
/// from the first-order combination by the second-order effects of the parameters held at 0
/// (about (20 µm)² / 2·300 mm ≈ 0.7 nm in P), which weak base directions amplify by the
/// condition number; this is what a noise-free fit can recover, so it is what `identified`
/// is compared with.
pub fn true_identified_exact(
    design: &Design,
    cal: &Calibration,
    m: &[Measurement],
    truth: &[f64; N_PARAMS],
) -> Result<Vec<f64>, CalibrationError> {
    let (configs, nominal) = nominal_poses(design, m)?;
    let target: Vec<Vec3> = configs
        .iter()
        .zip(&nominal)
        .enumerate()
        .map(|(i, (c, p))| {
            exact_dp_um(design, c, truth)
                .map(|d| p + d * 1e-3)
                .map_err(|e| CalibrationError::Row {
                    row: i + 1,
                    message: format!("the exact model: {e}"),
                })
        })
        .collect::<Result<_, _>>()?;
    let base: Vec<usize> = cal.identified.iter().map(|(k, _, _)| *k).collect();
    let problem = Problem::new(design, (&configs, &nominal, &target), &base, false, &|_| {
        true
    });
    let mut x = DVector::from_vec(true_identified(cal, truth));
    let fail = || CalibrationError::Input("the exact model failed in the projection".into());
    for _ in 0..20 {
        let r = problem.residual_vector(&x).ok_or_else(fail)?;
        let j = problem.jacobian_at(&x).ok_or_else(fail)?;
        // r = data − model and J = ∂r/∂x: the step solves J δ ≈ −r.
        let step = j
            .clone()
            .svd(true, true)
            .solve(&r, 1e-14)
            .map_err(|_| fail())?;
        x -= &step;
        if step.norm() <= 1e-12 * x.norm().max(1.0) {
            break;
        }
    }
    Ok(x.iter().copied().collect())
}

/// The outlier rule's multiple of the robust scale (docs/model.md §12.4 "Outliers").
pub const OUTLIER_K: f64 = 5.0;
/// The most poses the rule sets aside, as a share of all.
pub const MAX_REJECTED_SHARE: f64 = 0.2;
/// The floor of the robust scale without stated uncertainties, µm (noise-free data is
/// never rejected); with them the floor is the stated σ (1 in its units).
pub const SCALE_FLOOR_UM: f64 = 0.01;
/// The median of a χ variable with 3 degrees of freedom: a 3-D residual's norm over σ.
const CHI3_MEDIAN: f64 = 1.538_172;

/// A pose the outlier rule set aside.
#[derive(Debug, Clone, PartialEq)]
pub struct Rejected {
    /// Its row in the measurements (from 1).
    pub row: usize,
    /// |measured − calibrated model| at it, the model fitted without it (µm).
    pub residual_um: f64,
}

/// A fit with the outlier rule: the calibration of the poses kept, and those set aside.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustFit {
    pub cal: Calibration,
    pub rejected: Vec<Rejected>,
    /// The rows kept (indices into the measurements).
    pub kept: Vec<usize>,
}

/// [`calibrate_observed`] with the outlier rule when `robust` (docs/model.md §12.4): fit,
/// then while the pose with the largest standardised residual exceeds [`OUTLIER_K`] times
/// the robust scale of the others (their median over that of a χ₃, floored at
/// [`SCALE_FLOOR_UM`] or the stated σ), set it aside and fit again; at most
/// [`MAX_REJECTED_SHARE`] of the poses.
pub fn calibrate_robust(
    design: &Design,
    m: &[Measurement],
    options: Options,
    robust: bool,
    observe: &dyn Fn(usize) -> bool,
) -> Result<RobustFit, CalibrationError> {
    let mut kept: Vec<usize> = (0..m.len()).collect();
    let mut set_aside: Vec<usize> = Vec::new();
    let limit = (m.len() as f64 * MAX_REJECTED_SHARE).floor() as usize;
    let weighted = m.first().is_some_and(|r| r.u_um.is_some());
    loop {
        let rows: Vec<Measurement> = kept.iter().map(|&i| m[i]).collect();
        let cal = calibrate_observed(design, &rows, options, observe)?;
        // The floor in the residuals' units: µm (a prior weighs the data by σ̂, so it is
        // 0.01 µm over σ̂ there), or the stated σ.
        let floor = if weighted {
            1.0
        } else {
            SCALE_FLOOR_UM / cal.loo_unit_um
        };
        let worst = (0..cal.loo.len())
            .filter(|i| cal.loo[*i].is_finite())
            .max_by(|a, b| cal.loo[*a].total_cmp(&cal.loo[*b]));
        let outlier = worst.filter(|&w| {
            let mut others: Vec<f64> = (cal.loo.iter().enumerate())
                .filter(|(i, v)| *i != w && v.is_finite())
                .map(|(_, v)| *v)
                .collect();
            if others.is_empty() {
                return false;
            }
            others.sort_by(f64::total_cmp);
            let median = others[others.len() / 2];
            let scale = (median / CHI3_MEDIAN).max(floor);
            cal.loo[w] > OUTLIER_K * scale
        });
        match outlier {
            Some(w) if robust && set_aside.len() < limit && kept.len() > 2 => {
                set_aside.push(kept.remove(w));
            }
            _ => {
                // Each pose set aside, against the model fitted without it.
                let rejected = set_aside
                    .iter()
                    .map(|&i| Rejected {
                        row: i + 1,
                        residual_um: model_residual_um(design, &m[i], &cal).unwrap_or(f64::NAN),
                    })
                    .collect();
                return Ok(RobustFit {
                    cal,
                    rejected,
                    kept,
                });
            }
        }
    }
}

/// |measured − model| (µm) of a pose under a calibration (its measuring frame applied).
fn model_residual_um(design: &Design, m: &Measurement, cal: &Calibration) -> Option<f64> {
    let c = crate::kinematics::forward(design, crate::kinematics::MotorAngles(m.motors)).ok()?;
    let p = super::exact_p(design, &c, &cal.body).ok()?;
    let p = match &cal.register {
        Some(r) => r.rotation * p + r.translation_mm,
        None => p,
    };
    Some((Vec3::from(m.p_mm) - p).norm() * 1e3)
}

/// Held-out measurements against the nominal and the calibrated model
/// (docs/model.md §12.4 "Validation").
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    pub poses: usize,
    /// |measured − model| over the held-out poses, the nominal machine (µm).
    pub nominal: super::ErrorSummary,
    /// The same for the calibrated machine.
    pub calibrated: super::ErrorSummary,
    /// `1 − calibrated.rms / nominal.rms`.
    pub improvement: f64,
}

/// Compares held-out measurements `m` (not used in the fit) with the nominal machine's and
/// the calibrated machine's exact forward kinematics at the commanded angles, both in the
/// calibration's measuring frame where it identified one. A row whose angles have no
/// assembly is refused by its row.
pub fn validate(
    design: &Design,
    cal: &Calibration,
    m: &[Measurement],
) -> Result<Validation, CalibrationError> {
    let nominal_body = [0.0; N_PARAMS];
    let mut nominal = Vec::with_capacity(m.len());
    let mut calibrated = Vec::with_capacity(m.len());
    for (i, r) in m.iter().enumerate() {
        let row = |message: String| CalibrationError::Row {
            row: i + 1,
            message,
        };
        let c = crate::kinematics::forward(design, crate::kinematics::MotorAngles(r.motors))
            .map_err(|e| row(format!("the motor angles are unreachable: {e}")))?;
        let at = |body: &[f64]| -> Result<f64, CalibrationError> {
            let p = super::exact_p(design, &c, body).map_err(|e| row(e.to_string()))?;
            let p = match &cal.register {
                Some(f) => f.rotation * p + f.translation_mm,
                None => p,
            };
            Ok((Vec3::from(r.p_mm) - p).norm() * 1e3)
        };
        nominal.push(at(&nominal_body)?);
        calibrated.push(at(&cal.body)?);
    }
    let nominal = super::ErrorSummary::of(&nominal);
    let calibrated = super::ErrorSummary::of(&calibrated);
    let improvement = if nominal.rms_um > 0.0 {
        1.0 - calibrated.rms_um / nominal.rms_um
    } else {
        0.0
    };
    Ok(Validation {
        poses: m.len(),
        nominal,
        calibrated,
        improvement,
    })
}

/// The identified values' correlations beyond `limit` in magnitude, largest first:
/// `(a, b, ρ)` with `a`, `b` parameter indices (into the 60).
pub fn correlated(cal: &Calibration, limit: f64) -> Vec<(usize, usize, f64)> {
    let n = cal.identified.len().min(cal.covariance.nrows());
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (cal.covariance[(i, i)], cal.covariance[(j, j)]);
            if a > 0.0 && b > 0.0 {
                let rho = cal.covariance[(i, j)] / (a * b).sqrt();
                if rho.is_finite() && rho.abs() > limit {
                    out.push((cal.identified[i].0, cal.identified[j].0, rho));
                }
            }
        }
    }
    out.sort_by(|x, y| y.2.abs().total_cmp(&x.2.abs()));
    out
}

/// The prior scales `auto` tries (µm and µrad together), a log grid.
pub const PRIOR_GRID: &[f64] = &[0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0];

/// `--prior auto`: the prior scale (the same in µm and µrad) of [`PRIOR_GRID`] whose MAP
/// fits predict held-out poses best, by 5-fold cross-validation over the poses (pose `i`
/// in fold `i mod 5`); the scale and its held-out rms (µm).
pub fn choose_prior(
    design: &Design,
    m: &[Measurement],
    options: Options,
    observe: &dyn Fn(usize) -> bool,
) -> Result<([f64; 2], f64), CalibrationError> {
    const FOLDS: usize = 5;
    if m.len() < 2 * FOLDS {
        return Err(CalibrationError::Input(format!(
            "{} poses: the prior's cross-validation needs at least {}",
            m.len(),
            2 * FOLDS
        )));
    }
    let mut best: Option<([f64; 2], f64)> = None;
    for &tau in PRIOR_GRID {
        let mut sq = 0.0;
        for f in 0..FOLDS {
            let fit: Vec<Measurement> = (0..m.len())
                .filter(|i| i % FOLDS != f)
                .map(|i| m[i])
                .collect();
            let held: Vec<Measurement> = (0..m.len())
                .filter(|i| i % FOLDS == f)
                .map(|i| m[i])
                .collect();
            let o = Options {
                prior: Some([tau, tau]),
                ..options
            };
            let cal = calibrate_observed(design, &fit, o, observe)?;
            let v = validate(design, &cal, &held)?;
            sq += v.calibrated.rms_um.powi(2) * held.len() as f64;
        }
        let rms = (sq / m.len() as f64).sqrt();
        if best.is_none_or(|(_, b)| rms < b) {
            best = Some(([tau, tau], rms));
        }
    }
    best.ok_or_else(|| CalibrationError::Input("no prior scale to try".into()))
}
