//! HeliFMU core: the model-scaled helicopter and the adaptive trajectory
//! tracking controller of Zou, "Adaptive trajectory tracking control approach
//! for a model-scaled helicopter", Nonlinear Dynamics (2015). Equation numbers
//! in comments are the paper's. No FMI here.

pub mod controller;
pub mod error;
pub mod hifi;
pub mod integrator;
pub mod params;
pub mod plant;
pub mod real;
pub mod sim;
pub mod so3;
pub mod tanh;
mod tanh_grid;
pub mod trajectory;

pub use controller::{ControlOutput, Controller, ControllerState, Measurement};
pub use error::HeliError;
pub use params::{ControllerParams, Gains, PlantParams, ReferenceKind, RigidBody, Rotor};
pub use plant::{Coordinates, Physics, Plant, PlantInputs, PlantState};
pub use real::{Dual64, Real};
pub use trajectory::RefPoint;
