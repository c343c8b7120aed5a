//! What an FMU crate provides: its variable table and a [`Model`].
//!
//! The FMI layers own everything else (C ABI, state machine, logging, FMU
//! state, modelDescription.xml). A model never sees an FMI type, nor the
//! FMI version.

use std::fmt;

use crate::variable::{ValueReference, Variable};

/// The DefaultExperiment of the model description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: f64,
}

impl DefaultExperiment {
    pub const fn new(start_time: f64, stop_time: f64, step_size: f64, tolerance: f64) -> Self {
        DefaultExperiment {
            start_time,
            stop_time,
            step_size,
            tolerance,
        }
    }
}

/// A terminal: the variables a user connects in one step (a bus), written
/// to FMI 3.0's terminalsAndIcons.xml. Its members are the variables whose
/// [`Variable::terminal`] names it, in table order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Terminal {
    pub name: &'static str,
    pub description: &'static str,
}

/// Static description of an FMU: identity, variable table, default
/// experiment, terminals.
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub variables: &'static [Variable],
    pub default_experiment: DefaultExperiment,
    pub terminals: &'static [Terminal],
}

/// An error a model reports; the layer turns it into an error status and
/// logs the message through the master's logger.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// A parameter or input value the model cannot accept.
    InvalidValue {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The model cannot continue from its current state (e.g. the command
    /// attitude is undefined); the instance goes to the error state.
    Computation(String),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::InvalidValue {
                name,
                value,
                reason,
            } => write!(f, "invalid value {value} for {name}: {reason}"),
            ModelError::Computation(msg) => f.write_str(msg),
        }
    }
}

impl std::error::Error for ModelError {}

impl ModelError {
    /// An error of the model's own core, reported by its message (use as
    /// `.map_err(ModelError::from_display)`).
    pub fn from_display(e: impl fmt::Display) -> ModelError {
        ModelError::Computation(e.to_string())
    }

    /// `vr` is not a variable of that type of the model `id`.
    pub fn unknown(id: &str, vr: ValueReference) -> ModelError {
        ModelError::Computation(format!(
            "{id} has no variable of this type with value reference {vr}"
        ))
    }
}

/// What the FMI layers need from a model. Methods on the stepping path
/// (`get_*`, `set_*`, `do_step`, `get_derivatives`, state accessors) must not
/// allocate.
///
/// `Clone` serves FMU-state get/set; `serde` serves FMU-state
/// serialization. The defaults are what a model without Integer variables,
/// continuous states or events has.
pub trait Model: Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static {
    /// Identity, variable table and default experiment.
    const INFO: ModelInfo;
    /// Number of continuous states in Model Exchange (the derivative rows of
    /// the table, in order).
    const NUMBER_OF_STATES: usize = 0;
    /// Number of event indicators in Model Exchange.
    const NUMBER_OF_EVENT_INDICATORS: usize = 0;
    /// Whether [`Model::directional_derivative`] is provided (exact, not
    /// by finite differences); written to the model description.
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = false;
    /// Co-Simulation: the highest order of the output derivatives
    /// [`Model::output_derivatives`] gives (maxOutputDerivativeOrder); 0 is
    /// none.
    const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 0;
    /// Co-Simulation: the highest order of the input derivatives
    /// [`Model::set_input_derivative`] takes; above 0 the model interpolates
    /// its inputs over a step (FMI 2.0 canInterpolateInputs).
    const MAX_INPUT_DERIVATIVE_ORDER: i32 = 0;
    /// Co-Simulation: whether the model takes its Real inputs at times
    /// inside a step from the master ([`Model::do_step_intermediate`]; FMI
    /// 3.0 providesIntermediateUpdate, every Real input
    /// intermediateUpdate="true").
    const INTERMEDIATE_INPUTS: bool = false;

    /// A fresh instance: every variable at its start value (the table has no
    /// starts of its own; the layer reads them from here).
    fn new() -> Self;

