//! Attitude error (25)–(26), virtual control (27), attitude loop (28) and
//! its adaptive law (29).

use nalgebra::{Matrix3, Scalar, Vector3};

use super::command::CommandAttitude;
use crate::error::HeliError;
use crate::params::Gains;
use crate::real::Real;
use crate::so3::{hat, vee};

/// Attitude error (25) and the matrix Ω of (26a).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeError<T: Scalar = f64> {
    /// R_e = R_cᵀ R
    pub r_e: Matrix3<T>,
    /// e_R = (R_e - R_eᵀ)^∨ / (2 sqrt(1 + tr R_e))
    pub e_r: Vector3<T>,
    /// 2 sqrt(1 + tr R_e)
    pub scale: T,
}

impl<T: Real> AttitudeError<T> {
    /// Ω = (tr(R_e) I - R_eᵀ + 2 e_R e_Rᵀ) / (2 sqrt(1 + tr R_e)) of (26a),
    /// computed as ½(q₀ I + e_R^×): e_R is the vector part and q₀ = scale/4
    /// the scalar part of the unit quaternion of R_e, for which the two are
    /// equal. Only the outputs need it (the state derivatives do not).
    pub fn omega(&self) -> Matrix3<T> {
        quaternion_rate_matrix(self.scale / 4.0, &self.e_r)
    }
}

/// tr(R_e) within this of -1 is the singularity R = -R_c.
const TRACE_MARGIN: f64 = 1e-12;

/// Attitude error (25); R = -R_c (tr R_e = -1, ‖e_R‖ = 1) is an error.
#[inline(always)]
pub fn attitude_error<T: Real>(
    r_c: &Matrix3<T>,
    r: &Matrix3<T>,
) -> Result<AttitudeError<T>, HeliError> {
    let r_e = r_c.tr_mul(r);
    let trace = r_e.trace();
    if !trace.value().is_finite() {
        return Err(HeliError::NonFinite { what: "R" });
    }
    if 1.0 + trace.value() <= TRACE_MARGIN {
        return Err(HeliError::AttitudeErrorSingular {
            trace: trace.value(),
        });
    }
    let scale = (T::one() + trace).sqrt() * 2.0;
    let e_r = vee(&r_e) * (T::lift(2.0) / scale);
    Ok(AttitudeError { r_e, e_r, scale })
}

/// ω_e = ω - R_eᵀ ω_c.
pub fn angular_velocity_error<T: Real>(
    err: &AttitudeError<T>,
    omega: &Vector3<T>,
    omega_c: &Vector3<T>,
) -> Vector3<T> {
    omega - err.r_e.tr_mul(omega_c)
}

/// ė_R = Ω ω_e (26a).
pub fn attitude_error_rate<T: Real>(err: &AttitudeError<T>, omega_e: &Vector3<T>) -> Vector3<T> {
    err.omega() * omega_e
}

/// ½(q₀ I + q^×): Ω of (26a) in terms of the unit quaternion (q₀, q) of R_e.
fn quaternion_rate_matrix<T: Real>(q0: T, q: &Vector3<T>) -> Matrix3<T> {
    (Matrix3::identity() * q0 + hat(q)) * T::lift(0.5)
}

/// Ω̇ along Ṙ_e = R_e ω_e^×: Ω̇ = ½(q̇₀ I + ė_R^×) with ė_R = Ω ω_e and the
/// quaternion kinematics q̇₀ = -½ e_R·ω_e.
pub fn omega_matrix_rate<T: Real>(err: &AttitudeError<T>, omega_e: &Vector3<T>) -> Matrix3<T> {
    let e_dot = attitude_error_rate(err, omega_e);
    let q0_dot = err.e_r.dot(omega_e) * -0.5;
    quaternion_rate_matrix(q0_dot, &e_dot)
}

/// Ω⁻¹ in closed form. e_R is the vector part q of the unit quaternion of R_e
/// and q₀ = √(1 + tr R_e)/2 = scale/4 its scalar part, so (26a) is
/// Ω = ½(q₀ I + q^×) and, with q₀² + ‖q‖² = 1,
/// Ω⁻¹ = 2 (q₀² I + q qᵀ - q₀ q^×)/q₀. q₀ > 0 since `attitude_error` rejects
/// tr R_e ≈ -1, so no 3×3 inversion (and no failure) is needed.
pub fn omega_inverse<T: Real>(err: &AttitudeError<T>) -> Matrix3<T> {
    let q0 = err.scale / 4.0;
    let q = &err.e_r;
    (Matrix3::identity() * (q0 * q0) + q * q.transpose() - hat(q) * q0) * (T::lift(2.0) / q0)
}

