//! The adaptive hierarchical tracking controller of Section 3: position loop
//! (14)–(15), thrust (20), command attitude (21), command filter, attitude
//! error (25)–(26), virtual control (27), attitude loop (28)–(29) and
//! allocation (38).
//!
//! One file per step of the law: `position` (14), (15), (20); `command` (21),
//! (24) and the rates of Appendix (39)–(48); `filter`, the command filter;
//! `attitude` (25)–(29); `allocation` (38). This file holds the controller's
//! states and the RK4 staging that strings the steps together.
//!
//! The steps of the law on the chain from the measurement to the outputs and
//! within the RK4 stages are `#[inline(always)]`, and so are the position
//! terms with the reference they read: called out of line, each would return
//! its matrices and vectors through memory for the next to read back at
//! once, before the stores have landed (a store-forwarding stall). Steps
//! that gain nothing inlined stay calls.

mod allocation;
mod attitude;
mod command;
mod filter;
mod position;
pub mod signals;
mod stepping;
#[cfg(test)]
mod test_support;

use nalgebra::{Matrix3, SVector, Scalar, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::HeliError;
use crate::integrator::{self, time_eps, Finite};
use crate::params::{ControllerParams, ReferenceKind};
#[cfg(feature = "std")]
use crate::real::Dual64;
use crate::real::Real;
use crate::so3;
use crate::trajectory::{self, RefPoint, ReferenceMemo, LIFT_END};
use stepping::{usable, ControllerStepper, VaryingStepper};

pub use allocation::{allocate, torque_matrices};
pub use attitude::{
    angular_velocity_error, attitude_error, attitude_error_rate, attitude_loop, omega_inverse,
    omega_matrix_rate, tanh_omega_tilde, virtual_control, virtual_control_rate, zeta_hat_rate,
    AttitudeError, AttitudeLoopInput,
};
pub use command::{
    command_attitude, command_attitude_euler_formula, command_attitude_rates,
    command_attitude_velocity, CommandAttitude,
};
pub use filter::command_filter_accel;
pub use position::{
    main_rotor_thrust, position_loop, position_tracking, sigma_hat_rate, PositionLoop,
    PositionTracking,
};

/// The measured plant state the controller feeds back.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measurement<T: Scalar = f64> {
    pub p: Vector3<T>,
    pub v: Vector3<T>,
    pub r: Matrix3<T>,
    pub omega: Vector3<T>,
}

#[cfg(feature = "std")]
impl Measurement {
    /// This measurement moving along `direction`: each entry the dual number
    /// (value, rate).
    pub fn along(&self, direction: &Measurement) -> Measurement<Dual64> {
        Measurement {
            p: self.p.zip_map(&direction.p, Dual64::new),
            v: self.v.zip_map(&direction.v, Dual64::new),
            r: self.r.zip_map(&direction.r, Dual64::new),
            omega: self.omega.zip_map(&direction.omega, Dual64::new),
        }
    }
}

impl Default for Measurement {
    /// At rest at the origin, level (the controller's input starts).
    #[inline]
    fn default() -> Self {
        Measurement {
            p: Vector3::zeros(),
            v: Vector3::zeros(),
            r: Matrix3::identity(),
            omega: Vector3::zeros(),
        }
    }
}

/// Number of internal continuous states: σ̂, ς̂, x₁, x₂.
pub const CONTROLLER_STATES: usize = 12;
pub type ControllerVector = SVector<f64, CONTROLLER_STATES>;

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerState<T: Scalar = f64> {
    pub sigma_hat: Vector3<T>,
    pub zeta_hat: Vector3<T>,
    /// command filter position (≈ U)
    pub x1: Vector3<T>,
    /// command filter rate (≈ U̇)
    pub x2: Vector3<T>,
}

integrator::fieldwise_state!(ControllerState {
    sigma_hat,
    zeta_hat,
    x1,
    x2
});

