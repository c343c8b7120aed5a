//! `HeliClosedLoop.ssp` and `HeliClosedLoopHiFi.ssp`: an SSP 1.0 archive with the controller and a plant
//! connected by the buses of `heli_bus`, the FMUs under `resources/`, the controller's gain sets
//! as parameter sets (`resources/<set>.ssv`) bound to it, and the default
//! experiment. The plant comes first (the order of the data flow: a master
//! that initialises in element order then hands the controller a computed
//! measurement). Two tools' own annotations say it is a fixed-step
//! co-simulation: the Open Simulation Platform's (libcosim) on the default
//! experiment, OpenModelica's (OMSimulator, which refuses a system without
//! it) on the system.
//!
//! The sets are alternatives, the first the default, as libcosim reads them
//! (by `ssv:ParameterSet` name, else the first); a tool that applies every
//! binding in order, later over earlier (SSP 1.0's rule for several bindings),
//! ends with the last set's gains.

use std::fs;
use std::path::{Path, PathBuf};

use heli_bus::{Side, BUSES};

// `ScalarVariable`: FMI 2.0's name for it; the SSP is built from the
// FMI 2.0 model descriptions.
use fmi_master::model_description::{self, attr, unescape, Variable as ScalarVariable};

/// The connections (from element, output, to element, input) of the
/// elements (side, variables): for each element in order, the buses into it
/// from another element, member by member (`heli_bus::BUSES`). A member
/// that is not a Real output of its bus's source or a Real input of its
/// destination is an error.
pub fn connections(
    elements: &[(Side, Vec<ScalarVariable>)],
) -> Result<Vec<(&'static str, &'static str, &'static str, &'static str)>, String> {
    let has = |side: Side, causality: &str, name: &str| {
        elements.iter().any(|(s, vars)| {
            *s == side
                && vars
                    .iter()
                    .any(|v| v.name == name && v.causality == causality && v.type_name == "Real")
        })
    };
    let mut out = Vec::new();
    for (to, _) in elements {
        let into = BUSES
            .iter()
            .filter(|bus| bus.to == *to && elements.iter().any(|(s, _)| *s == bus.from));
        for bus in into {
            for member in bus.members {
                for (side, causality) in [(bus.from, "output"), (bus.to, "input")] {
                    if !has(side, causality, member) {
                        return Err(format!(
                            "bus {}: the {} has no Real {causality} {member}",
                            bus.terminal.name,
                            side.name()
                        ));
                    }
                }
                out.push((bus.from.name(), *member, bus.to.name(), *member));
            }
        }
    }
    Ok(out)
}

/// The controller's gains (docs/model.md §4), the parameters each set gives a value.
pub const GAINS: &[&str] = &[
    "l_p",
    "k_p",
    "alpha_p",
    "beta_p",
    "k_R",
    "k_omega",
    "gamma_f",
    "gamma_tau1",
    "gamma_tau2",
    "eps_f",
    "eps_tau",
    "kappa_f_x",
    "kappa_f_y",
    "kappa_f_z",
    "filter_omega",
    "filter_zeta",
];

/// A parameter set of the controller: the gains at their start values except
/// `changes`.
pub struct GainSet {
    pub name: &'static str,
    pub description: &'static str,
    pub changes: &'static [(&'static str, &'static str)],
}

/// The controller's parameter sets, the default first. `mass_drop` is the set
/// chosen from `campaigns/mass_drop_gains.toml` (docs/campaigns.md says how).
pub const GAIN_SETS: &[GainSet] = &[
    GainSet {
        name: "paper",
        description: "The paper's gains (Zou 2015): the controller's start values.",
        changes: &[],
    },
    GainSet {
        name: "mass_drop",
        description: "Holds the 40 % mass drop on HeliPlant and HeliPlantHiFi: faster adaptation, \
                      a wider bound of sigma_hat_z, a stronger position loop, a wider smoothing \
                      (docs/campaigns.md).",
        changes: &[
            ("gamma_f", "0.2"),
            ("kappa_f_z", "5.0"),
            ("alpha_p", "2.0"),
            ("eps_f", "0.1"),
        ],
    },
];

