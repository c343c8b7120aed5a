//! The robustness suite's fixtures: every function of both versions called
//! by name with valid arguments for the FMU at hand ([`Calls::call`]), and
//! every function that takes a component called with a null one
//! ([`null_component_calls`]). Calls with no safe wrapper in
//! `fmi_master::raw` go straight to the function table (each with its
//! `// SAFETY:`): this is the master side of the FMI layer under test.

use std::ptr;

use fmi_master::fns2::Fns2;
use fmi_master::fns3::Fns3;
use fmi_master::raw::{Abi, RawFmu, RawInstance, RawState, Status, OK};
use fmi_master::{sys2, sys3};

type C = sys2::fmi2Component;

/// The calls by name, on an instance of either version.
pub trait Calls {
    /// Call the function `name` (any of [`FMI2_FUNCTIONS`](fmi_master::fns2::FMI2_FUNCTIONS)
    /// that takes a component, but fmi2FreeInstance) with valid arguments
    /// for this FMU: counts of zero where the model has no such variables,
    /// one input at its start value, the model's number of states, the
    /// current time for fmi2DoStep/fmi2SetTime. FMU-state functions work on
    /// a state taken just before (in the same state) and freed after. The
    /// messages of preparatory calls that a state forbids are cleared.
    /// `None` for an unknown name.
    fn call(&self, name: &str) -> Option<Status>;
}

