//! `HeliPlantHiFi.fmu` (modelIdentifier `heli_plant_hifi`): the X-Cell 60 of
//! `HeliPlant.fmu` with the higher-fidelity effects of `heli::hifi`
//! (tip-path-plane flapping, thrust lags and limits, fuselage drag with wind
//! and gusts, sensor noise and latency), each switched by a parameter.
//!
//! The parameters, inputs and outputs of HeliPlant.fmu come from
//! `heli-plant-interface`, the rows and field mapping both plants share, so
//! every input and output of HeliPlant.fmu exists here under the same name,
//! value reference, unit, causality and start (`tests/model_description.rs`
//! also checks the XML against `modelDescription/HeliPlant.xml`); the
//! derivatives and the hi-fi rows follow.

use fmi2_layer::model::{Model, ModelError, ModelInfo, ValueReference, Variable};
use fmi2_layer::rows::concat_rows;
use fmi2_layer::units::short::{M, MPS, N, NONE, RAD, RPS, S};
use heli::hifi::{
    HiFiInputs, HiFiParams, HiFiPlant, HiFiState, HiFiVector, SensorParams, Sensors, HIFI_STATES,
};
use heli::plant::PlantState;
use heli_plant_interface::{derivative_rows, ROWS};
use serde::{Deserialize, Serialize};

/// der(v) depends on v (drag), R, the rotor inputs (when their lags are off),
/// F_ext, the wind and the rotor states.
const DV_DEPS: [ValueReference; 26] = [
    203, 204, 205, 206, 207, 208, 209, 210, 211, 212, 213, 214, 100, 101, 102, 103, 104, 105, 106,
    110, 111, 112, 222, 223, 224, 225,
];
/// der(ω) depends on ω, the rotor inputs and states and τ_ext.
const DW_DEPS: [ValueReference; 14] = [
    215, 216, 217, 100, 101, 102, 103, 107, 108, 109, 222, 223, 224, 225,
];

/// der(x) of HeliPlant's 18 states (der(v), der(ω) with the dependencies above).
const DERIVATIVES: [Variable; 18] = derivative_rows(&DV_DEPS, &DW_DEPS);

/// HeliPlant.fmu's 80 rows: the plant interface, then the derivatives.
const COMMON: [Variable; 80] = concat_rows(ROWS, DERIVATIVES);