impl ControllerState {
    pub fn to_vector(&self) -> ControllerVector {
        let mut x = ControllerVector::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&self.sigma_hat);
        x.fixed_rows_mut::<3>(3).copy_from(&self.zeta_hat);
        x.fixed_rows_mut::<3>(6).copy_from(&self.x1);
        x.fixed_rows_mut::<3>(9).copy_from(&self.x2);
        x
    }

    pub fn from_vector(x: &ControllerVector) -> Self {
        ControllerState {
            sigma_hat: x.fixed_rows::<3>(0).into_owned(),
            zeta_hat: x.fixed_rows::<3>(3).into_owned(),
            x1: x.fixed_rows::<3>(6).into_owned(),
            x2: x.fixed_rows::<3>(9).into_owned(),
        }
    }

    /// This state moving along `direction`: each entry the dual number
    /// (value, rate).
    #[cfg(feature = "std")]
    pub fn along(&self, direction: &ControllerState) -> ControllerState<Dual64> {
        ControllerState {
            sigma_hat: self.sigma_hat.zip_map(&direction.sigma_hat, Dual64::new),
            zeta_hat: self.zeta_hat.zip_map(&direction.zeta_hat, Dual64::new),
            x1: self.x1.zip_map(&direction.x1, Dual64::new),
            x2: self.x2.zip_map(&direction.x2, Dual64::new),
        }
    }
}

/// Everything the controller computes at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlOutput<T: Scalar = f64> {
    pub t_m: T,
    pub t_t: T,
    pub a_s: T,
    pub b_s: T,
    /// the reference in use
    pub reference: RefPoint<T>,
    pub p_e: Vector3<T>,
    pub e_r: Vector3<T>,
    pub u: Vector3<T>,
    pub sigma_hat: Vector3<T>,
    pub zeta_hat: Vector3<T>,
    pub tau_c: Vector3<T>,
    pub omega_c: Vector3<T>,
    /// time derivative of the internal state
    pub state_rate: ControllerState<T>,
    /// max |RᵀR - I| of the measured R when the law projected it onto the
    /// nearest rotation; 0 when it was a rotation to round-off, used as is
    pub projected_defect: f64,
}

impl ControlOutput {
    /// The state rate a step from this instant may take as its first RK4
    /// stage ([`Controller::do_step_from`]): only the law's own, of a
    /// measured R used as it is; a projected R is not the one the step
    /// integrates with.
    #[inline]
    pub fn first_stage(&self) -> Option<&ControllerState> {
        (self.projected_defect == 0.0).then_some(&self.state_rate)
    }
}

/// What the state derivatives need: everything up to ω̃.
struct Kinematics<T: Scalar> {
    reference: RefPoint<T>,
    pos: PositionLoop<T>,
    x1: Vector3<T>,
    x2: Vector3<T>,
    x2_dot: Vector3<T>,
    cmd: CommandAttitude<T>,
    err: AttitudeError<T>,
    omega_e: Vector3<T>,
    omega_tilde: Vector3<T>,
    tanh_omega_tilde: Vector3<T>,
    rate: ControllerState<T>,
}

/// Up to this max |RᵀR - I| a measured R is a rotation to round-off and is
/// used as it is.
pub const ROTATION_ROUND_OFF: f64 = 1e-12;

/// The largest max |RᵀR - I| of a measured attitude the law accepts; up to
/// it R is projected onto the nearest rotation (which moves it by about half
/// the defect). A measurement from a solver at loose tolerances, an
/// estimator or single precision is well inside it; zeros, a scaled matrix
/// or one of the wrong frame are not. The law's closed forms (Ω, Ω⁻¹) hold
/// for rotations only.
pub const ROTATION_TOLERANCE: f64 = 0.1;

/// Whether the measured R is a rotation to round-off (used as it is).
#[inline(always)]
fn is_rotation(r: &Matrix3<f64>) -> bool {
    // RᵀR is symmetric: its six distinct entries (column dot products)
    // against I, tested side by side rather than through a chain of max;
    // and det R > 0, not a reflection.
    let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
    let d = [
        c0.dot(&c0) - 1.0,
        c1.dot(&c1) - 1.0,
        c2.dot(&c2) - 1.0,
        c0.dot(&c1),
        c0.dot(&c2),
        c1.dot(&c2),
    ];
    let proper = c0.cross(&c1).dot(&c2) > 0.0;
    d.iter()
        .fold(proper, |ok, x| ok & (x.abs() <= ROTATION_ROUND_OFF))
}

