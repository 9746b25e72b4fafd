//! The numeric engine's error model: the exact perturbed model (docs/model.md §4) by
//! Newton's method, and the first-order maps by implicit differentiation of the perturbed
//! closure with dual numbers.

use super::closure::{Nominal, Pert, jacobian};
use super::solve::{MAX_ITERATIONS, SINGULAR_CONDITION, Solution, tolerance};
use super::vec3::{self as v};
use super::{Mechanism, MechanismError, PoseKind, SourceGroup};
use crate::error_model::ErrorMaps;
use crate::error_model::sources::{N_ORIENTATION, N_POSITION, N_SOURCES, all_sources};
use crate::kinematics::Vec3;
use nalgebra::{DMatrix, Matrix3, Rotation3, SMatrix, SVector};
use num_dual::Dual64;

/// The exact pose error of the perturbed mechanism, task frame, user units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumericExact {
    pub dr_um: Vec3,
    pub theta_urad: Vec3,
    pub iterations: usize,
}

/// The first-order maps at a configuration, task frame, user units: rows `Δr_r, Δr_t, Δr_z`
/// (µm) then `θ_r, θ_t, θ_z` (µrad), per unit of a primitive or a source.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericMaps {
    /// 6 × primitives.
    pub primitives: DMatrix<f64>,
    /// 6 × sources: `J_p S⁺`.
    pub sources: DMatrix<f64>,
    /// `max |J_p − J_s S| / max |J_p|`: how much of the primitives' first-order effect the
    /// sources do not carry (0 to rounding where the lumping of docs/model.md §5 holds).
    pub lumping_residual: f64,
}

impl Mechanism {
    /// The closure Jacobian at a nominal configuration, `∂F/∂(Δr, δθ)`, checked for
    /// singularity.
    fn closure_jacobian(
        &self,
        sol: &Solution,
        nominal: &Nominal,
        perts: &[Pert<Dual64>; 3],
        dr: &Vec3,
        rot: &Matrix3<f64>,
    ) -> (SVector<f64, 6>, SMatrix<f64, 6, 6>) {
        jacobian::<6, 6>(|s| {
            let d = [
                Dual64::from(dr.x) + s[0],
                Dual64::from(dr.y) + s[1],
                Dual64::from(dr.z) + s[2],
            ];
            self.closure(sol, nominal, perts, &d, rot, &[s[3], s[4], s[5]])
        })
    }

    fn check_singular(&self, fx: &SMatrix<f64, 6, 6>) -> Result<(), MechanismError> {
        let scale = self.chains.iter().fold(0.0f64, |m, c| m.max(c.strut));
        let mut m = *fx;
        for k in 3..6 {
            m.column_mut(k).scale_mut(1.0 / scale);
        }
        let condition = m
            .try_inverse()
            .map_or(f64::INFINITY, |inv| m.norm() * inv.norm());
        if condition.is_finite() && condition <= SINGULAR_CONDITION {
            Ok(())
        } else {
            Err(MechanismError::Singular {
                at: String::new(),
                condition,
            })
        }
    }

    /// The first-order maps at a configuration (docs/mechanisms.md "The maps"):
    /// `J_p = −F_x⁻¹ F_p` of the perturbed closure at zero error, `F_x` and `F_p` by dual
    /// numbers, in the task frame and user units; the source columns `J_s = J_p S⁺`.
    pub fn maps(&self, sol: &Solution) -> Result<NumericMaps, MechanismError> {
        let t = self.task_frame(sol.psi);
        let nominal = self.nominal(sol);
        let zero = [Pert::<Dual64>::zero(); 3];
        let (_, fx) =
            self.closure_jacobian(sol, &nominal, &zero, &Vec3::zeros(), &Matrix3::identity());
        self.check_singular(&fx)?;
        let np = self.primitives.len();
        let mut fp = DMatrix::<f64>::zeros(6, np);
        let p = v::lift::<Dual64>(&sol.position);
        let (legs, a, n) = &nominal;
        let lifted: [_; 3] = std::array::from_fn(|i| {
            (
                legs[i].lift::<Dual64>(),
                v::lift::<Dual64>(&Vec3::from(a[i])),
                v::lift::<Dual64>(&Vec3::from(n[i])),
            )
        });
        for (k, prim) in self.primitives.iter().enumerate() {
            let i = prim.chain;
            let mut pert = Pert::<Dual64>::zero();
            pert.add(&prim.effect, &t, Dual64::new(0.0, 1.0));
            let (leg, a, n) = &lifted[i];
            let r = self.struts(
                i,
                leg,
                &pert,
                &p,
                a,
                n,
                &Matrix3::identity(),
                &[Dual64::from(0.0); 3],
            );
            fp[(2 * i, k)] = r[0].eps;
            fp[(2 * i + 1, k)] = r[1].eps;
        }
        let lu = nalgebra::DMatrix::from_column_slice(6, 6, fx.as_slice()).lu();
        let jx = -lu.solve(&fp).ok_or(MechanismError::Singular {
            at: String::new(),
            condition: f64::INFINITY,
        })?;
        let mut jp = DMatrix::<f64>::zeros(6, np);
        let tt = t.transpose();
        for k in 0..np {
            let dr = tt * Vec3::new(jx[(0, k)], jx[(1, k)], jx[(2, k)]) * 1e3;
            let th = tt * Vec3::new(jx[(3, k)], jx[(4, k)], jx[(5, k)]) * 1e6;
            for r in 0..3 {
                jp[(r, k)] = dr[r];
                jp[(3 + r, k)] = th[r];
            }
        }
        let js = &jp * &self.pinv;
        let back = &js * &self.combination;
        let lumping_residual = (&jp - back).amax() / jp.amax().max(f64::MIN_POSITIVE);
        Ok(NumericMaps {
            primitives: jp,
            sources: js,
            lumping_residual,
        })
    }