/// The hi-fi plant's own rows: effect parameters, wind inputs, gusts, rotor states.
#[rustfmt::skip]
const EXTRA: [Variable; 36] = [
    Variable::parameter(30, "rho", 1.225, Some("kg/m3"), "air density rho (Gavrilets 2003)"),
    Variable::parameter(31, "Omega_mr", 167.0, RPS, "main-rotor speed Omega, for tau_e = 16/(gamma_fb Omega)"),
    Variable::parameter(32, "gamma_fb", 0.8, NONE, "Lock number of the stabilizer bar gamma_fb [1]"),
    Variable::parameter(33, "flap_tau_scale", 1.0, NONE, "multiplier of the flapping time constant tau_e = 16/(gamma_fb Omega) = 0.12 s (0 disables the flapping dynamics) [1]"),
    Variable::parameter(34, "flap_max", 0.35, RAD, "flapping limit |a_s|, |b_s| (0 disables)"),
    Variable::parameter(35, "tau_T_m", 0.04, S, "main-rotor thrust lag (Pitt-Peters inflow at hover; 0 disables)"),
    Variable::parameter(36, "tau_T_t", 0.02, S, "tail-rotor thrust lag (pitch servo; 0 disables)"),
    Variable::parameter(37, "T_m_max", 160.0, N, "main-rotor thrust limit |T_m| (0 disables)"),
    Variable::parameter(38, "T_t_max", 25.0, N, "tail-rotor thrust limit |T_t| (0 disables)"),
    Variable::parameter(39, "S_x", 0.1, Some("m2"), "fuselage drag area, body x (0 disables)"),
    Variable::parameter(40, "S_y", 0.22, Some("m2"), "fuselage drag area, body y (0 disables)"),
    Variable::parameter(41, "S_z", 0.15, Some("m2"), "fuselage drag area, body z (0 disables)"),
    Variable::parameter(42, "turb_sigma", 0.0, MPS, "gust standard deviation per earth axis (0 disables turbulence)"),
    Variable::parameter(43, "turb_tau", 1.0, S, "gust correlation time (first-order Gauss-Markov)"),
    Variable::parameter(44, "turb_dt", 0.01, S, "gust sample interval; gusts are constant in between (time events)"),
    Variable::integer_parameter(45, "turb_seed", 1, 0, i32::MAX, "seed of the gust sequence"),
    Variable::parameter(46, "noise_p", 0.0, M, "position noise standard deviation (Co-Simulation only; 0 disables)"),
    Variable::parameter(47, "noise_v", 0.0, MPS, "velocity noise standard deviation (Co-Simulation only; 0 disables)"),
    Variable::parameter(48, "noise_att", 0.0, RAD, "attitude noise standard deviation, R exp(delta^x) (Co-Simulation only; 0 disables)"),
    Variable::parameter(49, "noise_omega", 0.0, RPS, "body-rate noise standard deviation (Co-Simulation only; 0 disables)"),
    Variable::parameter(50, "latency", 0.0, S, "output latency, quantised to communication points (Co-Simulation only; 0 disables)"),
    Variable::integer_parameter(51, "noise_seed", 2, 0, i32::MAX, "seed of the sensor noise"),
    Variable::input(110, "wind_x", 0.0, MPS, "wind velocity x, earth frame"),
    Variable::input(111, "wind_y", 0.0, MPS, "wind velocity y, earth frame"),
    Variable::input(112, "wind_z", 0.0, MPS, "wind velocity z (up), earth frame"),
    Variable::output(226, "gust_x", MPS, "turbulence gust x, earth frame (piecewise constant)", &[]),
    Variable::output(227, "gust_y", MPS, "turbulence gust y, earth frame (piecewise constant)", &[]),
    Variable::output(228, "gust_z", MPS, "turbulence gust z, earth frame (piecewise constant)", &[]),
    Variable::local(222, "a_flap", RAD, "tip-path-plane flapping a (state; the limited a_s when the flapping dynamics are off)"),
    Variable::local(223, "b_flap", RAD, "tip-path-plane flapping b (state; the limited b_s when the flapping dynamics are off)"),
    Variable::local(224, "T_m_rotor", N, "main-rotor thrust acting (state; the limited T_m when its lag is off)"),
    Variable::local(225, "T_t_rotor", N, "tail-rotor thrust acting (state; the limited T_t when its lag is off)"),
    Variable::derivative(318, "der(a_flap)", 222, Some("rad/s"), "derivative of a_flap", &[222, 102]),
    Variable::derivative(319, "der(b_flap)", 223, Some("rad/s"), "derivative of b_flap", &[223, 103]),
    Variable::derivative(320, "der(T_m_rotor)", 224, Some("N/s"), "derivative of T_m_rotor", &[224, 100]),
    Variable::derivative(321, "der(T_t_rotor)", 225, Some("N/s"), "derivative of T_t_rotor", &[225, 101]),
];

const ALL: [Variable; 116] = concat_rows(COMMON, EXTRA);
/// The table: HeliPlant's rows, then the hi-fi rows.
pub const VARIABLES: &[Variable] = &ALL;
/// How many leading rows are HeliPlant's.
pub const HELI_PLANT_ROWS: usize = COMMON.len();

/// The hi-fi plant instance data: parameters, held inputs, the core plant and
/// the sensors.
#[derive(Debug, Serialize, Deserialize)]
pub struct PlantHiFiModel {
    params: HiFiParams,
    sensor_params: SensorParams,
    inputs: HiFiInputs,
    plant: HiFiPlant,
    sensors: Sensors,
    /// Model Exchange time (Co-Simulation time is the layer's).
    time: f64,
    initialized: bool,
    /// Co-Simulation has stepped: outputs are the sensors' (noise, latency).
    /// Model Exchange never steps, so its outputs are the true states.
    stepped: bool,
}

