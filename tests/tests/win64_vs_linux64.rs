//! The win64 binaries of the packaged FMUs against their linux64 binaries,
//! on the FMI 2.0 archives `dist/*.fmu`: the test master
//! `archive-master` built natively loads `binaries/linux64`, built for
//! x86_64-pc-windows-gnu and run under Wine (scripts/wine-runner.sh)
//! `binaries/win64`. What is flown and compared: see `cross`.
//!
//! The win64 master is `target/x86_64-pc-windows-gnu/release/archive-master.exe`,
//! built by `scripts/cargo-win64.sh build --release -p tests --bin archive-master`
//! (scripts/test.sh does). Without it, or without Wine, these tests fail
//! and say so; outside CI, `HELI_FMU_WINDOWS=0` marks them ignored, the
//! reason shown beside each in the test output (tests/build.rs).

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

use support::cross::{target_dir, Foreign};
use support::importer::workspace_root;

/// The win64 master; panics when it is not there.
fn win64_master() -> PathBuf {
    let exe = target_dir().join("x86_64-pc-windows-gnu/release/archive-master.exe");
    assert!(
        exe.is_file(),
        "{} not found: build it with `scripts/cargo-win64.sh build --release -p tests --bin \
         archive-master` (scripts/test.sh does; scripts/setup.sh installs the target, MinGW and \
         Wine); outside CI, HELI_FMU_WINDOWS=0 marks the win64 tests ignored instead",
        exe.display()
    );
    exe
}

fn under_wine(exe: &Path) -> Command {
    let mut c = Command::new(workspace_root().join("scripts/wine-runner.sh"));
    c.arg(exe);
    c
}

/// Wine's drive Z: is the Linux root.
fn wine_path(path: &Path) -> String {
    format!("Z:{}", path.display())
}

const WIN64: Foreign = Foreign {
    host_name: "Linux64",
    name: "Win64",
    archives: "",
    master: win64_master,
    runner: under_wine,
    path: wine_path,
};

#[test]
#[cfg_attr(no_win64, ignore = "HELI_FMU_WINDOWS=0: no win64 build to fly")]
fn co_simulation_0_60_s_agrees_on_both_platforms() {
    WIN64.fly_both("cs-HeliPlant", "HeliPlant", "cs", 60.0);
}

#[test]
#[cfg_attr(no_win64, ignore = "HELI_FMU_WINDOWS=0: no win64 build to fly")]
fn co_simulation_0_60_s_agrees_on_both_platforms_hifi() {
    WIN64.fly_both("cs-HeliPlantHiFi", "HeliPlantHiFi", "cs", 60.0);
}

#[test]
#[cfg_attr(no_win64, ignore = "HELI_FMU_WINDOWS=0: no win64 build to fly")]
fn model_exchange_0_10_s_agrees_on_both_platforms() {
    WIN64.fly_both("me-HeliPlant", "HeliPlant", "me", 10.0);
}

#[test]
#[cfg_attr(no_win64, ignore = "HELI_FMU_WINDOWS=0: no win64 build to fly")]
fn model_exchange_0_10_s_agrees_on_both_platforms_hifi() {
    WIN64.fly_both("me-HeliPlantHiFi", "HeliPlantHiFi", "me", 10.0);
}

#[test]
#[cfg_attr(no_win64, ignore = "HELI_FMU_WINDOWS=0: no win64 build to fly")]
fn fmu_states_cross_between_the_platforms() {
    WIN64.snapshots_cross("HeliPlant");
}

#[test]
#[cfg_attr(no_win64, ignore = "HELI_FMU_WINDOWS=0: no win64 build to fly")]
fn fmu_states_cross_between_the_platforms_hifi() {
    WIN64.snapshots_cross("HeliPlantHiFi");
}
