//! An FMU binary and its instances over either version's function table
//! ([`crate::fns2`], [`crate::fns3`]): every function as a safe Rust call
//! that can also pass null pointers, zero counts and any scalar, for the
//! masters, the robustness tests and the fuzz drivers (`tests/`, `fuzz/`);
//! a call of an FMI 2.0-shaped name runs the FMI 3.0 counterpart on an FMU
//! driven through FMI 3.0. The binary is either loaded ([`RawFmu::load`], as a
//! master does, through `libloading`) or linked in as an rlib
//! ([`crate::linked_fns2!`], [`crate::linked_fns3!`]); either way only its
//! exported C symbols are called, through the function types of the FMI 2.0
//! and 3.0 headers (`fmi-sys`).
//!
//! The wrappers never lie about buffer sizes: a `Some(slice)` must hold at
//! least the count passed with it (asserted), so every call is within the FMI
//! contract except for null pointers, which the layer documents as detected
//! and answered with fmi2Error. A message logged by an instance is recorded
//! in its [`Recorder`]; the variables and token come from
//! [`crate::model_description`]. The Model Exchange calls are in
//! `model_exchange.rs`, on this module.

use std::cell::Cell;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::Path;
use std::ptr;
use std::sync::Arc;

/// The codes every call here takes or returns.
pub use crate::codes::{
    Component, InterfaceType, StateHandle, Status, CS, DISCARD, ERROR, ME, OK, WARNING,
};
use crate::fns2::Fns2;
use crate::fns3::Fns3;
use crate::library::{lossy, Library};
use crate::model_description::{self, Instantiation, Variable};
use crate::recorder::{callbacks, record3, Callbacks, Recorder};
pub use crate::version::Version;
use crate::{sys2, sys3};

type C = Component;

/// The functions of one ABI of a binary (every FMU here exports both).
/// One per loaded FMU, matched by reference: the size difference of the
/// tables costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy)]
pub enum Abi {
    Fmi2(Fns2),
    Fmi3(Fns3),
}

/// One FMU binary, loaded or linked, driven through one of its ABIs.
pub struct RawFmu {
    abi: Abi,
    /// Keeps a loaded binary loaded while its functions are in use.
    _library: Option<Library>,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0).
    pub guid: CString,
    pub xml: String,
    pub variables: Vec<Variable>,
    /// Start values by value reference (Real/Float64 and Integer/Int32).
    pub starts: Vec<(u32, f64)>,
    /// The value references of the Integer (FMI 3.0: Int32) variables.
    pub integers: Vec<u32>,
    pub n_states: usize,
    pub n_event_indicators: usize,
}

// SAFETY: the library and function pointers are immutable after loading, and
// the FMI functions are reentrant across instances (each instance is used by
// one thread at a time, enforced by `RawInstance: !Sync`).
unsafe impl Send for RawFmu {}
// SAFETY: as above.
unsafe impl Sync for RawFmu {}

impl RawFmu {
    /// The functions of `version` in the loaded `library`.
    fn abi_of(library: &Library, version: Version) -> Result<Abi, String> {
        Ok(match version {
            Version::Fmi2 => Abi::Fmi2(Fns2::from_library(library)?),
            Version::Fmi3 => Abi::Fmi3(Fns3::from_library(library)?),
        })
    }

    /// Load the FMU shared library at `path` through the ABI of `version`;
    /// the model description comes from the binary
    /// (`heli_fmi2_model_description`, `heli_fmi3_model_description`).
    pub fn load(path: &Path, version: Version) -> Result<RawFmu, String> {
        let library = Library::open(path)?;
        Self::new(Self::abi_of(&library, version)?, Some(library), None)
    }

    /// Load the FMU shared library at `path` through the ABI of `version`
    /// with that version's modelDescription.xml text `xml` (e.g. the
    /// checked-in one), without calling the binary's model description
    /// symbol, exactly as a master that calls nothing but the FMI functions.
    /// (That symbol caches the XML in a process-wide static of the library,
    /// which unloading cannot free: a one-off allocation per load that
    /// valgrind reports as lost.)
    pub fn load_with_model_description(
        path: &Path,
        version: Version,
        xml: &str,
    ) -> Result<RawFmu, String> {
        let library = Library::open(path)?;
        let abi = Self::abi_of(&library, version)?;
        Self::new(abi, Some(library), Some(xml.to_owned()))
    }

