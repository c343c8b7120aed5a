//! `build-fmu`: builds the FMU cdylibs in release mode for every platform
//! and packages every FMU twice, `dist/<Name>.fmu` (FMI 2.0:
//! `binaries/linux64`, `binaries/win64`, `binaries/darwin64` universal) and
//! `dist/fmi3/<Name>.fmu` (FMI 3.0: `binaries/x86_64-linux`,
//! `x86_64-windows`, `aarch64-linux`, `x86_64-darwin`, `aarch64-darwin`,
//! terminalsAndIcons; the FMI 2.0 archive carries the same file as a
//! resource, [`terminals_entry`]), plus the SSP systems `dist/HeliClosedLoop.ssp`
//! (controller + HeliPlant) and `dist/HeliClosedLoopHiFi.ssp` (the same
//! controller + HeliPlantHiFi), then checks what it wrote.
//!
//! One library per FMU serves both FMI versions. Its XML is read from the
//! built x86-64 Linux library itself (the FMI layers generate it from the
//! variable table), so archive and binary cannot disagree; it must also
//! equal the checked-in `modelDescription/<Name>.xml` and
//! `modelDescription/fmi3/` (`--bless` rewrites those after an intended
//! interface change). Every binary is checked as `binary::check` says:
//! architecture, exports, imports, and for macOS install name, minimum
//! version and code signature. One cargo invocation per platform builds all
//! FMU crates (`cargo zigbuild` for macOS). `HELI_FMU_PLATFORMS`
//! (comma-separated FMI 3.0 tuples) chooses the platforms; by default every
//! one this machine can build, with one line for each it cannot;
//! `--no-windows` / `HELI_FMU_WINDOWS=0` leaves Windows out. `--windows-env`
//! and `--env <tuple>` only print the environment any other cargo build for
//! that cross target needs.

mod archive;
mod binary;
mod macho;
mod platform;
mod ssp;
mod toolchain;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;

use fmi_master::fns2::FMI2_FUNCTIONS;
use fmi_master::fns3::FMI3_FUNCTIONS;
use fmi_master::library::Library;
use fmi_master::model_description;
use fmi_master::raw::Version;
use object::Architecture;

use crate::archive::{read_zip, write_zip};
use crate::platform::{
    Platform, AARCH64_DARWIN, DARWIN64, LINUX, PLATFORMS, WINDOWS, X86_64_DARWIN,
};
use crate::toolchain::{
    aarch64_toolchain, cargo_build, toolchain, windows_bindgen_env, windows_toolchain, Env,
};

/// One FMU this workspace ships.
pub struct FmuCrate {
    /// cargo package
    pub package: &'static str,
    /// modelIdentifier (= the cdylib's name)
    pub model_identifier: &'static str,
    /// archive name without `.fmu`
    pub name: &'static str,
    /// one line for the documentation page
    pub summary: &'static str,
}

pub const FMUS: &[FmuCrate] = &[
    FmuCrate {
        package: "fmu-controller",
        model_identifier: "heli_controller",
        name: "HeliController",
        summary: "The adaptive hierarchical trajectory-tracking controller of Zou (2015): \
                  position loop with adaptive bound estimate, command attitude by the minimum \
                  rotation principle, barrier-Lyapunov attitude loop, allocation to T_t, a_s, b_s.",
    },
    FmuCrate {
        package: "fmu-plant",
        model_identifier: "heli_plant",
        name: "HeliPlant",
        summary:
            "The model-scaled helicopter (X-Cell 60 data of Gavrilets 2003): 6-DOF rigid body \
                  with the full nonlinear main- and tail-rotor force and torque, eqs. (3)-(7) of \
                  Zou (2015), and an optional mass drop.",
    },
    FmuCrate {
        package: "fmu-plant-hifi",
        model_identifier: "heli_plant_hifi",
        name: "HeliPlantHiFi",
        summary: "A higher-fidelity X-Cell 60 with HeliPlant's whole interface: the same rigid \
                  body and rotor plus first-order tip-path-plane flapping (tau_e = 16/(gamma_fb \
                  Omega)), thrust lags and limits, fuselage drag with earth-frame wind inputs and \
                  seeded gusts, and seeded sensor noise and latency, each switched by a parameter.",
    },
];

