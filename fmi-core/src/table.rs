//! Queries over a model's variable table: look-up by value reference, start
//! values, resolved dependencies, table validation, and the interface hash.

use crate::const_str;
use crate::hash::Hash128;
use crate::machine::settable_states;
use crate::model::Model;
use crate::units;
use crate::variable::{
    value_reference_collision, Causality, DependencyKind, Initial, ValueReference, VarType,
    Variability, Variable,
};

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

/// The start value of `v` (a Real or an Integer as f64) on the fresh model
/// `fresh`, if it has one ([`Variable::has_start`]): the model's own default,
/// so the XML and the FMU's initial values are one truth.
pub fn start<M: Model>(fresh: &mut M, v: &Variable) -> Result<Option<f64>, String> {
    if !v.has_start() {
        return Ok(None);
    }
    let value = match v.var_type {
        VarType::Real => fresh
            .get_real(v.value_reference)
            .map_err(|e| e.to_string())?,
        VarType::Integer => fresh
            .get_integer(v.value_reference)
            .map_err(|e| e.to_string())? as f64,
    };
    Ok(Some(value))
}

/// The start values of `M`'s table, row by row (see [`start`]).
///
/// # Panics
/// If a fresh model cannot report a start (a table row without its field).
pub fn starts<M: Model>() -> Vec<Option<f64>> {
    let mut fresh = M::new();
    M::INFO
        .variables
        .iter()
        .map(|v| {
            start(&mut fresh, v).unwrap_or_else(|e| {
                panic!(
                    "{}: no start for '{}': {e}",
                    M::INFO.model_identifier,
                    v.name
                )
            })
        })
        .collect()
}

/// Row indices (0-based, ascending) of the initial unknowns: outputs,
/// states and derivatives with initial approx/calculated, and calculated
/// parameters (FMI 2.0 section 2.2.8, FMI 3.0 section 2.4.8).
pub fn initial_unknowns(vars: &[Variable]) -> Vec<usize> {
    vars.iter()
        .enumerate()
        .filter(|(_, v)| {
            let not_exact = matches!(
                v.effective_initial(),
                Some(Initial::Approx | Initial::Calculated)
            );
            v.causality == Causality::CalculatedParameter
                || (not_exact
                    && (v.causality == Causality::Output
                        || v.derivative_of.is_some()
                        || is_state(vars, v)))
        })
        .map(|(i, _)| i)
        .collect()
}

/// Whether the row `v` of `vars` is a continuous state (a derivative names it).
pub fn is_state(vars: &[Variable], v: &Variable) -> bool {
    vars.iter().any(|d| d.derivative_of == Some(v.name))
}

/// Whether `v` is a known the dependencies of unknowns may name: an input,
/// a continuous state or the independent variable.
pub fn is_known(vars: &[Variable], v: &Variable) -> bool {
    matches!(v.causality, Causality::Input | Causality::Independent) || is_state(vars, v)
}

/// Whether `v` is an output that is itself a continuous state.
fn is_state_output(vars: &[Variable], v: &Variable) -> bool {
    v.causality == Causality::Output && is_state(vars, v)
}

/// The row indices of the knowns `v` depends on, in the order its
/// `depends_on` entries give (each entry in table order); an output that is
/// a state depends on itself. `Err` names an entry that matches no known.
pub fn dependencies(vars: &[Variable], v: &Variable) -> Result<Vec<usize>, String> {
    if is_state_output(vars, v) {
        let own = vars.iter().position(|w| w.name == v.name);
        return Ok(own.into_iter().collect());
    }
    let mut out = Vec::new();
    for &entry in v.depends_on {
        let before = out.len();
        for (i, w) in vars.iter().enumerate() {
            if (w.group == entry || w.name == entry) && is_known(vars, w) {
                out.push(i);
            }
        }
        if out.len() == before {
            return Err(format!(
                "depends_on '{entry}' names no input, state or independent variable"
            ));
        }
    }
    Ok(out)
}

/// The kind of the dependency of `v` on the known row `known` (one of
/// [`dependencies`]): the kind its [`Variable::dependency_kinds`] give the
/// known's name or group, [`DependencyKind::Constant`] for an output that
/// is a state on itself, else [`DependencyKind::Dependent`].
pub fn dependency_kind(vars: &[Variable], v: &Variable, known: usize) -> DependencyKind {
    let w = &vars[known];
    if is_state_output(vars, v) && w.name == v.name {
        return DependencyKind::Constant;
    }
    v.dependency_kinds
        .iter()
        .find(|(entry, _)| w.name == *entry || w.group == *entry)
        .map_or(DependencyKind::Dependent, |&(_, kind)| kind)
}

