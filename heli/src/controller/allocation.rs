//! Allocation (38): the rotor inputs that give the commanded torque.

use nalgebra::{Matrix3, Vector3};

use crate::error::HeliError;
use crate::float;
use crate::params::Rotor;
use crate::real::Real;

/// τ_A and τ_B of (9) at thrust T_m.
pub fn torque_matrices<T: Real>(rotor: &Rotor, t_m: T) -> (Matrix3<T>, Vector3<T>) {
    let tau_m = rotor.tau_m(t_m);
    let c = T::lift;
    let tau_a = Matrix3::new(
        c(rotor.h_t),
        tau_m,
        t_m * rotor.h_m + rotor.l_b,
        T::zero(),
        t_m * rotor.h_m + rotor.m_a,
        -tau_m,
        c(-rotor.l_t),
        T::zero(),
        -t_m * rotor.l_m,
    );
    let tau_b = Vector3::new(T::zero(), t_m * rotor.l_m, tau_m);
    (tau_a, tau_b)
}

/// Allocation (38): M = [T_t, a_s, b_s] = τ_A⁻¹ (τ_c - τ_B).
#[inline(always)]
pub fn allocate<T: Real>(
    rotor: &Rotor,
    t_m: T,
    tau_c: &Vector3<T>,
) -> Result<Vector3<T>, HeliError> {
    let (tau_a, tau_b) = torque_matrices(rotor, t_m);
    let det = tau_a.determinant().value();
    let scale = float::powi(tau_a.map(T::value).abs().max(), 3);
    let well_conditioned = det.abs() > 1e-12 * scale; // false for NaN too
    if !well_conditioned {
        return Err(HeliError::AllocationSingular { det });
    }
    let m = tau_a
        .try_inverse()
        .ok_or(HeliError::AllocationSingular { det })?
        * (tau_c - tau_b);
    if m.iter().all(|x| x.value().is_finite()) {
        Ok(m)
    } else {
        Err(HeliError::NonFinite { what: "allocation" })
    }
}
