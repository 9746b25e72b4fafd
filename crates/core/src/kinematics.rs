//! Inverse and forward kinematics (docs/model.md §2, §3), the joint points of §1 and the β
//! joint angles.
//!
//! Lengths in mm, angles in radians. Vectors are world-frame unless a name says `local`
//! (components on the local radial frame `(r̂, t̂, ẑ)` of the configuration).

use crate::design::Design;
use nalgebra::Vector3;
use std::f64::consts::{PI, TAU};

/// 3-vector of f64.
pub type Vec3 = Vector3<f64>;

/// A chain of the mechanism, for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Chain {
    /// Chains 1 and 2 (they mirror each other, so one fails when the other does).
    Chains12,
    Chain3,
}

impl std::fmt::Display for Chain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Chain::Chains12 => write!(f, "chains 1 and 2"),
            Chain::Chain3 => write!(f, "chain 3"),
        }
    }
}

/// Why a configuration does not exist.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// An input is NaN or infinite.
    #[error("{field} = {value} is not a finite number")]
    NotFinite { field: &'static str, value: f64 },
    /// The pose lies on the `Z` axis, where θ0 is undefined.
    #[error("the pose is on the Z axis (rho = {rho_mm} mm): the platform azimuth is undefined")]
    OnAxis { rho_mm: f64 },
    /// The chain cannot reach the point (the `acos` argument is outside [−1, 1]).
    #[error("unreachable: {chain} cannot reach (rho = {rho_mm:.3} mm, z = {z_mm:.3} mm)")]
    OutOfReach {
        chain: Chain,
        rho_mm: f64,
        z_mm: f64,
    },
    /// The chain reaches the point only with a joint angle outside its range.
    #[error("unreachable: {chain} needs {angle} = {value_deg:.3}°, outside {range}")]
    AngleOutOfRange {
        chain: Chain,
        angle: &'static str,
        value_deg: f64,
        range: &'static str,
    },
    /// The forward kinematics has no assembly in the modes of §2 for these motor angles.
    #[error("unreachable: no assembly of {chain} for these motor angles")]
    NoAssembly { chain: Chain },
}

/// The local radial frame of azimuth θ0 (docs/model.md §1), as world vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    pub r: Vec3,
    pub t: Vec3,
    pub z: Vec3,
}

impl LocalFrame {
    /// `r̂ = (cos θ0, sin θ0, 0)`, `t̂ = (−sin θ0, cos θ0, 0)`, `ẑ`.
    pub fn new(theta0: f64) -> Self {
        let (s, c) = theta0.sin_cos();
        Self {
            r: Vec3::new(c, s, 0.0),
            t: Vec3::new(-s, c, 0.0),
            z: Vec3::z(),
        }
    }
    /// World vector from local components.
    pub fn to_world(&self, local: &Vec3) -> Vec3 {
        self.r * local.x + self.t * local.y + self.z * local.z
    }
    /// Local components of a world vector.
    pub fn to_local(&self, world: &Vec3) -> Vec3 {
        Vec3::new(self.r.dot(world), self.t.dot(world), self.z.dot(world))
    }
}

/// A platform pose in cylindrical coordinates: azimuth θ0 (rad, [0, 2π)), radius ρ and
/// height z (mm) of the reference point `P = ρ r̂ + z ẑ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub theta0: f64,
    pub rho: f64,
    pub z: f64,
}

impl Pose {
    /// The pose a view starts at: the middle of the design's task section at θ0 = 30°
    /// (the app's first configuration and the headless snapshot's default).
    pub fn default_for(design: &Design) -> Self {
        let t = &design.task;
        Self {
            theta0: 30f64.to_radians(),
            rho: 0.5 * (t.rho_min + t.rho_max),
            z: 0.5 * (t.z_min + t.z_max),
        }
    }

    /// From Cartesian `x, y, z` (mm): `θ0 = atan2(y, x)` wrapped to [0, 2π), `ρ = hypot(x, y)`.
    pub fn from_xyz(x: f64, y: f64, z: f64) -> Result<Self, KinematicsError> {
        for (field, value) in [("x", x), ("y", y), ("z", z)] {
            if !value.is_finite() {
                return Err(KinematicsError::NotFinite { field, value });
            }
        }
        let rho = x.hypot(y);
        if rho <= 0.0 {
            return Err(KinematicsError::OnAxis { rho_mm: rho });
        }
        Ok(Self {
            theta0: wrap_2pi(y.atan2(x)),
            rho,
            z,
        })
    }
    /// Cartesian position of `P`, mm.
    pub fn xyz(&self) -> Vec3 {
        Vec3::new(
            self.rho * self.theta0.cos(),
            self.rho * self.theta0.sin(),
            self.z,
        )
    }
}