    /// The FMU crate linked into this binary, FMI 2.0 (see
    /// [`crate::linked_fns2!`]).
    pub fn linked2(f: Fns2) -> RawFmu {
        Self::new(Abi::Fmi2(f), None, None).expect("the linked FMU has a model description")
    }

    /// The FMU crate linked into this binary, FMI 3.0 (see
    /// [`crate::linked_fns3!`]).
    pub fn linked3(f: Fns3) -> RawFmu {
        Self::new(Abi::Fmi3(f), None, None).expect("the linked FMU has a model description")
    }

    fn new(abi: Abi, library: Option<Library>, xml: Option<String>) -> Result<RawFmu, String> {
        let xml = match xml {
            Some(x) => x,
            None => {
                let describe = match abi {
                    Abi::Fmi2(f) => f.model_description,
                    Abi::Fmi3(f) => f.model_description,
                }
                .ok_or("the FMU does not describe itself (no heli_fmi*_model_description)")?;
                // SAFETY: the model description symbol of `export_fmu!`: no
                // arguments, returns null or a string owned by the library.
                let p = unsafe { describe() };
                if p.is_null() {
                    return Err("the FMU returned no model description".into());
                }
                lossy(p)
            }
        };
        let Instantiation {
            token,
            n_states,
            n_event_indicators,
        } = model_description::instantiation(&xml)?;
        let guid = CString::new(token).map_err(|e| e.to_string())?;
        let variables = model_description::variables(&xml);
        let starts = variables
            .iter()
            .filter_map(|v| Some((v.vr, v.start.parse().ok()?)))
            .collect();
        let integers = variables
            .iter()
            .filter(|v| matches!(v.type_name.as_str(), "Integer" | "Int32"))
            .map(|v| v.vr)
            .collect();
        Ok(RawFmu {
            abi,
            _library: library,
            guid,
            variables,
            starts,
            integers,
            n_states,
            n_event_indicators,
            xml,
        })
    }

    /// The FMI version of the ABI this FMU is driven through.
    pub fn version_of_abi(&self) -> Version {
        match &self.abi {
            Abi::Fmi2(_) => Version::Fmi2,
            Abi::Fmi3(_) => Version::Fmi3,
        }
    }

    /// The function table this FMU is driven through.
    pub fn abi(&self) -> &Abi {
        &self.abi
    }

