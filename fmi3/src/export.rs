//! Every FMI 3.0 function (common, Model Exchange, Co-Simulation, and the
//! Scheduled Execution and clock functions the FMUs do not support) as a
//! generic `unsafe fn` over a [`Model`], named as its C symbol;
//! [`crate::export_fmu!`] emits the C symbols of [`crate::functions`] that
//! forward to them. The state machine, instance operations and
//! FMU-state handling are fmi-core's, shared with FMI 2.0.
//!
//! # Safety
//!
//! Every function here has the contract of the FMI 3.0 function of the same
//! name: `c` is null or an instance returned by an instantiate function for
//! the same `M` and not yet freed, used by one thread at a time; every
//! non-null pointer points to as many valid, aligned elements as its count
//! argument says; strings are NUL-terminated. Null pointers and wrong counts
//! are detected and answered with `fmi3Error`; panics are caught and never
//! unwind into the caller.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, CStr, CString};
use std::panic::catch_unwind;
use std::ptr;

use fmi_core::entry::{
    self, Derivative, DerivativeArrays, DerivativeRequest, Intermediate, TokenNames, ValueArgs,
};
use fmi_core::guard::{self, null_arg, out};
use fmi_core::intermediate::IntermediateUpdate;
use fmi_core::logging::{c_message, LogSink};
use fmi_core::machine::{mask, Allowed, FmuType};
use fmi_core::status::{Status, ERROR, OK};
use fmi_core::{Instance, Model};
use fmi_sys::fmi3 as sys;

use crate::time::TIME_VALUE_REFERENCE;
use crate::xml;

type Inst = sys::fmi3Instance;
type Vr = sys::fmi3ValueReference;

/// The master's fmi3LogMessageCallback with its instanceEnvironment.
#[derive(Clone, Copy)]
struct Fmi3Logger {
    callback: unsafe extern "C" fn(
        sys::fmi3InstanceEnvironment,
        sys::fmi3Status,
        sys::fmi3String,
        sys::fmi3String,
    ),
    environment: sys::fmi3InstanceEnvironment,
}

