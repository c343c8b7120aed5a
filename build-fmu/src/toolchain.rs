//! How this machine builds the FMU libraries for a platform: the Rust
//! target, the cross linker (MinGW, the Debian AArch64 GCC, ld64.lld
//! with zig's macOS stubs) and the environment of the cargo invocation.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use object::Architecture;

use crate::platform::{target_dir, Platform, AARCH64_LINUX, WINDOWS};
use crate::FMUS;

/// `Err` unless rustup has the standard library of `triple`.
fn rust_target(triple: &str) -> Result<(), String> {
    let installed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map_err(|e| format!("cannot run rustup: {e}"))?;
    if String::from_utf8_lossy(&installed.stdout)
        .lines()
        .any(|l| l.trim() == triple)
    {
        Ok(())
    } else {
        Err(format!(
            "the Rust target {triple} is not installed (rustup target add {triple})"
        ))
    }
}

/// The MinGW GCC include folder bindgen needs for the Windows target, or
/// why the Windows toolchain is not there.
pub fn windows_toolchain() -> Result<String, String> {
    rust_target(WINDOWS.triple.expect("a cross target"))?;
    let gcc = Command::new("x86_64-w64-mingw32-gcc")
        .arg("-print-libgcc-file-name")
        .output()
        .map_err(|_| "MinGW (x86_64-w64-mingw32-gcc) is not installed".to_string())?;
    let libgcc = PathBuf::from(String::from_utf8_lossy(&gcc.stdout).trim());
    let include = libgcc
        .parent()
        .map(|d| d.join("include"))
        .filter(|d| d.is_dir())
        .ok_or("the MinGW GCC include folder is not found")?;
    Ok(include.display().to_string())
}

/// The environment variable (name, value) that gives bindgen (fmi-sys) the
/// MinGW GCC include folder `include` when it generates for the Windows
/// target.
pub fn windows_bindgen_env(include: &str) -> (String, String) {
    let triple = WINDOWS.triple.expect("a cross target");
    (
        format!("BINDGEN_EXTRA_CLANG_ARGS_{}", triple.replace('-', "_")),
        format!("-I{include}"),
    )
}

/// Environment variables of a cargo build, (name, value).
pub type Env = Vec<(String, String)>;

/// `CARGO_TARGET_<TRIPLE>_<what>`, cargo's per-target setting.
fn cargo_target_var(triple: &str, what: &str) -> String {
    format!(
        "CARGO_TARGET_{}_{what}",
        triple.to_uppercase().replace('-', "_")
    )
}

/// The Debian cross GCC that links for AArch64 Linux (and compiles
/// fmi-sys's C shim, the `cc` crate's default for the target).
const AARCH64_GCC: &str = "aarch64-linux-gnu-gcc";

/// The environment of every cargo build for AArch64 Linux (the FMUs here,
/// the test master and tests: scripts/cargo-aarch64.sh).
fn aarch64_env() -> Env {
    let triple = AARCH64_LINUX.triple.expect("a cross target");
    vec![(cargo_target_var(triple, "LINKER"), AARCH64_GCC.into())]
}

pub fn aarch64_toolchain() -> Result<Env, String> {
    rust_target(AARCH64_LINUX.triple.expect("a cross target"))?;
    Command::new(AARCH64_GCC)
        .arg("--version")
        .output()
        .map_err(|_| format!("{AARCH64_GCC} is not installed (gcc-aarch64-linux-gnu)"))?;
    Ok(aarch64_env())
}

/// The host's `rust-lld`, shipped with every rustup toolchain.
fn rust_lld() -> Result<PathBuf, String> {
    let sysroot = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .args(["--print", "sysroot"])
        .output()
        .map_err(|e| format!("cannot run rustc: {e}"))?;
    let sysroot = PathBuf::from(String::from_utf8_lossy(&sysroot.stdout).trim());
    let rustlib = sysroot.join("lib/rustlib");
    fs::read_dir(&rustlib)
        .map_err(|e| format!("{}: {e}", rustlib.display()))?
        .flatten()
        .map(|d| d.path().join("bin/rust-lld"))
        .find(|p| p.is_file())
        .ok_or_else(|| format!("no rust-lld below {}", rustlib.display()))
}