/// `meas` with R projected onto the nearest rotation, and the defect max
/// |RᵀR - I| of the R given; an error if R is near no rotation (out of line:
/// rare in a run).
#[cold]
#[inline(never)]
fn projected(meas: &Measurement) -> Result<(Measurement, f64), HeliError> {
    let r = &meas.r;
    if !r.iter().all(|x| x.is_finite()) {
        return Err(HeliError::NonFinite { what: "R" });
    }
    let deviation = so3::orthonormality_error(r);
    if deviation > ROTATION_TOLERANCE {
        return Err(HeliError::NotARotation {
            deviation,
            tolerance: ROTATION_TOLERANCE,
        });
    }
    let Some(r) = so3::nearest_rotation(r) else {
        return Err(HeliError::NotProper {
            determinant: r.determinant(),
        });
    };
    Ok((Measurement { r, ..*meas }, deviation))
}

/// The controller: parameters, internal state and its discrete states.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    pub params: ControllerParams,
    pub state: ControllerState,
    /// the paper's reference has switched from the lift to the figure-eight
    pub figure_eight: bool,
    /// Until the first step the filter sits at rest on the current U
    /// (x₁(0) = U(0), x₂(0) = 0 with U(0) from the inputs at the start time).
    pub filter_armed: bool,
    /// The paper's reference where the last step ended, for the outputs at
    /// that time.
    #[serde(skip)]
    end_reference: ReferenceMemo,
}

impl Controller {
    pub fn new(params: ControllerParams, t0: f64) -> Result<Self, HeliError> {
        params.validate()?;
        let mut c = Controller {
            params,
            state: ControllerState::default(),
            figure_eight: false,
            filter_armed: false,
            end_reference: ReferenceMemo::default(),
        };
        c.handle_events(t0);
        Ok(c)
    }

    /// The reference in use at `t`; `external` is used for reference 0.
    #[inline(always)]
    pub fn reference_at<T: Real>(&self, t: T, external: &RefPoint<T>) -> RefPoint<T> {
        match self.params.reference {
            ReferenceKind::External => *external,
            ReferenceKind::PaperFigureEight => trajectory::paper_reference(t, self.figure_eight),
            ReferenceKind::Hover => trajectory::hover_reference(self.params.p_hover),
        }
    }

    /// [`Controller::reference_at`] in `f64`: the paper's from the memo when
    /// it holds the point of this time and branch.
    #[inline(always)]
    fn reference(&self, t: f64, external: &RefPoint) -> RefPoint {
        let memo = match self.params.reference {
            ReferenceKind::PaperFigureEight => self.end_reference.get(t, self.figure_eight),
            _ => None,
        };
        memo.unwrap_or_else(|| self.reference_at(t, external))
    }

    /// Keep the paper's reference at `t` in the memo (a step's end).
    #[inline(always)]
    fn remember_reference(&mut self, t: f64) {
        if self.params.reference == ReferenceKind::PaperFigureEight
            && self.end_reference.get(t, self.figure_eight).is_none()
        {
            self.end_reference = ReferenceMemo::of(t, self.figure_eight);
        }
    }

    /// The internal state as the law sees it: before the filter is armed,
    /// x₁ = U, x₂ = 0.
    pub fn effective_state(
        &self,
        t: f64,
        meas: &Measurement,
        external: &RefPoint,
    ) -> ControllerState {
        let mut s = self.state;
        if !self.filter_armed {
            let reference = self.reference_at(t, external);
            let pos = position_loop(
                &self.params.gains,
                self.params.body.g,
                &reference,
                &meas.p,
                &meas.v,
                &s.sigma_hat,
            );
            s.x1 = pos.u;
            s.x2 = Vector3::zeros();
        }
        s
    }

    /// This controller as a step from `t` runs it: its filter armed, where
    /// it sits ([`Controller::effective_state`]).
    pub fn armed(&self, t: f64, meas: &Measurement, external: &RefPoint) -> Controller {
        let mut c = self.clone();
        c.arm(t, meas, external);
        c
    }

    /// The command filter armed where it sits, if it is not yet: on U of
    /// the measurement at `t`, at rest ([`Controller::effective_state`]).
    #[inline(always)]
    fn arm(&mut self, t: f64, meas: &Measurement, external: &RefPoint) {
        if !self.filter_armed {
            self.state = self.effective_state(t, meas, external);
            self.filter_armed = true;
        }
    }

