//! Every FMI 2.0 function (common, Model Exchange, Co-Simulation) as a generic
//! `unsafe fn` over a [`Model`], named as its C symbol; [`crate::export_fmu!`]
//! emits the C symbols of [`crate::functions`] that forward to them.
//!
//! # Safety
//!
//! Every function here has the contract of the FMI 2.0 function of the same
//! name: `c` is null or a component returned by [`fmi2Instantiate`] for the same
//! `M` and not yet freed, used by one thread at a time; every non-null pointer
//! points to as many valid, aligned elements as its count argument says;
//! strings are NUL-terminated. Null pointers and wrong counts are detected and
//! answered with `fmi2Error`; panics are caught and never unwind into the
//! caller.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{c_char, CStr, CString};
use std::panic::catch_unwind;
use std::ptr;

use fmi_core::entry::{
    self, Derivative, DerivativeArrays, DerivativeRequest, TokenNames, ValueArgs,
};
use fmi_core::guard::{self, null_arg, out};
use fmi_core::logging::{c_message, Category, LogSink};
use fmi_core::machine::{mask, Allowed, FmuType};
use fmi_core::status::{Status, DISCARD, ERROR, OK};
use fmi_core::{Instance, Model};
use fmi_sys::fmi2 as sys;

use crate::xml;

type Component = sys::fmi2Component;

/// The master's fmi2CallbackLogger with its componentEnvironment.
#[derive(Clone, Copy)]
struct Fmi2Logger {
    callback: unsafe extern "C" fn(
        sys::fmi2ComponentEnvironment,
        sys::fmi2String,
        sys::fmi2Status,
        sys::fmi2String,
        sys::fmi2String,
        ...
    ),
    environment: sys::fmi2ComponentEnvironment,
}

impl LogSink for Fmi2Logger {
    fn log(&self, instance_name: &CStr, status: Status, category: &CStr, message: &str) {
        let message = c_message(message, true);
        // SAFETY: `callback` is the master's fmi2CallbackLogger, valid for the
        // instance's lifetime per the FMI 2.0 standard; every string argument
        // is a NUL-terminated C string alive for the duration of the call, and
        // the message has no unescaped '%', so the variadic part is empty.
        unsafe {
            (self.callback)(
                self.environment,
                instance_name.as_ptr(),
                status as sys::fmi2Status,
                category.as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// [`guard::call`] with its status as an fmi2Status.
#[inline(always)]
unsafe fn call<M: Model>(
    c: Component,
    a: Allowed,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { guard::call::<M>(c, a, f) as sys::fmi2Status }
}

// ---- common functions ------------------------------------------------------

pub fn fmi2GetTypesPlatform() -> *const c_char {
    sys::fmi2TypesPlatform.as_ptr().cast()
}

pub fn fmi2GetVersion() -> *const c_char {
    sys::fmi2Version.as_ptr().cast()
}

pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: Component,
    logging_on: sys::fmi2Boolean,
    n_categories: usize,
    categories: *const sys::fmi2String,
) -> sys::fmi2Status {
    let f = "fmi2SetDebugLogging";
    // SAFETY: forwarded module contract.
    unsafe { entry::set_debug_logging::<M>(c, f, logging_on != 0, n_categories, categories) as _ }
}

/// fmi2Instantiate of the model whose GUID is `guid` (computed once per
/// library by [`crate::export_fmu!`]).
#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi2Instantiate<M: Model>(
    guid: &str,
    instance_name: sys::fmi2String,
    fmu_type: sys::fmi2Type,
    fmu_guid: sys::fmi2String,
    _fmu_resource_location: sys::fmi2String,
    functions: *const sys::fmi2CallbackFunctions,
    _visible: sys::fmi2Boolean,
    logging_on: sys::fmi2Boolean,
) -> Component {
    const F: &str = "fmi2Instantiate";
    if functions.is_null() || !functions.is_aligned() {
        return ptr::null_mut();
    }
    // SAFETY: non-null, aligned, points to the master's callback struct.
    let functions = unsafe { *functions };
    let Some(callback) = functions.logger else {
        return ptr::null_mut();
    };
    let logger = Fmi2Logger {
        callback,
        environment: functions.componentEnvironment,
    };
    let ty = match fmu_type {
        sys::fmi2Type_fmi2ModelExchange => Ok(FmuType::ModelExchange),
        sys::fmi2Type_fmi2CoSimulation => Ok(FmuType::CoSimulation),
        t => Err(format!(
            "fmuType {t} is neither ModelExchange nor CoSimulation"
        )),
    };
    let names = TokenNames {
        argument: "fmuGUID",
        thing: "GUID",
    };
    // SAFETY: forwarded module contract.
    unsafe {
        entry::instantiate::<M>(
            F,
            guid,
            names,
            instance_name,
            fmu_guid,
            ty,
            logging_on != 0,
            Box::new(logger),
            None,
        )
    }
}

pub unsafe fn fmi2FreeInstance<M: Model>(c: Component) {
    // SAFETY: forwarded module contract.
    unsafe { entry::free_instance::<M>(c) }
}

pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: Component,
    tolerance_defined: sys::fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: sys::fmi2Boolean,
    stop_time: f64,
) -> sys::fmi2Status {
    let body = |inst: &mut Instance<M>| {
        inst.setup_experiment(
            "fmi2SetupExperiment",
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        )
    };
    // SAFETY: forwarded module contract.
    unsafe {
        call::<M>(
            c,
            Allowed::both("fmi2SetupExperiment", mask::INSTANTIATED),
            body,
        )
    }
}

pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: Component) -> sys::fmi2Status {
    let a = Allowed::both("fmi2EnterInitializationMode", mask::INSTANTIATED);
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, a, |i| i.enter_initialization_mode()) }
}

pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: Component) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::exit_initialization_mode::<M>(c, "fmi2ExitInitializationMode") as _ }
}

pub unsafe fn fmi2Terminate<M: Model>(c: Component) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::terminate::<M>(c, "fmi2Terminate") as _ }
}

pub unsafe fn fmi2Reset<M: Model>(c: Component) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::reset::<M>(c, "fmi2Reset") as _ }
}

// ---- get/set ---------------------------------------------------------------

const ARGS: ValueArgs = ValueArgs {
    vr: "vr",
    values: "value",
};

macro_rules! get_set {
    ($($fn_name:ident $entry:ident $ptr:ty => $method:ident;)*) => {$(
        #[inline]
        pub unsafe fn $fn_name<M: Model>(
            c: Component,
            vr: *const sys::fmi2ValueReference,
            nvr: usize,
            value: $ptr,
        ) -> sys::fmi2Status {
            let f = stringify!($fn_name);
            // SAFETY: forwarded module contract.
            unsafe {
                entry::$entry::<M, _>(c, f, &ARGS, vr, nvr, value, None, |i, f, v, x| i.$method(f, v, x))
                    as _
            }
        }
    )*};
}

get_set! {
    fmi2GetReal get_values *mut sys::fmi2Real => get_real;
    fmi2GetInteger get_values *mut sys::fmi2Integer => get_integer;
    fmi2SetReal set_values *const sys::fmi2Real => set_real;
    fmi2SetInteger set_values *const sys::fmi2Integer => set_integer;
}

/// The get and set functions of the types no variable has.
macro_rules! no_such_type {
    ($($fn_name:ident $mask:ident $ptr:ty;)*) => {$(
        pub unsafe fn $fn_name<M: Model>(
            c: Component,
            vr: *const sys::fmi2ValueReference,
            nvr: usize,
            value: $ptr,
        ) -> sys::fmi2Status {
            let (f, null) = (stringify!($fn_name), value.is_null());
            // SAFETY: forwarded module contract.
            unsafe { entry::no_such_type::<M>(c, f, mask::$mask, &ARGS, vr, nvr, null, None) as _ }
        }
    )*};
}

no_such_type! {
    fmi2GetBoolean GET *mut sys::fmi2Boolean;
    fmi2GetString GET *mut sys::fmi2String;
    fmi2SetBoolean SET *const sys::fmi2Boolean;
    fmi2SetString SET *const sys::fmi2String;
}

// ---- FMU state -------------------------------------------------------------

pub unsafe fn fmi2GetFMUstate<M: Model>(
    c: Component,
    fmu_state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::get_fmu_state::<M>(c, "fmi2GetFMUstate", fmu_state) as _ }
}

pub unsafe fn fmi2SetFMUstate<M: Model>(
    c: Component,
    fmu_state: sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::set_fmu_state::<M>(c, "fmi2SetFMUstate", fmu_state) as _ }
}

