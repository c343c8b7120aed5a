//! `HeliPlant.fmu` (modelIdentifier `heli_plant`): the model-scaled
//! helicopter of SPEC §3 as an FMI 2.0 Co-Simulation and Model Exchange FMU.
//! This crate is the variable table and the `Model` impl over `heli::Plant`;
//! the FMI layer does the rest.

use fmi2_layer::model::{Model, ModelError, ModelInfo, ValueReference, Variable};
use fmi2_layer::rows::concat_rows;
use heli::plant::{Plant, PlantInputs, PlantState, PLANT_STATES};
use heli::PlantParams;
use heli_plant_interface::{derivative_rows, output, slot, ROWS};
use serde::{Deserialize, Serialize};

/// der(v) depends on R, the rotor inputs and F_ext.
const DV_DEPS: [ValueReference; 16] = [
    206, 207, 208, 209, 210, 211, 212, 213, 214, 100, 101, 102, 103, 104, 105, 106,
];
/// der(ω) depends on ω, the rotor inputs and τ_ext.
const DW_DEPS: [ValueReference; 10] = [215, 216, 217, 100, 101, 102, 103, 107, 108, 109];

/// der(x) of the 18 states p, v, R, ω.
const DERIVATIVES: [Variable; 18] = derivative_rows(&DV_DEPS, &DW_DEPS);

const TABLE: [Variable; 80] = concat_rows(ROWS, DERIVATIVES);
/// The table: the plant interface's rows, then the derivatives.
pub const VARIABLES: &[Variable] = &TABLE;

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
    /// Before initialisation the states follow the parameters.
    fn sync_initial_state(&mut self) -> Result<(), ModelError> {
        if !self.initialized {
            self.plant = Plant::new(self.params, self.time).map_err(ModelError::from_display)?;
        }
        Ok(())
    }

    /// Parameters, inputs, derivatives, and outputs before initialisation.
    #[inline(never)]
    fn get_other_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        if let Some(v) = slot(&mut self.params, &mut self.inputs, vr) {
            return Ok(*v);
        }
        self.sync_initial_state()?;
        let s = &self.plant.state;
        if let Some(y) = output(s, || self.plant.mass(), vr) {
            return Ok(y);
        }
        match vr {
            300..=317 => {
                Ok(self.plant.derivative(s, &self.inputs).to_vector()[(vr - 300) as usize])
            }
            _ => Err(Self::unknown(vr)),
        }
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

    // Inlined into fmi2GetReal's loop: one jump table per output read.
    #[inline(always)]
    fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        // The outputs, read every step, first and without the rest inlined.
        if self.initialized {
            if let Some(y) = output(&self.plant.state, || self.plant.mass(), vr) {
                return Ok(y);
            }
        }
        self.get_other_real(vr)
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
        let slot = slot(&mut self.params, &mut self.inputs, vr).ok_or_else(|| Self::unknown(vr))?;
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
