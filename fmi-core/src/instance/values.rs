//! Get and set of variable values and the directional derivative: the
//! per-element checks of the layer, skipped for the array that last passed
//! them.

use crate::arrays::all_finite;
use crate::machine::FmuType;
use crate::model::{Model, ModelError};
use crate::status::{Status, OK};
use crate::table;
use crate::variable::{Causality, ValueReference, VarType, Variable};

use super::Instance;

/// Which derivative a request asks for.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Derivative {
    /// The Jacobian times the seed: one seed per known, one result per unknown.
    Directional,
    /// The transposed Jacobian times the seed: one seed per unknown, one
    /// result per known.
    Adjoint,
}

impl<M: Model> Instance<M> {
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
            && all_finite(values);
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
    /// in Co-Simulation, whose states are the FMU's own, inputs only), or
    /// the adjoint derivative `out[j] = Σ_i seed[i] ∂unknowns[i]/∂knowns[j]`
    /// (the transposed Jacobian times `seed`, one seed per unknown).
    pub fn get_derivative(
        &mut self,
        f: &str,
        which: Derivative,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        if unknowns.is_empty() || knowns.is_empty() {
            out.fill(0.0);
            return OK;
        }
        if let Err(s) = self.check_jacobian_request(f, unknowns, knowns, seed) {
            return s;
        }
        let (result, per) = match which {
            Derivative::Directional => (
                self.model
                    .directional_derivative(unknowns, knowns, seed, out),
                "unknown",
            ),
            Derivative::Adjoint => (
                self.model.adjoint_derivative(unknowns, knowns, seed, out),
                "known",
            ),
        };
        self.derivative_result(f, result, out, per)
    }

    /// Whether a derivative request may be answered: the model provides
    /// derivatives, every unknown is an output or a state derivative and
    /// every known an input or (Model Exchange) a continuous state, and the
    /// seed is finite.
    fn check_jacobian_request(
        &mut self,
        f: &str,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
    ) -> Result<(), Status> {
        self.checked_once(
            |i| &mut i.checked_jacobian,
            unknowns,
            knowns,
            |i| i.check_jacobian_arrays(f, unknowns, knowns),
        )?;
        if let Some(i) = seed.iter().position(|x| !x.is_finite()) {
            return Err(self.error(format_args!("{f}: seed {i} is not finite ({})", seed[i])));
        }
        Ok(())
    }

    /// [`Self::check_jacobian_request`] of the unknowns and knowns.
    fn check_jacobian_arrays(
        &self,
        f: &str,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
    ) -> Result<(), Status> {
        if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
            return Err(self.error(format_args!(
                "{f}: not supported (providesDirectionalDerivative=\"false\")"
            )));
        }
        let vars = M::INFO.variables;
        for (&vr, what) in unknowns
            .iter()
            .map(|v| (v, "unknown"))
            .chain(knowns.iter().map(|v| (v, "known")))
        {
            let row = self.var(f, vr, VarType::Real)?.var;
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
                return Err(self.error(format_args!(
                    "{f}: '{}' (vr {vr}) cannot be {a_what}: it is not {wanted}",
                    row.name
                )));
            }
            if what == "known"
                && self.fmu_type == FmuType::CoSimulation
                && row.causality != Causality::Input
            {
                return Err(self.error(format_args!(
                    "{f}: '{}' (vr {vr}) cannot be a known in Co-Simulation: its continuous \
                     states are internal, only inputs can be (use Model Exchange)",
                    row.name
                )));
            }
        }
        Ok(())
    }

    /// The status of a derivative the model computed into `out`, each entry
    /// the derivative of one `entry` (unknown or known): an error if the
    /// model failed or an entry is not finite.
    fn derivative_result(
        &self,
        f: &str,
        result: Result<(), ModelError>,
        out: &[f64],
        entry: &str,
    ) -> Status {
        if let Err(e) = result {
            return self.model_error(f, &e);
        }
        if let Some(i) = out.iter().position(|x| !x.is_finite()) {
            return self.error(format_args!(
                "{f}: the derivative of {entry} {i} is not finite ({})",
                out[i]
            ));
        }
        OK
    }
}