pub unsafe fn fmi2FreeFMUstate<M: Model>(
    c: Component,
    fmu_state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::free_fmu_state::<M>(c, "fmi2FreeFMUstate", fmu_state) as _ }
}

pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: Component,
    fmu_state: sys::fmi2FMUstate,
    size: *mut usize,
) -> sys::fmi2Status {
    let f = "fmi2SerializedFMUstateSize";
    // SAFETY: forwarded module contract.
    unsafe { entry::serialized_fmu_state_size::<M>(c, f, fmu_state, size) as _ }
}

pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: Component,
    fmu_state: sys::fmi2FMUstate,
    serialized_state: *mut sys::fmi2Byte,
    size: usize,
) -> sys::fmi2Status {
    let (f, bytes) = ("fmi2SerializeFMUstate", serialized_state.cast());
    // SAFETY: forwarded module contract (bytes as `u8`).
    unsafe { entry::serialize_fmu_state::<M>(c, f, fmu_state, bytes, size) as _ }
}

pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: Component,
    serialized_state: *const sys::fmi2Byte,
    size: usize,
    fmu_state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    let (f, bytes) = ("fmi2DeSerializeFMUstate", serialized_state.cast());
    // SAFETY: forwarded module contract (bytes as `u8`).
    unsafe { entry::de_serialize_fmu_state::<M>(c, f, bytes, size, fmu_state) as _ }
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi2GetDirectionalDerivative<M: Model>(
    c: Component,
    v_unknown_ref: *const sys::fmi2ValueReference,
    n_unknown: usize,
    v_known_ref: *const sys::fmi2ValueReference,
    n_known: usize,
    dv_known: *const sys::fmi2Real,
    dv_unknown: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    let request = DerivativeRequest {
        unknowns: v_unknown_ref,
        n_unknowns: n_unknown,
        knowns: v_known_ref,
        n_knowns: n_known,
        seed: dv_known,
        n_seed: n_known,
        sensitivity: dv_unknown,
        n_sensitivity: n_unknown,
        names: ["vUnknown_ref", "vKnown_ref", "dvKnown", "dvUnknown"],
    };
    let f = "fmi2GetDirectionalDerivative";
    // SAFETY: forwarded module contract.
    unsafe { entry::get_derivative::<M>(c, f, Derivative::Directional, request) as _ }
}

// ---- Model Exchange --------------------------------------------------------

pub unsafe fn fmi2EnterEventMode<M: Model>(c: Component) -> sys::fmi2Status {
    let (f, m) = ("fmi2EnterEventMode", mask::EVENT | mask::CONT);
    // SAFETY: forwarded module contract.
    unsafe { entry::enter_event_mode::<M>(c, f, m) as _ }
}

pub unsafe fn fmi2NewDiscreteStates<M: Model>(
    c: Component,
    event_info: *mut sys::fmi2EventInfo,
) -> sys::fmi2Status {
    const F: &str = "fmi2NewDiscreteStates";
    let body = |inst: &mut Instance<M>| {
        // SAFETY: `event_info` is writable per the contract.
        let Some(info) = (unsafe { out(event_info) }) else {
            return null_arg(inst, F, "fmi2eventInfo");
        };
        match inst.new_discrete_states(F) {
            Ok((changed, next)) => {
                *info = sys::fmi2EventInfo {
                    newDiscreteStatesNeeded: 0,
                    terminateSimulation: 0,
                    nominalsOfContinuousStatesChanged: 0,
                    valuesOfContinuousStatesChanged: changed as sys::fmi2Boolean,
                    nextEventTimeDefined: next.is_some() as sys::fmi2Boolean,
                    nextEventTime: next.unwrap_or(0.0),
                };
                OK
            }
            Err(s) => s,
        }
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::me(F, mask::EVENT), body) }
}

pub unsafe fn fmi2EnterContinuousTimeMode<M: Model>(c: Component) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::enter_continuous_time_mode::<M>(c, "fmi2EnterContinuousTimeMode") as _ }
}

pub unsafe fn fmi2CompletedIntegratorStep<M: Model>(
    c: Component,
    _no_set_fmu_state_prior_to_current_point: sys::fmi2Boolean,
    enter_event_mode: *mut sys::fmi2Boolean,
    terminate_simulation: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    let (f, e, t) = (
        "fmi2CompletedIntegratorStep",
        enter_event_mode,
        terminate_simulation,
    );
    // SAFETY: forwarded module contract.
    unsafe { entry::completed_integrator_step::<M, _>(c, f, e, t) as _ }
}

