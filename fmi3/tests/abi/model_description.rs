//! The symbols the packager reads.

use super::*;

#[test]
fn the_packager_symbols_describe_the_model() {
    // SAFETY: a NUL-terminated string owned by the library, or null.
    let xml = unsafe { CStr::from_ptr(heli_fmi3_model_description()) }
        .to_str()
        .unwrap();
    assert!(xml.contains(&format!("instantiationToken=\"{}\"", guid::<Toy>())));
    assert!(xml.contains(&format!("valueReference=\"{TIME_VALUE_REFERENCE}\"")));
    assert_eq!(xml, fmi3::model_description::<Toy>());
    assert!(!heli_fmi3_terminals_and_icons().is_null());
}
