//! `HeliPlant.fmu` (modelIdentifier `heli_plant`): the model-scaled
//! helicopter of SPEC §3 as an FMI 2.0 Co-Simulation and Model Exchange FMU.
//! This crate is the variable table and the `Model` impl over `heli::Plant`;
//! the FMI layer does the rest.

use fmi2_layer::model::{Model, ModelError, ModelInfo, ValueReference, Variable};
use heli::plant::{Plant, PlantInputs, PlantState, PLANT_STATES};
use heli::PlantParams;
use serde::{Deserialize, Serialize};

const M: Option<&str> = Some("m");
const MPS: Option<&str> = Some("m/s");
const RAD: Option<&str> = Some("rad");
const RPS: Option<&str> = Some("rad/s");
const N: Option<&str> = Some("N");
const NM: Option<&str> = Some("N.m");
const NONE: Option<&str> = None;

// Value references of the states (outputs) and inputs the structure names.
const V: [ValueReference; 3] = [203, 204, 205];
const R: [ValueReference; 9] = [206, 207, 208, 209, 210, 211, 212, 213, 214];
/// der(v) depends on R, the rotor inputs and F_ext.
const DV_DEPS: [ValueReference; 16] = [
    206, 207, 208, 209, 210, 211, 212, 213, 214, 100, 101, 102, 103, 104, 105, 106,
];
/// der(R) depends on R and ω.
const DR_DEPS: [ValueReference; 12] = [206, 207, 208, 209, 210, 211, 212, 213, 214, 215, 216, 217];
/// der(ω) depends on ω, the rotor inputs and τ_ext.
const DW_DEPS: [ValueReference; 10] = [215, 216, 217, 100, 101, 102, 103, 107, 108, 109];

