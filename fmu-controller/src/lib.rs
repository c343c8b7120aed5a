//! `HeliController.fmu` (modelIdentifier `heli_controller`): the adaptive
//! hierarchical tracking controller of Zou (2015), SPEC §4, as an FMI 2.0
//! Co-Simulation and Model Exchange FMU. This crate is the variable table and
//! the `Model` impl over `heli::Controller`; the FMI layer does the rest.

use fmi2_layer::instance::time_eps;
use fmi2_layer::model::{Model, ModelError, ModelInfo, ValueReference, Variable};
use fmi2_layer::units::short::{M, MPS, MPS2, N, NM, NONE, RAD, RPS};
use heli::controller::{ControlOutput, ControllerState, ControllerVector, CONTROLLER_STATES};
use heli::{Controller, ControllerParams, Measurement, RefPoint, ReferenceKind};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Every input and internal state: what the outputs (direct feedthrough) and
/// the derivatives may depend on.
const ALL: [ValueReference; 39] = [
    100, 101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114, 115, 116, 117, 118,
    119, 120, 121, 122, 123, 124, 125, 126, 214, 215, 216, 217, 218, 219, 230, 231, 232, 233, 234,
    235,
];
/// U and the position error depend on p, v, the external reference and σ̂.
const POSITION: [ValueReference; 18] = [
    100, 101, 102, 103, 104, 105, 118, 119, 120, 121, 122, 123, 124, 125, 126, 214, 215, 216,
];