/// `PATH` with the workspace's `.venv/bin` (zig, cargo-zigbuild from PyPI,
/// installed by scripts/setup.sh) in front.
fn venv_path(root: &Path) -> String {
    let venv = root.join(".venv/bin");
    match std::env::var("PATH") {
        Ok(p) => format!("{}:{p}", venv.display()),
        Err(_) => venv.display().to_string(),
    }
}

/// zig's `lib` folder (from `zig env`): the C compiler's own headers
/// (`include`) and libc stubs for macOS (`libc/darwin`).
fn zig_lib(root: &Path) -> Result<PathBuf, String> {
    let env = Command::new("python3")
        .args(["-m", "ziglang", "env"])
        .env("PATH", venv_path(root))
        .output()
        .map_err(|e| format!("cannot run zig: {e}"))?;
    let text = String::from_utf8_lossy(&env.stdout);
    let exe = text
        .lines()
        .find_map(|l| l.trim().strip_prefix(".zig_exe = \""))
        .and_then(|l| l.strip_suffix("\","))
        .ok_or("zig (PyPI ziglang in .venv) is not installed")?;
    Path::new(exe)
        .parent()
        .map(|d| d.join("lib"))
        .filter(|d| d.join("libc/darwin/libSystem.tbd").is_file() && d.join("include").is_dir())
        .ok_or_else(|| format!("zig beside {exe} has no lib/libc/darwin/libSystem.tbd"))
}

