//! The closure equations of a mechanism file's chains (docs/model.md §4), over `f64` and
//! dual numbers alike: each chain's link side at its motor angle, the error primitives as
//! world vectors, the two strut residuals per chain, and the forward kinematics' seven
//! equations with the follow joint.

use super::solve::Solution;
use super::vec3::{self as v, Num, V};
use super::{Effect, Mechanism, Mount, PoseKind};
use crate::kinematics::{SIGMA, Vec3};
use nalgebra::{Matrix3, SMatrix, SVector};
use num_dual::Dual64;
use std::f64::consts::TAU;

/// The nominal link side of a chain, world.
#[derive(Debug, Clone, Copy)]
pub(super) struct Leg<D> {
    pub b: V<D>,
    pub u: V<D>,
    pub n: V<D>,
    pub axis: V<D>,
}

impl Leg<f64> {
    pub(super) fn lift<D: Num>(&self) -> Leg<D> {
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
pub(super) type Nominal = ([Leg<f64>; 3], [V<f64>; 3], [V<f64>; 3]);

/// One chain's primitive errors, world, mm and rad.
#[derive(Debug, Clone, Copy)]
pub(super) struct Pert<D> {
    pub db: V<D>,
    pub ub: V<D>,
    pub uc: V<D>,
    pub da: V<D>,
    pub ua: V<D>,
    pub dl1: D,
    pub dec: D,
    pub dea: D,
    pub dl2: [D; 2],
}

impl<D: Num> Pert<D> {
    pub(super) fn zero() -> Self {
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
    pub(super) fn add(&mut self, effect: &Effect, t: &Matrix3<f64>, x: D) {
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
    pub(super) fn lift<D: Num>(&self) -> Pert<D> {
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
pub(super) fn jacobian<const N: usize, const M: usize>(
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
    pub(super) fn leg<D: Num>(&self, i: usize, motor: D, psi: D) -> Leg<D> {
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
    pub(super) fn task_frame(&self, psi: f64) -> Matrix3<f64> {
        match self.kind {
            PoseKind::Cylindrical => v::rz(psi),
            PoseKind::Cartesian => Matrix3::identity(),
        }
    }

    /// How much chain `i`'s motor angle exceeds its link's task-frame angle.
    pub(super) fn motor_offset(&self, i: usize, psi: f64) -> f64 {
        let c = &self.chains[i];
        match (self.kind, c.mount) {
            (PoseKind::Cylindrical, Mount::Base) => c.axis.z.signum() * psi,
            _ => 0.0,
        }
    }

    /// Chain `i`'s link angle in the task frame, in `[lo, lo + 2π)` of its range.
    pub(super) fn chain_angle(&self, i: usize, motor: f64, psi: f64) -> f64 {
        wrap_from(motor - self.motor_offset(i, psi), self.chains[i].range.0)
    }

    pub(super) fn in_range(&self, i: usize, motor: f64, psi: f64) -> bool {
        let (lo, hi) = self.chains[i].range;
        let a = self.chain_angle(i, motor, psi);
        a > lo && a < hi
    }

    /// One chain's primitives (values in user units by index), as world vectors.
    pub(super) fn pert<D: Num>(
        &self,
        chain: usize,
        t: &Matrix3<f64>,
        value: impl Fn(usize) -> D,
    ) -> Pert<D> {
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
    pub(super) fn struts<D: Num>(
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
    pub(super) fn fk_residuals<D: Num>(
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
    pub(super) fn nominal(&self, sol: &Solution) -> Nominal {
        let legs = std::array::from_fn(|i| self.leg(i, sol.motors[i], sol.psi));
        let a = std::array::from_fn(|i| (sol.orientation * self.chains[i].attach).into());
        let n = std::array::from_fn(|i| (sol.orientation * self.chains[i].platform_line).into());
        (legs, a, n)
    }

    /// The six perturbed strut residuals about a nominal configuration, the platform moved by
    /// `Δr` and turned by `R(δθ) rot`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn closure<D: Num>(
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
    pub(super) fn centres(&self, i: usize, sol: &Solution) -> (Leg<f64>, Vec3, Vec3) {
        let leg = self.leg(i, sol.motors[i], sol.psi);
        let c = Vec3::from(leg.b) + self.chains[i].length * Vec3::from(leg.u);
        let a = sol.position + sol.orientation * self.chains[i].attach;
        (leg, c, a)
    }

    /// `((A − B) × (C − B)) · axis`: which side of the pivot–platform line the elbow is on.
    pub(super) fn elbow(&self, i: usize, sol: &Solution) -> f64 {
        let (leg, c, a) = self.centres(i, sol);
        let b = Vec3::from(leg.b);
        (a - b).cross(&(c - b)).dot(&Vec3::from(leg.axis))
    }

    pub(super) fn on_branch(&self, i: usize, sol: &Solution) -> bool {
        self.elbow(i, sol) * self.branch[i] > 0.0
    }
}
