//! Bad input: instantiate arguments, null components and pointers, unknown
//! references and wrong counts, step arguments, non-finite inputs, invalid
//! parameters, a failed step.

use std::ffi::CString;
use std::sync::Arc;

use fmi_master::fns2::FMI2_FUNCTIONS;
use fmi_master::fns3::FMI3_FUNCTIONS;
use fmi_master::recorder::{Callbacks, Recorder};

use super::{last_error, NO_INSTANCE};
use crate::support::abi::calls::null_component_calls;
use crate::support::abi::*;

/// `status` is fmi2Error with exactly one logged error containing `what`.
#[track_caller]
fn rejected(inst: &RawInstance<'_>, status: Status, what: &str) {
    let errors = inst.log.errors();
    assert_eq!(status, ERROR, "{what}: {:?}", inst.log.all());
    assert_eq!(errors.len(), 1, "{what}: {errors:?}");
    assert!(errors[0].contains(what), "expected '{what}' in {errors:?}");
    inst.log.clear();
}

#[test]
fn instantiate_rejects_bad_arguments_and_logs() {
    for (id, fmu) in fmus() {
        let guid = fmu.guid.clone();
        let name = CString::new("a").unwrap();
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        let empty = CString::new("").unwrap();
        let token = pick(&fmu, "fmuGUID", "instantiationToken");
        let wrong_token = pick(&fmu, "wrong GUID", "wrong instantiationToken");
        let mut cases: Vec<(Option<&std::ffi::CStr>, Ty, Option<&std::ffi::CStr>, String)> = vec![
            (
                None,
                CS,
                Some(&guid),
                "instanceName is a null pointer".into(),
            ),
            (
                Some(&empty),
                CS,
                Some(&guid),
                "instanceName is empty".into(),
            ),
            (Some(&name), CS, None, format!("{token} is a null pointer")),
            (Some(&name), CS, Some(&wrong), wrong_token.into()),
        ];
        // FMI 3.0 has one instantiate function per interface, no type.
        if fmu.version_of_abi() == Version::Fmi2 {
            cases.push((Some(&name), 2, Some(&guid), "fmuType 2".into()));
            cases.push((
                Some(&name),
                u32::MAX as Ty,
                Some(&guid),
                "fmuType 4294967295".into(),
            ));
        }
        for (n, ty, g, expect) in cases {
            let rec = Arc::new(Recorder::default());
            assert!(
                fmu.instantiate_with(n, ty, g, Callbacks::Recording, false, &rec)
                    .is_none(),
                "{id}: {expect}"
            );
            let e = rec.errors();
            assert_eq!(e.len(), 1, "{id}: {e:?}");
            assert!(e[0].contains(&expect), "{id}: {e:?}");
        }
        // The other model's GUID.
        let version = fmu.version_of_abi();
        let other = if id == "heli_plant" {
            controller(version)
        } else {
            plant(version)
        };
        let rec = Arc::new(Recorder::default());
        assert!(fmu
            .instantiate_with(
                Some(&name),
                CS,
                Some(&other.guid),
                Callbacks::Recording,
                false,
                &rec
            )
            .is_none());
        assert!(rec.errors()[0].contains(wrong_token));
        // No callbacks or no logger: nobody to tell, just NULL.
        for cb in [Callbacks::NullStruct, Callbacks::NullLogger] {
            let rec = Arc::new(Recorder::default());
            assert!(fmu
                .instantiate_with(Some(&name), CS, Some(&guid), cb, false, &rec)
                .is_none());
        }
    }
}

#[test]
fn a_null_component_is_an_error_everywhere() {
    for (id, fmu) in fmus() {
        let calls = null_component_calls(&fmu);
        let functions = pick(&fmu, "fmi2", "fmi3");
        let all = FMI2_FUNCTIONS.iter().chain(FMI3_FUNCTIONS);
        let taking_an_instance = all
            .filter(|f| f.starts_with(functions) && !NO_INSTANCE.contains(f))
            .count();
        assert_eq!(calls.len(), taking_an_instance, "{id}");
        for (name, status) in calls {
            assert_eq!(status, ERROR, "{id}: {name}(NULL, ...)");
        }
    }
}

