//! Inputs inside a Co-Simulation step (FMI 3.0 Intermediate Update Mode):
//! the mechanism FMI 3.0 has in place of FMI 2.0's input derivatives. A model
//! with [`Model::INTERMEDIATE_INPUTS`] asks the master, through the version's
//! callback ([`IntermediateUpdate`]), for its Real inputs at the times inside
//! a step where it evaluates them; the master evaluates its extrapolation and
//! answers with fmi3SetFloat64 from inside the callback.
//!
//! That set arrives for the instance whose step is running and holds it, so
//! it must not touch the instance: it goes to the step's [`Session`], found
//! through a thread-local list (the FMI contract: one instance is not called
//! from two threads at once, and the callback runs on the step's thread),
//! and the step applies the values once the callback returns. Any other call
//! on that instance meanwhile is refused the same way.

use std::cell::{Cell, RefCell};
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::arrays::{all_finite, same_refs};
use crate::logging::Logger;
use crate::model::{InputSource, Model, ModelError};
use crate::status::{Status, ERROR, OK};
use crate::table;
use crate::variable::{Causality, ValueReference, VarType};

/// The version's callback into the master.
pub trait IntermediateUpdate {
    /// Intermediate Update Mode at `time`, asking for inputs
    /// (intermediateVariableSetRequested): nothing to get, the internal step
    /// not finished, no early return.
    fn request_inputs(&self, time: f64);
}

/// What an instance keeps for a master that gave the callback and the
/// inputs it sets in it (requiredIntermediateVariables).
pub struct IntermediateLink {
    update: Box<dyn IntermediateUpdate>,
    required: Vec<ValueReference>,
    /// No required variable has a min or a max: a set of all of them, in
    /// their order, needs its values checked finite only.
    unbounded: bool,
    /// What one callback sets; kept so that a step allocates nothing.
    pending: Pending,
}

/// The value references and values the master set in one callback, in
/// the order given.
#[derive(Default)]
struct Pending {
    vrs: Vec<ValueReference>,
    values: Vec<f64>,
}

impl IntermediateLink {
    /// The link for `M`, or why the master's list is wrong: every required
    /// variable must be a Real input of a model with intermediate inputs.
    pub fn new<M: Model>(
        f: &str,
        update: Box<dyn IntermediateUpdate>,
        required: &[ValueReference],
    ) -> Result<Self, String> {
        if !M::INTERMEDIATE_INPUTS {
            return Err(format!(
                "{f}: requiredIntermediateVariables given, but {} has no intermediate variables \
                 (providesIntermediateUpdate=\"false\")",
                M::INFO.model_identifier
            ));
        }
        let mut unbounded = true;
        for &vr in required {
            match table::find::<M>(vr) {
                Some(v) if v.causality == Causality::Input && v.var_type == VarType::Real => {
                    unbounded &= v.min.is_none() && v.max.is_none();
                }
                Some(v) => {
                    return Err(format!(
                        "{f}: requiredIntermediateVariables: '{}' (vr {vr}) is not an \
                         intermediate variable (only the Real inputs are)",
                        v.name
                    ))
                }
                None => {
                    return Err(format!(
                        "{f}: requiredIntermediateVariables: unknown value reference {vr}"
                    ))
                }
            }
        }
        Ok(IntermediateLink {
            update,
            unbounded,
            pending: Pending {
                vrs: Vec::with_capacity(required.len()),
                values: Vec::with_capacity(required.len()),
            },
            required: required.to_vec(),
        })
    }
}

impl IntermediateLink {
    pub(crate) fn is_empty(&self) -> bool {
        self.required.is_empty()
    }
}

/// One running step's end of the link, where the master's calls land.
pub struct Session<'a> {
    /// The instance (its address: the handle the master holds).
    handle: *const (),
    required: &'a [ValueReference],
    /// See [`IntermediateLink`].
    unbounded: bool,
    pending: RefCell<Pending>,
    /// Messages of refused calls, logged when the callback returns.
    refused: RefCell<Vec<String>>,
    /// The session of a step running further out on this thread (a master
    /// stepping another instance from inside a callback).
    outer: *const Session<'static>,
}

thread_local! {
    static INNERMOST: Cell<*const Session<'static>> = const { Cell::new(ptr::null()) };
}

/// Steps with a session running in the process: while none is, every call
/// skips the thread-local look-up (a function call in a shared library).
/// A thread always sees its own sessions counted.
static SESSIONS: AtomicUsize = AtomicUsize::new(0);

