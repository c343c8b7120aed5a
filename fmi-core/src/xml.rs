//! What the FMI 2.0 and 3.0 modelDescription.xml writers share: escaping,
//! numbers, the units a table uses, and the initial unknowns.

use std::fmt::Write;

use crate::logging::Category;
use crate::model::{Model, ModelInfo};
use crate::table;
use crate::units::{self, Unit};
use crate::variable::{Causality, DependencyKind, Initial, Variability, Variable};

/// The XML name of a causality (the same in FMI 2.0 and 3.0).
pub fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

/// The XML name of a variability.
pub fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The XML name of an initial.
pub fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// `s` with the XML special characters escaped.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// Shortest round-trip decimal form of a finite `x`, valid as `xs:double`
/// (e.g. `80.442`, `0.001`, `1e-7`, `2.0`).
pub fn num(x: f64) -> String {
    assert!(
        x.is_finite(),
        "non-finite number {x} in modelDescription.xml"
    );
    format!("{x:?}")
}

/// The variables of `M` for its modelDescription.xml.
///
/// # Panics
/// If the table is invalid (see [`table::problems`]).
pub fn checked_variables<M: Model>() -> &'static [Variable] {
    let problems = table::problems::<M>();
    assert!(
        problems.is_empty(),
        "invalid variable table of {}:\n  {}",
        M::INFO.model_identifier,
        problems.join("\n  ")
    );
    M::INFO.variables
}

/// The attributes of a variable's element alike in both versions, each
/// with a leading space: name, valueReference, description, causality,
/// variability and, where it has one, initial.
pub fn common_attributes(v: &Variable) -> String {
    let mut a = format!(
        r#" name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
        esc(v.name),
        v.value_reference,
        esc(v.description),
        causality(v.causality),
        variability(v.variability)
    );
    if let Some(ini) = v.initial {
        let _ = write!(a, r#" initial="{}""#, initial(ini));
    }
    a
}

/// The `LogCategories` and `DefaultExperiment` elements, alike in both
/// versions.
pub fn log_categories_and_default_experiment(w: &mut String, info: &ModelInfo) {
    let _ = writeln!(w, "  <LogCategories>");
    for c in Category::ALL {
        let _ = writeln!(
            w,
            r#"    <Category name="{}" description="{}"/>"#,
            c.name(),
            esc(c.description())
        );
    }
    let _ = writeln!(w, "  </LogCategories>");
    let de = &info.default_experiment;
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" tolerance="{}" stepSize="{}"/>"#,
        num(de.start_time),
        num(de.stop_time),
        num(de.tolerance),
        num(de.step_size)
    );
}

/// The units the table uses, in catalogue order.
pub fn used_units(vars: &[Variable]) -> Vec<&'static Unit> {
    units::CATALOGUE
        .iter()
        .filter(|u| vars.iter().any(|v| v.unit == Some(u.name)))
        .collect()
}

/// The SI base-unit exponents and factor of `u` as XML attributes
/// (` kg="1" m="2" s="-2"`).
pub fn base_unit_attributes(u: &Unit) -> String {
    let mut base = String::new();
    for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
        if e != 0 {
            base.push_str(&format!(r#" {k}="{e}""#));
        }
    }
    if u.factor != 1.0 {
        base.push_str(&format!(r#" factor="{}""#, num(u.factor)));
    }
    base
}

/// The dependencies of `v` as row indices, sorted and without repeats (what
/// the ModelStructure lists).
///
/// # Panics
/// If an entry names no known (`table::problems` reports it first).
pub fn sorted_dependencies(vars: &[Variable], v: &Variable) -> Vec<usize> {
    let mut idx = table::dependencies(vars, v).unwrap_or_else(|e| panic!("'{}': {e}", v.name));
    idx.sort_unstable();
    idx.dedup();
    idx
}

/// The ModelStructure attributes of the unknown `v` with a leading space:
/// `dependencies`, each known written by `label` (FMI 2.0: its 1-based
/// index, FMI 3.0: its value reference), sorted and without repeats, and
/// `dependenciesKind` where a dependency is of another kind than
/// "dependent" (the standard's default).
///
/// # Panics
/// If an entry names no known (`table::problems` reports it first).
pub fn dependencies_attributes(
    vars: &[Variable],
    v: &Variable,
    label: impl Fn(usize) -> String,
) -> String {
    let idx = sorted_dependencies(vars, v);
    let list: Vec<String> = idx.iter().map(|&i| label(i)).collect();
    let kinds: Vec<DependencyKind> = idx
        .iter()
        .map(|&i| table::dependency_kind(vars, v, i))
        .collect();
    let mut out = format!(r#" dependencies="{}""#, list.join(" "));
    if kinds.iter().any(|&k| k != DependencyKind::Dependent) {
        let kinds: Vec<&str> = kinds.iter().map(|k| k.as_str()).collect();
        out.push_str(&format!(r#" dependenciesKind="{}""#, kinds.join(" ")));
    }
    out
}

/// The CoSimulation attribute `maxOutputDerivativeOrder` of `M` (both
/// versions), with its leading space; none for 0, the default.
pub fn max_output_derivative_order<M: Model>() -> String {
    match M::MAX_OUTPUT_DERIVATIVE_ORDER {
        0 => String::new(),
        n => format!(r#" maxOutputDerivativeOrder="{n}""#),
    }
}

/// The `dependencies` attribute of the initial unknown `v` with a leading
/// space, each known written by `label` (FMI 2.0: its 1-based index, FMI
/// 3.0: its value reference), sorted and without repeats; empty (depends
/// on none) where `v` declares that. No attribute if `v` declares nothing:
/// then it depends on every known (the standard's default). No
/// `dependenciesKind`: absent, each dependency is "dependent", the only
/// kind we claim.
///
/// # Panics
/// If an entry names no known (`table::problems` reports it first).
pub fn initial_dependencies_attribute(
    vars: &[Variable],
    v: &Variable,
    label: impl Fn(usize) -> String,
) -> String {
    let Some(resolved) = table::initial_dependencies(vars, v) else {
        return String::new();
    };
    let mut idx = resolved.unwrap_or_else(|e| panic!("'{}': {e}", v.name));
    idx.sort_unstable();
    idx.dedup();
    let list: Vec<String> = idx.into_iter().map(label).collect();
    format!(r#" dependencies="{}""#, list.join(" "))
}
