//! A minimal FMI 2.0 Co-Simulation master over the exported C ABI of a built
//! FMU shared library (dlopen, as a master does), used by the benchmarks to
//! time the FMUs exactly as a master calls them. The raw symbol calls live
//! here, in the FMI layer, behind the safe [`Fmu`] / [`Instance`] API; the
//! modelDescription.xml (GUID, value references) comes from the binary via
//! [`Library`].

use std::ffi::{c_void, CString};
use std::path::Path;

use crate::library::Library;

pub mod fuzz;
pub mod raw;
use crate::sys;

type InstantiateFn = unsafe extern "C" fn(
    sys::fmi2String,
    sys::fmi2Type,
    sys::fmi2String,
    sys::fmi2String,
    *const sys::fmi2CallbackFunctions,
    sys::fmi2Boolean,
    sys::fmi2Boolean,
) -> sys::fmi2Component;
type FreeInstanceFn = unsafe extern "C" fn(sys::fmi2Component);
type SetupExperimentFn = unsafe extern "C" fn(
    sys::fmi2Component,
    sys::fmi2Boolean,
    f64,
    f64,
    sys::fmi2Boolean,
    f64,
) -> sys::fmi2Status;
type ComponentFn = unsafe extern "C" fn(sys::fmi2Component) -> sys::fmi2Status;
type GetRealFn = unsafe extern "C" fn(
    sys::fmi2Component,
    *const sys::fmi2ValueReference,
    usize,
    *mut f64,
) -> sys::fmi2Status;
type SetRealFn = unsafe extern "C" fn(
    sys::fmi2Component,
    *const sys::fmi2ValueReference,
    usize,
    *const f64,
) -> sys::fmi2Status;
type DoStepFn =
    unsafe extern "C" fn(sys::fmi2Component, f64, f64, sys::fmi2Boolean) -> sys::fmi2Status;
type GetStateFn =
    unsafe extern "C" fn(sys::fmi2Component, *mut sys::fmi2FMUstate) -> sys::fmi2Status;
type SetStateFn = unsafe extern "C" fn(sys::fmi2Component, sys::fmi2FMUstate) -> sys::fmi2Status;

/// A scalar variable of the model description.
#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub causality: String,
}

/// One loaded FMU binary: its fmi2 entry points, GUID and variables.
pub struct Fmu {
    handle: *mut c_void,
    // Keeps the layer's handle (used for the XML) open as long as ours.
    _library: Library,
    pub guid: CString,
    pub variables: Vec<Variable>,
    instantiate: InstantiateFn,
    free_instance: FreeInstanceFn,
    setup_experiment: SetupExperimentFn,
    enter_initialization_mode: ComponentFn,
    exit_initialization_mode: ComponentFn,
    get_real: GetRealFn,
    set_real: SetRealFn,
    do_step: DoStepFn,
    get_fmu_state: GetStateFn,
    set_fmu_state: SetStateFn,
    free_fmu_state: GetStateFn,
}

/// The callbacks handed to every instance: `fmi-sys`'s C logger, which
/// formats and forwards to the `log` facade; no logger is installed in the
/// benchmarks, so it discards (and it is only called on warnings/errors,
/// logging is off).
static CALLBACKS: CallbackCell = CallbackCell(sys::fmi2CallbackFunctions {
    logger: Some(sys::logger::callback_logger_handler),
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: std::ptr::null_mut(),
});

struct CallbackCell(sys::fmi2CallbackFunctions);
// SAFETY: the struct is immutable; its null environment pointer is never
// dereferenced by anyone.
unsafe impl Sync for CallbackCell {}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// The scalar variables of a modelDescription.xml (name, vr, causality).
pub fn parse_variables(xml: &str) -> Vec<Variable> {
    xml.split("<ScalarVariable")
        .skip(1)
        .filter_map(|chunk| {
            let tag = &chunk[..chunk.find('>')?];
            Some(Variable {
                name: attr(tag, "name")?.to_owned(),
                vr: attr(tag, "valueReference")?.parse().ok()?,
                causality: attr(tag, "causality").unwrap_or("local").to_owned(),
            })
        })
        .collect()
}

