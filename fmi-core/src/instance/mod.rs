//! One FMU instance: the state machine around a [`Model`], and every FMI
//! operation as safe Rust over slices, the same for FMI 2.0 and 3.0 (the C
//! ABIs live in the `fmi2` and `fmi3` crates).

mod co_simulation;
mod derivatives;
#[allow(unsafe_code, clippy::missing_safety_doc)]
mod fmu_state;
mod model_exchange;
mod values;

pub use values::Derivative;

use std::fmt;

use crate::arrays::same_refs;
use crate::intermediate::IntermediateLink;
use crate::logging::{Category, Logger};
use crate::machine::{Allowed, FmuType, State};
use crate::model::{Model, ModelError, ModelMessage};
use crate::status::{Status, ERROR, OK, WARNING};
use crate::variable::ValueReference;

/// Tolerance on time comparisons: fmi2DoStep accepts a communication point
/// within this of the FMU time (masters compute k·h, the FMU sums steps).
pub fn time_eps(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// The longest value-reference array [`CheckedRefs`] remembers.
pub const CHECKED_REFS_MAX: usize = 32;

/// The value-reference array of the last call of one kind that passed the
/// layer's per-element checks of everything that depends on its arrays
/// only (known, of the right type and, for a set, an input without min and
/// max; for a derivative request, its orders or knowns as well, the second
/// array). Masters pass the same arrays every step; when they come again,
/// those checks are one comparison of the arrays.
#[derive(Clone, Copy)]
struct CheckedRefs {
    len: usize,
    vrs: [ValueReference; CHECKED_REFS_MAX],
    with_len: usize,
    with: [u32; CHECKED_REFS_MAX],
    /// For a set: the states in which all of them may be set.
    settable_in: u8,
}

/// An element of a request's second array: a value reference or an order.
trait Key: Copy {
    fn key(self) -> u32;
}

impl Key for u32 {
    #[inline(always)]
    fn key(self) -> u32 {
        self
    }
}

impl Key for i32 {
    #[inline(always)]
    fn key(self) -> u32 {
        self as u32
    }
}

impl CheckedRefs {
    const EMPTY: CheckedRefs = CheckedRefs {
        len: 0,
        vrs: [0; CHECKED_REFS_MAX],
        with_len: 0,
        with: [0; CHECKED_REFS_MAX],
        settable_in: 0,
    };

    #[inline]
    fn holds(&self, vrs: &[ValueReference]) -> bool {
        self.holds_with::<u32>(vrs, &[])
    }

    /// Whether `vrs` and `with` are the arrays remembered.
    #[inline]
    fn holds_with<K: Key>(&self, vrs: &[ValueReference], with: &[K]) -> bool {
        !vrs.is_empty()
            && vrs.len() == self.len
            && with.len() == self.with_len
            && same_refs(&self.vrs[..self.len], vrs)
            && self.with[..self.with_len]
                .iter()
                .zip(with)
                .fold(true, |same, (&a, &b)| same & (a == b.key()))
    }

    fn remember(&mut self, vrs: &[ValueReference], settable_in: u8) {
        self.remember_with::<u32>(vrs, &[], settable_in);
    }

    fn remember_with<K: Key>(&mut self, vrs: &[ValueReference], with: &[K], settable_in: u8) {
        if vrs.len() <= CHECKED_REFS_MAX && with.len() <= CHECKED_REFS_MAX {
            self.vrs[..vrs.len()].copy_from_slice(vrs);
            self.len = vrs.len();
            for (slot, k) in self.with.iter_mut().zip(with) {
                *slot = k.key();
            }
            self.with_len = with.len();
            self.settable_in = settable_in;
        }
    }
}

/// One FMU instance.
pub struct Instance<M: Model> {
    pub(crate) log: Logger,
    pub(crate) fmu_type: FmuType,
    pub(crate) state: State,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) tolerance: Option<f64>,
    pub(crate) model: M,
    /// FNV-1a-64 of the model's GUID, tags FMU states and their bytes.
    pub(crate) guid_hash: u64,
    /// The last fmi2GetReal array found to be all Real variables.
    checked_get_real: CheckedRefs,
    /// The last fmi2SetReal array found to be all plain Real inputs.
    checked_set_real: CheckedRefs,
    /// The last output-derivative request (value references, orders) found
    /// valid, and the last input-derivative one.
    checked_output_derivatives: CheckedRefs,
    checked_input_derivatives: CheckedRefs,
    /// The last directional-derivative request (unknowns, knowns) found
    /// valid.
    checked_jacobian: CheckedRefs,
    /// The value reference under which the ABI declares the independent
    /// variable (time), if it declares one (FMI 3.0 must): reads of it
    /// return the time.
    independent: Option<ValueReference>,
    /// The master's intermediate-update callback and the inputs it sets
    /// there (FMI 3.0 Co-Simulation, a model with intermediate inputs).
    pub(crate) intermediate: Option<IntermediateLink>,
}