#[rustfmt::skip]
pub const VARIABLES: &[Variable] = &[
    Variable::parameter(0, "m", 8.2, Some("kg"), "mass m"),
    Variable::parameter(1, "J_x", 0.18, Some("kg.m2"), "roll moment of inertia J_x"),
    Variable::parameter(2, "J_y", 0.34, Some("kg.m2"), "pitch moment of inertia J_y"),
    Variable::parameter(3, "J_z", 0.28, Some("kg.m2"), "yaw moment of inertia J_z"),
    Variable::parameter(4, "g", 9.81, Some("m/s2"), "gravitational acceleration g"),
    Variable::parameter(5, "h_m", 0.235, M, "main-rotor hub above the c.g. h_m"),
    Variable::parameter(6, "l_m", 0.0, M, "main-rotor hub ahead of the c.g. l_m"),
    Variable::parameter(7, "h_t", 0.08, M, "tail rotor above the c.g. h_t"),
    Variable::parameter(8, "l_t", 0.91, M, "tail rotor behind the c.g. l_t"),
    Variable::parameter(9, "L_b", 54.0, Some("N.m/rad"), "hub torsional stiffness, roll, L_b"),
    Variable::parameter(10, "M_a", 54.0, Some("N.m/rad"), "hub torsional stiffness, pitch, M_a"),
    Variable::parameter(11, "C_m", 0.002785, NONE, "main-rotor torque coefficient C_m of (7) [N^-0.5 m]"),
    Variable::parameter(12, "D_m", 4.289, NM, "main-rotor profile torque D_m of (7)"),
    Variable::parameter(13, "C_t", 0.003563, NONE, "tail-rotor torque coefficient C_t of (7) [N^-0.5 m]"),
    Variable::parameter(14, "D_t", 0.03687, NM, "tail-rotor profile torque D_t of (7)"),
    Variable::parameter(15, "p0_x", 5.0, M, "initial position x, earth frame"),
    Variable::parameter(16, "p0_y", 5.0, M, "initial position y, earth frame"),
    Variable::parameter(17, "p0_z", 0.0, M, "initial position z (up), earth frame"),
    Variable::parameter(18, "v0_x", 0.0, MPS, "initial velocity x, earth frame"),
    Variable::parameter(19, "v0_y", 0.0, MPS, "initial velocity y, earth frame"),
    Variable::parameter(20, "v0_z", 0.0, MPS, "initial velocity z, earth frame"),
    Variable::parameter(21, "omega0_x", 0.0, RPS, "initial body rate x"),
    Variable::parameter(22, "omega0_y", 0.0, RPS, "initial body rate y"),
    Variable::parameter(23, "omega0_z", 0.0, RPS, "initial body rate z"),
    Variable::parameter(24, "phi0", 0.0, RAD, "initial roll (ZYX Euler)"),
    Variable::parameter(25, "theta0", 0.0, RAD, "initial pitch (ZYX Euler)"),
    Variable::parameter(26, "psi0", 0.0, RAD, "initial yaw (ZYX Euler)"),
    Variable::parameter(27, "mass_drop_time", 30.0, Some("s"), "time of the mass drop"),
    Variable::parameter(28, "mass_drop_fraction", 0.4, NONE, "fraction of m lost at mass_drop_time (0 disables) [1]"),
    Variable::parameter(29, "solver_step", 0.001, Some("s"), "largest RK4 substep inside doStep"),
    Variable::input(100, "T_m", 80.442, N, "main-rotor thrust T_m"),
    Variable::input(101, "T_t", 6.921, N, "tail-rotor thrust T_t"),
    Variable::input(102, "a_s", 0.0, RAD, "longitudinal flapping angle a_s"),
    Variable::input(103, "b_s", 0.0, RAD, "lateral flapping angle b_s"),
    Variable::input(104, "F_ext_x", 0.0, N, "external force x, earth frame"),
    Variable::input(105, "F_ext_y", 0.0, N, "external force y, earth frame"),
    Variable::input(106, "F_ext_z", 0.0, N, "external force z, earth frame"),
    Variable::input(107, "tau_ext_x", 0.0, NM, "external torque x, body frame"),
    Variable::input(108, "tau_ext_y", 0.0, NM, "external torque y, body frame"),
    Variable::input(109, "tau_ext_z", 0.0, NM, "external torque z, body frame"),
    Variable::output(200, "p_x", M, "position x, earth frame", &[200]),
    Variable::output(201, "p_y", M, "position y, earth frame", &[201]),
    Variable::output(202, "p_z", M, "position z (up), earth frame", &[202]),
    Variable::output(203, "v_x", MPS, "velocity x, earth frame", &[203]),
    Variable::output(204, "v_y", MPS, "velocity y, earth frame", &[204]),
    Variable::output(205, "v_z", MPS, "velocity z, earth frame", &[205]),
    Variable::output(206, "R_11", NONE, "rotation body to earth, row 1 column 1", &[206]),
    Variable::output(207, "R_12", NONE, "rotation body to earth, row 1 column 2", &[207]),
    Variable::output(208, "R_13", NONE, "rotation body to earth, row 1 column 3", &[208]),
    Variable::output(209, "R_21", NONE, "rotation body to earth, row 2 column 1", &[209]),
    Variable::output(210, "R_22", NONE, "rotation body to earth, row 2 column 2", &[210]),
    Variable::output(211, "R_23", NONE, "rotation body to earth, row 2 column 3", &[211]),
    Variable::output(212, "R_31", NONE, "rotation body to earth, row 3 column 1", &[212]),
    Variable::output(213, "R_32", NONE, "rotation body to earth, row 3 column 2", &[213]),
    Variable::output(214, "R_33", NONE, "rotation body to earth, row 3 column 3", &[214]),
    Variable::output(215, "omega_x", RPS, "body angular velocity x", &[215]),
    Variable::output(216, "omega_y", RPS, "body angular velocity y", &[216]),
    Variable::output(217, "omega_z", RPS, "body angular velocity z", &[217]),
    Variable::output(218, "phi", RAD, "roll angle (ZYX Euler), for plots", &R),
    Variable::output(219, "theta", RAD, "pitch angle (ZYX Euler), for plots", &R),
    Variable::output(220, "psi", RAD, "yaw angle (ZYX Euler), for plots", &R),
    Variable::output(221, "mass", Some("kg"), "current mass (after the mass drop m (1 - mass_drop_fraction))", &[]),
    Variable::derivative(300, "der(p_x)", 200, MPS, "derivative of p_x", &[V[0]]),
    Variable::derivative(301, "der(p_y)", 201, MPS, "derivative of p_y", &[V[1]]),
    Variable::derivative(302, "der(p_z)", 202, MPS, "derivative of p_z", &[V[2]]),
    Variable::derivative(303, "der(v_x)", 203, Some("m/s2"), "derivative of v_x", &DV_DEPS),
    Variable::derivative(304, "der(v_y)", 204, Some("m/s2"), "derivative of v_y", &DV_DEPS),
    Variable::derivative(305, "der(v_z)", 205, Some("m/s2"), "derivative of v_z", &DV_DEPS),
    Variable::derivative(306, "der(R_11)", 206, Some("1/s"), "derivative of R_11", &DR_DEPS),
    Variable::derivative(307, "der(R_12)", 207, Some("1/s"), "derivative of R_12", &DR_DEPS),
    Variable::derivative(308, "der(R_13)", 208, Some("1/s"), "derivative of R_13", &DR_DEPS),
    Variable::derivative(309, "der(R_21)", 209, Some("1/s"), "derivative of R_21", &DR_DEPS),
    Variable::derivative(310, "der(R_22)", 210, Some("1/s"), "derivative of R_22", &DR_DEPS),
    Variable::derivative(311, "der(R_23)", 211, Some("1/s"), "derivative of R_23", &DR_DEPS),
    Variable::derivative(312, "der(R_31)", 212, Some("1/s"), "derivative of R_31", &DR_DEPS),
    Variable::derivative(313, "der(R_32)", 213, Some("1/s"), "derivative of R_32", &DR_DEPS),
    Variable::derivative(314, "der(R_33)", 214, Some("1/s"), "derivative of R_33", &DR_DEPS),
    Variable::derivative(315, "der(omega_x)", 215, Some("rad/s2"), "derivative of omega_x", &DW_DEPS),
    Variable::derivative(316, "der(omega_y)", 216, Some("rad/s2"), "derivative of omega_y", &DW_DEPS),
    Variable::derivative(317, "der(omega_z)", 217, Some("rad/s2"), "derivative of omega_z", &DW_DEPS),
];

