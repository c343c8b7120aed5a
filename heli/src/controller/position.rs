//! Position loop (14), its adaptive law (15) with the projection, and the
//! main-rotor thrust (20).

use nalgebra::{Scalar, Vector3};

use crate::params::Gains;
use crate::real::Real;
use crate::trajectory::RefPoint;

/// Result of the position loop (14).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionLoop<T: Scalar = f64> {
    /// p_e = p - p_c
    pub p_e: Vector3<T>,
    /// v_e = v - ṗ_c
    pub v_e: Vector3<T>,
    /// ϑ_f = α_p l_p tanh(k_p p_e + l_p v_e) + β_p l_p tanh(l_p v_e) + k_p v_e
    pub vartheta_f: Vector3<T>,
    /// Tanh(ϑ_f / ε_f), shared by (14) and (15)
    pub tanh_vartheta_f: Vector3<T>,
    /// U = (T_m / m) R e3
    pub u: Vector3<T>,
}

/// The part of the position loop (14) that does not depend on σ̂: a function
/// of the reference and the measured p, v only, so the two mid stages of an
/// RK4 step (same time, same held measurement) share it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionTracking<T: Scalar = f64> {
    pub p_e: Vector3<T>,
    pub v_e: Vector3<T>,
    pub vartheta_f: Vector3<T>,
    /// Tanh(ϑ_f / ε_f)
    pub tanh_vartheta_f: Vector3<T>,
    /// g e3 + p̈_c - α_p μ1 - β_p μ2: U before the robust term
    pub u_nominal: Vector3<T>,
}

/// The σ̂-free terms of (14).
#[inline(always)]
pub fn position_tracking<T: Real>(
    gains: &Gains,
    g: f64,
    reference: &RefPoint<T>,
    p: &Vector3<T>,
    v: &Vector3<T>,
) -> PositionTracking<T> {
    let p_e = p - reference.p;
    let v_e = v - reference.v;
    let mu1 = (p_e * T::lift(gains.k_p) + v_e * T::lift(gains.l_p)).map(T::tanh_of);
    let mu2 = (v_e * T::lift(gains.l_p)).map(T::tanh_of);
    let vartheta_f = mu1 * T::lift(gains.alpha_p * gains.l_p)
        + mu2 * T::lift(gains.beta_p * gains.l_p)
        + v_e * T::lift(gains.k_p);
    let tanh_vartheta_f = (vartheta_f * T::lift(1.0 / gains.eps_f)).map(T::tanh_of);
    let u_nominal = Vector3::z() * T::lift(g) + reference.a
        - mu1 * T::lift(gains.alpha_p)
        - mu2 * T::lift(gains.beta_p);
    PositionTracking {
        p_e,
        v_e,
        vartheta_f,
        tanh_vartheta_f,
        u_nominal,
    }
}

impl<T: Real> PositionTracking<T> {
    /// (14) with the robust term Tanh(ϑ_f/ε_f) σ̂.
    pub fn with_sigma_hat(&self, sigma_hat: &Vector3<T>) -> PositionLoop<T> {
        let robust = self.tanh_vartheta_f.component_mul(sigma_hat);
        PositionLoop {
            p_e: self.p_e,
            v_e: self.v_e,
            vartheta_f: self.vartheta_f,
            tanh_vartheta_f: self.tanh_vartheta_f,
            u: self.u_nominal - robust,
        }
    }
}

/// Position loop control (14).
pub fn position_loop<T: Real>(
    gains: &Gains,
    g: f64,
    reference: &RefPoint<T>,
    p: &Vector3<T>,
    v: &Vector3<T>,
    sigma_hat: &Vector3<T>,
) -> PositionLoop<T> {
    position_tracking(gains, g, reference, p, v).with_sigma_hat(sigma_hat)
}

/// Adaptive law (15) with its projection: σ̂_i is frozen on |σ̂_i| = κ_fi
/// unless it moves inward; `tanh_vartheta_f` = Tanh(ϑ_f/ε_f) of (14).
pub fn sigma_hat_rate<T: Real>(
    gains: &Gains,
    vartheta_f: &Vector3<T>,
    tanh_vartheta_f: &Vector3<T>,
    sigma_hat: &Vector3<T>,
) -> Vector3<T> {
    Vector3::from_fn(|i, _| {
        let rate = tanh_vartheta_f[i] * gains.gamma_f * vartheta_f[i];
        let at_bound = sigma_hat[i].value().abs() >= gains.kappa_f[i];
        if at_bound && rate.value() * sigma_hat[i].value() > 0.0 {
            T::zero()
        } else {
            rate
        }
    })
}

/// Main-rotor thrust (20): T_m = m ‖U‖.
pub fn main_rotor_thrust<T: Real>(m: f64, u: &Vector3<T>) -> T {
    u.norm() * m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigma_hat_projection_freezes_at_the_bound() {
        let gains = Gains::default();
        let theta = Vector3::new(1.0, -1.0, 0.5);
        let at_bound = Vector3::new(2.0, -2.0, 1.0);
        let tanh_theta = (theta / gains.eps_f).map(crate::tanh::tanh);
        let rate = sigma_hat_rate(&gains, &theta, &tanh_theta, &at_bound);
        assert_eq!(rate.x, 0.0);
        // tanh(x) x >= 0: the law only grows σ̂; at -κ it may move inward.
        assert!(rate.y > 0.0);
        assert!(rate.z > 0.0);
    }
}
