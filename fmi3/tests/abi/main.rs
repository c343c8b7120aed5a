//! The FMI 3.0 C functions of the toy model (`fmi_core::toy`, shared with
//! the fmi2 suite), called directly.
//!
//! The shared fixtures (recording logger, `Fmu`) are here; the tests are by
//! concept in the modules, as fmi2's.

mod fmu_state;
mod instantiation;
mod model_description;
mod state_machine;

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
