//! The one version-neutral layer: every FMI function both versions share,
//! whole — the state-machine check, the pointer and count checks and the
//! instance operation — given the function's name and the names its version
//! gives the pointer arguments (for the messages); instantiation and freeing
//! too. Each ABI crate's function is then one call here plus its own status
//! type and, where it differs, its Boolean type.
//!
//! # Safety
//!
//! Every function has the contract of the FMI function it serves (see
//! [`crate::guard`]): `c` is null or a live instance of `M` made by
//! [`instantiate`], every non-null pointer points to as many valid, aligned
//! elements as its count says.

use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use crate::guard::{c_str, call, null_arg, out, panic_message, slice, slice_mut, Handle};
use crate::hash;
pub use crate::instance::Derivative;
use crate::instance::Instance;
use crate::intermediate::{self, IntermediateLink, IntermediateUpdate};
use crate::logging::{Category, LogSink, Logger};
use crate::machine::{mask, Allowed, FmuType};
use crate::model::Model;
use crate::status::{Status, ERROR, OK};
use crate::variable::ValueReference;

/// The names a version gives the pointer arguments of its get and set
/// functions (`vr`/`value`, `valueReferences`/`values`).
pub struct ValueArgs {
    pub vr: &'static str,
    pub values: &'static str,
}

/// `nValues` (FMI 3.0) must equal `nValueReferences`: every variable is a
/// scalar. FMI 2.0 has no such count (`None`).
fn scalar_count<M: Model>(
    inst: &Instance<M>,
    f: &str,
    nvr: usize,
    n_values: Option<usize>,
) -> Result<(), Status> {
    match n_values {
        Some(n) if n != nvr => Err(inst.error(format_args!(
            "{f}: nValues is {n} but nValueReferences is {nvr} (every variable is a scalar)"
        ))),
        _ => Ok(()),
    }
}

/// An error through the master's logger before an instance exists.
fn log_error(sink: &dyn LogSink, instance_name: &str, args: std::fmt::Arguments<'_>) {
    let name = CString::new(instance_name.replace('\0', "?")).unwrap_or_default();
    sink.log(&name, ERROR, c"logStatusError", &std::fmt::format(args));
}

/// How an ABI names the token that identifies the model's interface: the
/// argument (`fmuGUID`) and the thing (`GUID`).
pub struct TokenNames {
    pub argument: &'static str,
    pub thing: &'static str,
}

/// A new instance of `M`, whose GUID or instantiation token is `token`, for
/// the master's arguments, or null (logged). `ty` is the decoded interface
/// type or the message why the argument is not one.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    f: &str,
    token: &str,
    names: TokenNames,
    instance_name: *const c_char,
    given_token: *const c_char,
    ty: Result<FmuType, String>,
    logging_on: bool,
    sink: Box<dyn LogSink>,
    intermediate: Option<Intermediate>,
) -> Handle {
    let checked = catch_unwind(AssertUnwindSafe(|| {
        let err = |name: &str, args: std::fmt::Arguments<'_>| {
            log_error(sink.as_ref(), name, args);
            None
        };
        // SAFETY: null or NUL-terminated per the contract.
        let name = match unsafe { c_str(instance_name) } {
            None => return err("", format_args!("{f}: instanceName is a null pointer")),
            Some(n) if n.is_empty() => return err("", format_args!("{f}: instanceName is empty")),
            Some(n) => n,
        };
        let ty = match &ty {
            Ok(ty) => *ty,
            Err(why) => return err(&name, format_args!("{f}: {why}")),
        };
        // SAFETY: null or NUL-terminated per the contract.
        let Some(given) = (unsafe { c_str(given_token) }) else {
            return err(
                &name,
                format_args!("{f}: {} is a null pointer", names.argument),
            );
        };
        if given != token {
            let thing = names.thing;
            return err(
                &name,
                format_args!(
                    "{f}: wrong {thing} {given}; this is {} with {thing} {token} (the modelDescription.xml does not belong to this binary)",
                    M::INFO.model_identifier
                ),
            );
        }
        let link = match intermediate {
            None => None,
            Some(Intermediate {
                update,
                required,
                n_required,
            }) => {
                // SAFETY: `required` has `n_required` elements per the contract.
                let Some(required) = (unsafe { slice(required, n_required) }) else {
                    return err(
                        &name,
                        format_args!("{f}: requiredIntermediateVariables is a null pointer"),
                    );
                };
                match IntermediateLink::new::<M>(f, update, required) {
                    Ok(link) => Some(link),
                    Err(why) => return err(&name, format_args!("{why}")),
                }
            }
        };
        Some((name, ty, link))
    }));
    let checked = checked.and_then(|c| {
        c.map(|(name, ty, link)| catch_unwind(M::new).map(|m| (name, ty, link, m)))
            .transpose()
    });
    match checked {
        Ok(Some((name, ty, link, model))) => {
            let guid_hash = hash::fnv1a64(hash::FNV_OFFSET, token.as_bytes());
            let log = Logger::new(sink, &name, logging_on);
            let mut instance = Instance::new(log, ty, guid_hash, model);
            if let Some(link) = link {
                instance.link_intermediate(link);
            }
            Box::into_raw(Box::new(instance)).cast()
        }
        Ok(None) => ptr::null_mut(),
        Err(payload) => {
            let msg = panic_message(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                log_error(
                    sink.as_ref(),
                    "",
                    format_args!("{f}: internal error: {msg}"),
                )
            }));
            ptr::null_mut()
        }
    }
}