#[test]
fn null_pointers_in_every_pointer_argument() {
    for (id, fmu) in fmus() {
        let cs = in_state(&fmu, id, CS, St::StepComplete);
        let vr = [fmu.vrs("output")[0]];
        let input = [fmu.vrs("input")[0]];
        let mut x = [0.0];
        let mut i = [0];
        let n = |inst: &RawInstance<'_>, s, arg: &str| rejected(inst, s, arg);
        let null_vr = pick(
            &fmu,
            "argument vr is a null pointer",
            "argument valueReferences is a null pointer",
        );
        let null_value = pick(
            &fmu,
            "argument value is a null pointer",
            "argument values is a null pointer",
        );
        n(&cs, cs.get_real_raw(None, 1, Some(&mut x)), null_vr);
        n(&cs, cs.get_real_raw(Some(&vr), 1, None), null_value);
        n(&cs, cs.set_real_raw(None, 1, Some(&[0.0])), null_vr);
        n(&cs, cs.set_real_raw(Some(&input), 1, None), null_value);
        n(&cs, cs.get_integer_raw(None, 1, Some(&mut i)), null_vr);
        n(&cs, cs.get_integer_raw(Some(&[50]), 1, None), null_value);
        n(&cs, cs.set_integer_raw(None, 1, Some(&[0])), null_vr);
        n(&cs, cs.set_integer_raw(Some(&[50]), 1, None), null_value);
        n(&cs, cs.get_boolean_raw(None, 1, Some(&mut i)), null_vr);
        n(&cs, cs.get_boolean_raw(Some(&vr), 1, None), null_value);
        n(&cs, cs.set_boolean_raw(None, 1, Some(&[0])), null_vr);
        n(&cs, cs.set_boolean_raw(Some(&vr), 1, None), null_value);
        n(
            &cs,
            cs.get_string_raw(None, 1, Some(&mut [std::ptr::null()])),
            null_vr,
        );
        n(&cs, cs.get_string_raw(Some(&vr), 1, None), null_value);
        n(&cs, cs.set_string_raw(None, 1, Some(&[c""])), null_vr);
        n(&cs, cs.set_string_raw(Some(&vr), 1, None), null_value);
        n(&cs, cs.set_debug_logging_null(1), "categories");
        n(
            &cs,
            cs.set_debug_logging(true, Some(&[None])),
            "categories[i]",
        );
        n(&cs, cs.get_fmu_state(None), "FMUstate");
        n(&cs, cs.set_fmu_state(None), "FMUstate");
        n(&cs, cs.free_fmu_state(None), "FMUstate");
        n(
            &cs,
            cs.serialized_fmu_state_size(None, Some(&mut 0)),
            "FMUstate",
        );
        let mut s = RawState::null();
        assert_eq!(cs.get_fmu_state(Some(&mut s)), OK);
        n(&cs, cs.serialized_fmu_state_size(Some(&s), None), "size");
        n(
            &cs,
            cs.serialize_fmu_state(None, Some(&mut [0; 8]), 8),
            "FMUstate",
        );
        let bytes = cs.serialized_state().unwrap();
        let mut buf = vec![0u8; bytes.len()];
        n(
            &cs,
            cs.serialize_fmu_state(Some(&s), None, bytes.len()),
            "serializedState",
        );
        assert_eq!(
            cs.serialize_fmu_state(Some(&s), Some(&mut buf), bytes.len()),
            OK
        );
        n(
            &cs,
            cs.de_serialize_fmu_state(None, 64, Some(&mut RawState::null())),
            "serializedState",
        );
        n(
            &cs,
            cs.de_serialize_fmu_state(Some(&buf), buf.len(), None),
            "FMUstate",
        );
        assert_eq!(cs.free_fmu_state(Some(&mut s)), OK);
        assert!(s.is_null(), "fmi2FreeFMUstate clears the handle");
        // fmi2FreeFMUstate of a null handle is a no-op.
        assert_eq!(cs.free_fmu_state(Some(&mut RawState::null())), OK);
        if fmu.version_of_abi() == Version::Fmi2 {
            n(&cs, cs.get_status(0, None), "value");
            n(&cs, cs.get_real_status(2, None), "value");
            n(&cs, cs.get_integer_status(0, None), "value");
            n(&cs, cs.get_boolean_status(3, None), "value");
            n(&cs, cs.get_string_status(1, None), "value");
            n(
                &cs,
                cs.set_real_input_derivatives(None, 1, None, None),
                null_vr,
            );
        } else {
            n(
                &cs,
                cs.do_step3_null_outputs(1e-3, 1e-3),
                "argument eventHandlingNeeded/terminateSimulation/earlyReturn/lastSuccessfulTime",
            );
        }
        // A null array in a non-empty directional or output/input derivative
        // request is an error naming it (whether the FMU supports it or not).
        let e = cs.get_directional_derivative(None, 1, None, 1, None, None);
        let unknowns = pick(&fmu, "vUnknown_ref", "unknowns");
        n(&cs, e, &format!("argument {unknowns} is a null pointer"));
        n(
            &cs,
            cs.get_real_output_derivatives(None, 1, None, None),
            null_vr,
        );
        assert_eq!(probe(&cs), St::StepComplete, "{id}");

        let me = in_state(&fmu, id, ME, St::ContinuousTimeMode);
        let nx = fmu.n_states;
        let states = pick(&fmu, "x", "continuousStates");
        n(
            &me,
            me.set_continuous_states(None, nx),
            &format!("argument {states} is a null pointer"),
        );
        n(
            &me,
            me.get_continuous_states(None, nx),
            "argument array is a null pointer",
        );
        n(
            &me,
            me.get_derivatives(None, nx),
            "argument array is a null pointer",
        );
        n(&me, me.get_nominals_of_continuous_states(None, nx), "array");
        n(
            &me,
            me.completed_integrator_step(None, Some(&mut 0)),
            "enterEventMode",
        );
        n(
            &me,
            me.completed_integrator_step(Some(&mut 0), None),
            "terminateSimulation",
        );
        assert_eq!(me.enter_event_mode(), OK);
        let info = pick(&fmu, "fmi2eventInfo", "an event flag");
        n(&me, me.new_discrete_states(None), info);
        assert_eq!(probe(&me), St::EventMode, "{id}");
        // Zero counts need no arrays at all.
        assert_eq!(me.get_real_raw(None, 0, None), OK);
        assert_eq!(me.set_real_raw(None, 0, None), OK);
        assert_eq!(me.get_integer_raw(None, 0, None), OK);
        assert_eq!(me.set_integer_raw(None, 0, None), OK);
        assert_eq!(me.get_boolean_raw(None, 0, None), OK);
        assert_eq!(me.set_boolean_raw(None, 0, None), OK);
        assert_eq!(me.get_string_raw(None, 0, None), OK);
        assert_eq!(me.set_string_raw(None, 0, None), OK);
        assert_eq!(me.get_event_indicators(None, 0), OK);
        assert!(me.log.is_empty(), "{id}: {:?}", me.log.all());
    }
}