fn guid_of(xml: &str) -> Option<String> {
    let tag = &xml[xml.find("<fmiModelDescription")?..];
    attr(&tag[..tag.find('>')?], "guid").map(str::to_owned)
}

fn check(status: sys::fmi2Status, what: &str) {
    assert_eq!(
        status,
        sys::fmi2Status_fmi2OK,
        "{what} returned status {status}"
    );
}

impl Fmu {
    pub fn load(path: &Path) -> Fmu {
        let library = Library::open(path).unwrap_or_else(|e| {
            panic!("{e} (build it first: cargo build --release -p fmu-controller -p fmu-plant)")
        });
        let xml = library.model_description().expect("model description");
        let guid = CString::new(guid_of(&xml).expect("guid in the model description")).unwrap();
        let variables = parse_variables(&xml);
        let c_path = CString::new(path.to_string_lossy().as_bytes()).unwrap();
        // SAFETY: `c_path` is a valid C string; the library is already loaded
        // (by `Library::open`), so this only takes another reference to it.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        assert!(!handle.is_null(), "dlopen {}", path.display());
        let sym = |name: &str| -> *mut c_void {
            let c_name = CString::new(name).unwrap();
            // SAFETY: `handle` is a live dlopen handle, `c_name` a C string.
            let p = unsafe { libc::dlsym(handle, c_name.as_ptr()) };
            assert!(!p.is_null(), "{} does not export {name}", path.display());
            p
        };
        // SAFETY: (all transmutes below) each symbol is the `extern "C"`
        // function of that name emitted by `fmi2_layer::export_fmu!`, whose
        // signature is the FMI 2.0 one spelled by the matching `*Fn` type.
        unsafe {
            Fmu {
                instantiate: std::mem::transmute::<*mut c_void, InstantiateFn>(sym(
                    "fmi2Instantiate",
                )),
                free_instance: std::mem::transmute::<*mut c_void, FreeInstanceFn>(sym(
                    "fmi2FreeInstance",
                )),
                setup_experiment: std::mem::transmute::<*mut c_void, SetupExperimentFn>(sym(
                    "fmi2SetupExperiment",
                )),
                enter_initialization_mode: std::mem::transmute::<*mut c_void, ComponentFn>(sym(
                    "fmi2EnterInitializationMode",
                )),
                exit_initialization_mode: std::mem::transmute::<*mut c_void, ComponentFn>(sym(
                    "fmi2ExitInitializationMode",
                )),
                get_real: std::mem::transmute::<*mut c_void, GetRealFn>(sym("fmi2GetReal")),
                set_real: std::mem::transmute::<*mut c_void, SetRealFn>(sym("fmi2SetReal")),
                do_step: std::mem::transmute::<*mut c_void, DoStepFn>(sym("fmi2DoStep")),
                get_fmu_state: std::mem::transmute::<*mut c_void, GetStateFn>(sym(
                    "fmi2GetFMUstate",
                )),
                set_fmu_state: std::mem::transmute::<*mut c_void, SetStateFn>(sym(
                    "fmi2SetFMUstate",
                )),
                free_fmu_state: std::mem::transmute::<*mut c_void, GetStateFn>(sym(
                    "fmi2FreeFMUstate",
                )),
                handle,
                _library: library,
                guid,
                variables,
            }
        }
    }

    /// Value references of the variables with this causality, in XML order.
    pub fn vrs(&self, causality: &str) -> Vec<u32> {
        self.variables
            .iter()
            .filter(|v| v.causality == causality)
            .map(|v| v.vr)
            .collect()
    }

