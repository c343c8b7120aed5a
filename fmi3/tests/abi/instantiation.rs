//! Instantiation: the token and interface checks, the start values and the
//! independent variable.

use super::*;

#[test]
fn instantiation_checks_the_token_and_the_interface() {
    let (c, log) = Fmu::try_new("toy", c"not-the-token", false);
    assert!(c.is_null());
    assert!(
        log.last_error()
            .contains("wrong instantiationToken not-the-token"),
        "{:?}",
        log.errors()
    );
    let (c, log) = Fmu::try_new("", &token(), false);
    assert!(c.is_null());
    assert!(log.last_error().contains("instanceName is empty"));
    let (c, log) = Fmu::try_new("toy", &token(), true);
    assert!(c.is_null());
    assert!(log.last_error().contains("eventModeUsed is true"));
    let log = Log::default();
    // SAFETY: valid strings and a live log environment.
    let c = unsafe {
        fmi3InstantiateScheduledExecution(
            c"toy".as_ptr(),
            token().as_ptr(),
            ptr::null(),
            false,
            false,
            &log as *const Log as *mut c_void,
            Some(record),
            None,
            None,
            None,
        )
    };
    assert!(c.is_null());
    assert!(log.last_error().contains("not supported"));
    // SAFETY: the version string is static.
    assert_eq!(unsafe { CStr::from_ptr(fmi3GetVersion()) }, c"3.0");
}

#[test]
fn starts_are_the_models_and_time_is_the_independent_variable() {
    let f = Fmu::stepping();
    assert_eq!(f.get(toy::K), (OK, Toy::new().get_real(toy::K).unwrap()));
    assert_eq!(f.set(toy::U, 1.0), OK);
    let (s, last) = f.step(0.0, 0.5);
    assert_eq!((s, last), (OK, 0.5));
    assert_eq!(f.get(TIME_VALUE_REFERENCE), (OK, 0.5));
}
