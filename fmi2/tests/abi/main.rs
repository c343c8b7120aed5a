//! The FMI 2.0 C functions of a toy model, called directly.
//!
//! The shared fixtures (allocation counter, recording logger, `Fmu`) are
//! here; the tests are by concept in the modules.

mod fmu_state;
mod instantiation;
mod model_description;
mod model_exchange;
mod state_machine;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use fmi2::export;
use fmi2::fmi_core::guid;
use fmi2::fmi_core::toy::{self, *};
use fmi2::fmi_core::{Instance, State};
use fmi2::model_description;
use fmi2::sys::*;

fmi2::export_fmu!(toy::Toy);

// ---- allocation counter (per thread) -----------------------------------------

struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}
// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(p, l) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocs() -> usize {
    ALLOCS.with(|c| c.get())
}

// ---- recording logger -----------------------------------------------------------

#[derive(Default)]
struct Log(Mutex<Vec<(fmi2Status, String, String)>>);

impl Log {
    fn all(&self) -> Vec<(fmi2Status, String, String)> {
        self.0.lock().unwrap().clone()
    }
    fn errors(&self) -> Vec<String> {
        self.all()
            .into_iter()
            .filter(|m| m.0 == fmi2Status_fmi2Error)
            .map(|m| m.2)
            .collect()
    }
    fn last_error(&self) -> String {
        self.errors().pop().unwrap_or_default()
    }
    fn clear(&self) {
        self.0.lock().unwrap().clear();
    }
}

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    // SAFETY: `env` is the `Log` given in `callbacks`; the strings are valid C
    // strings for the call.
    let (log, cat, msg) = unsafe {
        (
            &*(env as *const Log),
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    log.0.lock().unwrap().push((status, cat, msg));
}

type Variadic = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);
type Fixed =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);

fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    // SAFETY: the layer calls the logger with exactly the five fixed arguments
    // and no variadic ones; on the supported C ABIs (x86-64 SysV, AArch64)
    // fixed arguments are passed identically to a variadic and a non-variadic
    // function. Stable Rust cannot define a C-variadic function.
    let logger = unsafe { std::mem::transmute::<Fixed, Variadic>(record) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

const CS: fmi2Type = fmi2Type_fmi2CoSimulation;
const ME: fmi2Type = fmi2Type_fmi2ModelExchange;
const OK: fmi2Status = fmi2Status_fmi2OK;
const ERR: fmi2Status = fmi2Status_fmi2Error;

/// A live instance with its log; freed on drop.
struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `c` came from fmi2Instantiate and is freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

fn try_instantiate(
    ty: fmi2Type,
    name: Option<&str>,
    guid_s: Option<&str>,
    log: &Log,
    logging_on: bool,
) -> fmi2Component {
    let name = name.map(|n| CString::new(n).unwrap());
    let g = guid_s.map(|g| CString::new(g).unwrap());
    let cb = callbacks(log);
    // SAFETY: valid strings or null, callbacks alive for the call.
    unsafe {
        fmi2Instantiate(
            name.as_ref().map_or(ptr::null(), |n| n.as_ptr()),
            ty,
            g.as_ref().map_or(ptr::null(), |g| g.as_ptr()),
            ptr::null(),
            &cb,
            0,
            logging_on as fmi2Boolean,
        )
    }
}

impl Fmu {
    fn new(ty: fmi2Type) -> Fmu {
        let log = Box::<Log>::default();
        let c = try_instantiate(ty, Some("toy"), Some(&guid::<Toy>()), &log, false);
        assert!(!c.is_null(), "{:?}", log.all());
        Fmu { c, log }
    }
    /// Set up, initialized: StepComplete (CS) or EventMode (ME).
    fn ready(ty: fmi2Type) -> Fmu {
        let f = Fmu::new(ty);
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(f.c), OK);
            assert_eq!(fmi2ExitInitializationMode(f.c), OK, "{:?}", f.log.all());
        }
        f
    }
    fn state(&self) -> State {
        // SAFETY: `c` is a live `Instance<Toy>` (this binary's model).
        unsafe { (*(self.c as *const Instance<Toy>)).state() }
    }
    fn get(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        // SAFETY: one element each.
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &vr, 1, &mut v) },
            OK,
            "{:?}",
            self.log.all()
        );
        v
    }
    fn try_get(&self, vr: u32) -> fmi2Status {
        let mut v = 0.0;
        // SAFETY: one element each.
        unsafe { fmi2GetReal(self.c, &vr, 1, &mut v) }
    }
    fn set(&self, vr: &[u32], v: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), v.len());
        // SAFETY: arrays of `vr.len()` elements.
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
    /// Steps from `t0`, returning the bits of x, v, a after each.
    fn run(&self, t0: f64, n: usize, h: f64) -> Vec<[u64; 3]> {
        (0..n)
            .map(|i| {
                assert_eq!(self.step(t0 + i as f64 * h, h), OK, "{:?}", self.log.all());
                [
                    self.get(X).to_bits(),
                    self.get(V).to_bits(),
                    self.get(A).to_bits(),
                ]
            })
            .collect()
    }
}

/// Bring a fresh instance of `ty` into `state`.
fn in_state(ty: fmi2Type, state: State) -> Fmu {
    let f = Fmu::new(ty);
    // SAFETY: live instance.
    unsafe {
        match state {
            State::Instantiated => {}
            State::InitializationMode => assert_eq!(fmi2EnterInitializationMode(f.c), OK),
            _ => {
                assert_eq!(fmi2EnterInitializationMode(f.c), OK);
                assert_eq!(fmi2ExitInitializationMode(f.c), OK);
                match state {
                    State::ContinuousTimeMode => assert_eq!(fmi2EnterContinuousTimeMode(f.c), OK),
                    State::Terminated => assert_eq!(fmi2Terminate(f.c), OK),
                    State::Error => {
                        assert_eq!(f.set(&[U], &[FAIL_INPUT]), OK);
                        assert_eq!(f.step(0.0, 0.1), ERR);
                    }
                    _ => {}
                }
            }
        }
    }
    f.log.clear();
    assert_eq!(f.state(), state);
    f
}

#[allow(dead_code)]
fn _unused(_: *const c_char) {}