impl LogSink for Fmi3Logger {
    fn log(&self, _instance_name: &CStr, status: Status, category: &CStr, message: &str) {
        let message = c_message(message, false);
        // SAFETY: `callback` is the master's fmi3LogMessageCallback, valid
        // for the instance's lifetime per the FMI 3.0 standard; both strings
        // are NUL-terminated and alive for the duration of the call.
        unsafe {
            (self.callback)(
                self.environment,
                status as sys::fmi3Status,
                category.as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// The master's fmi3IntermediateUpdateCallback with its instanceEnvironment.
struct Fmi3IntermediateUpdate {
    callback: unsafe extern "C" fn(
        sys::fmi3InstanceEnvironment,
        f64,
        sys::fmi3Boolean,
        sys::fmi3Boolean,
        sys::fmi3Boolean,
        sys::fmi3Boolean,
        *mut sys::fmi3Boolean,
        *mut f64,
    ),
    environment: sys::fmi3InstanceEnvironment,
}

impl IntermediateUpdate for Fmi3IntermediateUpdate {
    fn request_inputs(&self, time: f64) {
        // canReturnEarly is false: the master's answer to these is not read.
        let (mut early_return_requested, mut early_return_time) = (false, time);
        // SAFETY: `callback` is the master's fmi3IntermediateUpdateCallback,
        // valid for the instance's lifetime per the FMI 3.0 standard, called
        // from inside fmi3DoStep with the master's own environment and two
        // writable outputs alive for the call.
        unsafe {
            (self.callback)(
                self.environment,
                time,
                true,  // intermediateVariableSetRequested
                false, // intermediateVariableGetAllowed: no intermediate outputs
                false, // intermediateStepFinished: an RK4 stage, not an accepted step
                false, // canReturnEarly
                &mut early_return_requested,
                &mut early_return_time,
            );
        }
    }
}

/// [`guard::call`] with its status as an fmi3Status.
#[inline(always)]
unsafe fn call<M: Model>(
    c: Inst,
    a: Allowed,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { guard::call::<M>(c, a, f) as sys::fmi3Status }
}

/// A function the FMUs do not support: an error with a message.
fn unsupported<M: Model>(inst: &Instance<M>, f: &str, why: &str) -> Status {
    inst.error(format_args!("{f}: not supported ({why})"))
}

// ---- common functions ------------------------------------------------------

pub fn fmi3GetVersion() -> *const c_char {
    sys::fmi3Version.as_ptr().cast()
}

pub unsafe fn fmi3SetDebugLogging<M: Model>(
    c: Inst,
    logging_on: sys::fmi3Boolean,
    n_categories: usize,
    categories: *const sys::fmi3String,
) -> sys::fmi3Status {
    let f = "fmi3SetDebugLogging";
    // SAFETY: forwarded module contract.
    unsafe { entry::set_debug_logging::<M>(c, f, logging_on, n_categories, categories) as _ }
}

/// An instance of the model whose instantiation token is `token`.
unsafe fn instantiate<M: Model>(
    f: &str,
    token: &str,
    ty: Result<FmuType, String>,
    instance_name: sys::fmi3String,
    instantiation_token: sys::fmi3String,
    logging_on: sys::fmi3Boolean,
    environment: sys::fmi3InstanceEnvironment,
    log_message: sys::fmi3LogMessageCallback,
    intermediate: Option<Intermediate>,
) -> Inst {
    let Some(callback) = log_message else {
        return ptr::null_mut();
    };
    let logger = Fmi3Logger {
        callback,
        environment,
    };
    let names = TokenNames {
        argument: "instantiationToken",
        thing: "instantiationToken",
    };
    // SAFETY: forwarded module contract.
    let c = unsafe {
        entry::instantiate::<M>(
            f,
            token,
            names,
            instance_name,
            instantiation_token,
            ty,
            logging_on,
            Box::new(logger),
            intermediate,
        )
    };
    if !c.is_null() {
        // SAFETY: `c` is the `Instance<M>` just made, not yet shared.
        let inst = unsafe { &mut *c.cast::<Instance<M>>() };
        inst.declare_independent(TIME_VALUE_REFERENCE);
    }
    c
}

pub unsafe fn fmi3InstantiateModelExchange<M: Model>(
    token: &str,
    instance_name: sys::fmi3String,
    instantiation_token: sys::fmi3String,
    _resource_path: sys::fmi3String,
    _visible: sys::fmi3Boolean,
    logging_on: sys::fmi3Boolean,
    environment: sys::fmi3InstanceEnvironment,
    log_message: sys::fmi3LogMessageCallback,
) -> Inst {
    let ty = Ok(FmuType::ModelExchange);
    // SAFETY: forwarded module contract.
    unsafe {
        instantiate::<M>(
            "fmi3InstantiateModelExchange",
            token,
            ty,
            instance_name,
            instantiation_token,
            logging_on,
            environment,
            log_message,
            None,
        )
    }
}

pub unsafe fn fmi3InstantiateCoSimulation<M: Model>(
    token: &str,
    instance_name: sys::fmi3String,
    instantiation_token: sys::fmi3String,
    _resource_path: sys::fmi3String,
    _visible: sys::fmi3Boolean,
    logging_on: sys::fmi3Boolean,
    event_mode_used: sys::fmi3Boolean,
    _early_return_allowed: sys::fmi3Boolean,
    required_intermediate_variables: *const Vr,
    n_required_intermediate_variables: usize,
    environment: sys::fmi3InstanceEnvironment,
    log_message: sys::fmi3LogMessageCallback,
    intermediate_update: sys::fmi3IntermediateUpdateCallback,
) -> Inst {
    // Without the callback there is no Intermediate Update Mode, and the
    // list has nothing to name.
    let intermediate = intermediate_update.map(|callback| Intermediate {
        update: Box::new(Fmi3IntermediateUpdate {
            callback,
            environment,
        }),
        required: required_intermediate_variables,
        n_required: n_required_intermediate_variables,
    });
    let ty = if event_mode_used {
        Err("eventModeUsed is true but the FMU has no event mode in Co-Simulation (hasEventMode=\"false\")".into())
    } else {
        Ok(FmuType::CoSimulation)
    };
    // SAFETY: forwarded module contract.
    unsafe {
        instantiate::<M>(
            "fmi3InstantiateCoSimulation",
            token,
            ty,
            instance_name,
            instantiation_token,
            logging_on,
            environment,
            log_message,
            intermediate,
        )
    }
}

pub unsafe fn fmi3InstantiateScheduledExecution<M: Model>(
    _instance_name: sys::fmi3String,
    _instantiation_token: sys::fmi3String,
    _resource_path: sys::fmi3String,
    _visible: sys::fmi3Boolean,
    _logging_on: sys::fmi3Boolean,
    environment: sys::fmi3InstanceEnvironment,
    log_message: sys::fmi3LogMessageCallback,
    _clock_update: sys::fmi3ClockUpdateCallback,
    _lock_preemption: sys::fmi3LockPreemptionCallback,
    _unlock_preemption: sys::fmi3UnlockPreemptionCallback,
) -> Inst {
    if let Some(callback) = log_message {
        let logger = Fmi3Logger {
            callback,
            environment,
        };
        let _ = catch_unwind(|| {
            logger.log(
                &CString::default(),
                ERROR,
                c"logStatusError",
                "fmi3InstantiateScheduledExecution: not supported (the FMU has no ScheduledExecution interface)",
            )
        });
    }
    ptr::null_mut()
}

pub unsafe fn fmi3FreeInstance<M: Model>(c: Inst) {
    // SAFETY: forwarded module contract.
    unsafe { entry::free_instance::<M>(c) }
}

pub unsafe fn fmi3EnterInitializationMode<M: Model>(
    c: Inst,
    tolerance_defined: sys::fmi3Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: sys::fmi3Boolean,
    stop_time: f64,
) -> sys::fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    let body = |inst: &mut Instance<M>| {
        let status = inst.setup_experiment(
            F,
            tolerance_defined.then_some(tolerance),
            start_time,
            stop_time_defined.then_some(stop_time),
        );
        if status != OK {
            return status;
        }
        inst.enter_initialization_mode()
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(F, mask::INSTANTIATED), body) }
}

pub unsafe fn fmi3ExitInitializationMode<M: Model>(c: Inst) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::exit_initialization_mode::<M>(c, "fmi3ExitInitializationMode") as _ }
}

