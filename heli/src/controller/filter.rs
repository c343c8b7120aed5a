//! The command filter that gives U̇ and Ü for the command attitude's rates.

use nalgebra::Vector3;

use crate::params::Gains;
use crate::real::Real;

/// Command filter per component: ẋ₁ = x₂, ẋ₂ = -2ζω_n x₂ - ω_n² (x₁ - U).
pub fn command_filter_accel<T: Real>(
    gains: &Gains,
    x1: &Vector3<T>,
    x2: &Vector3<T>,
    u: &Vector3<T>,
) -> Vector3<T> {
    let w = gains.filter_omega;
    x2 * T::lift(-2.0 * gains.filter_zeta * w) - (x1 - u) * T::lift(w * w)
}
