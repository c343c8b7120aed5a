//! The state machine: every function in every state, null pointers, value
//! references, settability, do_step, capabilities, panics.

use super::*;

type Call = (&'static str, fn(fmi2Component) -> fmi2Status);

fn calls() -> Vec<Call> {
    // SAFETY (all closures): `c` is a live instance; out-pointers point to
    // locals of the right type.
    vec![
        ("fmi2SetupExperiment", |c| unsafe {
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
        }),
        ("fmi2EnterInitializationMode", |c| unsafe {
            fmi2EnterInitializationMode(c)
        }),
        ("fmi2ExitInitializationMode", |c| unsafe {
            fmi2ExitInitializationMode(c)
        }),
        ("fmi2Terminate", |c| unsafe { fmi2Terminate(c) }),
        ("fmi2DoStep", |c| unsafe { fmi2DoStep(c, 0.0, 0.1, 1) }),
        ("fmi2CancelStep", |c| unsafe { fmi2CancelStep(c) }),
        ("fmi2GetReal", |c| {
            let (vr, mut v) = (X, 0.0);
            unsafe { fmi2GetReal(c, &vr, 1, &mut v) }
        }),
        ("fmi2SetReal", |c| {
            let (vr, v) = (U, 1.0);
            unsafe { fmi2SetReal(c, &vr, 1, &v) }
        }),
        ("fmi2GetRealStatus", |c| {
            let mut v = 0.0;
            unsafe { fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut v) }
        }),
        ("fmi2EnterEventMode", |c| unsafe { fmi2EnterEventMode(c) }),
        ("fmi2NewDiscreteStates", |c| {
            let mut e = fmi2EventInfo::default();
            unsafe { fmi2NewDiscreteStates(c, &mut e) }
        }),
        ("fmi2EnterContinuousTimeMode", |c| unsafe {
            fmi2EnterContinuousTimeMode(c)
        }),
        ("fmi2SetTime", |c| unsafe { fmi2SetTime(c, 0.0) }),
        ("fmi2SetContinuousStates", |c| {
            let x = [1.0, 0.0];
            unsafe { fmi2SetContinuousStates(c, x.as_ptr(), 2) }
        }),
        ("fmi2GetDerivatives", |c| {
            let mut x = [0.0; 2];
            unsafe { fmi2GetDerivatives(c, x.as_mut_ptr(), 2) }
        }),
        ("fmi2CompletedIntegratorStep", |c| {
            let (mut a, mut b) = (0, 0);
            unsafe { fmi2CompletedIntegratorStep(c, 1, &mut a, &mut b) }
        }),
    ]
}