/// Wraps an angle to [0, 2π).
pub fn wrap_2pi(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    // rem_euclid can return TAU itself for tiny negative inputs, and keeps the sign of
    // −0.0; adding +0.0 turns −0.0 into +0.0 (and changes nothing else).
    if w >= TAU { 0.0 } else { w + 0.0 }
}

/// Motor angles `φ1 = θ0 + θ1`, `φ2 = θ0 + θ2`, `φ3 = θ3` (docs/model.md §1), rad, in [0, 2π).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorAngles(pub [f64; 3]);

/// A solved configuration: the pose, the chain angles and every joint point of §1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    pub pose: Pose,
    /// `θ1, θ2, θ3`, rad.
    pub theta: [f64; 3],
    /// The local frame of θ0.
    pub frame: LocalFrame,
    /// Geometry in local components (independent of θ0).
    pub local: ChainGeometry,
}

/// The joint points and directions of the three chains, in one frame (docs/model.md §1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainGeometry {
    /// Platform reference point `P`.
    pub p: Vec3,
    /// Pivots `B_i`.
    pub b: [Vec3; 3],
    /// Active-link ends `C_i`.
    pub c: [Vec3; 3],
    /// Platform points `A_i`.
    pub a: [Vec3; 3],
    /// Active-link directions `u_i` (`C_i = B_i + l1_i u_i`).
    pub u: [Vec3; 3],
    /// Joint lines `n_i`.
    pub n: [Vec3; 3],
    /// Strut directions `w_i = (A_i − C_i)/l2_i`.
    pub w: [Vec3; 3],
}

/// The two struts' joint points of one chain: `C_ij` and `A_ij`, `j = 1, 2` (σ = +1, −1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutJoints {
    pub c: [Vec3; 2],
    pub a: [Vec3; 2],
}

/// Joint signs `σ_1 = +1`, `σ_2 = −1`.
pub const SIGMA: [f64; 2] = [1.0, -1.0];

impl ChainGeometry {
    /// The spherical-joint centres of chain `i`'s two struts, spacing `e`.
    pub fn struts(&self, i: usize, e: f64) -> StrutJoints {
        let half = 0.5 * e * self.n[i];
        StrutJoints {
            c: [self.c[i] + half, self.c[i] - half],
            a: [self.a[i] + half, self.a[i] - half],
        }
    }

    /// β_i: the angle at `C_i` between `B_i − C_i` and `A_i − C_i`, rad.
    pub fn beta(&self, i: usize) -> f64 {
        let v1 = self.b[i] - self.c[i];
        let v2 = self.a[i] - self.c[i];
        v1.cross(&v2).norm().atan2(v1.dot(&v2))
    }
}

/// Chain angle θ1 of chains 1/2 (elbow-out, docs/model.md §2).
fn theta1(design: &Design, rho: f64, z: f64) -> Result<f64, KinematicsError> {
    let (_, arg) = chain12_reach(design, rho, z)?;
    let t1 = design.l0().atan2(rho) + arg.acos();
    if !(t1 > 0.0 && t1 < PI) {
        return Err(theta1_range(t1));
    }
    Ok(t1)
}

/// Chains 1–2's triangle at `(ρ, z)`: `d = √(ρ² + l0²)` and `cos β`, where
/// `θ1 = atan2(l0, ρ) + β` (docs/model.md §2); out of reach when `|cos β| > 1`.
fn chain12_reach(design: &Design, rho: f64, z: f64) -> Result<(f64, f64), KinematicsError> {
    let (l0, l1, l2) = (design.l0(), design.l1(), design.l2());
    let d = rho.hypot(l0);
    let arg = (rho * rho + l0 * l0 + z * z + l1 * l1 - l2 * l2) / (2.0 * l1 * d);
    if !(-1.0..=1.0).contains(&arg) {
        return Err(KinematicsError::OutOfReach {
            chain: Chain::Chains12,
            rho_mm: rho,
            z_mm: z,
        });
    }
    Ok((d, arg))
}