#[rustfmt::skip]
pub const VARIABLES: &[Variable] = &[
    Variable::parameter(0, "l_p", 0.5, Some("s/m"), "position-loop gain l_p of (14)"),
    Variable::parameter(1, "k_p", 1.0, Some("1/m"), "position-loop gain k_p of (14)"),
    Variable::parameter(2, "alpha_p", 1.0, MPS2, "position-loop gain alpha_p of (14)"),
    Variable::parameter(3, "beta_p", 4.0, MPS2, "position-loop gain beta_p of (14)"),
    Variable::parameter(4, "k_R", 8.0, Some("1/s"), "attitude gain k_R of (27)"),
    Variable::parameter(5, "k_omega", 8.0, Some("N.m.s"), "angular-rate gain k_omega of (28)"),
    Variable::parameter(6, "gamma_f", 0.02, NONE, "adaptation gain gamma_f of (15)"),
    Variable::parameter(7, "gamma_tau1", 0.02, NONE, "adaptation gain gamma_tau1 of (29)"),
    Variable::parameter(8, "gamma_tau2", 2.5, NONE, "leakage gain gamma_tau2 of (29)"),
    Variable::parameter(9, "eps_f", 0.02, Some("1/s"), "smoothing width epsilon_f of (14)-(15)"),
    Variable::parameter(10, "eps_tau", 0.02, RPS, "smoothing width epsilon_tau of (28)-(29)"),
    Variable::parameter(11, "kappa_f_x", 2.0, MPS2, "bound kappa_f of sigma_hat_x in (15)"),
    Variable::parameter(12, "kappa_f_y", 2.0, MPS2, "bound kappa_f of sigma_hat_y in (15)"),
    Variable::parameter(13, "kappa_f_z", 2.0, MPS2, "bound kappa_f of sigma_hat_z in (15)"),
    Variable::parameter(14, "filter_omega", 40.0, RPS, "command-filter natural frequency"),
    Variable::parameter(15, "filter_zeta", 0.9, NONE, "command-filter damping ratio"),
    Variable::parameter(20, "m", 8.2, Some("kg"), "nominal mass m used by (20)"),
    Variable::parameter(21, "J_x", 0.18, Some("kg.m2"), "nominal roll inertia J_x"),
    Variable::parameter(22, "J_y", 0.34, Some("kg.m2"), "nominal pitch inertia J_y"),
    Variable::parameter(23, "J_z", 0.28, Some("kg.m2"), "nominal yaw inertia J_z"),
    Variable::parameter(24, "g", 9.81, MPS2, "gravitational acceleration g"),
    Variable::parameter(25, "h_m", 0.235, M, "nominal main-rotor hub height above the c.g."),
    Variable::parameter(26, "l_m", 0.0, M, "nominal main-rotor hub offset ahead of the c.g."),
    Variable::parameter(27, "h_t", 0.08, M, "nominal tail-rotor height above the c.g."),
    Variable::parameter(28, "l_t", 0.91, M, "nominal tail-rotor arm behind the c.g."),
    Variable::parameter(29, "L_b", 54.0, Some("N.m/rad"), "nominal hub stiffness, roll"),
    Variable::parameter(30, "M_a", 54.0, Some("N.m/rad"), "nominal hub stiffness, pitch"),
    Variable::parameter(31, "C_m", 0.002785, NONE, "nominal main-rotor torque coefficient of (7) [N^-0.5 m]"),
    Variable::parameter(32, "D_m", 4.289, NM, "nominal main-rotor profile torque of (7)"),
    Variable::parameter(33, "C_t", 0.003563, NONE, "nominal tail-rotor torque coefficient of (7) [N^-0.5 m]"),
    Variable::parameter(34, "D_t", 0.03687, NM, "nominal tail-rotor profile torque of (7)"),
    Variable::parameter(40, "p_hover_x", 0.0, M, "hover point x for reference = 2"),
    Variable::parameter(41, "p_hover_y", 0.0, M, "hover point y for reference = 2"),
    Variable::parameter(42, "p_hover_z", 10.0, M, "hover point z for reference = 2"),
    Variable::parameter(43, "solver_step", 0.001, Some("s"), "largest RK4 substep of the internal states"),
    Variable::integer_parameter(50, "reference", 1, 0, 2,
        "reference trajectory: 0 = external inputs p_ref/v_ref/a_ref, 1 = the paper's lift and figure-eight, 2 = hover at p_hover"),
    Variable::input(100, "p_x", 0.0, M, "measured position x, earth frame"),
    Variable::input(101, "p_y", 0.0, M, "measured position y, earth frame"),
    Variable::input(102, "p_z", 0.0, M, "measured position z (up), earth frame"),
    Variable::input(103, "v_x", 0.0, MPS, "measured velocity x, earth frame"),
    Variable::input(104, "v_y", 0.0, MPS, "measured velocity y, earth frame"),
    Variable::input(105, "v_z", 0.0, MPS, "measured velocity z, earth frame"),
    Variable::input(106, "R_11", 1.0, NONE, "measured rotation body to earth, row 1 column 1"),
    Variable::input(107, "R_12", 0.0, NONE, "measured rotation body to earth, row 1 column 2"),
    Variable::input(108, "R_13", 0.0, NONE, "measured rotation body to earth, row 1 column 3"),
    Variable::input(109, "R_21", 0.0, NONE, "measured rotation body to earth, row 2 column 1"),
    Variable::input(110, "R_22", 1.0, NONE, "measured rotation body to earth, row 2 column 2"),
    Variable::input(111, "R_23", 0.0, NONE, "measured rotation body to earth, row 2 column 3"),
    Variable::input(112, "R_31", 0.0, NONE, "measured rotation body to earth, row 3 column 1"),
    Variable::input(113, "R_32", 0.0, NONE, "measured rotation body to earth, row 3 column 2"),
    Variable::input(114, "R_33", 1.0, NONE, "measured rotation body to earth, row 3 column 3"),
    Variable::input(115, "omega_x", 0.0, RPS, "measured body angular velocity x"),
    Variable::input(116, "omega_y", 0.0, RPS, "measured body angular velocity y"),
    Variable::input(117, "omega_z", 0.0, RPS, "measured body angular velocity z"),
    Variable::input(118, "p_ref_x", 0.0, M, "external reference position x (reference = 0)"),
    Variable::input(119, "p_ref_y", 0.0, M, "external reference position y (reference = 0)"),
    Variable::input(120, "p_ref_z", 0.0, M, "external reference position z (reference = 0)"),
    Variable::input(121, "v_ref_x", 0.0, MPS, "external reference velocity x (reference = 0)"),
    Variable::input(122, "v_ref_y", 0.0, MPS, "external reference velocity y (reference = 0)"),
    Variable::input(123, "v_ref_z", 0.0, MPS, "external reference velocity z (reference = 0)"),
    Variable::input(124, "a_ref_x", 0.0, MPS2, "external reference acceleration x (reference = 0)"),
    Variable::input(125, "a_ref_y", 0.0, MPS2, "external reference acceleration y (reference = 0)"),
    Variable::input(126, "a_ref_z", 0.0, MPS2, "external reference acceleration z (reference = 0)"),
    Variable::output(200, "T_m", N, "main-rotor thrust command T_m = m ||U|| (20)", &ALL),
    Variable::output(201, "T_t", N, "tail-rotor thrust command from the allocation (38)", &ALL),
    Variable::output(202, "a_s", RAD, "longitudinal flapping command from the allocation (38)", &ALL),
    Variable::output(203, "b_s", RAD, "lateral flapping command from the allocation (38)", &ALL),
    Variable::output(204, "p_c_x", M, "reference position in use x", &[118]),
    Variable::output(205, "p_c_y", M, "reference position in use y", &[119]),
    Variable::output(206, "p_c_z", M, "reference position in use z", &[120]),
    Variable::output(207, "p_e_x", M, "position error p - p_c x", &[100, 118]),
    Variable::output(208, "p_e_y", M, "position error p - p_c y", &[101, 119]),
    Variable::output(209, "p_e_z", M, "position error p - p_c z", &[102, 120]),
    Variable::output(210, "e_R_x", NONE, "attitude error e_R of (25), x", &ALL),
    Variable::output(211, "e_R_y", NONE, "attitude error e_R of (25), y", &ALL),
    Variable::output(212, "e_R_z", NONE, "attitude error e_R of (25), z", &ALL),
    Variable::output(213, "e_R_norm", NONE, "||e_R||, below 1 when no singularity", &ALL),
    Variable::output(214, "sigma_hat_x", MPS2, "adaptive bound estimate sigma_hat of (15), x", &[214]),
    Variable::output(215, "sigma_hat_y", MPS2, "adaptive bound estimate sigma_hat of (15), y", &[215]),
    Variable::output(216, "sigma_hat_z", MPS2, "adaptive bound estimate sigma_hat of (15), z", &[216]),
    Variable::output(217, "zeta_hat_x", NM, "adaptive bound estimate varsigma_hat of (29), x", &[217]),
    Variable::output(218, "zeta_hat_y", NM, "adaptive bound estimate varsigma_hat of (29), y", &[218]),
    Variable::output(219, "zeta_hat_z", NM, "adaptive bound estimate varsigma_hat of (29), z", &[219]),
    Variable::output(220, "U_x", MPS2, "position-loop control U of (14), x", &POSITION),
    Variable::output(221, "U_y", MPS2, "position-loop control U of (14), y", &POSITION),
    Variable::output(222, "U_z", MPS2, "position-loop control U of (14), z", &POSITION),
    Variable::local(230, "filter_x1_x", MPS2, "command filter state x1 (filtered U), x"),
    Variable::local(231, "filter_x1_y", MPS2, "command filter state x1 (filtered U), y"),
    Variable::local(232, "filter_x1_z", MPS2, "command filter state x1 (filtered U), z"),
    Variable::local(233, "filter_x2_x", Some("m/s3"), "command filter state x2 (filtered dU/dt), x"),
    Variable::local(234, "filter_x2_y", Some("m/s3"), "command filter state x2 (filtered dU/dt), y"),
    Variable::local(235, "filter_x2_z", Some("m/s3"), "command filter state x2 (filtered dU/dt), z"),
    Variable::derivative(300, "der(sigma_hat_x)", 214, Some("m/s3"), "derivative of sigma_hat_x", &ALL),
    Variable::derivative(301, "der(sigma_hat_y)", 215, Some("m/s3"), "derivative of sigma_hat_y", &ALL),
    Variable::derivative(302, "der(sigma_hat_z)", 216, Some("m/s3"), "derivative of sigma_hat_z", &ALL),
    Variable::derivative(303, "der(zeta_hat_x)", 217, Some("N.m/s"), "derivative of zeta_hat_x", &ALL),
    Variable::derivative(304, "der(zeta_hat_y)", 218, Some("N.m/s"), "derivative of zeta_hat_y", &ALL),
    Variable::derivative(305, "der(zeta_hat_z)", 219, Some("N.m/s"), "derivative of zeta_hat_z", &ALL),
    Variable::derivative(306, "der(filter_x1_x)", 230, Some("m/s3"), "derivative of filter_x1_x", &[233]),
    Variable::derivative(307, "der(filter_x1_y)", 231, Some("m/s3"), "derivative of filter_x1_y", &[234]),
    Variable::derivative(308, "der(filter_x1_z)", 232, Some("m/s3"), "derivative of filter_x1_z", &[235]),
    Variable::derivative(309, "der(filter_x2_x)", 233, Some("m/s4"), "derivative of filter_x2_x", &POSITION_AND_FILTER),
    Variable::derivative(310, "der(filter_x2_y)", 234, Some("m/s4"), "derivative of filter_x2_y", &POSITION_AND_FILTER),
    Variable::derivative(311, "der(filter_x2_z)", 235, Some("m/s4"), "derivative of filter_x2_z", &POSITION_AND_FILTER),
];

