//! Linux: a second version script makes [`FOREIGN_EXPORT`] local. LLVM's
//! lld, which rustc already uses for x86-64 Linux, merges it with rustc's
//! own (GNU ld refuses two), so the cross build for AArch64 links with lld
//! as well.

use std::path::PathBuf;

use crate::FOREIGN_EXPORT;

/// The build script of every FMU crate (`fn main() { fmu_link::build_script() }`).
pub fn build_script() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() != Ok("linux") {
        return;
    }
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let script = out.join("hide-foreign-exports.ver");
    std::fs::write(&script, format!("{{ local: {FOREIGN_EXPORT}; }};\n"))
        .expect("write the version script");
    println!(
        "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
        script.display()
    );
    // rustc's own lld (rustup ships it with every toolchain) behind the C
    // compiler driver, as rustc itself passes it for x86-64 Linux.
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let host = std::env::var("HOST").expect("cargo sets HOST");
    let sysroot = std::process::Command::new(rustc)
        .args(["--print", "sysroot"])
        .output()
        .expect("run rustc --print sysroot");
    let gcc_ld = PathBuf::from(String::from_utf8_lossy(&sysroot.stdout).trim())
        .join("lib/rustlib")
        .join(host)
        .join("bin/gcc-ld");
    if gcc_ld.join("ld.lld").is_file() {
        println!("cargo:rustc-cdylib-link-arg=-fuse-ld=lld");
        println!("cargo:rustc-cdylib-link-arg=-B{}", gcc_ld.display());
    }
}
