//! modelDescription/HeliPlantHiFi.xml and its FMI 3.0 files under
//! modelDescription/fmi3/ are what the code generates, the table is
//! a valid FMI 2.0 interface, an instance starts at the XML's starts, and it
//! carries HeliPlant.fmu's whole interface unchanged.

use fmi_master::raw::RawFmu;
use heli_plant_hifi::PlantHiFiModel;

const HELI_PLANT_XML: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../modelDescription/HeliPlant.xml"
);

#[test]
fn golden_model_descriptions_match_the_code() {
    fmi_master::testkit::assert_golden_files::<PlantHiFiModel>(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription"),
        "HeliPlantHiFi",
    );
}

#[test]
fn variable_table_is_valid() {
    fmi_master::testkit::assert_table_valid::<PlantHiFiModel>();
}

#[test]
fn instances_start_at_the_xml_starts() {
    fmi_master::testkit::assert_instances_start_at_the_xml_starts(&RawFmu::linked2(
        fmi_master::linked_fns2!(heli_plant_hifi),
    ));
    fmi_master::testkit::assert_instances_start_at_the_xml_starts(&RawFmu::linked3(
        fmi_master::linked_fns3!(heli_plant_hifi),
    ));
}

/// The `<ScalarVariable …>…</ScalarVariable>` elements of an XML, with their
/// index comments stripped.
fn scalar_variables(xml: &str) -> Vec<&str> {
    xml.split("<ScalarVariable ")
        .skip(1)
        .map(|s| &s[..s.find("</ScalarVariable>").expect("closed element")])
        .collect()
}

/// The `<Unknown …/>` lines of one ModelStructure section.
fn unknowns<'a>(xml: &'a str, section: &str) -> Vec<&'a str> {
    let open = format!("<{section}>");
    let close = format!("</{section}>");
    let body = &xml[xml.find(&open).unwrap()..xml.find(&close).unwrap()];
    body.lines()
        .map(str::trim)
        .filter(|l| l.starts_with("<Unknown"))
        .collect()
}

/// The table's first rows are HeliPlant's: every ScalarVariable of
/// modelDescription/HeliPlant.xml (itself checked against fmu-plant's code by
/// fmu-plant's golden test) appears verbatim — name, value reference,
/// description, causality, variability, initial, type, unit, start — at the
/// same index, and HeliPlant's outputs have the same ModelStructure entries
/// (same indices, same dependencies: outputs depend on states only).
#[test]
fn carries_heli_plants_interface_unchanged() {
    let plant = std::fs::read_to_string(HELI_PLANT_XML).expect("HeliPlant.xml is checked in");
    let hifi = fmi2::model_description::<PlantHiFiModel>();
    let (pv, hv) = (scalar_variables(&plant), scalar_variables(&hifi));
    assert_eq!(pv.len(), heli_plant_hifi::HELI_PLANT_ROWS);
    for (i, p) in pv.iter().enumerate() {
        assert_eq!(*p, hv[i], "variable {} differs", i + 1);
    }
    let hifi_outputs = unknowns(&hifi, "Outputs");
    for o in unknowns(&plant, "Outputs") {
        assert!(hifi_outputs.contains(&o), "output {o} differs");
    }
}

#[test]
fn initial_dependencies_in_the_xml_are_the_declared_ones() {
    fmi_master::testkit::assert_initial_dependencies_in_xml::<PlantHiFiModel>();
}

/// A tilted start (every R entry reads its angles) at the mass drop's time
/// (mass reads mass_drop_time), in turbulence (the gust reads its seed).
/// The outputs there are the true states: sensor noise and latency act from
/// the first step on, so no sensor parameter may change them.
#[test]
fn declared_initial_dependencies_hold() {
    fmi_master::testkit::assert_initial_dependencies_hold::<PlantHiFiModel>(
        &[
            ("phi0", 0.1),
            ("theta0", -0.2),
            ("psi0", 0.3),
            ("turb_sigma", 0.5),
        ],
        30.0,
    );
}
