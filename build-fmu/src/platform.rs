//! The platforms the FMU binaries are built for: their archive folders in
//! FMI 2.0 and 3.0, Rust targets, library names and binary formats.

use std::path::{Path, PathBuf};

use fmi_master::raw::Version;
use object::{Architecture, BinaryFormat};

use crate::binary;

/// A platform the FMU binaries are built for.
pub struct Platform {
    /// the FMI 3.0 `binaries/` folder (platform tuple), also the platform's
    /// name in `HELI_FMU_PLATFORMS`
    pub fmi3: &'static str,
    /// the FMI 2.0 folder of its own binary (FMI 2.0's `darwin64` holds one
    /// universal binary of both macOS builds, see [`DARWIN64`]; FMI 2.0
    /// names no folder for AArch64 Linux)
    pub fmi2: Option<&'static str>,
    /// the Rust target, `None` for the host (x86-64 Linux)
    pub triple: Option<&'static str>,
    /// file name prefix and extension of a shared library
    pub prefix: &'static str,
    pub extension: &'static str,
    pub format: BinaryFormat,
    pub arch: Architecture,
}

pub const LINUX: Platform = Platform {
    fmi3: "x86_64-linux",
    fmi2: Some("linux64"),
    triple: None,
    prefix: "lib",
    extension: "so",
    format: BinaryFormat::Elf,
    arch: Architecture::X86_64,
};

pub const WINDOWS: Platform = Platform {
    fmi3: "x86_64-windows",
    fmi2: Some("win64"),
    triple: Some("x86_64-pc-windows-gnu"),
    prefix: "",
    extension: "dll",
    format: BinaryFormat::Pe,
    arch: Architecture::X86_64,
};

pub const AARCH64_LINUX: Platform = Platform {
    fmi3: "aarch64-linux",
    fmi2: None,
    triple: Some("aarch64-unknown-linux-gnu"),
    prefix: "lib",
    extension: "so",
    format: BinaryFormat::Elf,
    arch: Architecture::Aarch64,
};

pub const X86_64_DARWIN: Platform = Platform {
    fmi3: "x86_64-darwin",
    fmi2: None,
    triple: Some("x86_64-apple-darwin"),
    prefix: "lib",
    extension: "dylib",
    format: BinaryFormat::MachO,
    arch: Architecture::X86_64,
};

pub const AARCH64_DARWIN: Platform = Platform {
    fmi3: "aarch64-darwin",
    fmi2: None,
    triple: Some("aarch64-apple-darwin"),
    prefix: "lib",
    extension: "dylib",
    format: BinaryFormat::MachO,
    arch: Architecture::Aarch64,
};

/// Every platform, in the order of the archives' folders.
pub const PLATFORMS: [&Platform; 5] = [
    &LINUX,
    &WINDOWS,
    &AARCH64_LINUX,
    &X86_64_DARWIN,
    &AARCH64_DARWIN,
];

/// FMI 2.0's one macOS folder: tools look for `darwin64` on Intel and
/// Apple silicon alike (fmpy's `platform` is `darwin64` on both), so it
/// holds a universal binary of the two macOS builds.
pub const DARWIN64: &str = "darwin64";

impl Platform {
    /// Its binary's folder in an archive of `version`, if that version has
    /// one for it.
    pub fn folder(&self, version: Version) -> Option<&'static str> {
        match version {
            Version::Fmi2 => self.fmi2,
            Version::Fmi3 => Some(self.fmi3),
        }
    }

    /// Where cargo writes the library of `id`.
    pub fn built(&self, root: &Path, id: &str) -> PathBuf {
        let mut dir = target_dir(root);
        if let Some(t) = self.triple {
            dir.push(t);
        }
        dir.join("release")
            .join(format!("{}{id}.{}", self.prefix, self.extension))
    }

    /// What a binary of this platform for `id` must be.
    pub fn expected(&self, id: &str) -> binary::Expected {
        binary::Expected {
            format: self.format,
            arch: self.arch,
            id: id.to_owned(),
        }
    }
}

pub fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}