impl Calls for RawInstance<'_> {
    fn call(&self, name: &str) -> Option<Status> {
        let fmu = self.fmu();
        let nx = fmu.n_states;
        let input = fmu.vrs("input")[0];
        let start = fmu.start(input).unwrap_or(0.0);
        let mut x = vec![0.0; nx.max(1)];
        let kind_last = sys2::fmi2StatusKind_fmi2LastSuccessfulTime;
        Some(match name {
            "fmi2SetDebugLogging" => self.set_debug_logging(false, Some(&[])),
            "fmi2SetupExperiment" => self.setup_experiment(None, 0.0, None),
            "fmi2EnterInitializationMode" => self.enter_initialization_mode(),
            "fmi2ExitInitializationMode" => self.exit_initialization_mode(),
            "fmi2Terminate" => self.terminate(),
            "fmi2Reset" => self.reset(),
            "fmi2GetReal" => self.get_real(&[input], &mut [0.0]),
            "fmi2GetInteger" => self.get_integer_raw(Some(&[]), 0, Some(&mut [])),
            "fmi2GetBoolean" => self.get_boolean_raw(Some(&[]), 0, Some(&mut [])),
            "fmi2GetString" => self.get_string_raw(Some(&[]), 0, Some(&mut [])),
            "fmi2SetReal" => self.set_real(&[input], &[start]),
            "fmi2SetInteger" => self.set_integer_raw(Some(&[]), 0, Some(&[])),
            "fmi2SetBoolean" => self.set_boolean_raw(Some(&[]), 0, Some(&[])),
            "fmi2SetString" => self.set_string_raw(Some(&[]), 0, Some(&[])),
            "fmi2GetFMUstate" | "fmi2SetFMUstate" | "fmi2FreeFMUstate" => {
                let mut s = RawState::null();
                let st = self.get_fmu_state(Some(&mut s));
                let st = match name {
                    "fmi2SetFMUstate" => self.set_fmu_state(Some(&s)),
                    "fmi2FreeFMUstate" => self.free_fmu_state(Some(&mut s)),
                    _ => st,
                };
                if !s.is_null() {
                    self.free_fmu_state(Some(&mut s));
                }
                st
            }
            "fmi2SerializedFMUstateSize" | "fmi2SerializeFMUstate" | "fmi2DeSerializeFMUstate" => {
                let mut s = RawState::null();
                self.get_fmu_state(Some(&mut s));
                let mut n = 0;
                let st = self.serialized_fmu_state_size(Some(&s), Some(&mut n));
                let mut buf = vec![0u8; n];
                let st = match name {
                    "fmi2SerializedFMUstateSize" => st,
                    _ => {
                        let st2 = self.serialize_fmu_state(Some(&s), Some(&mut buf), n);
                        if name == "fmi2SerializeFMUstate" {
                            st2
                        } else {
                            let mut d = RawState::null();
                            let st3 = self.de_serialize_fmu_state(Some(&buf), n, Some(&mut d));
                            if !d.is_null() {
                                self.free_fmu_state(Some(&mut d));
                            }
                            st3
                        }
                    }
                };
                if !s.is_null() {
                    self.free_fmu_state(Some(&mut s));
                }
                st
            }
            "fmi2GetDirectionalDerivative" => self.get_directional_derivative(
                Some(&[]),
                0,
                Some(&[]),
                0,
                Some(&[]),
                Some(&mut []),
            ),
            "fmi2EnterEventMode" => self.enter_event_mode(),
            "fmi2NewDiscreteStates" => self.new_discrete_states(Some(&mut Default::default())),
            "fmi2EnterContinuousTimeMode" => self.enter_continuous_time_mode(),
            "fmi2CompletedIntegratorStep" => {
                self.completed_integrator_step(Some(&mut 0), Some(&mut 0))
            }
            "fmi2SetTime" => self.set_time(0.0),
            "fmi2SetContinuousStates" => {
                // The current states; the preparatory call's message (in a
                // state that forbids it) is dropped.
                if self.get_continuous_states(Some(&mut x), nx) != OK {
                    self.log.clear();
                }
                self.set_continuous_states(Some(&x), nx)
            }
            "fmi2GetDerivatives" => self.get_derivatives(Some(&mut x), nx),
            "fmi2GetEventIndicators" => {
                let mut z = vec![0.0; fmu.n_event_indicators];
                self.get_event_indicators(Some(&mut z), fmu.n_event_indicators)
            }
            "fmi2GetContinuousStates" => self.get_continuous_states(Some(&mut x), nx),
            "fmi2GetNominalsOfContinuousStates" => {
                self.get_nominals_of_continuous_states(Some(&mut x), nx)
            }
            "fmi2SetRealInputDerivatives" => {
                self.set_real_input_derivatives(Some(&[]), 0, Some(&[]), Some(&[]))
            }
            "fmi2GetRealOutputDerivatives" => {
                self.get_real_output_derivatives(Some(&[]), 0, Some(&[]), Some(&mut []))
            }
            "fmi2DoStep" => {
                let t = self.last_successful_time().unwrap_or_else(|| {
                    self.log.clear();
                    0.0
                });
                self.do_step(t, 1e-3)
            }
            "fmi2CancelStep" => self.cancel_step(),
            "fmi2GetStatus" => {
                let mut st = OK;
                self.get_status(sys2::fmi2StatusKind_fmi2DoStepStatus, Some(&mut st))
            }
            "fmi2GetRealStatus" => self.get_real_status(kind_last, Some(&mut 0.0)),
            "fmi2GetIntegerStatus" => self.get_integer_status(kind_last, Some(&mut 0)),
            "fmi2GetBooleanStatus" => {
                self.get_boolean_status(sys2::fmi2StatusKind_fmi2Terminated, Some(&mut 0))
            }
            "fmi2GetStringStatus" => self.get_string_status(
                sys2::fmi2StatusKind_fmi2PendingStatus,
                Some(&mut ptr::null()),
            ),
            _ if name.starts_with("fmi3") => return call3(self, name),
            _ => return None,
        })
    }
}

