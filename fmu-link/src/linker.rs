//! Windows and macOS: build-fmu is the FMU crates' linker (rustc's
//! `-Clinker`), the real one in [`LINKER_VAR`]. It passes rustc's arguments
//! on with rustc's export list (the `.def` file for Windows,
//! `-exported_symbols_list` for macOS) less [`FOREIGN_EXPORT`], and names a
//! Mach-O dylib `@rpath/<id>.dylib` rather than by its build path.

use std::ffi::{OsStr, OsString};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus};

use crate::FOREIGN_EXPORT;

/// The variable that names the real linker (a command, maybe with
/// arguments); set, build-fmu links instead of building.
pub const LINKER_VAR: &str = "HELI_FMU_LINKER";

/// Whether a line of an export list names [`FOREIGN_EXPORT`] (a `.def`
/// file's `callback_log`, quoted or not; Mach-O's `_callback_log`).
fn names_foreign_export(line: &str) -> bool {
    let name = line.trim().trim_matches('"');
    name.strip_prefix('_').unwrap_or(name) == FOREIGN_EXPORT
}

/// A copy of the export list `list` in `dir` without the foreign name.
fn filtered(list: &Path, dir: &Path) -> Result<PathBuf, String> {
    let text = fs::read_to_string(list).map_err(|e| format!("{}: {e}", list.display()))?;
    let kept: String = text
        .lines()
        .filter(|l| !names_foreign_export(l))
        .flat_map(|l| [l, "\n"])
        .collect();
    let name = list
        .file_name()
        .ok_or_else(|| format!("{}: no file name", list.display()))?;
    let out = dir.join(name);
    fs::write(&out, kept).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out)
}

/// rustc's linker arguments `args` with each export list filtered into
/// `dir`, and a dylib's install name.
fn arguments(args: Vec<OsString>, dir: &Path) -> Result<Vec<OsString>, String> {
    let mut out = Vec::with_capacity(args.len() + 2);
    let (mut list_next, mut out_next) = (false, false);
    let (mut output, mut dylib) = (None, false);
    for a in args {
        let mut a = a;
        if list_next {
            a = filtered(Path::new(&a), dir)?.into_os_string();
            list_next = false;
        }
        if out_next {
            output = Some(PathBuf::from(&a));
            out_next = false;
        }
        match a.to_str() {
            Some("-exported_symbols_list") => list_next = true,
            Some("-o") => out_next = true,
            Some("-dylib") => dylib = true,
            Some(s) if s.starts_with("-Wl,") && s.ends_with(".def") => {
                let def = filtered(Path::new(&s["-Wl,".len()..]), dir)?;
                a = OsString::from(format!("-Wl,{}", def.display()));
            }
            _ => {}
        }
        out.push(a);
    }
    if let (true, Some(output)) = (dylib, output) {
        let stem = output
            .file_stem()
            .and_then(OsStr::to_str)
            .unwrap_or_default();
        let id = stem.strip_prefix("lib").unwrap_or(stem);
        out.push("-install_name".into());
        out.push(format!("@rpath/{id}.dylib").into());
    }
    Ok(out)
}

/// Link with the real linker `real` (a command, maybe with arguments) and
/// rustc's arguments `args`, the foreign name off the export lists; the
/// real linker's exit status.
pub fn link(real: &str, args: impl IntoIterator<Item = OsString>) -> Result<ExitStatus, String> {
    let mut words = real.split_whitespace();
    let program = words
        .next()
        .ok_or_else(|| format!("{LINKER_VAR} is empty"))?;
    let dir = std::env::temp_dir().join(format!("fmu-link-{}", std::process::id()));
    fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let result = arguments(args.into_iter().collect(), &dir).and_then(|args| {
        Command::new(program)
            .args(words)
            .args(args)
            .status()
            .map_err(|e| format!("cannot run the linker {program}: {e}"))
    });
    let _ = fs::remove_dir_all(&dir);
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lists_lose_the_foreign_name_and_a_dylib_gets_its_install_name() {
        let dir = std::env::temp_dir().join(format!("fmu-link-test-{}", std::process::id()));
        fs::create_dir_all(dir.join("in")).unwrap();
        let list = dir.join("in/list");
        fs::write(
            &list,
            "_fmi2DoStep\n_callback_log\n_heli_fmi2_model_description\n",
        )
        .unwrap();
        let def = dir.join("in/lib.def");
        fs::write(&def, "EXPORTS\n    fmi3DoStep\n    \"callback_log\"\n").unwrap();
        let args: Vec<OsString> = [
            "-dylib",
            "-exported_symbols_list",
            list.to_str().unwrap(),
            &format!("-Wl,{}", def.display()),
            "-o",
            "/x/y/libheli_plant.dylib",
        ]
        .map(OsString::from)
        .into();
        let out = arguments(args, &dir).unwrap();
        let out: Vec<&str> = out.iter().map(|a| a.to_str().unwrap()).collect();
        let filtered_list = dir.join("list");
        assert_eq!(out[2], filtered_list.to_str().unwrap());
        assert_eq!(
            fs::read_to_string(&filtered_list).unwrap(),
            "_fmi2DoStep\n_heli_fmi2_model_description\n"
        );
        assert_eq!(out[3], format!("-Wl,{}", dir.join("lib.def").display()));
        assert_eq!(
            fs::read_to_string(dir.join("lib.def")).unwrap(),
            "EXPORTS\n    fmi3DoStep\n"
        );
        assert_eq!(out[6..], ["-install_name", "@rpath/heli_plant.dylib"]);
        // The originals are untouched.
        assert!(fs::read_to_string(&list).unwrap().contains("callback_log"));
        fs::remove_dir_all(&dir).unwrap();
    }
}