/// ẋ₂ depends on U (position loop) and the filter states.
const POSITION_AND_FILTER: [ValueReference; 24] = [
    100, 101, 102, 103, 104, 105, 118, 119, 120, 121, 122, 123, 124, 125, 126, 214, 215, 216, 230,
    231, 232, 233, 234, 235,
];

/// The controller instance data: parameters, held inputs, the core controller
/// and the outputs computed at the current time (direct feedthrough, so they
/// are computed when first read after an input or the time changed).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ControllerModel {
    params: ControllerParams,
    reference: i32,
    /// The inputs by value reference − `FIRST_INPUT_VR`: a set is one store.
    inputs: [f64; INPUTS],
    controller: Controller,
    time: f64,
    initialized: bool,
    #[serde(skip)]
    outputs: Option<ControlOutput>,
}

/// The parameter or input stored under `vr`.
#[inline]
fn slot<'a>(
    params: &'a mut ControllerParams,
    inputs: &'a mut [f64; INPUTS],
    vr: ValueReference,
) -> Option<&'a mut f64> {
    match vr.checked_sub(FIRST_INPUT_VR) {
        Some(i) => inputs.get_mut(i as usize),
        None => parameter_slot(params, vr),
    }
}

fn parameter_slot(params: &mut ControllerParams, vr: ValueReference) -> Option<&mut f64> {
    let g = &mut params.gains;
    let b = &mut params.body;
    let r = &mut params.rotor;
    let i = |base: ValueReference| (vr - base) as usize;
    Some(match vr {
        0 => &mut g.l_p,
        1 => &mut g.k_p,
        2 => &mut g.alpha_p,
        3 => &mut g.beta_p,
        4 => &mut g.k_r,
        5 => &mut g.k_omega,
        6 => &mut g.gamma_f,
        7 => &mut g.gamma_tau1,
        8 => &mut g.gamma_tau2,
        9 => &mut g.eps_f,
        10 => &mut g.eps_tau,
        11..=13 => &mut g.kappa_f[i(11)],
        14 => &mut g.filter_omega,
        15 => &mut g.filter_zeta,
        20 => &mut b.m,
        21..=23 => &mut b.j[i(21)],
        24 => &mut b.g,
        25 => &mut r.h_m,
        26 => &mut r.l_m,
        27 => &mut r.h_t,
        28 => &mut r.l_t,
        29 => &mut r.l_b,
        30 => &mut r.m_a,
        31 => &mut r.c_m,
        32 => &mut r.d_m,
        33 => &mut r.c_t,
        34 => &mut r.d_t,
        40..=42 => &mut params.p_hover[i(40)],
        43 => &mut params.solver_step,
        _ => return None,
    })
}

