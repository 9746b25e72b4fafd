//! Kinematic calibration of the compensatable errors (docs/model.md §10), maths only:
//! the 60 primitives of a built machine, each fixed in its own body; their world-frame
//! regressor over measured poses; identifiability by QR with column pivoting; identification
//! by Levenberg–Marquardt on the exact model; compensation (the motor angles that put P at a
//! target through the calibrated model); synthetic measurements of a known machine.
//!
//!
//! The rooms: this file holds the model (names, the change of frame, the exact position of
//! P, the regressor); [`identify`] the identifiability analysis and the fit; [`compensate`]
//! the compensated inverse kinematics and the before/after comparison; [`plan`] the
//! D-optimal pose planning; [`io`] the measurement CSV and the calibrated machine's TOML;
//! [`study`] the whole calibration a review asks for (outliers, prior, validation).

pub mod compensate;
pub mod identify;
pub mod io;
pub mod plan;
pub mod study;

pub use compensate::{BeforeAfter, ErrorSummary, before_after, compensated_ik};
pub use identify::{
    Calibration, Options, Register, Rejected, RobustFit, Validation, calibrate, calibrate_observed,
    calibrate_robust, calibrate_with, choose_prior, correlated, is_angle, true_identified,
    validate,
};
pub use study::{Prior, Settings, Study, study};

use crate::design::Design;
use crate::error_model::ErrorMaps;
use crate::error_model::exact::{self, ChainPrimitives, ExactError, PrimitiveErrors};
use crate::error_model::sources::N_SOURCES;
use crate::kinematics::{self, Configuration, Pose, Vec3};
use nalgebra::DMatrix;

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
    let p = config.frame.to_world(&config.local.p);
    Ok(p + exact_dp_um(design, config, body)? * 1e-3)
}

/// The displacement of P (µm, world axes) that the body errors cause at the motor angles of
/// `config`, by the exact model (§4 with §10). Kept apart from the nominal position so a
/// small difference does not lose digits against the ~500 mm of P.
pub fn exact_dp_um(
    design: &Design,
    config: &Configuration,
    body: &[f64],
) -> Result<Vec3, ExactError> {
    let sol = exact::solve(design, config, &local_primitives(body, config))?;
    Ok(config.frame.to_world(&sol.dr_um))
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

/// One measured pose: the commanded motor angles (rad), the measured P (mm, world) and,
/// where the file states it, the 1σ uncertainty of each coordinate (µm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    pub motors: [f64; 3],
    pub p_mm: [f64; 3],
    pub u_um: Option<[f64; 3]>,
}

/// The regressor at θ0 from the one at θ0 = 0 of the same (ρ, z): every local quantity is
/// independent of θ0 (docs/model.md §6), so only the base-fixed columns of chains 1 and 2
/// (world axes) and the rows (world axes) turn. Cheaper than [`regressor`] by the error maps.
pub fn regressor_turned(at_zero: &DMatrix<f64>, theta0: f64) -> DMatrix<f64> {
    let (s, c) = theta0.sin_cos();
    let mut a = at_zero.clone();
    // Columns: a world vector (x, y, z) is (x c + y s, −x s + y c, z) locally.
    for i in 0..2 {
        for first in [20 * i, 20 * i + 3] {
            let (r, t) = (at_zero.column(first), at_zero.column(first + 1));
            let x = r * c - t * s;
            let y = r * s + t * c;
            a.set_column(first, &x);
            a.set_column(first + 1, &y);
        }
    }
    // Rows: local (r, t, z) to world.
    let (r, t) = (a.row(0).into_owned(), a.row(1).into_owned());
    a.set_row(0, &(&r * c - &t * s));
    a.set_row(1, &(&r * s + &t * c));
    a
}

/// Why a calibration failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    #[error("measurements: {0}")]
    Input(String),
    #[error("row {row}: {message}")]
    Row { row: usize, message: String },
    /// A row of the held-out measurements (a study's validation).
    #[error("row {row}: {message}")]
    HeldOut { row: usize, message: String },
    #[error("cancelled")]
    Cancelled,
}

/// Gives `n` of the measurements (rows chosen by `seed`, at most all) a gross error of `mm`
/// in a random direction, as a beam break or a wrong reflector would; the rows (from 0),
/// ascending.
pub fn add_gross_errors(m: &mut [Measurement], n: usize, mm: f64, seed: u64) -> Vec<usize> {
    use rand::seq::SliceRandom;
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x0bad_f00d);
    let mut rows: Vec<usize> = (0..m.len()).collect();
    rows.shuffle(&mut rng);
    rows.truncate(n.min(m.len()));
    rows.sort_unstable();
    for &i in &rows {
        // A uniform direction: z uniform in [−1, 1], the azimuth uniform.
        let z: f64 = rng.random_range(-1.0..=1.0);
        let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let r = (1.0 - z * z).max(0.0).sqrt();
        let dir = [r * a.cos(), r * a.sin(), z];
        for (p, d) in m[i].p_mm.iter_mut().zip(dir) {
            *p += mm * d;
        }
    }
    rows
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
                u_um: None,
            })
        })
        .collect()
}