    #[inline(always)]
    fn kinematics<T: Real>(
        &self,
        reference: RefPoint<T>,
        x: &ControllerState<T>,
        meas: &Measurement<T>,
    ) -> Result<Kinematics<T>, HeliError> {
        let tracking = self.tracking(&reference, meas);
        self.kinematics_at(reference, &tracking, x, meas, true)
    }

    #[inline(always)]
    fn tracking<T: Real>(
        &self,
        reference: &RefPoint<T>,
        meas: &Measurement<T>,
    ) -> PositionTracking<T> {
        position_tracking(
            &self.params.gains,
            self.params.body.g,
            reference,
            &meas.p,
            &meas.v,
        )
    }

    /// The state rates of an RK4 stage (no ω̇_c, no reference in the result).
    #[inline(always)]
    fn state_rate_at<T: Real>(
        &self,
        tracking: &PositionTracking<T>,
        x: &ControllerState<T>,
        meas: &Measurement<T>,
    ) -> Result<ControllerState<T>, HeliError> {
        let unused = RefPoint {
            p: Vector3::zeros(),
            v: Vector3::zeros(),
            a: Vector3::zeros(),
        };
        Ok(self.kinematics_at(unused, tracking, x, meas, false)?.rate)
    }

    /// Everything up to ω̃ and the state rates; ω̇_c only if `with_omega_c_dot`
    /// (the outputs need it, the state derivatives do not).
    #[inline(always)]
    fn kinematics_at<T: Real>(
        &self,
        reference: RefPoint<T>,
        tracking: &PositionTracking<T>,
        x: &ControllerState<T>,
        meas: &Measurement<T>,
        with_omega_c_dot: bool,
    ) -> Result<Kinematics<T>, HeliError> {
        let gains = &self.params.gains;
        let pos = tracking.with_sigma_hat(&x.sigma_hat);
        let (x1, x2) = if self.filter_armed {
            (x.x1, x.x2)
        } else {
            (pos.u, Vector3::zeros())
        };
        let x2_dot = command_filter_accel(gains, &x1, &x2, &pos.u);
        let cmd = if with_omega_c_dot {
            command_attitude_rates(&x1, &x2, &x2_dot)?
        } else {
            command_attitude_velocity(&x1, &x2)?
        };
        let err = attitude_error(&cmd.r_c, &meas.r)?;
        let omega_e = angular_velocity_error(&err, &meas.omega, &cmd.omega_c);
        let alpha_r = virtual_control(gains.k_r, &err);
        let omega_tilde = omega_e - alpha_r;
        let tanh_omega_tilde = tanh_omega_tilde(gains, &omega_tilde);
        let rate = ControllerState {
            sigma_hat: sigma_hat_rate(gains, &pos.vartheta_f, &pos.tanh_vartheta_f, &x.sigma_hat),
            zeta_hat: zeta_hat_rate(gains, &omega_tilde, &tanh_omega_tilde, &x.zeta_hat),
            x1: x2,
            x2: x2_dot,
        };
        Ok(Kinematics {
            reference,
            pos,
            x1,
            x2,
            x2_dot,
            cmd,
            err,
            omega_e,
            omega_tilde,
            tanh_omega_tilde,
            rate,
        })
    }

    /// Time derivative of the internal state `x` at `t`.
    pub fn state_rate(
        &self,
        t: f64,
        x: &ControllerState,
        meas: &Measurement,
        external: &RefPoint,
    ) -> Result<ControllerState, HeliError> {
        if !is_rotation(&meas.r) {
            return self.state_rate(t, x, &projected(meas)?.0, external);
        }
        let reference = self.reference_at(t, external);
        let tracking = self.tracking(&reference, meas);
        Ok(self
            .kinematics_at(reference, &tracking, x, meas, false)?
            .rate)
    }

    /// The full law at `t` from the current internal state.
    pub fn evaluate(
        &self,
        t: f64,
        meas: &Measurement,
        external: &RefPoint,
    ) -> Result<ControlOutput, HeliError> {
        if !is_rotation(&meas.r) {
            return self.evaluate_projected(t, meas, external);
        }
        self.law(self.reference(t, external), &self.state, meas)
    }