/// The session of a step of the instance `handle` running on this thread.
#[inline(always)]
pub fn with_session<R>(handle: *const (), f: impl FnOnce(&Session<'_>) -> R) -> Option<R> {
    if SESSIONS.load(Ordering::Relaxed) == 0 {
        return None;
    }
    find_session(handle, f)
}

#[cold]
#[inline(never)]
fn find_session<R>(handle: *const (), f: impl FnOnce(&Session<'_>) -> R) -> Option<R> {
    let mut p = INNERMOST.with(Cell::get);
    while !p.is_null() {
        // SAFETY: every pointer in the list is a session registered by
        // `Active::enter` on this thread whose step has not returned: it
        // deregisters (on return and unwind) before the session is dropped.
        let session = unsafe { &*p };
        if session.handle == handle {
            return Some(f(session));
        }
        p = session.outer;
    }
    None
}

/// The registration of a session for as long as its step runs.
struct Active;

impl Active {
    fn enter(session: &mut Session<'_>) -> Active {
        session.outer = INNERMOST.with(Cell::get);
        let p: *const Session<'_> = session;
        INNERMOST.with(|top| top.set(p.cast()));
        SESSIONS.fetch_add(1, Ordering::Relaxed);
        Active
    }
}

impl Drop for Active {
    fn drop(&mut self) {
        SESSIONS.fetch_sub(1, Ordering::Relaxed);
        INNERMOST.with(|top| {
            // SAFETY: the innermost session is the one this guard entered;
            // it is still alive (the guard drops first).
            let outer = unsafe { (*top.get()).outer };
            top.set(outer);
        });
    }
}

impl Session<'_> {
    /// fmi3SetFloat64 in Intermediate Update Mode: each value reference
    /// among the required ones, each value finite and within min/max; a
    /// refused call changes nothing.
    pub fn set_reals<M: Model>(&self, f: &str, vrs: &[ValueReference], values: &[f64]) -> Status {
        // The master's usual set: every required variable in their order,
        // none with a min or max; else each value reference looked up.
        let all_required = self.unbounded && same_refs(vrs, self.required);
        if !(all_required && all_finite(values)) {
            if let Err(refused) = self.check_each::<M>(f, vrs, values) {
                return refused;
            }
        }
        let n = vrs.len().min(values.len());
        let mut pending = self.pending.borrow_mut();
        pending.vrs.extend_from_slice(&vrs[..n]);
        pending.values.extend_from_slice(&values[..n]);
        OK
    }

    /// The checks of [`Session::set_reals`] value by value.
    #[cold]
    #[inline(never)]
    fn check_each<M: Model>(
        &self,
        f: &str,
        vrs: &[ValueReference],
        values: &[f64],
    ) -> Result<(), Status> {
        for (&vr, &x) in vrs.iter().zip(values) {
            if !self.required.contains(&vr) {
                return Err(self.refuse(format!(
                    "{f}: value reference {vr} is not among the requiredIntermediateVariables: \
                     it cannot be set in Intermediate Update Mode"
                )));
            }
            let Some(v) = table::find::<M>(vr) else {
                return Err(self.refuse(format!("{f}: unknown value reference {vr}")));
            };
            let in_range =
                x.is_finite() && !v.min.is_some_and(|lo| x < lo) && !v.max.is_some_and(|hi| x > hi);
            if !in_range {
                return Err(self.refuse(format!(
                    "{f}: value {x} for '{}' (vr {vr}) is not finite or outside its range \
                     (Intermediate Update Mode)",
                    v.name
                )));
            }
        }
        Ok(())
    }

    /// Any other call on the instance while its step runs.
    pub fn refuse_call(&self, f: &str) -> Status {
        self.refuse(format!(
            "{f}: not allowed in Intermediate Update Mode (the master may only set the \
             requiredIntermediateVariables with fmi3SetFloat64 there)"
        ))
    }

    /// A refused call: its message is logged when the callback returns.
    #[cold]
    pub(crate) fn refuse(&self, message: String) -> Status {
        self.refused.borrow_mut().push(message);
        ERROR
    }
}

/// The model's [`InputSource`] over the link.
struct Source<'s, 'a> {
    update: &'s dyn IntermediateUpdate,
    session: &'s Session<'a>,
    log: &'s Logger,
}

impl InputSource for Source<'_, '_> {
    fn inputs_at(&mut self, time: f64, apply: &mut dyn FnMut(&[ValueReference], &[f64])) {
        self.update.request_inputs(time);
        let mut pending = self.session.pending.borrow_mut();
        apply(&pending.vrs, &pending.values);
        pending.vrs.clear();
        pending.values.clear();
        drop(pending);
        for message in self.session.refused.borrow_mut().drain(..) {
            self.log.error(format_args!("{message}"));
        }
    }
}

/// [`Model::do_step_intermediate`] of `model` over `link`, the instance at
/// `handle` (whose `log` and `model` these are) being stepped.
pub fn step<M: Model>(
    handle: *const (),
    link: &mut IntermediateLink,
    log: &Logger,
    model: &mut M,
    t: f64,
    h: f64,
) -> Result<(), ModelError> {
    let IntermediateLink {
        update,
        required,
        unbounded,
        pending,
    } = link;
    let mut session = Session {
        handle,
        required,
        unbounded: *unbounded,
        pending: RefCell::new(std::mem::take(pending)),
        refused: RefCell::new(Vec::new()),
        outer: ptr::null(),
    };
    let result = {
        let active = Active::enter(&mut session);
        let mut source = Source {
            update: update.as_ref(),
            session: &session,
            log,
        };
        let result = model.do_step_intermediate(t, h, &mut source);
        drop(active);
        result
    };
    let mut buffer = session.pending.into_inner();
    buffer.vrs.clear();
    buffer.values.clear();
    *pending = buffer;
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_session_outside_a_step() {
        assert!(with_session(ptr::null(), |_| ()).is_none());
        assert!(with_session(ptr::dangling::<()>(), |_| ()).is_none());
    }
}