struct Options {
    out: PathBuf,
    bless: bool,
    skip_build: bool,
    /// the platforms asked for by name (`HELI_FMU_PLATFORMS`), `None`:
    /// every platform this machine can build
    platforms: Option<Vec<String>>,
    windows: bool,
    windows_env: bool,
    /// `--env TUPLE`: print the environment of a cargo build for it
    env_of: Option<String>,
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("build-fmu lives in the workspace")
        .to_path_buf()
}

/// Build the FMU libraries for every platform and package each FMU as an
/// FMI 2.0 and an FMI 3.0 archive (dist/, dist/fmi3/), plus the SSP systems;
/// check every binary and archive it writes.
#[derive(Parser, Debug)]
#[command(
    name = "build-fmu",
    version,
    after_help = "Environment: HELI_FMU_PLATFORMS=TUPLE,... builds those platforms only \
                  (FMI 3.0 tuples; x86_64-linux among them); HELI_FMU_WINDOWS=0 no Windows \
                  binaries."
)]
struct Cli {
    /// Where the archives go [default: the workspace's dist/].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Rewrite the checked-in modelDescription/ files and README tables
    /// from the code (after an intended interface change).
    #[arg(long)]
    bless: bool,
    /// Package the libraries built before, without building them.
    #[arg(long)]
    skip_build: bool,
    /// No Windows binaries (as HELI_FMU_WINDOWS=0).
    #[arg(long)]
    no_windows: bool,
    /// Only print the environment any other cargo build for Windows needs.
    #[arg(long, exclusive = true)]
    windows_env: bool,
    /// Only print the environment any other cargo build for this cross
    /// target needs.
    #[arg(long, value_name = "TUPLE", value_parser = ["aarch64-linux", "x86_64-windows"], exclusive = true)]
    env: Option<String>,
}

fn parse_options(root: &Path) -> Result<Options, String> {
    let cli = Cli::parse();
    let opts = Options {
        out: cli.out.unwrap_or_else(|| root.join("dist")),
        bless: cli.bless,
        skip_build: cli.skip_build,
        platforms: std::env::var("HELI_FMU_PLATFORMS")
            .ok()
            .filter(|v| !v.trim().is_empty())
            .map(|v| v.split(',').map(|p| p.trim().to_owned()).collect()),
        windows: !cli.no_windows && std::env::var("HELI_FMU_WINDOWS").map_or(true, |v| v != "0"),
        windows_env: cli.windows_env,
        env_of: cli.env,
    };
    if let Some(names) = &opts.platforms {
        for n in names {
            if !PLATFORMS.iter().any(|p| p.fmi3 == n) {
                return Err(format!(
                    "HELI_FMU_PLATFORMS: unknown platform {n:?} (known: {})",
                    PLATFORMS.map(|p| p.fmi3).join(", ")
                ));
            }
        }
        if !names.iter().any(|n| n == LINUX.fmi3) {
            return Err(format!(
                "HELI_FMU_PLATFORMS must include {}: the model descriptions are read from \
                 that build",
                LINUX.fmi3
            ));
        }
    }
    Ok(opts)
}

/// What one built library describes: its FMI 2.0 XML, FMI 3.0 XML and
/// terminalsAndIcons.xml, after checking it exports every fmi2 and fmi3
/// function (loaded as a master loads it, and in its export table).
struct Described {
    fmi2: String,
    fmi3: String,
    terminals: String,
}

impl Described {
    /// The model description of `version`.
    fn xml(&self, version: Version) -> &String {
        match version {
            Version::Fmi2 => &self.fmi2,
            Version::Fmi3 => &self.fmi3,
        }
    }
}

fn read_library(so: &Path) -> Result<Described, String> {
    let bytes = fs::read(so).map_err(|e| format!("{}: {e}", so.display()))?;
    binary::check_exports(
        &so.display().to_string(),
        &bytes,
        &[FMI2_FUNCTIONS, FMI3_FUNCTIONS],
    )?;
    let lib = Library::open(so)?;
    let missing: Vec<&str> = lib
        .missing(FMI2_FUNCTIONS)
        .into_iter()
        .chain(lib.missing(FMI3_FUNCTIONS))
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "{} does not export {}",
            so.display(),
            missing.join(", ")
        ));
    }
    Ok(Described {
        fmi2: lib.model_description()?,
        fmi3: lib.text("heli_fmi3_model_description")?,
        terminals: lib.text("heli_fmi3_terminals_and_icons")?,
    })
}