    /// Read a Real variable of the table. Outputs reflect the current inputs,
    /// states and time (a model with direct feedthrough computes them here,
    /// lazily).
    fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError>;
    /// Write a Real variable of the table. The layer has already rejected NaN
    /// and infinite values, values outside the table's min/max, and
    /// variables whose causality/variability forbid the write now.
    fn set_real(&mut self, vr: ValueReference, value: f64) -> Result<(), ModelError>;

    /// Whether the model's parameters are consistent (e.g. `m > 0`): checked
    /// on a copy before a parameter is written, so a rejected set changes
    /// nothing. Default: always.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }
    /// Check a parameter value before any of an array is written. Called for
    /// every variable except inputs: an input is checked by the layer alone
    /// (finite, within min/max), which keeps the per-step input writes
    /// cheap. Default: [`Model::validate`] on a copy with the value set.
    fn check_real(&self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        let mut probe = self.clone();
        probe.set_real(vr, value)?;
        probe.validate()
    }
    /// Like [`Model::check_real`] for Integer variables.
    fn check_integer(&self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        let mut probe = self.clone();
        probe.set_integer(vr, value)?;
        probe.validate()
    }
    fn get_integer(&mut self, vr: ValueReference) -> Result<i32, ModelError> {
        Err(ModelError::unknown(Self::INFO.model_identifier, vr))
    }
    fn set_integer(&mut self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        let _ = value;
        Err(ModelError::unknown(Self::INFO.model_identifier, vr))
    }

    /// Leaving initialization mode: check parameters, compute initial states,
    /// handle events at `t0`.
    fn exit_initialization(&mut self, t0: f64) -> Result<(), ModelError>;

    /// Co-Simulation: advance from `t` by `h > 0` with inputs held.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError>;
    /// Co-Simulation: advance from `t` by `h > 0` asking `source` for the
    /// Real inputs at each time in (t, t + h] where the model evaluates them,
    /// in non-decreasing order; the inputs at `t` are the ones set before the
    /// step. Default: inputs held ([`Model::do_step`]).
    fn do_step_intermediate(
        &mut self,
        t: f64,
        h: f64,
        source: &mut dyn InputSource,
    ) -> Result<(), ModelError> {
        let _ = source;
        self.do_step(t, h)
    }