/// Ω⁻¹ e_R = 2 e_R / q₀ (q^× q = 0 in the closed form of [`omega_inverse`]).
fn omega_inverse_e_r<T: Real>(err: &AttitudeError<T>) -> Vector3<T> {
    err.e_r * (T::lift(8.0) / err.scale)
}

/// Virtual control (27): α_R = -k_R Ω⁻¹ e_R.
pub fn virtual_control<T: Real>(k_r: f64, err: &AttitudeError<T>) -> Vector3<T> {
    omega_inverse_e_r(err) * T::lift(-k_r)
}

/// α̇_R analytically: -k_R (-Ω⁻¹ Ω̇ Ω⁻¹ e_R + ω_e), using Ω⁻¹ ė_R = ω_e.
#[inline(always)]
pub fn virtual_control_rate<T: Real>(
    k_r: f64,
    err: &AttitudeError<T>,
    omega_e: &Vector3<T>,
) -> Vector3<T> {
    let omega_dot = omega_matrix_rate(err, omega_e);
    let w = omega_dot * omega_inverse_e_r(err);
    (-(omega_inverse(err) * w) + omega_e) * T::lift(-k_r)
}

/// Inputs of the attitude loop (28).
pub struct AttitudeLoopInput<'a, T: Scalar = f64> {
    pub gains: &'a Gains,
    pub j: &'a Vector3<f64>,
    pub omega: &'a Vector3<T>,
    pub err: &'a AttitudeError<T>,
    pub cmd: &'a CommandAttitude<T>,
    pub omega_e: &'a Vector3<T>,
    pub omega_tilde: &'a Vector3<T>,
    /// Tanh(ω̃/ε_τ)
    pub tanh_omega_tilde: &'a Vector3<T>,
    pub alpha_r_dot: &'a Vector3<T>,
    pub zeta_hat: &'a Vector3<T>,
}

/// Attitude loop control (28).
#[inline(always)]
pub fn attitude_loop<T: Real>(a: &AttitudeLoopInput<'_, T>) -> Vector3<T> {
    let j_t = a.j.map(T::lift);
    let j = |x: Vector3<T>| j_t.component_mul(&x);
    let r_e_t = a.err.r_e.transpose();
    let e_r = &a.err.e_r;
    let barrier = a.err.omega().transpose() * e_r * (T::one() / (T::one() - e_r.norm_squared()));
    let robust = a.tanh_omega_tilde.component_mul(a.zeta_hat);
    a.omega_tilde * T::lift(-a.gains.k_omega) + a.omega.cross(&j(*a.omega))
        - j(a.omega_e.cross(&(r_e_t * a.cmd.omega_c)))
        + j(r_e_t * a.cmd.omega_c_dot)
        + j(*a.alpha_r_dot)
        - barrier
        - robust
}

/// Tanh(ω̃/ε_τ) of (28) and (29).
#[inline(always)]
pub fn tanh_omega_tilde<T: Real>(gains: &Gains, omega_tilde: &Vector3<T>) -> Vector3<T> {
    (omega_tilde * T::lift(1.0 / gains.eps_tau)).map(T::tanh_of)
}

