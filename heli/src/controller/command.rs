//! Command attitude R_c from U by the minimum rotation principle (21), the
//! same rotation by Euler's formula (24), and ω_c, ω̇_c from U, U̇, Ü
//! (Appendix (39)–(48)).

use nalgebra::{Matrix3, Scalar, Vector3};

use crate::error::HeliError;
use crate::float;
use crate::real::Real;
use crate::so3::hat;

/// `1 + b_z` below this (U within ~1e-9 rad of the downward axis) counts as
/// U in L: (21) divides by it.
const L_MARGIN: f64 = 1e-12;

#[inline(always)]
fn unit_thrust_direction<T: Real>(u: &Vector3<T>) -> Result<(Vector3<T>, T), HeliError> {
    let n = u.norm();
    if !n.value().is_finite() {
        return Err(HeliError::NonFinite { what: "U" });
    }
    let undefined = || HeliError::CommandAttitudeUndefined {
        u: [u.x.value(), u.y.value(), u.z.value()],
    };
    if n.value() == 0.0 {
        return Err(undefined());
    }
    let b = u * (T::one() / n);
    if 1.0 + b.z.value() <= L_MARGIN {
        return Err(undefined());
    }
    Ok((b, n))
}

/// R_c as a function of the unit vector b = U/‖U‖ = R_c e3: (21) with
/// m U_i / T_m = b_i.
fn command_attitude_of_direction(b: &Vector3<f64>) -> Matrix3<f64> {
    let s = 1.0 + b.z;
    Matrix3::new(
        b.z + b.y * b.y / s,
        -b.x * b.y / s,
        b.x,
        -b.x * b.y / s,
        b.z + b.x * b.x / s,
        b.y,
        -b.x,
        -b.y,
        b.z,
    )
}

/// Command attitude by the minimum rotation principle (21). U in the set L of
/// Lemma 3 is an error.
pub fn command_attitude(u: &Vector3<f64>) -> Result<Matrix3<f64>, HeliError> {
    let (b, _) = unit_thrust_direction(u)?;
    Ok(command_attitude_of_direction(&b))
}

/// The same rotation by Euler's formula (24) with φ_c, k̂_c of (23); used to
/// check (21). At U ∥ e3 (φ_c = 0) it is the identity.
pub fn command_attitude_euler_formula(u: &Vector3<f64>) -> Result<Matrix3<f64>, HeliError> {
    let (b, _) = unit_thrust_direction(u)?;
    let cos_phi = b.z;
    let sin_phi = float::sqrt((1.0 - cos_phi * cos_phi).max(0.0));
    if sin_phi == 0.0 {
        return Ok(Matrix3::identity());
    }
    let k = Vector3::new(b.y, -b.x, 0.0) / sin_phi;
    Ok(cos_phi * Matrix3::identity() + (1.0 - cos_phi) * k * k.transpose() - sin_phi * hat(&k))
}

/// R_c with its angular velocity ω_c (Ṙ_c = R_c ω_c^×) and ω̇_c.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandAttitude<T: Scalar = f64> {
    pub r_c: Matrix3<T>,
    pub omega_c: Vector3<T>,
    pub omega_c_dot: Vector3<T>,
}

/// ω_c and ω̇_c from U, U̇, Ü (Appendix (39)–(48)), computed by the exact chain
/// rule on (21) with b = U/‖U‖ and ḃ of (40): see [`command_attitude_derivatives`].
#[inline(always)]
pub fn command_attitude_rates<T: Real>(
    u: &Vector3<T>,
    u_dot: &Vector3<T>,
    u_ddot: &Vector3<T>,
) -> Result<CommandAttitude<T>, HeliError> {
    command_attitude_derivatives(u, u_dot, Some(u_ddot))
}

/// R_c and ω_c only (`omega_c_dot` left zero): all the internal-state
/// derivatives need.
#[inline(always)]
pub fn command_attitude_velocity<T: Real>(
    u: &Vector3<T>,
    u_dot: &Vector3<T>,
) -> Result<CommandAttitude<T>, HeliError> {
    command_attitude_derivatives(u, u_dot, None)
}

/// R_c(b) of (21) is, entry by entry, b_z, ±b_x, ±b_y or b_z + q/s with
/// s = 1 + b_z and q one of b_y², b_x², b_x b_y.
fn command_attitude_entries<T: Real>(bz: T, bx: T, by: T, yy: T, xx: T, xy: T) -> Matrix3<T> {
    Matrix3::new(bz + yy, -xy, bx, -xy, bz + xx, by, -bx, -by, bz)
}