    /// The FMI 2.0 functions; panics for an FMU driven through FMI 3.0.
    pub fn fns2(&self) -> &Fns2 {
        match &self.abi {
            Abi::Fmi2(f) => f,
            Abi::Fmi3(_) => panic!("an FMI 3.0 FMU has no fmi2 function table"),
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

    /// This FMU's inputs that outputs of `from` of the same name feed, as a
    /// master connects by name: their value references, the index of each
    /// one's source among `from`'s outputs (XML order), and the names of
    /// the inputs nothing feeds.
    pub fn connect_from(&self, from: &RawFmu) -> (Vec<u32>, Vec<usize>, Vec<String>) {
        let outputs: Vec<&str> = from
            .variables
            .iter()
            .filter(|v| v.causality == "output")
            .map(|v| v.name.as_str())
            .collect();
        let (mut vrs, mut index, mut unconnected) = (Vec::new(), Vec::new(), Vec::new());
        for input in self.variables.iter().filter(|v| v.causality == "input") {
            match outputs.iter().position(|&o| o == input.name) {
                Some(i) => {
                    vrs.push(input.vr);
                    index.push(i);
                }
                None => unconnected.push(input.name.clone()),
            }
        }
        (vrs, index, unconnected)
    }

    /// Value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .vr
    }

    /// The start value of `vr` in the XML.
    pub fn start(&self, vr: u32) -> Option<f64> {
        self.starts.iter().find(|s| s.0 == vr).map(|s| s.1)
    }

    /// fmi2GetTypesPlatform; "default" for FMI 3.0, which has no such call.
    pub fn types_platform(&self) -> String {
        match &self.abi {
            // SAFETY: no arguments; returns a static C string.
            Abi::Fmi2(f) => lossy(unsafe { (f.get_types_platform)() }),
            Abi::Fmi3(_) => "default".into(),
        }
    }

    pub fn version(&self) -> String {
        match &self.abi {
            // SAFETY: no arguments; returns a static C string.
            Abi::Fmi2(f) => lossy(unsafe { (f.get_version)() }),
            // SAFETY: as above.
            Abi::Fmi3(f) => lossy(unsafe { (f.get_version)() }),
        }
    }

    /// Instantiate with any (possibly null) name, type and GUID or token;
    /// `None` if the FMU returned null. The messages logged during a failed
    /// instantiation are in `rec`. FMI 3.0 Co-Simulation is instantiated
    /// without event mode, early return or intermediate updates.
    pub fn instantiate_with(
        &self,
        name: Option<&CStr>,
        ty: InterfaceType,
        guid: Option<&CStr>,
        cb: Callbacks,
        logging_on: bool,
        rec: &Arc<Recorder>,
    ) -> Option<RawInstance<'_>> {
        let name = name.map_or(ptr::null(), CStr::as_ptr);
        let guid = guid.map_or(ptr::null(), CStr::as_ptr);
        let resources = c"file:///nonexistent".as_ptr();
        let c = match &self.abi {
            Abi::Fmi2(f) => {
                let functions = callbacks(rec);
                let mut no_logger = functions;
                no_logger.logger = None;
                let fp: *const sys2::fmi2CallbackFunctions = match cb {
                    Callbacks::Recording => &functions,
                    Callbacks::NullLogger => &no_logger,
                    Callbacks::NullStruct => ptr::null(),
                };
                // SAFETY: strings are null or valid C strings alive for the
                // call; the callbacks struct is alive for the call (the layer
                // copies it), and its environment (the recorder) is kept
                // alive by the instance.
                unsafe { (f.instantiate)(name, ty, guid, resources, fp, 0, logging_on as i32) }
            }
            Abi::Fmi3(f) => {
                let log: sys3::fmi3LogMessageCallback = match cb {
                    Callbacks::Recording => Some(record3),
                    Callbacks::NullLogger | Callbacks::NullStruct => None,
                };
                let env = Arc::as_ptr(rec) as *mut c_void;
                // SAFETY: as above; the resource path is never read.
                unsafe {
                    if ty == CS {
                        (f.instantiate_co_simulation)(
                            name,
                            guid,
                            resources,
                            false,
                            logging_on,
                            false,
                            false,
                            ptr::null(),
                            0,
                            env,
                            log,
                            None,
                        )
                    } else if ty == ME {
                        (f.instantiate_model_exchange)(
                            name, guid, resources, false, logging_on, env, log,
                        )
                    } else {
                        // FMI 3.0 has no type argument: an unknown type is
                        // an instantiation the master cannot make.
                        ptr::null_mut()
                    }
                }
            }
        };
        (!c.is_null()).then(|| RawInstance::new(self, c, rec.clone(), ty))
    }

    /// Instantiate with a recording logger, logging off; panics on null.
    pub fn instantiate(&self, name: &str, ty: InterfaceType) -> RawInstance<'_> {
        let rec = Arc::new(Recorder::default());
        let n = CString::new(name).expect("name without NUL");
        self.instantiate_with(
            Some(&n),
            ty,
            Some(&self.guid),
            Callbacks::Recording,
            false,
            &rec,
        )
        .unwrap_or_else(|| panic!("instantiation failed: {:?}", rec.all()))
    }
}
/// An FMU-state handle of either version (null until fmi2GetFMUstate /
/// fmi3GetFMUState or a deserialization fills it). Free it with
/// [`RawInstance::free_fmu_state`] on an instance of the same FMU, else it
/// leaks.
#[derive(Debug)]
pub struct RawState(StateHandle);

impl RawState {
    pub fn null() -> RawState {
        RawState(ptr::null_mut())
    }
    pub fn is_null(&self) -> bool {
        self.0.is_null()
    }
}

impl Default for RawState {
    fn default() -> Self {
        RawState::null()
    }
}

// SAFETY: an FMU state is plain data owned by whoever holds the handle.
unsafe impl Send for RawState {}

/// A live instance and its recording logger; freed on drop.
pub struct RawInstance<'a> {
    pub(crate) fmu: &'a RawFmu,
    pub(crate) c: C,
    pub log: Arc<Recorder>,
    pub fmu_type: InterfaceType,
    /// FMI 3.0 passes the experiment to fmi3EnterInitializationMode:
    /// [`RawInstance::setup_experiment`] keeps it here until then.
    experiment: Cell<(Option<f64>, f64, Option<f64>)>,
}

