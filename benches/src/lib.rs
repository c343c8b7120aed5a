//! Shared plumbing of the benchmarks: where the built libraries are and the
//! quick-mode switch. The C-ABI master itself is the FMI layer's
//! `fmi_master::master` (all `unsafe` stays in the FMI layers).

use std::path::{Path, PathBuf};

pub use fmi_master::master::*;

/// The value after `name` in `args`, else `default` (the examples' flags).
pub fn arg(args: &[String], name: &str, default: &str) -> String {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .cloned()
        .unwrap_or_else(|| default.to_owned())
}

/// `BENCH_QUICK=1` (or any non-empty value other than `0`): tiny runs for CI.
pub fn quick() -> bool {
    std::env::var("BENCH_QUICK").is_ok_and(|v| !v.is_empty() && v != "0")
}

/// Where the built `.so` files are: `HELI_LIB_DIR`, else `target/release`
/// of this workspace.
pub fn lib_dir() -> PathBuf {
    match std::env::var_os("HELI_LIB_DIR") {
        Some(d) => PathBuf::from(d),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/release"),
    }
}

pub fn controller_path() -> PathBuf {
    lib_dir().join("libheli_controller.so")
}

pub fn plant_path() -> PathBuf {
    lib_dir().join("libheli_plant.so")
}

/// The benchmarks' Co-Simulation closed loop at 1 kHz on the two FMUs' C ABI,
/// coupled as a master couples them each step: plant fmi2GetReal p, v, R, ω →
/// controller fmi2SetReal → controller fmi2GetReal T_m, T_t, a_s, b_s → plant
/// fmi2SetReal → fmi2DoStep controller → fmi2DoStep plant.
pub struct ClosedLoop<'a> {
    controller: Instance<'a>,
    plant: Instance<'a>,
    meas: [f64; 18],
    cmd: [f64; 4],
    /// steps taken
    pub k: u64,
}

/// The closed loop's communication step.
pub const STEP: f64 = 1e-3;
const PLANT_MEASUREMENT: [u32; 18] = vr_range::<18>(200); // p, v, R, ω
const CONTROLLER_MEASUREMENT: [u32; 18] = vr_range::<18>(100);
const CONTROLLER_COMMAND: [u32; 4] = vr_range::<4>(200); // T_m, T_t, a_s, b_s
const PLANT_COMMAND: [u32; 4] = vr_range::<4>(100);

const fn vr_range<const N: usize>(first: u32) -> [u32; N] {
    let mut vrs = [0; N];
    let mut i = 0;
    while i < N {
        vrs[i] = first + i as u32;
        i += 1;
    }
    vrs
}

impl<'a> ClosedLoop<'a> {
    /// Both FMUs instantiated and initialised for [0, stop].
    pub fn new(controller: &'a Fmu, plant: &'a Fmu, stop: f64) -> Self {
        ClosedLoop {
            controller: controller.instantiate_initialised("controller", 0.0, stop),
            plant: plant.instantiate_initialised("plant", 0.0, stop),
            meas: [0.0; 18],
            cmd: [0.0; 4],
            k: 0,
        }
    }

    /// `n` communication steps.
    #[inline]
    pub fn steps(&mut self, n: u64) {
        for _ in 0..n {
            let t = self.k as f64 * STEP;
            self.plant.get_real(&PLANT_MEASUREMENT, &mut self.meas);
            self.controller
                .set_real(&CONTROLLER_MEASUREMENT, &self.meas);
            self.controller.get_real(&CONTROLLER_COMMAND, &mut self.cmd);
            self.plant.set_real(&PLANT_COMMAND, &self.cmd);
            self.controller.do_step(t, STEP);
            self.plant.do_step(t, STEP);
            self.k += 1;
        }
    }

    /// The plant's position now.
    pub fn position(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        self.plant.get_real(&PLANT_MEASUREMENT[..3], &mut p);
        p
    }
}
