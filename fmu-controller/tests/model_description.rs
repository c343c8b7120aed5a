//! modelDescription/HeliController.xml is what the code generates, the table is a
//! valid FMI 2.0 interface, and its starts are the core's defaults.

use heli_controller::ControllerModel;

#[test]
fn golden_model_description_matches_the_code() {
    fmi2_layer::testing::assert_golden_model_description::<ControllerModel>(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/HeliController.xml"
    ));
}

#[test]
fn variable_table_is_valid() {
    fmi2_layer::testing::assert_table_valid::<ControllerModel>();
}

#[test]
fn table_starts_equal_the_core_defaults() {
    fmi2_layer::testing::assert_starts_are_model_defaults::<ControllerModel>();
}