/// Value references from here on are inputs, outputs and derivatives.
const FIRST_INPUT_VR: ValueReference = 100;

/// The plant instance data: parameters, held inputs, the core plant.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PlantModel {
    params: PlantParams,
    inputs: PlantInputs,
    plant: Plant,
    /// Model Exchange time (Co-Simulation time is the layer's).
    time: f64,
    initialized: bool,
}

impl PlantModel {
    /// The parameter or input stored under `vr`.
    fn slot<'a>(
        params: &'a mut PlantParams,
        inputs: &'a mut PlantInputs,
        vr: ValueReference,
    ) -> Option<&'a mut f64> {
        let b = &mut params.body;
        let r = &mut params.rotor;
        Some(match vr {
            0 => &mut b.m,
            1..=3 => &mut b.j[(vr - 1) as usize],
            4 => &mut b.g,
            5 => &mut r.h_m,
            6 => &mut r.l_m,
            7 => &mut r.h_t,
            8 => &mut r.l_t,
            9 => &mut r.l_b,
            10 => &mut r.m_a,
            11 => &mut r.c_m,
            12 => &mut r.d_m,
            13 => &mut r.c_t,
            14 => &mut r.d_t,
            15..=17 => &mut params.p0[(vr - 15) as usize],
            18..=20 => &mut params.v0[(vr - 18) as usize],
            21..=23 => &mut params.omega0[(vr - 21) as usize],
            24..=26 => &mut params.euler0[(vr - 24) as usize],
            27 => &mut params.mass_drop_time,
            28 => &mut params.mass_drop_fraction,
            29 => &mut params.solver_step,
            100 => &mut inputs.t_m,
            101 => &mut inputs.t_t,
            102 => &mut inputs.a_s,
            103 => &mut inputs.b_s,
            104..=106 => &mut inputs.f_ext[(vr - 104) as usize],
            107..=109 => &mut inputs.tau_ext[(vr - 107) as usize],
            _ => return None,
        })
    }

    /// Before initialisation the states follow the parameters.
    fn sync_initial_state(&mut self) -> Result<(), ModelError> {
        if !self.initialized {
            self.plant = Plant::new(self.params, self.time).map_err(ModelError::from_display)?;
        }
        Ok(())
    }

    fn unknown(vr: ValueReference) -> ModelError {
        ModelError::Computation(format!(
            "heli_plant has no Real variable with value reference {vr}"
        ))
    }
}