    /// The exact pose error of the perturbed mechanism at a configuration (docs/model.md §4)
    /// for primitive values in user units (the file's order): Newton from `(0, 0)` on the
    /// six struts, the Jacobian by dual numbers.
    pub fn exact(&self, sol: &Solution, values: &[f64]) -> Result<NumericExact, MechanismError> {
        if values.len() != self.primitives.len() {
            return Err(MechanismError::Exact(format!(
                "{} primitive values for {} primitives",
                values.len(),
                self.primitives.len()
            )));
        }
        if let Some(k) = values.iter().position(|x| !x.is_finite()) {
            return Err(MechanismError::NotFinite {
                field: self.primitives[k].name.clone(),
                value: values[k],
            });
        }
        let t = self.task_frame(sol.psi);
        let nominal = self.nominal(sol);
        let perts: [Pert<Dual64>; 3] =
            std::array::from_fn(|i| self.pert(i, &t, |k| values[k]).lift());
        let mut dr = Vec3::zeros();
        let mut rot = Matrix3::identity();
        let mut residual = f64::INFINITY;
        for iteration in 0..=MAX_ITERATIONS {
            let (f, j) = self.closure_jacobian(sol, &nominal, &perts, &dr, &rot);
            residual = f.amax();
            if !residual.is_finite() {
                return Err(MechanismError::Exact(format!(
                    "the closure residual is not a finite number at iteration {iteration}"
                )));
            }
            if residual <= tolerance(sol.position.norm()) {
                let theta = crate::error_model::exact::rotation_vector(
                    &Rotation3::from_matrix_unchecked(rot),
                );
                return Ok(NumericExact {
                    dr_um: t.transpose() * dr * 1e3,
                    theta_urad: t.transpose() * theta * 1e6,
                    iterations: iteration,
                });
            }
            if iteration == MAX_ITERATIONS {
                break;
            }
            let Some(step) = j
                .lu()
                .solve(&(-f))
                .filter(|s| s.iter().all(|x| x.is_finite()))
            else {
                return Err(MechanismError::Exact(format!(
                    "the closure Jacobian is singular at iteration {iteration}"
                )));
            };
            dr += step.fixed_rows::<3>(0);
            rot = Rotation3::new(step.fixed_rows::<3>(3).into_owned()).into_inner() * rot;
        }
        Err(MechanismError::Exact(format!(
            "did not converge in {MAX_ITERATIONS} iterations (residual {residual:.3e} mm)"
        )))
    }

    /// Whether the file is one of docs/model.md's machines as the maps of §5 see it: a
    /// cylindrical mechanism with §4's primitives (by name, in `exact --errors`' order) and
    /// §5's 48 sources, by name and group in the maps' order and with §5's coefficients.
    pub fn has_model_sources(&self) -> bool {
        let (names, combination) = super::export::model_combination();
        self.kind == PoseKind::Cylindrical
            && self.sources.len() == N_SOURCES
            && self
                .sources
                .iter()
                .zip(all_sources())
                .enumerate()
                .all(|(k, (s, name))| {
                    s.name == name && (s.group == SourceGroup::Orientation) == (k >= N_POSITION)
                })
            && self.primitives.len() == names.len()
            && self
                .primitives
                .iter()
                .zip(&names)
                .all(|(p, n)| &p.name == n)
            && self.combination == combination
    }
}

impl NumericMaps {
    /// The orientation rows over the orientation sources and the position rows over all
    /// sources, as `(orientation, position)`, each 3 × its sources.
    pub fn split(&self, m: &Mechanism) -> (DMatrix<f64>, DMatrix<f64>) {
        let cols: Vec<usize> = (0..m.sources.len())
            .filter(|&k| m.sources[k].group == SourceGroup::Orientation)
            .collect();
        let orientation = DMatrix::from_fn(3, cols.len(), |r, c| self.sources[(3 + r, cols[c])]);
        let position = self.sources.rows(0, 3).into_owned();
        (orientation, position)
    }

    /// The maps as the hand-derived engine's type, where the file's sources are the 48 of
    /// docs/model.md §5 (`J_rθ` from `J_r`'s orientation columns and `J_θ⁺`).
    pub fn to_error_maps(&self, m: &Mechanism) -> Option<ErrorMaps> {
        if !m.has_model_sources() {
            return None;
        }
        let (o, p) = self.split(m);
        let orientation = SMatrix::<f64, 3, N_ORIENTATION>::from_fn(|r, c| o[(r, c)]);
        let position = SMatrix::<f64, 3, N_SOURCES>::from_fn(|r, c| p[(r, c)]);
        let position_only = SMatrix::<f64, 3, N_POSITION>::from_fn(|r, c| p[(r, c)]);
        let jr_or = SMatrix::<f64, 3, N_ORIENTATION>::from_fn(|r, c| p[(r, N_POSITION + c)]);
        let jt_pinv =
            orientation.transpose() * (orientation * orientation.transpose()).try_inverse()?;
        Some(ErrorMaps {
            orientation,
            position_only,
            position_from_orientation: jr_or * jt_pinv,
            position,
        })
    }
}