/// ω_c = (R_cᵀ Ṙ_c)^∨ of (21) in closed form. R_c e3 = b gives
/// R_c ω_c^× e3 = ḃ, i.e. (ω_c,y, −ω_c,x, 0) = R_cᵀ ḃ: ω_c,x = −c₂·ḃ and
/// ω_c,y = c₁·ḃ with c₁, c₂ the first two columns of R_c. The third is
/// c₂·ċ₁, which for (21) is (b_y ḃ_x − b_x ḃ_y)/(1 + b_z). ω̇_c is the time
/// derivative of the same three expressions (equal to (R_cᵀ R̈_c)^∨, since
/// Ṙ_cᵀ Ṙ_c is symmetric); the tests check both against the matrix chain rule.
#[inline(always)]
fn command_attitude_derivatives<T: Real>(
    u: &Vector3<T>,
    u_dot: &Vector3<T>,
    u_ddot: Option<&Vector3<T>>,
) -> Result<CommandAttitude<T>, HeliError> {
    let (b, n) = unit_thrust_direction(u)?;
    let inv_n = T::one() / n;
    // (40): ḃ = (I - b bᵀ) U̇ / ‖U‖.
    let n_dot = b.dot(u_dot);
    let b_dot = (u_dot - b * n_dot) * inv_n;
    let inv_s = T::one() / (T::one() + b.z);
    let (bx, by) = (b.x, b.y);
    let q = [by * by, bx * bx, bx * by];
    let r_c = command_attitude_entries(b.z, bx, by, q[0] * inv_s, q[1] * inv_s, q[2] * inv_s);
    let (c1, c2) = (r_c.column(0), r_c.column(1));
    let yaw_rate = (by * b_dot.x - bx * b_dot.y) * inv_s;
    let omega_c = Vector3::new(-c2.dot(&b_dot), c1.dot(&b_dot), yaw_rate);
    let Some(u_ddot) = u_ddot else {
        return Ok(CommandAttitude {
            r_c,
            omega_c,
            omega_c_dot: Vector3::zeros(),
        });
    };
    // The derivative of (40).
    let n_ddot_part = b_dot.dot(u_dot) + b.dot(u_ddot);
    let b_ddot = (u_ddot - b_dot * n_dot - b * n_ddot_part) * inv_n - b_dot * (n_dot * inv_n);
    // Ṙ_c: the same entries with q/s replaced by (q̇ − q ṡ/s)/s.
    let s_dot = b_dot.z;
    let (dx, dy) = (b_dot.x, b_dot.y);
    let two = T::lift(2.0);
    let q_dot = [two * by * dy, two * bx * dx, dx * by + bx * dy];
    let quotient_dot = |i: usize| (q_dot[i] - q[i] * s_dot * inv_s) * inv_s;
    let r_c_dot = command_attitude_entries(
        s_dot,
        dx,
        dy,
        quotient_dot(0),
        quotient_dot(1),
        quotient_dot(2),
    );
    let (c1_dot, c2_dot) = (r_c_dot.column(0), r_c_dot.column(1));
    let omega_c_dot = Vector3::new(
        -(c2_dot.dot(&b_dot) + c2.dot(&b_ddot)),
        c1_dot.dot(&b_dot) + c1.dot(&b_ddot),
        ((by * b_ddot.x - bx * b_ddot.y) - yaw_rate * s_dot) * inv_s,
    );
    Ok(CommandAttitude {
        r_c,
        omega_c,
        omega_c_dot,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::test_support::{fd, rel, u_of, Lcg};
    use crate::so3::vee;

    #[test]
    fn command_attitude_equals_eulers_formula_and_is_a_rotation() {
        let mut rng = Lcg(7);
        let mut tested = 0;
        while tested < 2000 {
            let u = Vector3::new(rng.next() * 12.0, rng.next() * 12.0, rng.next() * 20.0);
            // Stay off the set L and its neighbourhood, where (21) is ill-conditioned.
            if 1.0 + u.z / u.norm() < 1e-3 {
                continue;
            }
            let r21 = command_attitude(&u).unwrap();
            let r24 = command_attitude_euler_formula(&u).unwrap();
            assert!((r21 - r24).abs().max() < 1e-10, "U = {u:?}");
            assert!((r21.transpose() * r21 - Matrix3::identity()).abs().max() < 1e-12);
            assert!((r21.determinant() - 1.0).abs() < 1e-12);
            assert!((r21 * Vector3::z() - u / u.norm()).norm() < 1e-12);
            tested += 1;
        }
    }

    #[test]
    fn u_in_the_set_l_is_a_typed_error() {
        for u in [
            Vector3::new(0.0, 0.0, -3.0),
            Vector3::zeros(),
            Vector3::new(0.0, 0.0, -1e-300),
        ] {
            assert!(matches!(
                command_attitude(&u),
                Err(HeliError::CommandAttitudeUndefined { .. })
            ));
            assert!(command_attitude_rates(&u, &Vector3::x(), &Vector3::y()).is_err());
        }
        assert!(matches!(
            command_attitude(&Vector3::new(f64::NAN, 0.0, 1.0)),
            Err(HeliError::NonFinite { .. })
        ));
    }

    #[test]
    fn omega_c_and_its_rate_match_finite_differences() {
        let d = 1e-5;
        for &t in &[0.3, 1.7, 4.2, 8.8] {
            let u_dot = fd(u_of, t, d);
            let u_ddot = fd(|s| fd(u_of, s, 1e-4), t, 1e-4);
            let cmd = command_attitude_rates(&u_of(t), &u_dot, &u_ddot).unwrap();
            assert!((cmd.r_c - command_attitude(&u_of(t)).unwrap()).abs().max() < 1e-14);
            let r_c_dot = fd(|s| command_attitude(&u_of(s)).unwrap(), t, d);
            let omega_fd = vee(&(cmd.r_c.transpose() * r_c_dot));
            assert!(rel(cmd.omega_c, omega_fd) < 1e-7, "omega_c at {t}");
            let omega_c_of = |s: f64| {
                let ud = fd(u_of, s, d);
                let udd = fd(|q| fd(u_of, q, 1e-4), s, 1e-4);
                command_attitude_rates(&u_of(s), &ud, &udd).unwrap().omega_c
            };
            assert!(
                rel(cmd.omega_c_dot, fd(omega_c_of, t, 1e-4)) < 1e-5,
                "omega_c_dot at {t}"
            );
        }
    }

    #[test]
    fn closed_form_omega_c_equals_the_matrix_chain_rule() {
        // Reference: Ṙ_c and R̈_c entry by entry from (21), then
        // ω_c = (R_cᵀ Ṙ_c)^∨ and ω̇_c = (R_cᵀ R̈_c)^∨.
        let entries = |u: &Vector3<f64>, ud: &Vector3<f64>, udd: &Vector3<f64>| {
            let n = u.norm();
            let b = u / n;
            let bd = (ud - b * b.dot(ud)) / n;
            let n_dot = b.dot(ud);
            let bdd = (udd - bd * n_dot - b * (bd.dot(ud) + b.dot(udd))) / n - bd * (n_dot / n);
            let s = 1.0 + b.z;
            let (sd, sdd) = (bd.z, bdd.z);
            // q/s and its first two derivatives for q = b_i b_j.
            let quot = |q: f64, qd: f64, qdd: f64| {
                let f = q / s;
                let fd = (qd - f * sd) / s;
                let fdd = (qdd - 2.0 * fd * sd - f * sdd) / s;
                (f, fd, fdd)
            };
            let (yy, yyd, yydd) = quot(
                b.y * b.y,
                2.0 * b.y * bd.y,
                2.0 * (bd.y * bd.y + b.y * bdd.y),
            );
            let (xx, xxd, xxdd) = quot(
                b.x * b.x,
                2.0 * b.x * bd.x,
                2.0 * (bd.x * bd.x + b.x * bdd.x),
            );
            let (xy, xyd, xydd) = quot(
                b.x * b.y,
                bd.x * b.y + b.x * bd.y,
                bdd.x * b.y + 2.0 * bd.x * bd.y + b.x * bdd.y,
            );
            let r = command_attitude_entries(b.z, b.x, b.y, yy, xx, xy);
            let rd = command_attitude_entries(bd.z, bd.x, bd.y, yyd, xxd, xyd);
            let rdd = command_attitude_entries(bdd.z, bdd.x, bdd.y, yydd, xxdd, xydd);
            (vee(&(r.transpose() * rd)), vee(&(r.transpose() * rdd)))
        };
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..200 {
            let u = Vector3::new(3.0 * next(), 3.0 * next(), 9.81 + 5.0 * next());
            let ud = Vector3::new(next(), next(), next()) * 4.0;
            let udd = Vector3::new(next(), next(), next()) * 20.0;
            let cmd = command_attitude_rates(&u, &ud, &udd).unwrap();
            let (w, wd) = entries(&u, &ud, &udd);
            assert!(
                (cmd.omega_c - w).norm() <= 1e-14 * w.norm().max(1.0),
                "{u} {ud}"
            );
            assert!(
                (cmd.omega_c_dot - wd).norm() <= 1e-13 * wd.norm().max(1.0),
                "{u} {ud} {udd}"
            );
            let velocity = command_attitude_velocity(&u, &ud).unwrap();
            assert_eq!(velocity.omega_c, cmd.omega_c);
        }
    }

    #[test]
    fn omega_c_matches_the_appendix_formulas_45_46() {
        let t = 2.3;
        let (u, u_dot) = (u_of(t), fd(u_of, t, 1e-5));
        let cmd = command_attitude_rates(&u, &u_dot, &Vector3::zeros()).unwrap();
        let n = u.norm();
        let b3 = u / n;
        let b3_dot = (Matrix3::identity() - b3 * b3.transpose()) * u_dot / n; // (40)
        let (r1, r2, r3) = (b3.x, b3.y, b3.z);
        let s = 1.0 + r3;
        #[rustfmt::skip]
        let theta = Matrix3::new( // (43)
            -r2 / s, -r1 / s, r1 * r2 / (s * s),
            2.0 * r1 / s, 0.0, 1.0 - r1 * r1 / (s * s),
            0.0, -1.0, 0.0,
        );
        let w45 = cmd.r_c.transpose() * b3_dot; // [ω_cy, -ω_cx, 0]
        let w46 = cmd.r_c.transpose() * theta * b3_dot; // [-ω_cz, 0, ω_cx]
        let expected = Vector3::new(-w45.y, w45.x, -w46.x);
        assert!(rel(cmd.omega_c, expected) < 1e-12);
        assert!(w45.z.abs() < 1e-12 && w46.y.abs() < 1e-12 && (w46.z - expected.x).abs() < 1e-12);
    }
}
