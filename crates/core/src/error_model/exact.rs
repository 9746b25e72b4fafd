//! The exact perturbed model (docs/model.md §4): the six strut-closure equations solved by
//! Newton's method for the platform's displacement `Δr` and rotation `θ` at fixed motor
//! angles. This is the ground truth the first-order maps are tested against.
//!
//! The solve runs in world coordinates with the configuration's real θ0; primitive errors
//! come in, and results go out, on the local frame `(r̂, t̂, ẑ)` in user units (µm, µrad).

use super::sources::{N_ORIENTATION, N_POSITION, N_SOURCES};
use crate::design::Design;
use crate::kinematics::{Configuration, SIGMA, Vec3};
use nalgebra::{Rotation3, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Residual below which the closure counts as solved, mm (docs/model.md §4).
pub const RESIDUAL_TOL_MM: f64 = 1e-12;
/// Newton iterations before giving up (docs/model.md §4).
pub const MAX_ITERATIONS: usize = 50;

/// The 20 primitive errors of one chain (docs/model.md §4), in µm / µrad, local frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ChainPrimitives {
    pub db_r: f64,
    pub db_t: f64,
    pub db_z: f64,
    #[serde(rename = "uB_r")]
    pub ub_r: f64,
    #[serde(rename = "uB_t")]
    pub ub_t: f64,
    #[serde(rename = "uB_z")]
    pub ub_z: f64,
    pub dl1: f64,
    #[serde(rename = "uC_r")]
    pub uc_r: f64,
    #[serde(rename = "uC_t")]
    pub uc_t: f64,
    #[serde(rename = "uC_z")]
    pub uc_z: f64,
    #[serde(rename = "deC")]
    pub de_c: f64,
    pub da_r: f64,
    pub da_t: f64,
    pub da_z: f64,
    #[serde(rename = "uA_r")]
    pub ua_r: f64,
    #[serde(rename = "uA_t")]
    pub ua_t: f64,
    #[serde(rename = "uA_z")]
    pub ua_z: f64,
    #[serde(rename = "deA")]
    pub de_a: f64,
    pub dl2_1: f64,
    pub dl2_2: f64,
}

/// Primitive errors of the whole mechanism (`exact --errors FILE`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PrimitiveErrors {
    pub chain1: ChainPrimitives,
    pub chain2: ChainPrimitives,
    pub chain3: ChainPrimitives,
}

/// Why the exact model could not be solved, or its input is bad.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExactError {
    /// Newton's method used every iteration without reaching the residual tolerance.
    #[error(
        "exact solver did not converge in {iterations} iterations (residual {residual_mm:.3e} mm)"
    )]
    NotConverged { iterations: usize, residual_mm: f64 },
    /// A residual became NaN or infinite (errors so large that the geometry overflows).
    #[error(
        "exact solver stopped at iteration {iteration}: the closure residual is not a finite number (are the errors physically sized?)"
    )]
    NonFiniteResidual { iteration: usize },
    /// The closure equations' Jacobian is singular at the current iterate, so no Newton
    /// step exists (e.g. the two struts of a parallelogram coincide).
    #[error(
        "exact solver stopped at iteration {iteration}: the closure Jacobian is singular (residual {residual_mm:.3e} mm)"
    )]
    SingularJacobian { iteration: usize, residual_mm: f64 },
    /// A primitive error is NaN or infinite.
    #[error("primitive error '{field}' = {value} is not a finite number")]
    NotFinite { field: String, value: f64 },
    /// The errors file could not be read or parsed.
    #[error("errors file{where_}: {message}")]
    Parse { where_: String, message: String },
}

