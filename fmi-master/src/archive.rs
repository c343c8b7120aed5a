//! Opening a packaged `.fmu` as a master does: the archive unzipped into a
//! folder of its own, its modelDescription.xml read, and the binary of the
//! platform this master was built for taken from `binaries/<platform>/`.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use fmi_core::hash::{fnv1a64, FNV_OFFSET};

use crate::model_description::attr;
use crate::raw::{InterfaceType, RawFmu, Version, CS};

/// The FMI 2.0 platform folder (`binaries/<folder>/`) and shared-library
/// extension of the platform this crate is built for, `None` on a platform
/// FMI 2.0 names no folder for (AArch64 Linux: its binaries are in the FMI
/// 3.0 archives only). Tools look for `darwin64` on both Mac architectures
/// (a universal binary).
pub const PLATFORM: Option<(&str, &str)> = if cfg!(all(target_os = "linux", target_arch = "x86_64"))
{
    Some(("linux64", "so"))
} else if cfg!(all(windows, target_arch = "x86_64")) {
    Some(("win64", "dll"))
} else if cfg!(target_os = "macos") {
    Some(("darwin64", "dylib"))
} else {
    None
};

/// The FMI 3.0 platform tuple (`binaries/<tuple>/`) of the platform this
/// crate is built for, `None` for one the FMUs here have no binary for.
pub const PLATFORM_TUPLE: Option<&str> = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
    Some("x86_64-linux")
} else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
    Some("aarch64-linux")
} else if cfg!(all(windows, target_arch = "x86_64")) {
    Some("x86_64-windows")
} else if cfg!(all(target_os = "macos", target_arch = "x86_64")) {
    Some("x86_64-darwin")
} else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
    Some("aarch64-darwin")
} else {
    None
};

/// The shared-library extension of this platform.
const EXTENSION: &str = if cfg!(windows) {
    "dll"
} else if cfg!(target_os = "macos") {
    "dylib"
} else {
    "so"
};

/// An unpacked `.fmu`.
pub struct Unpacked {
    /// The folder holding the archive's content.
    pub dir: PathBuf,
    /// The archive's modelDescription.xml.
    pub model_description: String,
}

impl Unpacked {
    /// The model identifier of the Co-Simulation (`CS`) or Model Exchange
    /// interface in the model description.
    pub fn model_identifier(&self, ty: InterfaceType) -> Result<&str, String> {
        let element = if ty == CS {
            "<CoSimulation"
        } else {
            "<ModelExchange"
        };
        let xml = &self.model_description;
        let tag = &xml[xml
            .find(element)
            .ok_or_else(|| format!("{}: no {element} element", self.dir.display()))?..];
        let tag = &tag[..tag.find('>').unwrap_or(tag.len())];
        attr(tag, "modelIdentifier")
            .ok_or_else(|| format!("{}: {element} has no modelIdentifier", self.dir.display()))
    }

    /// Whether the archive is an FMI 3.0 one (its model description says so).
    pub fn is_fmi3(&self) -> bool {
        self.model_description.contains("fmiVersion=\"3.0\"")
    }

    /// `binaries/<platform>/<modelIdentifier>.<extension>` of this platform
    /// for the interface `ty`: the FMI 2.0 folder, or in an FMI 3.0 archive
    /// the platform tuple.
    pub fn binary(&self, ty: InterfaceType) -> Result<PathBuf, String> {
        let folder = if self.is_fmi3() {
            PLATFORM_TUPLE.ok_or("FMI 3.0 names no platform tuple for this platform")?
        } else {
            PLATFORM
                .ok_or("FMI 2.0 names no binaries folder for this platform")?
                .0
        };
        let path = self
            .dir
            .join("binaries")
            .join(folder)
            .join(format!("{}.{EXTENSION}", self.model_identifier(ty)?));
        if path.is_file() {
            Ok(path)
        } else {
            Err(format!(
                "the FMU has no binaries/{folder} binary: {} is missing",
                path.display()
            ))
        }
    }

