//! The numeric engine's solvers: inverse kinematics (Newton per chain), forward kinematics
//! (Newton on the closure, continued along the motor path from a known configuration), the
//! exact perturbed model (docs/model.md §4) and the first-order maps by implicit
//! differentiation with dual numbers.

use super::vec3::{self as v, Num, V};
use super::{Effect, Mechanism, MechanismError, Mount, PoseKind, SourceGroup};
use crate::error_model::ErrorMaps;
use crate::error_model::sources::{N_ORIENTATION, N_POSITION, N_SOURCES, all_sources};
use crate::kinematics::{
    ChainGeometry, Configuration, LocalFrame, Pose, SIGMA, Vec3, angle_diff, wrap_2pi,
};
use nalgebra::{DMatrix, Matrix3, Rotation3, SMatrix, SVector};
use num_dual::Dual64;
use std::f64::consts::TAU;

/// Closure residual below which a configuration counts as solved, mm (as docs/model.md §4).
pub const RESIDUAL_TOL_MM: f64 = 1e-12;
/// The residual tolerance at a configuration: 1e-12 mm, or a few roundings of its largest
/// coordinate where the geometry is so large (metres) that 1e-12 mm is below rounding.
fn tolerance(scale: f64) -> f64 {
    RESIDUAL_TOL_MM.max(8.0 * f64::EPSILON * scale)
}

/// Newton iterations before giving up.
pub const MAX_ITERATIONS: usize = 50;
/// How far the file's home motor angles may leave the closure open, mm.
pub const HOME_TOL_MM: f64 = 1e-6;
/// Condition number (of the closure Jacobian, rotation columns scaled by the longest strut)
/// above which a configuration is singular.
pub const SINGULAR_CONDITION: f64 = 1e8;
/// The largest motor step of the forward kinematics' continuation, rad.
const PATH_STEP: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// Residual that ends an intermediate step of the continuation, mm.
const PATH_TOL_MM: f64 = 1e-9;

/// A configuration of a mechanism.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// `P`, world, mm.
    pub position: Vec3,
    /// The platform's orientation (platform frame → world).
    pub orientation: Matrix3<f64>,
    /// The follow joint's angle, and the task frame's: `Rz(ψ)` (cylindrical; ψ = θ0), rad;
    /// 0 for a cartesian mechanism.
    pub psi: f64,
    /// Motor angles, rad (as solved: not wrapped).
    pub motors: [f64; 3],
}

impl Default for Solution {
    fn default() -> Self {
        Self {
            position: Vec3::zeros(),
            orientation: Matrix3::identity(),
            psi: 0.0,
            motors: [0.0; 3],
        }
    }
}

/// What `ik` and `fk` report per chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainReport {
    /// The links' angles in the task frame, rad in [0, 2π).
    pub theta: [f64; 3],
    /// β at `C` between `B − C` and `A − C`, rad.
    pub beta: [f64; 3],
    pub beta_ok: [bool; 3],
}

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

/// The nominal link side of a chain, world.
#[derive(Debug, Clone, Copy)]
struct Leg<D> {
    b: V<D>,
    u: V<D>,
    n: V<D>,
    axis: V<D>,
}

impl Leg<f64> {
    fn lift<D: Num>(&self) -> Leg<D> {
        let l = |x: &V<f64>| v::lift::<D>(&Vec3::from(*x));
        Leg {
            b: l(&self.b),
            u: l(&self.u),
            n: l(&self.n),
            axis: l(&self.axis),
        }
    }
}

/// A nominal configuration's world geometry: each chain's link side, its platform point
/// `R a` and joint line `R n_p`.
type Nominal = ([Leg<f64>; 3], [V<f64>; 3], [V<f64>; 3]);

/// One chain's primitive errors, world, mm and rad.
#[derive(Debug, Clone, Copy)]
struct Pert<D> {
    db: V<D>,
    ub: V<D>,
    uc: V<D>,
    da: V<D>,
    ua: V<D>,
    dl1: D,
    dec: D,
    dea: D,
    dl2: [D; 2],
}