impl Clone for PlantHiFiModel {
    fn clone(&self) -> Self {
        PlantHiFiModel {
            params: self.params,
            sensor_params: self.sensor_params,
            inputs: self.inputs,
            plant: self.plant.clone(),
            sensors: self.sensors.clone(),
            time: self.time,
            initialized: self.initialized,
            stepped: self.stepped,
        }
    }

    /// Field by field, so the sensors' history buffer is reused: saving an
    /// FMU state into an existing one does not allocate.
    fn clone_from(&mut self, source: &Self) {
        self.params = source.params;
        self.sensor_params = source.sensor_params;
        self.inputs = source.inputs;
        self.plant.clone_from(&source.plant);
        self.sensors.clone_from(&source.sensors);
        self.time = source.time;
        self.initialized = source.initialized;
        self.stepped = source.stepped;
    }
}

impl PlantHiFiModel {
    /// The Real parameter or input stored under `vr`.
    fn slot<'a>(
        params: &'a mut HiFiParams,
        sensors: &'a mut SensorParams,
        inputs: &'a mut HiFiInputs,
        vr: ValueReference,
    ) -> Option<&'a mut f64> {
        if let Some(v) = heli_plant_interface::slot(&mut params.plant, &mut inputs.plant, vr) {
            return Some(v);
        }
        Some(match vr {
            30 => &mut params.rho,
            31 => &mut params.omega_mr,
            32 => &mut params.gamma_fb,
            33 => &mut params.flap_tau_scale,
            34 => &mut params.flap_max,
            35 => &mut params.tau_t_m,
            36 => &mut params.tau_t_t,
            37 => &mut params.t_m_max,
            38 => &mut params.t_t_max,
            39..=41 => &mut params.drag_area[(vr - 39) as usize],
            42 => &mut params.turb_sigma,
            43 => &mut params.turb_tau,
            44 => &mut params.turb_dt,
            46 => &mut sensors.noise_p,
            47 => &mut sensors.noise_v,
            48 => &mut sensors.noise_att,
            49 => &mut sensors.noise_omega,
            50 => &mut sensors.latency,
            110..=112 => &mut inputs.wind[(vr - 110) as usize],
            _ => return None,
        })
    }

    /// The Integer parameter (a seed) stored under `vr`.
    fn seed<'a>(
        params: &'a mut HiFiParams,
        sensors: &'a mut SensorParams,
        vr: ValueReference,
    ) -> Option<&'a mut u32> {
        match vr {
            45 => Some(&mut params.turb_seed),
            51 => Some(&mut sensors.seed),
            _ => None,
        }
    }

    fn validate(params: &HiFiParams, sensors: &SensorParams) -> Result<(), ModelError> {
        params.validate().map_err(ModelError::from_display)?;
        sensors.validate().map_err(ModelError::from_display)
    }

    fn start(&mut self, t0: f64) -> Result<(), ModelError> {
        Self::validate(&self.params, &self.sensor_params)?;
        self.plant =
            HiFiPlant::new(self.params, t0, &self.inputs).map_err(ModelError::from_display)?;
        self.sensors = Sensors::new(self.sensor_params, t0, &self.plant.state.body);
        self.stepped = false;
        Ok(())
    }

    /// Before initialisation the states follow the parameters and inputs.
    fn sync_initial_state(&mut self) -> Result<(), ModelError> {
        if !self.initialized {
            self.start(self.time)?;
        }
        Ok(())
    }

    /// What the outputs report: the sensors after a Co-Simulation step, else
    /// the truth.
    fn measured(&self) -> &PlantState {
        if self.stepped {
            &self.sensors.measured
        } else {
            &self.plant.state.body
        }
    }

    fn unknown(vr: ValueReference) -> ModelError {
        ModelError::Computation(format!(
            "heli_plant_hifi has no variable of that type with value reference {vr}"
        ))
    }
}