impl<'a> RawInstance<'a> {
    /// The instance `c` of `fmu` just instantiated, logging into `log`.
    pub(crate) fn new(fmu: &'a RawFmu, c: C, log: Arc<Recorder>, fmu_type: InterfaceType) -> Self {
        RawInstance {
            fmu,
            c,
            log,
            fmu_type,
            experiment: Cell::new((None, 0.0, None)),
        }
    }
}

// SAFETY: an FMI component may move between threads as long as one thread
// uses it at a time (`&mut`/`&` of one owner; `RawInstance` is not `Sync`
// because of the raw pointer and the `Cell`, and we do not implement it).
unsafe impl Send for RawInstance<'_> {}

pub(crate) fn ptr_of<T>(s: &Option<&[T]>, n: usize) -> *const T {
    match s {
        Some(s) => {
            assert!(s.len() >= n, "a buffer shorter than its count");
            s.as_ptr()
        }
        None => ptr::null(),
    }
}

pub(crate) fn mut_ptr_of<T>(s: &mut Option<&mut [T]>, n: usize) -> *mut T {
    match s {
        Some(s) => {
            assert!(s.len() >= n, "a buffer shorter than its count");
            s.as_mut_ptr()
        }
        None => ptr::null_mut(),
    }
}

pub(crate) fn out_ptr<T>(o: Option<&mut T>) -> *mut T {
    o.map_or(ptr::null_mut(), |r| r as *mut T)
}

/// FMI 3.0 Booleans for the FMI 2.0-shaped `i32` buffer `v` (null stays
/// null).
fn bools_of(v: &Option<&[i32]>) -> Option<Vec<bool>> {
    v.map(|v| v.iter().map(|&b| b != 0).collect())
}

/// Calls `f` of the ABI the FMU is driven through: `$two` with the FMI 2.0
/// table bound to `f`, `$three` with the FMI 3.0 one; both return a status.
macro_rules! dispatch {
    ($inst:expr, |$f:ident| $two:expr, |$g:ident| $three:expr) => {
        match $inst.fmu.abi() {
            $crate::raw::Abi::Fmi2($f) => $two,
            $crate::raw::Abi::Fmi3($g) => ($three) as $crate::raw::Status,
        }
    };
}
pub(crate) use dispatch;

