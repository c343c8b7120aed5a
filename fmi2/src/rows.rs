//! Constructors for variable-table rows, so an FMU's table reads as one line
//! per variable.

use crate::model::{Causality, Initial, ValueReference, VarType, Variability, Variable};

impl Variable {
    /// A fixed Real parameter with an exact start.
    pub const fn parameter(
        value_reference: ValueReference,
        name: &'static str,
        start: f64,
        unit: Option<&'static str>,
        description: &'static str,
    ) -> Variable {
        Variable {
            name,
            value_reference,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            start: Some(start),
            unit,
            description,
            ..Variable::EMPTY
        }
    }

    /// A fixed Integer parameter.
    pub const fn integer_parameter(
        value_reference: ValueReference,
        name: &'static str,
        start: i32,
        min: i32,
        max: i32,
        description: &'static str,
    ) -> Variable {
        Variable {
            var_type: VarType::Integer,
            variability: Variability::Fixed,
            min: Some(min as f64),
            max: Some(max as f64),
            ..Variable::parameter(value_reference, name, start as f64, None, description)
        }
    }

    /// A continuous Real input.
    pub const fn input(
        value_reference: ValueReference,
        name: &'static str,
        start: f64,
        unit: Option<&'static str>,
        description: &'static str,
    ) -> Variable {
        Variable {
            name,
            value_reference,
            causality: Causality::Input,
            variability: Variability::Continuous,
            start: Some(start),
            unit,
            description,
            ..Variable::EMPTY
        }
    }

    /// A continuous Real output computed by the model (initial calculated).
    pub const fn output(
        value_reference: ValueReference,
        name: &'static str,
        unit: Option<&'static str>,
        description: &'static str,
        depends_on: &'static [ValueReference],
    ) -> Variable {
        Variable {
            name,
            value_reference,
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            unit,
            description,
            depends_on,
            ..Variable::EMPTY
        }
    }

    /// A continuous Real local (e.g. an internal state) computed by the model.
    pub const fn local(
        value_reference: ValueReference,
        name: &'static str,
        unit: Option<&'static str>,
        description: &'static str,
    ) -> Variable {
        Variable {
            name,
            value_reference,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            unit,
            description,
            ..Variable::EMPTY
        }
    }

    /// The derivative `der(x)` of the state with value reference `of`.
    pub const fn derivative(
        value_reference: ValueReference,
        name: &'static str,
        of: ValueReference,
        unit: Option<&'static str>,
        description: &'static str,
        depends_on: &'static [ValueReference],
    ) -> Variable {
        Variable {
            derivative_of: Some(of),
            depends_on,
            ..Variable::local(value_reference, name, unit, description)
        }
    }
}

/// The rows `a` then `b`, at compile time: a model's table from shared rows
/// and its own (`const TABLE: [Variable; C] = concat_rows(A_ROWS, B_ROWS);`).
pub const fn concat_rows<const A: usize, const B: usize, const C: usize>(
    a: [Variable; A],
    b: [Variable; B],
) -> [Variable; C] {
    assert!(A + B == C, "concat_rows: C must be A + B");
    let mut out = [Variable::EMPTY; C];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    while i < C {
        out[i] = b[i - A];
        i += 1;
    }
    out
}
