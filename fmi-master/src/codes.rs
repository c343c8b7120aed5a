//! The codes every call of either FMI version takes or returns, named once
//! for both: the status (fmi2Status and fmi3Status number OK..Fatal alike),
//! the interface type, and the instance and FMU-state pointers (FMI 2.0's
//! fmi2Component and fmi2FMUstate, FMI 3.0's fmi3Instance and fmi3FMUState).
//! Each is checked against both versions' headers at compile time.

use std::ffi::{c_uint, c_void};

use crate::{sys2, sys3};

/// A status of either version.
pub type Status = c_uint;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

const _: () = {
    let fmi2 = [
        sys2::fmi2Status_fmi2OK,
        sys2::fmi2Status_fmi2Warning,
        sys2::fmi2Status_fmi2Discard,
        sys2::fmi2Status_fmi2Error,
        sys2::fmi2Status_fmi2Fatal,
    ];
    let fmi3 = [
        sys3::fmi3Status_fmi3OK,
        sys3::fmi3Status_fmi3Warning,
        sys3::fmi3Status_fmi3Discard,
        sys3::fmi3Status_fmi3Error,
        sys3::fmi3Status_fmi3Fatal,
    ];
    let ours = [OK, WARNING, DISCARD, ERROR, FATAL];
    let mut i = 0;
    while i < ours.len() {
        assert!(fmi2[i] == ours[i] && fmi3[i] == ours[i]);
        i += 1;
    }
};

/// The interface an instance is made for: FMI 2.0 passes it to
/// fmi2Instantiate (so a master can also pass one that is neither), FMI 3.0
/// chooses its instantiate function by it.
pub type InterfaceType = c_uint;
/// Model Exchange.
pub const ME: InterfaceType = 0;
/// Co-Simulation.
pub const CS: InterfaceType = 1;

const _: () =
    assert!(ME == sys2::fmi2Type_fmi2ModelExchange && CS == sys2::fmi2Type_fmi2CoSimulation);

/// An instance of either version (fmi2Component, fmi3Instance).
pub type Component = *mut c_void;
/// An FMU-state handle of either version (fmi2FMUstate, fmi3FMUState).
pub type StateHandle = *mut c_void;

const _: () = {
    // The same pointer type in both headers.
    let _: [sys2::fmi2Component; 0] = [] as [Component; 0];
    let _: [sys3::fmi3Instance; 0] = [] as [Component; 0];
    let _: [sys2::fmi2FMUstate; 0] = [] as [StateHandle; 0];
    let _: [sys3::fmi3FMUState; 0] = [] as [StateHandle; 0];
};
