//! modelDescription.xml (FMI 2.0), written by hand from the variable table.

use std::fmt::Write;

use crate::logging::Category;
use crate::model::{Causality, Initial, Model, VarType, Variability, Variable};
use crate::table;
use crate::units;

pub use crate::table::guid;

/// `s` with the XML special characters escaped.
fn esc(s: &str) -> String {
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

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// 1-based index in ModelVariables of the variable with value reference `vr`.
fn index_of(vars: &[Variable], vr: u32) -> usize {
    1 + vars
        .iter()
        .position(|v| v.value_reference == vr)
        .expect("value reference in the table")
}

fn deps(vars: &[Variable], v: &Variable) -> String {
    let mut idx: Vec<usize> = v.depends_on.iter().map(|&d| index_of(vars, d)).collect();
    idx.sort_unstable();
    idx.dedup();
    idx.iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The FMI 2.0 modelDescription.xml of `M`.
///
/// # Panics
/// If the table is invalid (see [`table::problems`]), e.g. names a unit not in
/// the catalogue.
pub fn model_description<M: Model>() -> String {
    let problems = table::problems::<M>();
    assert!(
        problems.is_empty(),
        "invalid variable table of {}:\n  {}",
        M::INFO.model_identifier,
        problems.join("\n  ")
    );
    let info = &M::INFO;
    let vars = info.variables;
    let id = esc(info.model_identifier);
    let mut x = String::with_capacity(4096 + 512 * vars.len());
    // Writing to a String cannot fail.
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" author="{}" version="{}" generationTool="HeliFMU fmi2-layer" variableNamingConvention="structured" numberOfEventIndicators="{}">"#,
        esc(info.model_name),
        guid::<M>(),
        esc(info.description),
        esc(info.author),
        esc(info.version),
        M::NUMBER_OF_EVENT_INDICATORS
    );
    let _ = writeln!(
        w,
        r#"  <ModelExchange modelIdentifier="{id}" canGetAndSetFMUstate="true" canSerializeFMUstate="true" completedIntegratorStepNotNeeded="true" providesDirectionalDerivative="false"/>"#
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );

    // UnitDefinitions: every unit used, in catalogue order.
    let used: Vec<&units::Unit> = units::CATALOGUE
        .iter()
        .filter(|u| vars.iter().any(|v| v.unit == Some(u.name)))
        .collect();
    if !used.is_empty() {
        let _ = writeln!(w, "  <UnitDefinitions>");
        for u in used {
            let mut base = String::new();
            for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
                if e != 0 {
                    let _ = write!(base, r#" {k}="{e}""#);
                }
            }
            if u.factor != 1.0 {
                let _ = write!(base, r#" factor="{}""#, num(u.factor));
            }
            let _ = writeln!(w, r#"    <Unit name="{}">"#, esc(u.name));
            let _ = writeln!(w, r#"      <BaseUnit{base}/>"#);
            let _ = writeln!(w, "    </Unit>");
        }
        let _ = writeln!(w, "  </UnitDefinitions>");
    }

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
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" tolerance="{}" stepSize="{}"/>"#,
        num(info.start_time),
        num(info.stop_time),
        num(info.tolerance),
        num(info.step_size)
    );

    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in vars.iter().enumerate() {
        let _ = writeln!(w, "    <!-- {} -->", i + 1);
        let _ = write!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
            esc(v.name),
            v.value_reference,
            esc(v.description),
            causality(v.causality),
            variability(v.variability)
        );
        if let Some(ini) = v.initial {
            let _ = write!(w, r#" initial="{}""#, initial(ini));
        }
        let _ = writeln!(w, ">");
        let mut attrs = String::new();
        let int = v.var_type == VarType::Integer;
        let fmt_num = |x: f64| if int { format!("{}", x as i64) } else { num(x) };
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{}""#, esc(u));
        }
        if let Some(s) = v.start.filter(|_| table::has_applied_start(v)) {
            let _ = write!(attrs, r#" start="{}""#, fmt_num(s));
        }
        if let Some(m) = v.min {
            let _ = write!(attrs, r#" min="{}""#, fmt_num(m));
        }
        if let Some(m) = v.max {
            let _ = write!(attrs, r#" max="{}""#, fmt_num(m));
        }
        if let Some(x) = v.derivative_of {
            let _ = write!(attrs, r#" derivative="{}""#, index_of(vars, x));
        }
        let tag = if int { "Integer" } else { "Real" };
        let _ = writeln!(w, "      <{tag}{attrs}/>");
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<(usize, &Variable)> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        let _ = writeln!(w, "    <Outputs>");
        for (i, v) in outputs {
            let _ = writeln!(
                w,
                r#"      <Unknown index="{}" dependencies="{}"/>"#,
                i + 1,
                deps(vars, v)
            );
        }
        let _ = writeln!(w, "    </Outputs>");
    }
    let ders: Vec<(usize, &Variable)> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.derivative_of.is_some())
        .collect();
    if !ders.is_empty() {
        let _ = writeln!(w, "    <Derivatives>");
        for (i, v) in ders {
            let _ = writeln!(
                w,
                r#"      <Unknown index="{}" dependencies="{}"/>"#,
                i + 1,
                deps(vars, v)
            );
        }
        let _ = writeln!(w, "    </Derivatives>");
    }
    let init = initial_unknowns(vars);
    if !init.is_empty() {
        let _ = writeln!(w, "    <InitialUnknowns>");
        for i in init {
            let _ = writeln!(w, r#"      <Unknown index="{i}"/>"#);
        }
        let _ = writeln!(w, "    </InitialUnknowns>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// 1-based indices of the initial unknowns (FMI 2.0 section 2.2.8): outputs,
/// states and derivatives with initial approx/calculated, and calculated
/// parameters; ascending.
pub fn initial_unknowns(vars: &[Variable]) -> Vec<usize> {
    let is_state = |v: &Variable| {
        vars.iter()
            .any(|d| d.derivative_of == Some(v.value_reference))
    };
    let mut out: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            let not_exact = matches!(
                table::effective_initial(v),
                Some(Initial::Approx | Initial::Calculated)
            );
            v.causality == Causality::CalculatedParameter
                || (not_exact
                    && (v.causality == Causality::Output
                        || v.derivative_of.is_some()
                        || is_state(v)))
        })
        .map(|(i, _)| i + 1)
        .collect();
    out.sort_unstable();
    out
}
