//! Queries over a model's variable table: look-up by value reference, the
//! standard's default `initial`, table validation, and the interface hash.

use crate::instance::State;
use crate::model::{Causality, Initial, Model, ValueReference, VarType, Variability, Variable};
use crate::units;

/// True if the table is strictly sorted by value reference (then look-ups use
/// a binary search).
pub const fn is_sorted(vars: &[Variable]) -> bool {
    let mut i = 1;
    while i < vars.len() {
        if vars[i - 1].value_reference >= vars[i].value_reference {
            return false;
        }
        i += 1;
    }
    true
}

/// Value references below this are found through a direct index.
pub const DIRECT_INDEX_SIZE: usize = 1024;
const NO_ROW: u16 = u16::MAX;

/// One slot of the direct index: the table row of a value reference and the
/// states in which it may be set.
#[derive(Clone, Copy)]
struct IndexEntry {
    row: u16,
    settable_in: u8,
}

/// `index[vr]` = the table row of `vr` (or `NO_ROW`) and its
/// [`settable_states`], for `vr` below [`DIRECT_INDEX_SIZE`]; built at
/// compile time.
const fn direct_index(vars: &[Variable]) -> [IndexEntry; DIRECT_INDEX_SIZE] {
    let mut index = [IndexEntry {
        row: NO_ROW,
        settable_in: 0,
    }; DIRECT_INDEX_SIZE];
    let mut i = 0;
    while i < vars.len() && i < NO_ROW as usize {
        let vr = vars[i].value_reference as usize;
        if vr < DIRECT_INDEX_SIZE {
            index[vr] = IndexEntry {
                row: i as u16,
                settable_in: settable_states(&vars[i]),
            };
        }
        i += 1;
    }
    index
}

struct DirectIndex<M>(std::marker::PhantomData<M>);

impl<M: Model> DirectIndex<M> {
    const INDEX: [IndexEntry; DIRECT_INDEX_SIZE] = direct_index(M::INFO.variables);
}

/// A variable found by value reference.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    pub var: &'static Variable,
    /// Bit mask ([`State::bit`]) of the states in which it may be set.
    pub settable_in: u8,
}

/// The table row of `vr` with its settable states; no allocation. One array
/// look-up on the hot path (get/set), a search for value references beyond
/// the direct index.
#[inline]
pub fn lookup<M: Model>(vr: ValueReference) -> Option<Row> {
    let vars: &'static [Variable] = M::INFO.variables;
    if (vr as usize) < DIRECT_INDEX_SIZE {
        let index: &'static [IndexEntry; DIRECT_INDEX_SIZE] = &DirectIndex::<M>::INDEX;
        let entry = index[vr as usize];
        return (entry.row != NO_ROW).then(|| Row {
            var: &vars[entry.row as usize],
            settable_in: entry.settable_in,
        });
    }
    let var = if const { is_sorted(M::INFO.variables) } {
        vars.binary_search_by_key(&vr, |v| v.value_reference)
            .ok()
            .map(|i| &vars[i])
    } else {
        vars.iter().find(|v| v.value_reference == vr)
    }?;
    Some(Row {
        var,
        settable_in: settable_states(var),
    })
}

/// The table row of `vr`.
#[inline]
pub fn find<M: Model>(vr: ValueReference) -> Option<&'static Variable> {
    lookup::<M>(vr).map(|row| row.var)
}

/// Whether `v` may be set in `state` (FMI 2.0 sections 3.2.3 and 4.2.4);
/// the reason if not.
pub const fn settable(v: &Variable, state: State) -> Result<(), &'static str> {
    use Causality as C;
    use Variability as V;
    if matches!(v.variability, V::Constant) {
        return Err("is a constant and cannot be set");
    }
    match state {
        // Instantiated: initial exact or approx (and inputs);
        // InitializationMode: initial exact, or inputs.
        State::Instantiated | State::InitializationMode => {
            let ini = effective_initial(v);
            let ok = match v.causality {
                C::Input => true,
                C::Independent => false,
                _ if matches!(state, State::Instantiated) => {
                    matches!(ini, Some(Initial::Exact | Initial::Approx))
                }
                _ => matches!(ini, Some(Initial::Exact)),
            };
            match (ok, v.causality) {
                (true, _) => Ok(()),
                (false, C::CalculatedParameter) => {
                    Err("is a calculated parameter and cannot be set")
                }
                (false, C::Independent) => Err("is the independent variable and cannot be set"),
                (false, _) if matches!(ini, Some(Initial::Approx)) => {
                    Err("has initial=approx and can only be set before fmi2EnterInitializationMode")
                }
                (false, C::Output) => Err("is a calculated output and cannot be set"),
                (false, _) => Err("is calculated and cannot be set"),
            }
        }
        State::StepComplete | State::EventMode => match (v.causality, v.variability) {
            (C::Input, _) | (C::Parameter, V::Tunable) => Ok(()),
            (C::Parameter, _) => Err("is fixed and cannot be set after initialization"),
            (C::CalculatedParameter, _) => Err("is a calculated parameter and cannot be set"),
            (C::Output, _) => Err("is an output and cannot be set"),
            _ => Err("cannot be set after initialization"),
        },
        State::ContinuousTimeMode => match (v.causality, v.variability) {
            (C::Input, V::Continuous) => Ok(()),
            (C::Input, _) => Err("is a discrete input and can only be set in EventMode"),
            (C::Parameter, V::Tunable) => {
                Err("is a tunable parameter and can only be set in EventMode")
            }
            (C::Parameter, _) => Err("is fixed and cannot be set after initialization"),
            (C::Output, _) => Err("is an output and cannot be set"),
            _ => Err("cannot be set in ContinuousTimeMode"),
        },
        State::Terminated | State::Error => Err("cannot be set in this state"),
    }
}