/// The measurement among the inputs (in the table's order: p, v, R row by
/// row, ω).
fn measurement(inputs: &[f64; INPUTS]) -> Measurement {
    let i = inputs;
    Measurement {
        p: Vector3::new(i[0], i[1], i[2]),
        v: Vector3::new(i[3], i[4], i[5]),
        r: Matrix3::new(i[6], i[7], i[8], i[9], i[10], i[11], i[12], i[13], i[14]),
        omega: Vector3::new(i[15], i[16], i[17]),
    }
}

/// The external reference among the inputs (p_ref, v_ref, a_ref).
fn external_reference(inputs: &[f64; INPUTS]) -> RefPoint {
    let i = inputs;
    RefPoint {
        p: Vector3::new(i[18], i[19], i[20]),
        v: Vector3::new(i[21], i[22], i[23]),
        a: Vector3::new(i[24], i[25], i[26]),
    }
}

const REFERENCE_VR: ValueReference = 50;
/// Value references from here on are inputs, outputs, locals and derivatives.
const FIRST_INPUT_VR: ValueReference = 100;
/// The inputs are `FIRST_INPUT_VR` .. `FIRST_INPUT_VR + INPUTS`.
const INPUTS: usize = 27;

impl ControllerModel {
    fn unknown(vr: ValueReference) -> ModelError {
        ModelError::Computation(format!(
            "heli_controller has no variable of this type with value reference {vr}"
        ))
    }

