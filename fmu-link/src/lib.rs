//! What an FMU binary exports: the FMI functions and the `heli_` helpers.
//!
//! rustc exports every `#[no_mangle]` function of every crate linked into
//! a cdylib, so fmi-sys's `callback_log` (the Rust end of its C logger shim,
//! which an FMU never calls) lands in the export table too, an unprefixed
//! global name that can collide with a host's or another FMU's symbol. On
//! Linux the FMU crates' build script hides it with a version script
//! ([`build_script`]); Windows and macOS cannot subtract from rustc's list on
//! the command line, so build-fmu links those builds through itself
//! ([`link`]), which drops the name from the list rustc writes.

mod linker;
mod version_script;

pub use linker::{link, LINKER_VAR};
pub use version_script::build_script;

/// The one name of fmi-sys that rustc exports besides ours.
pub const FOREIGN_EXPORT: &str = "callback_log";