/// [`Calls::call`] for the FMI 3.0 functions: those with an FMI
/// 2.0 counterpart through it, the others (types no variable has, clocks,
/// configuration, step mode, ...) with zero counts where they take
/// arrays.
fn call3(inst: &RawInstance, name: &str) -> Option<Status> {
    let Abi::Fmi3(g) = inst.fmu().abi() else {
        panic!("{name} on an FMI 2.0 instance");
    };
    let counterpart = match name {
        "fmi3SetDebugLogging" => "fmi2SetDebugLogging",
        "fmi3EnterInitializationMode" => "fmi2EnterInitializationMode",
        "fmi3ExitInitializationMode" => "fmi2ExitInitializationMode",
        "fmi3EnterEventMode" => "fmi2EnterEventMode",
        "fmi3Terminate" => "fmi2Terminate",
        "fmi3Reset" => "fmi2Reset",
        "fmi3GetFloat64" => "fmi2GetReal",
        "fmi3GetInt32" => "fmi2GetInteger",
        "fmi3GetBoolean" => "fmi2GetBoolean",
        "fmi3GetString" => "fmi2GetString",
        "fmi3SetFloat64" => "fmi2SetReal",
        "fmi3SetInt32" => "fmi2SetInteger",
        "fmi3SetBoolean" => "fmi2SetBoolean",
        "fmi3SetString" => "fmi2SetString",
        "fmi3GetFMUState" => "fmi2GetFMUstate",
        "fmi3SetFMUState" => "fmi2SetFMUstate",
        "fmi3FreeFMUState" => "fmi2FreeFMUstate",
        "fmi3SerializedFMUStateSize" => "fmi2SerializedFMUstateSize",
        "fmi3SerializeFMUState" => "fmi2SerializeFMUstate",
        "fmi3DeserializeFMUState" => "fmi2DeSerializeFMUstate",
        "fmi3GetDirectionalDerivative" => "fmi2GetDirectionalDerivative",
        "fmi3UpdateDiscreteStates" => "fmi2NewDiscreteStates",
        "fmi3EnterContinuousTimeMode" => "fmi2EnterContinuousTimeMode",
        "fmi3CompletedIntegratorStep" => "fmi2CompletedIntegratorStep",
        "fmi3SetTime" => "fmi2SetTime",
        "fmi3SetContinuousStates" => "fmi2SetContinuousStates",
        "fmi3GetContinuousStateDerivatives" => "fmi2GetDerivatives",
        "fmi3GetEventIndicators" => "fmi2GetEventIndicators",
        "fmi3GetContinuousStates" => "fmi2GetContinuousStates",
        "fmi3GetNominalsOfContinuousStates" => "fmi2GetNominalsOfContinuousStates",
        "fmi3GetOutputDerivatives" => "fmi2GetRealOutputDerivatives",
        _ => "",
    };
    if !counterpart.is_empty() {
        return inst.call(counterpart);
    }
    if name == "fmi3DoStep" {
        return inst.call("fmi2DoStep");
    }
    let c = inst.instance3();
    let vr = ptr::null::<u32>();
    let mut n = 0usize;
    // SAFETY: `c` is the live instance of `inst`, created by the FMU
    // whose table `g` is, used by this thread only; every array argument
    // has a count of zero (null arrays of zero elements are valid).
    let st = unsafe {
        match name {
            "fmi3GetFloat32" => (g.get_float32)(c, vr, 0, ptr::null_mut(), 0),
            "fmi3GetInt8" => (g.get_int8)(c, vr, 0, ptr::null_mut(), 0),
            "fmi3GetUInt8" => (g.get_uint8)(c, vr, 0, ptr::null_mut(), 0),
            "fmi3GetInt16" => (g.get_int16)(c, vr, 0, ptr::null_mut(), 0),
            "fmi3GetUInt16" => (g.get_uint16)(c, vr, 0, ptr::null_mut(), 0),
            "fmi3GetUInt32" => (g.get_uint32)(c, vr, 0, ptr::null_mut(), 0),
            "fmi3GetInt64" => (g.get_int64)(c, vr, 0, ptr::null_mut(), 0),
            "fmi3GetUInt64" => (g.get_uint64)(c, vr, 0, ptr::null_mut(), 0),
            "fmi3GetBinary" => (g.get_binary)(c, vr, 0, ptr::null_mut(), ptr::null_mut(), 0),
            "fmi3GetClock" => (g.get_clock)(c, vr, 0, ptr::null_mut()),
            "fmi3SetFloat32" => (g.set_float32)(c, vr, 0, ptr::null(), 0),
            "fmi3SetInt8" => (g.set_int8)(c, vr, 0, ptr::null(), 0),
            "fmi3SetUInt8" => (g.set_uint8)(c, vr, 0, ptr::null(), 0),
            "fmi3SetInt16" => (g.set_int16)(c, vr, 0, ptr::null(), 0),
            "fmi3SetUInt16" => (g.set_uint16)(c, vr, 0, ptr::null(), 0),
            "fmi3SetUInt32" => (g.set_uint32)(c, vr, 0, ptr::null(), 0),
            "fmi3SetInt64" => (g.set_int64)(c, vr, 0, ptr::null(), 0),
            "fmi3SetUInt64" => (g.set_uint64)(c, vr, 0, ptr::null(), 0),
            "fmi3SetBinary" => (g.set_binary)(c, vr, 0, ptr::null(), ptr::null(), 0),
            "fmi3SetClock" => (g.set_clock)(c, vr, 0, ptr::null()),
            "fmi3GetNumberOfVariableDependencies" => {
                (g.get_number_of_variable_dependencies)(c, 0, &mut n)
            }
            "fmi3GetVariableDependencies" => (g.get_variable_dependencies)(
                c,
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                0,
            ),
            "fmi3GetAdjointDerivative" => {
                (g.get_adjoint_derivative)(c, vr, 0, vr, 0, ptr::null_mut(), 0, ptr::null_mut(), 0)
            }
            "fmi3EnterConfigurationMode" => (g.enter_configuration_mode)(c),
            "fmi3ExitConfigurationMode" => (g.exit_configuration_mode)(c),
            "fmi3GetIntervalDecimal" => {
                (g.get_interval_decimal)(c, vr, 0, ptr::null_mut(), ptr::null_mut())
            }
            "fmi3GetIntervalFraction" => (g.get_interval_fraction)(
                c,
                vr,
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            ),
            "fmi3GetShiftDecimal" => (g.get_shift_decimal)(c, vr, 0, ptr::null_mut()),
            "fmi3GetShiftFraction" => {
                (g.get_shift_fraction)(c, vr, 0, ptr::null_mut(), ptr::null_mut())
            }
            "fmi3SetIntervalDecimal" => (g.set_interval_decimal)(c, vr, 0, ptr::null()),
            "fmi3SetIntervalFraction" => {
                (g.set_interval_fraction)(c, vr, 0, ptr::null(), ptr::null())
            }
            "fmi3SetShiftDecimal" => (g.set_shift_decimal)(c, vr, 0, ptr::null()),
            "fmi3SetShiftFraction" => (g.set_shift_fraction)(c, vr, 0, ptr::null(), ptr::null()),
            "fmi3EvaluateDiscreteStates" => (g.evaluate_discrete_states)(c),
            "fmi3GetNumberOfEventIndicators" => (g.get_number_of_event_indicators)(c, &mut n),
            "fmi3GetNumberOfContinuousStates" => (g.get_number_of_continuous_states)(c, &mut n),
            "fmi3EnterStepMode" => (g.enter_step_mode)(c),
            "fmi3ActivateModelPartition" => (g.activate_model_partition)(c, 0, 0.0),
            _ => return None,
        }
    };
    Some(st as Status)
}

