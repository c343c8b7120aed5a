//! modelDescription/HeliPlant.xml and its FMI 3.0 files under
//! modelDescription/fmi3/ are what the code generates, the table is a
//! valid interface, and an instance of either FMI version starts at the XML's
//! starts.

use fmi_master::raw::RawFmu;
use heli_plant::PlantModel;

#[test]
fn golden_model_descriptions_match_the_code() {
    fmi_master::testkit::assert_golden_files::<PlantModel>(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription"),
        "HeliPlant",
    );
}

#[test]
fn variable_table_is_valid() {
    fmi_master::testkit::assert_table_valid::<PlantModel>();
}

#[test]
fn instances_start_at_the_xml_starts() {
    fmi_master::testkit::assert_instances_start_at_the_xml_starts(&RawFmu::linked2(
        fmi_master::linked_fns2!(heli_plant),
    ));
    fmi_master::testkit::assert_instances_start_at_the_xml_starts(&RawFmu::linked3(
        fmi_master::linked_fns3!(heli_plant),
    ));
}

#[test]
fn initial_dependencies_in_the_xml_are_the_declared_ones() {
    fmi_master::testkit::assert_initial_dependencies_in_xml::<PlantModel>();
}

/// A tilted start (every R entry reads its angles) at the mass drop's time
/// (mass reads mass_drop_time).
#[test]
fn declared_initial_dependencies_hold() {
    fmi_master::testkit::assert_initial_dependencies_hold::<PlantModel>(
        &[("phi0", 0.1), ("theta0", -0.2), ("psi0", 0.3)],
        30.0,
    );
}