pub unsafe fn fmi3EnterEventMode<M: Model>(c: Inst) -> sys::fmi3Status {
    // FMI 3.0 enters Event Mode from Continuous-Time Mode only (FMI 2.0
    // also allows the call in Event Mode).
    // SAFETY: forwarded module contract.
    unsafe { entry::enter_event_mode::<M>(c, "fmi3EnterEventMode", mask::CONT) as _ }
}

pub unsafe fn fmi3Terminate<M: Model>(c: Inst) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::terminate::<M>(c, "fmi3Terminate") as _ }
}

pub unsafe fn fmi3Reset<M: Model>(c: Inst) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::reset::<M>(c, "fmi3Reset") as _ }
}

// ---- get/set ---------------------------------------------------------------

const ARGS: ValueArgs = ValueArgs {
    vr: "valueReferences",
    values: "values",
};

macro_rules! get_set {
    ($($fn_name:ident $entry:ident $ptr:ty => $method:ident;)*) => {$(
        #[inline]
        pub unsafe fn $fn_name<M: Model>(
            c: Inst,
            vr: *const Vr,
            nvr: usize,
            values: $ptr,
            n_values: usize,
        ) -> sys::fmi3Status {
            let (f, n) = (stringify!($fn_name), Some(n_values));
            // SAFETY: forwarded module contract.
            unsafe {
                entry::$entry::<M, _>(c, f, &ARGS, vr, nvr, values, n, |i, f, v, x| i.$method(f, v, x))
                    as _
            }
        }
    )*};
}

