//! Random FMI 2.0 call sequences against heli_controller, linked as an rlib so
//! libFuzzer sees its coverage (one FMU per binary: both export the same C
//! symbols). The interpreter is `fmi_master::fuzz`.
#![no_main]

use std::sync::OnceLock;

use fmi_master::raw::RawFmu;
use libfuzzer_sys::fuzz_target;

static FMU: OnceLock<RawFmu> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let fmu = FMU.get_or_init(|| RawFmu::linked2(fmi_master::linked_fns2!(heli_controller)));
    fmi_master::fuzz::run(fmu, data);
});