impl Model for PlantHiFiModel {
    const INFO: ModelInfo = ModelInfo {
        model_name: "HeliPlantHiFi",
        model_identifier: "heli_plant_hifi",
        description: "Higher-fidelity model-scaled helicopter (X-Cell 60, Gavrilets 2003): \
                      HeliPlant's rigid body and rotor plus tip-path-plane flapping dynamics, \
                      thrust lags and limits, fuselage drag with wind and gusts, sensor noise \
                      and latency, each switchable",
        author: "HeliFMU",
        version: env!("CARGO_PKG_VERSION"),
        variables: VARIABLES,
        start_time: 0.0,
        stop_time: 60.0,
        step_size: 0.001,
        tolerance: 1e-6,
    };
    const NUMBER_OF_STATES: usize = HIFI_STATES;

    fn new() -> Self {
        let params = HiFiParams::default();
        let inputs = HiFiInputs::default();
        let plant = HiFiPlant::new(params, 0.0, &inputs).expect("default parameters are valid");
        let sensor_params = SensorParams::default();
        PlantHiFiModel {
            params,
            sensor_params,
            inputs,
            sensors: Sensors::new(sensor_params, 0.0, &plant.state.body),
            plant,
            time: 0.0,
            initialized: false,
            stepped: false,
        }
    }

    fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        if let Some(v) = Self::slot(
            &mut self.params,
            &mut self.sensor_params,
            &mut self.inputs,
            vr,
        ) {
            return Ok(*v);
        }
        self.sync_initial_state()?;
        let y = self.measured();
        if let Some(out) = heli_plant_interface::output(y, || self.plant.mass(), vr) {
            return Ok(out);
        }
        let (flap, thrust) = self.plant.rotor(&self.plant.state, &self.inputs.plant);
        Ok(match vr {
            222 => flap.x,
            223 => flap.y,
            224 => thrust.x,
            225 => thrust.y,
            226..=228 => self.plant.gust.value[(vr - 226) as usize],
            300..=321 => self
                .plant
                .derivative(&self.plant.state, &self.inputs)
                .to_vector()[(vr - 300) as usize],
            _ => return Err(Self::unknown(vr)),
        })
    }

    fn check_real(&self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        // Only parameters come here (the layer checks inputs); their ranges
        // are checked on a copy.
        let (mut params, mut sensors, mut inputs) = (self.params, self.sensor_params, self.inputs);
        let slot = Self::slot(&mut params, &mut sensors, &mut inputs, vr)
            .ok_or_else(|| Self::unknown(vr))?;
        *slot = value;
        Self::validate(&params, &sensors)
    }

    fn set_real(&mut self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        let slot = Self::slot(
            &mut self.params,
            &mut self.sensor_params,
            &mut self.inputs,
            vr,
        )
        .ok_or_else(|| Self::unknown(vr))?;
        *slot = value;
        Ok(())
    }

    fn get_integer(&mut self, vr: ValueReference) -> Result<i32, ModelError> {
        let seed = Self::seed(&mut self.params, &mut self.sensor_params, vr)
            .ok_or_else(|| Self::unknown(vr))?;
        Ok(*seed as i32)
    }

    fn check_integer(&self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        let (mut params, mut sensors) = (self.params, self.sensor_params);
        Self::seed(&mut params, &mut sensors, vr).ok_or_else(|| Self::unknown(vr))?;
        if value < 0 {
            return Err(ModelError::InvalidValue {
                name: if vr == 45 { "turb_seed" } else { "noise_seed" },
                value: value as f64,
                reason: "a seed must be >= 0",
            });
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        let seed = Self::seed(&mut self.params, &mut self.sensor_params, vr)
            .ok_or_else(|| Self::unknown(vr))?;
        *seed = value as u32;
        Ok(())
    }

    fn exit_initialization(&mut self, t0: f64) -> Result<(), ModelError> {
        self.time = t0;
        self.start(t0)?;
        self.initialized = true;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        // A failed step leaves the plant as it was (the core's contract).
        self.plant
            .do_step(t, h, &self.inputs)
            .map_err(ModelError::from_display)?;
        self.sensors.sample(t + h, &self.plant.state.body);
        self.stepped = true;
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
        self.plant.state = HiFiState::from_vector(&HiFiVector::from_column_slice(x));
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

fmi2_layer::export_fmu!(PlantHiFiModel);
