//! Shared helpers: locate the built FMUs and load them through the `fmi`
//! crate's FMI 2.0 and FMI 3.0 importers.

#![allow(dead_code)]

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, InstanceCS};
use fmi::fmi3::import::Fmi3Import;

/// Workspace root (the parent of this crate's manifest directory).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests crate has a parent directory")
        .to_path_buf()
}

/// Path of `dist/<name>.fmu` (`name` may be `fmi3/<Name>`); panics with the
/// build hint when it is missing.
pub fn fmu_path(name: &str) -> PathBuf {
    let path = workspace_root().join("dist").join(format!("{name}.fmu"));
    assert!(
        path.is_file(),
        "{} not found: run `cargo run --release -p build-fmu` first",
        path.display()
    );
    path
}

/// Unpack and parse an FMU with the importer.
pub fn import(name: &str) -> Fmi2Import {
    let path = fmu_path(name);
    fmi::import::from_path::<Fmi2Import>(&path)
        .unwrap_or_else(|e| panic!("importing {}: {e:?}", path.display()))
}

/// A Co-Simulation instance of an FMI 2.0 import in Initialization Mode,
/// its experiment set up from 0 to 60 s.
pub fn cs_in_initialization(imp: &Fmi2Import, instance_name: &str) -> InstanceCS {
    let mut fmu = imp
        .instantiate_cs(instance_name, false, false)
        .expect("instantiate_cs");
    fmu.setup_experiment(None, 0.0, Some(60.0))
        .expect("setup_experiment");
    fmu.enter_initialization_mode()
        .expect("enter_initialization_mode");
    fmu
}

/// Unpack and parse `dist/fmi3/<name>.fmu` with the FMI 3.0 importer.
pub fn import3(name: &str) -> Fmi3Import {
    let path = fmu_path(&format!("fmi3/{name}"));
    fmi::import::from_path::<Fmi3Import>(&path)
        .unwrap_or_else(|e| panic!("importing {}: {e:?}", path.display()))
}

/// Value references of the plant FMU (modelDescription/HeliPlant.xml).
pub mod plant {
    pub const T_M: u32 = 100;
    pub const T_T: u32 = 101;
    pub const A_S: u32 = 102;
    pub const B_S: u32 = 103;
    /// T_m, T_t, a_s, b_s
    pub const INPUTS: [u32; 4] = [T_M, T_T, A_S, B_S];
    pub const P_X: u32 = 200;
    /// p (3), v (3), R row-major (9), omega (3): 200..=217, in the
    /// controller's input order
    pub const MEAS: [u32; 18] = [
        200, 201, 202, 203, 204, 205, 206, 207, 208, 209, 210, 211, 212, 213, 214, 215, 216, 217,
    ];
    pub const MASS: u32 = 221;
    /// p (3), v (3), q (4), omega (3)
    pub const N_STATES: usize = 13;
}

/// Value references of the controller FMU (modelDescription/HeliController.xml).
pub mod controller {
    pub const P_HOVER: [u32; 3] = [40, 41, 42];
    pub const REFERENCE: u32 = 50;
    /// p (3), v (3), R row-major (9), omega (3): 100..=117
    pub const MEAS: [u32; 18] = [
        100, 101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114, 115, 116, 117,
    ];
    /// T_m, T_t, a_s, b_s
    pub const OUTPUTS: [u32; 4] = [200, 201, 202, 203];
    pub const E_R_NORM: u32 = 213;
    pub const SIGMA_HAT: [u32; 3] = [214, 215, 216];

    /// The measurements `MEAS` of a helicopter at rest at the default hover
    /// point (0, 0, 10) m, level (R = I).
    pub fn at_rest_at_hover() -> [f64; 18] {
        let mut meas = [0.0; 18];
        meas[2] = 10.0;
        meas[6] = 1.0;
        meas[10] = 1.0;
        meas[14] = 1.0;
        meas
    }
}