pub unsafe fn fmi2SetTime<M: Model>(c: Component, time: f64) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::set_time::<M>(c, "fmi2SetTime", time) as _ }
}

pub unsafe fn fmi2SetContinuousStates<M: Model>(
    c: Component,
    x: *const f64,
    nx: usize,
) -> sys::fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::set_continuous_states::<M>(c, "fmi2SetContinuousStates", "x", x, nx) as _ }
}

/// The Model Exchange arrays, each allowed in its states.
macro_rules! me_arrays {
    ($($fn_name:ident $mask:ident => $method:ident;)*) => {$(
        pub unsafe fn $fn_name<M: Model>(c: Component, x: *mut f64, n: usize) -> sys::fmi2Status {
            let (f, m) = (stringify!($fn_name), mask::$mask);
            // SAFETY: forwarded module contract.
            unsafe { entry::me_array::<M>(c, f, m, x, n, |i, f, x| i.$method(f, x)) as _ }
        }
    )*};
}

me_arrays! {
    fmi2GetDerivatives ME_GET => get_derivatives;
    fmi2GetEventIndicators ME_GET => get_event_indicators;
    fmi2GetContinuousStates ME_GET => get_continuous_states;
    fmi2GetNominalsOfContinuousStates ME_NOMINALS => get_nominals;
}

// ---- Co-Simulation ---------------------------------------------------------

pub unsafe fn fmi2SetRealInputDerivatives<M: Model>(
    c: Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    order: *const sys::fmi2Integer,
    value: *const sys::fmi2Real,
) -> sys::fmi2Status {
    let a = DerivativeArrays {
        vr,
        nvr,
        orders: order,
        values: value,
        n_values: None,
        names: DERIVATIVE_ARGS,
    };
    // SAFETY: forwarded module contract.
    unsafe { entry::set_input_derivatives::<M>(c, "fmi2SetRealInputDerivatives", a) as _ }
}

pub unsafe fn fmi2GetRealOutputDerivatives<M: Model>(
    c: Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    order: *const sys::fmi2Integer,
    value: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    let a = DerivativeArrays {
        vr,
        nvr,
        orders: order,
        values: value,
        n_values: None,
        names: DERIVATIVE_ARGS,
    };
    // SAFETY: forwarded module contract.
    unsafe { entry::get_output_derivatives::<M>(c, "fmi2GetRealOutputDerivatives", a) as _ }
}

/// FMI 2.0's names of the derivative functions' arrays.
const DERIVATIVE_ARGS: [&str; 3] = ["vr", "order", "value"];

pub unsafe fn fmi2DoStep<M: Model>(
    c: Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: sys::fmi2Boolean,
) -> sys::fmi2Status {
    let a = Allowed::cs("fmi2DoStep", mask::STEP);
    // SAFETY: forwarded module contract.
    unsafe {
        call::<M>(c, a, |i| {
            i.do_step(a.name, current_communication_point, communication_step_size)
        })
    }
}

pub unsafe fn fmi2CancelStep<M: Model>(c: Component) -> sys::fmi2Status {
    // fmi2DoStep never returns fmi2Pending, so there is never a step to cancel.
    let a = Allowed::cs("fmi2CancelStep", mask::NONE);
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, a, |_| ERROR) }
}

fn status_discard<M: Model>(
    inst: &Instance<M>,
    function: &str,
    kind: sys::fmi2StatusKind,
) -> Status {
    inst.logger().log(
        DISCARD,
        Category::StatusDiscard,
        format_args!("{function}: status kind {kind} is not available (fmi2DoStep is synchronous)"),
    );
    DISCARD
}

macro_rules! status_getter {
    ($fn_name:ident, $t:ty, |$inst:ident, $kind:ident, $v:ident| $body:expr) => {
        pub unsafe fn $fn_name<M: Model>(
            c: Component,
            s: sys::fmi2StatusKind,
            value: *mut $t,
        ) -> sys::fmi2Status {
            #[allow(unused_braces)]
            let body = |$inst: &mut Instance<M>| {
                // SAFETY: `value` is writable per the contract.
                let Some($v) = (unsafe { out(value) }) else {
                    return null_arg($inst, stringify!($fn_name), "value");
                };
                let $kind = s;
                $body
            };
            // SAFETY: forwarded module contract.
            unsafe { call::<M>(c, Allowed::cs(stringify!($fn_name), mask::CS_STATUS), body) }
        }
    };
}

