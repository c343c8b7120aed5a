//! `HeliPlant.fmu` (modelIdentifier `heli_plant`): the model-scaled
//! helicopter of docs/model.md §3 as an FMI 2.0 and FMI 3.0 Co-Simulation
//! and Model Exchange FMU (one binary).
//! This crate is the variable table and the identity of `heli::Plant`;
//! `plant_interface::PlantModel` and the FMI layers do the rest.

use fmi_core::Variable;
use heli::plant::{Plant, PLANT_COORDINATES};
use plant_interface::NoExtras;

plant_interface::state_derivatives! {
    v: &["q", "rotor", "force"],
    omega: &["omega", "rotor", "torque"],
}

/// The table: the plant interface's rows, then the derivatives.
pub const VARIABLES: &[Variable] = &plant_interface::table![derivatives::ROWS];

/// What the model description says the FMU is.
const DESCRIPTION: &str = "Model-scaled helicopter (X-Cell 60): 6-DOF rigid body with the full \
                           nonlinear main/tail-rotor force and torque of Zou (2015), eqs. (3)-(7)";

plant_interface::plant_fmu! {
    /// `HeliPlant.fmu`: the paper's plant, nothing beyond the plant interface.
    HeliPlant(Plant, NoExtras; PLANT_COORDINATES) =
        PlantModel("HeliPlant", "heli_plant", DESCRIPTION, VARIABLES)
}