    /// The binary for the interface `ty`, loaded through the archive's FMI
    /// version with its model description (a master calls nothing but that
    /// version's functions).
    pub fn load(&self, ty: InterfaceType) -> Result<RawFmu, String> {
        let version = if self.is_fmi3() {
            Version::Fmi3
        } else {
            Version::Fmi2
        };
        RawFmu::load_with_model_description(&self.binary(ty)?, version, &self.model_description)
    }
}

/// Unpack `archive` into `<temp>/heli-fmu-<uid>/<file stem>-<hash of its
/// bytes>/` and read its model description. The root is this user's alone
/// (made mode 0700; refused if another user owns it or can enter it), so no
/// one else can put a binary where this master loads one. An archive of the
/// same bytes is unpacked once and its folder reused (a loaded DLL cannot be
/// overwritten on Windows, and test processes running side by side share the
/// folder), but only after its content is compared with the archive's, entry
/// by entry: a folder that differs (an earlier run cut short, an edit) is
/// unpacked anew. The content is unzipped into a staging folder in the root
/// first and renamed into place, so a reader never sees half an archive.
pub fn unpack(archive: &Path) -> Result<Unpacked, String> {
    let bytes = fs::read(archive).map_err(|e| format!("{}: {e}", archive.display()))?;
    let stem = archive
        .file_stem()
        .map_or("fmu".into(), |s| s.to_string_lossy().into_owned());
    let cannot = |e: String| format!("cannot unpack {}: {e}", archive.display());
    let hash = fnv1a64(FNV_OFFSET, &bytes);
    let mut zip =
        zip::ZipArchive::new(std::io::Cursor::new(bytes)).map_err(|e| cannot(e.to_string()))?;
    let root = private_temp_dir()?;
    let dir = root.join(format!("{stem}-{hash:016x}"));
    if !holds(&mut zip, &dir) {
        static STAGED: AtomicU64 = AtomicU64::new(0);
        let n = STAGED.fetch_add(1, Ordering::Relaxed);
        let staging = root.join(format!(".{stem}-{}-{n}", std::process::id()));
        let unzipped = unzip_into(&mut zip, &staging, &dir).map_err(cannot);
        // Gone after the rename; a leftover after a failure or a lost race.
        let _ = fs::remove_dir_all(&staging);
        unzipped?;
    }
    let xml_path = dir.join("modelDescription.xml");
    let model_description =
        fs::read_to_string(&xml_path).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    Ok(Unpacked {
        dir,
        model_description,
    })
}

/// This user's own folder in the temporary directory, for binaries to be
/// loaded (`private_root`).
pub fn private_temp_dir() -> Result<PathBuf, String> {
    private_root(&std::env::temp_dir())
}

/// `<temp>/heli-fmu-<uid>`, made if missing; an error naming it if it is
/// not a directory of this user's that no one else can enter.
fn private_root(temp: &Path) -> Result<PathBuf, String> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
        // SAFETY: geteuid takes nothing, cannot fail and touches no memory of ours.
        let uid = unsafe { libc::geteuid() };
        let root = temp.join(format!("heli-fmu-{uid}"));
        match fs::DirBuilder::new().mode(0o700).create(&root) {
            Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => {
                return Err(format!("{}: {e}", root.display()))
            }
            _ => {}
        }
        let meta = fs::symlink_metadata(&root).map_err(|e| format!("{}: {e}", root.display()))?;
        let refuse = |why: String| {
            Err(format!(
                "{} {why}: refusing to unpack FMUs into it (remove it, or set TMPDIR to a directory of your own)",
                root.display()
            ))
        };
        if !meta.is_dir() {
            return refuse("is not a directory (a symbolic link?)".into());
        }
        if meta.uid() != uid {
            return refuse(format!(
                "belongs to uid {}, not to this user (uid {uid})",
                meta.uid()
            ));
        }
        let mode = meta.permissions().mode() & 0o777;
        if mode & 0o077 != 0 {
            return refuse(format!("is open to other users (mode {mode:o})"));
        }
        Ok(root)
    }
    #[cfg(not(unix))]
    {
        // Windows: the temporary directory is the user's own (%LOCALAPPDATA%).
        let root = temp.join("heli-fmu");
        fs::create_dir_all(&root).map_err(|e| format!("{}: {e}", root.display()))?;
        Ok(root)
    }
}

