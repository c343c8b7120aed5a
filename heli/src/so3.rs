//! SO(3) helpers: hat/vee (the paper's `×` and `∨`), re-orthonormalisation,
//! the nearest rotation, ZYX Euler angles, and attitude quaternions.

use nalgebra::{Matrix3, Rotation3, Vector3, Vector4};

use crate::float;
#[cfg(feature = "std")]
use crate::real::Dual64;
use crate::real::Real;

/// `x^×`, the skew-symmetric matrix with `x^× y = x × y` (Section 2.1).
pub fn hat<T: Real>(x: &Vector3<T>) -> Matrix3<T> {
    let o = T::zero();
    Matrix3::new(o, -x.z, x.y, x.z, o, -x.x, -x.y, x.x, o)
}

/// `exp(w^×)`, the rotation by the angle |w| about w (Rodrigues' formula).
pub fn exp(w: &Vector3<f64>) -> Matrix3<f64> {
    Rotation3::new(*w).into_inner()
}

/// `X^∨`, the inverse of [`hat`] applied to the skew part of `x`.
pub fn vee<T: Real>(x: &Matrix3<T>) -> Vector3<T> {
    Vector3::new(
        (x[(2, 1)] - x[(1, 2)]) * 0.5,
        (x[(0, 2)] - x[(2, 0)]) * 0.5,
        (x[(1, 0)] - x[(0, 1)]) * 0.5,
    )
}

/// The nearest rotation to `r` in the Frobenius sense, by two Newton steps of
/// the polar iteration `R <- (R + R^-T)/2`; `r` must already be close to
/// SO(3) (as after one RK4 substep), so this converges to round-off.
// Inlined into the plant's substep, which would otherwise read the matrix
// back from memory at once, before the stores have landed.
#[inline(always)]
pub fn reorthonormalize(r: &Matrix3<f64>) -> Matrix3<f64> {
    let mut q = *r;
    for _ in 0..2 {
        // Near SO(3) the inverse transpose is well conditioned; fall back to
        // Gram-Schmidt if it is not (a corrupted state).
        match q.try_inverse() {
            Some(inv) => q = 0.5 * (q + inv.transpose()),
            None => return gram_schmidt(r),
        }
    }
    q
}

fn gram_schmidt(r: &Matrix3<f64>) -> Matrix3<f64> {
    let c0 = r.column(0).normalize();
    let c1 = (r.column(1) - c0 * c0.dot(&r.column(1))).normalize();
    let c2 = c0.cross(&c1);
    Matrix3::from_columns(&[c0, c1, c2])
}

/// `max |R^T R - I|`, a measure of drift from SO(3).
pub fn orthonormality_error(r: &Matrix3<f64>) -> f64 {
    (r.transpose() * r - Matrix3::identity()).abs().max()
}

/// The rotation nearest to `r` in the Frobenius sense (the orthogonal factor
/// of its polar decomposition), by the Newton iteration `X <- (X + X^-T)/2`
/// to convergence; `None` if `r` is singular or the factor is a reflection
/// (det < 0), i.e. `r` is near no rotation.
pub fn nearest_rotation(r: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    if r.determinant().is_nan() || r.determinant() <= 0.0 {
        return None;
    }
    let mut x = *r;
    // Quadratic convergence: from max |XᵀX - I| = 0.1 to round-off in five
    // steps; the bound only guards against a pathological input.
    for _ in 0..50 {
        let next = 0.5 * (x + x.try_inverse()?.transpose());
        let change = (next - x).abs().max();
        x = next;
        if change <= 1e-15 {
            break;
        }
    }
    Some(x)
}

/// The rotation `q` (the nearest rotation to `r.re`, or `r.re` itself where
/// that is a rotation to round-off) moving as the nearest rotation to `r`
/// moves along `r`'s derivative part dR: the polar factor Q of `r = Q S`
/// changes by Q ŵ, where `Qᵀ dR − dRᵀ Q = ŵ S + S ŵ = ((tr S) I − S) w`^×
/// (S symmetric). On SO(3) (S = I) that is the projection of dR onto the
/// tangent space, Q skew(Qᵀ dR). `None` if (tr S) I − S is singular (S far
/// from I: `r` near no rotation).
#[cfg(feature = "std")]
pub fn nearest_rotation_along(r: &Matrix3<Dual64>, q: &Matrix3<f64>) -> Option<Matrix3<Dual64>> {
    let value = r.map(|x| x.re);
    let d_r = r.map(|x| x.eps);
    let s = q.transpose() * value;
    let s = 0.5 * (s + s.transpose());
    let skew = q.transpose() * d_r - d_r.transpose() * q;
    let w = (Matrix3::identity() * s.trace() - s).try_inverse()? * vee(&skew);
    let d_q = q * hat(&w);
    Some(q.zip_map(&d_q, Dual64::new))
}