/// The default pose set of `calibrate --simulate`: an `nr × nz` grid of ρ × z over the
/// task section, edges included, pose `k` at θ0 = k·360°/N.
pub fn default_poses(design: &Design, nr: usize, nz: usize) -> Vec<Configuration> {
    grid_poses(design, nr, nz, nr * nz)
}

/// `n` poses over the task section for `--simulate --poses n`: 10 × 6 for 60 (the
/// contract's default), else an `nr × nz` grid with `nr·nz ≥ n` sampled evenly; pose `k` at
/// θ0 = k·360°/n.
pub fn simulated_poses(design: &Design, n: usize) -> Vec<Configuration> {
    if n == 60 {
        return default_poses(design, 10, 6);
    }
    let nz = ((n as f64 * 0.6).sqrt().round() as usize).max(2);
    let nr = n.div_ceil(nz).max(2);
    grid_poses(design, nr, nz, n)
}

/// `n` poses: pose `k` at node `⌊k·nr·nz/n⌋` of the `nr × nz` grid (ρ-major, both ends
/// included) and θ0 = k·360°/n; unreachable ones left out.
fn grid_poses(design: &Design, nr: usize, nz: usize, n: usize) -> Vec<Configuration> {
    let t = &design.task;
    (0..n)
        .filter_map(|k| {
            let node = k * (nr * nz) / n;
            let (i, j) = (node / nz, node % nz);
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

/// A histogram of per-pose residuals (µm) over `[0, max]` in `bins` equal bins:
/// `(centre, width, count)` each (the panel's and the report's charts).
pub fn residual_bins(v: &[f64], bins: usize) -> Vec<(f64, f64, usize)> {
    let bins = bins.max(1);
    let width = v.iter().cloned().fold(0.0, f64::max).max(1e-12) / bins as f64;
    let mut counts = vec![0usize; bins];
    for x in v {
        counts[((x / width) as usize).min(bins - 1)] += 1;
    }
    counts
        .into_iter()
        .enumerate()
        .map(|(i, c)| ((i as f64 + 0.5) * width, width, c))
        .collect()
}

/// A histogram of the kept poses' residuals with the poses set aside marked
/// ([`residual_bins_marked`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MarkedBins {
    /// Over `[0, max of the kept]`: `(centre, width, kept, set aside)` each.
    pub bins: Vec<(f64, f64, usize, usize)>,
    /// The poses set aside whose residual is beyond the kept ones' range, and their range
    /// (µm): drawn as one bar past the axis' end.
    pub beyond: usize,
    pub beyond_range: (f64, f64),
}

/// The residuals `v` of the poses kept in `bins` equal bins over their own range (a gross
/// error would squeeze them into one), the poses set aside (`marked`) counted in the bin
/// they fall in, or beyond the range.
pub fn residual_bins_marked(v: &[f64], marked: &[f64], bins: usize) -> MarkedBins {
    let base = residual_bins(v, bins);
    let top = base.last().map_or(0.0, |b| b.0 + 0.5 * b.1);
    let mut out: Vec<(f64, f64, usize, usize)> =
        base.iter().map(|&(c, w, n)| (c, w, n, 0)).collect();
    let (mut beyond, mut lo, mut hi) = (0, f64::INFINITY, 0.0f64);
    for x in marked.iter().filter(|x| x.is_finite()) {
        if *x <= top && !out.is_empty() {
            let w = out[0].1;
            let k = ((x / w) as usize).min(out.len() - 1);
            out[k].3 += 1;
        } else {
            beyond += 1;
            lo = lo.min(*x);
            hi = hi.max(*x);
        }
    }
    MarkedBins {
        bins: out,
        beyond,
        beyond_range: if beyond > 0 { (lo, hi) } else { (0.0, 0.0) },
    }
}

/// An unidentifiable parameter's combination as text: "0.5 chain1.db_x − 1.2 chain2.uB_z",
/// or why there is none (a zero column, or one confounded with the measuring frame only).
pub fn combination(combo: &[(usize, f64)]) -> String {
    let names = param_names();
    if combo.is_empty() {
        return "— (no first-order effect on P)".into();
    }
    combo
        .iter()
        .enumerate()
        .map(|(i, (b, c))| {
            let sign = if *c < 0.0 {
                "− "
            } else if i > 0 {
                "+ "
            } else {
                ""
            };
            format!("{sign}{:.4} {}", c.abs(), names[*b])
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// A random body-error set, each primitive uniform in ±`amplitude` (µm / µrad), seeded.
pub fn random_body(seed: u64, amplitude: f64) -> [f64; N_PARAMS] {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    std::array::from_fn(|_| rng.random_range(-amplitude..=amplitude))
}