impl<M: Model> Instance<M> {
    /// A just-instantiated instance (after the ABI's argument checks) of
    /// `model`, fresh from `M::new`: at its start values.
    pub fn new(log: Logger, fmu_type: FmuType, guid_hash: u64, model: M) -> Self {
        Instance {
            log,
            fmu_type,
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            model,
            guid_hash,
            checked_get_real: CheckedRefs::EMPTY,
            checked_set_real: CheckedRefs::EMPTY,
            checked_output_derivatives: CheckedRefs::EMPTY,
            checked_input_derivatives: CheckedRefs::EMPTY,
            checked_jacobian: CheckedRefs::EMPTY,
            independent: None,
            intermediate: None,
        }
    }

    /// Step with the master's inputs inside each step over `link` (a
    /// Co-Simulation instance; an empty list of required variables asks for
    /// nothing: held inputs).
    pub fn link_intermediate(&mut self, link: IntermediateLink) {
        self.intermediate = Some(link).filter(|link| !link.is_empty());
    }

    /// `check` of the arrays `vrs` and `with` unless the remembered pair of
    /// `slot` is theirs; a pair that passes is remembered, so the next call
    /// with the same arrays skips the per-reference checks.
    #[inline(always)]
    fn checked_once<K: Key>(
        &mut self,
        slot: fn(&mut Self) -> &mut CheckedRefs,
        vrs: &[ValueReference],
        with: &[K],
        check: impl FnOnce(&Self) -> Result<(), Status>,
    ) -> Result<(), Status> {
        if !slot(self).holds_with(vrs, with) {
            check(self)?;
            slot(self).remember_with(vrs, with, 0);
        }
        Ok(())
    }

    /// Declare the independent variable (time) under `vr`.
    pub fn declare_independent(&mut self, vr: ValueReference) {
        self.independent = Some(vr);
    }

