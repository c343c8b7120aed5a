//! `HeliPlantHiFi.fmu` (modelIdentifier `heli_plant_hifi`): the X-Cell 60 of
//! `HeliPlant.fmu` with the higher-fidelity effects of `heli::hifi`
//! (tip-path-plane flapping, thrust lags and limits, fuselage drag with wind
//! and gusts, sensor noise and latency), each switched by a parameter.
//!
//! The parameters, inputs and outputs of HeliPlant.fmu come from
//! `plant-interface`, the declarations both plants share, so
//! every input and output of HeliPlant.fmu exists here under the same name,
//! value reference, unit, causality and start (`tests/model_description.rs`
//! also checks the XML against `modelDescription/HeliPlant.xml`); the
//! derivatives and the hi-fi rows follow. `plant_interface::PlantModel`
//! is the model over `heli::hifi::HiFiPlant`; this crate adds the
//! [`Sensing`] and the hi-fi rows.

use fmi_core::{ValueReference, Variable};
use heli::hifi::{
    HiFiCoordinates, HiFiInputs, HiFiParams, HiFiPlant, SensorParams, Sensors, HIFI_COORDINATES,
};
use heli::plant::{PlantState, PLANT_COORDINATES};
use heli::{HeliError, Real};
use nalgebra::{Vector2, Vector3};
use plant_interface::Extras;
use serde::{Deserialize, Serialize};

plant_interface::state_derivatives! {
    // der(v) depends on v (drag), R, the rotor inputs (when their lags are
    // off), F_ext, the wind and the rotor states.
    v: &["v", "q", "rotor", "force", "wind", "rotor_states"],
    omega: &["omega", "rotor", "torque", "rotor_states"],
}

/// The gust at the start: turb_sigma times the seed's first normal sample
/// (`heli::hifi` Gust::new; the next sample is after the start).
const GUST0: &[&str] = &["turb_sigma", "turb_seed"];

