//! Shared helpers of the robustness tests: the two real FMU binaries through
//! their C ABIs (`fmi_master::raw`, FMI 2.0 and FMI 3.0), a state oracle that
//! asks the instance only side-effect-free questions, and ways into every
//! state.

#![allow(dead_code)]

use std::path::PathBuf;

pub mod calls;

pub type Ty = fmi_master::codes::InterfaceType;
#[allow(unused_imports)]
pub use fmi_master::raw::{
    RawFmu, RawInstance, RawState, Status, Version, CS, DISCARD, ERROR, ME, OK, WARNING,
};

/// `target/release/lib<id>.so`; on Windows the DLL of the packaged FMI 2.0
/// `dist/*.fmu` that carries `id`, on AArch64 Linux (under QEMU) the
/// `binaries/aarch64-linux` library of the FMI 3.0 `dist/fmi3/*.fmu`,
/// unpacked as a master does (the same library serves both versions; all
/// built by `cargo run --release -p build-fmu`).
pub fn so_path(id: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf();
    if cfg!(windows) || cfg!(target_arch = "aarch64") {
        let dist = if fmi_master::archive::PLATFORM.is_some() {
            root.join("dist")
        } else {
            root.join("dist/fmi3")
        };
        let entries = std::fs::read_dir(&dist).unwrap_or_else(|e| {
            panic!(
                "{}: {e}: run `cargo run --release -p build-fmu` first",
                dist.display()
            )
        });
        for path in entries.flatten().map(|e| e.path()) {
            if path.extension().is_some_and(|x| x == "fmu") {
                let fmu = fmi_master::archive::unpack(&path).unwrap_or_else(|e| panic!("{e}"));
                if fmu.model_identifier(CS) == Ok(id) {
                    return fmu.binary(CS).unwrap_or_else(|e| panic!("{e}"));
                }
            }
        }
        panic!(
            "no archive in {} carries {id}: run `cargo run --release -p build-fmu` first",
            dist.display()
        );
    }
    let p = root.join("target/release").join(format!("lib{id}.so"));
    assert!(
        p.is_file(),
        "{} not found: run `cargo run --release -p build-fmu` first",
        p.display()
    );
    p
}

pub fn load(id: &str, version: Version) -> RawFmu {
    RawFmu::load(&so_path(id), version).unwrap_or_else(|e| panic!("{e}"))
}

pub fn controller(version: Version) -> RawFmu {
    load("heli_controller", version)
}

pub fn plant(version: Version) -> RawFmu {
    load("heli_plant", version)
}

/// Both FMUs through both ABIs, by model identifier: every test of the
/// suite runs for FMI 2.0 and FMI 3.0.
pub fn fmus() -> Vec<(&'static str, RawFmu)> {
    Version::ALL
        .into_iter()
        .flat_map(|v| [("heli_controller", controller(v)), ("heli_plant", plant(v))])
        .collect()
}

/// `fmi2` or `fmi3`, whichever ABI `fmu` is driven through.
pub fn pick<'a>(fmu: &RawFmu, fmi2: &'a str, fmi3: &'a str) -> &'a str {
    match fmu.version_of_abi() {
        Version::Fmi2 => fmi2,
        Version::Fmi3 => fmi3,
    }
}

/// The states of the FMI 2.0 state machines a synchronous FMU can be in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum St {
    Instantiated,
    InitializationMode,
    StepComplete,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Error,
}

pub const CS_STATES: [St; 5] = [
    St::Instantiated,
    St::InitializationMode,
    St::StepComplete,
    St::Terminated,
    St::Error,
];
pub const ME_STATES: [St; 6] = [
    St::Instantiated,
    St::InitializationMode,
    St::EventMode,
    St::ContinuousTimeMode,
    St::Terminated,
    St::Error,
];

/// The state of `inst`, found with calls that either fail (and a forbidden
/// call changes nothing, which the table test checks call by call) or
/// succeed without an effect (get; set an input or a fixed parameter to the
/// value it has; CompletedIntegratorStep; fmi2GetRealStatus). Only
/// Instantiated and InitializationMode let a fixed parameter be set. For
/// Model Exchange the tables allow exactly the same calls in Terminated and
/// Error, and so does FMI 3.0 Co-Simulation (it has no fmi2GetRealStatus):
/// both are reported as `Terminated` there. The probes' log messages are
/// cleared.
pub fn probe(inst: &RawInstance<'_>) -> St {
    let input = inst.fmu().vrs("input")[0];
    let Ok(u) = inst.real(input) else {
        inst.log.clear();
        return St::Instantiated;
    };
    let settable = inst.set_real(&[input], &[u]) == OK;
    let parameter = inst.fmu().vrs("parameter")[0];
    let p = inst
        .real(parameter)
        .expect("a parameter can be read wherever an input can");
    let initialising = inst.set_real(&[parameter], &[p]) == OK;
    let s = if inst.fmu_type == CS {
        let terminated = match inst.version() {
            Version::Fmi2 => inst.last_successful_time().is_some(),
            Version::Fmi3 => true,
        };
        match (initialising, settable, terminated) {
            (true, _, _) => St::InitializationMode,
            (false, true, _) => St::StepComplete,
            (false, false, true) => St::Terminated,
            (false, false, false) => St::Error,
        }
    } else if initialising {
        St::InitializationMode
    } else if inst.completed_integrator_step(Some(&mut 0), Some(&mut 0)) == OK {
        St::ContinuousTimeMode
    } else if settable {
        St::EventMode
    } else {
        St::Terminated
    };
    inst.log.clear();
    s
}