get_set! {
    fmi3GetFloat64 get_values *mut f64 => get_real;
    fmi3GetInt32 get_values *mut i32 => get_integer;
    fmi3SetInt32 set_values *const i32 => set_integer;
}

/// Also from inside a step: the master's intermediate inputs.
#[inline]
pub unsafe fn fmi3SetFloat64<M: Model>(
    c: Inst,
    vr: *const Vr,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> sys::fmi3Status {
    let (f, n) = ("fmi3SetFloat64", Some(n_values));
    // SAFETY: forwarded module contract.
    unsafe { entry::set_reals::<M>(c, f, &ARGS, vr, nvr, values, n) as _ }
}

/// The get and set functions of the types no variable has: OK for no
/// variables, else an error naming the value reference's own type.
macro_rules! no_such_type {
    ($($fn_name:ident $mask:ident ($($arg:ident: $t:ty),*) $values:ident $n_values:expr;)*) => {$(
        pub unsafe fn $fn_name<M: Model>(c: Inst, vr: *const Vr, nvr: usize, $($arg: $t),*) -> sys::fmi3Status {
            let _ = ($($arg,)*);
            let (f, m, null) = (stringify!($fn_name), mask::$mask, $values.is_null());
            let n_values: Option<usize> = $n_values;
            // SAFETY: forwarded module contract.
            unsafe { entry::no_such_type::<M>(c, f, m, &ARGS, vr, nvr, null, n_values) as _ }
        }
    )*};
}

no_such_type! {
    fmi3GetFloat32 GET (values: *mut f32, n_values: usize) values Some(n_values);
    fmi3GetInt8 GET (values: *mut i8, n_values: usize) values Some(n_values);
    fmi3GetUInt8 GET (values: *mut u8, n_values: usize) values Some(n_values);
    fmi3GetInt16 GET (values: *mut i16, n_values: usize) values Some(n_values);
    fmi3GetUInt16 GET (values: *mut u16, n_values: usize) values Some(n_values);
    fmi3GetUInt32 GET (values: *mut u32, n_values: usize) values Some(n_values);
    fmi3GetInt64 GET (values: *mut i64, n_values: usize) values Some(n_values);
    fmi3GetUInt64 GET (values: *mut u64, n_values: usize) values Some(n_values);
    fmi3GetBoolean GET (values: *mut bool, n_values: usize) values Some(n_values);
    fmi3GetString GET (values: *mut sys::fmi3String, n_values: usize) values Some(n_values);
    fmi3GetBinary GET (sizes: *mut usize, values: *mut sys::fmi3Binary, n_values: usize) values Some(n_values);
    fmi3GetClock GET (values: *mut sys::fmi3Clock) values None;
    fmi3SetFloat32 SET (values: *const f32, n_values: usize) values Some(n_values);
    fmi3SetInt8 SET (values: *const i8, n_values: usize) values Some(n_values);
    fmi3SetUInt8 SET (values: *const u8, n_values: usize) values Some(n_values);
    fmi3SetInt16 SET (values: *const i16, n_values: usize) values Some(n_values);
    fmi3SetUInt16 SET (values: *const u16, n_values: usize) values Some(n_values);
    fmi3SetUInt32 SET (values: *const u32, n_values: usize) values Some(n_values);
    fmi3SetInt64 SET (values: *const i64, n_values: usize) values Some(n_values);
    fmi3SetUInt64 SET (values: *const u64, n_values: usize) values Some(n_values);
    fmi3SetBoolean SET (values: *const bool, n_values: usize) values Some(n_values);
    fmi3SetString SET (values: *const sys::fmi3String, n_values: usize) values Some(n_values);
    fmi3SetBinary SET (sizes: *const usize, values: *const sys::fmi3Binary, n_values: usize) values Some(n_values);
    fmi3SetClock SET (values: *const sys::fmi3Clock) values None;
}

/// The functions the FMUs do not provide (clocks, configuration, variable
/// dependencies at run time): an error with the reason.
macro_rules! not_provided {
    ($($fn_name:ident $why:literal ($($arg:ident: $t:ty),*);)*) => {$(
        pub unsafe fn $fn_name<M: Model>(c: Inst, $($arg: $t),*) -> sys::fmi3Status {
            let _ = ($($arg,)*);
            // SAFETY: forwarded module contract.
            unsafe { call::<M>(c, Allowed::both(stringify!($fn_name), mask::ANY), |inst| unsupported(inst, stringify!($fn_name), $why)) }
        }
    )*};
}

not_provided! {
    fmi3GetNumberOfVariableDependencies
        "providesPerElementDependencies=\"false\"; the dependencies are in the ModelStructure"
        (vr: Vr, n: *mut usize);
    fmi3GetVariableDependencies
        "providesPerElementDependencies=\"false\"; the dependencies are in the ModelStructure"
        (dependent: Vr, element_indices: *mut usize, independents: *mut Vr,
         independent_indices: *mut usize, kinds: *mut sys::fmi3DependencyKind, n: usize);
    fmi3EnterConfigurationMode "the FMU has no structural parameters" ();
    fmi3ExitConfigurationMode "the FMU has no structural parameters" ();
    fmi3GetIntervalDecimal "the FMU has no clocks"
        (vr: *const Vr, nvr: usize, intervals: *mut f64, qualifiers: *mut sys::fmi3IntervalQualifier);
    fmi3GetIntervalFraction "the FMU has no clocks"
        (vr: *const Vr, nvr: usize, counters: *mut u64, resolutions: *mut u64,
         qualifiers: *mut sys::fmi3IntervalQualifier);
    fmi3GetShiftDecimal "the FMU has no clocks" (vr: *const Vr, nvr: usize, shifts: *mut f64);
    fmi3GetShiftFraction "the FMU has no clocks"
        (vr: *const Vr, nvr: usize, counters: *mut u64, resolutions: *mut u64);
    fmi3SetIntervalDecimal "the FMU has no clocks"
        (vr: *const Vr, nvr: usize, intervals: *const f64);
    fmi3SetIntervalFraction "the FMU has no clocks"
        (vr: *const Vr, nvr: usize, counters: *const u64, resolutions: *const u64);
    fmi3SetShiftDecimal "the FMU has no clocks" (vr: *const Vr, nvr: usize, shifts: *const f64);
    fmi3SetShiftFraction "the FMU has no clocks"
        (vr: *const Vr, nvr: usize, counters: *const u64, resolutions: *const u64);
    fmi3EvaluateDiscreteStates "providesEvaluateDiscreteStates=\"false\"" ();
    fmi3ActivateModelPartition "the FMU has no ScheduledExecution interface"
        (clock: Vr, activation_time: f64);
}

// ---- FMU state -------------------------------------------------------------

pub unsafe fn fmi3GetFMUState<M: Model>(c: Inst, state: *mut sys::fmi3FMUState) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::get_fmu_state::<M>(c, "fmi3GetFMUState", state) as _ }
}