#[test]
fn unknown_value_references_and_wrong_counts() {
    for (id, fmu) in fmus() {
        let inst = in_state(&fmu, id, CS, St::StepComplete);
        let known: Vec<u32> = fmu.variables.iter().map(|v| v.vr).collect();
        let unknown: Vec<u32> = [44, 99, 199, 999, 4096, u32::MAX]
            .into_iter()
            .filter(|v| !known.contains(v))
            .collect();
        for vr in unknown {
            rejected(
                &inst,
                inst.get_real(&[vr], &mut [0.0]),
                "unknown value reference",
            );
            rejected(
                &inst,
                inst.set_real(&[vr], &[0.0]),
                "unknown value reference",
            );
            rejected(
                &inst,
                inst.get_integer_raw(Some(&[vr]), 1, Some(&mut [0])),
                "unknown value reference",
            );
            rejected(
                &inst,
                inst.set_integer(&[vr], &[0]),
                "unknown value reference",
            );
            rejected(
                &inst,
                inst.get_boolean_raw(Some(&[vr]), 1, Some(&mut [0])),
                "unknown value reference",
            );
            rejected(
                &inst,
                inst.set_string_raw(Some(&[vr]), 1, Some(&[c"x"])),
                "unknown value reference",
            );
        }
        // A Real read as Integer and the reverse.
        let out = fmu.vrs("output")[0];
        rejected(
            &inst,
            inst.get_integer_raw(Some(&[out]), 1, Some(&mut [0])),
            "is a Real variable",
        );
        rejected(
            &inst,
            inst.get_boolean_raw(Some(&[out]), 1, Some(&mut [0])),
            "is a Real variable",
        );
        // One bad vr among good ones: a set changes nothing.
        let input = fmu.vrs("input")[0];
        let before = inst.real(input).unwrap();
        rejected(
            &inst,
            inst.set_real(&[input, 4096], &[before + 1.0, 0.0]),
            "unknown value reference",
        );
        assert_eq!(
            inst.real(input).unwrap().to_bits(),
            before.to_bits(),
            "{id}"
        );
        // nvr = 0 is a valid empty request.
        assert_eq!(inst.get_real(&[], &mut []), OK);
        assert_eq!(inst.set_real(&[], &[]), OK);
        // ME arrays of the wrong length.
        let me = in_state(&fmu, id, ME, St::ContinuousTimeMode);
        let nx = fmu.n_states;
        let mut x = vec![0.0; nx + 1];
        rejected(&me, me.get_continuous_states(Some(&mut x), nx + 1), "nx is");
        rejected(&me, me.get_derivatives(Some(&mut x), nx - 1), "nx is");
        rejected(&me, me.set_continuous_states(Some(&x), 0), "nx is");
        rejected(&me, me.get_event_indicators(Some(&mut x), 1), "ni is");
        assert_eq!(probe(&me), St::ContinuousTimeMode);
    }
}

