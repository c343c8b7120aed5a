//! A minimal Co-Simulation master (FMI 2.0 or 3.0, as [`Fmu::load`] is told)
//! over the exported C ABI of a built FMU shared library (loaded as a master
//! loads it), used by the benchmarks to time the FMUs exactly as a master
//! calls them: [`crate::raw`]'s calls with every status checked (a failure
//! panics with the function of the version in use and the FMU's logged
//! messages). The modelDescription.xml (GUID, value references) comes from
//! the binary.

use std::path::Path;

pub use crate::raw::Version;
use crate::raw::{RawFmu, RawInstance, RawState, Status, CS, OK};

/// One loaded FMU binary.
pub struct Fmu {
    raw: RawFmu,
}

impl Fmu {
    /// Load through the ABI of `version` (every FMU here exports both).
    pub fn load(path: &Path, version: Version) -> Fmu {
        let raw = RawFmu::load(path, version).unwrap_or_else(|e| {
            panic!("{e} (build it first: cargo build --release -p fmu-controller -p fmu-plant)")
        });
        Fmu { raw }
    }

    /// Load through the ABI of `version` with that version's
    /// modelDescription.xml `xml`, calling nothing but its functions (e.g.
    /// an older build of the same interface).
    pub fn load_with_model_description(path: &Path, version: Version, xml: &str) -> Fmu {
        let raw = RawFmu::load_with_model_description(path, version, xml)
            .unwrap_or_else(|e| panic!("{e} (build it first)"));
        Fmu { raw }
    }

    /// Value references of the variables with this causality, in XML order.
    pub fn vrs(&self, causality: &str) -> Vec<u32> {
        self.raw.vrs(causality)
    }

    /// Value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.raw.vr(name)
    }

    /// Instantiate for Co-Simulation, logging off.
    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        Instance(self.raw.instantiate(name, CS))
    }

    /// Instantiate, set up the experiment (start, stop), enter and exit
    /// initialisation mode, parameters at their defaults.
    pub fn instantiate_initialised(&self, name: &str, start: f64, stop: f64) -> Instance<'_> {
        let inst = self.instantiate(name);
        inst.setup_experiment(start, stop);
        inst.enter_initialization_mode();
        inst.exit_initialization_mode();
        inst
    }
}

/// A live instance; freed on drop.
pub struct Instance<'a>(RawInstance<'a>);

/// A saved FMU state of an [`Instance`]; pass it back to the same instance.
pub struct FmuState(RawState);

impl Instance<'_> {
    /// Panics unless `status` is OK, naming the function of the version in
    /// use: `[fmi2 name, fmi3 name]`.
    #[inline]
    fn check(&self, status: Status, names: [&str; 2]) {
        if status != OK {
            let what = match self.0.version() {
                Version::Fmi2 => names[0],
                Version::Fmi3 => names[1],
            };
            panic!("{what} returned status {status}: {:?}", self.0.log.errors());
        }
    }

    pub fn setup_experiment(&self, start: f64, stop: f64) {
        let status = self.0.setup_experiment(None, start, Some(stop));
        self.check(
            status,
            [
                "fmi2SetupExperiment",
                "the experiment for fmi3EnterInitializationMode",
            ],
        );
    }

    pub fn enter_initialization_mode(&self) {
        self.check(
            self.0.enter_initialization_mode(),
            ["fmi2EnterInitializationMode", "fmi3EnterInitializationMode"],
        );
    }

    pub fn exit_initialization_mode(&self) {
        self.check(
            self.0.exit_initialization_mode(),
            ["fmi2ExitInitializationMode", "fmi3ExitInitializationMode"],
        );
    }

    /// fmi2GetReal (fmi3GetFloat64) of `vrs` into the first `vrs.len()` elements of `values`.
    #[inline]
    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) {
        let status = self.0.get_real_raw(Some(vrs), vrs.len(), Some(values));
        self.check(status, ["fmi2GetReal", "fmi3GetFloat64"]);
    }

    /// fmi2SetReal (fmi3SetFloat64) of `vrs` from the first `vrs.len()` elements of `values`.
    #[inline]
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) {
        let status = self.0.set_real_raw(Some(vrs), vrs.len(), Some(values));
        self.check(status, ["fmi2SetReal", "fmi3SetFloat64"]);
    }

    /// fmi2GetRealOutputDerivatives (fmi3GetOutputDerivatives) of `vrs` at `orders`.
    #[inline]
    pub fn get_output_derivatives(&self, vrs: &[u32], orders: &[i32], values: &mut [f64]) {
        let status = self.0.get_output_derivatives(vrs, orders, values);
        self.check(
            status,
            ["fmi2GetRealOutputDerivatives", "fmi3GetOutputDerivatives"],
        );
    }

    /// fmi2SetRealInputDerivatives of `vrs` at `orders` (FMI 2.0 only).
    #[inline]
    pub fn set_input_derivatives(&self, vrs: &[u32], orders: &[i32], values: &[f64]) {
        let status = self.0.set_input_derivatives(vrs, orders, values);
        self.check(status, ["fmi2SetRealInputDerivatives", "(none in FMI 3.0)"]);
    }

    #[inline]
    pub fn do_step(&self, t: f64, h: f64) {
        self.check(self.0.do_step(t, h), ["fmi2DoStep", "fmi3DoStep"]);
    }

    /// fmi2GetFMUstate (fmi3GetFMUState) into `state` (allocated on first use, reused after).
    #[inline]
    pub fn get_state(&self, state: &mut Option<FmuState>) {
        let mut s = state.take().map_or_else(RawState::null, |s| s.0);
        self.check(
            self.0.get_fmu_state(Some(&mut s)),
            ["fmi2GetFMUstate", "fmi3GetFMUState"],
        );
        *state = Some(FmuState(s));
    }

    #[inline]
    pub fn set_state(&self, state: &FmuState) {
        self.check(
            self.0.set_fmu_state(Some(&state.0)),
            ["fmi2SetFMUstate", "fmi3SetFMUState"],
        );
    }

    pub fn free_state(&self, state: FmuState) {
        let mut s = state.0;
        self.check(
            self.0.free_fmu_state(Some(&mut s)),
            ["fmi2FreeFMUstate", "fmi3FreeFMUState"],
        );
    }
}
