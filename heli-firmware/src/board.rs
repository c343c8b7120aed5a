//! heli's controller run as HeliController.fmu runs it in Co-Simulation with
//! its inputs held: the law evaluated at the controller's own time for the
//! outputs, then the internal states stepped over the next communication
//! step by RK4 substeps of at most `solver_step` (1 ms), its first stage the
//! rate the outputs' evaluation found (fmu-controller's `do_step`).

use heli::controller::{ControlOutput, Measurement};
use heli::integrator::time_eps;
use heli::{Controller, ControllerParams, HeliError, RefPoint};
use nalgebra::{Matrix3, Vector3};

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

/// The controller with its time, held inputs and the outputs at that time.
pub struct Board {
    controller: Controller,
    time: f64,
    meas: Measurement,
    external: RefPoint,
    outputs: Option<ControlOutput>,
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
            outputs: None,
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
    ) -> Result<&ControlOutput, HeliError> {
        if let Some((t, h)) = step {
            // The outputs at t hold the first RK4 stage, if t is the
            // controller's time and R was a rotation as measured.
            let rate_at_t = self
                .outputs
                .as_ref()
                .filter(|out| (t - self.time).abs() <= time_eps(t) && out.projected_defect == 0.0)
                .map(|out| out.state_rate);
            self.controller
                .do_step_from(t, h, &self.meas, &self.external, rate_at_t.as_ref())?;
            self.time = t + h;
            self.outputs = None;
        }
        (self.meas, self.external) = measurement_of(inputs);
        let out = self
            .controller
            .evaluate(self.time, &self.meas, &self.external)?;
        Ok(self.outputs.insert(out))
    }
}
