//! One FMU instance: the state machine around a [`Model`], and every FMI
//! operation as safe Rust over slices, the same for FMI 2.0 and 3.0 (the C
//! ABIs live in the `fmi2` and `fmi3` crates).

use std::fmt;

use crate::logging::{Category, Logger};
use crate::machine::{Allowed, FmuType, State};
use crate::model::{Model, ModelError};
use crate::status::{Status, ERROR, OK, WARNING};
use crate::table;
use crate::variable::{Causality, ValueReference, VarType, Variable};

/// Tolerance on time comparisons: fmi2DoStep accepts a communication point
/// within this of the FMU time (masters compute k·h, the FMU sums steps).
pub fn time_eps(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// The longest value-reference array [`CheckedRefs`] remembers.
pub const CHECKED_REFS_MAX: usize = 32;

/// The value-reference array of the last get or set that passed the layer's
/// per-element checks of everything that depends on the value reference only
/// (known, of the right type and, for a set, an input without min and max).
/// Masters pass the same array every step; when it comes again, those
/// checks are one comparison of the arrays.
#[derive(Clone, Copy)]
struct CheckedRefs {
    len: usize,
    vrs: [ValueReference; CHECKED_REFS_MAX],
    /// For a set: the states in which all of them may be set.
    settable_in: u8,
}

impl CheckedRefs {
    const EMPTY: CheckedRefs = CheckedRefs {
        len: 0,
        vrs: [0; CHECKED_REFS_MAX],
        settable_in: 0,
    };

    #[inline]
    fn holds(&self, vrs: &[ValueReference]) -> bool {
        // Without early exit (a few dozen elements): compiles to vector
        // compares instead of a call to memcmp.
        !vrs.is_empty()
            && vrs.len() == self.len
            && self.vrs[..self.len]
                .iter()
                .zip(vrs)
                .fold(true, |same, (a, b)| same & (a == b))
    }

    fn remember(&mut self, vrs: &[ValueReference], settable_in: u8) {
        if vrs.len() <= CHECKED_REFS_MAX {
            self.vrs[..vrs.len()].copy_from_slice(vrs);
            self.len = vrs.len();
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
    /// The value reference under which the ABI declares the independent
    /// variable (time), if it declares one (FMI 3.0 must): reads of it
    /// return the time.
    independent: Option<ValueReference>,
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
            independent: None,
        }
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

    // ---- get/set ----------------------------------------------------------

    /// The table row of `vr` if it has type `ty`, else log and `Err(ERROR)`.
    #[inline]
    fn var(&self, function: &str, vr: ValueReference, ty: VarType) -> Result<table::Row, Status> {
        match table::lookup::<M>(vr) {
            Some(row) if row.var.var_type == ty => Ok(row),
            found => Err(self.wrong_reference(function, vr, ty, found)),
        }
    }

    #[cold]
    #[inline(never)]
    fn wrong_reference(
        &self,
        function: &str,
        vr: ValueReference,
        ty: VarType,
        found: Option<table::Row>,
    ) -> Status {
        match found {
            Some(row) => self.error(format_args!(
                "{function}: value reference {vr} ('{}') is a {:?} variable, not {ty:?}",
                row.var.name, row.var.var_type
            )),
            None => self.error(format_args!("{function}: unknown value reference {vr}")),
        }
    }

    /// Common validation of one element to set: settable in this state (one
    /// bit of the table's precomputed mask), finite, within [min, max].
    #[inline]
    fn check_set(&self, function: &str, row: table::Row, value: f64) -> Result<(), Status> {
        let v = row.var;
        let in_range = value.is_finite()
            && !v.min.is_some_and(|lo| value < lo)
            && !v.max.is_some_and(|hi| value > hi);
        if row.settable_in & self.state.bit() != 0 && in_range {
            Ok(())
        } else {
            Err(self.rejected_set(function, v, value))
        }
    }

    #[cold]
    #[inline(never)]
    fn rejected_set(&self, function: &str, v: &Variable, value: f64) -> Status {
        if let Err(why) = crate::machine::settable(v, self.state) {
            return self.error(format_args!(
                "{function}: '{}' (vr {}) {why} (state {})",
                v.name, v.value_reference, self.state
            ));
        }
        if !value.is_finite() {
            return self.error(format_args!(
                "{function}: value {value} for '{}' (vr {}) is not finite",
                v.name, v.value_reference
            ));
        }
        self.error(format_args!(
            "{function}: value {value} for '{}' (vr {}) is outside [{}, {}]",
            v.name,
            v.value_reference,
            v.min.unwrap_or(f64::NEG_INFINITY),
            v.max.unwrap_or(f64::INFINITY)
        ))
    }

    /// `status`, or the warning status (logged) if the model raised a
    /// warning and `status` is OK.
    #[inline(always)]
    fn warned(&mut self, f: &str, status: Status) -> Status {
        match self.model.take_warning() {
            Some(w) if status == OK => self.warn(f, &w),
            _ => status,
        }
    }

    #[cold]
    #[inline(never)]
    fn warn(&self, f: &str, warning: &str) -> Status {
        self.log.warning(format_args!("{f}: {warning}"));
        WARNING
    }

    #[cold]
    #[inline(never)]
    fn model_error(&self, function: &str, e: &ModelError) -> Status {
        self.error(format_args!("{function}: {e}"))
    }

    #[cold]
    #[inline(never)]
    fn non_finite_output(&self, f: &str, vr: ValueReference, x: f64) -> Status {
        let name = table::find::<M>(vr).map_or("?", |v| v.name);
        self.error(format_args!(
            "{f}: '{name}' (vr {vr}) evaluated to the non-finite value {x}"
        ))
    }

    /// fmi2GetReal. On an error the elements before the offending one are
    /// written, the rest are left as they were; a non-finite model value is
    /// never handed out. The per-reference checks are skipped for the array
    /// that last passed them.
    #[inline(always)]
    pub fn get_real(&mut self, f: &str, vrs: &[ValueReference], values: &mut [f64]) -> Status {
        if self.checked_get_real.holds(vrs) {
            let status = self.read_reals::<false>(f, vrs, values);
            return self.warned(f, status);
        }
        let status = self.read_reals::<true>(f, vrs, values);
        // An array with the independent variable in it keeps being checked.
        if status == OK && !self.independent.is_some_and(|t| vrs.contains(&t)) {
            self.checked_get_real.remember(vrs, 0);
        }
        self.warned(f, status)
    }

    /// The loop of fmi2GetReal, with the per-reference checks if `CHECKED`
    /// (a constant, so each of the two loops has no test for it).
    #[inline(always)]
    fn read_reals<const CHECKED: bool>(
        &mut self,
        f: &str,
        vrs: &[ValueReference],
        values: &mut [f64],
    ) -> Status {
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            if CHECKED {
                if Some(vr) == self.independent {
                    *out = self.time;
                    continue;
                }
                if let Err(s) = self.var(f, vr, VarType::Real) {
                    return s;
                }
            }
            match self.model.get_real(vr) {
                Ok(x) if x.is_finite() => *out = x,
                Ok(x) => return self.non_finite_output(f, vr, x),
                Err(e) => return self.model_error(f, &e),
            }
        }
        OK
    }

    pub fn get_integer(&mut self, f: &str, vrs: &[ValueReference], values: &mut [i32]) -> Status {
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            if let Err(s) = self.var(f, vr, VarType::Integer) {
                return s;
            }
            match self.model.get_integer(vr) {
                Ok(x) => *out = x,
                Err(e) => return self.model_error(f, &e),
            }
        }
        OK
    }

    /// fmi2SetReal: the whole array is validated first, then applied, so a
    /// rejected call changes nothing. For the array that last passed as plain
    /// inputs only the value checks remain (finite, settable now).
    pub fn set_real(&mut self, f: &str, vrs: &[ValueReference], values: &[f64]) -> Status {
        let known = &self.checked_set_real;
        let remembered = known.holds(vrs)
            && known.settable_in & self.state.bit() != 0
            && values.len() == vrs.len()
            && values.iter().fold(true, |ok, x| ok & x.is_finite());
        if !remembered {
            match self.validate_set(f, VarType::Real, vrs, values, |x| x, M::check_real) {
                Ok(0) => {}
                Ok(plain_inputs_in) => self.checked_set_real.remember(vrs, plain_inputs_in),
                Err(s) => return s,
            }
        }
        self.apply_set(f, vrs, values, M::set_real)
    }

    pub fn set_integer(&mut self, f: &str, vrs: &[ValueReference], values: &[i32]) -> Status {
        let checked = self.validate_set(
            f,
            VarType::Integer,
            vrs,
            values,
            |x| x as f64,
            M::check_integer,
        );
        match checked {
            Ok(_) => self.apply_set(f, vrs, values, M::set_integer),
            Err(s) => s,
        }
    }

    /// The checks of fmi2SetReal/fmi2SetInteger on every element: by the
    /// layer (type, state, finite, min/max) and, unless an input, by the
    /// model. `Ok` carries the states in which all of them may be set if
    /// they are all inputs without min and max (nothing else to check for
    /// them next time but the values), else 0.
    #[inline]
    fn validate_set<T: Copy>(
        &self,
        function: &str,
        ty: VarType,
        vrs: &[ValueReference],
        values: &[T],
        as_f64: impl Fn(T) -> f64,
        check: impl Fn(&M, ValueReference, T) -> Result<(), ModelError>,
    ) -> Result<u8, Status> {
        let mut plain_inputs_in = u8::MAX;
        for (&vr, &x) in vrs.iter().zip(values) {
            let row = self.var(function, vr, ty)?;
            self.check_set(function, row, as_f64(x))?;
            let v = row.var;
            if v.causality != Causality::Input {
                check(&self.model, vr, x).map_err(|e| self.model_error(function, &e))?;
                plain_inputs_in = 0;
            } else if v.min.is_some() || v.max.is_some() {
                plain_inputs_in = 0;
            } else {
                plain_inputs_in &= row.settable_in;
            }
        }
        Ok(plain_inputs_in)
    }

    /// Write every element (after [`Self::validate_set`]).
    #[inline]
    fn apply_set<T: Copy>(
        &mut self,
        function: &str,
        vrs: &[ValueReference],
        values: &[T],
        set: impl Fn(&mut M, ValueReference, T) -> Result<(), ModelError>,
    ) -> Status {
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Err(e) = set(&mut self.model, vr, x) {
                return self.model_error(function, &e);
            }
        }
        OK
    }

    /// fmi2Get/SetBoolean/String: the models have no such variables.
    pub fn no_such_type(&self, function: &str, vrs: &[ValueReference]) -> Status {
        match vrs.first() {
            None => OK,
            Some(&vr) => match table::find::<M>(vr) {
                Some(v) => self.error(format_args!(
                    "{function}: value reference {vr} ('{}') is a {:?} variable",
                    v.name, v.var_type
                )),
                None => self.error(format_args!("{function}: unknown value reference {vr}")),
            },
        }
    }

    /// The directional derivative of `unknowns` (outputs, state
    /// derivatives) along `seed` over `knowns` (inputs, continuous states;
    /// in Co-Simulation, whose states are the FMU's own, inputs only).
    pub fn get_directional_derivative(
        &mut self,
        f: &str,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        if unknowns.is_empty() || knowns.is_empty() {
            out.fill(0.0);
            return OK;
        }
        if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
            return self.error(format_args!(
                "{f}: not supported (providesDirectionalDerivative=\"false\")"
            ));
        }
        let vars = M::INFO.variables;
        for (&vr, what) in unknowns
            .iter()
            .map(|v| (v, "unknown"))
            .chain(knowns.iter().map(|v| (v, "known")))
        {
            let row = match self.var(f, vr, VarType::Real) {
                Ok(row) => row.var,
                Err(s) => return s,
            };
            let fits = if what == "unknown" {
                row.causality == Causality::Output || row.derivative_of.is_some()
            } else {
                table::is_known(vars, row) && row.causality != Causality::Independent
            };
            if !fits {
                let (a_what, wanted) = if what == "unknown" {
                    ("an unknown", "an output or a state derivative")
                } else {
                    ("a known", "an input or a continuous state")
                };
                return self.error(format_args!(
                    "{f}: '{}' (vr {vr}) cannot be {a_what}: it is not {wanted}",
                    row.name
                ));
            }
            if what == "known"
                && self.fmu_type == FmuType::CoSimulation
                && row.causality != Causality::Input
            {
                return self.error(format_args!(
                    "{f}: '{}' (vr {vr}) cannot be a known in Co-Simulation: its continuous \
                     states are internal, only inputs can be (use Model Exchange)",
                    row.name
                ));
            }
        }
        if let Some(i) = seed.iter().position(|x| !x.is_finite()) {
            return self.error(format_args!("{f}: seed {i} is not finite ({})", seed[i]));
        }
        if let Err(e) = self
            .model
            .directional_derivative(unknowns, knowns, seed, out)
        {
            return self.model_error(f, &e);
        }
        if let Some(i) = out.iter().position(|x| !x.is_finite()) {
            return self.error(format_args!(
                "{f}: the derivative of unknown {i} is not finite ({})",
                out[i]
            ));
        }
        OK
    }

    // ---- Co-Simulation ----------------------------------------------------

    #[inline(always)]
    pub fn do_step(&mut self, f: &str, t: f64, h: f64) -> Status {
        if !(h.is_finite() && h > 0.0) {
            return self.error(format_args!("{f}: communicationStepSize {h} is not > 0"));
        }
        if !t.is_finite() || (t - self.time).abs() > time_eps(t) {
            return self.error(format_args!(
                "{f}: currentCommunicationPoint {t} does not match the FMU time {}",
                self.time
            ));
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + time_eps(stop) {
                return self.error(format_args!(
                    "{f}: a step from {t} by {h} goes past the stop time {stop}"
                ));
            }
        }
        match self.model.do_step(t, h) {
            Ok(()) => {
                self.time = t + h;
                self.warned(f, OK)
            }
            Err(e) => self.fail(format_args!(
                "{f}: step from t = {t} by h = {h} failed: {e}"
            )),
        }
    }

    // ---- Model Exchange ---------------------------------------------------

    pub fn enter_event_mode(&mut self) -> Status {
        self.state = State::EventMode;
        self.events(format_args!("event mode at t = {}", self.time));
        OK
    }

    /// fmi2NewDiscreteStates: (valuesOfContinuousStatesChanged, next time
    /// event).
    pub fn new_discrete_states(&mut self, f: &str) -> Result<(bool, Option<f64>), Status> {
        match self.model.update_discrete_states(self.time) {
            Ok(Some(next)) if !next.is_finite() => Err(self.fail(format_args!(
                "{f}: the model returned the non-finite next event time {next}"
            ))),
            Ok(next) => {
                let changed = self.model.continuous_states_changed();
                self.events(format_args!(
                    "event update at t = {}: states changed {changed}, next time event {next:?}",
                    self.time
                ));
                Ok((changed, next))
            }
            Err(e) => Err(self.fail(format_args!("{f}: {e}"))),
        }
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.state = State::ContinuousTimeMode;
        OK
    }

    pub fn set_time(&mut self, f: &str, t: f64) -> Status {
        if !t.is_finite() {
            return self.error(format_args!("{f}: time {t} is not finite"));
        }
        self.time = t;
        self.model.set_time(t);
        OK
    }

    fn check_len(
        &self,
        function: &str,
        what: &str,
        n: usize,
        expected: usize,
    ) -> Result<(), Status> {
        if n == expected {
            Ok(())
        } else {
            Err(self.error(format_args!(
                "{function}: {what} is {n} but the model has {expected}"
            )))
        }
    }

    pub fn set_continuous_states(&mut self, f: &str, x: &[f64]) -> Status {
        if let Err(s) = self.check_len(f, "nx", x.len(), M::NUMBER_OF_STATES) {
            return s;
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return self.error(format_args!(
                "{f}: state {i} has the non-finite value {}",
                x[i]
            ));
        }
        match self.model.set_continuous_states(x) {
            Ok(()) => OK,
            Err(e) => self.model_error(f, &e),
        }
    }

    pub fn get_continuous_states(&mut self, f: &str, x: &mut [f64]) -> Status {
        if let Err(s) = self.check_len(f, "nx", x.len(), M::NUMBER_OF_STATES) {
            return s;
        }
        self.model.get_continuous_states(x);
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return self.error(format_args!("{f}: state {i} is not finite ({})", x[i]));
        }
        OK
    }

    pub fn get_derivatives(&mut self, f: &str, dx: &mut [f64]) -> Status {
        if let Err(s) = self.check_len(f, "nx", dx.len(), M::NUMBER_OF_STATES) {
            return s;
        }
        if let Err(e) = self.model.get_derivatives(dx) {
            return self.model_error(f, &e);
        }
        if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
            return self.error(format_args!(
                "{f}: derivative {i} is not finite ({})",
                dx[i]
            ));
        }
        self.warned(f, OK)
    }

    pub fn get_event_indicators(&mut self, f: &str, z: &mut [f64]) -> Status {
        if let Err(s) = self.check_len(f, "ni", z.len(), M::NUMBER_OF_EVENT_INDICATORS) {
            return s;
        }
        self.model.get_event_indicators(z);
        if let Some(i) = z.iter().position(|v| !v.is_finite()) {
            return self.error(format_args!(
                "{f}: event indicator {i} is not finite ({})",
                z[i]
            ));
        }
        OK
    }

    pub fn get_nominals(&mut self, f: &str, x: &mut [f64]) -> Status {
        if let Err(s) = self.check_len(f, "nx", x.len(), M::NUMBER_OF_STATES) {
            return s;
        }
        x.fill(1.0);
        OK
    }
}