#[test]
fn do_step_arguments() {
    for (id, fmu) in fmus() {
        let inst = in_state(&fmu, id, CS, St::StepComplete);
        for h in [0.0, -1e-3, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            rejected(&inst, inst.do_step(0.0, h), "communicationStepSize");
        }
        for t in [1e-3, -1e-3, 1.0, f64::NAN, f64::INFINITY] {
            rejected(&inst, inst.do_step(t, 1e-3), "currentCommunicationPoint");
        }
        assert_eq!(
            inst.do_step(0.0, 1e-3),
            OK,
            "{id}: usable after the rejections"
        );
        rejected(
            &inst,
            inst.do_step(0.0, 1e-3),
            "does not match the FMU time",
        );
        assert_eq!(inst.do_step(1e-3, 1e-3), OK);
        // Past the stop time.
        let s = fmu.instantiate("stop", CS);
        assert_eq!(s.setup_experiment(None, 0.0, Some(0.01)), OK);
        assert_eq!(s.enter_initialization_mode(), OK);
        assert_eq!(s.exit_initialization_mode(), OK);
        rejected(&s, s.do_step(0.0, 0.02), "past the stop time");
        assert_eq!(s.do_step(0.0, 0.01), OK);
        // An experiment with nonsense: refused by fmi2SetupExperiment, or
        // by fmi3EnterInitializationMode, which takes the experiment.
        let e = fmu.instantiate("setup", CS);
        let experiment = |tol, start, stop| match e.setup_experiment(tol, start, stop) {
            OK if e.version() == Version::Fmi3 => e.enter_initialization_mode(),
            s => s,
        };
        rejected(&e, experiment(None, f64::NAN, None), "startTime");
        rejected(&e, experiment(None, 1.0, Some(0.5)), "stopTime");
        rejected(&e, experiment(Some(-1.0), 0.0, None), "tolerance");
        rejected(&e, experiment(Some(f64::NAN), 0.0, None), "tolerance");
        assert_eq!(experiment(Some(1e-6), 0.0, Some(1.0)), OK);
        // ME: fmi2SetTime with a non-finite time.
        let me = in_state(&fmu, id, ME, St::EventMode);
        rejected(&me, me.set_time(f64::NAN), "not finite");
        rejected(&me, me.set_time(f64::INFINITY), "not finite");
    }
}

