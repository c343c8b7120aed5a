//! The law's inputs and outputs as flat arrays of f64, in the order of the
//! controller's variables (the names the SPEC fixes): what the firmware
//! exchanges with its host each tick. fmu-controller checks its rows
//! against these lists at compile time, so the names and their order are
//! one contract.

use nalgebra::{Matrix3, Vector3};

use super::{ControlOutput, Measurement};
use crate::{Real, RefPoint};

/// How many inputs: the measurement (p, v, R row by row, ω), then the
/// external reference (p_ref, v_ref, a_ref).
pub const INPUTS: usize = 27;
/// The inputs' names, in their order.
pub const INPUT_NAMES: [&str; INPUTS] = [
    "p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "R_11", "R_12", "R_13", "R_21", "R_22", "R_23",
    "R_31", "R_32", "R_33", "omega_x", "omega_y", "omega_z", "p_ref_x", "p_ref_y", "p_ref_z",
    "v_ref_x", "v_ref_y", "v_ref_z", "a_ref_x", "a_ref_y", "a_ref_z",
];

/// How many outputs: the actuators, then the reference in use, the errors,
/// the adaptive estimates and U.
pub const OUTPUTS: usize = 23;
/// The outputs' names, in their order.
pub const OUTPUT_NAMES: [&str; OUTPUTS] = [
    "T_m",
    "T_t",
    "a_s",
    "b_s",
    "p_c_x",
    "p_c_y",
    "p_c_z",
    "p_e_x",
    "p_e_y",
    "p_e_z",
    "e_R_x",
    "e_R_y",
    "e_R_z",
    "e_R_norm",
    "sigma_hat_x",
    "sigma_hat_y",
    "sigma_hat_z",
    "zeta_hat_x",
    "zeta_hat_y",
    "zeta_hat_z",
    "U_x",
    "U_y",
    "U_z",
];

/// The measurement and external reference of `inputs` ([`INPUT_NAMES`]).
pub fn measurement_of(inputs: &[f64; INPUTS]) -> (Measurement, RefPoint) {
    let v = |i: usize| Vector3::new(inputs[i], inputs[i + 1], inputs[i + 2]);
    let r = Matrix3::from_fn(|i, j| inputs[6 + 3 * i + j]);
    let meas = Measurement {
        p: v(0),
        v: v(3),
        r,
        omega: v(15),
    };
    let external = RefPoint {
        p: v(18),
        v: v(21),
        a: v(24),
    };
    (meas, external)
}

/// ‖v‖, whose derivative at v = 0 (undefined, |s| along any direction) is
/// taken as 0: what a central difference gives, and no NaN.
#[inline]
pub fn magnitude<T: Real>(v: &Vector3<T>) -> T {
    if v.norm_squared().value() == 0.0 {
        T::zero()
    } else {
        v.norm()
    }
}

/// The outputs of `out` in [`OUTPUT_NAMES`]' order.
pub fn outputs_of(out: &ControlOutput) -> [f64; OUTPUTS] {
    let e_r_norm = magnitude(&out.e_r);
    let (p_c, p_e, e_r) = (out.reference.p, out.p_e, out.e_r);
    let (s, z, u) = (out.sigma_hat, out.zeta_hat, out.u);
    [
        out.t_m, out.t_t, out.a_s, out.b_s, p_c.x, p_c.y, p_c.z, p_e.x, p_e.y, p_e.z, e_r.x, e_r.y,
        e_r.z, e_r_norm, s.x, s.y, s.z, z.x, z.y, z.z, u.x, u.y, u.z,
    ]
}