#[test]
fn forbidden_calls_fail_log_and_keep_the_state() {
    use State::*;
    let table: &[(fmi2Type, State, &[&str])] = &[
        (
            CS,
            Instantiated,
            &[
                "fmi2ExitInitializationMode",
                "fmi2Terminate",
                "fmi2DoStep",
                "fmi2GetReal",
                "fmi2GetRealStatus",
                "fmi2EnterEventMode",
            ],
        ),
        (
            CS,
            InitializationMode,
            &[
                "fmi2SetupExperiment",
                "fmi2EnterInitializationMode",
                "fmi2DoStep",
                "fmi2Terminate",
                "fmi2GetRealStatus",
            ],
        ),
        (
            CS,
            StepComplete,
            &[
                "fmi2SetupExperiment",
                "fmi2EnterInitializationMode",
                "fmi2ExitInitializationMode",
                "fmi2CancelStep",
                "fmi2EnterEventMode",
                "fmi2NewDiscreteStates",
                "fmi2SetTime",
                "fmi2GetDerivatives",
            ],
        ),
        (
            CS,
            Terminated,
            &[
                "fmi2DoStep",
                "fmi2SetReal",
                "fmi2Terminate",
                "fmi2EnterInitializationMode",
            ],
        ),
        (
            CS,
            Error,
            &[
                "fmi2DoStep",
                "fmi2SetReal",
                "fmi2Terminate",
                "fmi2ExitInitializationMode",
                "fmi2GetRealStatus",
            ],
        ),
        (
            ME,
            Instantiated,
            &[
                "fmi2EnterEventMode",
                "fmi2SetTime",
                "fmi2GetDerivatives",
                "fmi2DoStep",
            ],
        ),
        (
            ME,
            InitializationMode,
            &[
                "fmi2NewDiscreteStates",
                "fmi2EnterContinuousTimeMode",
                "fmi2SetContinuousStates",
                "fmi2CompletedIntegratorStep",
            ],
        ),
        (
            ME,
            EventMode,
            &[
                "fmi2DoStep",
                "fmi2SetContinuousStates",
                "fmi2CompletedIntegratorStep",
                "fmi2ExitInitializationMode",
                "fmi2GetRealStatus",
            ],
        ),
        (
            ME,
            ContinuousTimeMode,
            &[
                "fmi2NewDiscreteStates",
                "fmi2EnterContinuousTimeMode",
                "fmi2DoStep",
                "fmi2SetupExperiment",
            ],
        ),
        (
            ME,
            Terminated,
            &[
                "fmi2SetTime",
                "fmi2EnterEventMode",
                "fmi2SetContinuousStates",
            ],
        ),
    ];
    let all = calls();
    for &(ty, state, forbidden) in table {
        let f = in_state(ty, state);
        for name in forbidden {
            let call = all
                .iter()
                .find(|c| c.0 == *name)
                .unwrap_or_else(|| panic!("{name}"));
            f.log.clear();
            assert_eq!((call.1)(f.c), ERR, "{name} in {state}");
            let e = f.log.errors();
            assert_eq!(e.len(), 1, "{name} in {state}: {e:?}");
            assert!(
                e[0].contains(name) && e[0].contains(&state.to_string()),
                "{e:?}"
            );
            assert_eq!(f.state(), state, "{name} changed the state");
        }
    }
    // Each state still allows its legal calls afterwards.
    let f = in_state(CS, StepComplete);
    let _ = (all[5].1)(f.c);
    assert_eq!(f.step(0.0, 0.1), OK);
}

#[test]
fn null_pointers() {
    let f = Fmu::ready(CS);
    let vr = [X, V];
    let mut v = [0.0; 2];
    // SAFETY: null pointers are what is tested; everything else is valid.
    unsafe {
        assert_eq!(
            fmi2GetReal(ptr::null_mut(), vr.as_ptr(), 2, v.as_mut_ptr()),
            ERR
        );
        assert_eq!(fmi2Terminate(ptr::null_mut()), ERR);
        fmi2FreeInstance(ptr::null_mut());
        assert_eq!(fmi2DoStep(ptr::null_mut(), 0.0, 0.1, 1), ERR);
        let c = f.c;
        let cases: [(&str, &dyn Fn() -> fmi2Status); 10] = [
            ("vr", &|| {
                fmi2GetReal(c, ptr::null(), 2, [0.0; 2].as_mut_ptr())
            }),
            ("value", &|| {
                fmi2GetReal(c, [X, V].as_ptr(), 2, ptr::null_mut())
            }),
            ("vr", &|| fmi2SetReal(c, ptr::null(), 1, [0.0].as_ptr())),
            ("value", &|| fmi2SetReal(c, [U].as_ptr(), 1, ptr::null())),
            ("value", &|| {
                fmi2GetInteger(c, [EVENTS].as_ptr(), 1, ptr::null_mut())
            }),
            ("FMUstate", &|| fmi2GetFMUstate(c, ptr::null_mut())),
            ("FMUstate", &|| fmi2SetFMUstate(c, ptr::null_mut())),
            ("FMUstate", &|| fmi2FreeFMUstate(c, ptr::null_mut())),
            ("value", &|| {
                fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, ptr::null_mut())
            }),
            ("serializedState", &|| {
                fmi2DeSerializeFMUstate(c, ptr::null(), 10, &mut ptr::null_mut())
            }),
        ];
        for (what, call) in cases {
            f.log.clear();
            assert_eq!(call(), ERR);
            let e = f.log.errors();
            assert!(e.len() == 1 && e[0].contains(what), "{e:?}");
        }
        // nvr = 0 with null arrays is fine.
        assert_eq!(fmi2GetReal(f.c, ptr::null(), 0, ptr::null_mut()), OK);
        assert_eq!(fmi2SetReal(f.c, ptr::null(), 0, ptr::null()), OK);
        assert_eq!(fmi2GetBoolean(f.c, ptr::null(), 0, ptr::null_mut()), OK);
        assert_eq!(fmi2SetString(f.c, ptr::null(), 0, ptr::null()), OK);
        // Freeing a null state is a no-op.
        let mut s: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), OK);
    }
    assert_eq!(f.state(), State::StepComplete);
    assert_eq!(f.step(0.0, 0.1), OK);
    let me = Fmu::ready(ME);
    // SAFETY: null eventInfo is what is tested.
    unsafe {
        assert_eq!(fmi2NewDiscreteStates(me.c, ptr::null_mut()), ERR);
        assert_eq!(fmi2GetDerivatives(me.c, ptr::null_mut(), 2), ERR);
    }
}