    /// [`Controller::evaluate`] with every input, state and the time moving
    /// along their dual parts: the outputs' dual parts are their directional
    /// derivative (forward mode, exact). The measured R is used as
    /// `evaluate` uses it (as it is, or its nearest rotation), moving as
    /// that rotation moves.
    #[cfg(feature = "std")]
    pub fn evaluate_along(
        &self,
        t: Dual64,
        x: &ControllerState<Dual64>,
        meas: &Measurement<Dual64>,
        external: &RefPoint<Dual64>,
    ) -> Result<ControlOutput<Dual64>, HeliError> {
        let value = meas.r.map(|x| x.re);
        let (rotation, defect) = if is_rotation(&value) {
            (value, 0.0)
        } else {
            let (projected, defect) = projected(&Measurement {
                p: Vector3::zeros(),
                v: Vector3::zeros(),
                r: value,
                omega: Vector3::zeros(),
            })?;
            (projected.r, defect)
        };
        let r = so3::nearest_rotation_along(&meas.r, &rotation).ok_or(HeliError::NotProper {
            determinant: value.determinant(),
        })?;
        let reference = self.reference_at(t, external);
        let mut out = self.law(reference, x, &Measurement { r, ..*meas })?;
        out.projected_defect = defect;
        Ok(out)
    }

    /// The full law on the reference point `reference` from the internal
    /// state `x` (the measured R a rotation).
    #[inline(always)]
    fn law<T: Real>(
        &self,
        reference: RefPoint<T>,
        x: &ControllerState<T>,
        meas: &Measurement<T>,
    ) -> Result<ControlOutput<T>, HeliError> {
        let k = self.kinematics(reference, x, meas)?;
        let gains = &self.params.gains;
        let alpha_r_dot = virtual_control_rate(gains.k_r, &k.err, &k.omega_e);
        let tau_c = attitude_loop(&AttitudeLoopInput {
            gains,
            j: &self.params.body.j,
            omega: &meas.omega,
            err: &k.err,
            cmd: &k.cmd,
            omega_e: &k.omega_e,
            omega_tilde: &k.omega_tilde,
            tanh_omega_tilde: &k.tanh_omega_tilde,
            alpha_r_dot: &alpha_r_dot,
            zeta_hat: &x.zeta_hat,
        });
        let t_m = main_rotor_thrust(self.params.body.m, &k.pos.u);
        let m = allocate(&self.params.rotor, t_m, &tau_c)?;
        let _ = (k.x1, k.x2, k.x2_dot);
        Ok(ControlOutput {
            t_m,
            t_t: m.x,
            a_s: m.y,
            b_s: m.z,
            reference: k.reference,
            p_e: k.pos.p_e,
            e_r: k.err.e_r,
            u: k.pos.u,
            sigma_hat: x.sigma_hat,
            zeta_hat: x.zeta_hat,
            tau_c,
            omega_c: k.cmd.omega_c,
            state_rate: k.rate,
            projected_defect: 0.0,
        })
    }

    /// [`Controller::evaluate`] of a measurement whose R is projected first.
    #[cold]
    #[inline(never)]
    fn evaluate_projected(
        &self,
        t: f64,
        meas: &Measurement,
        external: &RefPoint,
    ) -> Result<ControlOutput, HeliError> {
        let (meas, defect) = projected(meas)?;
        let mut out = self.evaluate(t, &meas, external)?;
        out.projected_defect = defect;
        Ok(out)
    }

    /// Co-Simulation step: the internal states over [t, t + h] with the
    /// measurement (and external reference) held, RK4 substeps of at most
    /// `solver_step`; σ̂ is kept inside |σ̂_i| <= κ_fi after each substep.
    pub fn do_step(
        &mut self,
        t: f64,
        h: f64,
        meas: &Measurement,
        external: &RefPoint,
    ) -> Result<(), HeliError> {
        self.do_step_from(t, h, meas, external, None)
    }