pub unsafe fn fmi3SetFMUState<M: Model>(c: Inst, state: sys::fmi3FMUState) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::set_fmu_state::<M>(c, "fmi3SetFMUState", state) as _ }
}

pub unsafe fn fmi3FreeFMUState<M: Model>(
    c: Inst,
    state: *mut sys::fmi3FMUState,
) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::free_fmu_state::<M>(c, "fmi3FreeFMUState", state) as _ }
}

pub unsafe fn fmi3SerializedFMUStateSize<M: Model>(
    c: Inst,
    state: sys::fmi3FMUState,
    size: *mut usize,
) -> sys::fmi3Status {
    let f = "fmi3SerializedFMUStateSize";
    // SAFETY: forwarded module contract.
    unsafe { entry::serialized_fmu_state_size::<M>(c, f, state, size) as _ }
}

pub unsafe fn fmi3SerializeFMUState<M: Model>(
    c: Inst,
    state: sys::fmi3FMUState,
    bytes: *mut sys::fmi3Byte,
    size: usize,
) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::serialize_fmu_state::<M>(c, "fmi3SerializeFMUState", state, bytes, size) as _ }
}

pub unsafe fn fmi3DeserializeFMUState<M: Model>(
    c: Inst,
    bytes: *const sys::fmi3Byte,
    size: usize,
    state: *mut sys::fmi3FMUState,
) -> sys::fmi3Status {
    let f = "fmi3DeserializeFMUState";
    // SAFETY: forwarded module contract.
    unsafe { entry::de_serialize_fmu_state::<M>(c, f, bytes, size, state) as _ }
}