    fn configured_params(&self) -> Result<ControllerParams, ModelError> {
        let mut p = self.params;
        p.reference = ReferenceKind::from_code(self.reference).map_err(ModelError::from_display)?;
        Ok(p)
    }

    /// Before initialisation the controller follows the parameters.
    fn sync_params(&mut self) -> Result<(), ModelError> {
        if !self.initialized {
            self.controller = Controller::new(self.configured_params()?, self.time)
                .map_err(ModelError::from_display)?;
        }
        Ok(())
    }

    /// The outputs at the current time and inputs, computed on first use.
    fn outputs(&mut self) -> Result<&ControlOutput, ModelError> {
        if self.outputs.is_none() {
            self.sync_params()?;
            let law = self.controller.evaluate(
                self.time,
                &measurement(&self.inputs),
                &external_reference(&self.inputs),
            );
            // Matched, not mapped: `map_err` would move the 46 numbers once more.
            match law {
                Ok(out) => self.outputs = Some(out),
                Err(e) => return Err(ModelError::from_display(e)),
            }
        }
        Ok(self.outputs.as_ref().expect("just computed"))
    }

    /// Parameters, inputs, the filter states and the state derivatives.
    #[inline(never)]
    fn get_other_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        if let Some(v) = slot(&mut self.params, &mut self.inputs, vr) {
            return Ok(*v);
        }
        let k = |base: ValueReference| (vr - base) as usize;
        match vr {
            230..=232 => Ok(self.effective_state().x1[k(230)]),
            233..=235 => Ok(self.effective_state().x2[k(233)]),
            300..=311 => Ok(self.outputs()?.state_rate.to_vector()[k(300)]),
            _ => Err(Self::unknown(vr)),
        }
    }

    fn effective_state(&self) -> ControllerState {
        self.controller.effective_state(
            self.time,
            &measurement(&self.inputs),
            &external_reference(&self.inputs),
        )
    }
}

impl Model for ControllerModel {
    const INFO: ModelInfo = ModelInfo {
        model_name: "HeliController",
        model_identifier: "heli_controller",
        description: "Adaptive hierarchical trajectory-tracking controller for a model-scaled helicopter \
                      (Zou, Nonlinear Dynamics 2015): position loop (14)-(15), command attitude (21), \
                      attitude loop (25)-(29), allocation (38)",
        author: "HeliFMU",
        version: env!("CARGO_PKG_VERSION"),
        variables: VARIABLES,
        start_time: 0.0,
        stop_time: 60.0,
        step_size: 0.001,
        tolerance: 1e-6,
    };
    const NUMBER_OF_STATES: usize = CONTROLLER_STATES;

    fn new() -> Self {
        let params = ControllerParams::default();
        ControllerModel {
            params,
            reference: params.reference.code(),
            inputs: std::array::from_fn(|i| {
                let vr = FIRST_INPUT_VR + i as ValueReference;
                VARIABLES
                    .iter()
                    .find(|v| v.value_reference == vr)
                    .and_then(|v| v.start)
                    .expect("every input has a start")
            }),
            controller: Controller::new(params, 0.0).expect("default parameters are valid"),
            time: 0.0,
            initialized: false,
            outputs: None,
        }
    }

