//! The FMI 2.0 C ABI written once over the [`Model`] trait: state machine,
//! logging, FMU state and modelDescription.xml. An FMU crate provides a
//! variable table and a `Model` implementation and invokes [`export_fmu!`].
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

pub mod export;
pub mod instance;
pub mod library;
pub mod logging;
pub mod master;
pub mod model;
pub mod rows;
pub mod state;
pub mod table;
pub mod testing;
pub mod units;
pub mod xml;

/// The FMI 2.0 C types used by the generated symbols.
pub use fmi_sys::fmi2 as sys;

pub use model::*;
pub use xml::{guid, model_description};