/// Whether `dir` holds every entry of `zip` with the entry's bytes.
fn holds<R: std::io::Read + std::io::Seek>(zip: &mut zip::ZipArchive<R>, dir: &Path) -> bool {
    use std::io::Read;
    (0..zip.len()).all(|i| {
        let Ok(mut entry) = zip.by_index(i) else {
            return false;
        };
        let Some(name) = entry.enclosed_name() else {
            return false;
        };
        let path = dir.join(name);
        if entry.is_dir() {
            return path.is_dir();
        }
        let mut expected = Vec::with_capacity(entry.size() as usize);
        entry.read_to_end(&mut expected).is_ok() && fs::read(&path).is_ok_and(|got| got == expected)
    })
}

/// Unzip into `staging`, then rename that to `dir` (a folder of other
/// content there moved aside first). Another thread or process having put
/// the same content there first is fine, and is left as it is.
fn unzip_into<R: std::io::Read + std::io::Seek>(
    zip: &mut zip::ZipArchive<R>,
    staging: &Path,
    dir: &Path,
) -> Result<(), String> {
    zip.extract(staging).map_err(|e| e.to_string())?;
    if dir.exists() {
        // Another thread or process unpacked the same archive there since
        // `holds` was asked: keep it (its binaries may be loaded already).
        if holds(zip, dir) {
            return Ok(());
        }
        let aside = staging.with_extension("old");
        fs::rename(dir, &aside)
            .map_err(|e| format!("{} to {}: {e}", dir.display(), aside.display()))?;
        let _ = fs::remove_dir_all(&aside);
    }
    match fs::rename(staging, dir) {
        Err(_) if holds(zip, dir) => Ok(()),
        r => r.map_err(|e| format!("{} to {}: {e}", staging.display(), dir.display())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raw::ME;
    use std::io::Write;

    /// A `.fmu` of `entries` (name, content) in a file of its own; a unique
    /// entry makes its bytes, and so its unpacked folder, new on every run.
    fn archive(test: &str, entries: &[(&str, &str)]) -> PathBuf {
        let path = std::env::temp_dir().join(format!("{test}-{}.fmu", std::process::id()));
        let mut zip = zip::ZipWriter::new(fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored);
        let nonce = format!("{:?}", std::time::SystemTime::now());
        for (name, content) in entries
            .iter()
            .chain(&[("documentation/nonce", nonce.as_str())])
        {
            zip.start_file(*name, options).unwrap();
            zip.write_all(content.as_bytes()).unwrap();
        }
        zip.finish().unwrap();
        path
    }

    const XML: &str = r#"<fmiModelDescription fmiVersion="2.0">
  <ModelExchange modelIdentifier="toy_me"/>
  <CoSimulation modelIdentifier="toy_cs"/>
</fmiModelDescription>"#;

    #[test]
    fn unpacks_once_per_content_and_finds_this_platforms_binary() {
        let (folder, extension) = PLATFORM.expect("a platform FMI 2.0 names");
        let binary = format!("binaries/{folder}/toy_cs.{extension}");
        let path = archive(
            "unpack",
            &[("modelDescription.xml", XML), (&binary, "not really")],
        );
        let fmu = unpack(&path).unwrap();
        assert_eq!(fmu.model_description, XML);
        assert_eq!(fmu.model_identifier(CS).unwrap(), "toy_cs");
        assert_eq!(fmu.model_identifier(ME).unwrap(), "toy_me");
        let found = fmu.binary(CS).unwrap();
        assert_eq!(found, fmu.dir.join(&binary));
        assert_eq!(fs::read_to_string(&found).unwrap(), "not really");
        let missing = fmu.binary(ME).unwrap_err();
        assert!(
            missing.contains(&format!("no binaries/{folder} binary")),
            "{missing}"
        );
        // The same bytes again: the folder is reused, not unzipped anew.
        let extra = fmu.dir.join("documentation/extra");
        fs::write(&extra, "").unwrap();
        let again = unpack(&path).unwrap();
        assert_eq!(again.dir, fmu.dir);
        assert!(extra.is_file());
        // A binary put there since is not loaded: the folder is unpacked anew.
        fs::write(&found, "planted").unwrap();
        let again = unpack(&path).unwrap();
        assert_eq!(again.dir, fmu.dir);
        assert_eq!(
            fs::read_to_string(again.binary(CS).unwrap()).unwrap(),
            "not really"
        );
        fs::remove_file(&path).unwrap();
        fs::remove_dir_all(&fmu.dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn refuses_a_root_another_user_can_reach() {
        use std::os::unix::fs::PermissionsExt;
        let temp = std::env::temp_dir().join(format!("private-root-{}", std::process::id()));
        fs::create_dir_all(&temp).unwrap();
        // SAFETY: geteuid takes nothing, cannot fail and touches no memory of ours.
        let uid = unsafe { libc::geteuid() };
        let root = temp.join(format!("heli-fmu-{uid}"));
        assert_eq!(private_root(&temp).unwrap(), root);
        let mode = fs::metadata(&root).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o700);
        fs::set_permissions(&root, fs::Permissions::from_mode(0o755)).unwrap();
        let e = private_root(&temp).unwrap_err();
        assert!(
            e.contains("is open to other users (mode 755): refusing"),
            "{e}"
        );
        fs::remove_dir(&root).unwrap();
        let elsewhere = temp.join("elsewhere");
        fs::create_dir(&elsewhere).unwrap();
        std::os::unix::fs::symlink(&elsewhere, &root).unwrap();
        let e = private_root(&temp).unwrap_err();
        assert!(e.contains("is not a directory"), "{e}");
        fs::remove_file(&root).unwrap();
        if uid == 0 {
            // Root can make a folder another user's; anyone else cannot test that here.
            fs::create_dir(&root).unwrap();
            fs::set_permissions(&root, fs::Permissions::from_mode(0o700)).unwrap();
            std::os::unix::fs::chown(&root, Some(65534), None).unwrap();
            let e = private_root(&temp).unwrap_err();
            assert!(
                e.contains("belongs to uid 65534, not to this user (uid 0)"),
                "{e}"
            );
        }
        fs::remove_dir_all(&temp).unwrap();
    }

    #[test]
    fn finds_the_platform_tuple_folder_in_an_fmi3_archive() {
        let tuple = PLATFORM_TUPLE.expect("a platform the FMUs have binaries for");
        let xml = XML.replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"");
        let binary = format!("binaries/{tuple}/toy_cs.{EXTENSION}");
        // The FMI 2.0 folder, were it there, is not the one of FMI 3.0.
        let fmi2 = PLATFORM.map(|(folder, _)| format!("binaries/{folder}/toy_cs.{EXTENSION}"));
        let mut entries = vec![("modelDescription.xml", xml.as_str()), (&binary, "fmi3")];
        if let Some(f) = &fmi2 {
            entries.push((f, "fmi2"));
        }
        let path = archive("unpack3", &entries);
        let fmu = unpack(&path).unwrap();
        assert!(fmu.is_fmi3());
        let found = fmu.binary(CS).unwrap();
        assert_eq!(fs::read_to_string(&found).unwrap(), "fmi3");
        fs::remove_file(&path).unwrap();
        fs::remove_dir_all(&fmu.dir).unwrap();
    }

    #[test]
    fn refuses_what_is_no_fmu() {
        let path = std::env::temp_dir().join(format!("not-a-zip-{}.fmu", std::process::id()));
        fs::write(&path, "plain text").unwrap();
        let e = unpack(&path).err().expect("not a zip");
        assert!(e.starts_with("cannot unpack"), "{e}");
        fs::remove_file(&path).unwrap();
        let path = archive("no-xml", &[("binaries/linux64/x.so", "")]);
        let e = unpack(&path).err().expect("no model description");
        assert!(e.contains("modelDescription.xml"), "{e}");
        fs::remove_file(&path).unwrap();
        let path = archive(
            "no-cs",
            &[("modelDescription.xml", "<fmiModelDescription/>")],
        );
        let e = unpack(&path).unwrap().model_identifier(CS).unwrap_err();
        assert!(e.contains("no <CoSimulation element"), "{e}");
        fs::remove_file(&path).unwrap();
    }
}
