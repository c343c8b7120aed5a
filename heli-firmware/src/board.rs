//! heli's controller run as HeliController.fmu runs it in Co-Simulation with
//! its inputs held: the law evaluated at the controller's own time for the
//! outputs, then the internal states stepped over the next communication
//! step by RK4 substeps of at most `solver_step` (1 ms), its first stage the
//! rate the outputs' evaluation found (fmu-controller's `do_step`).

use heli::controller::{ControlOutput, Measurement};
use heli::integrator::time_eps;
use heli::ControllerState;
use heli::{Controller, ControllerParams, HeliError, RefPoint};
use nalgebra::{Matrix3, Vector3};

use crate::link::{self, Payload};

/// The inputs, in the order of [`INPUT_NAMES`] (the controller FMU's names).
pub const INPUTS: usize = 27;
pub const INPUT_NAMES: [&str; INPUTS] = [
    "p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "R_11", "R_12", "R_13", "R_21", "R_22", "R_23",
    "R_31", "R_32", "R_33", "omega_x", "omega_y", "omega_z", "p_ref_x", "p_ref_y", "p_ref_z",
    "v_ref_x", "v_ref_y", "v_ref_z", "a_ref_x", "a_ref_y", "a_ref_z",
];

/// The outputs, in the order of [`OUTPUT_NAMES`] (the controller FMU's names).
pub const OUTPUTS: usize = 23;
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

/// The outputs of `out` in [`OUTPUT_NAMES`]' order.
pub fn outputs_of(out: &ControlOutput) -> [f64; OUTPUTS] {
    let e_r_norm = if out.e_r.norm_squared() == 0.0 {
        0.0
    } else {
        out.e_r.norm()
    };
    let (p_c, p_e, e_r) = (out.reference.p, out.p_e, out.e_r);
    let (s, z, u) = (out.sigma_hat, out.zeta_hat, out.u);
    [
        out.t_m, out.t_t, out.a_s, out.b_s, p_c.x, p_c.y, p_c.z, p_e.x, p_e.y, p_e.z, e_r.x, e_r.y,
        e_r.z, e_r_norm, s.x, s.y, s.z, z.x, z.y, z.z, u.x, u.y, u.z,
    ]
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
