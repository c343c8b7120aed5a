//! The FMI 3.0 C functions of the toy model (`fmi_core::toy`, shared with
//! the fmi2 suite), called directly: instantiation, the state machine, the
//! pointer and count checks, FMU states, and the symbols the packager reads.

use std::ffi::{c_void, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use fmi3::fmi_core::toy::{self, Toy, FAIL_INPUT, PANIC_INPUT};
use fmi3::fmi_core::{guid, Model};
use fmi3::sys::*;
use fmi3::time::TIME_VALUE_REFERENCE;

fmi3::export_fmu!(Toy);

const OK: fmi3Status = fmi3Status_fmi3OK;
const ERR: fmi3Status = fmi3Status_fmi3Error;

// ---- recording logger ------------------------------------------------------

#[derive(Default)]
struct Log(Mutex<Vec<(fmi3Status, String)>>);

impl Log {
    fn errors(&self) -> Vec<String> {
        let all = self.0.lock().unwrap();
        all.iter()
            .filter(|m| m.0 == ERR)
            .map(|m| m.1.clone())
            .collect()
    }
    fn last_error(&self) -> String {
        self.errors().pop().unwrap_or_default()
    }
}

unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    _category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: `env` is the `Log` given at instantiation; the message is a
    // valid C string for the call.
    let (log, msg) = unsafe {
        (
            &*(env as *const Log),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    log.0.lock().unwrap().push((status, msg));
}

fn token() -> CString {
    CString::new(guid::<Toy>()).unwrap()
}

/// A live Co-Simulation instance with its log; freed on drop.
struct Fmu {
    c: fmi3Instance,
    log: Box<Log>,
}

impl Fmu {
    fn try_new(name: &str, token: &CStr, event_mode_used: bool) -> (fmi3Instance, Box<Log>) {
        let log = Box::<Log>::default();
        let name = CString::new(name).unwrap();
        // SAFETY: valid strings and a live log environment.
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                false,
                event_mode_used,
                false,
                ptr::null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(record),
                None,
            )
        };
        (c, log)
    }

    fn new() -> Fmu {
        let (c, log) = Fmu::try_new("toy", &token(), false);
        assert!(!c.is_null(), "{:?}", log.errors());
        Fmu { c, log }
    }

    /// Instantiated, initialised, in Step Mode at t = 0.
    fn stepping() -> Fmu {
        let f = Fmu::new();
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0),
                OK
            );
            assert_eq!(fmi3ExitInitializationMode(f.c), OK);
        }
        f
    }

    fn get(&self, vr: u32) -> (fmi3Status, f64) {
        let mut v = [f64::NAN];
        // SAFETY: one reference, one value.
        let s = unsafe { fmi3GetFloat64(self.c, &vr, 1, v.as_mut_ptr(), 1) };
        (s, v[0])
    }

    fn set(&self, vr: u32, value: f64) -> fmi3Status {
        // SAFETY: one reference, one value.
        unsafe { fmi3SetFloat64(self.c, &vr, 1, &value, 1) }
    }

    fn step(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut events, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: every output pointer is a live local.
        let s = unsafe {
            fmi3DoStep(
                self.c,
                t,
                h,
                false,
                &mut events,
                &mut term,
                &mut early,
                &mut last,
            )
        };
        if s == OK {
            assert!(
                !events && !term && !early,
                "a synchronous step without events"
            );
        }
        (s, last)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the instance was made by fmi3InstantiateCoSimulation.
        unsafe { fmi3FreeInstance(self.c) }
    }
}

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

#[test]
fn fmu_state_rollback_and_serialization_are_bit_exact() {
    let f = Fmu::stepping();
    assert_eq!(f.set(toy::U, 2.0), OK);
    assert_eq!(f.step(0.0, 0.3).0, OK);
    let mut state: fmi3FMUState = ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: every pointer is a live local of the size given.
    unsafe {
        assert_eq!(fmi3GetFMUState(f.c, &mut state), OK);
        assert_eq!(fmi3SerializedFMUStateSize(f.c, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3SerializeFMUState(f.c, state, bytes.as_mut_ptr(), size),
            OK
        );
        let x = f.get(toy::X).1;
        assert_eq!(f.step(0.3, 0.3).0, OK);
        let x_later = f.get(toy::X).1;
        assert_eq!(fmi3SetFMUState(f.c, state), OK);
        assert_eq!(f.get(toy::X).1.to_bits(), x.to_bits());
        assert_eq!(f.step(0.3, 0.3).0, OK);
        assert_eq!(
            f.get(toy::X).1.to_bits(),
            x_later.to_bits(),
            "the same future"
        );
        // The bytes restore the same state into a second instance.
        let g = Fmu::stepping();
        let mut restored: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(g.c, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!(fmi3SetFMUState(g.c, restored), OK);
        assert_eq!(g.get(toy::X).1.to_bits(), x.to_bits());
        bytes[size - 1] ^= 1;
        let mut bad: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(g.c, bytes.as_ptr(), size, &mut bad),
            ERR
        );
        assert!(g.log.last_error().contains("checksum"));
        assert_eq!(fmi3FreeFMUState(g.c, &mut restored), OK);
        assert_eq!(fmi3FreeFMUState(f.c, &mut state), OK);
        assert!(state.is_null());
    }
}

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