    // Inlined into fmi2GetReal's loop: the outputs, read every step, are one
    // jump table on the cached law; the rest is out of line.
    #[inline(always)]
    fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        if !(200..=222).contains(&vr) {
            return self.get_other_real(vr);
        }
        if self.outputs.is_none() {
            self.outputs()?;
        }
        let out = self.outputs.as_ref().expect("just computed");
        Ok(match vr {
            200 => out.t_m,
            201 => out.t_t,
            202 => out.a_s,
            203 => out.b_s,
            204 => out.reference.p.x,
            205 => out.reference.p.y,
            206 => out.reference.p.z,
            207 => out.p_e.x,
            208 => out.p_e.y,
            209 => out.p_e.z,
            210 => out.e_r.x,
            211 => out.e_r.y,
            212 => out.e_r.z,
            213 => out.e_r.norm(),
            214 => out.sigma_hat.x,
            215 => out.sigma_hat.y,
            216 => out.sigma_hat.z,
            217 => out.zeta_hat.x,
            218 => out.zeta_hat.y,
            219 => out.zeta_hat.z,
            220 => out.u.x,
            221 => out.u.y,
            _ => out.u.z,
        })
    }

    fn check_real(&self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        // Only parameters come here (the layer checks inputs); their ranges
        // are checked on a copy.
        let (mut params, mut inputs) = (self.params, self.inputs);
        *slot(&mut params, &mut inputs, vr).ok_or_else(|| Self::unknown(vr))? = value;
        params.validate().map_err(ModelError::from_display)
    }

    #[inline]
    fn set_real(&mut self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        *slot(&mut self.params, &mut self.inputs, vr).ok_or_else(|| Self::unknown(vr))? = value;
        self.outputs = None;
        Ok(())
    }

    fn get_integer(&mut self, vr: ValueReference) -> Result<i32, ModelError> {
        match vr {
            REFERENCE_VR => Ok(self.reference),
            _ => Err(Self::unknown(vr)),
        }
    }

    fn check_integer(&self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        match vr {
            REFERENCE_VR => ReferenceKind::from_code(value)
                .map(|_| ())
                .map_err(ModelError::from_display),
            _ => Err(Self::unknown(vr)),
        }
    }

    fn set_integer(&mut self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        self.check_integer(vr, value)?;
        self.reference = value;
        self.outputs = None;
        Ok(())
    }

    fn exit_initialization(&mut self, t0: f64) -> Result<(), ModelError> {
        self.time = t0;
        self.controller =
            Controller::new(self.configured_params()?, t0).map_err(ModelError::from_display)?;
        self.initialized = true;
        self.outputs = None;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        // The outputs read at t already hold the first RK4 stage. The master's
        // t is a k·h of its own, this FMU's time a sum of steps: they differ by
        // an ulp in a third of the steps at h = 1 ms, which must not cost a
        // second evaluation of the law (the layer has checked t against its
        // own time to `time_eps`; this FMU's time follows it).
        let rate_at_t = self
            .outputs
            .as_ref()
            .filter(|_| (t - self.time).abs() <= time_eps(t))
            .map(|out| out.state_rate);
        // A failed step leaves the controller as it was (the core's contract).
        self.controller
            .do_step_from(
                t,
                h,
                &measurement(&self.inputs),
                &external_reference(&self.inputs),
                rate_at_t.as_ref(),
            )
            .map_err(ModelError::from_display)?;
        self.time = t + h;
        self.outputs = None;
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        if t != self.time {
            self.time = t;
            self.outputs = None;
        }
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(self.effective_state().to_vector().as_slice());
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        // The master owns the states from here on: the filter is armed.
        self.controller.state =
            ControllerState::from_vector(&ControllerVector::from_column_slice(x));
        self.controller.filter_armed = true;
        self.outputs = None;
        Ok(())
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        let rate = self.outputs()?.state_rate;
        dx.copy_from_slice(rate.to_vector().as_slice());
        Ok(())
    }

    fn update_discrete_states(&mut self) -> Result<Option<f64>, ModelError> {
        self.controller.handle_events(self.time);
        self.outputs = None;
        Ok(self.controller.next_event())
    }

    fn continuous_states_changed(&self) -> bool {
        false
    }

    fn next_time_event(&self) -> Option<f64> {
        self.controller.next_event()
    }
}

fmi2_layer::export_fmu!(ControllerModel);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_input_array_covers_exactly_the_input_rows() {
        use fmi2_layer::model::Causality;
        let inputs: Vec<ValueReference> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.value_reference)
            .collect();
        let expect: Vec<ValueReference> =
            (FIRST_INPUT_VR..FIRST_INPUT_VR + INPUTS as ValueReference).collect();
        assert_eq!(inputs, expect);
        // And in the order `measurement` and `external_reference` read them.
        let model = ControllerModel::new();
        assert_eq!(measurement(&model.inputs), Measurement::default());
        assert_eq!(external_reference(&model.inputs), RefPoint::default());
        let names: Vec<&str> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.name)
            .collect();
        assert_eq!(&names[6..9], ["R_11", "R_12", "R_13"]);
        assert_eq!(&names[15..18], ["omega_x", "omega_y", "omega_z"]);
        assert_eq!(&names[24..], ["a_ref_x", "a_ref_y", "a_ref_z"]);
    }
}