// SAFETY (every `unsafe` call in this impl): `self.c` is the live component
// returned by the instantiate function of `self.fmu`, whose function
// pointers these are, used by this thread only; every buffer holds at least
// as many elements as its count (asserted by `ptr_of`/`mut_ptr_of`) or is
// null, which the layer detects; FMU state handles are null or were filled
// by this FMU.
impl RawInstance<'_> {
    pub fn fmu(&self) -> &RawFmu {
        self.fmu
    }

    /// The fmi2Component of an instance driven through FMI 2.0, for calls
    /// of the functions that have no wrapper here (the robustness
    /// fixtures); panics for an FMI 3.0 instance.
    pub fn component2(&self) -> sys2::fmi2Component {
        assert_eq!(
            self.version(),
            Version::Fmi2,
            "an FMI 3.0 instance has no fmi2Component"
        );
        self.c
    }

    /// The fmi3Instance of an instance driven through FMI 3.0; panics for
    /// an FMI 2.0 instance.
    pub fn instance3(&self) -> sys3::fmi3Instance {
        assert_eq!(
            self.version(),
            Version::Fmi3,
            "an FMI 2.0 instance has no fmi3Instance"
        );
        self.c
    }

    /// The FMI version of the ABI the instance runs.
    pub fn version(&self) -> Version {
        self.fmu.version_of_abi()
    }

    /// Free the instance now.
    pub fn free(self) {
        drop(self)
    }

    pub fn set_debug_logging(&self, on: bool, categories: Option<&[Option<&CStr>]>) -> Status {
        let v: Option<Vec<*const c_char>> = categories.map(|c| {
            c.iter()
                .map(|s| s.map_or(ptr::null(), CStr::as_ptr))
                .collect()
        });
        let n = v.as_ref().map_or(0, Vec::len);
        let p = v.as_ref().map_or(ptr::null(), |v| v.as_ptr());
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.set_debug_logging)(self.c, on as i32, n, p) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.set_debug_logging)(self.c, on, n, p) }
        )
    }

    /// Set debug logging on with `n` categories at a null array.
    pub fn set_debug_logging_null(&self, n: usize) -> Status {
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.set_debug_logging)(self.c, 1, n, ptr::null()) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.set_debug_logging)(self.c, true, n, ptr::null()) }
        )
    }

    /// fmi2SetupExperiment; FMI 3.0 has no such function, and the
    /// experiment is passed to fmi3EnterInitializationMode instead (OK here).
    pub fn setup_experiment(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe {
                (f.setup_experiment)(
                    self.c,
                    tol.is_some() as i32,
                    tol.unwrap_or(0.0),
                    start,
                    stop.is_some() as i32,
                    stop.unwrap_or(0.0),
                )
            },
            |_g| {
                self.experiment.set((tol, start, stop));
                OK
            }
        )
    }

    pub fn enter_initialization_mode(&self) -> Status {
        let (tol, start, stop) = self.experiment.get();
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.enter_initialization_mode)(self.c) },
            // SAFETY: see the impl comment.
            |g| unsafe {
                (g.enter_initialization_mode)(
                    self.c,
                    tol.is_some(),
                    tol.unwrap_or(0.0),
                    start,
                    stop.is_some(),
                    stop.unwrap_or(0.0),
                )
            }
        )
    }
    pub fn exit_initialization_mode(&self) -> Status {
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.exit_initialization_mode)(self.c) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.exit_initialization_mode)(self.c) }
        )
    }
    pub fn terminate(&self) -> Status {
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.terminate)(self.c) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.terminate)(self.c) }
        )
    }
    pub fn reset(&self) -> Status {
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.reset)(self.c) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.reset)(self.c) }
        )
    }

    /// fmi2GetReal / fmi3GetFloat64.
    #[inline]
    pub fn get_real_raw(&self, vr: Option<&[u32]>, n: usize, mut v: Option<&mut [f64]>) -> Status {
        let (a, b) = (ptr_of(&vr, n), mut_ptr_of(&mut v, n));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_real)(self.c, a, n, b) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_float64)(self.c, a, n, b, n) }
        )
    }
    /// fmi2GetInteger / fmi3GetInt32.
    pub fn get_integer_raw(
        &self,
        vr: Option<&[u32]>,
        n: usize,
        mut v: Option<&mut [i32]>,
    ) -> Status {
        let (a, b) = (ptr_of(&vr, n), mut_ptr_of(&mut v, n));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_integer)(self.c, a, n, b) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_int32)(self.c, a, n, b, n) }
        )
    }
    /// fmi2GetBoolean / fmi3GetBoolean (converted to `i32`).
    pub fn get_boolean_raw(
        &self,
        vr: Option<&[u32]>,
        n: usize,
        mut v: Option<&mut [i32]>,
    ) -> Status {
        let (a, b) = (ptr_of(&vr, n), mut_ptr_of(&mut v, n));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_boolean)(self.c, a, n, b) },
            |g| {
                let mut bools = v.as_ref().map(|v| vec![false; v.len()]);
                let p = bools.as_mut().map_or(ptr::null_mut(), |b| b.as_mut_ptr());
                // SAFETY: see the impl comment.
                let st = unsafe { (g.get_boolean)(self.c, a, n, p, n) };
                if let (Some(v), Some(bools)) = (v, bools) {
                    for (x, b) in v.iter_mut().zip(bools) {
                        *x = b as i32;
                    }
                }
                st
            }
        )
    }
    /// fmi2GetString / fmi3GetString.
    pub fn get_string_raw(
        &self,
        vr: Option<&[u32]>,
        n: usize,
        mut v: Option<&mut [*const c_char]>,
    ) -> Status {
        let (a, b) = (ptr_of(&vr, n), mut_ptr_of(&mut v, n));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_string)(self.c, a, n, b) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_string)(self.c, a, n, b, n) }
        )
    }
    /// fmi2SetReal / fmi3SetFloat64.
    #[inline]
    pub fn set_real_raw(&self, vr: Option<&[u32]>, n: usize, v: Option<&[f64]>) -> Status {
        let (a, b) = (ptr_of(&vr, n), ptr_of(&v, n));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.set_real)(self.c, a, n, b) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.set_float64)(self.c, a, n, b, n) }
        )
    }
    /// fmi2SetInteger / fmi3SetInt32.
    pub fn set_integer_raw(&self, vr: Option<&[u32]>, n: usize, v: Option<&[i32]>) -> Status {
        let (a, b) = (ptr_of(&vr, n), ptr_of(&v, n));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.set_integer)(self.c, a, n, b) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.set_int32)(self.c, a, n, b, n) }
        )
    }
    /// fmi2SetBoolean / fmi3SetBoolean (from `i32`).
    pub fn set_boolean_raw(&self, vr: Option<&[u32]>, n: usize, v: Option<&[i32]>) -> Status {
        let (a, b) = (ptr_of(&vr, n), ptr_of(&v, n));
        let bools = bools_of(&v);
        let p = bools.as_ref().map_or(ptr::null(), |b| b.as_ptr());
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.set_boolean)(self.c, a, n, b) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.set_boolean)(self.c, a, n, p, n) }
        )
    }
    /// fmi2SetString / fmi3SetString.
    pub fn set_string_raw(&self, vr: Option<&[u32]>, n: usize, v: Option<&[&CStr]>) -> Status {
        let strs: Option<Vec<*const c_char>> = v.map(|v| v.iter().map(|s| s.as_ptr()).collect());
        let a = ptr_of(&vr, n);
        let b = ptr_of(&strs.as_deref(), n);
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.set_string)(self.c, a, n, b) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.set_string)(self.c, a, n, b, n) }
        )
    }

    /// Get the Reals of `vrs` into `out` (same length).
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Status {
        assert_eq!(vrs.len(), out.len());
        self.get_real_raw(Some(vrs), vrs.len(), Some(out))
    }
    /// Set the Reals of `vrs` to `v` (same length).
    pub fn set_real(&self, vrs: &[u32], v: &[f64]) -> Status {
        assert_eq!(vrs.len(), v.len());
        self.set_real_raw(Some(vrs), vrs.len(), Some(v))
    }
    /// One Real, `Err(status)` if the call failed.
    pub fn real(&self, vr: u32) -> Result<f64, Status> {
        let mut v = [f64::NAN];
        match self.get_real(&[vr], &mut v) {
            OK => Ok(v[0]),
            s => Err(s),
        }
    }
    pub fn set_integer(&self, vrs: &[u32], v: &[i32]) -> Status {
        assert_eq!(vrs.len(), v.len());
        self.set_integer_raw(Some(vrs), vrs.len(), Some(v))
    }

    pub fn get_fmu_state(&self, s: Option<&mut RawState>) -> Status {
        let p = out_ptr(s.map(|s| &mut s.0));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_fmu_state)(self.c, p) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_fmu_state)(self.c, p) }
        )
    }
    pub fn set_fmu_state(&self, s: Option<&RawState>) -> Status {
        let p = s.map_or(ptr::null_mut(), |s| s.0);
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.set_fmu_state)(self.c, p) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.set_fmu_state)(self.c, p) }
        )
    }
    pub fn free_fmu_state(&self, s: Option<&mut RawState>) -> Status {
        let p = out_ptr(s.map(|s| &mut s.0));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.free_fmu_state)(self.c, p) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.free_fmu_state)(self.c, p) }
        )
    }
    pub fn serialized_fmu_state_size(
        &self,
        s: Option<&RawState>,
        size: Option<&mut usize>,
    ) -> Status {
        let p = s.map_or(ptr::null_mut(), |s| s.0);
        let n = out_ptr(size);
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.serialized_fmu_state_size)(self.c, p, n) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.serialized_fmu_state_size)(self.c, p, n) }
        )
    }
    /// Serialize into `buf` announcing `size <= buf.len()` bytes.
    pub fn serialize_fmu_state(
        &self,
        s: Option<&RawState>,
        mut buf: Option<&mut [u8]>,
        size: usize,
    ) -> Status {
        let p = s.map_or(ptr::null_mut(), |s| s.0);
        let b = mut_ptr_of(&mut buf, size);
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.serialize_fmu_state)(self.c, p, b.cast(), size) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.serialize_fmu_state)(self.c, p, b, size) }
        )
    }
    /// Deserialize the first `size <= bytes.len()` bytes.
    pub fn de_serialize_fmu_state(
        &self,
        bytes: Option<&[u8]>,
        size: usize,
        s: Option<&mut RawState>,
    ) -> Status {
        let b = ptr_of(&bytes, size);
        let p = out_ptr(s.map(|s| &mut s.0));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.de_serialize_fmu_state)(self.c, b.cast(), size, p) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.deserialize_fmu_state)(self.c, b, size, p) }
        )
    }

    /// The serialized bytes of the current state (get, size, serialize,
    /// free), `Err` with the failing status.
    pub fn serialized_state(&self) -> Result<Vec<u8>, Status> {
        let mut s = RawState::null();
        let r = (|| {
            let st = self.get_fmu_state(Some(&mut s));
            if st != OK {
                return Err(st);
            }
            let mut n = 0;
            let st = self.serialized_fmu_state_size(Some(&s), Some(&mut n));
            if st != OK {
                return Err(st);
            }
            let mut buf = vec![0u8; n];
            match self.serialize_fmu_state(Some(&s), Some(&mut buf), n) {
                OK => Ok(buf),
                st => Err(st),
            }
        })();
        if !s.is_null() {
            self.free_fmu_state(Some(&mut s));
        }
        r
    }

    /// fmi2GetDirectionalDerivative / fmi3GetDirectionalDerivative (seed
    /// and sensitivity as long as the knowns and unknowns).
    #[allow(clippy::too_many_arguments)]
    pub fn get_directional_derivative(
        &self,
        vu: Option<&[u32]>,
        nu: usize,
        vk: Option<&[u32]>,
        nk: usize,
        dvk: Option<&[f64]>,
        mut dvu: Option<&mut [f64]>,
    ) -> Status {
        let (a, b) = (ptr_of(&vu, nu), ptr_of(&vk, nk));
        let (d, e) = (ptr_of(&dvk, nk), mut_ptr_of(&mut dvu, nu));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_directional_derivative)(self.c, a, nu, b, nk, d, e) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_directional_derivative)(self.c, a, nu, b, nk, d, nk, e, nu) }
        )
    }

    /// fmi3GetAdjointDerivative (FMI 3.0 only): a seed per unknown, a
    /// result per known.
    pub fn get_adjoint_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        let Abi::Fmi3(g) = self.fmu.abi() else {
            panic!("FMI 2.0 has no adjoint derivatives")
        };
        let (u, k, s) = (unknowns.as_ptr(), knowns.as_ptr(), seed.as_ptr());
        let (nu, nk) = (unknowns.len(), knowns.len());
        // SAFETY: see the impl comment.
        let status = unsafe {
            (g.get_adjoint_derivative)(
                self.c,
                u,
                nu,
                k,
                nk,
                s,
                seed.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        status as Status
    }

    /// fmi2GetRealOutputDerivatives / fmi3GetOutputDerivatives.
    pub fn get_output_derivatives(&self, vrs: &[u32], orders: &[i32], out: &mut [f64]) -> Status {
        let (v, o, n) = (vrs.as_ptr(), orders.as_ptr(), vrs.len());
        let d = out.as_mut_ptr();
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_real_output_derivatives)(self.c, v, n, o, d) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_output_derivatives)(self.c, v, n, o, d, out.len()) }
        )
    }

    /// fmi2SetRealInputDerivatives (FMI 2.0 only: FMI 3.0 has none).
    pub fn set_input_derivatives(&self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Status {
        let (v, o, n) = (vrs.as_ptr(), orders.as_ptr(), vrs.len());
        // SAFETY: see the impl comment.
        unsafe { (self.fmu.fns2().set_real_input_derivatives)(self.c, v, n, o, values.as_ptr()) }
    }

    /// fmi2SetRealInputDerivatives (FMI 2.0 only).
    pub fn set_real_input_derivatives(
        &self,
        vr: Option<&[u32]>,
        n: usize,
        order: Option<&[i32]>,
        v: Option<&[f64]>,
    ) -> Status {
        let (a, b, d) = (ptr_of(&vr, n), ptr_of(&order, n), ptr_of(&v, n));
        // SAFETY: see the impl comment.
        unsafe { (self.fmu.fns2().set_real_input_derivatives)(self.c, a, n, b, d) }
    }
    /// fmi2GetRealOutputDerivatives / fmi3GetOutputDerivatives.
    pub fn get_real_output_derivatives(
        &self,
        vr: Option<&[u32]>,
        n: usize,
        order: Option<&[i32]>,
        mut v: Option<&mut [f64]>,
    ) -> Status {
        let (a, b, d) = (ptr_of(&vr, n), ptr_of(&order, n), mut_ptr_of(&mut v, n));
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_real_output_derivatives)(self.c, a, n, b, d) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_output_derivatives)(self.c, a, n, b, d, n) }
        )
    }
    /// fmi2DoStep / fmi3DoStep (its outputs dropped).
    #[inline]
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        match &self.fmu.abi {
            // SAFETY: see the impl comment.
            Abi::Fmi2(f) => unsafe { (f.do_step)(self.c, t, h, 1) },
            Abi::Fmi3(g) => {
                let (mut events, mut term, mut early, mut last) = (false, false, false, 0.0);
                // SAFETY: see the impl comment.
                let st = unsafe {
                    (g.do_step)(
                        self.c,
                        t,
                        h,
                        true,
                        &mut events,
                        &mut term,
                        &mut early,
                        &mut last,
                    )
                };
                st as Status
            }
        }
    }
    /// fmi3DoStep with null output pointers (FMI 3.0 only).
    pub fn do_step3_null_outputs(&self, t: f64, h: f64) -> Status {
        let Abi::Fmi3(g) = &self.fmu.abi else {
            panic!("fmi3DoStep on an FMI 2.0 instance");
        };
        let n = ptr::null_mut();
        // SAFETY: see the impl comment.
        (unsafe { (g.do_step)(self.c, t, h, true, n, n, n, ptr::null_mut()) }) as Status
    }
    /// fmi2CancelStep (FMI 2.0 only).
    pub fn cancel_step(&self) -> Status {
        // SAFETY: see the impl comment.
        unsafe { (self.fmu.fns2().cancel_step)(self.c) }
    }
    /// fmi2GetStatus (FMI 2.0 only).
    pub fn get_status(&self, kind: sys2::fmi2StatusKind, v: Option<&mut Status>) -> Status {
        // SAFETY: see the impl comment.
        unsafe { (self.fmu.fns2().get_status)(self.c, kind, out_ptr(v)) }
    }
    /// fmi2GetRealStatus (FMI 2.0 only).
    pub fn get_real_status(&self, kind: sys2::fmi2StatusKind, v: Option<&mut f64>) -> Status {
        // SAFETY: see the impl comment.
        unsafe { (self.fmu.fns2().get_real_status)(self.c, kind, out_ptr(v)) }
    }
    /// fmi2GetIntegerStatus (FMI 2.0 only).
    pub fn get_integer_status(&self, kind: sys2::fmi2StatusKind, v: Option<&mut i32>) -> Status {
        // SAFETY: see the impl comment.
        unsafe { (self.fmu.fns2().get_integer_status)(self.c, kind, out_ptr(v)) }
    }
    /// fmi2GetBooleanStatus (FMI 2.0 only).
    pub fn get_boolean_status(&self, kind: sys2::fmi2StatusKind, v: Option<&mut i32>) -> Status {
        // SAFETY: see the impl comment.
        unsafe { (self.fmu.fns2().get_boolean_status)(self.c, kind, out_ptr(v)) }
    }
    /// fmi2GetStringStatus (FMI 2.0 only).
    pub fn get_string_status(
        &self,
        kind: sys2::fmi2StatusKind,
        v: Option<&mut sys2::fmi2String>,
    ) -> Status {
        // SAFETY: see the impl comment.
        unsafe { (self.fmu.fns2().get_string_status)(self.c, kind, out_ptr(v)) }
    }

    /// The end of the last successful step: fmi2GetRealStatus(
    /// fmi2LastSuccessfulTime), or for FMI 3.0 (which has no status
    /// functions) the independent variable `time`; `None` if the call fails.
    pub fn last_successful_time(&self) -> Option<f64> {
        if self.version() == Version::Fmi3 {
            return self.real(self.fmu.vr("time")).ok();
        }
        let mut t = f64::NAN;
        (self.get_real_status(sys2::fmi2StatusKind_fmi2LastSuccessfulTime, Some(&mut t)) == OK)
            .then_some(t)
    }
}

impl Drop for RawInstance<'_> {
    fn drop(&mut self) {
        match &self.fmu.abi {
            // SAFETY: `self.c` is live and freed exactly once, here.
            Abi::Fmi2(f) => unsafe { (f.free_instance)(self.c) },
            // SAFETY: as above.
            Abi::Fmi3(g) => unsafe { (g.free_instance)(self.c) },
        }
    }
}