#[test]
fn unknown_vr_and_wrong_type() {
    let f = Fmu::ready(CS);
    assert_eq!(f.try_get(42), ERR);
    assert!(f.log.last_error().contains("unknown value reference 42"));
    assert_eq!(f.try_get(EVENTS), ERR);
    assert!(f.log.last_error().contains("'events'"));
    let mut n = -1;
    // SAFETY: one element each.
    unsafe {
        assert_eq!(fmi2GetInteger(f.c, &EVENTS, 1, &mut n), OK);
        assert_eq!(n, 0);
        assert_eq!(fmi2GetInteger(f.c, &X, 1, &mut n), ERR);
        let mut b = 0;
        assert_eq!(fmi2GetBoolean(f.c, &X, 1, &mut b), ERR);
        assert_eq!(fmi2GetBoolean(f.c, &77, 1, &mut b), ERR);
        assert!(f.log.last_error().contains("77"));
        let s: fmi2String = c"x".as_ptr();
        assert_eq!(fmi2SetString(f.c, &U, 1, &s), ERR);
    }
    assert_eq!(f.set(&[U, 42], &[1.0, 2.0]), ERR);
    assert_eq!(f.get(U), 0.0, "a rejected array changed an element");
    assert_eq!(f.state(), State::StepComplete);
}

#[test]
fn non_finite_input_is_rejected_and_nothing_changes() {
    let f = Fmu::ready(CS);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(f.set(&[U, C], &[2.0, bad]), ERR);
        assert!(f.log.last_error().contains("'c'"), "{}", f.log.last_error());
        assert_eq!(f.get(U), 0.0);
        assert_eq!(f.get(C), 0.5);
    }
    assert_eq!(f.set(&[U, C], &[2.0, 0.7]), OK);
    assert_eq!((f.get(U), f.get(C)), (2.0, 0.7));
    // Outside [min, max].
    assert_eq!(f.set(&[C], &[-1.0]), ERR);
    assert!(f.log.last_error().contains("outside"));
    // Model::check_real: m <= 0.
    let g = Fmu::new(CS);
    assert_eq!(g.set(&[K, M], &[2.0, 0.0]), ERR);
    assert!(g.log.last_error().contains("must be > 0"));
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2EnterInitializationMode(g.c), OK) };
    assert_eq!(g.get(K), 4.0);
    assert_eq!(g.get(M), 80.442);
}

#[test]
fn settability_per_state() {
    let f = Fmu::new(CS);
    // Instantiated: parameters and inputs, not outputs with calculated initial.
    assert_eq!(f.set(&[K, C, U, M, X], &[3.0, 0.1, 0.2, 2.0, 0.5]), OK);
    assert_eq!(f.set(&[A], &[1.0]), ERR);
    assert!(f.log.last_error().contains("is a calculated output"));
    let f = Fmu::ready(CS);
    assert_eq!(f.set(&[K], &[5.0]), ERR);
    assert!(
        f.log
            .last_error()
            .contains("is fixed and cannot be set after initialization"),
        "{}",
        f.log.last_error()
    );
    assert_eq!(f.set(&[X], &[5.0]), ERR);
    assert_eq!(f.set(&[C, U], &[1.0, 1.0]), OK);
    // ME continuous-time mode: tunable parameters only in event mode.
    let me = in_state(ME, State::ContinuousTimeMode);
    assert_eq!(me.set(&[U], &[1.0]), OK);
    assert_eq!(me.set(&[C], &[1.0]), ERR);
    assert!(me.log.last_error().contains("EventMode"));
}

