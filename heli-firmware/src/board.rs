//! heli's controller run as HeliController.fmu runs it in Co-Simulation with
//! its inputs held: the law evaluated at the controller's own time for the
//! outputs, then the internal states stepped over the next communication
//! step by RK4 substeps of at most `solver_step` (1 ms), its first stage the
//! rate the outputs' evaluation found (fmu-controller's `do_step`).

use heli::controller::Measurement;
use heli::integrator::time_eps;
use heli::ControllerState;
use heli::{Controller, ControllerParams, HeliError, RefPoint};

use crate::link::{self, Payload};

/// The frames' layout: the controller FMU's inputs and outputs, in their
/// order (fmu-controller checks its rows against these names).
pub use heli::controller::signals::{
    measurement_of, outputs_of, INPUTS, INPUT_NAMES, OUTPUTS, OUTPUT_NAMES,
};

/// HELO's payload: this board's frames, and `firmware` as its name.
pub fn hello(reply: &mut Payload, firmware: &str) {
    reply.put(&link::MAGIC);
    reply.put_u32(link::VERSION);
    reply.put_u32(INPUTS as u32);
    reply.put_u32(OUTPUTS as u32);
    for name in INPUT_NAMES.iter().chain(OUTPUT_NAMES.iter()) {
        reply.put_name(name);
    }
    reply.put_name(firmware);
}

/// The controller with its time, its held inputs, and the first RK4 stage
/// of the next step that the outputs' evaluation found.
pub struct Board {
    controller: Controller,
    time: f64,
    meas: Measurement,
    external: RefPoint,
    /// The state rate at `time` for the held inputs, if the law used the
    /// measured R as it was (a projected R is measured again by the step).
    rate_at_time: Option<ControllerState>,
}

impl Board {
    /// The controller at `t0` with `params` (as the FMU leaves
    /// initialization).
    pub fn new(params: ControllerParams, t0: f64) -> Result<Self, HeliError> {
        Ok(Board {
            controller: Controller::new(params, t0)?,
            time: t0,
            meas: Measurement::default(),
            external: RefPoint::default(),
            rate_at_time: None,
        })
    }

    /// One tick: with `step` = (t, h), first the internal states over
    /// [t, t + h] with the inputs held since the last tick; then the outputs
    /// at the controller's time for `inputs`. A failed step changes nothing.
    #[inline(always)]
    pub fn tick(
        &mut self,
        step: Option<(f64, f64)>,
        inputs: &[f64; INPUTS],
    ) -> Result<[f64; OUTPUTS], HeliError> {
        if let Some((t, h)) = step {
            // The outputs at t hold the first RK4 stage if t is the
            // controller's time (the master's t may differ by round-off).
            let rate_at_t = self
                .rate_at_time
                .filter(|_| (t - self.time).abs() <= time_eps(t));
            self.controller
                .do_step_from(t, h, &self.meas, &self.external, rate_at_t.as_ref())?;
            self.time = t + h;
            self.rate_at_time = None;
        }
        (self.meas, self.external) = measurement_of(inputs);
        let out = self
            .controller
            .evaluate(self.time, &self.meas, &self.external)?;
        self.rate_at_time = out.first_stage().copied();
        Ok(outputs_of(&out))
    }
}
