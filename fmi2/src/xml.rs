//! modelDescription.xml (FMI 2.0), written by hand from the variable table.

use std::fmt::Write;

use fmi_core::xml::{
    base_unit_attributes, checked_variables, common_attributes, dependencies_attributes, esc,
    log_categories_and_default_experiment, max_output_derivative_order, num, used_units,
};
use fmi_core::{table, Causality, Model, VarType, Variable};

/// 1-based index in ModelVariables of the variable named `name`.
fn index_of(vars: &[Variable], name: &str) -> usize {
    1 + vars
        .iter()
        .position(|v| v.name == name)
        .expect("a variable of the table")
}

/// The ModelStructure `dependencies` (1-based indices) and
/// `dependenciesKind` attributes of `v`.
fn deps(vars: &[Variable], v: &Variable) -> String {
    dependencies_attributes(vars, v, |i| (i + 1).to_string())
}

/// The FMI 2.0 modelDescription.xml of `M`.
///
/// # Panics
/// If the table is invalid (see [`table::problems`]), e.g. names a unit not in
/// the catalogue.
pub fn model_description<M: Model>() -> String {
    let vars = checked_variables::<M>();
    let info = &M::INFO;
    let id = esc(info.model_identifier);
    let dd = M::PROVIDES_DIRECTIONAL_DERIVATIVE;
    let mut x = String::with_capacity(4096 + 512 * vars.len());
    // Writing to a String cannot fail.
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" author="{}" version="{}" generationTool="HeliFMU fmi2-layer" variableNamingConvention="structured" numberOfEventIndicators="{}">"#,
        esc(info.model_name),
        table::guid::<M>(),
        esc(info.description),
        esc(info.author),
        esc(info.version),
        M::NUMBER_OF_EVENT_INDICATORS
    );
    let _ = writeln!(
        w,
        r#"  <ModelExchange modelIdentifier="{id}" canGetAndSetFMUstate="true" canSerializeFMUstate="true" completedIntegratorStepNotNeeded="true" providesDirectionalDerivative="{dd}"/>"#
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="true"{interpolates} canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="{dd}"{outputs}/>"#,
        interpolates = if M::MAX_INPUT_DERIVATIVE_ORDER > 0 {
            r#" canInterpolateInputs="true""#
        } else {
            ""
        },
        outputs = max_output_derivative_order::<M>(),
    );

    // UnitDefinitions: every unit used, in catalogue order.
    let used = used_units(vars);
    if !used.is_empty() {
        let _ = writeln!(w, "  <UnitDefinitions>");
        for u in used {
            let _ = writeln!(w, r#"    <Unit name="{}">"#, esc(u.name));
            let _ = writeln!(w, r#"      <BaseUnit{}/>"#, base_unit_attributes(u));
            let _ = writeln!(w, "    </Unit>");
        }
        let _ = writeln!(w, "  </UnitDefinitions>");
    }

    log_categories_and_default_experiment(w, info);

    let _ = writeln!(w, "  <ModelVariables>");
    let starts = table::starts::<M>();
    for (i, (v, start)) in vars.iter().zip(starts).enumerate() {
        let _ = writeln!(w, "    <!-- {} -->", i + 1);
        let _ = write!(w, "    <ScalarVariable{}", common_attributes(v));
        let _ = writeln!(w, ">");
        let mut attrs = String::new();
        let int = v.var_type == VarType::Integer;
        let fmt_num = |x: f64| if int { format!("{}", x as i64) } else { num(x) };
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{}""#, esc(u));
        }
        if let Some(s) = start {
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
            let _ = writeln!(w, r#"      <Unknown index="{}"{}/>"#, i + 1, deps(vars, v));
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
            let _ = writeln!(w, r#"      <Unknown index="{}"{}/>"#, i + 1, deps(vars, v));
        }
        let _ = writeln!(w, "    </Derivatives>");
    }
    let init = table::initial_unknowns(vars);
    if !init.is_empty() {
        let _ = writeln!(w, "    <InitialUnknowns>");
        for i in init {
            let deps = fmi_core::xml::initial_dependencies_attribute(vars, &vars[i], |k| {
                (k + 1).to_string()
            });
            let _ = writeln!(w, r#"      <Unknown index="{}"{deps}/>"#, i + 1);
        }
        let _ = writeln!(w, "    </InitialUnknowns>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