#[test]
fn non_finite_inputs_are_rejected_and_change_nothing() {
    for (id, fmu) in fmus() {
        for ty in [CS, ME] {
            let state = if ty == CS {
                St::StepComplete
            } else {
                St::ContinuousTimeMode
            };
            let inst = in_state(&fmu, id, ty, state);
            for vr in fmu.vrs("input") {
                let before = inst.real(vr).unwrap();
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
                    rejected(&inst, inst.set_real(&[vr], &[bad]), "is not finite");
                    assert_eq!(
                        inst.real(vr).unwrap().to_bits(),
                        before.to_bits(),
                        "{id} vr {vr}"
                    );
                }
            }
            if ty == ME {
                let nx = fmu.n_states;
                let mut x = vec![0.0; nx];
                assert_eq!(inst.get_continuous_states(Some(&mut x), nx), OK);
                let good = x.clone();
                x[0] = f64::NAN;
                rejected(
                    &inst,
                    inst.set_continuous_states(Some(&x), nx),
                    "non-finite",
                );
                x[0] = f64::INFINITY;
                rejected(
                    &inst,
                    inst.set_continuous_states(Some(&x), nx),
                    "non-finite",
                );
                let mut now = vec![0.0; nx];
                assert_eq!(inst.get_continuous_states(Some(&mut now), nx), OK);
                assert_eq!(now, good, "{id}: states unchanged");
            }
            // Every output is still finite.
            for vr in fmu.vrs("output") {
                assert!(inst.real(vr).unwrap().is_finite(), "{id} vr {vr}");
            }
        }
    }
}

#[test]
fn a_repeated_array_is_checked_as_fully_as_a_new_one() {
    // The layer remembers the last array that passed its per-reference
    // checks; the same array again must still be refused for bad values, and
    // a different one goes through every check.
    for (id, fmu) in fmus() {
        let inst = in_state(&fmu, id, CS, St::StepComplete);
        let inputs = fmu.vrs("input");
        let outputs = fmu.vrs("output");
        let mut held = vec![0.0; inputs.len()];
        let mut out = vec![0.0; outputs.len()];
        for _ in 0..3 {
            assert_eq!(inst.get_real(&inputs, &mut held), OK, "{id}");
            assert_eq!(inst.set_real(&inputs, &held), OK, "{id}");
            assert_eq!(inst.get_real(&outputs, &mut out), OK, "{id}");
        }
        for (i, bad) in [(0, f64::NAN), (inputs.len() - 1, f64::INFINITY)] {
            let mut v = held.clone();
            v[i] = bad;
            rejected(&inst, inst.set_real(&inputs, &v), "is not finite");
            let mut now = vec![0.0; inputs.len()];
            assert_eq!(inst.get_real(&inputs, &mut now), OK);
            assert_eq!(now, held, "{id}: a refused set changed nothing");
        }
        // One more element: a parameter (not settable now) or an unknown vr.
        let parameter = fmu.vrs("parameter")[0];
        let mut longer = inputs.clone();
        longer.push(parameter);
        let mut v = held.clone();
        v.push(1.0);
        rejected(
            &inst,
            inst.set_real(&longer, &v),
            &format!("(vr {parameter})"),
        );
        let mut shorter_then_unknown = outputs.clone();
        *shorter_then_unknown.last_mut().unwrap() = 99_999;
        rejected(
            &inst,
            inst.get_real(&shorter_then_unknown, &mut out),
            "unknown value reference 99999",
        );
        // And the remembered arrays still work.
        assert_eq!(inst.set_real(&inputs, &held), OK, "{id}");
        assert_eq!(inst.get_real(&outputs, &mut out), OK, "{id}");
        assert!(out.iter().all(|x| x.is_finite()));
    }
}

