//! Typed errors of the core: never a NaN where a value is undefined.

use core::fmt;

use crate::integrator::StepTooLong;

#[derive(Clone, Debug, PartialEq)]
pub enum HeliError {
    /// A parameter out of its range (e.g. m <= 0).
    InvalidParameter {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// U lies in (or numerically on) the set L of Lemma 3, where the command
    /// attitude (21) is undefined.
    CommandAttitudeUndefined { u: [f64; 3] },
    /// tr(R_e) = -1 (‖e_R‖ >= 1): e_R (25) and the barrier in (28) are
    /// undefined.
    AttitudeErrorSingular { trace: f64 },
    /// τ_A of (38) is singular at the current T_m.
    AllocationSingular { det: f64 },
    /// A state or input that is not finite.
    NonFinite { what: &'static str },
    /// One step of `h` would need more than `max_substeps` RK4 substeps of at
    /// most `solver_step`.
    StepTooLong {
        h: f64,
        solver_step: f64,
        max_substeps: f64,
    },
    /// The measured attitude R is not a rotation: max |RᵀR - I| =
    /// `deviation` above `tolerance` (e.g. a master that feeds zeros).
    NotARotation { deviation: f64, tolerance: f64 },
    /// The measured attitude R has det R <= 0: a reflection (or singular),
    /// near no rotation.
    NotProper { determinant: f64 },
}

impl HeliError {
    pub fn invalid(name: &'static str, value: f64, reason: &'static str) -> Self {
        HeliError::InvalidParameter {
            name,
            value,
            reason,
        }
    }
}

impl fmt::Display for HeliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HeliError::InvalidParameter {
                name,
                value,
                reason,
            } => write!(f, "parameter {name} = {value} is invalid: {reason}"),
            HeliError::CommandAttitudeUndefined { u } => write!(
                f,
                "command attitude undefined: U = [{}, {}, {}] is in the set L of Lemma 3 \
                 (U = [0, 0, U_z] with U_z <= 0)",
                u[0], u[1], u[2]
            ),
            HeliError::AttitudeErrorSingular { trace } => write!(
                f,
                "attitude error singular: tr(R_e) = {trace} (R = -R_c, ||e_R|| >= 1)"
            ),
            HeliError::AllocationSingular { det } => {
                write!(f, "allocation (38) impossible: det(tau_A) = {det}")
            }
            HeliError::NonFinite { what } => write!(f, "{what} is not finite"),
            HeliError::StepTooLong {
                h,
                solver_step,
                max_substeps,
            } => write!(
                f,
                "a step of {h} s needs more than {max_substeps:e} RK4 substeps of at most solver_step = {solver_step} s: \
                 use shorter communication steps or a larger solver_step"
            ),
            HeliError::NotARotation {
                deviation,
                tolerance,
            } => write!(
                f,
                "the measured R is not a rotation: max |R^T R - I| = {deviation} > {tolerance:e}"
            ),
            HeliError::NotProper { determinant } => write!(
                f,
                "the measured R is not a rotation: det R = {determinant} (a reflection or singular)"
            ),
        }
    }
}

impl core::error::Error for HeliError {}

impl From<StepTooLong> for HeliError {
    fn from(e: StepTooLong) -> Self {
        HeliError::StepTooLong {
            h: e.h,
            solver_step: e.solver_step,
            max_substeps: e.max_substeps,
        }
    }
}
