//! The AArch64 Linux binaries of the packaged FMUs against the x86-64 Linux
//! ones, on the FMI 3.0 archives `dist/fmi3/*.fmu` (FMI 2.0 has
//! no folder for AArch64 Linux): the test master `archive-master` built
//! natively loads `binaries/x86_64-linux`, built for
//! aarch64-unknown-linux-gnu and run under `qemu-aarch64 -L
//! /usr/aarch64-linux-gnu` `binaries/aarch64-linux`, each through the
//! binary's FMI 2.0 functions. What is flown and compared: see `cross`.
//!
//! The AArch64 master is
//! `target/aarch64-unknown-linux-gnu/release/archive-master`, built by
//! `scripts/cargo-aarch64.sh build --release -p tests --bin archive-master`
//! (scripts/test.sh does). Without it, or without QEMU, these tests fail
//! and say so; a `HELI_FMU_PLATFORMS` without `aarch64-linux` skips them
//! with a notice.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

use support::cross::{target_dir, Foreign};

/// The glibc of Debian's AArch64 cross toolchain (libc6-arm64-cross), where
/// QEMU finds the dynamic loader and libraries of AArch64 programs.
const SYSROOT: &str = "/usr/aarch64-linux-gnu";

/// The AArch64 master, `None` (after a notice) when the AArch64 build is
/// not asked for; panics when it should be there and is not.
fn aarch64_master() -> PathBuf {
    let exe = target_dir().join("aarch64-unknown-linux-gnu/release/archive-master");
    assert!(
        exe.is_file(),
        "{} not found: build it with `scripts/cargo-aarch64.sh build --release -p tests --bin \
         archive-master` (scripts/test.sh does; scripts/setup.sh installs the target, the cross \
         GCC and QEMU); outside CI, HELI_FMU_PLATFORMS without aarch64-linux marks these tests \
         ignored instead",
        exe.display()
    );
    exe
}

fn under_qemu(exe: &Path) -> Command {
    let mut c = Command::new("qemu-aarch64");
    c.args(["-L", SYSROOT]).arg(exe);
    c
}

fn same_path(path: &Path) -> String {
    path.display().to_string()
}

const AARCH64: Foreign = Foreign {
    host_name: "x86_64",
    name: "aarch64",
    archives: "fmi3",
    master: aarch64_master,
    runner: under_qemu,
    path: same_path,
};

#[test]
#[cfg_attr(
    no_aarch64,
    ignore = "HELI_FMU_PLATFORMS has no aarch64-linux: no aarch64 build to fly"
)]
fn co_simulation_0_60_s_agrees_on_both_architectures() {
    AARCH64.fly_both("cs-HeliPlant", "HeliPlant", "cs", 60.0);
}

#[test]
#[cfg_attr(
    no_aarch64,
    ignore = "HELI_FMU_PLATFORMS has no aarch64-linux: no aarch64 build to fly"
)]
fn co_simulation_0_60_s_agrees_on_both_architectures_hifi() {
    AARCH64.fly_both("cs-HeliPlantHiFi", "HeliPlantHiFi", "cs", 60.0);
}

#[test]
#[cfg_attr(
    no_aarch64,
    ignore = "HELI_FMU_PLATFORMS has no aarch64-linux: no aarch64 build to fly"
)]
fn model_exchange_0_10_s_agrees_on_both_architectures() {
    AARCH64.fly_both("me-HeliPlant", "HeliPlant", "me", 10.0);
}

#[test]
#[cfg_attr(
    no_aarch64,
    ignore = "HELI_FMU_PLATFORMS has no aarch64-linux: no aarch64 build to fly"
)]
fn model_exchange_0_10_s_agrees_on_both_architectures_hifi() {
    AARCH64.fly_both("me-HeliPlantHiFi", "HeliPlantHiFi", "me", 10.0);
}

#[test]
#[cfg_attr(
    no_aarch64,
    ignore = "HELI_FMU_PLATFORMS has no aarch64-linux: no aarch64 build to fly"
)]
fn fmu_states_cross_between_the_architectures() {
    AARCH64.snapshots_cross("HeliPlant");
}

#[test]
#[cfg_attr(
    no_aarch64,
    ignore = "HELI_FMU_PLATFORMS has no aarch64-linux: no aarch64 build to fly"
)]
fn fmu_states_cross_between_the_architectures_hifi() {
    AARCH64.snapshots_cross("HeliPlantHiFi");
}
