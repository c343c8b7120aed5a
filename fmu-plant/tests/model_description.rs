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

/// The table's starts are the core's defaults (written in two places: the
/// table for the XML, `heli::params` for the math).
#[test]
fn table_starts_equal_the_core_defaults() {
    use fmi2_layer::{Model, VarType};
    let mut model = <PlantModel as Model>::new();
    for v in <PlantModel as Model>::INFO.variables {
        let Some(start) = v.start else { continue };
        let value = match v.var_type {
            VarType::Real => model.get_real(v.value_reference).unwrap(),
            VarType::Integer => model.get_integer(v.value_reference).unwrap() as f64,
        };
        assert_eq!(
            value, start,
            "{}: core default {value}, table start {start}",
            v.name
        );
    }
}