/// What a master gives for Intermediate Update Mode at instantiation (FMI
/// 3.0 Co-Simulation): its callback and the inputs it sets there.
pub struct Intermediate {
    pub update: Box<dyn IntermediateUpdate>,
    pub required: *const ValueReference,
    pub n_required: usize,
}

/// Free the instance behind `c` (null: nothing; refused from inside its own
/// step).
pub unsafe fn free_instance<M: Model>(c: Handle) {
    if c.is_null() {
        return;
    }
    if M::INTERMEDIATE_INPUTS
        && intermediate::with_session(c.cast_const().cast(), |s| s.refuse_call("fmi3FreeInstance"))
            .is_some()
    {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` came from `Box::into_raw` in `instantiate` and is freed
        // once, per the contract.
        drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
    }));
}

/// Debug logging on or off, for the `categories` given (none: all).
unsafe fn debug_logging<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    logging_on: bool,
    categories: *const *const c_char,
    n_categories: usize,
) -> Status {
    // SAFETY: `categories` has `n_categories` elements per the contract.
    let Some(names) = (unsafe { slice(categories, n_categories) }) else {
        return null_arg(inst, f, "categories");
    };
    let mut cats = [Category::StatusError; 5];
    let mut n = 0;
    for &name in names {
        // SAFETY: each element is null or a NUL-terminated string.
        let Some(name) = (unsafe { c_str(name) }) else {
            return null_arg(inst, f, "categories[i]");
        };
        match Category::from_name(&name) {
            Some(cat) => {
                if !cats[..n].contains(&cat) {
                    cats[n] = cat;
                    n += 1;
                }
            }
            None => return inst.error(format_args!("{f}: unknown log category '{name}'")),
        }
    }
    inst.logger_mut().set_debug_logging(logging_on, &cats[..n]);
    OK
}

/// Debug logging on or off for the categories given (none: all).
pub unsafe fn set_debug_logging<M: Model>(
    c: Handle,
    f: &'static str,
    logging_on: bool,
    n_categories: usize,
    categories: *const *const c_char,
) -> Status {
    // SAFETY: forwarded module contract.
    let body = |inst: &mut Instance<M>| unsafe {
        debug_logging(inst, f, logging_on, categories, n_categories)
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::ANY), body) }
}

/// Get the values of `nvr` variables into `values` with `get`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_values<M: Model, T>(
    c: Handle,
    f: &'static str,
    args: &ValueArgs,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: Option<usize>,
    get: impl FnOnce(&mut Instance<M>, &str, &[ValueReference], &mut [T]) -> Status,
) -> Status {
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = scalar_count(inst, f, nvr, n_values) {
            return s;
        }
        // SAFETY: `vr` has `nvr` elements per the contract.
        let Some(vrs) = (unsafe { slice(vr, nvr) }) else {
            return null_arg(inst, f, args.vr);
        };
        // SAFETY: `values` has `nvr` writable elements per the contract.
        let Some(values) = (unsafe { slice_mut(values, nvr) }) else {
            return null_arg(inst, f, args.values);
        };
        get(inst, f, vrs, values)
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::GET), body) }
}

/// Set `nvr` variables to `values` with `set`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub unsafe fn set_values<M: Model, T>(
    c: Handle,
    f: &'static str,
    args: &ValueArgs,
    vr: *const ValueReference,
    nvr: usize,
    values: *const T,
    n_values: Option<usize>,
    set: impl FnOnce(&mut Instance<M>, &str, &[ValueReference], &[T]) -> Status,
) -> Status {
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = scalar_count(inst, f, nvr, n_values) {
            return s;
        }
        // SAFETY: `vr` has `nvr` elements per the contract.
        let Some(vrs) = (unsafe { slice(vr, nvr) }) else {
            return null_arg(inst, f, args.vr);
        };
        // SAFETY: `values` has `nvr` elements per the contract.
        let Some(values) = (unsafe { slice(values, nvr) }) else {
            return null_arg(inst, f, args.values);
        };
        set(inst, f, vrs, values)
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::SET), body) }
}

/// [`set_values`] of Real values that, from inside the instance's own step
/// (the master's intermediate-update callback), go to the step instead.
#[inline(always)]
pub unsafe fn set_reals<M: Model>(
    c: Handle,
    f: &'static str,
    args: &ValueArgs,
    vr: *const ValueReference,
    nvr: usize,
    values: *const f64,
    n_values: Option<usize>,
) -> Status {
    if M::INTERMEDIATE_INPUTS {
        let in_step = intermediate::with_session(c.cast_const().cast(), |s| {
            if let Some(n) = n_values.filter(|&n| n != nvr) {
                return s.refuse(format!(
                    "{f}: nValues is {n} but nValueReferences is {nvr} (every variable is a scalar)"
                ));
            }
            // SAFETY: `vr` and `values` have `nvr` elements per the contract.
            match unsafe { (slice(vr, nvr), slice(values, nvr)) } {
                (Some(vrs), Some(values)) => s.set_reals::<M>(f, vrs, values),
                (None, _) => s.refuse(format!("{f}: {} is a null pointer", args.vr)),
                (_, None) => s.refuse(format!("{f}: {} is a null pointer", args.values)),
            }
        });
        if let Some(status) = in_step {
            return status;
        }
    }
    // SAFETY: forwarded module contract.
    unsafe {
        set_values::<M, f64>(c, f, args, vr, nvr, values, n_values, |i, f, v, x| {
            i.set_real(f, v, x)
        })
    }
}

/// A get or set function of a type no variable has (`m`: [`mask::GET`] or
/// [`mask::SET`]): OK for no variables, else an error naming the value
/// reference's own type. `values_null`: whether the values pointer is null.
#[allow(clippy::too_many_arguments)]
pub unsafe fn no_such_type<M: Model>(
    c: Handle,
    f: &'static str,
    m: u8,
    args: &ValueArgs,
    vr: *const ValueReference,
    nvr: usize,
    values_null: bool,
    n_values: Option<usize>,
) -> Status {
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = scalar_count(inst, f, nvr, n_values) {
            return s;
        }
        // SAFETY: `vr` has `nvr` elements per the contract.
        let Some(vrs) = (unsafe { slice(vr, nvr) }) else {
            return null_arg(inst, f, args.vr);
        };
        if nvr > 0 && values_null {
            return null_arg(inst, f, args.values);
        }
        inst.no_such_type(f, vrs)
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, m), body) }
}

/// Initialization Mode to Step Mode (Co-Simulation) or Event Mode.
pub unsafe fn exit_initialization_mode<M: Model>(c: Handle, f: &'static str) -> Status {
    // SAFETY: forwarded module contract.
    unsafe {
        call::<M>(c, Allowed::both(f, mask::INIT), |i| {
            i.exit_initialization_mode(f)
        })
    }
}

/// Event Mode from the Model Exchange states in `m`.
pub unsafe fn enter_event_mode<M: Model>(c: Handle, f: &'static str, m: u8) -> Status {
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::me(f, m), |i| i.enter_event_mode()) }
}

/// The end of the simulation run.
pub unsafe fn terminate<M: Model>(c: Handle, f: &'static str) -> Status {
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::TERMINATE), |i| i.terminate()) }
}

/// Back to Instantiated, every variable at its start.
pub unsafe fn reset<M: Model>(c: Handle, f: &'static str) -> Status {
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::ANY), |i| i.reset()) }
}

/// Save the instance into `*slot` (a new state if null, else reused).
pub unsafe fn get_fmu_state<M: Model>(c: Handle, f: &'static str, slot: *mut Handle) -> Status {
    // SAFETY: forwarded module contract.
    let body = |inst: &mut Instance<M>| unsafe { inst.save_state(f, slot) };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::ANY), body) }
}

/// Roll the instance back to the state `s`.
pub unsafe fn set_fmu_state<M: Model>(c: Handle, f: &'static str, s: Handle) -> Status {
    // SAFETY: forwarded module contract.
    let body = |inst: &mut Instance<M>| unsafe { inst.restore_state(f, s) };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::ANY), body) }
}

/// Free the state in `*slot` and clear it.
pub unsafe fn free_fmu_state<M: Model>(c: Handle, f: &'static str, slot: *mut Handle) -> Status {
    // SAFETY: forwarded module contract.
    let body = |inst: &mut Instance<M>| unsafe { inst.free_state(f, slot) };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::ANY), body) }
}

/// The size of the serialized state `s`, into `*size`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Handle,
    f: &'static str,
    s: Handle,
    size: *mut usize,
) -> Status {
    // SAFETY: forwarded module contract.
    let body = |inst: &mut Instance<M>| unsafe { inst.serialized_state_size(f, s, size) };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::ANY), body) }
}

/// The state `s` serialized into the `size` bytes at `bytes`.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Handle,
    f: &'static str,
    s: Handle,
    bytes: *mut u8,
    size: usize,
) -> Status {
    // SAFETY: forwarded module contract.
    let body = |inst: &mut Instance<M>| unsafe { inst.serialize_state(f, s, bytes, size) };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::ANY), body) }
}

/// The state serialized in the `size` bytes at `bytes`, into `*slot`.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: Handle,
    f: &'static str,
    bytes: *const u8,
    size: usize,
    slot: *mut Handle,
) -> Status {
    // SAFETY: forwarded module contract.
    let body = |inst: &mut Instance<M>| unsafe { inst.deserialize_state(f, bytes, size, slot) };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::ANY), body) }
}

/// A directional derivative request: the unknowns and knowns with their
/// counts, the seed and the sensitivity with theirs (FMI 2.0's are the
/// knowns' and unknowns' own), and the names the version gives the four
/// arrays, in that order.
pub struct DerivativeRequest {
    pub unknowns: *const ValueReference,
    pub n_unknowns: usize,
    pub knowns: *const ValueReference,
    pub n_knowns: usize,
    pub seed: *const f64,
    pub n_seed: usize,
    pub sensitivity: *mut f64,
    pub n_sensitivity: usize,
    pub names: [&'static str; 4],
}

/// The directional or adjoint derivative of the unknowns over the knowns.
pub unsafe fn get_derivative<M: Model>(
    c: Handle,
    f: &'static str,
    which: Derivative,
    r: DerivativeRequest,
) -> Status {
    let (n_seed, n_sensitivity, seed_of, sensitivity_of) = match which {
        Derivative::Directional => (r.n_knowns, r.n_unknowns, "nKnowns", "nUnknowns"),
        Derivative::Adjoint => (r.n_unknowns, r.n_knowns, "nUnknowns", "nKnowns"),
    };
    let body = |inst: &mut Instance<M>| {
        if r.n_seed != n_seed || r.n_sensitivity != n_sensitivity {
            return inst.error(format_args!(
                "{f}: nSeed ({}) must be {seed_of} ({n_seed}) and nSensitivity ({}) {sensitivity_of} ({n_sensitivity})",
                r.n_seed, r.n_sensitivity
            ));
        }
        let [unknowns_arg, knowns_arg, seed_arg, sensitivity_arg] = r.names;
        // SAFETY: each pointer has as many elements as its count per the
        // contract.
        let Some(unknowns) = (unsafe { slice(r.unknowns, r.n_unknowns) }) else {
            return null_arg(inst, f, unknowns_arg);
        };
        // SAFETY: as above.
        let Some(knowns) = (unsafe { slice(r.knowns, r.n_knowns) }) else {
            return null_arg(inst, f, knowns_arg);
        };
        // SAFETY: as above (a seed per known, adjoint: per unknown).
        let Some(seed) = (unsafe { slice(r.seed, n_seed) }) else {
            return null_arg(inst, f, seed_arg);
        };
        // SAFETY: as above (a result per unknown, adjoint: per known), writable.
        let Some(sensitivity) = (unsafe { slice_mut(r.sensitivity, n_sensitivity) }) else {
            return null_arg(inst, f, sensitivity_arg);
        };
        inst.get_derivative(f, which, unknowns, knowns, seed, sensitivity)
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::both(f, mask::GET), body) }
}

/// Event Mode to Continuous-Time Mode.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: Handle, f: &'static str) -> Status {
    let a = Allowed::me(f, mask::EVENT);
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, a, |i| i.enter_continuous_time_mode()) }
}

/// The integrator's step is complete: never an event, never the end.
pub unsafe fn completed_integrator_step<M: Model, B: From<bool>>(
    c: Handle,
    f: &'static str,
    enter_event_mode: *mut B,
    terminate_simulation: *mut B,
) -> Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: both pointers are writable per the contract.
        let (Some(e), Some(t)) = (unsafe { out(enter_event_mode) }, unsafe {
            out(terminate_simulation)
        }) else {
            return null_arg(inst, f, "enterEventMode/terminateSimulation");
        };
        *e = B::from(false);
        *t = B::from(false);
        OK
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::me(f, mask::CONT), body) }
}

/// The time of the next derivative evaluation.
pub unsafe fn set_time<M: Model>(c: Handle, f: &'static str, time: f64) -> Status {
    let a = Allowed::me(f, mask::EVENT | mask::CONT);
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, a, |i| i.set_time(f, time)) }
}

/// The continuous states from the `nx` values at `x` (`arg`: the version's
/// name of the argument).
pub unsafe fn set_continuous_states<M: Model>(
    c: Handle,
    f: &'static str,
    arg: &'static str,
    x: *const f64,
    nx: usize,
) -> Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: `x` has `nx` elements per the contract.
        let Some(x) = (unsafe { slice(x, nx) }) else {
            return null_arg(inst, f, arg);
        };
        inst.set_continuous_states(f, x)
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::me(f, mask::CONT), body) }
}

/// One of the Model Exchange arrays (states, derivatives, event
/// indicators, nominals) into the `n` values at `x`, allowed in `m`.
pub unsafe fn me_array<M: Model>(
    c: Handle,
    f: &'static str,
    m: u8,
    x: *mut f64,
    n: usize,
    get: impl FnOnce(&mut Instance<M>, &str, &mut [f64]) -> Status,
) -> Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: `x` has `n` writable elements per the contract.
        let Some(x) = (unsafe { slice_mut(x, n) }) else {
            return null_arg(inst, f, "array");
        };
        get(inst, f, x)
    };
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::me(f, m), body) }
}

/// The derivative arrays of a get or set of output or input derivatives:
/// value references, orders and values, each `nvr` long (FMI 3.0 also
/// passes `nValues`), and the names the version gives them.
pub struct DerivativeArrays<V> {
    pub vr: *const ValueReference,
    pub nvr: usize,
    pub orders: *const i32,
    pub values: V,
    pub n_values: Option<usize>,
    pub names: [&'static str; 3],
}

/// The value references and orders of `a`, after the count and pointer
/// checks.
unsafe fn references_and_orders<'a, M: Model, V>(
    inst: &Instance<M>,
    f: &str,
    a: &DerivativeArrays<V>,
) -> Result<(&'a [ValueReference], &'a [i32]), Status> {
    scalar_count(inst, f, a.nvr, a.n_values)?;
    // SAFETY: each pointer has `nvr` elements per the contract.
    let vrs = unsafe { slice(a.vr, a.nvr) }.ok_or_else(|| null_arg(inst, f, a.names[0]))?;
    // SAFETY: as above.
    let orders = unsafe { slice(a.orders, a.nvr) }.ok_or_else(|| null_arg(inst, f, a.names[1]))?;
    Ok((vrs, orders))
}

/// Output derivatives at the current communication point (Co-Simulation).
pub unsafe fn get_output_derivatives<M: Model>(
    c: Handle,
    f: &'static str,
    a: DerivativeArrays<*mut f64>,
) -> Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: forwarded module contract.
        let (vrs, orders) = match unsafe { references_and_orders(inst, f, &a) } {
            Ok(arrays) => arrays,
            Err(s) => return s,
        };
        // SAFETY: `values` has `nvr` writable elements per the contract.
        let Some(values) = (unsafe { slice_mut(a.values, a.nvr) }) else {
            return null_arg(inst, f, a.names[2]);
        };
        inst.get_output_derivatives(f, vrs, orders, values)
    };
    let m = mask::STEP | mask::TERMINATED | mask::ERROR;
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::cs(f, m), body) }
}

/// Input derivatives for the next step (Co-Simulation).
pub unsafe fn set_input_derivatives<M: Model>(
    c: Handle,
    f: &'static str,
    a: DerivativeArrays<*const f64>,
) -> Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: forwarded module contract.
        let (vrs, orders) = match unsafe { references_and_orders(inst, f, &a) } {
            Ok(arrays) => arrays,
            Err(s) => return s,
        };
        // SAFETY: `values` has `nvr` elements per the contract.
        let Some(values) = (unsafe { slice(a.values, a.nvr) }) else {
            return null_arg(inst, f, a.names[2]);
        };
        inst.set_input_derivatives(f, vrs, orders, values)
    };
    let m = mask::INSTANTIATED | mask::INIT | mask::STEP;
    // SAFETY: forwarded module contract.
    unsafe { call::<M>(c, Allowed::cs(f, m), body) }
}