fmi_core::variables! {
    /// The effects' parameters.
    pub mod effects: parameter(p: HiFiParams) {
        30 "rho" "kg/m3" "air density rho (Gavrilets 2003)" => p.rho;
        31 "Omega_mr" "rad/s" "main-rotor speed Omega, for tau_e = 16/(gamma_fb Omega)" => p.omega_mr;
        32 "gamma_fb" "" "Lock number of the stabilizer bar gamma_fb [1]" => p.gamma_fb;
        33 "flap_tau_scale" "" "multiplier of the flapping time constant tau_e = 16/(gamma_fb Omega) = 0.12 s (0 disables the flapping dynamics) [1]" => p.flap_tau_scale;
        34 "flap_max" "rad" "flapping limit |a_s|, |b_s| (0 disables)" => p.flap_max;
        35 "tau_T_m" "s" "main-rotor thrust lag (Pitt-Peters inflow at hover; 0 disables)" => p.tau_t_m;
        36 "tau_T_t" "s" "tail-rotor thrust lag (pitch servo; 0 disables)" => p.tau_t_t;
        37 "T_m_max" "N" "main-rotor thrust limit |T_m| (0 disables)" => p.t_m_max;
        38 "T_t_max" "N" "tail-rotor thrust limit |T_t| (0 disables)" => p.t_t_max;
        39 "S_x" "m2" "fuselage drag area, body x (0 disables)" => p.drag_area.x;
        40 "S_y" "m2" "fuselage drag area, body y (0 disables)" => p.drag_area.y;
        41 "S_z" "m2" "fuselage drag area, body z (0 disables)" => p.drag_area.z;
        42 "turb_sigma" "m/s" "gust standard deviation per earth axis (0 disables turbulence)" => p.turb_sigma;
        43 "turb_tau" "s" "gust correlation time (first-order Gauss-Markov)" => p.turb_tau;
        44 "turb_dt" "s" "gust sample interval; gusts are constant in between (time events)" => p.turb_dt;
        45 "turb_seed" int(0, i32::MAX) "seed of the gust sequence" => u32: p.turb_seed;
    }

    /// The sensors' parameters (Co-Simulation only).
    pub mod sensors: parameter(p: SensorParams) {
        46 "noise_p" "m" "position noise standard deviation (Co-Simulation only; 0 disables)" => p.noise_p;
        47 "noise_v" "m/s" "velocity noise standard deviation (Co-Simulation only; 0 disables)" => p.noise_v;
        48 "noise_att" "rad" "attitude noise standard deviation, R exp(delta^x) (Co-Simulation only; 0 disables)" => p.noise_att;
        49 "noise_omega" "rad/s" "body-rate noise standard deviation (Co-Simulation only; 0 disables)" => p.noise_omega;
        50 "latency" "s" "output latency, quantised to communication points (Co-Simulation only; 0 disables)" => p.latency;
        51 "noise_seed" int(0, i32::MAX) "seed of the sensor noise" => u32: p.seed;
    }

    /// The wind.
    pub mod wind: input(u: HiFiInputs) {
        110 "wind_x" "m/s" "wind velocity x, earth frame" in "wind" => u.wind.x;
        111 "wind_y" "m/s" "wind velocity y, earth frame" in "wind" => u.wind.y;
        112 "wind_z" "m/s" "wind velocity z (up), earth frame" in "wind" => u.wind.z;
    }

    /// The gust of the turbulence.
    pub mod gust: output<T: Real>(g: &Vector3<T>) {
        226 "gust_x" "m/s" "turbulence gust x, earth frame (piecewise constant)" deps(&[]) init(GUST0) => g.x;
        227 "gust_y" "m/s" "turbulence gust y, earth frame (piecewise constant)" deps(&[]) init(GUST0) => g.y;
        228 "gust_z" "m/s" "turbulence gust z, earth frame (piecewise constant)" deps(&[]) init(GUST0) => g.z;
    }

    /// The rotor's states: the flapping (a, b) and thrusts acting.
    pub mod rotor: local<T: Real>(flap: &Vector2<T>, thrust: &Vector2<T>) {
        222 "a_flap" "rad" "tip-path-plane flapping a (state; the limited a_s when the flapping dynamics are off)" in "rotor_states" => flap.x;
        223 "b_flap" "rad" "tip-path-plane flapping b (state; the limited b_s when the flapping dynamics are off)" in "rotor_states" => flap.y;
        224 "T_m_rotor" "N" "main-rotor thrust acting (state; the limited T_m when its lag is off)" in "rotor_states" => thrust.x;
        225 "T_t_rotor" "N" "tail-rotor thrust acting (state; the limited T_t when its lag is off)" in "rotor_states" => thrust.y;
    }

    /// der(x) of the rotor's states.
    pub mod rotor_derivatives: derivative<T: Real>(d: &HiFiCoordinates<T>) {
        318 der("a_flap") "rad/s" deps(&["a_flap", "a_s"]) => d[PLANT_COORDINATES];
        319 der("b_flap") "rad/s" deps(&["b_flap", "b_s"]) => d[PLANT_COORDINATES + 1];
        320 der("T_m_rotor") "N/s" deps(&["T_m_rotor", "T_m"]) => d[PLANT_COORDINATES + 2];
        321 der("T_t_rotor") "N/s" deps(&["T_t_rotor", "T_t"]) => d[PLANT_COORDINATES + 3];
    }
}

/// How many leading rows are HeliPlant's: its whole interface, unchanged.
pub const HELI_PLANT_ROWS: usize = plant_interface::INTERFACE_ROWS + derivatives::ROWS.len();

/// The table: HeliPlant's rows, then the hi-fi rows.
pub const VARIABLES: &[Variable] = &plant_interface::table![
    derivatives::ROWS,
    effects::ROWS,
    sensors::ROWS,
    wind::ROWS,
    gust::ROWS,
    rotor::ROWS,
    rotor_derivatives::ROWS,
];

/// What the model description says the FMU is.
const DESCRIPTION: &str = "Higher-fidelity model-scaled helicopter (X-Cell 60, Gavrilets 2003): \
                           HeliPlant's rigid body and rotor plus tip-path-plane flapping \
                           dynamics, thrust lags and limits, fuselage drag with wind and gusts, \
                           sensor noise and latency, each switchable";

