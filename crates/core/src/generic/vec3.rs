//! 3-vectors over any forward-mode number (`f64` or num-dual's `Dual64`): the few
//! operations the closure equations need, written once for both.

use crate::kinematics::Vec3;
use nalgebra::Matrix3;
use num_dual::DualNum;

/// A number the closure can be evaluated in: `f64`, or a dual number carrying one
/// directional derivative.
pub trait Num: DualNum<f64> + Copy {}
impl<T: DualNum<f64> + Copy> Num for T {}

/// A 3-vector of `D`.
pub type V<D> = [D; 3];

pub fn lift<D: Num>(v: &Vec3) -> V<D> {
    [D::from(v.x), D::from(v.y), D::from(v.z)]
}

pub fn add<D: Num>(a: &V<D>, b: &V<D>) -> V<D> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn sub<D: Num>(a: &V<D>, b: &V<D>) -> V<D> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn scale<D: Num>(a: &V<D>, s: D) -> V<D> {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub fn dot<D: Num>(a: &V<D>, b: &V<D>) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross<D: Num>(a: &V<D>, b: &V<D>) -> V<D> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn norm<D: Num>(a: &V<D>) -> D {
    dot(a, a).sqrt()
}

/// `m · v` for a constant matrix.
pub fn mul<D: Num>(m: &Matrix3<f64>, v: &V<D>) -> V<D> {
    std::array::from_fn(|r| v[0] * m[(r, 0)] + v[1] * m[(r, 1)] + v[2] * m[(r, 2)])
}

/// `R(v) x`: the rotation by the rotation vector `v` (Rodrigues), differentiable at
/// `v = 0` (where the dual part of a Newton step or an error primitive lives):
/// `x + (sin θ/θ) v × x + ((1 − cos θ)/θ²) v × (v × x)`, both factors by their series below
/// θ = 1e-3 rad.
pub fn rotate<D: Num>(v: &V<D>, x: &V<D>) -> V<D> {
    let t2 = dot(v, v);
    let (s, c) = if t2.re() < 1e-6 {
        let t4 = t2 * t2;
        (
            D::from(1.0) - t2 / 6.0 + t4 / 120.0 - t4 * t2 / 5040.0,
            D::from(0.5) - t2 / 24.0 + t4 / 720.0 - t4 * t2 / 40320.0,
        )
    } else {
        let t = t2.sqrt();
        let (sn, cs) = t.sin_cos();
        (sn / t, (D::from(1.0) - cs) / t2)
    };
    let vx = cross(v, x);
    let vvx = cross(v, &vx);
    add(x, &add(&scale(&vx, s), &scale(&vvx, c)))
}

/// The rotation of `x` about the unit axis `a` by `angle`:
/// `x cos φ + (a × x) sin φ + a (a · x)(1 − cos φ)`.
pub fn rotate_about<D: Num>(a: &Vec3, angle: D, x: &V<D>) -> V<D> {
    let a = lift::<D>(a);
    let (s, c) = angle.sin_cos();
    let axx = cross(&a, x);
    let k = dot(&a, x) * (D::from(1.0) - c);
    add(&add(&scale(x, c), &scale(&axx, s)), &scale(&a, k))
}

/// `Rz(θ)` as a matrix.
pub fn rz(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;
    use num_dual::Dual64;

    fn re(v: &V<f64>) -> Vec3 {
        Vec3::new(v[0], v[1], v[2])
    }

    #[test]
    fn rodrigues_matches_nalgebra_on_both_branches() {
        for v in [Vec3::new(1e-5, -2e-5, 3e-6), Vec3::new(0.3, -0.2, 0.9)] {
            let x = Vec3::new(0.4, -1.2, 2.5);
            let y = re(&rotate(&lift::<f64>(&v), &lift(&x)));
            assert!((y - Rotation3::new(v) * x).amax() < 1e-15, "{v}");
        }
    }

    #[test]
    fn rotation_derivative_at_zero_is_the_cross_product() {
        let x = lift::<Dual64>(&Vec3::new(1.0, 2.0, 3.0));
        let v = [Dual64::new(0.0, 1.0), Dual64::from(0.0), Dual64::from(0.0)];
        let y = rotate(&v, &x);
        // d/dε R(ε e_x) x = e_x × x = (0, −3, 2).
        assert_eq!([y[0].eps, y[1].eps, y[2].eps], [0.0, -3.0, 2.0]);
    }
}
