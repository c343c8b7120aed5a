//! What an FMU crate provides: a variable table and a [`Model`] implementation.
//!
//! The FMI layer owns everything else (C ABI, state machine, logging, FMU
//! state, modelDescription.xml). A model never sees an FMI type.

use std::fmt;

/// FMI 2.0 value reference.
pub type ValueReference = u32;

/// The FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// One row of an FMU's variable table: the single source of the variable's
/// name, value reference, type, causality, start, unit and description for the
/// code, the XML and the documentation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: ValueReference,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` writes no `initial` attribute (the standard's default applies).
    pub initial: Option<Initial>,
    /// Start value (integers are stored exactly as f64). The layer applies it
    /// through [`Model::set_real`]/[`Model::set_integer`] on instantiation and
    /// reset, so the XML and the FMU's own initial values cannot disagree.
    pub start: Option<f64>,
    /// Unit name from the layer's unit catalogue (`crate::units`), if any.
    pub unit: Option<&'static str>,
    pub description: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For a derivative `der(x)`: the value reference of `x`. The order of the
    /// derivative rows in the table is the order of the continuous states.
    pub derivative_of: Option<ValueReference>,
    /// For outputs and derivatives: the value references of the knowns
    /// (inputs, continuous states) this unknown depends on. Written to
    /// ModelStructure/Outputs and /Derivatives.
    pub depends_on: &'static [ValueReference],
}

impl Variable {
    /// A row with every optional field empty; build tables with struct update
    /// syntax: `Variable { name: .., ..Variable::EMPTY }`.
    pub const EMPTY: Variable = Variable {
        name: "",
        value_reference: 0,
        var_type: VarType::Real,
        causality: Causality::Local,
        variability: Variability::Continuous,
        initial: None,
        start: None,
        unit: None,
        description: "",
        min: None,
        max: None,
        derivative_of: None,
        depends_on: &[],
    };
}

/// Static description of an FMU: identity and its variable table.
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub variables: &'static [Variable],
    /// DefaultExperiment.
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: f64,
}

/// An error a model reports; the layer turns it into `fmi2Error` (or
/// `fmi2Discard`) and logs the message through the master's logger.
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
}

/// What the FMI layer needs from a model. Methods on the stepping path
/// (`get_*`, `set_*`, `do_step`, `get_derivatives`, state accessors) must not
/// allocate.
///
/// `Clone` serves fmi2GetFMUstate/SetFMUstate; `serde` serves
/// fmi2SerializeFMUstate.
pub trait Model: Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static {
    /// Identity and variable table.
    const INFO: ModelInfo;
    /// Number of continuous states in Model Exchange (the derivative rows of
    /// the table, in order).
    const NUMBER_OF_STATES: usize;
    /// Number of event indicators in Model Exchange.
    const NUMBER_OF_EVENT_INDICATORS: usize = 0;

    /// A fresh instance before start values are applied.
    fn new() -> Self;

    /// Read a variable. Outputs reflect the current inputs, states and time
    /// (a model with direct feedthrough computes them here, lazily).
    /// `vr` is a Real variable of the table.
    fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError>;
    /// Write a Real variable of the table. The layer has already rejected NaN
    /// and infinite values and variables whose causality/variability forbid the
    /// write in the current state.
    fn set_real(&mut self, vr: ValueReference, value: f64) -> Result<(), ModelError>;
    /// Check a parameter value before any of an array is written, so a
    /// rejected fmi2SetReal changes nothing (e.g. `m <= 0`). Called for every
    /// variable except inputs: an input is checked by the layer alone
    /// (finite, within the table's min/max), which keeps the per-step input
    /// writes cheap. Default: accept.
    fn check_real(&self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        let _ = (vr, value);
        Ok(())
    }
    /// Like [`Model::check_real`] for Integer variables (not called for
    /// inputs either). Default: accept.
    fn check_integer(&self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        let _ = (vr, value);
        Ok(())
    }
    fn get_integer(&mut self, vr: ValueReference) -> Result<i32, ModelError> {
        let _ = vr;
        Err(ModelError::Computation(
            "model has no Integer variables".into(),
        ))
    }
    fn set_integer(&mut self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        let _ = (vr, value);
        Err(ModelError::Computation(
            "model has no Integer variables".into(),
        ))
    }

    /// Called by fmi2ExitInitializationMode: check parameters, compute
    /// initial states, handle events at `t0`.
    fn exit_initialization(&mut self, t0: f64) -> Result<(), ModelError>;

    /// Co-Simulation: advance from `t` by `h > 0` with inputs held.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError>;

    /// Model Exchange: set the independent variable.
    fn set_time(&mut self, t: f64);
    /// Model Exchange: the continuous states in derivative-row order.
    fn get_continuous_states(&self, x: &mut [f64]);
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError>;
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError>;
    fn get_event_indicators(&mut self, z: &mut [f64]) {
        let _ = z;
    }
    /// Model Exchange event update at the current time (fmi2NewDiscreteStates).
    /// Returns the next time event, if any.
    fn update_discrete_states(&mut self) -> Result<Option<f64>, ModelError>;
    /// Whether the last [`Model::update_discrete_states`] changed the
    /// continuous states (fmi2EventInfo.valuesOfContinuousStatesChanged).
    /// Default `true`, which is always safe: the integrator re-reads the states.
    fn continuous_states_changed(&self) -> bool {
        true
    }
    /// The next time event after the current time, if any (used after
    /// initialisation and by Co-Simulation).
    fn next_time_event(&self) -> Option<f64>;
}