impl<D: Num> Pert<D> {
    fn zero() -> Self {
        let z = [D::from(0.0); 3];
        Self {
            db: z,
            ub: z,
            uc: z,
            da: z,
            ua: z,
            dl1: D::from(0.0),
            dec: D::from(0.0),
            dea: D::from(0.0),
            dl2: [D::from(0.0); 2],
        }
    }
}

impl<D: Num> Pert<D> {
    /// Adds one primitive's value (user units) to the chain's errors (task frame `t`).
    fn add(&mut self, effect: &Effect, t: &Matrix3<f64>, x: D) {
        const UM: f64 = 1e-3;
        const URAD: f64 = 1e-6;
        match *effect {
            Effect::PivotOffset(a) => add_to(&mut self.db, &(t * a), x * UM),
            Effect::PivotRotation(a) => add_to(&mut self.ub, &(t * a), x * URAD),
            Effect::LinkLength => self.dl1 += x * UM,
            Effect::LinkJointsRotation(a) => add_to(&mut self.uc, &(t * a), x * URAD),
            Effect::LinkJointsSpacing => self.dec += x * UM,
            Effect::PlatformOffset(a) => add_to(&mut self.da, &(t * a), x * UM),
            Effect::PlatformRotation(a) => add_to(&mut self.ua, &(t * a), x * URAD),
            Effect::PlatformSpacing => self.dea += x * UM,
            Effect::StrutLength(j) => self.dl2[j] += x * UM,
        }
    }
}

impl Pert<f64> {
    fn lift<D: Num>(&self) -> Pert<D> {
        let l = |x: &V<f64>| v::lift::<D>(&Vec3::from(*x));
        Pert {
            db: l(&self.db),
            ub: l(&self.ub),
            uc: l(&self.uc),
            da: l(&self.da),
            ua: l(&self.ua),
            dl1: D::from(self.dl1),
            dec: D::from(self.dec),
            dea: D::from(self.dea),
            dl2: self.dl2.map(D::from),
        }
    }
}

/// Values and Jacobian of `f` at the seed 0, one dual evaluation per column.
fn jacobian<const N: usize, const M: usize>(
    f: impl Fn(&[Dual64; N]) -> [Dual64; M],
) -> (SVector<f64, M>, SMatrix<f64, M, N>) {
    let mut value = SVector::<f64, M>::zeros();
    let mut jac = SMatrix::<f64, M, N>::zeros();
    for k in 0..N {
        let mut seed = [Dual64::from(0.0); N];
        seed[k] = Dual64::new(0.0, 1.0);
        let r = f(&seed);
        for (m, rm) in r.iter().enumerate() {
            jac[(m, k)] = rm.eps;
            value[m] = rm.re;
        }
    }
    (value, jac)
}

/// `x` wrapped into `[lo, lo + 2π)`.
fn wrap_from(x: f64, lo: f64) -> f64 {
    lo + (x - lo).rem_euclid(TAU)
}

fn add_to<D: Num>(acc: &mut V<D>, dir: &Vec3, value: D) {
    *acc = v::add(acc, &v::scale(&v::lift(dir), value));
}

impl Mechanism {
    /// The link side of chain `i` at a motor angle, the follow joint at `psi`.
    fn leg<D: Num>(&self, i: usize, motor: D, psi: D) -> Leg<D> {
        let c = &self.chains[i];
        let mount = |x: V<D>| match c.mount {
            Mount::Base => x,
            Mount::Follow => v::rotate_about(&Vec3::z(), psi, &x),
        };
        Leg {
            b: mount(v::lift(&c.pivot)),
            u: mount(v::rotate_about(&c.axis, motor, &v::lift(&c.zero))),
            n: mount(v::rotate_about(&c.axis, motor, &v::lift(&c.link_line))),
            axis: mount(v::lift(&c.axis)),
        }
    }

    /// The task frame (task → world) of a configuration.
    fn task_frame(&self, psi: f64) -> Matrix3<f64> {
        match self.kind {
            PoseKind::Cylindrical => v::rz(psi),
            PoseKind::Cartesian => Matrix3::identity(),
        }
    }