/// The documentation page of `fmu` for FMI `version`, its variables from
/// the FMI 2.0 `xml` (the same in both versions).
fn documentation(fmu: &FmuCrate, version: Version, platforms: &str, xml: &str) -> String {
    let mut rows = String::new();
    for v in model_description::variables(xml) {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            model_description::escape(&v.name),
            v.vr,
            v.causality,
            model_description::escape(&v.unit),
            model_description::escape(&v.start),
            model_description::escape(&v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{name}</title>\n\
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}td,th{{padding:2px 8px;border-bottom:1px solid #ddd;text-align:left}}</style>\n\
</head><body>\n<h1>{name}.fmu</h1>\n<p>{summary}</p>\n\
<p>FMI {version}, Co-Simulation and Model Exchange, modelIdentifier <code>{id}</code>, binaries \
for {platforms}. Built by HeliFMU (Rust). Frames: earth z up; body x forward, z up along the shaft; R maps body to earth, exchanged as \
R_11 &hellip; R_33 (row i, column j).</p>\n\
<p>Reference: Y. Zou, &ldquo;Adaptive trajectory tracking control approach for a model-scaled \
helicopter&rdquo;, Nonlinear Dynamics 83 (2016) 1513&ndash;1524, published online 2015. Parameters: V. Gavrilets, \
Autonomous aerobatic maneuvering of miniature helicopters, PhD thesis, MIT 2003.</p>\n\
<h2>Variables</h2>\n<table><tr><th>name</th><th>vr</th><th>causality</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n\
</body></html>\n",
        name = fmu.name,
        id = fmu.model_identifier,
        summary = fmu.summary,
        version = version.number(),
    )
}

/// The binaries of one archive: (entry name, bytes, what it must be: the
/// platform of a thin binary, `None` for the universal `darwin64`).
type Binaries<'a> = Vec<(String, &'a [u8], Option<&'a Platform>)>;

/// The binaries of `id` in an archive of FMI `version`, from the thin
/// builds `built`: FMI 3.0 has a folder per platform, FMI 2.0 linux64,
/// win64 and one universal darwin64 made of both macOS builds.
fn archive_binaries<'a>(
    version: Version,
    id: &str,
    built: &'a [(&'a Platform, Vec<u8>)],
    universal: Option<&'a [u8]>,
) -> Binaries<'a> {
    let mut out: Binaries<'a> = Vec::new();
    for (p, bytes) in built {
        if let Some(folder) = p.folder(version) {
            let name = format!("binaries/{folder}/{id}.{}", p.extension);
            out.push((name, bytes, Some(*p)));
        }
    }
    if let (Version::Fmi2, Some(bytes)) = (version, universal) {
        out.push((format!("binaries/{DARWIN64}/{id}.dylib"), bytes, None));
    }
    out
}

/// Every check of one binary of the archive (see [`binary::check`]); the
/// universal darwin64 must hold exactly an x86_64 and an arm64 slice, each
/// passing the checks of its macOS platform. One line per binary.
fn check_binary(
    what: &str,
    id: &str,
    bytes: &[u8],
    platform: Option<&Platform>,
) -> Result<String, String> {
    let required: &[&[&str]] = &[FMI2_FUNCTIONS, FMI3_FUNCTIONS];
    if let Some(p) = platform {
        return binary::check(what, bytes, &p.expected(id), required);
    }
    let slices = macho::slices(bytes).map_err(|e| format!("{what}: {e}"))?;
    let arches: Vec<Architecture> = slices.iter().map(|(a, _)| *a).collect();
    if arches != [Architecture::X86_64, Architecture::Aarch64] {
        return Err(format!(
            "{what} holds {arches:?}, not an x86_64 and an arm64 slice"
        ));
    }
    let mut lines = Vec::new();
    for ((arch, slice), p) in slices.iter().zip([&X86_64_DARWIN, &AARCH64_DARWIN]) {
        debug_assert_eq!(*arch, p.arch);
        lines.push(binary::check(
            &format!("{what} ({arch:?} slice)"),
            slice,
            &p.expected(id),
            required,
        )?);
    }
    Ok(format!("universal: {}", lines.join(" + ")))
}

