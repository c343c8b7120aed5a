//! The recording logger of an instance: the FMI 2.0 `fmi2CallbackLogger`
//! and the FMI 3.0 `fmi3LogMessageCallback` both append to one [`Recorder`],
//! and the callbacks an instantiation passes ([`Callbacks`]).

use std::ffi::{c_char, c_void};
use std::sync::{Arc, Mutex};

use crate::codes::{Status, ERROR, WARNING};
use crate::library::lossy;
use crate::{sys2, sys3};

/// One message the FMU sent to the logger.
#[derive(Clone, Debug)]
pub struct Message {
    pub status: Status,
    pub category: String,
    pub text: String,
}

/// The recording logger of one instance.
#[derive(Default)]
pub struct Recorder(Mutex<Vec<Message>>);

impl Recorder {
    pub fn all(&self) -> Vec<Message> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
    /// The texts of the messages logged with `status`, in order.
    pub fn texts(&self, status: Status) -> Vec<String> {
        self.all()
            .into_iter()
            .filter(|m| m.status == status)
            .map(|m| m.text)
            .collect()
    }
    /// The texts of the errors, in order.
    pub fn errors(&self) -> Vec<String> {
        self.texts(ERROR)
    }
    /// The texts of the warnings, in order.
    pub fn warnings(&self) -> Vec<String> {
        self.texts(WARNING)
    }
    pub fn clear(&self) {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).clear();
    }
    pub fn len(&self) -> usize {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).len()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Appends one message to the recorder behind `env`.
///
/// # Safety
/// `env` is null or the `Recorder` of an instance's `Arc`, alive as long as
/// the instance (the `RawInstance` owns a clone of the `Arc`); the strings
/// are null or NUL-terminated.
unsafe fn push(env: *mut c_void, status: Status, category: *const c_char, message: *const c_char) {
    if env.is_null() {
        return;
    }
    // SAFETY: the function contract.
    let rec = unsafe { &*(env as *const Recorder) };
    let m = Message {
        status,
        category: lossy(category),
        text: lossy(message),
    };
    rec.0.lock().unwrap_or_else(|e| e.into_inner()).push(m);
}

unsafe extern "C" fn record(
    env: sys2::fmi2ComponentEnvironment,
    _name: sys2::fmi2String,
    status: Status,
    category: sys2::fmi2String,
    message: sys2::fmi2String,
) {
    // SAFETY: `env` is the recorder passed at instantiation.
    unsafe { push(env, status, category, message) }
}

/// The fmi3LogMessageCallback: the same recorder, without an instance name.
pub(crate) unsafe extern "C" fn record3(
    env: sys3::fmi3InstanceEnvironment,
    status: sys3::fmi3Status,
    category: sys3::fmi3String,
    message: sys3::fmi3String,
) {
    // SAFETY: `env` is the recorder passed at instantiation.
    unsafe { push(env, status as Status, category, message) }
}

type Fixed = unsafe extern "C" fn(
    sys2::fmi2ComponentEnvironment,
    sys2::fmi2String,
    Status,
    sys2::fmi2String,
    sys2::fmi2String,
);

/// Which callbacks an instantiation passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Callbacks {
    /// A recording logger (the normal case).
    Recording,
    /// A null `functions` pointer (FMI 3.0: a null logMessage).
    NullStruct,
    /// A struct whose logger is null (FMI 3.0: a null logMessage).
    NullLogger,
}

pub(crate) fn callbacks(rec: &Arc<Recorder>) -> sys2::fmi2CallbackFunctions {
    // SAFETY: the layer calls the logger with exactly the five fixed
    // arguments and no variadic ones (it formats in Rust and doubles every
    // '%'); on the supported C ABIs (x86-64 SysV and Windows, AArch64) fixed
    // arguments are passed identically to a variadic and a non-variadic
    // function. Stable Rust cannot define a C-variadic function.
    let logger = unsafe { std::mem::transmute::<Fixed, sys2::fmi2CallbackLogger>(record as Fixed) };
    sys2::fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: Arc::as_ptr(rec) as *mut c_void,
    }
}