    /// Value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .vr
    }

    /// fmi2Instantiate (Co-Simulation, logging off).
    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        let c_name = CString::new(name).unwrap();
        // SAFETY: all strings are valid C strings alive for the call; the
        // callbacks are a static; the layer copies what it keeps.
        let c = unsafe {
            (self.instantiate)(
                c_name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                c"file:///nonexistent".as_ptr(),
                &CALLBACKS.0,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed");
        Instance { fmu: self, c }
    }

    /// fmi2Instantiate + fmi2SetupExperiment(start, stop) + enter/exit
    /// initialisation mode, parameters at their defaults.
    pub fn instantiate_initialised(&self, name: &str, start: f64, stop: f64) -> Instance<'_> {
        let inst = self.instantiate(name);
        inst.setup_experiment(start, stop);
        inst.enter_initialization_mode();
        inst.exit_initialization_mode();
        inst
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `handle` came from dlopen and is closed once; every
        // `Instance` borrows the `Fmu`, so none outlives it.
        unsafe {
            libc::dlclose(self.handle);
        }
    }
}

/// A live instance; freed on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    c: sys::fmi2Component,
}

/// A saved FMU state of an [`Instance`]; pass it back to the same instance.
pub struct FmuState(sys::fmi2FMUstate);

// SAFETY (every `unsafe` call in this impl): `self.c` is the live component
// returned by fmi2Instantiate of `self.fmu`, whose function pointers these
// are; slices are passed with their own lengths, and output buffers are at
// least as long as the value-reference slices (asserted).
impl Instance<'_> {
    pub fn setup_experiment(&self, start: f64, stop: f64) {
        // SAFETY: live component and buffers, see the impl comment.
        check(
            unsafe { (self.fmu.setup_experiment)(self.c, 0, 0.0, start, 1, stop) },
            "fmi2SetupExperiment",
        );
    }

    pub fn enter_initialization_mode(&self) {
        // SAFETY: live component and buffers, see the impl comment.
        check(
            unsafe { (self.fmu.enter_initialization_mode)(self.c) },
            "fmi2EnterInitializationMode",
        );
    }

    pub fn exit_initialization_mode(&self) {
        // SAFETY: live component and buffers, see the impl comment.
        check(
            unsafe { (self.fmu.exit_initialization_mode)(self.c) },
            "fmi2ExitInitializationMode",
        );
    }

    #[inline]
    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) {
        assert!(values.len() >= vrs.len());
        // SAFETY: live component and buffers, see the impl comment.
        check(
            unsafe { (self.fmu.get_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) },
            "fmi2GetReal",
        );
    }

    #[inline]
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) {
        assert!(values.len() >= vrs.len());
        // SAFETY: live component and buffers, see the impl comment.
        check(
            unsafe { (self.fmu.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) },
            "fmi2SetReal",
        );
    }

    #[inline]
    pub fn do_step(&self, t: f64, h: f64) {
        // SAFETY: live component, see the impl comment.
        let status = unsafe { (self.fmu.do_step)(self.c, t, h, 1) };
        check(status, "fmi2DoStep");
    }

    /// fmi2GetFMUstate into `state` (allocated on first use, reused after).
    #[inline]
    pub fn get_state(&self, state: &mut Option<FmuState>) {
        let mut s = state.take().map_or(std::ptr::null_mut(), |s| s.0);
        // SAFETY: live component and buffers, see the impl comment.
        check(
            unsafe { (self.fmu.get_fmu_state)(self.c, &mut s) },
            "fmi2GetFMUstate",
        );
        *state = Some(FmuState(s));
    }

    #[inline]
    pub fn set_state(&self, state: &FmuState) {
        // SAFETY: live component and buffers, see the impl comment.
        check(
            unsafe { (self.fmu.set_fmu_state)(self.c, state.0) },
            "fmi2SetFMUstate",
        );
    }

    pub fn free_state(&self, state: FmuState) {
        let mut s = state.0;
        // SAFETY: live component and buffers, see the impl comment.
        check(
            unsafe { (self.fmu.free_fmu_state)(self.c, &mut s) },
            "fmi2FreeFMUstate",
        );
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: `self.c` is live and freed exactly once, here.
        // SAFETY: live component and buffers, see the impl comment.
        unsafe { (self.fmu.free_instance)(self.c) }
    }
}