/// Every function that takes a component, called with a null component
/// (and otherwise valid arguments): the statuses, by name.
pub fn null_component_calls(fmu: &RawFmu) -> Vec<(&'static str, Status)> {
    match fmu.abi() {
        Abi::Fmi2(f) => null_component_calls2(f),
        Abi::Fmi3(f) => null_instance_calls(f),
    }
}

fn null_component_calls2(f: &Fns2) -> Vec<(&'static str, Status)> {
    let n: C = ptr::null_mut();
    let vr = [0u32];
    let mut x = [0.0f64; 1];
    let mut i = [0i32; 1];
    let mut s: sys2::fmi2FMUstate = ptr::null_mut();
    let mut st = OK;
    let mut sz = 0usize;
    let mut b = 0i32;
    let mut e = sys2::fmi2EventInfo::default();
    let mut strp: sys2::fmi2String = ptr::null();
    let bytes = [0u8; 8];
    let mut out = [0u8; 8];
    // SAFETY: a null component is detected first by every function; all
    // other arguments are valid for one element.
    unsafe {
        (f.free_instance)(n);
        vec![
            (
                "fmi2SetDebugLogging",
                (f.set_debug_logging)(n, 0, 0, ptr::null()),
            ),
            (
                "fmi2SetupExperiment",
                (f.setup_experiment)(n, 0, 0.0, 0.0, 0, 0.0),
            ),
            (
                "fmi2EnterInitializationMode",
                (f.enter_initialization_mode)(n),
            ),
            (
                "fmi2ExitInitializationMode",
                (f.exit_initialization_mode)(n),
            ),
            ("fmi2Terminate", (f.terminate)(n)),
            ("fmi2Reset", (f.reset)(n)),
            (
                "fmi2GetReal",
                (f.get_real)(n, vr.as_ptr(), 1, x.as_mut_ptr()),
            ),
            (
                "fmi2GetInteger",
                (f.get_integer)(n, vr.as_ptr(), 1, i.as_mut_ptr()),
            ),
            (
                "fmi2GetBoolean",
                (f.get_boolean)(n, vr.as_ptr(), 1, i.as_mut_ptr()),
            ),
            (
                "fmi2GetString",
                (f.get_string)(n, vr.as_ptr(), 1, &mut strp),
            ),
            ("fmi2SetReal", (f.set_real)(n, vr.as_ptr(), 1, x.as_ptr())),
            (
                "fmi2SetInteger",
                (f.set_integer)(n, vr.as_ptr(), 1, i.as_ptr()),
            ),
            (
                "fmi2SetBoolean",
                (f.set_boolean)(n, vr.as_ptr(), 1, i.as_ptr()),
            ),
            (
                "fmi2SetString",
                (f.set_string)(n, vr.as_ptr(), 1, &c"".as_ptr()),
            ),
            ("fmi2GetFMUstate", (f.get_fmu_state)(n, &mut s)),
            ("fmi2SetFMUstate", (f.set_fmu_state)(n, s)),
            ("fmi2FreeFMUstate", (f.free_fmu_state)(n, &mut s)),
            (
                "fmi2SerializedFMUstateSize",
                (f.serialized_fmu_state_size)(n, s, &mut sz),
            ),
            (
                "fmi2SerializeFMUstate",
                (f.serialize_fmu_state)(n, s, out.as_mut_ptr().cast(), 8),
            ),
            (
                "fmi2DeSerializeFMUstate",
                (f.de_serialize_fmu_state)(n, bytes.as_ptr().cast(), 8, &mut s),
            ),
            (
                "fmi2GetDirectionalDerivative",
                (f.get_directional_derivative)(
                    n,
                    vr.as_ptr(),
                    1,
                    vr.as_ptr(),
                    1,
                    x.as_ptr(),
                    x.as_mut_ptr(),
                ),
            ),
            ("fmi2EnterEventMode", (f.enter_event_mode)(n)),
            ("fmi2NewDiscreteStates", (f.new_discrete_states)(n, &mut e)),
            (
                "fmi2EnterContinuousTimeMode",
                (f.enter_continuous_time_mode)(n),
            ),
            (
                "fmi2CompletedIntegratorStep",
                (f.completed_integrator_step)(n, 1, &mut b, &mut i[0]),
            ),
            ("fmi2SetTime", (f.set_time)(n, 0.0)),
            (
                "fmi2SetContinuousStates",
                (f.set_continuous_states)(n, x.as_ptr(), 1),
            ),
            (
                "fmi2GetDerivatives",
                (f.get_derivatives)(n, x.as_mut_ptr(), 1),
            ),
            (
                "fmi2GetEventIndicators",
                (f.get_event_indicators)(n, x.as_mut_ptr(), 1),
            ),
            (
                "fmi2GetContinuousStates",
                (f.get_continuous_states)(n, x.as_mut_ptr(), 1),
            ),
            (
                "fmi2GetNominalsOfContinuousStates",
                (f.get_nominals_of_continuous_states)(n, x.as_mut_ptr(), 1),
            ),
            (
                "fmi2SetRealInputDerivatives",
                (f.set_real_input_derivatives)(n, vr.as_ptr(), 1, i.as_ptr(), x.as_ptr()),
            ),
            (
                "fmi2GetRealOutputDerivatives",
                (f.get_real_output_derivatives)(n, vr.as_ptr(), 1, i.as_ptr(), x.as_mut_ptr()),
            ),
            ("fmi2DoStep", (f.do_step)(n, 0.0, 0.001, 1)),
            ("fmi2CancelStep", (f.cancel_step)(n)),
            ("fmi2GetStatus", (f.get_status)(n, 0, &mut st)),
            ("fmi2GetRealStatus", (f.get_real_status)(n, 2, &mut x[0])),
            (
                "fmi2GetIntegerStatus",
                (f.get_integer_status)(n, 0, &mut i[0]),
            ),
            ("fmi2GetBooleanStatus", (f.get_boolean_status)(n, 3, &mut b)),
            (
                "fmi2GetStringStatus",
                (f.get_string_status)(n, 1, &mut strp),
            ),
        ]
    }
}

