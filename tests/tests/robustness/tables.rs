//! The state tables: every function in every state, as the standard's
//! tables say (FMI 2.0 sections 3.2.3 and 4.2.4, FMI 3.0 sections 3.2 and 4.2).

use fmi_master::fns2::FMI2_FUNCTIONS;
use fmi_master::fns3::FMI3_FUNCTIONS;

use super::NO_INSTANCE;
use crate::support::abi::calls::Calls;
use crate::support::abi::*;

/// Where FMI 2.0 allows each function (sections 3.2.3 and 4.2.4), written
/// from the standard's tables, not from the layer's masks: Co-Simulation
/// states I N S T E (Instantiated, InitializationMode, StepComplete,
/// Terminated, Error) and Model Exchange states I N V C T E (V = EventMode,
/// C = ContinuousTimeMode). A CS-only function is forbidden on an ME instance
/// and vice versa. fmi2CancelStep is only allowed in StepInProgress, which a
/// synchronous FMU never enters. fmi2GetDerivatives, fmi2GetEventIndicators
/// and fmi2GetContinuousStates are allowed in InitializationMode (the
/// initial unknowns include the derivatives).
const TABLE2: &[(&str, &str, &str)] = &[
    ("fmi2SetDebugLogging", "INSTE", "INVCTE"),
    ("fmi2SetupExperiment", "I", "I"),
    ("fmi2EnterInitializationMode", "I", "I"),
    ("fmi2ExitInitializationMode", "N", "N"),
    ("fmi2Terminate", "S", "VC"),
    ("fmi2Reset", "INSTE", "INVCTE"),
    ("fmi2GetReal", "NSTE", "NVCTE"),
    ("fmi2GetInteger", "NSTE", "NVCTE"),
    ("fmi2GetBoolean", "NSTE", "NVCTE"),
    ("fmi2GetString", "NSTE", "NVCTE"),
    ("fmi2SetReal", "INS", "INVC"),
    ("fmi2SetInteger", "INS", "INVC"),
    ("fmi2SetBoolean", "INS", "INVC"),
    ("fmi2SetString", "INS", "INVC"),
    ("fmi2GetFMUstate", "INSTE", "INVCTE"),
    ("fmi2SetFMUstate", "INSTE", "INVCTE"),
    ("fmi2FreeFMUstate", "INSTE", "INVCTE"),
    ("fmi2SerializedFMUstateSize", "INSTE", "INVCTE"),
    ("fmi2SerializeFMUstate", "INSTE", "INVCTE"),
    ("fmi2DeSerializeFMUstate", "INSTE", "INVCTE"),
    ("fmi2GetDirectionalDerivative", "NSTE", "NVCTE"),
    ("fmi2EnterEventMode", "", "VC"),
    ("fmi2NewDiscreteStates", "", "V"),
    ("fmi2EnterContinuousTimeMode", "", "V"),
    ("fmi2CompletedIntegratorStep", "", "C"),
    ("fmi2SetTime", "", "VC"),
    ("fmi2SetContinuousStates", "", "C"),
    ("fmi2GetDerivatives", "", "NVCTE"),
    ("fmi2GetEventIndicators", "", "NVCTE"),
    ("fmi2GetContinuousStates", "", "NVCTE"),
    ("fmi2GetNominalsOfContinuousStates", "", "IVCTE"),
    ("fmi2SetRealInputDerivatives", "INS", ""),
    ("fmi2GetRealOutputDerivatives", "STE", ""),
    ("fmi2DoStep", "S", ""),
    ("fmi2CancelStep", "", ""),
    ("fmi2GetStatus", "ST", ""),
    ("fmi2GetRealStatus", "ST", ""),
    ("fmi2GetIntegerStatus", "ST", ""),
    ("fmi2GetBooleanStatus", "ST", ""),
    ("fmi2GetStringStatus", "ST", ""),
];