/// A macOS SDK as far as linking needs one: `usr/lib` holding the link-time
/// stand-in for libSystem that ld64.lld reads, zig's text stub (`.tbd`,
/// the symbols and install name of the real library, no code) less the
/// `arm64e.x1` targets lld does not know, also as libc.tbd and libm.tbd
/// (rustc links -lSystem -lc -lm; in Apple's SDK those two are the same
/// stub). Written below `target/`. It is the builds' `SDKROOT`: rustc then
/// passes it to lld as the system library root instead of asking Xcode's
/// `xcrun` for one (which this machine has not) and warning for each crate.
fn macos_sdk(root: &Path, zig_lib: &Path) -> Result<PathBuf, String> {
    let source = zig_lib.join("libc/darwin/libSystem.tbd");
    let text = fs::read_to_string(&source).map_err(|e| format!("{}: {e}", source.display()))?;
    let stub = without_unknown_targets(&text);
    let sdk = target_dir(root).join("macos-sdk");
    let lib = sdk.join("usr/lib");
    fs::create_dir_all(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
    for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
        let path = lib.join(name);
        if fs::read_to_string(&path).ok().as_deref() != Some(stub.as_str()) {
            fs::write(&path, &stub).map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    Ok(sdk)
}

/// `tbd` text without the `arm64e.x1-*` entries of its target lists (each
/// with the comma and blanks before it).
fn without_unknown_targets(tbd: &str) -> String {
    const UNKNOWN: &str = "arm64e.x1-";
    let mut out = String::with_capacity(tbd.len());
    let mut rest = tbd;
    while let Some(at) = rest.find(UNKNOWN) {
        let kept = rest[..at].trim_end_matches([' ', '\t']);
        out.push_str(kept.strip_suffix(',').unwrap_or(kept));
        let tail = &rest[at..];
        rest = &tail[tail.find([',', ' ', ']', '\n']).unwrap_or(tail.len())..];
    }
    out.push_str(rest);
    out
}

/// The oldest macOS a build is for (`MACOSX_DEPLOYMENT_TARGET`): Big Sur
/// for Apple silicon (its first), High Sierra for Intel Macs.
fn deployment_target(p: &Platform) -> &'static str {
    if p.arch == Architecture::Aarch64 {
        "11.0"
    } else {
        "10.13"
    }
}

/// build-fmu itself, the linker of the Windows and macOS builds (the real
/// one in `fmu_link::LINKER_VAR`): it links with rustc's export list less
/// fmi-sys's `callback_log` (`fmu_link::link`).
fn export_linker() -> Result<String, String> {
    std::env::current_exe()
        .map(|exe| exe.display().to_string())
        .map_err(|e| format!("cannot find build-fmu's own path (it links the FMUs): {e}"))
}

/// The environment of the macOS build of `p`: `cargo zigbuild` (zig
/// compiles fmi-sys's C shim and gives bindgen the headers), but linked by
/// ld64.lld through [`export_linker`], because zig's linker ignores
/// rustc's export list (it would export the whole Rust runtime); lld
/// honours it, names the dylib, and signs arm64 code ad hoc.
fn darwin_toolchain(root: &Path, p: &Platform) -> Result<Env, String> {
    let triple = p.triple.expect("a cross target");
    rust_target(triple)?;
    let zigbuild = Command::new("cargo-zigbuild")
        .arg("--version")
        .env("PATH", venv_path(root))
        .output();
    if !zigbuild.is_ok_and(|o| o.status.success()) {
        return Err("cargo-zigbuild (PyPI, in .venv) is not installed".into());
    }
    let zig_lib = zig_lib(root)?;
    let sdk = macos_sdk(root, &zig_lib)?;
    let lld = rust_lld()?;
    let flags = [
        format!("-Clinker={}", export_linker()?),
        "-Clinker-flavor=ld64.lld".into(),
    ];
    Ok(vec![
        ("PATH".into(), venv_path(root)),
        ("SDKROOT".into(), sdk.display().to_string()),
        (
            "MACOSX_DEPLOYMENT_TARGET".into(),
            deployment_target(p).into(),
        ),
        // bindgen's libclang finds no C headers for macOS without an SDK:
        // zig's (the compiler's own and its macOS libc headers) serve.
        (
            format!("BINDGEN_EXTRA_CLANG_ARGS_{triple}"),
            format!(
                "-isystem{} -isystem{}",
                zig_lib.join("include").display(),
                zig_lib.join("libc/include/any-darwin-any").display()
            ),
        ),
        (cargo_target_var(triple, "RUSTFLAGS"), flags.join(" ")),
        // rustc passes lld's `-flavor darwin` itself for this flavour.
        (fmu_link::LINKER_VAR.into(), lld.display().to_string()),
    ])
}

/// How this machine builds `p` (cargo's subcommand and environment), or
/// why it cannot.
pub fn toolchain(root: &Path, p: &Platform) -> Result<(&'static str, Env), String> {
    match p.fmi3 {
        "x86_64-linux" => Ok(("build", Vec::new())),
        "x86_64-windows" => {
            let triple = WINDOWS.triple.expect("a cross target");
            let (name, value) = windows_bindgen_env(&windows_toolchain()?);
            Ok((
                "build",
                vec![
                    (name, value),
                    (cargo_target_var(triple, "LINKER"), export_linker()?),
                    (fmu_link::LINKER_VAR.into(), "x86_64-w64-mingw32-gcc".into()),
                ],
            ))
        }
        "aarch64-linux" => Ok(("build", aarch64_toolchain()?)),
        _ => Ok(("zigbuild", darwin_toolchain(root, p)?)),
    }
}

/// One cargo invocation for all FMU crates for the platform.
pub fn cargo_build(
    root: &Path,
    p: &Platform,
    subcommand: &str,
    env: &[(String, String)],
) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(&cargo);
    cmd.current_dir(root)
        .args([subcommand, "--release", "--lib"]);
    if let Some(triple) = p.triple {
        cmd.args(["--target", triple]);
    }
    cmd.envs(env.iter().map(|(k, v)| (k, v)));
    for f in FMUS {
        cmd.args(["-p", f.package]);
    }
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    status
        .success()
        .then_some(())
        .ok_or_else(|| format!("cargo {subcommand} for {} failed: {status}", p.fmi3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stub_loses_only_the_targets_lld_does_not_know() {
        let tbd = "targets:         [ x86_64-macos, arm64e-macos, \n                   \
                   arm64e.x1-macos, arm64e.x1-maccatalyst ]\ninstall-name: '/usr/lib/libSystem.B.dylib'\n";
        assert_eq!(
            without_unknown_targets(tbd),
            "targets:         [ x86_64-macos, arm64e-macos, \n ]\n\
             install-name: '/usr/lib/libSystem.B.dylib'\n"
        );
    }
}