    /// How much chain `i`'s motor angle exceeds its link's task-frame angle.
    fn motor_offset(&self, i: usize, psi: f64) -> f64 {
        let c = &self.chains[i];
        match (self.kind, c.mount) {
            (PoseKind::Cylindrical, Mount::Base) => c.axis.z.signum() * psi,
            _ => 0.0,
        }
    }

    /// Chain `i`'s link angle in the task frame, in `[lo, lo + 2π)` of its range.
    fn chain_angle(&self, i: usize, motor: f64, psi: f64) -> f64 {
        wrap_from(motor - self.motor_offset(i, psi), self.chains[i].range.0)
    }

    fn in_range(&self, i: usize, motor: f64, psi: f64) -> bool {
        let (lo, hi) = self.chains[i].range;
        let a = self.chain_angle(i, motor, psi);
        a > lo && a < hi
    }

    /// One chain's primitives (values in user units by index), as world vectors.
    fn pert<D: Num>(&self, chain: usize, t: &Matrix3<f64>, value: impl Fn(usize) -> D) -> Pert<D> {
        let mut p = Pert::<D>::zero();
        for (k, prim) in self.primitives.iter().enumerate() {
            if prim.chain == chain {
                p.add(&prim.effect, t, value(k));
            }
        }
        p
    }

    /// The two strut residuals `|A_j − C_j| − (l2 + Δl2_j)` of chain `i` (docs/model.md §4):
    /// `C_j = B + Δb + R(u_B)[(l1 + Δl1) u + σ_j (e + δe_C)/2 R(u_C) n]`,
    /// `A_j = P + R(δθ) rot [a + Δa + σ_j (e + δe_A)/2 R(u_A) n_p]`.
    #[allow(clippy::too_many_arguments)]
    fn struts<D: Num>(
        &self,
        i: usize,
        leg: &Leg<D>,
        pert: &Pert<D>,
        p: &V<D>,
        attach: &V<D>,
        line: &V<D>,
        rot: &Matrix3<f64>,
        dtheta: &V<D>,
    ) -> [D; 2] {
        let c = &self.chains[i];
        let l1 = D::from(c.length) + pert.dl1;
        let n_c = v::rotate(&pert.uc, &leg.n);
        let n_a = v::rotate(&pert.ua, line);
        std::array::from_fn(|j| {
            let half = 0.5 * SIGMA[j];
            let rel = v::add(
                &v::scale(&leg.u, l1),
                &v::scale(&n_c, (D::from(c.spacing) + pert.dec) * half),
            );
            let cj = v::add(&v::add(&leg.b, &pert.db), &v::rotate(&pert.ub, &rel));
            let q = v::add(
                &v::add(attach, &pert.da),
                &v::scale(&n_a, (D::from(c.spacing) + pert.dea) * half),
            );
            let aj = v::add(p, &v::rotate(dtheta, &v::mul(rot, &q)));
            v::norm(&v::sub(&aj, &cj)) - (D::from(c.strut) + pert.dl2[j])
        })
    }

    /// The forward kinematics' seven residuals: six struts at the motor angles, and the
    /// follow joint at the platform's azimuth (`P · t̂(ψ) = 0`; without one, `δψ = 0`).
    fn fk_residuals<D: Num>(
        &self,
        motors: &[f64; 3],
        p: &V<D>,
        rot: &Matrix3<f64>,
        dtheta: &V<D>,
        psi: D,
    ) -> [D; 7] {
        let mut r = [D::from(0.0); 7];
        let zero = Pert::<D>::zero();
        for i in 0..3 {
            let leg = self.leg(i, D::from(motors[i]), psi);
            let c = &self.chains[i];
            let s = self.struts(
                i,
                &leg,
                &zero,
                p,
                &v::lift(&c.attach),
                &v::lift(&c.platform_line),
                rot,
                dtheta,
            );
            r[2 * i] = s[0];
            r[2 * i + 1] = s[1];
        }
        r[6] = if self.follows {
            let (s, c) = psi.sin_cos();
            p[1] * c - p[0] * s
        } else {
            psi - D::from(psi.re())
        };
        r
    }