    /// [`Controller::do_step`] given the state rate at `t` already computed by
    /// [`Controller::evaluate`] for the outputs at `t`
    /// ([`ControlOutput::first_stage`]): the first RK4 stage is not
    /// evaluated again.
    pub fn do_step_from(
        &mut self,
        t: f64,
        h: f64,
        meas: &Measurement,
        external: &RefPoint,
        rate_at_t: Option<&ControllerState>,
    ) -> Result<(), HeliError> {
        // With `rate_at_t`, `evaluate` has found R a rotation.
        if rate_at_t.is_none() && !is_rotation(&meas.r) {
            return self.do_step_from(t, h, &projected(meas)?.0, external, None);
        }
        let before = (self.state, self.figure_eight, self.filter_armed);
        self.arm(t, meas, external);
        let max_step = self.params.solver_step;
        let mut stepper = ControllerStepper {
            controller: self,
            step_end: t + h,
            meas,
            external,
            first_rate: rate_at_t.copied(),
        };
        let result = integrator::advance(&mut stepper, t, h, max_step);
        if result.is_err() {
            // A failed step changes nothing.
            (self.state, self.figure_eight, self.filter_armed) = before;
        }
        result
    }

    /// [`Controller::do_step`] with a measurement and external reference
    /// that vary over the step: `inputs(s)` gives them at `t + s` (e.g.
    /// extrapolated from their time derivatives at `t`). At each RK4 stage a
    /// measured R is used, projected or refused as in `do_step`.
    pub fn do_step_varying(
        &mut self,
        t: f64,
        h: f64,
        inputs: impl Fn(f64) -> (Measurement, RefPoint),
    ) -> Result<(), HeliError> {
        let before = (self.state, self.figure_eight, self.filter_armed);
        if !self.filter_armed {
            let (meas, external) = inputs(0.0);
            self.arm(t, &usable(meas)?, &external);
        }
        let max_step = self.params.solver_step;
        let mut stepper = VaryingStepper {
            controller: self,
            step_end: t + h,
            t0: t,
            inputs,
        };
        let result = integrator::advance(&mut stepper, t, h, max_step);
        if result.is_err() {
            (self.state, self.figure_eight, self.filter_armed) = before;
        }
        result
    }

    /// The state after a substep, if finite, with σ̂ kept on its bound.
    #[inline(always)]
    fn accept_substep(&mut self, mut next: ControllerState) -> Result<(), HeliError> {
        if !next.is_finite() {
            return Err(HeliError::NonFinite {
                what: "controller state",
            });
        }
        self.project(&mut next);
        self.state = next;
        Ok(())
    }

    pub fn next_event(&self) -> Option<f64> {
        (self.params.reference == ReferenceKind::PaperFigureEight && !self.figure_eight)
            .then_some(LIFT_END)
    }

    /// Switch the paper's reference to the figure-eight once `t` reaches 10 s.
    pub fn handle_events(&mut self, t: f64) {
        if let Some(te) = self.next_event() {
            if te <= t + time_eps(t) {
                self.figure_eight = true;
            }
        }
    }

