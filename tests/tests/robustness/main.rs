//! Hardening of the C ABIs of both real FMUs, through their
//! binaries exactly as a master calls them (on Linux `target/release`, on
//! Windows the DLLs of the packaged archives, see `support::abi::so_path`):
//! the state tables, bad input, FMU state, reset and threads. One suite,
//! run for FMI 2.0 and for FMI 3.0 (`support::abi::fmus`): the tables are data per
//! version, everything else is shared. The layer's own unit tests on a toy
//! model are in `fmi2/tests/abi/`.
//!
//! By concept: [`tables`], [`bad_input`], [`fmu_state`], [`threads`]; the
//! fixtures in `tests/tests/support/abi/` (shared with `fuzz_calls` and
//! `interpolation`).

#[path = "../support/mod.rs"]
mod support;

mod bad_input;
mod fmu_state;
mod tables;
mod threads;

use support::abi::*;

/// Bits of every output after each of `n` steps of `h` from step `k0`
/// (communication points `k h` computed from the step index, so that every
/// run hands the FMU the same times to the last bit).
fn trajectory(inst: &RawInstance<'_>, k0: usize, n: usize, h: f64) -> Vec<Vec<u64>> {
    let outs = inst.fmu().vrs("output");
    let mut v = vec![0.0; outs.len()];
    (0..n)
        .map(|k| {
            let t = (k0 + k) as f64 * h;
            assert_eq!(inst.do_step(t, h), OK, "{:?}", inst.log.all());
            assert_eq!(inst.get_real(&outs, &mut v), OK);
            v.iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

/// The functions that take no instance (or free it).
const NO_INSTANCE: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi3GetVersion",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
];

fn last_error(inst: &RawInstance<'_>) -> String {
    inst.log.errors().pop().unwrap_or_default()
}
