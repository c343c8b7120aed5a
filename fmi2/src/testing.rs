//! Checks every FMU crate runs on its own table (one copy, not one per FMU).

pub mod alloc;

use crate::model::{Model, VarType};

/// The checked-in golden XML at `path` is what the code generates.
pub fn assert_golden_model_description<M: Model>(path: &str) {
    let golden =
        std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path} is checked in: {e}"));
    assert!(
        golden == crate::model_description::<M>(),
        "{path} differs from the code: run `cargo run --release -p build-fmu -- --bless`"
    );
}

/// The table describes a valid FMI 2.0 interface; the GUID is stable and in the XML.
pub fn assert_table_valid<M: Model>() {
    assert_eq!(crate::table::problems::<M>(), Vec::<String>::new());
    let guid = crate::guid::<M>();
    assert_eq!(guid, crate::guid::<M>());
    assert!(crate::model_description::<M>().contains(&format!("guid=\"{guid}\"")));
}

/// Every table start equals the model's own default from `Model::new` (the
/// numbers live in the table and in the model's core).
pub fn assert_starts_are_model_defaults<M: Model>() {
    let mut model = M::new();
    for v in M::INFO.variables {
        let Some(start) = v.start else { continue };
        let value = match v.var_type {
            VarType::Real => model.get_real(v.value_reference).unwrap(),
            VarType::Integer => model.get_integer(v.value_reference).unwrap() as f64,
        };
        assert_eq!(
            value, start,
            "{}: model default {value}, table start {start}",
            v.name
        );
    }
}
