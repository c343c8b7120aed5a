//! Shared plumbing of the benchmarks: where the built libraries are and the
//! quick-mode switch. The C-ABI master itself is the FMI layer's
//! `fmi2_layer::master` (all `unsafe` stays in the FMI layer).

use std::path::{Path, PathBuf};

pub use fmi2_layer::master::*;

/// `BENCH_QUICK=1` (or any non-empty value other than `0`): tiny runs for CI.
pub fn quick() -> bool {
    std::env::var("BENCH_QUICK").is_ok_and(|v| !v.is_empty() && v != "0")
}

/// Where the built `.so` files are: `HELI_LIB_DIR`, else `target/release`
/// of this workspace.
pub fn lib_dir() -> PathBuf {
    match std::env::var_os("HELI_LIB_DIR") {
        Some(d) => PathBuf::from(d),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/release"),
    }
}

pub fn controller_path() -> PathBuf {
    lib_dir().join("libheli_controller.so")
}

pub fn plant_path() -> PathBuf {
    lib_dir().join("libheli_plant.so")
}