/// Where FMI 3.0 allows each function (section 3.2 for Model Exchange,
/// 4.2 for Co-Simulation; states as for FMI 2.0, S = Step Mode), for an FMU
/// without clocks, structural parameters or Co-Simulation event mode (the
/// instance is made with eventModeUsed = false, so fmi3EnterEventMode and
/// fmi3EnterStepMode are never allowed in Co-Simulation). fmi3EnterEventMode
/// leaves Continuous-Time Mode only. The get/set functions of the types no
/// variable has are called with no variables.
const TABLE3: &[(&str, &str, &str)] = &[
    ("fmi3SetDebugLogging", "INSTE", "INVCTE"),
    ("fmi3EnterInitializationMode", "I", "I"),
    ("fmi3ExitInitializationMode", "N", "N"),
    ("fmi3EnterEventMode", "", "C"),
    ("fmi3Terminate", "S", "VC"),
    ("fmi3Reset", "INSTE", "INVCTE"),
    ("fmi3GetFloat32", "NSTE", "NVCTE"),
    ("fmi3GetFloat64", "NSTE", "NVCTE"),
    ("fmi3GetInt8", "NSTE", "NVCTE"),
    ("fmi3GetUInt8", "NSTE", "NVCTE"),
    ("fmi3GetInt16", "NSTE", "NVCTE"),
    ("fmi3GetUInt16", "NSTE", "NVCTE"),
    ("fmi3GetInt32", "NSTE", "NVCTE"),
    ("fmi3GetUInt32", "NSTE", "NVCTE"),
    ("fmi3GetInt64", "NSTE", "NVCTE"),
    ("fmi3GetUInt64", "NSTE", "NVCTE"),
    ("fmi3GetBoolean", "NSTE", "NVCTE"),
    ("fmi3GetString", "NSTE", "NVCTE"),
    ("fmi3GetBinary", "NSTE", "NVCTE"),
    ("fmi3GetClock", "NSTE", "NVCTE"),
    ("fmi3SetFloat32", "INS", "INVC"),
    ("fmi3SetFloat64", "INS", "INVC"),
    ("fmi3SetInt8", "INS", "INVC"),
    ("fmi3SetUInt8", "INS", "INVC"),
    ("fmi3SetInt16", "INS", "INVC"),
    ("fmi3SetUInt16", "INS", "INVC"),
    ("fmi3SetInt32", "INS", "INVC"),
    ("fmi3SetUInt32", "INS", "INVC"),
    ("fmi3SetInt64", "INS", "INVC"),
    ("fmi3SetUInt64", "INS", "INVC"),
    ("fmi3SetBoolean", "INS", "INVC"),
    ("fmi3SetString", "INS", "INVC"),
    ("fmi3SetBinary", "INS", "INVC"),
    ("fmi3SetClock", "INS", "INVC"),
    ("fmi3GetFMUState", "INSTE", "INVCTE"),
    ("fmi3SetFMUState", "INSTE", "INVCTE"),
    ("fmi3FreeFMUState", "INSTE", "INVCTE"),
    ("fmi3SerializedFMUStateSize", "INSTE", "INVCTE"),
    ("fmi3SerializeFMUState", "INSTE", "INVCTE"),
    ("fmi3DeserializeFMUState", "INSTE", "INVCTE"),
    ("fmi3GetDirectionalDerivative", "NSTE", "NVCTE"),
    ("fmi3GetAdjointDerivative", "NSTE", "NVCTE"),
    ("fmi3UpdateDiscreteStates", "", "V"),
    ("fmi3EnterContinuousTimeMode", "", "V"),
    ("fmi3CompletedIntegratorStep", "", "C"),
    ("fmi3SetTime", "", "VC"),
    ("fmi3SetContinuousStates", "", "C"),
    ("fmi3GetContinuousStateDerivatives", "", "NVCTE"),
    ("fmi3GetEventIndicators", "", "NVCTE"),
    ("fmi3GetContinuousStates", "", "NVCTE"),
    ("fmi3GetNominalsOfContinuousStates", "", "IVCTE"),
    ("fmi3GetNumberOfEventIndicators", "", "INVCTE"),
    ("fmi3GetNumberOfContinuousStates", "", "INVCTE"),
    ("fmi3EnterStepMode", "", ""),
    ("fmi3GetOutputDerivatives", "STE", ""),
    ("fmi3DoStep", "S", ""),
];

/// The FMI 3.0 functions the FMUs do not provide: an error that says so in
/// every state, and the state unchanged.
const UNSUPPORTED3: &[&str] = &[
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3ActivateModelPartition",
];

fn letter(s: St) -> char {
    match s {
        St::Instantiated => 'I',
        St::InitializationMode => 'N',
        St::StepComplete => 'S',
        St::EventMode => 'V',
        St::ContinuousTimeMode => 'C',
        St::Terminated => 'T',
        St::Error => 'E',
    }
}

