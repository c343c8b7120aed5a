//! The state machine: forwarding to the instance, forbidden calls, null
//! pointers and wrong counts, model errors and panics.

use super::*;

#[test]
fn the_abi_forwards_to_the_instance_bit_for_bit() {
    // The same steps through fmi3 and on the model itself.
    let f = Fmu::stepping();
    let mut m = Toy::new();
    m.exit_initialization(0.0).unwrap();
    for i in 0..20 {
        let (t, u) = (i as f64 * 0.1, (i as f64).sin());
        assert_eq!(f.set(toy::U, u), OK);
        m.set_real(toy::U, u).unwrap();
        assert_eq!(f.step(t, 0.1).0, OK);
        m.do_step(t, 0.1).unwrap();
        for vr in [toy::X, toy::V, toy::A] {
            assert_eq!(f.get(vr).1.to_bits(), m.get_real(vr).unwrap().to_bits());
        }
    }
}

#[test]
fn forbidden_calls_fail_log_and_keep_the_state() {
    let f = Fmu::new();
    assert_eq!(f.step(0.0, 0.1).0, ERR, "no step before initialization");
    assert!(f.log.last_error().contains("fmi3DoStep"));
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(
            fmi3EnterEventMode(f.c),
            ERR,
            "Co-Simulation has no event mode"
        );
        assert_eq!(
            fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0),
            OK
        );
    }
    assert_eq!(
        f.set(toy::K, 5.0),
        OK,
        "a fixed parameter during initialization"
    );
    // SAFETY: a live instance.
    unsafe { assert_eq!(fmi3ExitInitializationMode(f.c), OK) };
    assert_eq!(f.set(toy::K, 6.0), ERR, "but not after");
    assert!(f.log.last_error().contains("fixed"));
    assert_eq!(f.get(toy::K), (OK, 5.0));
    assert_eq!(f.step(0.0, 0.1).0, OK, "the instance goes on");
}

#[test]
fn null_pointers_and_wrong_counts_are_errors() {
    let f = Fmu::stepping();
    let vr = toy::X;
    let mut v = [0.0; 2];
    // SAFETY: the pointers are null or live locals of the counts given.
    unsafe {
        assert_eq!(
            fmi3GetFloat64(ptr::null_mut(), &vr, 1, v.as_mut_ptr(), 1),
            ERR
        );
        assert_eq!(fmi3GetFloat64(f.c, &vr, 1, v.as_mut_ptr(), 2), ERR);
        assert!(f
            .log
            .last_error()
            .contains("nValues is 2 but nValueReferences is 1"));
        assert_eq!(fmi3GetFloat64(f.c, &vr, 1, ptr::null_mut(), 1), ERR);
        assert!(f
            .log
            .last_error()
            .contains("argument values is a null pointer"));
        assert_eq!(fmi3GetFloat64(f.c, ptr::null(), 1, v.as_mut_ptr(), 1), ERR);
        assert!(f
            .log
            .last_error()
            .contains("argument valueReferences is a null pointer"));
        let (mut e, mut t, mut r) = (false, false, false);
        let s = fmi3DoStep(
            f.c,
            0.0,
            0.1,
            false,
            &mut e,
            &mut t,
            &mut r,
            ptr::null_mut(),
        );
        assert_eq!(s, ERR);
        assert!(f.log.last_error().contains("lastSuccessfulTime"));
        // A type no variable has: fine for none, an error for one.
        let mut b = [false];
        assert_eq!(fmi3GetBoolean(f.c, &vr, 0, b.as_mut_ptr(), 0), OK);
        assert_eq!(fmi3GetBoolean(f.c, &vr, 1, b.as_mut_ptr(), 1), ERR);
        assert_eq!(fmi3EnterConfigurationMode(f.c), ERR);
        assert!(f.log.last_error().contains("not supported"));
    }
}

#[test]
fn model_errors_and_panics_become_fmi3_error() {
    let f = Fmu::stepping();
    assert_eq!(f.set(toy::U, FAIL_INPUT), OK);
    assert_eq!(f.step(0.0, 0.1).0, ERR);
    let f = Fmu::stepping();
    assert_eq!(f.set(toy::U, PANIC_INPUT), OK);
    assert_eq!(
        f.step(0.0, 0.1).0,
        ERR,
        "a panic does not unwind into the master"
    );
    assert!(f.log.last_error().contains("internal error"));
    assert_eq!(
        f.set(toy::U, 0.0),
        ERR,
        "the instance is in the Error state"
    );
}