/// Every state.
pub const ALL_STATES: [State; 7] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::EventMode,
    State::ContinuousTimeMode,
    State::Terminated,
    State::Error,
];

/// Bit mask of the states in which `v` may be set: [`settable`] folded over
/// all states, so that the get/set hot path tests one bit.
pub const fn settable_states(v: &Variable) -> u8 {
    let mut mask = 0;
    let mut i = 0;
    while i < ALL_STATES.len() {
        if settable(v, ALL_STATES[i]).is_ok() {
            mask |= ALL_STATES[i].bit();
        }
        i += 1;
    }
    mask
}

/// The `initial` that applies when the table gives none (FMI 2.0 table in
/// section 2.2.7); `None` for inputs and the independent variable, which have
/// no `initial`.
pub const fn effective_initial(v: &Variable) -> Option<Initial> {
    if v.initial.is_some() {
        return v.initial;
    }
    match v.causality {
        Causality::Parameter => Some(Initial::Exact),
        Causality::CalculatedParameter => Some(Initial::Calculated),
        Causality::Input | Causality::Independent => None,
        Causality::Output | Causality::Local => match v.variability {
            Variability::Constant => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        },
    }
}

/// Whether the table's start value is applied on instantiation/reset (and
/// written to the XML).
pub fn has_applied_start(v: &Variable) -> bool {
    v.start.is_some()
        && v.causality != Causality::Independent
        && effective_initial(v) != Some(Initial::Calculated)
}

/// The continuous states: the variables named by `derivative_of`, in
/// derivative-row order, as (state row, derivative row).
pub fn states(vars: &'static [Variable]) -> impl Iterator<Item = (Option<usize>, usize)> {
    vars.iter().enumerate().filter_map(move |(i, d)| {
        d.derivative_of
            .map(|x| (vars.iter().position(|v| v.value_reference == x), i))
    })
}