    /// Keep σ̂ on or inside its bound (the projection of (15) for a discrete
    /// integrator that may overshoot the bound within a substep).
    pub fn project(&self, x: &mut ControllerState) {
        let kappa = self.params.gains.kappa_f;
        for i in 0..3 {
            x.sigma_hat[i] = x.sigma_hat[i].clamp(-kappa[i], kappa[i]);
        }
    }
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;
    use crate::params::{PlantParams, Rotor};
    use crate::plant::Physics;
    use crate::plant::{Plant, PlantInputs};
    use crate::so3::rotation_from_euler_zyx;
    #[test]
    fn a_measured_attitude_that_is_not_a_rotation_is_refused() {
        let ctl = Controller::new(ControllerParams::default(), 0.0).unwrap();
        let plant = Plant::new(PlantParams::default(), 0.0).unwrap();
        let mut meas = Measurement {
            p: plant.state.p,
            v: plant.state.v,
            r: plant.state.r,
            omega: plant.state.omega,
        };
        let external = RefPoint::default();
        assert!(ctl.evaluate(0.0, &meas, &external).is_ok());
        // Rounded to six decimals: still accepted.
        meas.r = rotation_from_euler_zyx(0.3, 0.2, 0.1).map(|x| (x * 1e6).round() / 1e6);
        assert!(ctl.evaluate(0.0, &meas, &external).is_ok());
        meas.r = Matrix3::zeros();
        let err = ctl.evaluate(0.0, &meas, &external).unwrap_err();
        assert!(matches!(
            err,
            HeliError::NotARotation { deviation, tolerance }
                if deviation == 1.0 && tolerance == ROTATION_TOLERANCE
        ));
        assert_eq!(
            err.to_string(),
            "the measured R is not a rotation: max |R^T R - I| = 1 > 1e-1"
        );
        let mut stepped = ctl.clone();
        assert!(matches!(
            stepped.do_step(0.0, 1e-3, &meas, &external),
            Err(HeliError::NotARotation { .. })
        ));
        assert_eq!(stepped, ctl, "a refused step changes nothing");
        meas.r[(1, 2)] = f64::NAN;
        assert!(matches!(
            ctl.state_rate(0.0, &ctl.state, &meas, &external),
            Err(HeliError::NonFinite { what: "R" })
        ));
        // Far from any rotation: twice one, a reflection, a singular matrix.
        for r in [
            2.0 * Matrix3::identity(),
            -Matrix3::identity(),
            Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0),
        ] {
            meas.r = r;
            let err = ctl.evaluate(0.0, &meas, &external).unwrap_err();
            assert!(
                matches!(
                    err,
                    HeliError::NotARotation { .. } | HeliError::NotProper { .. }
                ),
                "{r}: {err}"
            );
            assert!(err
                .to_string()
                .starts_with("the measured R is not a rotation"));
        }
    }

    #[test]
    fn a_measured_attitude_near_a_rotation_is_projected_onto_it() {
        let mut params = ControllerParams::default();
        params.reference = ReferenceKind::Hover;
        let mut ctl = Controller::new(params, 0.0).unwrap();
        let external = RefPoint::default();
        let exact = Measurement {
            p: Vector3::new(0.5, -0.3, 9.0),
            v: Vector3::new(0.2, 0.1, -0.4),
            r: rotation_from_euler_zyx(0.2, -0.15, 0.7),
            omega: Vector3::new(0.1, -0.2, 0.05),
        };
        ctl.do_step(0.0, 0.01, &exact, &external).unwrap();
        let reference = ctl.evaluate(0.01, &exact, &external).unwrap();
        assert_eq!(reference.projected_defect, 0.0);
        // R (I + εS), S symmetric: its nearest rotation is R.
        let sym = Matrix3::new(0.3, -0.7, 0.2, -0.7, 1.1, 0.5, 0.2, 0.5, -0.4);
        for eps in [1e-8, 1e-6, 1e-4, 1e-3, 1e-2] {
            let meas = Measurement {
                r: exact.r * (Matrix3::identity() + sym * eps),
                ..exact
            };
            let out = ctl.evaluate(0.01, &meas, &external).unwrap();
            let defect = out.projected_defect;
            assert!(defect > 0.5 * eps && defect < 4.0 * eps, "{eps}: {defect}");
            for (a, b) in [
                (out.t_m, reference.t_m),
                (out.t_t, reference.t_t),
                (out.a_s, reference.a_s),
                (out.b_s, reference.b_s),
                (out.e_r.norm(), reference.e_r.norm()),
            ] {
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                    "{eps}: {a} vs {b}"
                );
            }
            let rate = ctl.state_rate(0.01, &ctl.state, &meas, &external).unwrap();
            assert!((rate.to_vector() - reference.state_rate.to_vector()).norm() < 1e-12);
        }
    }

    #[test]
    fn hover_trim_gives_weight_thrust_and_yaw_balance() {
        let mut params = ControllerParams::default();
        params.reference = ReferenceKind::Hover;
        params.p_hover = Vector3::new(1.0, -2.0, 10.0);
        let c = Controller::new(params, 0.0).unwrap();
        let meas = Measurement {
            p: params.p_hover,
            ..Measurement::default()
        };
        let out = c.evaluate(0.0, &meas, &RefPoint::default()).unwrap();
        let m = params.body.m;
        let g = params.body.g;
        assert!((out.t_m - m * g).abs() < 1e-12);
        let tau_m = params.rotor.tau_m(out.t_m);
        assert!((out.t_t - tau_m / params.rotor.l_t).abs() < 1e-12);
        // Roll and pitch balance of the decomposed model (9): τ_A M + τ_B = 0;
        // the flapping cancels the tail rotor's roll torque h_t T_t.
        let (tau_a, tau_b) = torque_matrices(&params.rotor, out.t_m);
        let residual = tau_a * Vector3::new(out.t_t, out.a_s, out.b_s) + tau_b;
        assert!(residual.norm() < 1e-12);
        assert!(out.b_s < 0.0 && out.b_s.abs() < 0.02 && out.a_s.abs() < 0.01);
        // The full nonlinear plant at these inputs: nearly balanced (the
        // small-angle and τ_t terms the decomposition drops are Δ_τ, Δ_f).
        let plant = Plant::new(PlantParams::default(), 0.0).unwrap();
        let inputs = PlantInputs {
            t_m: out.t_m,
            t_t: out.t_t,
            a_s: out.a_s,
            b_s: out.b_s,
            ..PlantInputs::default()
        };
        let d = plant.derivative(&plant.state, &inputs);
        assert!(d.omega.z.abs() < 1e-2, "yaw {}", d.omega.z);
        assert!(d.v.z.abs() < 1e-2, "heave {}", d.v.z);
    }

    #[test]
    fn singular_allocation_and_l_are_errors_not_nan() {
        let rotor = Rotor {
            l_t: 0.0,
            l_m: 0.0,
            ..Rotor::default()
        };
        assert!(matches!(
            allocate(&rotor, 80.0, &Vector3::zeros()),
            Err(HeliError::AllocationSingular { .. })
        ));
        // External reference demanding a downward acceleration of 3 g: U in L.
        let mut params = ControllerParams::default();
        params.reference = ReferenceKind::External;
        let c = Controller::new(params, 0.0).unwrap();
        let external = RefPoint {
            a: Vector3::new(0.0, 0.0, -30.0),
            ..RefPoint::default()
        };
        let err = c
            .evaluate(0.0, &Measurement::default(), &external)
            .unwrap_err();
        assert!(
            matches!(err, HeliError::CommandAttitudeUndefined { .. }),
            "{err}"
        );
        // A failed step changes nothing.
        let mut stepped = c.clone();
        let meas = Measurement::default();
        assert!(stepped.do_step(0.0, 1e-3, &meas, &external).is_err());
        assert_eq!(stepped, c);
        // Nor does one that would need too many substeps; the message prints
        // the limit the error carries.
        let err = stepped.do_step(0.0, 1e5, &meas, &external).unwrap_err();
        assert_eq!(stepped, c);
        assert_eq!(
            err.to_string(),
            "a step of 100000 s needs more than 1e7 RK4 substeps of at most solver_step = 0.001 s: \
             use shorter communication steps or a larger solver_step"
        );
        let mut bad = ControllerParams::default();
        bad.body.m = -1.0;
        assert!(Controller::new(bad, 0.0).is_err());
    }

    #[test]
    fn the_outputs_after_a_step_are_those_without_the_kept_reference() {
        // Steps of 2⁻¹⁰ s and 2.5·2⁻¹⁰ s (three substeps), exact in binary,
        // one ending at the switch to the figure-eight at 10 s itself: the
        // outputs after each read the end's reference from the memo (but at
        // the switch) and are those without it, to the bit.
        let (r, external) = (rotation_from_euler_zyx(0.1, -0.2, 0.3), RefPoint::default());
        let step = 1.0 / 1024.0;
        let mut t = LIFT_END - 4.0 * step;
        let mut c = Controller::new(ControllerParams::default(), t).unwrap();
        let mut hits = 0;
        for k in 0..20 {
            let (h, x) = (if k < 4 || k % 2 == 0 { 1.0 } else { 2.5 } * step, k as f64);
            let p = Vector3::new(0.1, -0.2, 0.3) * x;
            let (v, omega) = (p * x.sin(), p * 0.1);
            let meas = Measurement { p, v, r, omega };
            c.do_step(t, h, &meas, &external).unwrap();
            t += h;
            assert_eq!(c.figure_eight, t >= LIFT_END);
            hits += usize::from(c.end_reference.get(t, c.figure_eight).is_some());
            let mut without = c.clone();
            without.end_reference = ReferenceMemo::default();
            let kept = c.evaluate(t, &meas, &external).unwrap();
            let fresh = without.evaluate(t, &meas, &external).unwrap();
            assert_eq!(kept, fresh, "at {t}");
            assert_eq!(kept.t_t.to_bits(), fresh.t_t.to_bits(), "at {t}");
        }
        assert!(
            hits >= 18,
            "the memo held the end's point {hits} of 20 times"
        );
    }
}