#[test]
fn invalid_parameters_are_rejected() {
    for (id, fmu) in fmus() {
        let inst = fmu.instantiate("params", CS);
        let mut names = vec!["m", "J_x", "J_y", "J_z", "solver_step"];
        if id == "heli_plant" {
            names.push("mass_drop_fraction");
        }
        for name in names {
            let vr = fmu.vr(name);
            let start = fmu.start(vr).unwrap();
            let bads: &[f64] = if name == "mass_drop_fraction" {
                &[-0.1, 1.0, 1.5]
            } else {
                &[0.0, -1.0, -0.0, -1e-300]
            };
            for &bad in bads {
                let s = inst.set_real(&[vr], &[bad]);
                assert_eq!(s, ERROR, "{id}: {name} = {bad}");
                let e = last_error(&inst);
                assert!(e.contains(name), "{id}: {name} = {bad}: {e}");
                inst.log.clear();
                assert_eq!(inst.real(vr), Err(ERROR), "{id}: GetReal in Instantiated");
                inst.log.clear();
            }
            // Non-finite parameters too.
            rejected(&inst, inst.set_real(&[vr], &[f64::NAN]), "is not finite");
            assert_eq!(inst.set_real(&[vr], &[start]), OK, "{id}: {name} start");
        }
        // solver_step larger than the communication step: RK4 splitting
        // means the substep is simply h (ceil(h / solver_step) = 1 equal
        // substep), so it is valid and gives the same result as
        // solver_step = h.
        let run = |solver_step: f64| {
            let i = fmu.instantiate("split", CS);
            assert_eq!(i.set_real(&[fmu.vr("solver_step")], &[solver_step]), OK);
            assert_eq!(i.setup_experiment(None, 0.0, None), OK);
            assert_eq!(i.enter_initialization_mode(), OK);
            assert_eq!(i.exit_initialization_mode(), OK);
            for k in 0..20 {
                assert_eq!(
                    i.do_step(k as f64 * 0.01, 0.01),
                    OK,
                    "{id}: {:?}",
                    i.log.all()
                );
            }
            let outs = fmu.vrs("output");
            let mut v = vec![0.0; outs.len()];
            assert_eq!(i.get_real(&outs, &mut v), OK);
            v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        };
        assert_eq!(run(0.5), run(0.01), "{id}: solver_step > h means h");
        // A fixed parameter after initialisation: fmi2Error, nothing changes.
        let i = in_state(&fmu, id, CS, St::StepComplete);
        for name in ["m", "J_x", "solver_step"] {
            let vr = fmu.vr(name);
            let before = i.real(vr).unwrap();
            rejected(
                &i,
                i.set_real(&[vr], &[before * 2.0]),
                "is fixed and cannot be set after initialization",
            );
            assert_eq!(i.real(vr).unwrap().to_bits(), before.to_bits());
        }
        if id == "heli_controller" {
            rejected(&i, i.set_integer(&[50], &[2]), "is fixed");
            let r = fmu.instantiate("ref", CS);
            rejected(&r, r.set_integer(&[50], &[3]), "reference");
            rejected(&r, r.set_integer(&[50], &[-1]), "reference");
        }
        // Outputs can never be set.
        let out = fmu.vrs("output")[0];
        rejected(&i, i.set_real(&[out], &[0.0]), "cannot be set");
        assert_eq!(probe(&i), St::StepComplete);
    }
}

#[test]
fn a_failed_step_goes_to_error_and_reset_recovers() {
    for (id, fmu) in fmus() {
        let inst = in_state(&fmu, id, CS, St::Error);
        // The failing step itself was logged (in_state cleared it; redo).
        let again = fmu.instantiate("fail", CS);
        arm_failure(&again, id);
        assert_eq!(again.setup_experiment(None, 0.0, None), OK);
        assert_eq!(again.enter_initialization_mode(), OK);
        assert_eq!(again.exit_initialization_mode(), OK);
        let do_step = pick(&fmu, "fmi2DoStep", "fmi3DoStep");
        rejected(
            &again,
            again.do_step(0.0, 1e-3),
            &format!("{do_step}: step from t = 0"),
        );
        // Outputs in Error are finite or an error, never NaN.
        for vr in fmu.vrs("output") {
            match inst.real(vr) {
                Ok(v) => assert!(v.is_finite(), "{id}: vr {vr} = {v}"),
                Err(s) => assert_eq!(s, ERROR),
            }
        }
        assert_eq!(inst.reset(), OK);
        assert_eq!(probe(&inst), St::Instantiated);
        assert_eq!(inst.setup_experiment(None, 0.0, None), OK);
        assert_eq!(inst.enter_initialization_mode(), OK);
        assert_eq!(inst.exit_initialization_mode(), OK);
        assert_eq!(inst.do_step(0.0, 1e-3), OK, "{id}: {:?}", inst.log.all());
    }
}
