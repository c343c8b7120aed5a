//! `HeliClosedLoop.ssp` and `HeliClosedLoopHiFi.ssp`: an SSP 1.0 archive with the controller and a plant
//! connected by name, the FMUs under `resources/`, and the default experiment
//! (with the Open Simulation Platform's fixed-step annotation for libcosim).

use std::fs;
use std::path::{Path, PathBuf};

use crate::scan::{self, ScalarVariable};

/// (component name, variables) of each element, connected output -> input
/// where the names agree.
pub fn connections(
    components: &[(&str, Vec<ScalarVariable>)],
) -> Vec<(String, String, String, String)> {
    let mut out = Vec::new();
    for (to, to_vars) in components {
        for input in to_vars.iter().filter(|v| v.causality == "input") {
            for (from, from_vars) in components.iter().filter(|(n, _)| n != to) {
                if from_vars
                    .iter()
                    .any(|v| v.causality == "output" && v.name == input.name)
                {
                    out.push((
                        from.to_string(),
                        input.name.clone(),
                        to.to_string(),
                        input.name.clone(),
                    ));
                }
            }
        }
    }
    out
}

fn component_xml(name: &str, fmu_file: &str, vars: &[ScalarVariable]) -> String {
    let mut s = format!(
        "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{fmu_file}\">\n        <ssd:Connectors>\n"
    );
    for v in vars
        .iter()
        .filter(|v| (v.causality == "input" || v.causality == "output") && v.type_name == "Real")
    {
        s.push_str(&format!(
            "          <ssd:Connector name=\"{}\" kind=\"{}\"><ssc:Real/></ssd:Connector>\n",
            scan::escape(&v.name),
            v.causality
        ));
    }
    s.push_str("        </ssd:Connectors>\n      </ssd:Component>\n");
    s
}

/// The SystemStructure.ssd of the two components.
pub fn system_structure(name: &str, elements: &[(&str, &str, String)]) -> String {
    let parsed: Vec<(&str, Vec<ScalarVariable>)> = elements
        .iter()
        .map(|(n, _, xml)| (*n, scan::scalar_variables(xml)))
        .collect();
    let (mut start, mut stop, mut step) = ("0".to_string(), "60".to_string(), "0.001".to_string());
    if let Some(i) = elements[0].2.find("<DefaultExperiment") {
        let tag = &elements[0].2[i..];
        let tag = &tag[..tag.find('>').unwrap_or(tag.len())];
        start = scan::attribute(tag, "startTime").unwrap_or(start);
        stop = scan::attribute(tag, "stopTime").unwrap_or(stop);
        step = scan::attribute(tag, "stepSize").unwrap_or(step);
    }
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(&format!(
        "<ssd:SystemStructureDescription version=\"1.0\" name=\"{name}\"\n    \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n    \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"\n    \
         xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\">\n  <ssd:System name=\"{name}\">\n    <ssd:Elements>\n"
    ));
    for ((n, file, _), (_, vars)) in elements.iter().zip(&parsed) {
        s.push_str(&component_xml(n, file, vars));
    }
    s.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for (from, out, to, input) in connections(&parsed) {
        s.push_str(&format!(
            "      <ssd:Connection startElement=\"{from}\" startConnector=\"{out}\" endElement=\"{to}\" endConnector=\"{input}\"/>\n"
        ));
    }
    s.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    s.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"{start}\" stopTime=\"{stop}\">\n    <ssd:Annotations>\n      \
         <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm>\n          \
         <osp:FixedStepAlgorithm baseStepSize=\"{step}\"/>\n        </osp:Algorithm>\n      </ssc:Annotation>\n    \
         </ssd:Annotations>\n  </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n"
    ));
    s
}

/// Write the SSP of the controller (first) and the plant (second) FMUs.
pub fn write_closed_loop(
    path: &Path,
    name: &str,
    built: &[(PathBuf, String)],
) -> Result<(), String> {
    let file_name = |p: &PathBuf| p.file_name().unwrap().to_string_lossy().into_owned();
    let (controller, plant) = (&built[0], &built[1]);
    let elements = [
        ("controller", file_name(&controller.0), controller.1.clone()),
        ("plant", file_name(&plant.0), plant.1.clone()),
    ];
    let refs: Vec<(&str, &str, String)> = elements
        .iter()
        .map(|(n, f, x)| (*n, f.as_str(), x.clone()))
        .collect();
    let ssd = system_structure(name, &refs);
    let controller_bytes = fs::read(&controller.0).map_err(|e| e.to_string())?;
    let plant_bytes = fs::read(&plant.0).map_err(|e| e.to_string())?;
    let c_name = format!("resources/{}", elements[0].1);
    let p_name = format!("resources/{}", elements[1].1);
    crate::write_zip(
        path,
        &[
            ("SystemStructure.ssd", ssd.as_bytes()),
            (c_name.as_str(), &controller_bytes),
            (p_name.as_str(), &plant_bytes),
        ],
    )?;
    let entries = crate::read_zip(path)?;
    let n_connections = ssd.matches("<ssd:Connection ").count();
    if entries.len() != 3 || n_connections < 22 {
        return Err(format!(
            "{}: {} entries, {n_connections} connections",
            path.display(),
            entries.len()
        ));
    }
    Ok(())
}