impl ChainPrimitives {
    fn db(&self) -> Vec3 {
        Vec3::new(self.db_r, self.db_t, self.db_z)
    }
    fn ub(&self) -> Vec3 {
        Vec3::new(self.ub_r, self.ub_t, self.ub_z)
    }
    fn uc(&self) -> Vec3 {
        Vec3::new(self.uc_r, self.uc_t, self.uc_z)
    }
    fn da(&self) -> Vec3 {
        Vec3::new(self.da_r, self.da_t, self.da_z)
    }
    fn ua(&self) -> Vec3 {
        Vec3::new(self.ua_r, self.ua_t, self.ua_z)
    }
    /// The 20 values with their names (`db_r`, …, `dl2_2`), in docs/model.md §4's order.
    pub fn values(&self) -> [(&'static str, f64); 20] {
        [
            ("db_r", self.db_r),
            ("db_t", self.db_t),
            ("db_z", self.db_z),
            ("uB_r", self.ub_r),
            ("uB_t", self.ub_t),
            ("uB_z", self.ub_z),
            ("dl1", self.dl1),
            ("uC_r", self.uc_r),
            ("uC_t", self.uc_t),
            ("uC_z", self.uc_z),
            ("deC", self.de_c),
            ("da_r", self.da_r),
            ("da_t", self.da_t),
            ("da_z", self.da_z),
            ("uA_r", self.ua_r),
            ("uA_t", self.ua_t),
            ("uA_z", self.ua_z),
            ("deA", self.de_a),
            ("dl2_1", self.dl2_1),
            ("dl2_2", self.dl2_2),
        ]
    }
    /// The same 20, to set by name.
    pub fn values_mut(&mut self) -> [(&'static str, &mut f64); 20] {
        [
            ("db_r", &mut self.db_r),
            ("db_t", &mut self.db_t),
            ("db_z", &mut self.db_z),
            ("uB_r", &mut self.ub_r),
            ("uB_t", &mut self.ub_t),
            ("uB_z", &mut self.ub_z),
            ("dl1", &mut self.dl1),
            ("uC_r", &mut self.uc_r),
            ("uC_t", &mut self.uc_t),
            ("uC_z", &mut self.uc_z),
            ("deC", &mut self.de_c),
            ("da_r", &mut self.da_r),
            ("da_t", &mut self.da_t),
            ("da_z", &mut self.da_z),
            ("uA_r", &mut self.ua_r),
            ("uA_t", &mut self.ua_t),
            ("uA_z", &mut self.ua_z),
            ("deA", &mut self.de_a),
            ("dl2_1", &mut self.dl2_1),
            ("dl2_2", &mut self.dl2_2),
        ]
    }
}

impl PrimitiveErrors {
    /// The three chains' primitives.
    pub fn chains(&self) -> [&ChainPrimitives; 3] {
        [&self.chain1, &self.chain2, &self.chain3]
    }
    /// Mutable access to chain `i` (0-based).
    pub fn chain_mut(&mut self, i: usize) -> &mut ChainPrimitives {
        match i {
            0 => &mut self.chain1,
            1 => &mut self.chain2,
            _ => &mut self.chain3,
        }
    }

    /// Checks every value is finite, naming the first that is not.
    pub fn validate(&self) -> Result<(), ExactError> {
        for (i, chain) in self.chains().iter().enumerate() {
            for (name, value) in chain.values() {
                if !value.is_finite() {
                    return Err(ExactError::NotFinite {
                        field: format!("chain{}.{name}", i + 1),
                        value,
                    });
                }
            }
        }
        Ok(())
    }

    /// Parses a TOML (or, when `json` is true, JSON) errors file.
    pub fn parse(text: &str, json: bool) -> Result<Self, ExactError> {
        let parsed: Self = if json {
            serde_json::from_str(text).map_err(|e| ExactError::Parse {
                where_: format!(", line {}", e.line()),
                message: e.to_string(),
            })?
        } else {
            toml::from_str(text).map_err(|e| {
                let (where_, message) = crate::design::toml_error_parts(text, &e);
                ExactError::Parse { where_, message }
            })?
        };
        parsed.validate()?;
        Ok(parsed)
    }

    /// The 48 lumped source values (docs/model.md §5) of these primitives, user units, in the
    /// position map's order: `Δla = (Δl2_1 + Δl2_2)/2`, `Δb`, `Δa`, `Δl1`, `u_B`, then
    /// `Δld = Δl2_1 − Δl2_2`, `Δg = δe_C − δe_A`, `c = u_B + u_C − u_A`.
    pub fn sources(&self) -> [f64; N_SOURCES] {
        let mut s = [0.0; N_SOURCES];
        for (i, p) in self.chains().iter().enumerate() {
            let pos = &mut s[11 * i..11 * i + 11];
            pos[0] = 0.5 * (p.dl2_1 + p.dl2_2);
            pos[1..4].copy_from_slice(p.db().as_slice());
            pos[4..7].copy_from_slice(p.da().as_slice());
            pos[7] = p.dl1;
            pos[8..11].copy_from_slice(p.ub().as_slice());
            let c = p.ub() + p.uc() - p.ua();
            let o = &mut s[N_POSITION + 5 * i..N_POSITION + 5 * i + 5];
            o[0] = p.dl2_1 - p.dl2_2;
            o[1] = p.de_c - p.de_a;
            o[2..5].copy_from_slice(c.as_slice());
        }
        s
    }

    /// Orientation-source values only (the last 15 of [`Self::sources`]).
    pub fn orientation_sources(&self) -> [f64; N_ORIENTATION] {
        let s = self.sources();
        std::array::from_fn(|k| s[N_POSITION + k])
    }
}

/// The exact pose error of the perturbed mechanism, local frame, user units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactSolution {
    /// `Δr`, µm, components `(r, t, z)`.
    pub dr_um: Vec3,
    /// `θ` (rotation vector), µrad, components `(r, t, z)`.
    pub theta_urad: Vec3,
    /// Newton iterations used.
    pub iterations: usize,
}

/// The strut end points of the perturbed mechanism that do not move with the platform.
struct PerturbedChains {
    /// `C_ij`, world, mm.
    c: [[Vec3; 2]; 3],
    /// `q_ij`: `A_ij − P` before the platform's motion, world, mm.
    q: [[Vec3; 2]; 3],
    /// `l2_i + Δl2_ij`, mm.
    len: [[f64; 2]; 3],
    /// `P`, world, mm.
    p: Vec3,
}

fn perturbed(design: &Design, config: &Configuration, errors: &PrimitiveErrors) -> PerturbedChains {
    const UM: f64 = 1e-3; // µm -> mm
    const URAD: f64 = 1e-6; // µrad -> rad
    let g = config.world();
    let f = &config.frame;
    let e = design.e();
    let mut out = PerturbedChains {
        c: [[Vec3::zeros(); 2]; 3],
        q: [[Vec3::zeros(); 2]; 3],
        len: [[0.0; 2]; 3],
        p: g.p,
    };
    for (i, p) in errors.chains().iter().enumerate() {
        let rot_b = Rotation3::new(f.to_world(&p.ub()) * URAD);
        let rot_c = Rotation3::new(f.to_world(&p.uc()) * URAD);
        let rot_a = Rotation3::new(f.to_world(&p.ua()) * URAD);
        let db = f.to_world(&p.db()) * UM;
        let da = f.to_world(&p.da()) * UM;
        let l1 = design.active_length(i) + p.dl1 * UM;
        let n_c = rot_c * g.n[i];
        let n_a = rot_a * g.n[i];
        let dl2 = [p.dl2_1, p.dl2_2];
        for j in 0..2 {
            let sj = SIGMA[j];
            out.c[i][j] = g.b[i] + db + rot_b * (l1 * g.u[i] + sj * 0.5 * (e + p.de_c * UM) * n_c);
            out.q[i][j] = (g.a[i] - g.p) + da + sj * 0.5 * (e + p.de_a * UM) * n_a;
            out.len[i][j] = design.strut_length(i) + dl2[j] * UM;
        }
    }
    out
}

/// The rotation vector of a rotation matrix, accurate for small angles (nalgebra's
/// `scaled_axis` goes through `acos` of the trace, which loses half the digits near 0):
/// `v = vee(R − Rᵀ)/2 = sin θ · axis`, `θ = atan2(|v|, (tr R − 1)/2)`.
pub fn rotation_vector(rot: &Rotation3<f64>) -> Vec3 {
    let m = rot.matrix();
    let v = 0.5
        * Vec3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        );
    let s = v.norm();
    let c = 0.5 * (m.trace() - 1.0);
    let angle = s.atan2(c);
    if s < 1e-300 {
        return Vec3::zeros();
    }
    if angle < 1e-4 {
        // θ/sin θ = 1 + θ²/6 + …
        v * (1.0 + angle * angle / 6.0)
    } else {
        v * (angle / s)
    }
}