impl Model for PlantModel {
    const INFO: ModelInfo = ModelInfo {
        model_name: "HeliPlant",
        model_identifier: "heli_plant",
        description:
            "Model-scaled helicopter (X-Cell 60): 6-DOF rigid body with the full nonlinear \
                      main/tail-rotor force and torque of Zou (2015), eqs. (3)-(7)",
        author: "HeliFMU",
        version: env!("CARGO_PKG_VERSION"),
        variables: VARIABLES,
        start_time: 0.0,
        stop_time: 60.0,
        step_size: 0.001,
        tolerance: 1e-6,
    };
    const NUMBER_OF_STATES: usize = PLANT_STATES;

    fn new() -> Self {
        let params = PlantParams::default();
        PlantModel {
            params,
            inputs: PlantInputs::default(),
            plant: Plant::new(params, 0.0).expect("default parameters are valid"),
            time: 0.0,
            initialized: false,
        }
    }

    fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        if let Some(v) = Self::slot(&mut self.params, &mut self.inputs, vr) {
            return Ok(*v);
        }
        self.sync_initial_state()?;
        let s = &self.plant.state;
        Ok(match vr {
            200..=217 => s.to_vector()[(vr - 200) as usize],
            218 => self.plant.euler().0,
            219 => self.plant.euler().1,
            220 => self.plant.euler().2,
            221 => self.plant.mass(),
            300..=317 => self.plant.derivative(s, &self.inputs).to_vector()[(vr - 300) as usize],
            _ => return Err(Self::unknown(vr)),
        })
    }

    fn check_real(&self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        // Inputs take any finite value (the layer has rejected NaN and inf);
        // only parameters have ranges, checked on a copy.
        if vr >= FIRST_INPUT_VR {
            return Ok(());
        }
        let (mut params, mut inputs) = (self.params, self.inputs);
        let slot = Self::slot(&mut params, &mut inputs, vr).ok_or_else(|| Self::unknown(vr))?;
        *slot = value;
        params.validate().map_err(ModelError::from_display)
    }

    fn set_real(&mut self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        let slot =
            Self::slot(&mut self.params, &mut self.inputs, vr).ok_or_else(|| Self::unknown(vr))?;
        *slot = value;
        Ok(())
    }

    fn exit_initialization(&mut self, t0: f64) -> Result<(), ModelError> {
        self.time = t0;
        self.plant = Plant::new(self.params, t0).map_err(ModelError::from_display)?;
        self.initialized = true;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        // A failed step leaves the plant as it was (the core's contract).
        self.plant
            .do_step(t, h, &self.inputs)
            .map_err(ModelError::from_display)?;
        self.time = t + h;
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(self.plant.state.to_vector().as_slice());
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let v = heli::plant::PlantVector::from_column_slice(x);
        self.plant.state = PlantState::from_vector(&v);
        Ok(())
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        let d = self.plant.derivative(&self.plant.state, &self.inputs);
        dx.copy_from_slice(d.to_vector().as_slice());
        Ok(())
    }

    fn update_discrete_states(&mut self) -> Result<Option<f64>, ModelError> {
        self.plant.handle_events(self.time);
        Ok(self.plant.next_event())
    }

    fn continuous_states_changed(&self) -> bool {
        false
    }

    fn next_time_event(&self) -> Option<f64> {
        self.plant.next_event()
    }
}

fmi2_layer::export_fmu!(PlantModel);