fn theta1_range(t1: f64) -> KinematicsError {
    KinematicsError::AngleOutOfRange {
        chain: Chain::Chains12,
        angle: "theta1",
        value_deg: t1.to_degrees(),
        range: "(0°, 180°)",
    }
}

/// Chain 3's triangle at `(ρ, z)`: its offsets `x = ρ − s`, `y = z + b0 − h`, `d3 = |(x, y)|`
/// and `cos β3`, where `θ3 = atan2(y, x) + β3` (docs/model.md §2).
fn chain3_reach(
    design: &Design,
    rho: f64,
    z: f64,
) -> Result<(f64, f64, f64, f64), KinematicsError> {
    let (l13, l23) = (design.l13(), design.l23());
    let x = rho - design.s();
    let y = z + design.b0() - design.h();
    let d3 = x.hypot(y);
    let arg = (l13 * l13 + d3 * d3 - l23 * l23) / (2.0 * l13 * d3);
    if !(-1.0..=1.0).contains(&arg) || d3 == 0.0 {
        return Err(KinematicsError::OutOfReach {
            chain: Chain::Chain3,
            rho_mm: rho,
            z_mm: z,
        });
    }
    Ok((x, y, d3, arg))
}

fn theta3_range(t3: f64) -> KinematicsError {
    KinematicsError::AngleOutOfRange {
        chain: Chain::Chain3,
        angle: "theta3",
        value_deg: t3.to_degrees(),
        range: "(0°, 180°)",
    }
}

/// Chain angle θ3 (elbow-up, docs/model.md §2).
fn theta3(design: &Design, rho: f64, z: f64) -> Result<f64, KinematicsError> {
    let (x, y, _, arg) = chain3_reach(design, rho, z)?;
    let t3 = y.atan2(x) + arg.acos();
    if !(t3 > 0.0 && t3 < PI) {
        return Err(theta3_range(t3));
    }
    Ok(t3)
}

/// The local geometry of §1 for chain angles θ1, θ3 at `(ρ, z)` (θ2 = 2π − θ1).
pub fn local_geometry(design: &Design, rho: f64, z: f64, t1: f64, t3: f64) -> ChainGeometry {
    let t2 = TAU - t1;
    geometry_of(
        design,
        rho,
        z,
        [
            Vec3::new(t1.cos(), t1.sin(), 0.0),
            Vec3::new(t2.cos(), t2.sin(), 0.0),
            Vec3::new(t3.cos(), 0.0, t3.sin()),
        ],
    )
}

/// The local geometry at `(ρ, z)` of the elbow-up solution, as [`inverse`] gives it
/// (`inverse(…).local`, to rounding), with the same reach and angle checks, but without a
/// transcendental call: `cos θ1`, `sin θ1` from `cos(α + β)` and `sin(α + β)` of the
/// triangle's sides, likewise for θ3; `θ ∈ (0, π)` is `sin θ > 0` (α ∈ (0, π/2), β ∈ [0, π]).
/// What the grid analyses evaluate at every node.
#[inline]
pub fn local_at(design: &Design, rho: f64, z: f64) -> Result<ChainGeometry, KinematicsError> {
    if !(rho.is_finite() && z.is_finite()) {
        let (field, value) = if rho.is_finite() {
            ("z", z)
        } else {
            ("rho", rho)
        };
        return Err(KinematicsError::NotFinite { field, value });
    }
    if rho <= 0.0 {
        return Err(KinematicsError::OnAxis { rho_mm: rho });
    }
    let l0 = design.l0();
    let (d, arg) = chain12_reach(design, rho, z)?;
    let sb = (1.0 - arg * arg).max(0.0).sqrt();
    let (c1, s1) = ((rho * arg - l0 * sb) / d, (l0 * arg + rho * sb) / d);
    if s1.is_nan() || s1 <= 0.0 {
        return Err(theta1_range(l0.atan2(rho) + arg.acos()));
    }
    let (x, y, d3, arg3) = chain3_reach(design, rho, z)?;
    let sb3 = (1.0 - arg3 * arg3).max(0.0).sqrt();
    let (c3, s3) = ((x * arg3 - y * sb3) / d3, (y * arg3 + x * sb3) / d3);
    if s3.is_nan() || s3 <= 0.0 {
        return Err(theta3_range(y.atan2(x) + arg3.acos()));
    }
    Ok(geometry_of(
        design,
        rho,
        z,
        [
            Vec3::new(c1, s1, 0.0),
            Vec3::new(c1, -s1, 0.0),
            Vec3::new(c3, 0.0, s3),
        ],
    ))
}