/// `resources/<name>.ssv` of a gain set, from the controller's variables.
pub fn parameter_set(set: &GainSet, controller: &[ScalarVariable]) -> Result<String, String> {
    for (name, _) in set.changes {
        if !GAINS.contains(name) {
            return Err(format!("parameter set {}: {name} is not a gain", set.name));
        }
    }
    let mut s = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssv:ParameterSet version=\"1.0\" name=\"{}\" description=\"{}\"\n    \
         xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"\n    \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\">\n  <ssv:Parameters>\n",
        set.name,
        model_description::escape(set.description)
    );
    for gain in GAINS {
        let Some(v) = controller
            .iter()
            .find(|v| v.name == *gain && v.causality == "parameter")
        else {
            return Err(format!(
                "parameter set {}: the controller has no parameter {gain}",
                set.name
            ));
        };
        let value = set
            .changes
            .iter()
            .find(|(n, _)| n == gain)
            .map_or(v.start.as_str(), |(_, value)| value);
        s.push_str(&format!(
            "    <ssv:Parameter name=\"{gain}\"><ssv:{} value=\"{value}\"/></ssv:Parameter>\n",
            v.type_name
        ));
    }
    s.push_str("  </ssv:Parameters>\n</ssv:ParameterSet>\n");
    Ok(s)
}

fn component_xml(name: &str, fmu_file: &str, vars: &[ScalarVariable], sets: &[&str]) -> String {
    let mut s = format!(
        "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{fmu_file}\">\n        <ssd:Connectors>\n"
    );
    for v in vars
        .iter()
        .filter(|v| (v.causality == "input" || v.causality == "output") && v.type_name == "Real")
    {
        s.push_str(&format!(
            "          <ssd:Connector name=\"{}\" kind=\"{}\"><ssc:Real/></ssd:Connector>\n",
            model_description::escape(&v.name),
            v.causality
        ));
    }
    s.push_str("        </ssd:Connectors>\n");
    if !sets.is_empty() {
        s.push_str("        <ssd:ParameterBindings>\n");
        for set in sets {
            s.push_str(&format!(
                "          <ssd:ParameterBinding source=\"resources/{set}.ssv\"/>\n"
            ));
        }
        s.push_str("        </ssd:ParameterBindings>\n");
    }
    s.push_str("      </ssd:Component>\n");
    s
}

/// The SystemStructure.ssd of the elements (side, FMU file, its
/// modelDescription.xml), each named by its side.
pub fn system_structure(name: &str, elements: &[(Side, &str, String)]) -> Result<String, String> {
    let parsed: Vec<(Side, Vec<ScalarVariable>)> = elements
        .iter()
        .map(|(side, _, xml)| (*side, model_description::variables(xml)))
        .collect();
    let connections = connections(&parsed)?;
    let (mut start, mut stop, mut step) = ("0".to_string(), "60".to_string(), "0.001".to_string());
    // The controller's default experiment (both FMUs have the same one).
    let controller_xml = &elements[CONTROLLER].2;
    if let Some(tag) = model_description::start_tag(controller_xml, "DefaultExperiment") {
        let get = |name: &str| attr(tag, name).map(unescape);
        start = get("startTime").unwrap_or(start);
        stop = get("stopTime").unwrap_or(stop);
        step = get("stepSize").unwrap_or(step);
    }
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(&format!(
        "<ssd:SystemStructureDescription version=\"1.0\" name=\"{name}\"\n    \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n    \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"\n    \
         xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\"\n    \
         xmlns:oms=\"https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd\">\n  <ssd:System name=\"{name}\">\n    <ssd:Elements>\n"
    ));
    for (i, ((side, file, _), (_, vars))) in elements.iter().zip(&parsed).enumerate() {
        // the gain sets belong to the controller
        let sets: Vec<&str> = if i == CONTROLLER {
            GAIN_SETS.iter().map(|g| g.name).collect()
        } else {
            Vec::new()
        };
        s.push_str(&component_xml(side.name(), file, vars, &sets));
    }
    s.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for (from, out, to, input) in connections {
        s.push_str(&format!(
            "      <ssd:Connection startElement=\"{from}\" startConnector=\"{out}\" endElement=\"{to}\" endConnector=\"{input}\"/>\n"
        ));
    }
    s.push_str("    </ssd:Connections>\n");
    s.push_str(&format!(
        "    <ssd:Annotations>\n      <ssc:Annotation type=\"org.openmodelica\">\n        <oms:Annotations>\n          \
         <oms:SimulationInformation>\n            \
         <oms:FixedStepMaster description=\"oms-ma\" stepSize=\"{step}\" relativeTolerance=\"0.0001\"/>\n          \
         </oms:SimulationInformation>\n        </oms:Annotations>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:System>\n"
    ));
    s.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"{start}\" stopTime=\"{stop}\">\n    <ssd:Annotations>\n      \
         <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm>\n          \
         <osp:FixedStepAlgorithm baseStepSize=\"{step}\"/>\n        </osp:Algorithm>\n      </ssc:Annotation>\n    \
         </ssd:Annotations>\n  </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n"
    ));
    Ok(s)
}

