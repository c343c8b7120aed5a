//! The steppers of a Co-Simulation step: RK4 substeps of the controller's
//! states with the measurement held, or read at each stage's time.

use crate::error::HeliError;
use crate::integrator::{self, Stepper};
use crate::trajectory::RefPoint;

use super::{is_rotation, projected, Controller, ControllerState, Measurement, PositionTracking};

/// The substeps of [`Controller::do_step_from`]: the measurement held.
pub(super) struct ControllerStepper<'a> {
    pub(super) controller: &'a mut Controller,
    /// t + h of the step, as [`integrator::advance`] ends it
    pub(super) step_end: f64,
    pub(super) meas: &'a Measurement,
    pub(super) external: &'a RefPoint,
    /// the rate at the start of the step, used by the first substep
    pub(super) first_rate: Option<ControllerState>,
}

impl Stepper for ControllerStepper<'_> {
    type Error = HeliError;

    fn substep(&mut self, t: f64, dt: f64) -> Result<(), HeliError> {
        // The step's end: its reference is kept for the outputs there.
        if t + dt == self.step_end {
            self.controller.remember_reference(self.step_end);
        }
        let c = &*self.controller;
        // RK4 evaluates at t, t + dt/2 (twice) and t + dt with the
        // measurement held: the two mid stages share the reference point and
        // the σ̂-free position terms (9 of the 12 tanh of a stage), computed
        // here once. `t_mid` is the integrator's own t + dt/2, to the bit
        // (as t + dt is the last stage's).
        let t_mid = t + 0.5 * dt;
        let mid = c.tracking(&c.reference_at(t_mid, self.external), self.meas);
        let rate = |ts: f64, y: &ControllerState| {
            let other;
            let tracking = if ts == t_mid {
                &mid
            } else {
                other = c.tracking(&c.reference(ts, self.external), self.meas);
                &other
            };
            c.state_rate_at(tracking, y, self.meas)
        };
        let next = match self.first_rate.take() {
            Some(k1) => integrator::rk4_step_from(t, dt, &c.state, &k1, rate)?,
            None => integrator::rk4_step(t, dt, &c.state, rate)?,
        };
        self.controller.accept_substep(next)
    }

    fn next_event(&self) -> Option<f64> {
        self.controller.next_event()
    }

    fn handle_events(&mut self, t: f64) {
        self.controller.handle_events(t);
    }
}

/// The measurement with R a rotation: as given if it is one to round-off,
/// else projected (or refused if near no rotation).
#[inline(always)]
pub(super) fn usable(meas: Measurement) -> Result<Measurement, HeliError> {
    if is_rotation(&meas.r) {
        Ok(meas)
    } else {
        Ok(projected(&meas)?.0)
    }
}

/// The substeps of [`Controller::do_step_varying`]: each RK4 stage reads the
/// inputs at its own time.
pub(super) struct VaryingStepper<'a, F> {
    pub(super) controller: &'a mut Controller,
    /// t + h of the step, as [`integrator::advance`] ends it
    pub(super) step_end: f64,
    /// the start of the communication step, where `inputs(0)` applies
    pub(super) t0: f64,
    pub(super) inputs: F,
}

impl<F: Fn(f64) -> (Measurement, RefPoint)> Stepper for VaryingStepper<'_, F> {
    type Error = HeliError;

    fn substep(&mut self, t: f64, dt: f64) -> Result<(), HeliError> {
        // The step's end: its reference is kept, as in the held case.
        if t + dt == self.step_end {
            self.controller.remember_reference(self.step_end);
        }
        let c = &*self.controller;
        let stage = |ts: f64| -> Result<(Measurement, PositionTracking), HeliError> {
            let (meas, external) = (self.inputs)(ts - self.t0);
            let meas = usable(meas)?;
            let tracking = c.tracking(&c.reference(ts, &external), &meas);
            Ok((meas, tracking))
        };
        // The two mid stages share their inputs, as in the held case.
        let t_mid = t + 0.5 * dt;
        let (meas_mid, tracking_mid) = stage(t_mid)?;
        let rate = |ts: f64, y: &ControllerState| {
            if ts == t_mid {
                c.state_rate_at(&tracking_mid, y, &meas_mid)
            } else {
                let (meas, tracking) = stage(ts)?;
                c.state_rate_at(&tracking, y, &meas)
            }
        };
        let next = integrator::rk4_step(t, dt, &c.state, rate)?;
        self.controller.accept_substep(next)
    }

    fn next_event(&self) -> Option<f64> {
        self.controller.next_event()
    }

    fn handle_events(&mut self, t: f64) {
        self.controller.handle_events(t);
    }
}