/// Re-open the archive as a master would: the expected entries; the Linux
/// x86-64 binary loads from its extracted copy, exports everything and
/// describes itself with the archive's own XML; every binary passes
/// [`check_binary`] (its report lines are returned).
fn check_fmu(
    path: &Path,
    fmu: &FmuCrate,
    version: Version,
    described: &Described,
    binaries: &Binaries<'_>,
) -> Result<Vec<String>, String> {
    let id = fmu.model_identifier;
    let xml = described.xml(version);
    let entries = read_zip(path)?;
    let entry = |name: &str| {
        entries
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, data)| data.as_slice())
            .ok_or_else(|| format!("{} lacks {name}", path.display()))
    };
    if entry("modelDescription.xml")? != xml.as_bytes() {
        return Err(format!(
            "{}: the archived modelDescription.xml differs from the library's",
            path.display()
        ));
    }
    entry("documentation/index.html")?;
    if entry(terminals_entry(version))? != described.terminals.as_bytes() {
        return Err(format!(
            "{}: the archived {} differs",
            path.display(),
            terminals_entry(version)
        ));
    }
    let mut lines = Vec::new();
    for (name, _, platform) in binaries {
        let bytes = entry(name)?;
        let what = format!("{}:{name}", path.display());
        lines.push(format!(
            "{name}: {}",
            check_binary(&what, id, bytes, *platform)?
        ));
        if platform.is_none_or(|p| p.fmi3 != LINUX.fmi3) {
            continue;
        }
        // In this user's own folder: the copy is loaded, and a folder of this
        // predictable name in the shared temp directory could be another user's.
        let dir = fmi_master::archive::private_temp_dir()?.join(format!(
            "build-fmu-check-{id}-{}-{}",
            version.prefix(),
            std::process::id()
        ));
        fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        let copy = dir.join(format!("{id}.{}", LINUX.extension));
        fs::write(&copy, bytes).map_err(|e| e.to_string())?;
        let result = read_library(&copy).and_then(|from_binary| {
            let same = match version {
                Version::Fmi2 => from_binary.fmi2 == *xml,
                Version::Fmi3 => {
                    from_binary.fmi3 == *xml && from_binary.terminals == described.terminals
                }
            };
            same.then_some(())
                .ok_or_else(|| format!("{what} describes itself differently"))
        });
        let _ = fs::remove_dir_all(&dir);
        result?;
    }
    Ok(lines)
}

/// Where an archive of FMI `version` carries the buses (`heli_bus`, as
/// FMI 3.0's terminalsAndIcons.xml): FMI 3.0's own place, and for FMI 2.0,
/// which has no terminals, the same file under `resources/` (FMI 2.0 §2.4:
/// any files the FMU needs), where the runner reads the connection map.
fn terminals_entry(version: Version) -> &'static str {
    match version {
        Version::Fmi3 => "terminalsAndIcons/terminalsAndIcons.xml",
        Version::Fmi2 => "resources/terminalsAndIcons.xml",
    }
}

/// `text` is the checked-in file `rel` below `modelDescription/` (or, with
/// `--bless`, becomes it).
fn golden(root: &Path, opts: &Options, rel: &str, text: &str) -> Result<(), String> {
    let path = root.join("modelDescription").join(rel);
    match fs::read_to_string(&path) {
        Ok(existing) if existing == text => Ok(()),
        _ if opts.bless => {
            if let Some(dir) = path.parent() {
                fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            }
            fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("blessed  {}", path.display());
            Ok(())
        }
        Ok(_) => Err(format!(
            "{} differs from what the code generates; if the interface change is intended, \
             run `cargo run --release -p build-fmu -- --bless` and commit the file",
            path.display()
        )),
        Err(e) => Err(format!(
            "{}: {e} (run build-fmu with --bless to create it)",
            path.display()
        )),
    }
}