/// Adaptive law (29): ς̂̇_i = γ_τ1 [tanh(ω̃_i/ε_τ) ω̃_i - γ_τ2 ς̂_i], with
/// `tanh_omega_tilde` = Tanh(ω̃/ε_τ).
pub fn zeta_hat_rate<T: Real>(
    gains: &Gains,
    omega_tilde: &Vector3<T>,
    tanh_omega_tilde: &Vector3<T>,
    zeta_hat: &Vector3<T>,
) -> Vector3<T> {
    let tanh_term = tanh_omega_tilde.component_mul(omega_tilde);
    (tanh_term - zeta_hat * T::lift(gains.gamma_tau2)) * T::lift(gains.gamma_tau1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::command::command_attitude_rates;
    use crate::controller::test_support::{fd, r_of, rel, u_of, Lcg};
    use crate::so3::rotation_from_euler_zyx;

    #[test]
    fn attitude_error_rates_match_finite_differences() {
        let k_r = 8.0;
        let d = 1e-5;
        let omega_of = |t: f64| vee(&(r_of(t).transpose() * fd(r_of, t, 1e-6)));
        let cmd_of = |t: f64| {
            let ud = fd(u_of, t, 1e-5);
            let udd = fd(|q| fd(u_of, q, 1e-4), t, 1e-4);
            command_attitude_rates(&u_of(t), &ud, &udd).unwrap()
        };
        let err_of = |t: f64| attitude_error(&cmd_of(t).r_c, &r_of(t)).unwrap();
        let alpha_of = |t: f64| {
            let e = err_of(t);
            // (27) with a numerical inverse: checks the closed forms too.
            -k_r * e.omega().try_inverse().unwrap() * e.e_r
        };
        for &t in &[0.5, 2.0, 6.0] {
            let err = err_of(t);
            assert!(
                err.e_r.norm() > 0.05,
                "the test needs a real attitude error"
            );
            let omega_e = angular_velocity_error(&err, &omega_of(t), &cmd_of(t).omega_c);
            let e_dot = attitude_error_rate(&err, &omega_e);
            assert!(
                rel(e_dot, fd(|s| err_of(s).e_r, t, d)) < 1e-6,
                "e_R dot at {t}"
            );
            let alpha_dot = virtual_control_rate(k_r, &err, &omega_e);
            assert!(
                rel(alpha_dot, fd(alpha_of, t, d)) < 1e-6,
                "alpha_R dot at {t}"
            );
        }
    }

    /// Attitude errors of 2000 random pairs (R_c, R), those with
    /// 2 sqrt(1 + tr R_e) >= `min_scale` (away from R = -R_c, where (26a) and
    /// Ω⁻¹ lose digits).
    fn random_attitude_errors(seed: u64, min_scale: f64) -> Vec<AttitudeError> {
        let mut rng = Lcg(seed);
        let mut rotation =
            || rotation_from_euler_zyx(rng.next() * 3.0, rng.next() * 1.5, rng.next() * 3.0);
        (0..2000)
            .filter_map(|_| attitude_error(&rotation(), &rotation()).ok())
            .filter(|err| err.scale >= min_scale)
            .collect()
    }

    #[test]
    fn omega_equals_the_papers_formula() {
        for err in random_attitude_errors(5, 0.5) {
            let tr = err.r_e.trace();
            let e = err.e_r;
            let paper = (tr * Matrix3::identity() - err.r_e.transpose() + 2.0 * e * e.transpose())
                / (2.0 * (1.0 + tr).sqrt());
            // Both are exact for a rotation; the rounding of 1 + tr R_e grows as 1/scale².
            let tolerance = 1e-14 / (err.scale * err.scale);
            assert!(
                (err.omega() - paper).norm() < tolerance,
                "{} vs {paper}",
                err.omega()
            );
        }
    }

    #[test]
    fn closed_form_omega_inverse_equals_the_numerical_inverse() {
        for err in random_attitude_errors(11, 1.0) {
            let numeric = err.omega().try_inverse().unwrap();
            let closed = omega_inverse(&err);
            assert!(
                (closed - numeric).norm() <= 1e-12 * numeric.norm(),
                "{closed} vs {numeric}"
            );
            let alpha = virtual_control(3.0, &err);
            let expect = -3.0 * numeric * err.e_r;
            assert!((alpha - expect).norm() <= 1e-12 * (1.0 + expect.norm()));
        }
    }

    #[test]
    fn attitude_error_is_bounded_and_singular_only_at_minus_r_c() {
        let r_c = rotation_from_euler_zyx(0.2, 0.1, -0.3);
        let e = attitude_error(&r_c, &r_c).unwrap();
        assert!(e.e_r.norm() < 1e-15);
        // A rotation by θ about any axis gives ‖e_R‖ = sin(θ/2).
        let r = r_c * rotation_from_euler_zyx(0.0, 0.0, 2.5);
        assert!((attitude_error(&r_c, &r).unwrap().e_r.norm() - (1.25f64).sin()).abs() < 1e-12);
        let flipped = r_c * rotation_from_euler_zyx(std::f64::consts::PI, 0.0, 0.0);
        assert!(matches!(
            attitude_error(&r_c, &flipped),
            Err(HeliError::AttitudeErrorSingular { .. })
        ));
    }
}
