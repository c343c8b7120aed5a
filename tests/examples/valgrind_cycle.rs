//! For valgrind memcheck: instantiate → initialise → 10 000 steps → FMU state
//! get/serialize/deserialize/set → terminate → free, repeated, for both real
//! FMU binaries through their C ABI (target/release/libheli_*.so).
//!
//! cargo build --release -p tests --example valgrind_cycle
//! valgrind --leak-check=full --show-leak-kinds=all --errors-for-leak-kinds=definite,indirect,possible \
//!     --error-exitcode=1 target/release/examples/valgrind_cycle [repeats]

use std::path::PathBuf;

use fmi_master::raw::{RawFmu, RawState, Version, CS, OK};

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    for (id, name) in [
        ("heli_controller", "HeliController"),
        ("heli_plant", "HeliPlant"),
    ] {
        let path = root.join(format!("target/release/lib{id}.so"));
        // The checked-in XML (equal to the binary's, golden tests): only the
        // fmi2 functions of the binary are called, as by any master.
        let xml_path = root.join(format!("modelDescription/{name}.xml"));
        let xml = std::fs::read_to_string(&xml_path).expect("modelDescription/*.xml");
        let fmu = RawFmu::load_with_model_description(&path, Version::Fmi2, &xml)
            .unwrap_or_else(|e| panic!("{e}"));
        let outputs = fmu.vrs("output");
        let mut y = vec![0.0; outputs.len()];
        let mut first: Option<Vec<u64>> = None;
        for r in 0..repeats {
            let i = fmu.instantiate(&format!("vg{r}"), CS);
            assert_eq!(i.setup_experiment(None, 0.0, None), OK);
            assert_eq!(i.enter_initialization_mode(), OK);
            assert_eq!(i.exit_initialization_mode(), OK);
            let mut s = RawState::null();
            for k in 0..10_000 {
                assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), OK);
                if k == 5_000 {
                    assert_eq!(i.get_fmu_state(Some(&mut s)), OK);
                }
            }
            assert_eq!(i.get_real(&outputs, &mut y), OK);
            let bits: Vec<u64> = y.iter().map(|v| v.to_bits()).collect();
            assert_eq!(
                *first.get_or_insert_with(|| bits.clone()),
                bits,
                "cycle {r} differs"
            );
            // Roll back in memory and through the bytes, step again.
            let bytes = i.serialized_state().expect("serialize");
            let mut d = RawState::null();
            assert_eq!(
                i.de_serialize_fmu_state(Some(&bytes), bytes.len(), Some(&mut d)),
                OK
            );
            assert_eq!(i.set_fmu_state(Some(&s)), OK);
            assert_eq!(i.do_step(5.001, 1e-3), OK);
            assert_eq!(i.set_fmu_state(Some(&d)), OK);
            assert_eq!(i.do_step(10.0, 1e-3), OK);
            // A few rejected calls (their log messages allocate and free).
            assert_ne!(
                i.de_serialize_fmu_state(Some(&bytes[..10]), 10, Some(&mut RawState::null())),
                OK
            );
            assert_ne!(i.do_step(0.0, -1.0), OK);
            assert_eq!(i.free_fmu_state(Some(&mut s)), OK);
            assert_eq!(i.free_fmu_state(Some(&mut d)), OK);
            assert_eq!(i.terminate(), OK);
            assert_eq!(i.reset(), OK);
            i.free();
        }
        println!("{id}: {repeats} cycles of 10 000 steps, all bit-identical");
    }
}