/// Everything wrong with `M`'s table; empty if it describes a valid FMI 2.0
/// interface.
pub fn problems<M: Model>() -> Vec<String> {
    use Causality as C;
    use Variability as V;
    let vars = M::INFO.variables;
    let mut out = Vec::new();
    let is_state = |vr: ValueReference| vars.iter().any(|d| d.derivative_of == Some(vr));
    for (i, v) in vars.iter().enumerate() {
        let n = v.name;
        let mut p =
            |msg: String| out.push(format!("variable '{n}' (vr {}): {msg}", v.value_reference));
        if n.is_empty() {
            p("empty name".into());
        }
        if v.description.is_empty() {
            p("no description".into());
        }
        if vars[..i].iter().any(|w| w.name == n) {
            p("duplicate name".into());
        }
        if vars[..i]
            .iter()
            .any(|w| w.value_reference == v.value_reference)
        {
            p("duplicate value reference".into());
        }
        if let Some(u) = v.unit {
            if units::lookup(u).is_none() {
                p(format!("unit '{u}' is not in the unit catalogue"));
            }
            if v.var_type != VarType::Real {
                p("only Real variables can have a unit".into());
            }
        }
        for (what, x) in [("start", v.start), ("min", v.min), ("max", v.max)] {
            if let Some(x) = x {
                if !x.is_finite() {
                    p(format!("{what} {x} is not finite"));
                }
                if v.var_type == VarType::Integer
                    && (x.fract() != 0.0 || x < i32::MIN as f64 || x > i32::MAX as f64)
                {
                    p(format!("{what} {x} is not an Integer"));
                }
            }
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            if lo > hi {
                p(format!("min {lo} > max {hi}"));
            }
        }
        if let Some(s) = v.start {
            if v.min.is_some_and(|lo| s < lo) || v.max.is_some_and(|hi| s > hi) {
                p(format!("start {s} outside [min, max]"));
            }
        }
        // Causality/variability/initial combinations, FMI 2.0 section 2.2.7.
        let ini = v.initial;
        let ok_combo = match (v.causality, v.variability) {
            (C::Parameter, V::Fixed | V::Tunable) => matches!(ini, None | Some(Initial::Exact)),
            (C::CalculatedParameter, V::Fixed | V::Tunable) => {
                matches!(ini, None | Some(Initial::Approx | Initial::Calculated))
            }
            (C::Input, V::Discrete | V::Continuous) => ini.is_none(),
            (C::Independent, V::Continuous) => ini.is_none(),
            (C::Output | C::Local, V::Constant) => matches!(ini, None | Some(Initial::Exact)),
            (C::Local, V::Fixed | V::Tunable) => {
                matches!(ini, None | Some(Initial::Approx | Initial::Calculated))
            }
            (C::Output | C::Local, V::Discrete | V::Continuous) => true,
            _ => false,
        };
        if !ok_combo {
            p(format!(
                "invalid combination causality {:?}, variability {:?}, initial {:?}",
                v.causality, v.variability, ini
            ));
        }
        if v.var_type == VarType::Integer && v.variability == V::Continuous {
            p("an Integer cannot be continuous".into());
        }
        let eff = effective_initial(v);
        match (eff, v.start) {
            (Some(Initial::Calculated), Some(_)) => {
                p("initial=calculated must not have a start value".into())
            }
            (Some(Initial::Exact | Initial::Approx), None) => {
                p("initial=exact/approx needs a start value".into())
            }
            _ => {}
        }
        if v.causality == C::Input && v.start.is_none() {
            p("an input needs a start value".into());
        }
        if v.causality == C::Independent && v.start.is_some() {
            p("the independent variable must not have a start value".into());
        }
        if let Some(x) = v.derivative_of {
            match vars.iter().find(|w| w.value_reference == x) {
                None => p(format!("derivative_of {x} is not in the table")),
                Some(w) if w.var_type != VarType::Real || v.var_type != VarType::Real => {
                    p("derivative of a non-Real variable".into())
                }
                Some(_) => {}
            }
        }
        if !v.depends_on.is_empty() && v.causality != C::Output && v.derivative_of.is_none() {
            p("depends_on is only written for outputs and derivatives".into());
        }
        for &d in v.depends_on {
            match vars.iter().find(|w| w.value_reference == d) {
                None => p(format!("depends_on {d} is not in the table")),
                Some(w)
                    if !(w.causality == C::Input
                        || w.causality == C::Independent
                        || is_state(d)) =>
                {
                    p(format!(
                        "depends_on '{}' is not an input, a state or the independent variable",
                        w.name
                    ))
                }
                Some(_) => {}
            }
        }
    }
    let n_der = vars.iter().filter(|v| v.derivative_of.is_some()).count();
    if n_der != M::NUMBER_OF_STATES {
        out.push(format!(
            "NUMBER_OF_STATES is {} but the table has {n_der} derivative rows",
            M::NUMBER_OF_STATES
        ));
    }
    if vars
        .iter()
        .filter(|v| v.causality == C::Independent)
        .count()
        > 1
    {
        out.push("more than one independent variable".into());
    }
    out
}

/// FNV-1a, 64 bit, from `seed` (the standard offset basis for plain FNV-1a).
pub const fn fnv1a64(seed: u64, bytes: &[u8]) -> u64 {
    let mut h = seed;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    h
}

/// The standard FNV-1a-64 offset basis.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// A stable 128-bit hash fed field by field (each field length-prefixed so
/// that field boundaries cannot shift).
struct Hash128(u64, u64);

impl Hash128 {
    fn new() -> Self {
        Hash128(FNV_OFFSET, FNV_OFFSET ^ 0x9e37_79b9_7f4a_7c15)
    }
    fn bytes(&mut self, b: &[u8]) {
        let len = (b.len() as u64).to_le_bytes();
        self.0 = fnv1a64(fnv1a64(self.0, &len), b);
        self.1 = fnv1a64(fnv1a64(self.1, &len), b);
    }
    fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
    fn opt_f64(&mut self, x: Option<f64>) {
        match x {
            None => self.bytes(b"-"),
            Some(x) => self.bytes(&x.to_bits().to_le_bytes()),
        }
    }
}

/// Version of the layer's interface conventions, part of the GUID.
const INTERFACE_VERSION: &str = "HeliFMU fmi2-layer interface 1";

/// The model's GUID: a 128-bit hash of the model identifier and every table
/// field that shapes the interface (not the free-text descriptions), formatted
/// `{8-4-4-4-12}`. Two builds of the same interface agree.
pub fn guid<M: Model>() -> String {
    let mut h = Hash128::new();
    h.str(INTERFACE_VERSION);
    h.str(M::INFO.model_identifier);
    h.str(M::INFO.model_name);
    h.u64(M::NUMBER_OF_STATES as u64);
    h.u64(M::NUMBER_OF_EVENT_INDICATORS as u64);
    for v in M::INFO.variables {
        h.str(v.name);
        h.u64(v.value_reference as u64);
        h.str(&format!(
            "{:?}/{:?}/{:?}/{:?}",
            v.var_type, v.causality, v.variability, v.initial
        ));
        h.opt_f64(v.start);
        h.str(v.unit.unwrap_or("-"));
        h.opt_f64(v.min);
        h.opt_f64(v.max);
        h.opt_f64(v.derivative_of.map(f64::from));
        h.u64(v.depends_on.len() as u64);
        for &d in v.depends_on {
            h.u64(d as u64);
        }
    }
    let (a, b) = (h.0, h.1);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}
