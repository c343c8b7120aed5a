//! modelDescription/HeliController.xml and its FMI 3.0 files under
//! modelDescription/fmi3/ are what the code generates, the table is a
//! valid interface, and an instance of either FMI version starts at the XML's
//! starts.

use fmi_master::raw::RawFmu;
use heli_controller::ControllerModel;

#[test]
fn golden_model_descriptions_match_the_code() {
    fmi_master::testkit::assert_golden_files::<ControllerModel>(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription"),
        "HeliController",
    );
}

#[test]
fn variable_table_is_valid() {
    fmi_master::testkit::assert_table_valid::<ControllerModel>();
}

#[test]
fn instances_start_at_the_xml_starts() {
    fmi_master::testkit::assert_instances_start_at_the_xml_starts(&RawFmu::linked2(
        fmi_master::linked_fns2!(heli_controller),
    ));
    fmi_master::testkit::assert_instances_start_at_the_xml_starts(&RawFmu::linked3(
        fmi_master::linked_fns3!(heli_controller),
    ));
}

#[test]
fn initial_dependencies_in_the_xml_are_the_declared_ones() {
    fmi_master::testkit::assert_initial_dependencies_in_xml::<ControllerModel>();
}

/// sigma_hat and zeta_hat start at zero whatever the parameters and inputs.
#[test]
fn declared_initial_dependencies_hold() {
    fmi_master::testkit::assert_initial_dependencies_hold::<ControllerModel>(&[], 0.0);
}