/// Solves the six closure equations `|A_ij − C_ij| = l2_i + Δl2_ij` (docs/model.md §4) by
/// Newton's method from `(Δr, θ) = (0, 0)`, with the analytic Jacobian of a left-multiplied
/// rotation update.
pub fn solve(
    design: &Design,
    config: &Configuration,
    errors: &PrimitiveErrors,
) -> Result<ExactSolution, ExactError> {
    solve_limited(design, config, errors, MAX_ITERATIONS)
}

/// [`solve`] with at most `max_iterations` Newton steps. It stops with the reason: the
/// residual tolerance reached (`Ok`), a non-finite residual, a singular Jacobian, or the
/// iteration limit.
pub fn solve_limited(
    design: &Design,
    config: &Configuration,
    errors: &PrimitiveErrors,
    max_iterations: usize,
) -> Result<ExactSolution, ExactError> {
    errors.validate()?;
    let ch = perturbed(design, config, errors);
    let mut dr = Vec3::zeros();
    let mut rot = Rotation3::identity();
    let mut residual = f64::INFINITY;
    for iteration in 0..=max_iterations {
        let mut f = SVector::<f64, 6>::zeros();
        let mut jac = SMatrix::<f64, 6, 6>::zeros();
        for i in 0..3 {
            for j in 0..2 {
                let v = rot * ch.q[i][j];
                let d = ch.p + dr + v - ch.c[i][j];
                let norm = d.norm();
                let row = 2 * i + j;
                f[row] = norm - ch.len[i][j];
                let dh = d / norm;
                let vxd = v.cross(&dh);
                jac.fixed_view_mut::<1, 3>(row, 0)
                    .copy_from(&dh.transpose());
                jac.fixed_view_mut::<1, 3>(row, 3)
                    .copy_from(&vxd.transpose());
            }
        }
        residual = f.amax();
        if !residual.is_finite() {
            return Err(ExactError::NonFiniteResidual { iteration });
        }
        if residual <= RESIDUAL_TOL_MM {
            let frame = &config.frame;
            return Ok(ExactSolution {
                dr_um: frame.to_local(&dr) * 1e3,
                theta_urad: frame.to_local(&rotation_vector(&rot)) * 1e6,
                iterations: iteration,
            });
        }
        if iteration == max_iterations {
            break;
        }
        let singular = ExactError::SingularJacobian {
            iteration,
            residual_mm: residual,
        };
        let lu = jac.lu();
        // A pivot at rounding level of the largest one: the step would be noise.
        let pivots = lu.u().diagonal().map(f64::abs);
        // (Written so that a NaN pivot counts as singular too.)
        let regular = pivots.min() > SINGULAR_PIVOT * pivots.max();
        if !regular {
            return Err(singular);
        }
        let Some(step) = lu.solve(&(-f)).filter(|s| s.iter().all(|v| v.is_finite())) else {
            return Err(singular);
        };
        dr += step.fixed_rows::<3>(0);
        rot = Rotation3::new(step.fixed_rows::<3>(3).into_owned()) * rot;
    }
    Err(ExactError::NotConverged {
        iterations: max_iterations,
        residual_mm: residual,
    })
}

/// Smallest pivot of the closure Jacobian's LU, relative to the largest, that still counts
/// as regular.
const SINGULAR_PIVOT: f64 = 1e-13;