#[allow(clippy::too_many_arguments)]
/// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative: the same
/// arguments, the seed and sensitivity sized for the derivative asked.
macro_rules! derivatives {
    ($($fn_name:ident $which:ident;)*) => {$(
        pub unsafe fn $fn_name<M: Model>(
            c: Inst,
            unknowns: *const Vr,
            n_unknowns: usize,
            knowns: *const Vr,
            n_knowns: usize,
            seed: *const f64,
            n_seed: usize,
            sensitivity: *mut f64,
            n_sensitivity: usize,
        ) -> sys::fmi3Status {
            let request = DerivativeRequest {
                unknowns,
                n_unknowns,
                knowns,
                n_knowns,
                seed,
                n_seed,
                sensitivity,
                n_sensitivity,
                names: ["unknowns", "knowns", "seed", "sensitivity"],
            };
            let f = stringify!($fn_name);
            // SAFETY: forwarded module contract.
            unsafe { entry::get_derivative::<M>(c, f, Derivative::$which, request) as _ }
        }
    )*};
}

derivatives! {
    fmi3GetDirectionalDerivative Directional;
    fmi3GetAdjointDerivative Adjoint;
}

pub unsafe fn fmi3UpdateDiscreteStates<M: Model>(
    c: Inst,
    discrete_states_need_update: *mut sys::fmi3Boolean,
    terminate_simulation: *mut sys::fmi3Boolean,
    nominals_changed: *mut sys::fmi3Boolean,
    values_changed: *mut sys::fmi3Boolean,
    next_event_time_defined: *mut sys::fmi3Boolean,
    next_event_time: *mut f64,
) -> sys::fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    let body = |inst: &mut Instance<M>| {
        // SAFETY: every pointer is writable per the contract.
        let outs = unsafe {
            (
                out(discrete_states_need_update),
                out(terminate_simulation),
                out(nominals_changed),
                out(values_changed),
                out(next_event_time_defined),
                out(next_event_time),
            )
        };
        let (Some(need), Some(term), Some(nominals), Some(values), Some(defined), Some(next)) =
            outs
        else {
            return null_arg(inst, F, "an event flag");
        };
        match inst.new_discrete_states(F) {
            Ok((changed, t)) => {
                *need = false;
                *term = false;
                *nominals = false;
                *values = changed;
                *defined = t.is_some();
                *next = t.unwrap_or(0.0);
                OK
            }
            Err(s) => s,
        }
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::me(F, mask::EVENT), body) }
}

// ---- Model Exchange --------------------------------------------------------

pub unsafe fn fmi3EnterContinuousTimeMode<M: Model>(c: Inst) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::enter_continuous_time_mode::<M>(c, "fmi3EnterContinuousTimeMode") as _ }
}

pub unsafe fn fmi3CompletedIntegratorStep<M: Model>(
    c: Inst,
    _no_set_fmu_state_prior: sys::fmi3Boolean,
    enter_event_mode: *mut sys::fmi3Boolean,
    terminate_simulation: *mut sys::fmi3Boolean,
) -> sys::fmi3Status {
    let (f, e, t) = (
        "fmi3CompletedIntegratorStep",
        enter_event_mode,
        terminate_simulation,
    );
    // SAFETY: forwarded module contract.
    unsafe { entry::completed_integrator_step::<M, _>(c, f, e, t) as _ }
}

pub unsafe fn fmi3SetTime<M: Model>(c: Inst, time: f64) -> sys::fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { entry::set_time::<M>(c, "fmi3SetTime", time) as _ }
}