/// Whether `v` is a known of Initialization Mode the dependencies of
/// initial unknowns may name: an input, a variable with initial exact (a
/// parameter) or the independent variable (FMI 2.0 section 2.2.8, FMI 3.0
/// section 2.4.8).
pub fn is_initial_known(v: &Variable) -> bool {
    matches!(v.causality, Causality::Input | Causality::Independent)
        || v.effective_initial() == Some(Initial::Exact)
}

/// The row indices of the knowns of Initialization Mode that the initial
/// unknown `v` depends on ([`Variable::initial_depends_on`], each entry a
/// group or a name, in table order); `None` if it declares none. `Err`
/// names an entry that matches no such known.
pub fn initial_dependencies(vars: &[Variable], v: &Variable) -> Option<Result<Vec<usize>, String>> {
    let entries = v.initial_depends_on?;
    let mut out = Vec::new();
    for &entry in entries {
        let before = out.len();
        for (i, w) in vars.iter().enumerate() {
            if (w.group == entry || w.name == entry) && is_initial_known(w) {
                out.push(i);
            }
        }
        if out.len() == before {
            return Some(Err(format!(
                "initial_depends_on '{entry}' names no input, parameter or independent variable"
            )));
        }
    }
    Some(Ok(out))
}

/// The continuous states: (state row, derivative row) in derivative-row order.
pub fn states(vars: &'static [Variable]) -> impl Iterator<Item = (Option<usize>, usize)> {
    vars.iter().enumerate().filter_map(move |(i, d)| {
        d.derivative_of
            .map(|x| (vars.iter().position(|v| v.name == x), i))
    })
}

/// The value references of the continuous states in derivative-row order
/// (the order of the state vector), at compile time; `N` must be the
/// number of derivative rows, and every state must have a row:
/// `const STATES: [ValueReference; 13] = state_value_references(VARIABLES);`
pub const fn state_value_references<const N: usize>(vars: &[Variable]) -> [ValueReference; N] {
    let mut out = [0; N];
    let (mut k, mut i) = (0, 0);
    while i < vars.len() {
        if let Some(of) = vars[i].derivative_of {
            let mut j = 0;
            while !const_str::str_eq(vars[j].name, of) {
                j += 1; // out of bounds (a compile error) if the state has no row
            }
            out[k] = vars[j].value_reference;
            k += 1;
        }
        i += 1;
    }
    assert!(k == N, "N must be the number of derivative rows");
    out
}

/// The value references of the Real inputs, in table order, at compile
/// time: the first `.1` entries of `.0`. More than `CAP` of them is a
/// compile error.
pub const fn real_input_value_references<const CAP: usize>(
    vars: &[Variable],
) -> ([ValueReference; CAP], usize) {
    let mut out = [0; CAP];
    let (mut k, mut i) = (0, 0);
    while i < vars.len() {
        let v = &vars[i];
        if matches!(v.causality, Causality::Input) && matches!(v.var_type, VarType::Real) {
            out[k] = v.value_reference; // out of bounds past CAP: a compile error
            k += 1;
        }
        i += 1;
    }
    (out, k)
}

/// The value references of the derivative rows, in their order (that of
/// the state vector), at compile time; `N` must be their number.
pub const fn derivative_value_references<const N: usize>(vars: &[Variable]) -> [ValueReference; N] {
    let mut out = [0; N];
    let (mut k, mut i) = (0, 0);
    while i < vars.len() {
        if vars[i].derivative_of.is_some() {
            out[k] = vars[i].value_reference;
            k += 1;
        }
        i += 1;
    }
    assert!(k == N, "N must be the number of derivative rows");
    out
}