/// The index of the controller among the SSD's elements: after the plant.
pub const CONTROLLER: usize = 1;

/// Write the SSP of the controller (`built[0]`) and the plant (`built[1]`)
/// FMUs; the SSD lists the plant first.
pub fn write_closed_loop(
    path: &Path,
    name: &str,
    built: &[(PathBuf, String)],
) -> Result<(), String> {
    let file_name = |p: &PathBuf| p.file_name().unwrap().to_string_lossy().into_owned();
    let (controller, plant) = (&built[0], &built[1]);
    let elements = [
        (Side::Plant, file_name(&plant.0), plant.1.clone()),
        (
            Side::Controller,
            file_name(&controller.0),
            controller.1.clone(),
        ),
    ];
    let refs: Vec<(Side, &str, String)> = elements
        .iter()
        .map(|(side, f, x)| (*side, f.as_str(), x.clone()))
        .collect();
    let ssd = system_structure(name, &refs)?;
    let controller_bytes = fs::read(&controller.0).map_err(|e| e.to_string())?;
    let plant_bytes = fs::read(&plant.0).map_err(|e| e.to_string())?;
    let c_name = format!("resources/{}", elements[CONTROLLER].1);
    let p_name = format!("resources/{}", elements[1 - CONTROLLER].1);
    let controller_vars = model_description::variables(&controller.1);
    let sets = GAIN_SETS
        .iter()
        .map(|g| {
            Ok((
                format!("resources/{}.ssv", g.name),
                parameter_set(g, &controller_vars)?,
            ))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let mut files: Vec<(&str, &[u8])> = vec![
        ("SystemStructure.ssd", ssd.as_bytes()),
        (c_name.as_str(), &controller_bytes),
        (p_name.as_str(), &plant_bytes),
    ];
    files.extend(sets.iter().map(|(n, x)| (n.as_str(), x.as_bytes())));
    crate::archive::write_zip(path, &files)?;
    let entries = crate::archive::read_zip(path)?;
    let n_connections = ssd.matches("<ssd:Connection ").count();
    let n_bindings = ssd.matches("<ssd:ParameterBinding ").count();
    if entries.len() != 3 + GAIN_SETS.len() || n_connections < 22 || n_bindings != GAIN_SETS.len() {
        return Err(format!(
            "{}: {} entries, {n_connections} connections, {n_bindings} parameter bindings",
            path.display(),
            entries.len()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller() -> Vec<ScalarVariable> {
        GAINS
            .iter()
            .map(|g| ScalarVariable {
                name: g.to_string(),
                causality: "parameter".into(),
                type_name: "Real".into(),
                start: "2.0".into(),
                ..ScalarVariable::default()
            })
            .collect()
    }

    #[test]
    fn a_set_gives_every_gain_its_start_value_or_its_change() {
        let ssv = parameter_set(&GAIN_SETS[1], &controller()).unwrap();
        assert_eq!(ssv.matches("<ssv:Parameter ").count(), GAINS.len());
        for (name, value) in GAIN_SETS[1].changes {
            assert!(ssv.contains(&format!("name=\"{name}\"><ssv:Real value=\"{value}\"/>")));
        }
        assert!(ssv.contains("name=\"k_R\"><ssv:Real value=\"2.0\"/>"));
        assert!(ssv.contains("name=\"mass_drop\""));
    }

    #[test]
    fn a_set_refuses_a_controller_without_the_gain() {
        let mut vars = controller();
        vars.retain(|v| v.name != "k_R");
        let e = parameter_set(&GAIN_SETS[0], &vars).unwrap_err();
        assert!(e.contains("no parameter k_R"), "{e}");
    }

    #[test]
    fn the_sets_are_bound_to_the_controller_only_paper_first() {
        let c = component_xml("controller", "C.fmu", &[], &["paper", "mass_drop"]);
        let p = component_xml("plant", "P.fmu", &[], &[]);
        let first = c.find("resources/paper.ssv").unwrap();
        assert!(first < c.find("resources/mass_drop.ssv").unwrap());
        assert!(!p.contains("ParameterBinding"));
        assert_eq!(GAIN_SETS[0].name, "paper");
    }

    /// A modelDescription.xml of `side` with its ends of every bus.
    fn md(side: Side) -> String {
        let mut vars = String::new();
        for bus in BUSES {
            let causality = if bus.from == side { "output" } else { "input" };
            if bus.touches(side) {
                for (vr, member) in bus.members.iter().enumerate() {
                    vars.push_str(&format!(
                        "<ScalarVariable name=\"{member}\" valueReference=\"{vr}\" causality=\"{causality}\"><Real/></ScalarVariable>"
                    ));
                }
            }
        }
        format!(
            "<fmiModelDescription modelName=\"{}\"><DefaultExperiment startTime=\"0\" \
             stopTime=\"60\" stepSize=\"0.002\"/><ModelVariables>{vars}</ModelVariables></fmiModelDescription>",
            side.name()
        )
    }

    fn parsed(side: Side) -> (Side, Vec<ScalarVariable>) {
        (side, model_description::variables(&md(side)))
    }

    #[test]
    fn the_connections_are_the_buses_between_the_elements_member_by_member() {
        let c = connections(&[parsed(Side::Plant), parsed(Side::Controller)]).unwrap();
        // Into the plant first (the actuators), then into the controller
        // (the measurement); the reference comes from outside.
        assert_eq!(c.len(), 4 + 18);
        assert_eq!(c[0], ("controller", "T_m", "plant", "T_m"));
        assert_eq!(c[4], ("plant", "p_x", "controller", "p_x"));
        assert_eq!(c[21], ("plant", "omega_z", "controller", "omega_z"));
        assert!(c.iter().all(|(_, out, _, input)| out == input));
    }

    #[test]
    fn a_bus_member_missing_on_an_element_is_an_error() {
        let mut plant = parsed(Side::Plant);
        plant.1.retain(|v| v.name != "R_12");
        let e = connections(&[plant, parsed(Side::Controller)]).unwrap_err();
        assert_eq!(e, "bus measurement: the plant has no Real output R_12");
        let mut controller = parsed(Side::Controller);
        controller.1.retain(|v| v.name != "T_t");
        let e = connections(&[parsed(Side::Plant), controller]).unwrap_err();
        assert_eq!(e, "bus actuators: the controller has no Real output T_t");
    }

    #[test]
    fn the_ssd_lists_the_plant_first_and_carries_both_tools_fixed_step_annotations() {
        let ssd = system_structure(
            "Loop",
            &[
                (Side::Plant, "P.fmu", md(Side::Plant)),
                (Side::Controller, "C.fmu", md(Side::Controller)),
            ],
        )
        .unwrap();
        let plant = ssd.find("<ssd:Component name=\"plant\"").unwrap();
        let controller = ssd.find("<ssd:Component name=\"controller\"").unwrap();
        assert!(plant < controller);
        // The gain sets go to the controller although it is second.
        assert!(ssd[controller..].contains("resources/paper.ssv"));
        assert!(!ssd[plant..controller].contains("ParameterBinding"));
        // OMSimulator's on the system (after the connections), libcosim's on
        // the default experiment, both at the controller's step.
        let oms = ssd
            .find("<ssc:Annotation type=\"org.openmodelica\">")
            .unwrap();
        assert!(ssd.find("</ssd:Connections>").unwrap() < oms);
        assert!(oms < ssd.find("</ssd:System>").unwrap());
        assert!(ssd.contains("<oms:FixedStepMaster description=\"oms-ma\" stepSize=\"0.002\""));
        assert!(ssd.contains("<osp:FixedStepAlgorithm baseStepSize=\"0.002\"/>"));
        assert!(ssd.contains("xmlns:oms="));
    }
}