    pub fn state(&self) -> State {
        self.state
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn fmu_type(&self) -> FmuType {
        self.fmu_type
    }
    pub fn model(&self) -> &M {
        &self.model
    }
    pub fn logger(&self) -> &Logger {
        &self.log
    }
    pub fn logger_mut(&mut self) -> &mut Logger {
        &mut self.log
    }
    /// FNV-1a-64 of the model's GUID (the tag of its FMU states).
    pub fn guid_hash(&self) -> u64 {
        self.guid_hash
    }

    /// Log an error (always delivered).
    pub fn error(&self, args: fmt::Arguments<'_>) -> Status {
        self.log.error(args);
        ERROR
    }

    /// Log an error and go to the Error state.
    pub fn fail(&mut self, args: fmt::Arguments<'_>) -> Status {
        self.state = State::Error;
        self.log.error(args);
        ERROR
    }

    /// The state-machine check at the top of every function: one bit test on
    /// the success path.
    #[inline]
    pub fn allowed(&self, a: Allowed) -> bool {
        if a.mask(self.fmu_type) & self.state.bit() != 0 {
            if self.log.enabled(Category::Calls) {
                self.log.debug(Category::Calls, format_args!("{}", a.name));
            }
            return true;
        }
        self.log.error(format_args!(
            "{} must not be called in state {} of a {:?} instance",
            a.name, self.state, self.fmu_type
        ));
        false
    }

    fn events(&self, args: fmt::Arguments<'_>) {
        if self.log.enabled(Category::Events) {
            self.log.debug(Category::Events, args);
        }
    }

    /// `status`, or the warning status (logged) if the model raised a
    /// warning and `status` is OK; a correction the model reports is logged
    /// with the status unchanged.
    #[inline(always)]
    fn warned(&mut self, f: &str, status: Status) -> Status {
        match self.model.take_message() {
            Some(message) if status == OK => self.report(f, message),
            _ => status,
        }
    }

    #[cold]
    #[inline(never)]
    fn report(&self, f: &str, message: ModelMessage) -> Status {
        match message {
            ModelMessage::Warning(warning) => {
                self.log.warning(format_args!("{f}: {warning}"));
                WARNING
            }
            ModelMessage::Corrected(note) => {
                self.log
                    .debug(Category::Inputs, format_args!("{f}: {note}"));
                OK
            }
        }
    }

    #[cold]
    #[inline(never)]
    fn model_error(&self, function: &str, e: &ModelError) -> Status {
        self.error(format_args!("{function}: {e}"))
    }

    // ---- common ---------------------------------------------------------

    pub fn setup_experiment(
        &mut self,
        f: &str,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        if !start.is_finite() {
            return self.error(format_args!("{f}: startTime {start} is not finite"));
        }
        if let Some(stop) = stop {
            if !stop.is_finite() || stop < start {
                return self.error(format_args!(
                    "{f}: stopTime {stop} is not a finite time >= startTime {start}"
                ));
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return self.error(format_args!("{f}: tolerance {tol} is not > 0"));
            }
        }
        self.tolerance = tolerance;
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        OK
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.state = State::InitializationMode;
        OK
    }

    pub fn exit_initialization_mode(&mut self, f: &str) -> Status {
        let backup = self.model.clone();
        if let Err(e) = self.model.exit_initialization(self.time) {
            self.model = backup;
            return self.error(format_args!(
                "{f}: {e}; the instance stays in InitializationMode"
            ));
        }
        self.state = match self.fmu_type {
            FmuType::CoSimulation => State::StepComplete,
            FmuType::ModelExchange => State::EventMode,
        };
        self.events(format_args!(
            "initialized at t = {}, now in {}",
            self.time, self.state
        ));
        OK
    }

    pub fn terminate(&mut self) -> Status {
        self.state = State::Terminated;
        OK
    }

    pub fn reset(&mut self) -> Status {
        self.model = M::new();
        self.state = State::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.tolerance = None;
        OK
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remembered_arrays_hold_for_the_same_arrays_only() {
        let mut c = CheckedRefs::EMPTY;
        assert!(!c.holds(&[]), "nothing is remembered of an empty array");
        c.remember_with(&[200, 201], &[1i32, 1], 0);
        assert!(c.holds_with(&[200, 201], &[1i32, 1]));
        for (vrs, orders) in [
            (&[200, 201][..], &[1i32, 2][..]),
            (&[200, 201], &[1]),
            (&[200], &[1, 1]),
            (&[201, 200], &[1, 1]),
            (&[200, 201], &[]),
        ] {
            assert!(!c.holds_with(vrs, orders), "{vrs:?} {orders:?}");
        }
        c.remember(&[100, 101, 102], 0b10);
        assert!(c.holds(&[100, 101, 102]) && c.settable_in == 0b10);
        assert!(!c.holds_with(&[100, 101, 102], &[1i32]));
        // Longer than it keeps: forgotten, never held.
        let long: Vec<u32> = (0..CHECKED_REFS_MAX as u32 + 1).collect();
        c.remember(&long, 0);
        assert!(c.holds(&[100, 101, 102]) && !c.holds(&long));
    }
}