/// Both archives of `fmu`; the FMI 2.0 archive's path and XML (for the SSP
/// systems and the README).
fn package(
    root: &Path,
    opts: &Options,
    fmu: &FmuCrate,
    platforms: &[&Platform],
) -> Result<(PathBuf, String), String> {
    let id = fmu.model_identifier;
    let described = read_library(&LINUX.built(root, id))?;
    golden(root, opts, &format!("{}.xml", fmu.name), &described.fmi2)?;
    golden(
        root,
        opts,
        &format!("fmi3/{}.xml", fmu.name),
        &described.fmi3,
    )?;
    golden(
        root,
        opts,
        &format!("fmi3/{}.terminalsAndIcons.xml", fmu.name),
        &described.terminals,
    )?;
    let mut built = Vec::new();
    for p in platforms {
        let path = p.built(root, id);
        built.push((
            *p,
            fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?,
        ));
    }
    let darwin = |q: &Platform| built.iter().find(|(p, _)| p.fmi3 == q.fmi3);
    let universal = match (darwin(&X86_64_DARWIN), darwin(&AARCH64_DARWIN)) {
        (Some((_, x86)), Some((_, arm))) => Some(macho::universal(&[x86, arm])?),
        _ => None,
    };
    let mut fmi2_path = PathBuf::new();
    for version in Version::ALL {
        let dir = match version {
            Version::Fmi2 => opts.out.clone(),
            Version::Fmi3 => opts.out.join("fmi3"),
        };
        let xml = described.xml(version);
        fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let binaries = archive_binaries(version, id, &built, universal.as_deref());
        let folders = binaries
            .iter()
            .map(|(name, _, _)| name.split('/').nth(1).unwrap_or(name).to_owned())
            .collect::<Vec<_>>()
            .join(", ");
        let doc = documentation(fmu, version, &folders, &described.fmi2);
        let mut entries: Vec<(&str, &[u8])> = vec![
            ("modelDescription.xml", xml.as_bytes()),
            ("documentation/index.html", doc.as_bytes()),
            (terminals_entry(version), described.terminals.as_bytes()),
        ];
        for (name, bytes, _) in &binaries {
            entries.push((name.as_str(), bytes));
        }
        let path = dir.join(format!("{}.fmu", fmu.name));
        write_zip(&path, &entries)?;
        let lines = check_fmu(&path, fmu, version, &described, &binaries)?;
        println!(
            "wrote    {} ({} kB): modelDescription.xml, {}; checked",
            path.display(),
            fs::metadata(&path).map(|m| m.len() / 1024).unwrap_or(0),
            binaries
                .iter()
                .map(|(n, _, _)| n.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
        // Each thin binary once (in the FMI 3.0 archive), darwin64 in FMI 2.0's.
        for line in lines {
            if (version == Version::Fmi3) != line.starts_with(&format!("binaries/{DARWIN64}/")) {
                println!("         {line}");
            }
        }
        if version == Version::Fmi2 {
            fmi2_path = path;
        }
    }
    Ok((fmi2_path, described.fmi2))
}

const TABLES_BEGIN: &str =
    "<!-- variable tables: generated by build-fmu from the FMUs' variable tables -->\n";
const TABLES_END: &str = "<!-- end of variable tables -->";

/// Markdown tables of every FMU's variables, from the XML the libraries
/// generate.
fn markdown_tables(built: &[(PathBuf, String)]) -> String {
    let mut s = String::new();
    for (fmu, (_, xml)) in FMUS.iter().zip(built) {
        s.push_str(&format!(
            "\n#### {}.fmu (`{}`)\n\n| name | causality | unit | start | description |\n| --- | --- | --- | --- | --- |\n",
            fmu.name, fmu.model_identifier
        ));
        for v in model_description::variables(xml)
            .iter()
            .filter(|v| !v.name.starts_with("der("))
        {
            s.push_str(&format!(
                "| `{}` | {} | {} | {} | {} |\n",
                v.name,
                v.causality,
                v.unit,
                v.start,
                v.description.replace('|', "\\|")
            ));
        }
    }
    s.push('\n');
    s
}

/// Keep the README's variable tables equal to the code (`--bless` rewrites).
fn readme_tables(root: &Path, opts: &Options, built: &[(PathBuf, String)]) -> Result<(), String> {
    let path = root.join("README.md");
    let readme = fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (Some(b), Some(e)) = (readme.find(TABLES_BEGIN), readme.find(TABLES_END)) else {
        return Err("README.md lacks the variable-table markers".into());
    };
    let start = b + TABLES_BEGIN.len();
    let tables = markdown_tables(built);
    if readme[start..e] == tables {
        return Ok(());
    }
    if !opts.bless {
        return Err(
            "README.md's variable tables differ from the code: run build-fmu with --bless".into(),
        );
    }
    let updated = format!("{}{}{}", &readme[..start], tables, &readme[e..]);
    fs::write(&path, updated).map_err(|e| e.to_string())?;
    println!("blessed  {}", path.display());
    Ok(())
}

/// The platforms to build: those asked for (`Err` naming why one cannot be
/// built), or every one this machine can build, with a line for each it
/// cannot. With `--no-windows` / `HELI_FMU_WINDOWS=0` no Windows build.
type Plan = Vec<(&'static Platform, &'static str, Env)>;

fn plan(root: &Path, opts: &Options) -> Result<Plan, String> {
    let mut plan = Vec::new();
    for p in PLATFORMS {
        let asked = opts
            .platforms
            .as_ref()
            .is_none_or(|names| names.iter().any(|n| n == p.fmi3));
        if !asked {
            continue;
        }
        if p.fmi3 == WINDOWS.fmi3 && !opts.windows {
            println!("build-fmu: no Windows binaries (--no-windows / HELI_FMU_WINDOWS=0)");
            continue;
        }
        match toolchain(root, p) {
            Ok((subcommand, env)) => plan.push((p, subcommand, env)),
            Err(why) if opts.platforms.is_some() => {
                return Err(format!("HELI_FMU_PLATFORMS asks for {}: {why}", p.fmi3))
            }
            Err(why) => println!("build-fmu: no {} binaries: {why}", p.fmi3),
        }
    }
    Ok(plan)
}

fn run() -> Result<(), String> {
    let root = workspace_root();
    let opts = parse_options(&root)?;
    if opts.windows_env {
        // For the other cargo builds of the Windows target (the test master,
        // the tests under Wine: scripts/cargo-win64.sh).
        let (name, value) = windows_bindgen_env(&windows_toolchain()?);
        println!("{name}={value}");
        return Ok(());
    }
    if let Some(platform) = &opts.env_of {
        // For the other cargo builds of a cross target (scripts/cargo-aarch64.sh).
        let env = match platform.as_str() {
            "aarch64-linux" => aarch64_toolchain()?,
            "x86_64-windows" => vec![windows_bindgen_env(&windows_toolchain()?)],
            other => return Err(format!("--env {other}: no such cross target")),
        };
        for (name, value) in env {
            println!("{name}={value}");
        }
        return Ok(());
    }
    let plan = plan(&root, &opts)?;
    if !opts.skip_build {
        for (p, subcommand, env) in &plan {
            cargo_build(&root, p, subcommand, env)?;
        }
    }
    let platforms: Vec<&Platform> = plan.iter().map(|(p, _, _)| *p).collect();
    let darwin =
        [&X86_64_DARWIN, &AARCH64_DARWIN].map(|d| platforms.iter().any(|p| p.fmi3 == d.fmi3));
    if darwin[0] != darwin[1] {
        println!(
            "build-fmu: no binaries/{DARWIN64} in the FMI 2.0 archives: its universal binary \
             needs both macOS builds"
        );
    }
    fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let mut built = Vec::new();
    for fmu in FMUS {
        built.push(package(&root, &opts, fmu, &platforms)?);
    }
    readme_tables(&root, &opts, &built)?;
    // (controller, plant) of each closed loop, by position in FMUS.
    for (name, plant) in [("HeliClosedLoop", 1), ("HeliClosedLoopHiFi", 2)] {
        let ssp_path = opts.out.join(format!("{name}.ssp"));
        ssp::write_closed_loop(&ssp_path, name, &[built[0].clone(), built[plant].clone()])?;
        println!(
            "wrote    {}: SystemStructure.ssd + resources/*.fmu; checked",
            ssp_path.display()
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    // Run by rustc as the Windows and macOS builds' linker (`toolchain`).
    if let Ok(real) = std::env::var(fmu_link::LINKER_VAR) {
        return match fmu_link::link(&real, std::env::args_os().skip(1)) {
            Ok(status) if status.success() => ExitCode::SUCCESS,
            Ok(status) => ExitCode::from(status.code().map_or(1, |c| c.clamp(1, 255) as u8)),
            Err(e) => {
                eprintln!("build-fmu (linking an FMU): {e}");
                ExitCode::FAILURE
            }
        };
    }
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("build-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}