#[test]
fn exit_initialization_error_keeps_initialization_mode() {
    let f = Fmu::new(CS);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(f.set(&[K], &[-1.0]), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), ERR);
        assert!(
            f.log.last_error().contains("invalid value -1 for k"),
            "{}",
            f.log.last_error()
        );
        assert_eq!(f.state(), State::InitializationMode);
        assert_eq!(f.set(&[K], &[2.0]), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    assert_eq!(f.state(), State::StepComplete);
}

#[test]
fn do_step_checks() {
    let f = Fmu::ready(CS);
    assert_eq!(f.step(0.5, 0.1), ERR);
    assert!(
        f.log
            .last_error()
            .contains("currentCommunicationPoint 0.5 does not match the FMU time 0"),
        "{}",
        f.log.last_error()
    );
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(f.step(0.0, h), ERR);
    }
    assert_eq!(f.state(), State::StepComplete);
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(f.step(0.1 + 1e-12, 0.1), OK);
    let mut t = 0.0;
    // SAFETY: one out value.
    unsafe {
        assert_eq!(
            fmi2GetRealStatus(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t),
            OK
        )
    };
    assert!((t - 0.2).abs() < 1e-9);
    let mut s = OK;
    // SAFETY: one out value.
    unsafe {
        assert_eq!(
            fmi2GetStatus(f.c, fmi2StatusKind_fmi2DoStepStatus, &mut s),
            fmi2Status_fmi2Discard
        )
    };

    // Stop time.
    let g = Fmu::new(CS);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(g.c, 0, 0.0, 0.0, 1, 1.0), OK);
        assert_eq!(fmi2EnterInitializationMode(g.c), OK);
        assert_eq!(fmi2ExitInitializationMode(g.c), OK);
    }
    assert_eq!(g.step(0.0, 0.5), OK);
    assert_eq!(g.step(0.5, 0.6), ERR);
    assert!(g.log.last_error().contains("stop time"));
    assert_eq!(g.step(0.5, 0.5), OK);

    // A model error puts the instance into Error; reset recovers.
    assert_eq!(f.set(&[U], &[FAIL_INPUT]), OK);
    assert_eq!(f.step(t, 0.1), ERR);
    assert!(f.log.last_error().contains("refuses"));
    assert_eq!(f.state(), State::Error);
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(f.c), OK) };
    assert_eq!(f.state(), State::Instantiated);
}

#[test]
fn unsupported_capabilities() {
    let f = Fmu::ready(CS);
    let vr = [X];
    let order = [1];
    let mut v = [0.0];
    // SAFETY: arrays of one element.
    unsafe {
        assert_eq!(
            fmi2SetRealInputDerivatives(f.c, vr.as_ptr(), 1, order.as_ptr(), v.as_ptr()),
            ERR
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(f.c, vr.as_ptr(), 1, order.as_ptr(), v.as_mut_ptr()),
            ERR
        );
        assert_eq!(
            fmi2GetDirectionalDerivative(
                f.c,
                vr.as_ptr(),
                1,
                vr.as_ptr(),
                1,
                v.as_ptr(),
                v.as_mut_ptr()
            ),
            ERR
        );
        assert!(f.log.last_error().contains("providesDirectionalDerivative"));
        let mut b = 1;
        assert_eq!(
            fmi2GetBooleanStatus(f.c, fmi2StatusKind_fmi2Terminated, &mut b),
            OK
        );
        assert_eq!(b, 0);
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str(), Ok("2.0"));
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str(),
            Ok("default")
        );
    }
    assert_eq!(f.state(), State::StepComplete);
}

#[test]
fn panicking_model_returns_error_not_unwinding() {
    let f = Fmu::ready(CS);
    assert_eq!(f.set(&[U], &[PANIC_INPUT]), OK);
    assert_eq!(f.step(0.0, 0.1), ERR);
    let e = f.log.last_error();
    assert!(
        e.contains("internal error") && e.contains("magic input 666 (100%% intended)"),
        "{e}"
    );
    assert_eq!(f.state(), State::Error);
    // Outputs are still readable in Error; reset makes it usable again.
    assert_eq!(f.get(X), 1.0);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2Reset(f.c), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    assert_eq!(f.step(0.0, 0.1), OK);
}