plant_interface::plant_fmu! {
    /// `HeliPlantHiFi.fmu`: the hi-fi physics with its sensors.
    HeliPlantHiFi(HiFiPlant, Sensing; HIFI_COORDINATES) =
        PlantHiFiModel("HeliPlantHiFi", "heli_plant_hifi", DESCRIPTION, VARIABLES)
}

/// The sensors and their parameters; the effects' parameters and the wind
/// are the physics' own (`HiFiParams`, `HiFiInputs`).
#[derive(Debug, Serialize, Deserialize)]
pub struct Sensing {
    params: SensorParams,
    sensors: Sensors,
    /// Co-Simulation has stepped: outputs are the sensors' (noise, latency).
    /// Model Exchange never steps, so its outputs are the true states.
    stepped: bool,
}

impl Clone for Sensing {
    fn clone(&self) -> Self {
        Sensing {
            params: self.params,
            sensors: self.sensors.clone(),
            stepped: self.stepped,
        }
    }

    /// Field by field, so the sensors' history buffer is reused: saving an
    /// FMU state into an existing one does not allocate.
    fn clone_from(&mut self, source: &Self) {
        self.params = source.params;
        self.sensors.clone_from(&source.sensors);
        self.stepped = source.stepped;
    }
}

impl Extras<HiFiPlant> for Sensing {
    fn new(plant: &HiFiPlant) -> Self {
        let params = SensorParams::default();
        Sensing {
            params,
            sensors: Sensors::new(params, 0.0, &plant.state.body),
            stepped: false,
        }
    }

    fn validate(&self) -> Result<(), HeliError> {
        self.params.validate()
    }

    fn start(&mut self, t0: f64, plant: &HiFiPlant) {
        self.sensors = Sensors::new(self.params, t0, &plant.state.body);
        self.stepped = false;
    }

    fn stepped(&mut self, t: f64, plant: &HiFiPlant) {
        self.sensors.sample(t, &plant.state.body);
        self.stepped = true;
    }

    /// The sensors after a Co-Simulation step, else the truth.
    fn measured<'a>(&'a self, plant: &'a HiFiPlant) -> &'a PlantState {
        if self.stepped {
            &self.sensors.measured
        } else {
            &plant.state.body
        }
    }

    fn get_real(&self, params: &HiFiParams, u: &HiFiInputs, vr: ValueReference) -> Option<f64> {
        effects::get(params, vr)
            .or_else(|| sensors::get(&self.params, vr))
            .or_else(|| wind::get(u, vr))
    }

    fn set_real(
        &mut self,
        params: &mut HiFiParams,
        u: &mut HiFiInputs,
        vr: ValueReference,
        value: f64,
    ) -> bool {
        if effects::contains(vr) {
            effects::set(params, vr, value)
        } else if sensors::contains(vr) {
            sensors::set(&mut self.params, vr, value)
        } else {
            wind::set(u, vr, value)
        }
    }

    fn get_integer(&self, params: &HiFiParams, vr: ValueReference) -> Option<i32> {
        effects::get_integer(params, vr).or_else(|| sensors::get_integer(&self.params, vr))
    }

    fn set_integer(
        &mut self,
        params: &mut HiFiParams,
        vr: ValueReference,
        value: i32,
    ) -> Option<()> {
        effects::set_integer(params, vr, value)
            .or_else(|| sensors::set_integer(&mut self.params, vr, value))
    }

    fn input_slot(u: &mut HiFiInputs, vr: ValueReference) -> Option<&mut f64> {
        wind::slot(u, vr)
    }

    /// The rotor's states and the gust; the gust is piecewise constant, so
    /// its derivative is 0.
    fn value<T: Real>(
        plant: &HiFiPlant,
        x: &heli::hifi::HiFiState<T>,
        u: &HiFiInputs<T>,
        vr: ValueReference,
    ) -> Option<T> {
        let (flap, thrust) = plant.rotor(x, &u.plant);
        rotor::get(&flap, &thrust, vr).or_else(|| gust::get(&plant.gust.value.map(T::lift), vr))
    }
}
