//! Reading a built FMU shared library the way a master does (dlopen): which
//! fmi2 symbols it exports, and the modelDescription.xml it carries. Used by
//! the packager to derive the XML from the very binary it ships.

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::Path;

/// Every function of the FMI 2.0 common, Model Exchange and Co-Simulation
/// interfaces.
pub const FMI2_FUNCTIONS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// A loaded shared library; closed on drop.
pub struct Library {
    handle: *mut c_void,
}

impl Library {
    pub fn open(path: &Path) -> Result<Library, String> {
        let c_path = CString::new(path.to_string_lossy().as_bytes()).map_err(|e| e.to_string())?;
        // SAFETY: `c_path` is a valid NUL-terminated string; dlopen has no
        // other preconditions. Loading runs no code of ours but static
        // initialisers, and Rust cdylibs have none.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            return Err(format!("dlopen {}: {}", path.display(), last_dl_error()));
        }
        Ok(Library { handle })
    }

    fn symbol(&self, name: &str) -> Option<*mut c_void> {
        let c_name = CString::new(name).ok()?;
        // SAFETY: `handle` is a live handle from dlopen and `c_name` a valid
        // C string.
        let sym = unsafe { libc::dlsym(self.handle, c_name.as_ptr()) };
        (!sym.is_null()).then_some(sym)
    }

    /// The fmi2 functions the library does not export.
    pub fn missing_fmi2_functions(&self) -> Vec<&'static str> {
        FMI2_FUNCTIONS
            .iter()
            .copied()
            .filter(|f| self.symbol(f).is_none())
            .collect()
    }

    /// The modelDescription.xml the library generates from its variable
    /// table (the `fmi2_layer_model_description` symbol of `export_fmu!`).
    pub fn model_description(&self) -> Result<String, String> {
        let sym = self
            .symbol("fmi2_layer_model_description")
            .ok_or("the library does not export fmi2_layer_model_description")?;
        // SAFETY: the symbol is the `extern "C" fn() -> *const c_char` emitted
        // by `export_fmu!`; the pointer has that type.
        let f: extern "C" fn() -> *const c_char = unsafe { std::mem::transmute(sym) };
        let text = f();
        if text.is_null() {
            return Err("the library returned no model description".into());
        }
        // SAFETY: the returned pointer is a NUL-terminated string owned by a
        // process-wide cache in the library, alive while it is loaded.
        let xml = unsafe { CStr::from_ptr(text) };
        xml.to_str().map(str::to_owned).map_err(|e| e.to_string())
    }
}

impl Drop for Library {
    fn drop(&mut self) {
        // SAFETY: `handle` came from dlopen and is closed once.
        unsafe {
            libc::dlclose(self.handle);
        }
    }
}

fn last_dl_error() -> String {
    // SAFETY: dlerror returns null or a valid C string describing the last
    // error of this thread.
    let e = unsafe { libc::dlerror() };
    if e.is_null() {
        "unknown error".into()
    } else {
        // SAFETY: non-null dlerror result is a NUL-terminated string.
        unsafe { CStr::from_ptr(e) }.to_string_lossy().into_owned()
    }
}