/// Every FMI 3.0 function that takes an instance, called with a null
/// instance (and otherwise valid arguments for one element): the statuses,
/// by name.
fn null_instance_calls(f: &Fns3) -> Vec<(&'static str, Status)> {
    use std::ptr::{null, null_mut};
    let n: sys3::fmi3Instance = null_mut();
    let vr = [0u32];
    let (mut f64s, mut f32s) = ([0.0f64], [0.0f32]);
    let (mut i8s, mut u8s, mut i16s, mut u16s) = ([0i8], [0u8], [0i16], [0u16]);
    let (mut i32s, mut u32s, mut i64s, mut u64s) = ([0i32], [0u32], [0i64], [0u64]);
    let mut bools = [false];
    let mut strs: [sys3::fmi3String; 1] = [null()];
    let mut sizes = [0usize];
    let mut binaries: [sys3::fmi3Binary; 1] = [null()];
    let mut qualifiers = [0u32];
    let mut kinds = [0u32];
    let mut state: sys3::fmi3FMUState = null_mut();
    let mut size = 0usize;
    let bytes = [0u8; 8];
    let mut out = [0u8; 8];
    let (mut b1, mut b2, mut b3, mut b4, mut b5) = (false, false, false, false, false);
    let mut t = 0.0;
    // SAFETY: a null instance is detected first by every function; all
    // other arguments are valid for one element.
    let calls = unsafe {
        (f.free_instance)(n);
        vec![
            (
                "fmi3SetDebugLogging",
                (f.set_debug_logging)(n, false, 0, null()),
            ),
            (
                "fmi3EnterInitializationMode",
                (f.enter_initialization_mode)(n, false, 0.0, 0.0, false, 0.0),
            ),
            (
                "fmi3ExitInitializationMode",
                (f.exit_initialization_mode)(n),
            ),
            ("fmi3EnterEventMode", (f.enter_event_mode)(n)),
            ("fmi3Terminate", (f.terminate)(n)),
            ("fmi3Reset", (f.reset)(n)),
            (
                "fmi3GetFloat32",
                (f.get_float32)(n, vr.as_ptr(), 1, f32s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetFloat64",
                (f.get_float64)(n, vr.as_ptr(), 1, f64s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetInt8",
                (f.get_int8)(n, vr.as_ptr(), 1, i8s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetUInt8",
                (f.get_uint8)(n, vr.as_ptr(), 1, u8s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetInt16",
                (f.get_int16)(n, vr.as_ptr(), 1, i16s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetUInt16",
                (f.get_uint16)(n, vr.as_ptr(), 1, u16s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetInt32",
                (f.get_int32)(n, vr.as_ptr(), 1, i32s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetUInt32",
                (f.get_uint32)(n, vr.as_ptr(), 1, u32s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetInt64",
                (f.get_int64)(n, vr.as_ptr(), 1, i64s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetUInt64",
                (f.get_uint64)(n, vr.as_ptr(), 1, u64s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetBoolean",
                (f.get_boolean)(n, vr.as_ptr(), 1, bools.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetString",
                (f.get_string)(n, vr.as_ptr(), 1, strs.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetBinary",
                (f.get_binary)(
                    n,
                    vr.as_ptr(),
                    1,
                    sizes.as_mut_ptr(),
                    binaries.as_mut_ptr(),
                    1,
                ),
            ),
            (
                "fmi3GetClock",
                (f.get_clock)(n, vr.as_ptr(), 1, bools.as_mut_ptr()),
            ),
            (
                "fmi3SetFloat32",
                (f.set_float32)(n, vr.as_ptr(), 1, f32s.as_ptr(), 1),
            ),
            (
                "fmi3SetFloat64",
                (f.set_float64)(n, vr.as_ptr(), 1, f64s.as_ptr(), 1),
            ),
            (
                "fmi3SetInt8",
                (f.set_int8)(n, vr.as_ptr(), 1, i8s.as_ptr(), 1),
            ),
            (
                "fmi3SetUInt8",
                (f.set_uint8)(n, vr.as_ptr(), 1, u8s.as_ptr(), 1),
            ),
            (
                "fmi3SetInt16",
                (f.set_int16)(n, vr.as_ptr(), 1, i16s.as_ptr(), 1),
            ),
            (
                "fmi3SetUInt16",
                (f.set_uint16)(n, vr.as_ptr(), 1, u16s.as_ptr(), 1),
            ),
            (
                "fmi3SetInt32",
                (f.set_int32)(n, vr.as_ptr(), 1, i32s.as_ptr(), 1),
            ),
            (
                "fmi3SetUInt32",
                (f.set_uint32)(n, vr.as_ptr(), 1, u32s.as_ptr(), 1),
            ),
            (
                "fmi3SetInt64",
                (f.set_int64)(n, vr.as_ptr(), 1, i64s.as_ptr(), 1),
            ),
            (
                "fmi3SetUInt64",
                (f.set_uint64)(n, vr.as_ptr(), 1, u64s.as_ptr(), 1),
            ),
            (
                "fmi3SetBoolean",
                (f.set_boolean)(n, vr.as_ptr(), 1, bools.as_ptr(), 1),
            ),
            (
                "fmi3SetString",
                (f.set_string)(n, vr.as_ptr(), 1, strs.as_ptr(), 1),
            ),
            (
                "fmi3SetBinary",
                (f.set_binary)(n, vr.as_ptr(), 1, sizes.as_ptr(), binaries.as_ptr(), 1),
            ),
            (
                "fmi3SetClock",
                (f.set_clock)(n, vr.as_ptr(), 1, bools.as_ptr()),
            ),
            (
                "fmi3GetNumberOfVariableDependencies",
                (f.get_number_of_variable_dependencies)(n, 0, &mut size),
            ),
            (
                "fmi3GetVariableDependencies",
                (f.get_variable_dependencies)(
                    n,
                    0,
                    sizes.as_mut_ptr(),
                    u32s.as_mut_ptr(),
                    sizes.as_mut_ptr(),
                    kinds.as_mut_ptr(),
                    1,
                ),
            ),
            ("fmi3GetFMUState", (f.get_fmu_state)(n, &mut state)),
            ("fmi3SetFMUState", (f.set_fmu_state)(n, state)),
            ("fmi3FreeFMUState", (f.free_fmu_state)(n, &mut state)),
            (
                "fmi3SerializedFMUStateSize",
                (f.serialized_fmu_state_size)(n, state, &mut size),
            ),
            (
                "fmi3SerializeFMUState",
                (f.serialize_fmu_state)(n, state, out.as_mut_ptr(), 8),
            ),
            (
                "fmi3DeserializeFMUState",
                (f.deserialize_fmu_state)(n, bytes.as_ptr(), 8, &mut state),
            ),
            (
                "fmi3GetDirectionalDerivative",
                (f.get_directional_derivative)(
                    n,
                    vr.as_ptr(),
                    1,
                    vr.as_ptr(),
                    1,
                    f64s.as_ptr(),
                    1,
                    f64s.as_mut_ptr(),
                    1,
                ),
            ),
            (
                "fmi3GetAdjointDerivative",
                (f.get_adjoint_derivative)(
                    n,
                    vr.as_ptr(),
                    1,
                    vr.as_ptr(),
                    1,
                    f64s.as_ptr(),
                    1,
                    f64s.as_mut_ptr(),
                    1,
                ),
            ),
            (
                "fmi3EnterConfigurationMode",
                (f.enter_configuration_mode)(n),
            ),
            ("fmi3ExitConfigurationMode", (f.exit_configuration_mode)(n)),
            (
                "fmi3GetIntervalDecimal",
                (f.get_interval_decimal)(
                    n,
                    vr.as_ptr(),
                    1,
                    f64s.as_mut_ptr(),
                    qualifiers.as_mut_ptr(),
                ),
            ),
            (
                "fmi3GetIntervalFraction",
                (f.get_interval_fraction)(
                    n,
                    vr.as_ptr(),
                    1,
                    u64s.as_mut_ptr(),
                    u64s.as_mut_ptr(),
                    qualifiers.as_mut_ptr(),
                ),
            ),
            (
                "fmi3GetShiftDecimal",
                (f.get_shift_decimal)(n, vr.as_ptr(), 1, f64s.as_mut_ptr()),
            ),
            (
                "fmi3GetShiftFraction",
                (f.get_shift_fraction)(n, vr.as_ptr(), 1, u64s.as_mut_ptr(), u64s.as_mut_ptr()),
            ),
            (
                "fmi3SetIntervalDecimal",
                (f.set_interval_decimal)(n, vr.as_ptr(), 1, f64s.as_ptr()),
            ),
            (
                "fmi3SetIntervalFraction",
                (f.set_interval_fraction)(n, vr.as_ptr(), 1, u64s.as_ptr(), u64s.as_ptr()),
            ),
            (
                "fmi3SetShiftDecimal",
                (f.set_shift_decimal)(n, vr.as_ptr(), 1, f64s.as_ptr()),
            ),
            (
                "fmi3SetShiftFraction",
                (f.set_shift_fraction)(n, vr.as_ptr(), 1, u64s.as_ptr(), u64s.as_ptr()),
            ),
            (
                "fmi3EvaluateDiscreteStates",
                (f.evaluate_discrete_states)(n),
            ),
            (
                "fmi3UpdateDiscreteStates",
                (f.update_discrete_states)(n, &mut b1, &mut b2, &mut b3, &mut b4, &mut b5, &mut t),
            ),
            (
                "fmi3EnterContinuousTimeMode",
                (f.enter_continuous_time_mode)(n),
            ),
            (
                "fmi3CompletedIntegratorStep",
                (f.completed_integrator_step)(n, true, &mut b1, &mut b2),
            ),
            ("fmi3SetTime", (f.set_time)(n, 0.0)),
            (
                "fmi3SetContinuousStates",
                (f.set_continuous_states)(n, f64s.as_ptr(), 1),
            ),
            (
                "fmi3GetContinuousStateDerivatives",
                (f.get_continuous_state_derivatives)(n, f64s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetEventIndicators",
                (f.get_event_indicators)(n, f64s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetContinuousStates",
                (f.get_continuous_states)(n, f64s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetNominalsOfContinuousStates",
                (f.get_nominals_of_continuous_states)(n, f64s.as_mut_ptr(), 1),
            ),
            (
                "fmi3GetNumberOfEventIndicators",
                (f.get_number_of_event_indicators)(n, &mut size),
            ),
            (
                "fmi3GetNumberOfContinuousStates",
                (f.get_number_of_continuous_states)(n, &mut size),
            ),
            ("fmi3EnterStepMode", (f.enter_step_mode)(n)),
            (
                "fmi3GetOutputDerivatives",
                (f.get_output_derivatives)(n, vr.as_ptr(), 1, i32s.as_ptr(), f64s.as_mut_ptr(), 1),
            ),
            (
                "fmi3DoStep",
                (f.do_step)(n, 0.0, 1e-3, true, &mut b1, &mut b2, &mut b3, &mut t),
            ),
            (
                "fmi3ActivateModelPartition",
                (f.activate_model_partition)(n, 0, 0.0),
            ),
        ]
    };
    calls
        .into_iter()
        .map(|(name, s)| (name, s as Status))
        .collect()
}