/// What the probe can tell apart: ME Terminated and Error look the same,
/// and so do FMI 3.0 CS Terminated and Error.
pub fn observable(inst: &RawInstance<'_>, s: St) -> St {
    let merged = inst.fmu_type == ME || inst.version() == Version::Fmi3;
    if merged && s == St::Error {
        St::Terminated
    } else {
        s
    }
}

/// Make the next step of a just-instantiated instance fail: the
/// controller with reference = 0 and a_ref_z = -30 (U falls into the set L
/// of Lemma 3), the plant with a thrust so large the state overflows.
pub fn arm_failure(inst: &RawInstance<'_>, id: &str) {
    let f = inst.fmu();
    if id == "heli_controller" {
        assert_eq!(inst.set_integer(&[f.vr("reference")], &[0]), OK);
        assert_eq!(inst.set_real(&[f.vr("a_ref_z")], &[-30.0]), OK);
    } else {
        assert_eq!(
            inst.set_real(&[f.vr("T_m")], &[1e300]),
            OK,
            "{:?}",
            inst.log.all()
        );
    }
}

/// A fresh instance of `ty` brought into `state`.
pub fn in_state<'a>(fmu: &'a RawFmu, id: &str, ty: Ty, state: St) -> RawInstance<'a> {
    let inst = fmu.instantiate("robust", ty);
    let ok = |s, what: &str| assert_eq!(s, OK, "{id}: {what}: {:?}", inst.log.all());
    match state {
        St::Instantiated => {}
        St::InitializationMode => {
            ok(inst.setup_experiment(None, 0.0, None), "setup");
            ok(inst.enter_initialization_mode(), "enter init");
        }
        St::Error if ty == ME => {
            // ME has no failing step: restore a state saved in Error by a
            // Co-Simulation instance (a legal FMU state of this model).
            let cs = in_state(fmu, id, CS, St::Error);
            let bytes = cs.serialized_state().expect("serialize in Error");
            let mut s = RawState::null();
            ok(
                inst.de_serialize_fmu_state(Some(&bytes), bytes.len(), Some(&mut s)),
                "deserialize",
            );
            ok(inst.set_fmu_state(Some(&s)), "set state");
            ok(inst.free_fmu_state(Some(&mut s)), "free state");
        }
        _ => {
            if state == St::Error {
                arm_failure(&inst, id);
            }
            ok(inst.setup_experiment(None, 0.0, None), "setup");
            ok(inst.enter_initialization_mode(), "enter init");
            ok(inst.exit_initialization_mode(), "exit init");
            match state {
                St::ContinuousTimeMode => ok(inst.enter_continuous_time_mode(), "enter ct"),
                St::Terminated => ok(inst.terminate(), "terminate"),
                St::Error => assert_eq!(inst.do_step(0.0, 1e-3), ERROR, "{id}: failing step"),
                _ => {}
            }
        }
    }
    inst.log.clear();
    assert_eq!(
        probe(&inst),
        observable(&inst, state),
        "{id}: probe of {state:?}"
    );
    inst
}

/// A CS controller at hover (reference = 2) after initialisation, fed a
/// measurement near the hover point.
pub fn hovering(fmu: &RawFmu) -> RawInstance<'_> {
    hover(fmu.instantiate("attitude", CS))
}

/// [`hovering`] of an instance made otherwise.
pub fn hover(inst: RawInstance<'_>) -> RawInstance<'_> {
    assert_eq!(inst.setup_experiment(None, 0.0, Some(10.0)), OK);
    assert_eq!(inst.set_integer(&[50], &[2]), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.exit_initialization_mode(), OK);
    let meas = [0.2, -0.1, 9.5, 0.3, 0.1, -0.2];
    assert_eq!(inst.set_real(&[100, 101, 102, 103, 104, 105], &meas), OK);
    assert_eq!(inst.set_real(&[115, 116, 117], &[0.05, -0.1, 0.02]), OK);
    inst
}