    /// The world geometry of a solution that the closure and the maps start from: each
    /// chain's link side, its platform point `R a` and joint line `R n_p`.
    fn nominal(&self, sol: &Solution) -> Nominal {
        let legs = std::array::from_fn(|i| self.leg(i, sol.motors[i], sol.psi));
        let a = std::array::from_fn(|i| (sol.orientation * self.chains[i].attach).into());
        let n = std::array::from_fn(|i| (sol.orientation * self.chains[i].platform_line).into());
        (legs, a, n)
    }

    /// The six perturbed strut residuals about a nominal configuration, the platform moved by
    /// `Δr` and turned by `R(δθ) rot`.
    #[allow(clippy::too_many_arguments)]
    fn closure<D: Num>(
        &self,
        sol: &Solution,
        nominal: &Nominal,
        perts: &[Pert<D>; 3],
        dr: &V<D>,
        rot: &Matrix3<f64>,
        dtheta: &V<D>,
    ) -> [D; 6] {
        let (legs, a, n) = nominal;
        let p = v::add(&v::lift(&sol.position), dr);
        let mut r = [D::from(0.0); 6];
        for i in 0..3 {
            let s = self.struts(
                i,
                &legs[i].lift(),
                &perts[i],
                &p,
                &v::lift(&Vec3::from(a[i])),
                &v::lift(&Vec3::from(n[i])),
                rot,
                dtheta,
            );
            r[2 * i] = s[0];
            r[2 * i + 1] = s[1];
        }
        r
    }

    /// The centre points `C` and `A` of chain `i` at a solution, world.
    fn centres(&self, i: usize, sol: &Solution) -> (Leg<f64>, Vec3, Vec3) {
        let leg = self.leg(i, sol.motors[i], sol.psi);
        let c = Vec3::from(leg.b) + self.chains[i].length * Vec3::from(leg.u);
        let a = sol.position + sol.orientation * self.chains[i].attach;
        (leg, c, a)
    }

    /// `((A − B) × (C − B)) · axis`: which side of the pivot–platform line the elbow is on.
    fn elbow(&self, i: usize, sol: &Solution) -> f64 {
        let (leg, c, a) = self.centres(i, sol);
        let b = Vec3::from(leg.b);
        (a - b).cross(&(c - b)).dot(&Vec3::from(leg.axis))
    }

    fn on_branch(&self, i: usize, sol: &Solution) -> bool {
        self.elbow(i, sol) * self.branch[i] > 0.0
    }