/// The state an allowed call leads to (the same in both versions).
fn after(name: &str, ty: Ty, s: St) -> St {
    match &name[4..] {
        "EnterInitializationMode" => St::InitializationMode,
        "ExitInitializationMode" if ty == CS => St::StepComplete,
        "ExitInitializationMode" => St::EventMode,
        "Terminate" => St::Terminated,
        "Reset" => St::Instantiated,
        "EnterEventMode" => St::EventMode,
        "EnterContinuousTimeMode" => St::ContinuousTimeMode,
        _ => s,
    }
}

#[test]
fn every_function_in_every_state_follows_the_tables() {
    // Each version's table names every function that takes an instance.
    for (functions, table, unsupported) in [
        (FMI2_FUNCTIONS, TABLE2, &[][..]),
        (FMI3_FUNCTIONS, TABLE3, UNSUPPORTED3),
    ] {
        for f in functions {
            let named = table.iter().any(|r| r.0 == *f) || unsupported.contains(f);
            assert!(
                NO_INSTANCE.contains(f) || named,
                "{f} missing from the table"
            );
        }
    }
    let (mut tried, mut allowed, mut forbidden, mut states) = (0, 0, 0, 0);
    for (id, fmu) in fmus() {
        let (table, unsupported, version) = match fmu.version_of_abi() {
            Version::Fmi2 => (TABLE2, &[][..], "2.0"),
            Version::Fmi3 => (TABLE3, UNSUPPORTED3, "3.0"),
        };
        assert_eq!(fmu.types_platform(), "default");
        assert_eq!(fmu.version(), version);
        tried += 2;
        for (ty, all) in [(CS, &CS_STATES[..]), (ME, &ME_STATES[..])] {
            for &state in all {
                states += 1;
                let why = |name: &str| {
                    let ty = if ty == CS { "CS" } else { "ME" };
                    format!("{id} FMI {version} {ty} {name} in {state:?}")
                };
                for &(name, cs, me) in table {
                    let inst = in_state(&fmu, id, ty, state);
                    let ok = if ty == CS { cs } else { me }.contains(letter(state));
                    let status = inst.call(name).expect("a known function");
                    tried += 1;
                    let log = inst.log.all();
                    let now = probe(&inst);
                    let why = why(name);
                    if ok {
                        allowed += 1;
                        // Allowed: OK, or Discard from a status getter with
                        // nothing to report; in Error a model computation may
                        // still fail (e.g. the controller's derivatives at the
                        // singular U that caused the error), but never the
                        // state machine.
                        let model_error = state == St::Error
                            && status == ERROR
                            && log.iter().all(|m| !m.text.contains("must not be called"));
                        assert!(
                            status == OK || status == DISCARD || model_error,
                            "{why}: allowed but returned {status}: {log:?}"
                        );
                        assert_eq!(now, observable(&inst, after(name, ty, state)), "{why}");
                    } else {
                        forbidden += 1;
                        assert_eq!(status, ERROR, "{why}: forbidden but returned {status}");
                        let errors: Vec<_> = log.iter().filter(|m| m.status == ERROR).collect();
                        assert_eq!(errors.len(), 1, "{why}: {log:?}");
                        assert!(
                            errors[0].text.contains(name)
                                && errors[0].text.contains(&format!("{state:?}"))
                                && errors[0].category == "logStatusError",
                            "{why}: {log:?}"
                        );
                        assert_eq!(now, observable(&inst, state), "{why}: the state changed");
                    }
                }
                for &name in unsupported {
                    let inst = in_state(&fmu, id, ty, state);
                    let status = inst.call(name).expect("a known function");
                    tried += 1;
                    let errors = inst.log.errors();
                    let now = probe(&inst);
                    let why = why(name);
                    assert_eq!(status, ERROR, "{why}: unsupported but returned {status}");
                    assert!(
                        errors.len() == 1 && errors[0].contains(&format!("{name}: not supported")),
                        "{why}: {errors:?}"
                    );
                    assert_eq!(now, observable(&inst, state), "{why}: the state changed");
                }
                // Freeing the instance is allowed in every state.
                in_state(&fmu, id, ty, state).free();
                tried += 1;
                allowed += 1;
            }
        }
    }
    println!(
        "state tables: {tried} calls tried ({allowed} allowed, {forbidden} forbidden), \
         {states} (FMU, version, interface, state) combinations covered"
    );
    assert_eq!(states, 4 * (CS_STATES.len() + ME_STATES.len()));
}