    /// Model Exchange: set the independent variable. Default: the model does
    /// not depend on time between events.
    fn set_time(&mut self, t: f64) {
        let _ = t;
    }
    /// Model Exchange: the continuous states in derivative-row order.
    fn get_continuous_states(&self, x: &mut [f64]) {
        let _ = x;
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let _ = x;
        Ok(())
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        let _ = dx;
        Ok(())
    }
    fn get_event_indicators(&mut self, z: &mut [f64]) {
        let _ = z;
    }
    /// Apply the time events due at `t` (Model Exchange event update, after
    /// fmi2NewDiscreteStates/fmi3UpdateDiscreteStates). Default: none.
    fn handle_events(&mut self, t: f64) {
        let _ = t;
    }
    /// The model's event update at `t`: [`Model::handle_events`], then the
    /// next time event, if any.
    fn update_discrete_states(&mut self, t: f64) -> Result<Option<f64>, ModelError> {
        self.handle_events(t);
        Ok(self.next_time_event())
    }
    /// Whether the last [`Model::update_discrete_states`] changed the
    /// continuous states (valuesOfContinuousStatesChanged). Default: no, the
    /// events of a model without state resets.
    fn continuous_states_changed(&self) -> bool {
        false
    }
    /// The next time event after the current time, if any.
    fn next_time_event(&self) -> Option<f64> {
        None
    }
    /// The directional derivative `out[i] = Σ_j ∂unknowns[i]/∂knowns[j] ·
    /// seed[j]` at the current time, states and inputs. The layer has
    /// checked that every unknown is an output or a state derivative and
    /// every known an input or a continuous state (each a Real variable of
    /// the table), and that the seed is finite. Default: not provided.
    fn directional_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let _ = (unknowns, knowns, seed, out);
        Err(ModelError::Computation(
            "directional derivatives are not provided".into(),
        ))
    }
    /// The adjoint derivative `out[j] = Σ_i seed[i] · ∂unknowns[i]/∂knowns[j]`
    /// (one seed per unknown, one result per known), checked by the layer
    /// as [`Model::directional_derivative`]. Default: from the directional
    /// derivative along each known in turn, so the two agree to the
    /// rounding of the sum.
    fn adjoint_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let mut column = vec![0.0; unknowns.len()];
        for (&known, o) in knowns.iter().zip(out.iter_mut()) {
            self.directional_derivative(unknowns, &[known], &[1.0], &mut column)?;
            *o = seed.iter().zip(&column).map(|(s, c)| s * c).sum();
        }
        Ok(())
    }
    /// Co-Simulation: the `orders[i]`-th time derivative of the output
    /// `vrs[i]` into `out[i]`, at the current time and states, inputs held.
    /// The layer has checked that each is a Real output and each order in
    /// `1..=MAX_OUTPUT_DERIVATIVE_ORDER`. Default: not provided.
    fn output_derivatives(
        &mut self,
        vrs: &[ValueReference],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let _ = (vrs, orders, out);
        Err(ModelError::Computation(
            "output derivatives are not provided".into(),
        ))
    }
    /// Co-Simulation: the `order`-th time derivative of the input `vr` at the
    /// current communication point, for the next step (over which the model
    /// extrapolates the input with it). The layer has checked that `vr` is a
    /// Real input, `order` in `1..=MAX_INPUT_DERIVATIVE_ORDER` and `value`
    /// finite. Default: not taken.
    fn set_input_derivative(
        &mut self,
        vr: ValueReference,
        order: i32,
        value: f64,
    ) -> Result<(), ModelError> {
        let _ = (vr, order, value);
        Err(ModelError::Computation(
            "input derivatives are not taken".into(),
        ))
    }
    /// What the last call has to say beside its result, taken by the layer:
    /// a warning it logs and returns the warning status for, or a note on
    /// a corrected input it logs (category logInputs) with the status
    /// unchanged. Default: never.
    #[inline(always)]
    fn take_message(&mut self) -> Option<ModelMessage> {
        None
    }
}

/// A model's word on a call that succeeded ([`Model::take_message`]).
#[derive(Clone, Debug, PartialEq)]
pub enum ModelMessage {
    /// The model computed on but something is not quite right: the call
    /// returns the warning status.
    Warning(String),
    /// The model corrected an input within what it takes as is (e.g. a
    /// measured rotation off SO(3) by round-off or a master's difference
    /// quotient): the call's status stands.
    Corrected(String),
}

/// Where a model's Real inputs inside a Co-Simulation step come from
/// ([`Model::do_step_intermediate`]): the master, asked through the FMI
/// version's callback.
pub trait InputSource {
    /// The inputs at `time`: `apply(vr, value)` for each Real input the
    /// master gave anew (the others keep their values).
    fn inputs_at(&mut self, time: f64, apply: &mut dyn FnMut(ValueReference, f64));
}

/// Spread the seed of a directional-derivative request over the knowns, for
/// a model that evaluates its physics once in dual numbers: the seed of the
/// continuous state `states[k]` goes into `dx[k]`, that of an input into the
/// place `input` finds for it in `du`. A known that is neither is an error
/// (the layer has checked the request against ModelStructure before).
pub fn spread_seed<M: Model, U>(
    knowns: &[ValueReference],
    seed: &[f64],
    states: &[ValueReference],
    dx: &mut [f64],
    du: &mut U,
    input: fn(&mut U, ValueReference) -> Option<&mut f64>,
) -> Result<(), ModelError> {
    for (&vr, &ds) in knowns.iter().zip(seed) {
        let place = match states.iter().position(|&state| state == vr) {
            Some(k) => &mut dx[k],
            None => {
                input(du, vr).ok_or_else(|| ModelError::unknown(M::INFO.model_identifier, vr))?
            }
        };
        *place += ds;
    }
    Ok(())
}
