//! Loading and driving FMU binaries through their C ABI, as a master does,
//! one concept a module, each importing only those listed before it:
//! the library loader and its symbol types ([`library`], on `libloading`),
//! the two versions ([`version`]) and the codes they share ([`codes`]),
//! each version's function table ([`fns2`], [`fns3`]), the instances'
//! recording logger ([`recorder`]), the one reader of our modelDescription.xml ([`model_description`]), an FMU binary and its
//! instances over either table as safe calls that can also pass what a
//! careless master passes ([`raw`]; its Model Exchange calls in
//! `model_exchange`), a packaged `.fmu` unpacked
//! ([`archive`]), the benchmarks' master ([`master`]), the fuzz driver
//! ([`fuzz`]), and the checks every FMU crate runs on itself ([`testkit`],
//! [`alloc`]). Never linked into an FMU: the FMU crates take it as a
//! dev-dependency.
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

pub mod alloc;
pub mod archive;
pub mod codes;
pub mod fns2;
pub mod fns3;
pub mod fuzz;
pub mod intermediate;
pub mod library;
pub mod master;
pub mod model_description;
mod model_exchange;
pub mod raw;
pub mod recorder;
pub mod testkit;
pub mod version;

/// The FMI 2.0 C types.
pub use fmi_sys::fmi2 as sys2;
/// The FMI 3.0 C types.
pub use fmi_sys::fmi3 as sys3;
/// The crates whose function lists `linked_fns2!` and `linked_fns3!` expand.
#[doc(hidden)]
pub use {fmi2, fmi3};