    /// Solves the file's home configuration from its motor angles and records the chains'
    /// assembly branches (docs/mechanisms.md "Home").
    pub(super) fn set_home(
        &mut self,
        position: Vec3,
        motors: [f64; 3],
    ) -> Result<(), MechanismError> {
        let (psi, orientation) =
            self.platform_at(&position)
                .map_err(|e| MechanismError::Field {
                    field: "home.position_mm".into(),
                    message: e.to_string(),
                })?;
        let given = Solution {
            position,
            orientation,
            psi,
            motors,
        };
        let (nominal, zero) = (self.nominal(&given), [Pert::<f64>::zero(); 3]);
        let r = self.closure(
            &given,
            &nominal,
            &zero,
            &[0.0; 3],
            &Matrix3::identity(),
            &[0.0; 3],
        );
        for (k, res) in r.iter().enumerate() {
            if res.is_nan() || res.abs() > HOME_TOL_MM {
                return Err(MechanismError::HomeResidual {
                    chain: self.chains[k / 2].name.clone(),
                    strut: k % 2 + 1,
                    residual_mm: res.abs(),
                    tolerance_mm: HOME_TOL_MM,
                });
            }
        }
        let mut home = given;
        #[allow(clippy::needless_range_loop)]
        for i in 0..3 {
            home.motors[i] =
                self.ik_chain(i, &home, motors[i])
                    .ok_or_else(|| MechanismError::Field {
                        field: format!("home.motors_deg[{i}]"),
                        message: format!(
                            "{}: Newton's method does not close the chain there",
                            self.chains[i].name
                        ),
                    })?;
            if !self.in_range(i, home.motors[i], psi) {
                let (lo, hi) = self.chains[i].range;
                return Err(MechanismError::Field {
                    field: format!("home.motors_deg[{i}]"),
                    message: format!(
                        "puts {}'s link at {:.4}°, outside its range ({}°, {}°)",
                        self.chains[i].name,
                        self.chain_angle(i, home.motors[i], psi).to_degrees(),
                        lo.to_degrees(),
                        hi.to_degrees()
                    ),
                });
            }
            let side = self.elbow(i, &home);
            if side == 0.0 {
                return Err(MechanismError::Field {
                    field: format!("home.motors_deg[{i}]"),
                    message: format!(
                        "{} is stretched straight there: no assembly branch to follow",
                        self.chains[i].name
                    ),
                });
            }
            self.branch[i] = side.signum();
            let (leg, _, _) = self.centres(i, &home);
            let np = home.orientation * self.chains[i].platform_line;
            if np.cross(&Vec3::from(leg.n)).norm() > 1e-9 {
                return Err(MechanismError::Field {
                    field: format!("chain[{i}] ({})", self.chains[i].name),
                    message: "the link's and the platform's joint lines are not parallel at the home pose: not a parallelogram".into(),
                });
            }
        }
        self.home = home;
        let maps = self.maps(&home).map_err(|e| match e {
            MechanismError::Singular { condition, .. } => MechanismError::Singular {
                at: " at the file's home pose".into(),
                condition,
            },
            e => e,
        })?;
        // A position source must not turn the platform (it has no column in J_θ).
        let turns = maps.sources.rows(3, 3);
        let largest = turns.amax();
        for (k, src) in self.sources.iter().enumerate() {
            let t = turns.column(k).amax();
            if src.group == SourceGroup::Position && t > 1e-9 * largest {
                return Err(MechanismError::Field {
                    field: format!("source[{k}] ({}).group", src.name),
                    message: format!(
                        "= \"position\", but it turns the platform at the home pose ({t:.3e} µrad per unit): make it an orientation source"
                    ),
                });
            }
        }
        Ok(())
    }

    /// The follow angle and the platform's nominal orientation at a position.
    fn platform_at(&self, p: &Vec3) -> Result<(f64, Matrix3<f64>), MechanismError> {
        for (k, x) in p.iter().enumerate() {
            if !x.is_finite() {
                return Err(MechanismError::NotFinite {
                    field: ["x", "y", "z"][k].into(),
                    value: *x,
                });
            }
        }
        match self.kind {
            PoseKind::Cylindrical => {
                let rho = p.xy().norm();
                if rho <= 0.0 {
                    return Err(MechanismError::OnAxis { rho_mm: rho });
                }
                let psi = wrap_2pi(p.y.atan2(p.x));
                Ok((psi, v::rz(psi)))
            }
            PoseKind::Cartesian => Ok((0.0, Matrix3::identity())),
        }
    }

    /// A solution turned by `alpha` about `Z` (cylindrical mechanisms are symmetric so).
    fn turned(&self, sol: &Solution, alpha: f64) -> Solution {
        if self.kind == PoseKind::Cartesian {
            return *sol;
        }
        let r = v::rz(alpha);
        Solution {
            position: r * sol.position,
            orientation: r * sol.orientation,
            psi: sol.psi + alpha,
            motors: std::array::from_fn(|i| sol.motors[i] + self.motor_offset(i, alpha)),
        }
    }