/// The joint points and directions of §1 from the active links' unit vectors `u`.
#[inline]
fn geometry_of(design: &Design, rho: f64, z: f64, u: [Vec3; 3]) -> ChainGeometry {
    let (l0, l1, l13) = (design.l0(), design.l1(), design.l13());
    let l2 = design.l2();
    let l23 = design.l23();
    let p = Vec3::new(rho, 0.0, z);
    let b = [
        Vec3::zeros(),
        Vec3::zeros(),
        Vec3::new(0.0, 0.0, design.h()),
    ];
    let c = [b[0] + l1 * u[0], b[1] + l1 * u[1], b[2] + l13 * u[2]];
    let a = [
        p + Vec3::new(0.0, l0, 0.0),
        p - Vec3::new(0.0, l0, 0.0),
        p + Vec3::new(-design.s(), 0.0, design.b0()),
    ];
    let n = [Vec3::z(), Vec3::z(), Vec3::y()];
    let w = [(a[0] - c[0]) / l2, (a[1] - c[1]) / l2, (a[2] - c[2]) / l23];
    ChainGeometry {
        p,
        b,
        c,
        a,
        u,
        n,
        w,
    }
}

/// Inverse kinematics (docs/model.md §2): the configuration of a pose, or a typed error naming
/// the chain that cannot reach it.
pub fn inverse(design: &Design, pose: Pose) -> Result<Configuration, KinematicsError> {
    for (field, value) in [("theta0", pose.theta0), ("rho", pose.rho), ("z", pose.z)] {
        if !value.is_finite() {
            return Err(KinematicsError::NotFinite { field, value });
        }
    }
    if pose.rho <= 0.0 {
        return Err(KinematicsError::OnAxis { rho_mm: pose.rho });
    }
    let t1 = theta1(design, pose.rho, pose.z)?;
    let t3 = theta3(design, pose.rho, pose.z)?;
    let pose = Pose {
        theta0: wrap_2pi(pose.theta0),
        ..pose
    };
    Ok(Configuration {
        pose,
        theta: [t1, TAU - t1, t3],
        frame: LocalFrame::new(pose.theta0),
        local: local_geometry(design, pose.rho, pose.z, t1, t3),
    })
}

/// Intersections of two circles in a plane: centre `c`, radius `r`.
fn circle_intersections(c1: (f64, f64), r1: f64, c2: (f64, f64), r2: f64) -> Vec<(f64, f64)> {
    let (dx, dy) = (c2.0 - c1.0, c2.1 - c1.1);
    let d = dx.hypot(dy);
    if d == 0.0 || d > r1 + r2 || d < (r1 - r2).abs() {
        // Allow a tangency lost to rounding.
        let tol = 1e-12 * (r1 + r2);
        if d == 0.0 || (d - (r1 + r2)).abs() > tol && (d - (r1 - r2).abs()).abs() > tol {
            return Vec::new();
        }
    }
    let a = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
    let h = (r1 * r1 - a * a).max(0.0).sqrt();
    let (ex, ey) = (dx / d, dy / d);
    let (mx, my) = (c1.0 + a * ex, c1.1 + a * ey);
    vec![(mx - h * ey, my + h * ex), (mx + h * ey, my - h * ex)]
}

/// Angle difference wrapped to (−π, π].
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > PI { d - TAU } else { d }
}

/// Chain angles from motor angles (docs/model.md §1): `(θ0, θ1, θ3)`, rad.
pub fn chain_angles(motors: MotorAngles) -> Result<(f64, f64, f64), KinematicsError> {
    let [p1, p2, p3] = motors.0;
    for (field, value) in [("phi1", p1), ("phi2", p2), ("phi3", p3)] {
        if !value.is_finite() {
            return Err(KinematicsError::NotFinite { field, value });
        }
    }
    let delta = (p1 - p2).rem_euclid(TAU) - TAU;
    let t1 = delta / 2.0 + PI;
    let theta0 = wrap_2pi(p1 - t1);
    let t3 = wrap_2pi(p3);
    if !(t1 > 0.0 && t1 < PI) {
        return Err(KinematicsError::AngleOutOfRange {
            chain: Chain::Chains12,
            angle: "theta1 = (phi1 - phi2)/2 mod 180",
            value_deg: t1.to_degrees(),
            range: "(0°, 180°)",
        });
    }
    if !(t3 > 0.0 && t3 < PI) {
        return Err(KinematicsError::AngleOutOfRange {
            chain: Chain::Chain3,
            angle: "theta3 = phi3",
            value_deg: t3.to_degrees(),
            range: "(0°, 180°)",
        });
    }
    Ok((theta0, t1, t3))
}

