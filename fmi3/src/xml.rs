//! modelDescription.xml and terminalsAndIcons.xml (FMI 3.0), written from
//! the same variable table as the FMI 2.0 XML: same names, value
//! references, units and starts.

use std::fmt::Write;

use fmi_core::xml::{
    base_unit_attributes, checked_variables, common_attributes, dependencies_attributes, esc,
    log_categories_and_default_experiment, max_output_derivative_order, num, used_units,
};
use fmi_core::{table, Causality, Model, VarType, Variable};

use crate::time::TIME_VALUE_REFERENCE;

/// The value reference of the variable named `name`.
fn vr_of(vars: &[Variable], name: &str) -> u32 {
    vars.iter()
        .find(|v| v.name == name)
        .expect("a variable of the table")
        .value_reference
}

/// The ModelStructure `dependencies` (value references) and
/// `dependenciesKind` attributes of `v`.
fn deps(vars: &[Variable], v: &Variable) -> String {
    dependencies_attributes(vars, v, |i| vars[i].value_reference.to_string())
}

/// The FMI 3.0 modelDescription.xml of `M`.
///
/// # Panics
/// If the table is invalid (see [`table::problems`]) or uses the value
/// reference of the independent variable.
pub fn model_description<M: Model>() -> String {
    let vars = checked_variables::<M>();
    let info = &M::INFO;
    assert!(
        vars.iter()
            .all(|v| v.value_reference != TIME_VALUE_REFERENCE),
        "value reference {TIME_VALUE_REFERENCE} is the independent variable's"
    );
    let id = esc(info.model_identifier);
    let dd = M::PROVIDES_DIRECTIONAL_DERIVATIVE;
    let mut x = String::with_capacity(4096 + 512 * vars.len());
    // Writing to a String cannot fail.
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{}" description="{}" author="{}" version="{}" generationTool="HeliFMU fmi3" variableNamingConvention="structured">"#,
        esc(info.model_name),
        table::guid::<M>(),
        esc(info.description),
        esc(info.author),
        esc(info.version),
    );
    let _ = writeln!(
        w,
        r#"  <ModelExchange modelIdentifier="{id}" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="{dd}" providesAdjointDerivatives="{dd}" needsCompletedIntegratorStep="false"/>"#
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="{dd}" providesAdjointDerivatives="{dd}"{outputs}{intermediate} hasEventMode="false"/>"#,
        outputs = max_output_derivative_order::<M>(),
        intermediate = if M::INTERMEDIATE_INPUTS {
            r#" providesIntermediateUpdate="true""#
        } else {
            ""
        },
    );

    // Every unit used, and s of the independent variable, in catalogue order.
    let used: Vec<_> = fmi_core::units::CATALOGUE
        .iter()
        .filter(|u| u.name == "s" || used_units(vars).iter().any(|v| v.name == u.name))
        .collect();
    let _ = writeln!(w, "  <UnitDefinitions>");
    for u in &used {
        let _ = writeln!(w, r#"    <Unit name="{}">"#, esc(u.name));
        let _ = writeln!(w, r#"      <BaseUnit{}/>"#, base_unit_attributes(u));
        let _ = writeln!(w, "    </Unit>");
    }
    let _ = writeln!(w, "  </UnitDefinitions>");

    // One Float64 type per unit, which the variables declare as their type:
    // the form of the FMI 3.0 Reference FMUs, which importers with a strict
    // schema (the `fmi` crate) read; a `unit` attribute on the variable is
    // equally valid FMI 3.0 but not read by all of them.
    let _ = writeln!(w, "  <TypeDefinitions>");
    for u in &used {
        let _ = writeln!(
            w,
            r#"    <Float64Type name="{0}" unit="{0}"/>"#,
            esc(u.name)
        );
    }
    let _ = writeln!(w, "  </TypeDefinitions>");

    log_categories_and_default_experiment(w, info);

    let _ = writeln!(w, "  <ModelVariables>");
    let _ = writeln!(
        w,
        r#"    <Float64 name="time" valueReference="{TIME_VALUE_REFERENCE}" description="Simulation time" causality="independent" variability="continuous" declaredType="s"/>"#
    );
    let starts = table::starts::<M>();
    for (v, start) in vars.iter().zip(starts) {
        let int = v.var_type == VarType::Integer;
        let tag = if int { "Int32" } else { "Float64" };
        let _ = write!(w, "    <{tag}{}", common_attributes(v));
        if M::INTERMEDIATE_INPUTS && !int && v.causality == Causality::Input {
            let _ = write!(w, r#" intermediateUpdate="true""#);
        }
        let fmt_num = |x: f64| if int { format!("{}", x as i64) } else { num(x) };
        if let Some(u) = v.unit {
            let _ = write!(w, r#" declaredType="{}""#, esc(u));
        }
        if let Some(m) = v.min {
            let _ = write!(w, r#" min="{}""#, fmt_num(m));
        }
        if let Some(m) = v.max {
            let _ = write!(w, r#" max="{}""#, fmt_num(m));
        }
        if let Some(s) = start {
            let _ = write!(w, r#" start="{}""#, fmt_num(s));
        }
        if let Some(x) = v.derivative_of {
            let _ = write!(w, r#" derivative="{}""#, vr_of(vars, x));
        }
        let _ = writeln!(w, "/>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    let _ = writeln!(w, "  <ModelStructure>");
    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
        let _ = writeln!(
            w,
            r#"    <Output valueReference="{}"{}/>"#,
            v.value_reference,
            deps(vars, v)
        );
    }
    for v in vars.iter().filter(|v| v.derivative_of.is_some()) {
        let _ = writeln!(
            w,
            r#"    <ContinuousStateDerivative valueReference="{}"{}/>"#,
            v.value_reference,
            deps(vars, v)
        );
    }
    for i in table::initial_unknowns(vars) {
        let deps = fmi_core::xml::initial_dependencies_attribute(vars, &vars[i], |k| {
            vars[k].value_reference.to_string()
        });
        let _ = writeln!(
            w,
            r#"    <InitialUnknown valueReference="{}"{deps}/>"#,
            vars[i].value_reference
        );
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// The terminalsAndIcons.xml of `M`: one terminal per entry of
/// `ModelInfo::terminals`, its members the variables that name it.
pub fn terminals_and_icons<M: Model>() -> String {
    let problems = table::problems::<M>();
    assert!(problems.is_empty(), "invalid variable table: {problems:?}");
    let vars = M::INFO.variables;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(w, r#"<fmiTerminalsAndIcons fmiVersion="3.0">"#);
    if !M::INFO.terminals.is_empty() {
        let _ = writeln!(w, "  <Terminals>");
        for t in M::INFO.terminals {
            let _ = writeln!(
                w,
                r#"    <Terminal name="{}" matchingRule="bus" description="{}">"#,
                esc(t.name),
                esc(t.description)
            );
            for v in vars.iter().filter(|v| v.terminal == t.name) {
                let _ = writeln!(
                    w,
                    r#"      <TerminalMemberVariable variableName="{0}" memberName="{0}" variableKind="signal"/>"#,
                    esc(v.name)
                );
            }
            let _ = writeln!(w, "    </Terminal>");
        }
        let _ = writeln!(w, "  </Terminals>");
    }
    let _ = writeln!(w, "</fmiTerminalsAndIcons>");
    x
}