    /// Newton on chain `i`'s centre strut `|A − C(φ)| = l2` from `start` (the platform and
    /// follow joint of `sol`).
    fn ik_chain(&self, i: usize, sol: &Solution, start: f64) -> Option<f64> {
        let c = &self.chains[i];
        let a = v::lift::<Dual64>(&(sol.position + sol.orientation * c.attach));
        let mut phi = start;
        for _ in 0..MAX_ITERATIONS {
            let leg = self.leg(i, Dual64::new(phi, 1.0), Dual64::from(sol.psi));
            let cc = v::add(&leg.b, &v::scale(&leg.u, Dual64::from(c.length)));
            let f = v::norm(&v::sub(&a, &cc)) - c.strut;
            if !(f.re.is_finite() && f.eps.is_finite()) {
                return None;
            }
            if f.re.abs() <= tolerance(sol.position.norm()) {
                return Some(phi);
            }
            if f.eps == 0.0 {
                return None;
            }
            let step = (-f.re / f.eps).clamp(-0.5, 0.5);
            phi += step;
            if step.abs() < 1e-15 {
                return (f.re.abs() < 1e-9).then_some(phi);
            }
        }
        None
    }

    /// Inverse kinematics of a position of `P` (world, mm): each chain by Newton from `warm`
    /// (a neighbouring configuration; the home one without), on the home's assembly branch
    /// and inside its range; from starts across the range where the warm start fails.
    pub fn ik(&self, position: Vec3, warm: Option<&Solution>) -> Result<Solution, MechanismError> {
        let (psi, orientation) = self.platform_at(&position)?;
        let from = warm.unwrap_or(&self.home);
        let start = self.turned(from, angle_diff(psi, from.psi));
        let mut sol = Solution {
            position,
            orientation,
            psi,
            motors: start.motors,
        };
        for i in 0..3 {
            let (lo, hi) = self.chains[i].range;
            let off = self.motor_offset(i, psi);
            let starts = std::iter::once(start.motors[i])
                .chain((1..12).map(|k| lo + (hi - lo) * k as f64 / 12.0 + off));
            let mut found = None;
            let mut closed = false;
            for s in starts {
                let Some(phi) = self.ik_chain(i, &sol, s) else {
                    continue;
                };
                closed = true;
                let mut trial = sol;
                trial.motors[i] = phi;
                if self.on_branch(i, &trial) && self.in_range(i, phi, psi) {
                    found = Some(phi);
                    break;
                }
            }
            let Some(phi) = found else {
                let p = position;
                let why = if closed {
                    format!(
                        "reaches ({:.3}, {:.3}, {:.3}) mm only off its home assembly branch or outside its range ({}°, {}°)",
                        p.x,
                        p.y,
                        p.z,
                        lo.to_degrees(),
                        hi.to_degrees()
                    )
                } else {
                    format!("cannot reach ({:.3}, {:.3}, {:.3}) mm", p.x, p.y, p.z)
                };
                return Err(MechanismError::Unreachable {
                    chain: self.chains[i].name.clone(),
                    why,
                });
            };
            sol.motors[i] = phi;
        }
        self.check_parallelograms(&sol)?;
        Ok(sol)
    }

    /// Both struts of every chain close (the file's parallelograms stay parallelograms).
    fn check_parallelograms(&self, sol: &Solution) -> Result<(), MechanismError> {
        let nominal = self.nominal(sol);
        let zero = [Pert::<f64>::zero(); 3];
        let r = self.closure(
            sol,
            &nominal,
            &zero,
            &[0.0; 3],
            &Matrix3::identity(),
            &[0.0; 3],
        );
        match r.iter().position(|x| x.is_nan() || x.abs() > PATH_TOL_MM) {
            None => Ok(()),
            Some(k) => Err(MechanismError::Unreachable {
                chain: self.chains[k / 2].name.clone(),
                why: format!(
                    "closes its centre line but not strut {} (off by {:.3e} mm): its joint lines are not parallel here",
                    k % 2 + 1,
                    r[k].abs()
                ),
            }),
        }
    }