pub unsafe fn fmi3SetContinuousStates<M: Model>(
    c: Inst,
    x: *const f64,
    nx: usize,
) -> sys::fmi3Status {
    let (f, arg) = ("fmi3SetContinuousStates", "continuousStates");
    // SAFETY: forwarded module contract.
    unsafe { entry::set_continuous_states::<M>(c, f, arg, x, nx) as _ }
}

/// The Model Exchange arrays, each allowed in its states.
macro_rules! me_arrays {
    ($($fn_name:ident $mask:ident => $method:ident;)*) => {$(
        pub unsafe fn $fn_name<M: Model>(c: Inst, x: *mut f64, n: usize) -> sys::fmi3Status {
            let (f, m) = (stringify!($fn_name), mask::$mask);
            // SAFETY: forwarded module contract.
            unsafe { entry::me_array::<M>(c, f, m, x, n, |i, f, x| i.$method(f, x)) as _ }
        }
    )*};
}

me_arrays! {
    fmi3GetContinuousStateDerivatives ME_GET => get_derivatives;
    fmi3GetEventIndicators ME_GET => get_event_indicators;
    fmi3GetContinuousStates ME_GET => get_continuous_states;
    fmi3GetNominalsOfContinuousStates ME_NOMINALS => get_nominals;
}

macro_rules! me_count {
    ($fn_name:ident, $count:expr) => {
        pub unsafe fn $fn_name<M: Model>(c: Inst, n: *mut usize) -> sys::fmi3Status {
            let body = |inst: &mut Instance<M>| {
                // SAFETY: `n` is writable per the contract.
                let Some(n) = (unsafe { out(n) }) else {
                    return null_arg(inst, stringify!($fn_name), "n");
                };
                *n = $count;
                OK
            };
            // SAFETY: forwarded module contract.
            unsafe { call::<M>(c, Allowed::me(stringify!($fn_name), mask::ANY), body) }
        }
    };
}

me_count!(
    fmi3GetNumberOfEventIndicators,
    M::NUMBER_OF_EVENT_INDICATORS
);
me_count!(fmi3GetNumberOfContinuousStates, M::NUMBER_OF_STATES);

// ---- Co-Simulation ---------------------------------------------------------

pub unsafe fn fmi3EnterStepMode<M: Model>(c: Inst) -> sys::fmi3Status {
    // Only reachable from Event Mode, which this Co-Simulation does not have.
    let a = Allowed::cs("fmi3EnterStepMode", mask::EVENT);
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, a, |_| OK) }
}

pub unsafe fn fmi3GetOutputDerivatives<M: Model>(
    c: Inst,
    vr: *const Vr,
    nvr: usize,
    orders: *const i32,
    values: *mut f64,
    n_values: usize,
) -> sys::fmi3Status {
    let a = DerivativeArrays {
        vr,
        nvr,
        orders,
        values,
        n_values: Some(n_values),
        names: ["valueReferences", "orders", "values"],
    };
    // SAFETY: forwarded module contract.
    unsafe { entry::get_output_derivatives::<M>(c, "fmi3GetOutputDerivatives", a) as _ }
}

pub unsafe fn fmi3DoStep<M: Model>(
    c: Inst,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: sys::fmi3Boolean,
    event_handling_needed: *mut sys::fmi3Boolean,
    terminate_simulation: *mut sys::fmi3Boolean,
    early_return: *mut sys::fmi3Boolean,
    last_successful_time: *mut f64,
) -> sys::fmi3Status {
    const F: &str = "fmi3DoStep";
    let body = |inst: &mut Instance<M>| {
        // SAFETY: every pointer is writable per the contract.
        let outs = unsafe {
            (
                out(event_handling_needed),
                out(terminate_simulation),
                out(early_return),
                out(last_successful_time),
            )
        };
        let (Some(events), Some(term), Some(early), Some(last)) = outs else {
            return null_arg(
                inst,
                F,
                "eventHandlingNeeded/terminateSimulation/earlyReturn/lastSuccessfulTime",
            );
        };
        let status = inst.do_step(F, current_communication_point, communication_step_size);
        *events = false;
        *term = false;
        *early = false;
        *last = inst.time();
        status
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::cs(F, mask::STEP), body) }
}