/// An attitude quaternion `(w, x, y, z)`: `R = Rz Ry Rx` of any nonzero
/// `q` is [`rotation_of_quaternion`], so integrating `q` cannot leave SO(3).
pub type Quaternion<T = f64> = Vector4<T>;

/// The unit quaternion of the rotation `r` with `w >= 0` (Shepperd's method:
/// from the largest of the four squared components, so no cancellation).
pub fn quaternion_of_rotation(r: &Matrix3<f64>) -> Quaternion {
    let t = r.trace();
    let q = if t >= r[(0, 0)] && t >= r[(1, 1)] && t >= r[(2, 2)] {
        let s = 2.0 * float::sqrt(1.0 + t);
        Vector4::new(
            0.25 * s,
            (r[(2, 1)] - r[(1, 2)]) / s,
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(1, 0)] - r[(0, 1)]) / s,
        )
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let s = 2.0 * float::sqrt(1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]);
        Vector4::new(
            (r[(2, 1)] - r[(1, 2)]) / s,
            0.25 * s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
        )
    } else if r[(1, 1)] >= r[(2, 2)] {
        let s = 2.0 * float::sqrt(1.0 - r[(0, 0)] + r[(1, 1)] - r[(2, 2)]);
        Vector4::new(
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            0.25 * s,
            (r[(1, 2)] + r[(2, 1)]) / s,
        )
    } else {
        let s = 2.0 * float::sqrt(1.0 - r[(0, 0)] - r[(1, 1)] + r[(2, 2)]);
        Vector4::new(
            (r[(1, 0)] - r[(0, 1)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
            (r[(1, 2)] + r[(2, 1)]) / s,
            0.25 * s,
        )
    };
    if q[0] < 0.0 {
        -q
    } else {
        q
    }
}

/// The rotation of the nonzero quaternion `q` (normalised: the homogeneous
/// form divided by |q|², orthonormal to round-off for any |q|).
pub fn rotation_of_quaternion<T: Real>(q: &Quaternion<T>) -> Matrix3<T> {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    let s = T::one() / q.norm_squared();
    let two = T::lift(2.0);
    let (ww, xx, yy, zz) = (w * w, x * x, y * y, z * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    let (xy, xz, yz) = (x * y, x * z, y * z);
    Matrix3::new(
        ww + xx - yy - zz,
        two * (xy - wz),
        two * (xz + wy),
        two * (xy + wz),
        ww - xx + yy - zz,
        two * (yz - wx),
        two * (xz - wy),
        two * (yz + wx),
        ww - xx - yy + zz,
    ) * s
}

/// How fast |q| is pulled back to 1 [1/s]: the norm does not change the
/// rotation, this only keeps it from drifting under an outside solver.
pub const QUATERNION_NORM_RATE: f64 = 1.0;

/// `q̇` for the body rate `omega` (Ṙ = R ω^×): ½ q ⊗ (0, ω), plus a pull of
/// |q| towards 1 that is zero on the unit sphere.
pub fn quaternion_rate<T: Real>(q: &Quaternion<T>, omega: &Vector3<T>) -> Quaternion<T> {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    let (p, r, s) = (omega.x, omega.y, omega.z);
    let kinematic = Vector4::new(
        -x * p - y * r - z * s,
        w * p + y * s - z * r,
        w * r + z * p - x * s,
        w * s + x * r - y * p,
    ) * T::lift(0.5);
    kinematic + q * ((T::one() - q.norm_squared()) * (0.5 * QUATERNION_NORM_RATE))
}

/// Rotation body -> earth from ZYX Euler angles (yaw `psi`, pitch `theta`,
/// roll `phi`): `R = Rz(psi) Ry(theta) Rx(phi)`.
pub fn rotation_from_euler_zyx(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    Rotation3::from_euler_angles(phi, theta, psi).into_inner()
}

/// ZYX Euler angles `(phi, theta, psi)` of `R = Rz(psi) Ry(theta) Rx(phi)`.
pub fn euler_zyx(r: &Matrix3<f64>) -> (f64, f64, f64) {
    (
        euler_zyx_angle(r, 0),
        euler_zyx_angle(r, 1),
        euler_zyx_angle(r, 2),
    )
}

/// One of the ZYX Euler angles of `r`: phi (`k` = 0), theta (1) or psi
/// (2), for a reader that wants one (an FMU output) without the other two's
/// atan2/asin.
pub fn euler_zyx_angle<T: Real>(r: &Matrix3<T>, k: usize) -> T {
    match k {
        0 => T::atan2_of(r[(2, 1)], r[(2, 2)]),
        1 => (-r[(2, 0)]).clamp(-T::one(), T::one()).asin(),
        _ => T::atan2_of(r[(1, 0)], r[(0, 0)]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hat_is_cross_product_and_vee_inverts_it() {
        let a = Vector3::new(0.3, -1.2, 2.0);
        let b = Vector3::new(-0.7, 0.4, 1.1);
        assert!((hat(&a) * b - a.cross(&b)).norm() < 1e-15);
        assert_eq!(vee(&hat(&a)), a);
    }

    #[test]
    fn euler_round_trip() {
        for &(phi, theta, psi) in &[(0.1, -0.2, 0.3), (-1.0, 0.5, 2.5), (0.0, 0.0, -3.0)] {
            let r = rotation_from_euler_zyx(phi, theta, psi);
            let (a, b, c) = euler_zyx(&r);
            assert!(
                (a - phi).abs() < 1e-12 && (b - theta).abs() < 1e-12 && (c - psi).abs() < 1e-12
            );
            // Rz Ry Rx by hand for one column.
            let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), psi);
            let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), theta);
            let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), phi);
            assert!(((rz * ry * rx).into_inner() - r).abs().max() < 1e-14);
        }
    }

    #[test]
    fn quaternions_round_trip_and_rotate_as_r() {
        for &(phi, theta, psi) in &[
            (0.1, -0.2, 0.3),
            (-1.0, 0.5, 2.5),
            (0.0, 0.0, -3.0),
            (3.1, 0.2, 3.0),
            (0.0, 0.0, 0.0),
        ] {
            let r = rotation_from_euler_zyx(phi, theta, psi);
            let q = quaternion_of_rotation(&r);
            assert!((q.norm() - 1.0).abs() < 1e-15 && q[0] >= 0.0);
            assert!((rotation_of_quaternion(&q) - r).abs().max() < 1e-15);
            // Scaling q changes nothing.
            assert!((rotation_of_quaternion(&(q * 3.7)) - r).abs().max() < 1e-15);
            // q̇ of ½ q ⊗ (0, ω) is Ṙ = R ω^× (finite difference of R(q)).
            let omega = Vector3::new(0.4, -1.3, 0.7);
            let d = 1e-6;
            let q_dot = quaternion_rate(&q, &omega);
            let r_dot = (rotation_of_quaternion(&(q + q_dot * d))
                - rotation_of_quaternion(&(q - q_dot * d)))
                / (2.0 * d);
            assert!((r_dot - r * hat(&omega)).abs().max() < 1e-8);
        }
        // Off the unit sphere the rate pulls |q| back.
        let q = Vector4::new(1.2, 0.0, 0.0, 0.0);
        assert!(quaternion_rate(&q, &Vector3::zeros()).dot(&q) < 0.0);
    }

    #[test]
    fn nearest_rotation_is_the_polar_factor() {
        let r = rotation_from_euler_zyx(0.4, -0.3, 1.0);
        // R (I + εS) with S symmetric: its polar factor is R.
        let s = Matrix3::new(0.3, -0.7, 0.2, -0.7, 1.1, 0.5, 0.2, 0.5, -0.4);
        for eps in [1e-8, 1e-6, 1e-4, 1e-2, 0.05] {
            let m = r * (Matrix3::identity() + s * eps);
            let p = nearest_rotation(&m).unwrap();
            assert!((p - r).abs().max() < 1e-14, "{eps}");
        }
        assert!(nearest_rotation(&Matrix3::zeros()).is_none());
        assert!(nearest_rotation(&-r).is_none(), "a reflection");
        assert_eq!(
            nearest_rotation(&(2.0 * Matrix3::identity())),
            Some(Matrix3::identity())
        );
    }

    #[test]
    fn reorthonormalize_removes_drift() {
        let r = rotation_from_euler_zyx(0.4, -0.3, 1.0);
        let drifted = r + Matrix3::new(1e-6, -2e-6, 0.0, 3e-7, 0.0, 1e-6, 0.0, 5e-7, -1e-6);
        let fixed = reorthonormalize(&drifted);
        assert!(orthonormality_error(&fixed) < 1e-15);
        assert!((fixed.determinant() - 1.0).abs() < 1e-14);
        assert!((fixed - r).abs().max() < 1e-5);
    }
}
