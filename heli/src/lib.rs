//! HeliFMU core: the model-scaled helicopter and the adaptive trajectory
//! tracking controller of Zou, "Adaptive trajectory tracking control approach
//! for a model-scaled helicopter", Nonlinear Dynamics (2015). Equation numbers
//! in comments are the paper's. No FMI here.
//!
//! Without the default feature `std` (and with `libm`) the controller, its
//! parameters, the reference trajectories, SO(3) and RK4 build for a
//! microcontroller: no heap, no I/O; the plants, `sim` and the dual numbers
//! need `std`.
#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "heli without its `std` feature needs the `libm` feature (the f64 functions core lacks)"
);

pub mod controller;
pub mod error;
pub mod float;
#[cfg(feature = "std")]
pub mod hifi;
pub mod integrator;
pub mod params;
#[cfg(feature = "std")]
pub mod plant;
pub mod real;
#[cfg(feature = "std")]
pub mod sim;
pub mod so3;
pub mod tanh;
mod tanh_grid;
pub mod trajectory;

pub use controller::{ControlOutput, Controller, ControllerState, Measurement};
pub use error::HeliError;
pub use params::{ControllerParams, Gains, PlantParams, ReferenceKind, RigidBody, Rotor};
#[cfg(feature = "std")]
pub use plant::{Coordinates, Physics, Plant, PlantInputs, PlantState};
#[cfg(feature = "std")]
pub use real::Dual64;
pub use real::Real;
pub use trajectory::RefPoint;