/// Everything wrong with `M`'s table; empty if it describes a valid FMI
/// interface. (Two rows with one value reference are also refused at
/// compile time in a table built by [`crate::table!`].)
pub fn problems<M: Model>() -> Vec<String> {
    use Causality as C;
    use Variability as V;
    let vars = M::INFO.variables;
    let mut out = Vec::new();
    let mut fresh = M::new();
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
        if let Some(u) = v.unit {
            if units::lookup(u).is_none() {
                p(format!("unit '{u}' is not in the unit catalogue"));
            }
            if v.var_type != VarType::Real {
                p("only Real variables can have a unit".into());
            }
        }
        let start = match start(&mut fresh, v) {
            Ok(s) => s,
            Err(e) => {
                p(format!("the model reports no start value: {e}"));
                None
            }
        };
        for (what, x) in [("start", start), ("min", v.min), ("max", v.max)] {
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
        if let Some(s) = start {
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
        if let Some(x) = v.derivative_of {
            match vars.iter().find(|w| w.name == x) {
                None => p(format!("derivative_of '{x}' is not in the table")),
                Some(w) if w.var_type != VarType::Real || v.var_type != VarType::Real => {
                    p("derivative of a non-Real variable".into())
                }
                Some(_) => {}
            }
        }
        if !v.depends_on.is_empty() && v.causality != C::Output && v.derivative_of.is_none() {
            p("depends_on is only written for outputs and derivatives".into());
        }
        if !v.depends_on.is_empty() && is_state_output(vars, v) {
            p("a state output depends on itself: depends_on must be empty".into());
        }
        if let Err(e) = dependencies(vars, v) {
            p(e);
        }
        for (entry, _) in v.dependency_kinds {
            if !v.depends_on.contains(entry) {
                p(format!(
                    "dependency_kinds names '{entry}', which depends_on does not list"
                ));
            }
        }
        if v.initial_depends_on.is_some() && !initial_unknowns(vars).contains(&i) {
            p("initial_depends_on is only written for initial unknowns".into());
        }
        if let Some(Err(e)) = initial_dependencies(vars, v) {
            p(e);
        }
        if !v.terminal.is_empty() && !M::INFO.terminals.iter().any(|t| t.name == v.terminal) {
            p(format!(
                "terminal '{}' is not in ModelInfo::terminals",
                v.terminal
            ));
        }
        if !v.group.is_empty() && !is_known(vars, v) {
            p(format!(
                "dependency group '{}' given to a variable that is not an input or a state",
                v.group
            ));
        }
    }
    if let Some((i, j)) = value_reference_collision(vars) {
        out.push(format!(
            "variable '{}' (vr {}): duplicate value reference (of '{}')",
            vars[j].name, vars[j].value_reference, vars[i].name
        ));
    }
    for t in M::INFO.terminals {
        if !vars.iter().any(|v| v.terminal == t.name) {
            out.push(format!("terminal '{}' has no members", t.name));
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
    let vars = M::INFO.variables;
    let vr_of = |name: &str| {
        vars.iter()
            .find(|w| w.name == name)
            .map(|w| w.value_reference)
    };
    for (v, start) in vars.iter().zip(starts::<M>()) {
        h.str(v.name);
        h.u64(v.value_reference as u64);
        h.str(&format!(
            "{:?}/{:?}/{:?}/{:?}",
            v.var_type, v.causality, v.variability, v.initial
        ));
        h.opt_f64(start);
        h.str(v.unit.unwrap_or("-"));
        h.opt_f64(v.min);
        h.opt_f64(v.max);
        h.opt_f64(v.derivative_of.and_then(vr_of).map(f64::from));
        let deps = dependencies(vars, v).unwrap_or_default();
        h.u64(deps.len() as u64);
        for d in deps {
            h.u64(vars[d].value_reference as u64);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::toy::{self, BadInitialDependency, BadUnit, Toy, VARIABLES};

    #[test]
    fn the_toy_table_is_valid_and_found_by_reference() {
        assert!(is_sorted(VARIABLES));
        assert!(problems::<Toy>().is_empty(), "{:?}", problems::<Toy>());
        for v in VARIABLES {
            assert_eq!(find::<Toy>(v.value_reference).map(|f| f.name), Some(v.name));
        }
        assert!(find::<Toy>(12_345).is_none());
        let states: Vec<_> = VARIABLES
            .iter()
            .filter(|v| is_state(VARIABLES, v))
            .map(|v| v.name)
            .collect();
        assert_eq!(states, ["x", "v"]);
    }

    #[test]
    fn the_real_inputs_at_compile_time_are_the_tables_in_its_order() {
        const REAL_INPUTS: ([ValueReference; 8], usize) = real_input_value_references(VARIABLES);
        let expected: Vec<ValueReference> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Input && v.var_type == VarType::Real)
            .map(|v| v.value_reference)
            .collect();
        assert!(!expected.is_empty());
        assert_eq!(&REAL_INPUTS.0[..REAL_INPUTS.1], expected.as_slice());
    }

    #[test]
    fn starts_come_from_a_fresh_model() {
        let starts = starts::<Toy>();
        assert_eq!(starts.len(), VARIABLES.len());
        let at = |vr| {
            starts[VARIABLES
                .iter()
                .position(|v| v.value_reference == vr)
                .unwrap()]
        };
        assert_eq!(at(toy::K), Some(4.0));
        assert_eq!(at(toy::C), Some(0.5));
        assert_eq!(at(toy::TIME), None, "time has no start");
    }

    #[test]
    fn bad_tables_are_problems_and_have_their_own_guid() {
        assert!(!problems::<BadUnit>().is_empty());
        let p = problems::<BadInitialDependency>();
        assert!(!p.is_empty());
        assert_ne!(guid::<BadUnit>(), guid::<Toy>());
        assert_eq!(
            guid::<Toy>(),
            guid::<Toy>(),
            "the GUID is a function of the table"
        );
    }
}