status_getter!(fmi2GetStatus, sys::fmi2Status, |inst, kind, _v| {
    status_discard(inst, "fmi2GetStatus", kind)
});
status_getter!(fmi2GetRealStatus, sys::fmi2Real, |inst, kind, v| {
    if kind == sys::fmi2StatusKind_fmi2LastSuccessfulTime {
        *v = inst.time();
        OK
    } else {
        status_discard(inst, "fmi2GetRealStatus", kind)
    }
});
status_getter!(fmi2GetIntegerStatus, sys::fmi2Integer, |inst, kind, _v| {
    status_discard(inst, "fmi2GetIntegerStatus", kind)
});
status_getter!(fmi2GetBooleanStatus, sys::fmi2Boolean, |inst, kind, v| {
    if kind == sys::fmi2StatusKind_fmi2Terminated {
        *v = 0;
        OK
    } else {
        status_discard(inst, "fmi2GetBooleanStatus", kind)
    }
});
status_getter!(fmi2GetStringStatus, sys::fmi2String, |inst, kind, _v| {
    status_discard(inst, "fmi2GetStringStatus", kind)
});

// ---- packager ----------------------------------------------------------------

/// `M`'s FMI 2.0 modelDescription.xml as a C string; `None` if generation
/// panicked (an invalid table; the panic message went to stderr).
pub fn model_description_cstring<M: Model>() -> Option<CString> {
    catch_unwind(xml::model_description::<M>)
        .ok()
        .and_then(|s| CString::new(s).ok())
}

/// Emit every FMI 2.0 C symbol for the model type `$model`, plus
/// `heli_fmi2_model_description() -> *const c_char` (the FMI 2.0
/// modelDescription.xml, NUL-terminated, owned by the library; null if the
/// table is invalid). Invoke once, at the root of an FMU crate built as a
/// `cdylib`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::__fmi2_functions! { [$crate::__fmi2_c_functions] $model; }

        /// The GUID, computed once per library.
        fn __heli_fmi2_token() -> &'static str {
            static TOKEN: ::std::sync::OnceLock<::std::string::String> =
                ::std::sync::OnceLock::new();
            TOKEN.get_or_init($crate::fmi_core::guid::<$model>)
        }

        /// The generated FMI 2.0 modelDescription.xml (for the packager),
        /// NUL-terminated and owned by the library; null if the variable
        /// table is invalid.
        #[no_mangle]
        pub extern "C" fn heli_fmi2_model_description() -> *const ::std::ffi::c_char {
            static XML: ::std::sync::OnceLock<::std::option::Option<::std::ffi::CString>> =
                ::std::sync::OnceLock::new();
            XML.get_or_init($crate::export::model_description_cstring::<$model>)
                .as_ref()
                .map_or(::std::ptr::null(), |s| s.as_ptr())
        }
    };
}

/// The `extern "C"` symbols of [`crate::functions`] for `$model`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_c_functions {
    ($model:ty; $($field:ident $symbol:ident $ty:ident $args:tt -> $ret:ty,)*) => {
        $($crate::__fmi2_c_function! { $model; $field $symbol $ty $args -> $ret })*
    };
}

/// One symbol of the list, by kind (see `fmi_core::export_c_function!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_c_function {
    ($model:ty; get_types_platform $($entry:tt)*) => {
        $crate::fmi_core::export_c_function! { @safe [$crate::export] [$crate::sys] $($entry)* }
    };
    ($model:ty; get_version $($entry:tt)*) => {
        $crate::fmi_core::export_c_function! { @safe [$crate::export] [$crate::sys] $($entry)* }
    };
    ($model:ty; instantiate $($entry:tt)*) => {
        $crate::fmi_core::export_c_function! { @token __heli_fmi2_token [$crate::export] [$crate::sys] $model; $($entry)* }
    };
    ($model:ty; $field:ident $($entry:tt)*) => {
        $crate::fmi_core::export_c_function! { @plain [$crate::export] [$crate::sys] $model; $($entry)* }
    };
}