    /// A starting azimuth for the forward kinematics of a cylindrical mechanism: the middle
    /// of the longest arc of ψ that puts every base chain's link inside its range.
    fn azimuth_guess(&self, motors: &[f64; 3]) -> Result<f64, MechanismError> {
        const N: usize = 720;
        let base: Vec<usize> = (0..3)
            .filter(|&i| self.chains[i].mount == Mount::Base)
            .collect();
        let ok: Vec<bool> = (0..N)
            .map(|k| {
                let psi = TAU * k as f64 / N as f64;
                base.iter().all(|&i| self.in_range(i, motors[i], psi))
            })
            .collect();
        // Every azimuth (no base chain, or ranges of 360°): the home's.
        let Some(first_bad) = ok.iter().position(|&b| !b) else {
            return Ok(self.home.psi);
        };
        let (mut best, mut run, mut best_end) = (0, 0, 0);
        for k in 1..=N {
            let idx = (first_bad + k) % N;
            if ok[idx] {
                run += 1;
                if run > best {
                    best = run;
                    best_end = first_bad + k;
                }
            } else {
                run = 0;
            }
        }
        if best == 0 {
            return Err(MechanismError::NoAssembly {
                why: "no platform azimuth puts every base chain's link inside its range".into(),
            });
        }
        let mid = best_end as f64 - (best as f64 - 1.0) / 2.0;
        Ok(TAU * mid / N as f64)
    }

    /// Forward kinematics of motor angles (rad): Newton on the closure with the follow joint,
    /// continued in steps of at most 5° from the home configuration (turned to the azimuth
    /// the motors allow), checked on the home's assembly branches.
    pub fn fk(&self, motors: [f64; 3]) -> Result<Solution, MechanismError> {
        for (k, m) in motors.iter().enumerate() {
            if !m.is_finite() {
                return Err(MechanismError::NotFinite {
                    field: format!("phi{}", k + 1),
                    value: *m,
                });
            }
        }
        let start = match self.kind {
            PoseKind::Cylindrical => {
                let psi = self.azimuth_guess(&motors)?;
                self.turned(&self.home, psi - self.home.psi)
            }
            PoseKind::Cartesian => self.home,
        };
        self.fk_from(&start, motors)
    }

    /// [`Self::fk`] continued from a known configuration.
    pub fn fk_from(&self, start: &Solution, motors: [f64; 3]) -> Result<Solution, MechanismError> {
        let delta: [f64; 3] = std::array::from_fn(|i| angle_diff(motors[i], start.motors[i]));
        let largest = delta.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let steps = ((largest / PATH_STEP).ceil() as usize).max(1);
        let mut sol = *start;
        for k in 1..=steps {
            let f = k as f64 / steps as f64;
            let target = std::array::from_fn(|i| start.motors[i] + delta[i] * f);
            let tol = if k == steps {
                tolerance(sol.position.norm())
            } else {
                PATH_TOL_MM
            };
            sol = self.newton_fk(&sol, target, tol)?;
        }
        if self.kind == PoseKind::Cylindrical {
            sol.psi = wrap_2pi(sol.psi);
            // The follow joint's equation holds with P on either side of the axis; the
            // platform's azimuth is ψ only on the near side (ρ > 0).
            let (s, c) = sol.psi.sin_cos();
            if self.follows && sol.position.x * c + sol.position.y * s <= 0.0 {
                return Err(MechanismError::NoAssembly {
                    why: "the closure holds only with the platform across the Z axis from its carrier".into(),
                });
            }
            if !self.follows {
                if sol.position.xy().norm() <= 0.0 {
                    return Err(MechanismError::NoAssembly {
                        why: "the platform point closes on the Z axis, where its azimuth is undefined".into(),
                    });
                }
                sol.psi = wrap_2pi(sol.position.y.atan2(sol.position.x));
            }
        }
        for i in 0..3 {
            if !self.on_branch(i, &sol) || !self.in_range(i, sol.motors[i], sol.psi) {
                return Err(MechanismError::NoAssembly {
                    why: format!(
                        "{} closes only off its home assembly branch or outside its range",
                        self.chains[i].name
                    ),
                });
            }
        }
        Ok(sol)
    }

