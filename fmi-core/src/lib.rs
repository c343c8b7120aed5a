//! The FMI plumbing written once for FMI 2.0 and 3.0: the [`Model`] trait an
//! FMU crate implements, the [`variables!`] declarations its table comes
//! from, the state machine, one instance's operations over safe slices,
//! FMU-state snapshots, logging, and what both modelDescription.xml writers
//! share. The C ABIs are the `fmi2` and `fmi3` crates, over this one.
#![deny(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

mod arrays;
pub mod const_str;
#[allow(unsafe_code, clippy::missing_safety_doc)]
pub mod entry;
#[allow(unsafe_code, clippy::missing_safety_doc)]
pub mod guard;
pub mod hash;
pub mod instance;
#[allow(unsafe_code, clippy::missing_safety_doc)]
pub mod intermediate;
pub mod logging;
pub mod machine;
pub mod model;
#[allow(unsafe_code, clippy::missing_safety_doc)]
pub mod snapshot;
pub mod status;
pub mod table;
#[cfg(any(test, feature = "toy"))]
pub mod toy;
pub mod units;
pub mod variable;
pub mod xml;

pub use instance::Instance;
pub use machine::{FmuType, State};
pub use model::{
    spread_seed, DefaultExperiment, InputSource, Model, ModelError, ModelInfo, ModelMessage,
    Terminal,
};
pub use status::Status;
pub use table::guid;
pub use variable::{
    Causality, DependencyKind, Initial, Kind, ValueReference, VarType, Variability, Variable,
};