// ---- packager ----------------------------------------------------------------

/// `M`'s FMI 3.0 modelDescription.xml as a C string; `None` if generation
/// panicked (an invalid table; the panic message went to stderr).
pub fn model_description_cstring<M: Model>() -> Option<CString> {
    catch_unwind(xml::model_description::<M>)
        .ok()
        .and_then(|s| CString::new(s).ok())
}

/// `M`'s terminalsAndIcons.xml as a C string (as above).
pub fn terminals_cstring<M: Model>() -> Option<CString> {
    catch_unwind(xml::terminals_and_icons::<M>)
        .ok()
        .and_then(|s| CString::new(s).ok())
}

/// Emit every FMI 3.0 C symbol for the model type `$model`, plus
/// `heli_fmi3_model_description()` and `heli_fmi3_terminals_and_icons()`
/// (the FMI 3.0 modelDescription.xml and terminalsAndIcons.xml,
/// NUL-terminated, owned by the library; null if the table is invalid).
/// Invoke once, at the root of an FMU crate built as a `cdylib`, beside
/// `fmi2::export_fmu!`: the library then serves both versions.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::__fmi3_functions! { [$crate::__fmi3_c_functions] $model; }

        /// The instantiation token, computed once per library.
        fn __heli_fmi3_token() -> &'static str {
            static TOKEN: ::std::sync::OnceLock<::std::string::String> =
                ::std::sync::OnceLock::new();
            TOKEN.get_or_init($crate::fmi_core::guid::<$model>)
        }

        /// The generated FMI 3.0 modelDescription.xml (for the packager),
        /// NUL-terminated and owned by the library; null if the table is
        /// invalid.
        #[no_mangle]
        pub extern "C" fn heli_fmi3_model_description() -> *const ::std::ffi::c_char {
            static XML: ::std::sync::OnceLock<::std::option::Option<::std::ffi::CString>> =
                ::std::sync::OnceLock::new();
            XML.get_or_init($crate::export::model_description_cstring::<$model>)
                .as_ref()
                .map_or(::std::ptr::null(), |s| s.as_ptr())
        }

        /// The generated terminalsAndIcons.xml (for the packager), as above.
        #[no_mangle]
        pub extern "C" fn heli_fmi3_terminals_and_icons() -> *const ::std::ffi::c_char {
            static XML: ::std::sync::OnceLock<::std::option::Option<::std::ffi::CString>> =
                ::std::sync::OnceLock::new();
            XML.get_or_init($crate::export::terminals_cstring::<$model>)
                .as_ref()
                .map_or(::std::ptr::null(), |s| s.as_ptr())
        }
    };
}

/// The `extern "C"` symbols of [`crate::functions`] for `$model`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_c_functions {
    ($model:ty; $($field:ident $symbol:ident $ty:ident $args:tt -> $ret:ty,)*) => {
        $($crate::__fmi3_c_function! { $model; $field $symbol $ty $args -> $ret })*
    };
}

/// One symbol of the list, by kind (see `fmi_core::export_c_function!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_c_function {
    ($model:ty; get_version $($entry:tt)*) => {
        $crate::fmi_core::export_c_function! { @safe [$crate::export] [$crate::sys] $($entry)* }
    };
    ($model:ty; instantiate_model_exchange $($entry:tt)*) => {
        $crate::fmi_core::export_c_function! { @token __heli_fmi3_token [$crate::export] [$crate::sys] $model; $($entry)* }
    };
    ($model:ty; instantiate_co_simulation $($entry:tt)*) => {
        $crate::fmi_core::export_c_function! { @token __heli_fmi3_token [$crate::export] [$crate::sys] $model; $($entry)* }
    };
    ($model:ty; $field:ident $($entry:tt)*) => {
        $crate::fmi_core::export_c_function! { @plain [$crate::export] [$crate::sys] $model; $($entry)* }
    };
}