/// Forward kinematics (docs/model.md §3, closed form).
pub fn forward(design: &Design, motors: MotorAngles) -> Result<Configuration, KinematicsError> {
    let (theta0, t1, t3) = chain_angles(motors)?;
    let (l0, l1, l2) = (design.l0(), design.l1(), design.l2());
    let rad1 = l2 * l2 - (l0 - l1 * t1.sin()).powi(2);
    if rad1 <= 0.0 {
        return Err(KinematicsError::NoAssembly {
            chain: Chain::Chains12,
        });
    }
    let c1 = (l1 * t1.cos(), 0.0);
    let c3 = (
        design.s() + design.l13() * t3.cos(),
        design.h() - design.b0() + design.l13() * t3.sin(),
    );
    let mut best: Option<(f64, f64, f64)> = None;
    for (rho, z) in circle_intersections(c1, rad1.sqrt(), c3, design.l23()) {
        if rho <= 0.0 {
            continue;
        }
        let (Ok(a1), Ok(a3)) = (theta1(design, rho, z), theta3(design, rho, z)) else {
            continue;
        };
        let err = angle_diff(a1, t1).abs().max(angle_diff(a3, t3).abs());
        if err <= 1e-7 && best.is_none_or(|b| err < b.2) {
            best = Some((rho, z, err));
        }
    }
    let Some((rho, z, _)) = best else {
        return Err(KinematicsError::NoAssembly {
            chain: Chain::Chain3,
        });
    };
    let pose = Pose { theta0, rho, z };
    Ok(Configuration {
        pose,
        theta: [t1, TAU - t1, t3],
        frame: LocalFrame::new(theta0),
        local: local_geometry(design, rho, z, t1, t3),
    })
}

impl Configuration {
    /// Motor angles `φ1, φ2, φ3` in [0, 2π).
    pub fn motors(&self) -> MotorAngles {
        let th0 = self.pose.theta0;
        MotorAngles([
            wrap_2pi(th0 + self.theta[0]),
            wrap_2pi(th0 + self.theta[1]),
            wrap_2pi(self.theta[2]),
        ])
    }

    /// β1, β2, β3, rad (docs/model.md §1).
    pub fn betas(&self) -> [f64; 3] {
        [self.local.beta(0), self.local.beta(1), self.local.beta(2)]
    }

    /// Whether each β is within its limit (`β1, β2 ≤ beta12_max`, `β3 ≥ beta3_min`).
    pub fn beta_ok(&self, design: &Design) -> [bool; 3] {
        let b = self.betas();
        let max12 = design.limits.beta12_max_deg.to_radians();
        let min3 = design.limits.beta3_min_deg.to_radians();
        [b[0] <= max12, b[1] <= max12, b[2] >= min3]
    }

    /// The joint geometry in world coordinates (for drawing).
    pub fn world(&self) -> ChainGeometry {
        let f = &self.frame;
        let map = |v: &[Vec3; 3]| [f.to_world(&v[0]), f.to_world(&v[1]), f.to_world(&v[2])];
        let l = &self.local;
        ChainGeometry {
            p: f.to_world(&l.p),
            b: map(&l.b),
            c: map(&l.c),
            a: map(&l.a),
            u: map(&l.u),
            n: map(&l.n),
            w: map(&l.w),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_intersection_basic() {
        let pts = circle_intersections((0.0, 0.0), 1.0, (1.0, 0.0), 1.0);
        assert_eq!(pts.len(), 2);
        for (x, y) in pts {
            assert!((x.hypot(y) - 1.0).abs() < 1e-15);
            assert!(((x - 1.0).hypot(y) - 1.0).abs() < 1e-15);
        }
        assert!(circle_intersections((0.0, 0.0), 1.0, (3.0, 0.0), 1.0).is_empty());
    }

    #[test]
    fn wrap_is_half_open() {
        assert_eq!(wrap_2pi(-1e-300), 0.0);
        assert!((wrap_2pi(-PI) - PI).abs() < 1e-15);
        assert!(wrap_2pi(TAU) < 1e-15);
    }
}