    fn newton_fk(
        &self,
        start: &Solution,
        motors: [f64; 3],
        tol: f64,
    ) -> Result<Solution, MechanismError> {
        let (mut p, mut rot, mut psi) = (start.position, start.orientation, start.psi);
        let mut residual = f64::INFINITY;
        for _ in 0..=MAX_ITERATIONS {
            let (f, j) = jacobian::<7, 7>(|s| {
                let pd = [
                    Dual64::from(p.x) + s[0],
                    Dual64::from(p.y) + s[1],
                    Dual64::from(p.z) + s[2],
                ];
                self.fk_residuals(
                    &motors,
                    &pd,
                    &rot,
                    &[s[3], s[4], s[5]],
                    Dual64::from(psi) + s[6],
                )
            });
            residual = f.amax();
            if !residual.is_finite() {
                break;
            }
            if residual <= tol {
                return Ok(Solution {
                    position: p,
                    orientation: rot,
                    psi,
                    motors,
                });
            }
            let Some(step) = j
                .lu()
                .solve(&(-f))
                .filter(|s| s.iter().all(|x| x.is_finite()))
            else {
                break;
            };
            p += step.fixed_rows::<3>(0);
            rot = Rotation3::new(step.fixed_rows::<3>(3).into_owned()).into_inner() * rot;
            psi += step[6];
        }
        Err(MechanismError::NoAssembly {
            why: format!(
                "Newton's method on the closure stopped at a residual of {residual:.3e} mm"
            ),
        })
    }

    /// What `ik` and `fk` report: the chain angles, β and its limits.
    pub fn report(&self, sol: &Solution) -> ChainReport {
        let mut r = ChainReport {
            theta: [0.0; 3],
            beta: [0.0; 3],
            beta_ok: [true; 3],
        };
        for i in 0..3 {
            r.theta[i] = wrap_2pi(self.chain_angle(i, sol.motors[i], sol.psi));
            let (leg, c, a) = self.centres(i, sol);
            let (v1, v2) = (Vec3::from(leg.b) - c, a - c);
            r.beta[i] = v1.cross(&v2).norm().atan2(v1.dot(&v2));
            let ch = &self.chains[i];
            r.beta_ok[i] = ch.beta_max.is_none_or(|m| r.beta[i] <= m)
                && ch.beta_min.is_none_or(|m| r.beta[i] >= m);
        }
        r
    }

    /// A solution as the closed-form engine's configuration type (what the reports take):
    /// the pose in cylindrical coordinates of `P`, the chain angles, the task frame, and the
    /// joint points on it.
    pub fn configuration(&self, sol: &Solution) -> Configuration {
        let t = self.task_frame(sol.psi);
        let tt = t.transpose();
        let p = sol.position;
        let theta0 = match self.kind {
            PoseKind::Cylindrical => wrap_2pi(sol.psi),
            PoseKind::Cartesian => wrap_2pi(p.y.atan2(p.x)),
        };
        let frame = LocalFrame::new(match self.kind {
            PoseKind::Cylindrical => theta0,
            PoseKind::Cartesian => 0.0,
        });
        let mut g = ChainGeometry {
            p: tt * p,
            b: [Vec3::zeros(); 3],
            c: [Vec3::zeros(); 3],
            a: [Vec3::zeros(); 3],
            u: [Vec3::zeros(); 3],
            n: [Vec3::zeros(); 3],
            w: [Vec3::zeros(); 3],
        };
        for i in 0..3 {
            let (leg, c, a) = self.centres(i, sol);
            g.b[i] = tt * Vec3::from(leg.b);
            g.c[i] = tt * c;
            g.a[i] = tt * a;
            g.u[i] = tt * Vec3::from(leg.u);
            g.n[i] = tt * Vec3::from(leg.n);
            g.w[i] = (g.a[i] - g.c[i]) / self.chains[i].strut;
        }
        Configuration {
            pose: Pose {
                theta0,
                rho: p.xy().norm(),
                z: p.z,
            },
            theta: self.report(sol).theta,
            frame,
            local: g,
        }
    }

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
