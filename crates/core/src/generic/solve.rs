//! The numeric engine's kinematics: the home configuration, inverse kinematics (Newton per
//! chain, warm-started, on the home's assembly branches) and forward kinematics (Newton on
//! the closure, continued along the motor path from a known configuration).

use super::closure::{Pert, jacobian};
use super::vec3::{self as v};
use super::{Mechanism, MechanismError, Mount, PoseKind, SourceGroup};
use crate::kinematics::{
    ChainGeometry, Configuration, LocalFrame, Pose, Vec3, angle_diff, wrap_2pi,
};
use nalgebra::{Matrix3, Rotation3};
use num_dual::Dual64;
use std::f64::consts::TAU;

/// Closure residual below which a configuration counts as solved, mm (as docs/model.md §4).
pub const RESIDUAL_TOL_MM: f64 = 1e-12;
/// The residual tolerance at a configuration: 1e-12 mm, or a few roundings of its largest
/// coordinate where the geometry is so large (metres) that 1e-12 mm is below rounding.
pub(super) fn tolerance(scale: f64) -> f64 {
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

impl Mechanism {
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
                        super::degrees(lo),
                        super::degrees(hi)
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
                        super::degrees(lo),
                        super::degrees(hi)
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
}
