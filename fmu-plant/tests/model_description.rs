//! The checked-in modelDescription/HeliPlant.xml is what the code generates, and
//! the variable table describes a valid FMI 2.0 interface.

use heli_plant::PlantModel;

#[test]
fn golden_model_description_matches_the_code() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/HeliPlant.xml"
    );
    let golden =
        std::fs::read_to_string(path).expect("modelDescription/HeliPlant.xml is checked in");
    let generated = fmi2_layer::model_description::<PlantModel>();
    assert!(
        golden == generated,
        "modelDescription/HeliPlant.xml differs from the code: run `cargo run --release -p build-fmu -- --bless`"
    );
}

#[test]
fn variable_table_is_valid() {
    assert_eq!(
        fmi2_layer::table::problems::<PlantModel>(),
        Vec::<String>::new()
    );
}

#[test]
fn guid_is_stable_and_in_the_xml() {
    let guid = fmi2_layer::guid::<PlantModel>();
    assert_eq!(guid, fmi2_layer::guid::<PlantModel>());
    assert!(fmi2_layer::model_description::<PlantModel>().contains(&format!("guid=\"{guid}\"")));
}
